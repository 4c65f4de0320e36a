gprmap_add_module(pipeline
  SOURCES survey_folder.cpp run_survey.cpp localization_eval.cpp detected_completion.cpp
  PUBLIC_DEPS gprmap::core gprmap::detect gprmap::survey gprmap::tiles gprmap::localize
  PRIVATE_DEPS gprmap::io gprmap::sim gprmap::complete)

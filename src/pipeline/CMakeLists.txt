gprmap_add_module(pipeline
  SOURCES survey_folder.cpp run_survey.cpp localization_eval.cpp detected_completion.cpp
    map_evaluation.cpp
  PUBLIC_DEPS gprmap::core gprmap::detect gprmap::survey gprmap::tiles gprmap::localize
    gprmap::complete
  PRIVATE_DEPS gprmap::io gprmap::sim)

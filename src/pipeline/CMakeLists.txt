gprmap_add_module(pipeline
  SOURCES survey_folder.cpp run_survey.cpp
  PUBLIC_DEPS gprmap::core gprmap::detect gprmap::survey gprmap::tiles
  PRIVATE_DEPS gprmap::io gprmap::sim)

gprmap_add_test(test_pipeline
  SOURCES test_run_survey.cpp
  DEPS gprmap::pipeline gprmap::sim)

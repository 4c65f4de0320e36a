gprmap_add_test(test_pipeline
  SOURCES test_run_survey.cpp
  DEPS gprmap::pipeline gprmap::sim)

gprmap_add_test(test_detected_completion
  SOURCES test_detected_completion.cpp
  DEPS gprmap::pipeline gprmap::sim gprmap::complete)

gprmap_add_test(test_survey
  SOURCES test_georeference.cpp test_classify.cpp test_line_spacing.cpp
  DEPS gprmap::survey)

gprmap_add_test(test_survey
  SOURCES test_georeference.cpp test_classify.cpp
  DEPS gprmap::survey)

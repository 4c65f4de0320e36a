gprmap_add_test(test_detect
  SOURCES test_detect.cpp test_refracted_fit.cpp test_bscan_prep.cpp test_detectors.cpp
          test_apex_classifier.cpp test_apex_conventions.cpp test_echoes.cpp
  DEPS gprmap::detect gprmap::sim gprmap::io)

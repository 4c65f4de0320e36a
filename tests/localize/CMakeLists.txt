gprmap_add_test(test_localize
  SOURCES test_localize.cpp
  DEPS gprmap::localize gprmap::pipeline)
gprmap_add_test(test_descriptor_index
  SOURCES test_descriptor_index.cpp
  DEPS gprmap::localize)
gprmap_add_test(test_descriptor_whitening
  SOURCES test_descriptor_whitening.cpp
  DEPS gprmap::localize)
gprmap_add_test(test_scan_describer
  SOURCES test_scan_describer.cpp
  DEPS gprmap::localize)

gprmap_add_test(test_checkpoint
  SOURCES test_checkpoint.cpp
  DEPS gprmap::nn)

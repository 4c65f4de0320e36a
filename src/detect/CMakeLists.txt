gprmap_add_module(detect
  SOURCES hyperbola_fit.cpp detection.cpp bscan_prep.cpp physical_fit.cpp classical_detector.cpp label_contrast.cpp
          labelled_lines.cpp augmentation.cpp detector.cpp evaluation.cpp
          parnet_model.cpp parnet_loss.cpp parnet_image.cpp parnet.cpp parnet_training.cpp
          apex_classifier_model.cpp apex_classifier.cpp apex_classifier_training.cpp
  PUBLIC_DEPS gprmap::core
  PRIVATE_DEPS gprmap::io gprmap::proc gprmap::nn)
# GCC 12 reports false "may be used uninitialized" warnings inside Eigen's AVX-512 kernels
# (avx512fintrin.h) for the small dynamic least-squares solves of the fit.
set_source_files_properties(hyperbola_fit.cpp PROPERTIES COMPILE_OPTIONS "-Wno-maybe-uninitialized")

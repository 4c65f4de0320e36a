# OpenCV core, imgproc and imgcodecs (Debian's per-module -dev packages ship no CMake config, so
# the imported target is assembled here). Used privately by io for radargram pictures.
find_path(OPENCV_INCLUDE_DIR opencv2/core.hpp PATHS /usr/include/opencv4 REQUIRED)
add_library(gprmap_opencv INTERFACE)
target_include_directories(gprmap_opencv SYSTEM INTERFACE ${OPENCV_INCLUDE_DIR})
foreach(module core imgproc imgcodecs)
  find_library(OPENCV_${module}_LIBRARY opencv_${module} REQUIRED)
  target_link_libraries(gprmap_opencv INTERFACE ${OPENCV_${module}_LIBRARY})
endforeach()

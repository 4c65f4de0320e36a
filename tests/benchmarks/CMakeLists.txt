add_executable(bench_fdtd bench_fdtd.cpp)
target_link_libraries(bench_fdtd PRIVATE gprmap::sim benchmark::benchmark gprmap_warnings gprmap_arch)
target_compile_definitions(bench_fdtd PRIVATE GPRMAP_REFERENCE_DIR="${GPRMAP_REFERENCE_DIR}")
add_executable(bench_io_proc bench_io_proc.cpp)
target_link_libraries(bench_io_proc PRIVATE gprmap::proc gprmap::io gprmap::core benchmark::benchmark gprmap_warnings gprmap_arch)
target_compile_definitions(bench_io_proc PRIVATE GPRMAP_REFERENCE_DIR="${GPRMAP_REFERENCE_DIR}")
add_executable(bench_survey bench_survey.cpp)
target_link_libraries(bench_survey PRIVATE gprmap::sim gprmap::proc benchmark::benchmark gprmap_warnings gprmap_arch)
add_executable(bench_detect bench_detect.cpp)
target_link_libraries(bench_detect PRIVATE gprmap::detect gprmap::sim gprmap::io benchmark::benchmark gprmap_warnings gprmap_arch)
target_compile_definitions(bench_detect PRIVATE GPRMAP_REFERENCE_DIR="${GPRMAP_REFERENCE_DIR}"
                           GPRMAP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_executable(bench_tiles bench_tiles.cpp)
target_link_libraries(bench_tiles PRIVATE gprmap::export gprmap::tiles octomap octomath ZLIB::ZLIB
                      benchmark::benchmark gprmap_warnings gprmap_arch)
add_executable(bench_localize bench_localize.cpp)
target_link_libraries(bench_localize PRIVATE gprmap::localize gprmap::tiles benchmark::benchmark
                      gprmap_warnings gprmap_arch)
add_executable(bench_complete bench_complete.cpp)
target_link_libraries(bench_complete PRIVATE gprmap::complete benchmark::benchmark gprmap_warnings
                      gprmap_arch)
add_executable(bench_objects bench_objects.cpp)
target_link_libraries(bench_objects PRIVATE gprmap::export gprmap::tiles gprmap_pcl
                      benchmark::benchmark gprmap_warnings gprmap_arch)
add_executable(bench_classify bench_classify.cpp)
target_link_libraries(bench_classify PRIVATE gprmap::survey benchmark::benchmark gprmap_warnings
                      gprmap_arch)

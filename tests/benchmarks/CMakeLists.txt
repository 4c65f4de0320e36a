add_executable(bench_fdtd bench_fdtd.cpp)
target_link_libraries(bench_fdtd PRIVATE gprmap::sim benchmark::benchmark gprmap_warnings gprmap_arch)
target_compile_definitions(bench_fdtd PRIVATE GPRMAP_REFERENCE_DIR="${GPRMAP_REFERENCE_DIR}")

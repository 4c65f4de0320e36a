# libFuzzer targets, one per reader. Configure with clang and -DGPRMAP_BUILD_FUZZERS=ON
# (tools/fuzz.sh does it); every gprmap target is then instrumented for coverage and ASan/UBSan.
foreach(reader dzt dt1 mala segy gprmax)
  add_executable(fuzz_${reader} fuzz_${reader}.cpp)
  target_link_libraries(fuzz_${reader} PRIVATE gprmap::io)
  target_link_options(fuzz_${reader} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()

# Helper functions shared by every module and test.

# Warnings every gprmap target is compiled with; the build must stay clean with them.
add_library(gprmap_warnings INTERFACE)
target_compile_options(gprmap_warnings INTERFACE -Wall -Wextra -Wpedantic)
add_library(gprmap_arch INTERFACE)
if(GPRMAP_NATIVE)
  target_compile_options(gprmap_arch INTERFACE -march=native)
endif()

# gprmap_add_module(NAME SOURCES ... [PUBLIC_DEPS ...] [PRIVATE_DEPS ...])
# Creates the static library gprmap_<NAME> with alias gprmap::<NAME>, whose public headers live in
# include/gprmap/<NAME>/.
function(gprmap_add_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(gprmap_${name} STATIC ${ARG_SOURCES})
  add_library(gprmap::${name} ALIAS gprmap_${name})
  target_include_directories(gprmap_${name} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>)
  target_link_libraries(gprmap_${name} PUBLIC ${ARG_PUBLIC_DEPS}
                        PRIVATE ${ARG_PRIVATE_DEPS} gprmap_warnings gprmap_arch)
  set_target_properties(gprmap_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endfunction()

# gprmap_add_test(NAME SOURCES ... DEPS ...): a GoogleTest program registered with CTest.
function(gprmap_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main
                        gprmap_warnings gprmap_arch)
  target_compile_definitions(${name} PRIVATE
    GPRMAP_REFERENCE_DIR="${GPRMAP_REFERENCE_DIR}"
    GPRMAP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

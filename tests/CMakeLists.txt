# Test suite. Default run: every test without a long-study label. Labels:
#   unit, plugin_loading, regression, verify (scene runs vs analytic results),
#   accuracy and long (studies: excluded from the default run; ctest -L accuracy),
#   (a WETBED_SANITIZE build, CMakePresets.json asan-ubsan, runs the same labels: its
#   test preset excludes only accuracy|long|sdk),
#   fuzz (libFuzzer runs of tests/fuzz, clang builds with WETBED_FUZZ only).
find_package(GTest REQUIRED)
include(GoogleTest)

# wetbed_add_test(<name> SOURCES ... [LABELS ...] [LIBRARIES ...])
function(wetbed_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LABELS;LIBRARIES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE wetbed wetbed_warnings GTest::gtest GTest::gtest_main ${ARG_LIBRARIES})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/common)
  target_compile_definitions(${name} PRIVATE
    WETBED_TEST_PLUGIN_DIR="${WETBED_PLUGIN_OUTPUT_DIR}"
    WETBED_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    WETBED_BINARY_DIR="${PROJECT_BINARY_DIR}"
    WETBED_EXE="$<TARGET_FILE:wetbed_cli>")
  add_dependencies(${name} wetbed_cli wetbed_plugins)
  if(NOT ARG_LABELS)
    set(ARG_LABELS unit)
  endif()
  gtest_discover_tests(${name} PROPERTIES LABELS "${ARG_LABELS}" DISCOVERY_TIMEOUT 120)
endfunction()

foreach(sub unit plugin_loading regression accuracy stability sdk study fuzz wet)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()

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

# wetbed_add_test_plugin(<name> SOURCES ... OUTPUT_DIRECTORY <dir> [HANDMADE] [DEFINITIONS ...])
# A test-only plugin: a MODULE library lib<name>.so in <dir>, built like wetbed_add_plugin
# builds the real ones (hidden visibility, no undefined symbols, static dependencies kept
# private) but NOT into the build's plugin folder, so no normal run loads it; the tests
# name <dir>. HANDMADE: written against plugin_abi.h alone (the ABI header and Boost.DLL's
# alias macros), not the SDK.
function(wetbed_add_test_plugin name)
  cmake_parse_arguments(ARG "HANDMADE" "OUTPUT_DIRECTORY" "SOURCES;DEFINITIONS" ${ARGN})
  if(NOT ARG_SOURCES OR NOT ARG_OUTPUT_DIRECTORY)
    message(FATAL_ERROR "wetbed_add_test_plugin(${name}): SOURCES and OUTPUT_DIRECTORY are required")
  endif()
  add_library(${name} MODULE ${ARG_SOURCES})
  if(ARG_HANDMADE)
    target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/framework/include)
    target_link_libraries(${name} PRIVATE Boost::headers wetbed_warnings)
  else()
    target_link_libraries(${name} PRIVATE wetbed::sdk wetbed_warnings)
  endif()
  if(ARG_DEFINITIONS)
    target_compile_definitions(${name} PRIVATE ${ARG_DEFINITIONS})
  endif()
  set_target_properties(${name} PROPERTIES
    PREFIX "lib" CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
    LIBRARY_OUTPUT_DIRECTORY ${ARG_OUTPUT_DIRECTORY})
  target_link_options(${name} PRIVATE "LINKER:--exclude-libs,ALL" "LINKER:--no-undefined")
endfunction()

foreach(sub unit plugin_loading regression accuracy stability sdk study fuzz wet)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()

# Every file the docs and the code cite exists in the repository (tools/check_doc_links.py);
# the source papers and the peer codes' decks are cited in the team's shared folder beside
# the repository, the only places outside it a citation may point to.
add_test(NAME docs.citations_resolve
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/check_doc_links.py --root ${PROJECT_SOURCE_DIR}
          --external ../shared/papers --external ../shared/bench)
set_tests_properties(docs.citations_resolve PROPERTIES LABELS unit TIMEOUT 120)

# The scene keys agree three ways: configs/schema/README.md's tables, scene.schema.json and the
# parser's key tables (framework/src/scene/); the schema accepts every shipped scene (and every
# variant of the shipped studies) and rejects wrong ones (tools/check_schema_docs.py, needs python3-jsonschema).
add_test(NAME docs.schema_keys
  COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/check_schema_docs.py --root ${PROJECT_SOURCE_DIR})
set_tests_properties(docs.schema_keys PROPERTIES LABELS unit TIMEOUT 60)

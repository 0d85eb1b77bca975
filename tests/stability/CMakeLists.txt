# Stability and failure exits. The test-only plugin nan_after is built here as a MODULE
# library (not through wetbed_add_plugin), so it never lands in the build's plugin folder
# and no normal run loads it; its scenes name the folder in plugins.search_paths.
set(WB_STABILITY_PLUGIN_DIR ${CMAKE_CURRENT_BINARY_DIR}/plugins)
add_library(wbt_nan_after MODULE plugins/nan_after.cpp)
target_link_libraries(wbt_nan_after PRIVATE wetbed::sdk wetbed_warnings)
set_target_properties(wbt_nan_after PROPERTIES
  PREFIX "lib" CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON
  LIBRARY_OUTPUT_DIRECTORY ${WB_STABILITY_PLUGIN_DIR})
target_link_options(wbt_nan_after PRIVATE "LINKER:--exclude-libs,ALL" "LINKER:--no-undefined")

wetbed_add_test(test_failure_exits SOURCES test_failure_exits.cpp LABELS stability)
target_compile_definitions(test_failure_exits PRIVATE WB_STABILITY_PLUGIN_DIR="${WB_STABILITY_PLUGIN_DIR}")
add_dependencies(test_failure_exits wbt_nan_after)

wetbed_add_test(test_hard_contacts SOURCES test_hard_contacts.cpp LABELS stability)

wetbed_add_test(test_checkpoint SOURCES test_checkpoint.cpp LABELS stability)
wetbed_add_test(test_coupling_hard SOURCES test_coupling_hard.cpp LABELS stability)
wetbed_add_test(test_time_step_limits SOURCES test_time_step_limits.cpp LABELS stability)

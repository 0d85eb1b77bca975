# Liquid bridges, kernel side: bridge life cycle, liquid bookkeeping, wet scenes. The
# test-only cohesion law test_bridge (plugins/test_bridge.cpp, wetbed_add_test_plugin) is
# built outside the build's plugin folder, so no normal run loads it.
set(WB_WET_PLUGIN_DIR ${CMAKE_CURRENT_BINARY_DIR}/plugins)
wetbed_add_test_plugin(wbt_test_bridge SOURCES plugins/test_bridge.cpp OUTPUT_DIRECTORY ${WB_WET_PLUGIN_DIR})
# film_probe: what the host hands a cohesion law in its free-film columns
wetbed_add_test_plugin(wbt_film_probe SOURCES plugins/film_probe.cpp OUTPUT_DIRECTORY ${WB_WET_PLUGIN_DIR})

foreach(t test_wet_kernel test_wet_plausibility test_wet_collisions)
  wetbed_add_test(${t} SOURCES ${t}.cpp LABELS unit)
  target_compile_definitions(${t} PRIVATE WB_WET_PLUGIN_DIR="${WB_WET_PLUGIN_DIR}")
  add_dependencies(${t} wbt_test_bridge wbt_film_probe)
endforeach()
wetbed_add_test(test_wet_scenes SOURCES test_wet_scenes.cpp LABELS unit)
target_compile_definitions(test_wet_scenes PRIVATE WB_WET_PLUGIN_DIR="${WB_WET_PLUGIN_DIR}")
add_dependencies(test_wet_scenes wbt_test_bridge)
wetbed_add_test(test_wet_stability SOURCES test_wet_stability.cpp LABELS stability)
target_compile_definitions(test_wet_stability PRIVATE WB_WET_PLUGIN_DIR="${WB_WET_PLUGIN_DIR}")
add_dependencies(test_wet_stability wbt_test_bridge)

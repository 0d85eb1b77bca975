# One shared library per family; each is found at run time, never linked by the host.
foreach(family contact cohesion drag analysis)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${family}/CMakeLists.txt)
    add_subdirectory(${family})
  endif()
endforeach()

# `wetbed_plugins`: every in-tree plugin family, so tests and the CLI can depend on them.
get_property(_wetbed_plugin_targets GLOBAL PROPERTY WETBED_PLUGIN_TARGETS)
add_custom_target(wetbed_plugins ALL DEPENDS ${_wetbed_plugin_targets})

# Drag closures: one header per closure with its descriptor, listed in plugin.cpp.
wetbed_add_plugin(wetbed_drag SOURCES plugin.cpp)

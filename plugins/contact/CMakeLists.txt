# Contact-law family: normal, tangential and rolling laws, one header per law with its
# descriptor, listed in plugin.cpp.
wetbed_add_plugin(wetbed_contact SOURCES plugin.cpp)

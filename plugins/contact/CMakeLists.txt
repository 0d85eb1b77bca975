# Contact-law family: normal, tangential and rolling laws, one header per law.
wetbed_add_plugin(wetbed_contact SOURCES plugin.cpp)

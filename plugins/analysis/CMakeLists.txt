# Diagnostics and writers: one source file per model (listed in plugin.cpp) plus the
# shared helpers; every .cpp of this folder is part of the library (CONFIGURE_DEPENDS: a
# new file is picked up by the next build without re-running cmake by hand).
file(GLOB _wetbed_analysis_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
wetbed_add_plugin(wetbed_analysis SOURCES ${_wetbed_analysis_sources})

# Diagnostics and writers: one file per model, registered in plugin.cpp.
wetbed_add_plugin(wetbed_analysis SOURCES
  plugin.cpp
  vtk.cpp
  trajectory.cpp
  energy.cpp
  timing.cpp)

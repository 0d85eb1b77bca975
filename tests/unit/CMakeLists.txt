# One GoogleTest executable per tests/unit/test_*.cpp file.
file(GLOB _unit_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
foreach(src ${_unit_tests})
  get_filename_component(name ${src} NAME_WE)
  wetbed_add_test(${name} SOURCES ${src} LABELS unit)
endforeach()

# The kernel, one folder a layer (framework/src):
#   core/    errors, timing, "did you mean", the particle store
#   scene/   reading, resolving and checking a scene (fluid, params, shadow closures)
#   host/    plugin discovery, ELF inspection, descriptor checks, model schemas
#   engine/  the time loop, the pair pass, neighbour list, insertion, shadow closures, state
#   gas/     the gas solver and the particle-gas coupling
#   io/      the output folder, checkpoints
#   app/     the command line (run, check, eval, study, resume): the executable only
# libwetbed is every layer but app/; the `wetbed` executable is app/ over libwetbed.
# Headers: include/wetbed/ is the plugin contract, include/wetbed/kernel/ the kernel's
# interface for embedders and tests; headers inside src/ are private to the kernel.
set(WETBED_KERNEL_LAYERS core scene host engine gas io)
set(WETBED_KERNEL_SOURCES "")
foreach(layer ${WETBED_KERNEL_LAYERS})
  file(GLOB _layer_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/${layer}/*.cpp)
  list(APPEND WETBED_KERNEL_SOURCES ${_layer_sources})
endforeach()

add_library(wetbed SHARED ${WETBED_KERNEL_SOURCES})
add_library(wetbed::wetbed ALIAS wetbed)
target_include_directories(wetbed
  PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(wetbed
  PUBLIC nlohmann_json::nlohmann_json Eigen3::Eigen
  PRIVATE wetbed_warnings Boost::filesystem Boost::headers spdlog::spdlog OpenMP::OpenMP_CXX ${CMAKE_DL_LIBS})
target_compile_definitions(wetbed PRIVATE
  WETBED_BUILD_PLUGIN_DIR="${WETBED_PLUGIN_OUTPUT_DIR}"
  WETBED_INSTALL_PLUGIN_DIR="${CMAKE_INSTALL_PREFIX}/${WETBED_INSTALL_PLUGIN_DIR}"
  WETBED_VERSION="${PROJECT_VERSION}")
set_target_properties(wetbed PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}
  OUTPUT_NAME wetbed LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

file(GLOB WETBED_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/app/*.cpp)
add_executable(wetbed_cli ${WETBED_APP_SOURCES})
set_target_properties(wetbed_cli PROPERTIES OUTPUT_NAME wetbed RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
target_include_directories(wetbed_cli PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(wetbed_cli PRIVATE wetbed wetbed_warnings spdlog::spdlog)
target_compile_definitions(wetbed_cli PRIVATE
  WETBED_VERSION="${PROJECT_VERSION}"
  WETBED_SOURCE_TOOLS_DIR="${PROJECT_SOURCE_DIR}/tools")  # wetbed study runs tools/compare_runs.py

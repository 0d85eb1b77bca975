# Loader tests: deliberately broken plugins give the documented error, and no crash.
#
# The test libraries are built with wetbed_add_test_plugin, NOT wetbed_add_plugin, so they
# never land in the build's plugin folder and no normal run loads them.
#   broken/  everything the loader must refuse (plus two that clash on a model name,
#            and one valid library whose models fail at run time)
#   good/    one minimal valid plugin
set(WB_LOADER_BROKEN_DIR ${CMAKE_CURRENT_BINARY_DIR}/broken)
set(WB_LOADER_GOOD_DIR ${CMAKE_CURRENT_BINARY_DIR}/good)
set(_wb_loader_libs "")

# wb_loader_test_lib(<name> SOURCE <src> DIR <out> [SDK] [DEFS <def>...]): a test plugin
# (wetbed_add_test_plugin; hand-written against plugin_abi.h unless SDK), remembered in
# _wb_loader_libs for the test's dependencies.
function(wb_loader_test_lib name)
  cmake_parse_arguments(ARG "SDK" "SOURCE;DIR" "DEFS" ${ARGN})
  if(ARG_SDK)
    set(kind "")
  else()
    set(kind HANDMADE)
  endif()
  wetbed_add_test_plugin(${name} ${kind} SOURCES ${ARG_SOURCE} OUTPUT_DIRECTORY ${ARG_DIR} DEFINITIONS ${ARG_DEFS})
  set(_wb_loader_libs ${_wb_loader_libs} ${name} PARENT_SCOPE)
endfunction()

set(_hm ${CMAKE_CURRENT_SOURCE_DIR}/plugins/handmade.cpp)
set(_bd ${WB_LOADER_BROKEN_DIR})
# ABI stamp problems; their entry points abort, so a test passing proves they never ran
wb_loader_test_lib(wbt_abi_major SOURCE ${_hm} DIR ${_bd} DEFS WB_TEST_STAMP_MAJOR WB_TEST_ENTRY_ABORTS)
wb_loader_test_lib(wbt_abi_minor SOURCE ${_hm} DIR ${_bd} DEFS WB_TEST_STAMP_MINOR WB_TEST_ENTRY_ABORTS)
wb_loader_test_lib(wbt_fingerprint SOURCE ${_hm} DIR ${_bd} DEFS WB_TEST_STAMP_FINGERPRINT WB_TEST_ENTRY_ABORTS)
# file layout problems
wb_loader_test_lib(wbt_wrong_alias SOURCE ${_hm} DIR ${_bd} DEFS WB_TEST_WRONG_ALIAS)
wb_loader_test_lib(wbt_plain SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/plugins/plain.cpp DIR ${_bd})
# descriptor problems
wb_loader_test_lib(wbt_entry_null SOURCE ${_hm} DIR ${_bd} DEFS WB_TEST_ENTRY_NULL)
wb_loader_test_lib(wbt_desc_abi SOURCE ${_hm} DIR ${_bd} DEFS WB_TEST_DESC_ABI_MISMATCH)
wb_loader_test_lib(wbt_no_compute SOURCE ${_hm} DIR ${_bd} DEFS WB_TEST_DESC_NO_COMPUTE)
wb_loader_test_lib(wbt_bad_stage SOURCE ${_hm} DIR ${_bd} DEFS WB_TEST_DESC_BAD_STAGE)
wb_loader_test_lib(wbt_no_version SOURCE ${_hm} DIR ${_bd} DEFS WB_TEST_DESC_NO_VERSION)
wb_loader_test_lib(wbt_desc_size SOURCE ${_hm} DIR ${_bd} DEFS WB_TEST_DESC_SIZE_ZERO)
wb_loader_test_lib(wbt_param_range SOURCE ${_hm} DIR ${_bd} DEFS WB_TEST_PARAMS_DEFAULT_OUT_OF_RANGE)
wb_loader_test_lib(wbt_param_json SOURCE ${_hm} DIR ${_bd} DEFS WB_TEST_PARAMS_BAD_JSON)
wb_loader_test_lib(wbt_param_dup SOURCE ${_hm} DIR ${_bd} DEFS WB_TEST_PARAMS_DUPLICATE_NAME)
wb_loader_test_lib(wbt_param_choice SOURCE ${_hm} DIR ${_bd} DEFS WB_TEST_PARAMS_BAD_CHOICE)
wb_loader_test_lib(wbt_dup_models SOURCE ${_hm} DIR ${_bd}
  DEFS WB_TEST_MODEL_NAME="clash_model" WB_TEST_SECOND_MODEL="clash_model")
# two libraries defining the same model name: the first (by file name) wins
wb_loader_test_lib(wbt_clash_a SOURCE ${_hm} DIR ${_bd}
  DEFS WB_TEST_MODEL_NAME="clash_model" WB_TEST_SECOND_MODEL="only_in_a" WB_TEST_FAMILY="clash_a")
wb_loader_test_lib(wbt_clash_b SOURCE ${_hm} DIR ${_bd}
  DEFS WB_TEST_MODEL_NAME="clash_model" WB_TEST_SECOND_MODEL="only_in_b" WB_TEST_FAMILY="clash_b")
# loads; only the informational part of the fingerprint differs (a warning)
wb_loader_test_lib(wbt_soft_fingerprint SOURCE ${_hm} DIR ${_bd}
  DEFS WB_TEST_STAMP_SOFT_FINGERPRINT WB_TEST_MODEL_NAME="soft_fp_model")
# loads; its models fail in create and in compute
wb_loader_test_lib(wbt_faulty SDK SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/plugins/faulty.cpp DIR ${_bd})
# the good one
wb_loader_test_lib(wbt_good SDK SOURCE ${CMAKE_CURRENT_SOURCE_DIR}/plugins/good.cpp DIR ${WB_LOADER_GOOD_DIR})

# what a scene's plugins.search_paths may bring (test_scene_plugins.cpp): a library whose
# initialiser leaves a marker file, and one redefining a model of the build's plugins
set(WB_SCENE_FOLDER_DIR ${CMAKE_CURRENT_BINARY_DIR}/scene_folder)
set(WB_SHADOW_FOLDER_DIR ${CMAKE_CURRENT_BINARY_DIR}/shadow_folder)
wb_loader_test_lib(wbt_scene_marker SOURCE ${_hm} DIR ${WB_SCENE_FOLDER_DIR}
  DEFS WB_TEST_CONSTRUCTOR_MARKER WB_TEST_MODEL_NAME="scene_folder_model" WB_TEST_FAMILY="scene_folder")
wb_loader_test_lib(wbt_shadow SOURCE ${_hm} DIR ${WB_SHADOW_FOLDER_DIR}
  DEFS WB_TEST_MODEL_NAME="linear_spring_dashpot" WB_TEST_FAMILY="shadow")

wetbed_add_test(test_plugin_loading SOURCES test_plugin_loading.cpp test_suggest.cpp LABELS plugin_loading)
target_compile_definitions(test_plugin_loading PRIVATE
  WB_LOADER_BROKEN_DIR="${WB_LOADER_BROKEN_DIR}"
  WB_LOADER_GOOD_DIR="${WB_LOADER_GOOD_DIR}")
add_dependencies(test_plugin_loading ${_wb_loader_libs})

wetbed_add_test(test_scene_plugins SOURCES test_scene_plugins.cpp LABELS plugin_loading)
target_compile_definitions(test_scene_plugins PRIVATE
  WB_SCENE_FOLDER_DIR="${WB_SCENE_FOLDER_DIR}"
  WB_SHADOW_FOLDER_DIR="${WB_SHADOW_FOLDER_DIR}")
add_dependencies(test_scene_plugins wbt_scene_marker wbt_shadow)

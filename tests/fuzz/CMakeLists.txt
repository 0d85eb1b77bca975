# Fuzz targets: the scene parser/validator (fuzz_scene) and each plugin family's
# parameter parsing (fuzz_params_<family>), with their corpora in corpus/.
#   Any build: fuzz_replay_* run every corpus file once through the target (label unit).
#   WETBED_FUZZ=ON (clang, preset `fuzz`): libFuzzer binaries, and CTest entries (label
#   fuzz) that fuzz each for WETBED_FUZZ_SECONDS starting from its corpus. New inputs
#   are written to the build folder, not into the repository's corpus.
set(WETBED_FUZZ_SECONDS 60 CACHE STRING "Seconds each fuzz CTest entry runs")
set(WETBED_FUZZ_FAMILIES contact analysis)
foreach(fam cohesion drag)  # families that arrive with their plugins (and a corpus)
  if(EXISTS ${PROJECT_SOURCE_DIR}/plugins/${fam}/CMakeLists.txt AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/params_${fam})
    list(APPEND WETBED_FUZZ_FAMILIES ${fam})
  endif()
endforeach()
set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus)
# `cmake --build --preset fuzz` builds this: the libFuzzer binaries and what they load,
# not the CLI or the replay binaries.
if(WETBED_FUZZ)
  add_custom_target(fuzz_targets)
endif()

function(wetbed_fuzz_target name source corpus_dir family)
  foreach(kind replay fuzz)
    if(kind STREQUAL fuzz AND NOT WETBED_FUZZ)
      continue()
    endif()
    set(t ${kind}_${name})
    if(kind STREQUAL replay)
      add_executable(${t} ${source} replay_main.cpp)
    else()
      add_executable(${t} ${source})
      target_link_options(${t} PRIVATE -fsanitize=fuzzer)
      add_dependencies(fuzz_targets ${t})
    endif()
    target_link_libraries(${t} PRIVATE wetbed wetbed_warnings)
    target_compile_definitions(${t} PRIVATE WETBED_FUZZ_PLUGIN_DIR="${WETBED_PLUGIN_OUTPUT_DIR}"
                                            WETBED_FUZZ_FAMILY="${family}")
    add_dependencies(${t} wetbed_plugins)
    if(kind STREQUAL replay)
      add_test(NAME fuzz_replay.${name} COMMAND ${t} ${corpus_dir})
      set_tests_properties(fuzz_replay.${name} PROPERTIES LABELS unit TIMEOUT 120)
    else()
      set(work ${CMAKE_CURRENT_BINARY_DIR}/found/${name})
      file(MAKE_DIRECTORY ${work})
      add_test(NAME fuzz.${name}
               COMMAND ${t} -max_total_time=${WETBED_FUZZ_SECONDS} -timeout=10 -rss_limit_mb=2048
                       -print_final_stats=1 ${work} ${corpus_dir})
      math(EXPR limit "${WETBED_FUZZ_SECONDS} * 2 + 60")
      set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT ${limit})
    endif()
  endforeach()
endfunction()

wetbed_fuzz_target(scene fuzz_scene.cpp ${corpus}/scene "")
foreach(fam ${WETBED_FUZZ_FAMILIES})
  wetbed_fuzz_target(params_${fam} fuzz_params.cpp ${corpus}/params_${fam} ${fam})
endforeach()

# The checkpoint reader (fuzz_checkpoint.cpp), from the valid checkpoints of
# tests/data/fuzz_checkpoint/corpus (make_corpus.sh writes them): the replay and, in
# every build, the self-contained mutation fuzzer mutate_main.cpp, a short fixed run in
# the default suite and a long one behind the label "long".
set(ckpt_corpus ${PROJECT_SOURCE_DIR}/tests/data/fuzz_checkpoint/corpus)
wetbed_fuzz_target(checkpoint fuzz_checkpoint.cpp ${ckpt_corpus} "")
foreach(t replay_checkpoint fuzz_checkpoint)
  if(TARGET ${t})
    target_link_libraries(${t} PRIVATE spdlog::spdlog)  # the target silences the log
  endif()
endforeach()
add_executable(mutate_checkpoint fuzz_checkpoint.cpp mutate_main.cpp)
target_link_libraries(mutate_checkpoint PRIVATE wetbed wetbed_warnings spdlog::spdlog)
add_dependencies(mutate_checkpoint wetbed_plugins)
add_test(NAME fuzz_mutate.checkpoint COMMAND mutate_checkpoint ${ckpt_corpus} 400 1)
set_tests_properties(fuzz_mutate.checkpoint PROPERTIES LABELS unit TIMEOUT 300)
set(WETBED_FUZZ_CHECKPOINT_LONG 50000 CACHE STRING "Mutated checkpoints of the long fuzz_mutate run")
add_test(NAME fuzz_mutate.checkpoint_long COMMAND mutate_checkpoint ${ckpt_corpus} ${WETBED_FUZZ_CHECKPOINT_LONG} 2)
set_tests_properties(fuzz_mutate.checkpoint_long PROPERTIES LABELS long TIMEOUT 7200)

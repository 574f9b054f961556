# One fuzz target per input format the command line reads (docs/fuzzing.md). With
# PRIMGRASP_FUZZ (clang) each links libFuzzer; otherwise each links replay_main.cc, and a test
# replays its seed corpus (corpus/<target>/) and the inputs long runs found (regressions/<target>/).
set(PRIMGRASP_FUZZ_TARGETS cloud_pcd cloud_ply mesh_ply scene_yaml hand_folder arm_yaml
    grasps_json contacts_json batch_manifest batch_summary obstacles_bt)
set(_all "")
foreach(t IN LISTS PRIMGRASP_FUZZ_TARGETS)
  if(PRIMGRASP_FUZZ)
    add_executable(fuzz_${t} ${t}_fuzz.cc)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(fuzz_${t} ${t}_fuzz.cc replay_main.cc)
  endif()
  target_include_directories(fuzz_${t} PRIVATE ${PRIMGRASP_SOURCE_ROOT})
  target_link_libraries(fuzz_${t} PRIVATE primgrasp_pipeline)
  list(APPEND _all fuzz_${t})
  if(PRIMGRASP_BUILD_TESTS)
    set(_inputs ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t})
    if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${t})
      list(APPEND _inputs ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${t})
    endif()
    if(PRIMGRASP_FUZZ)
      # libFuzzer runs every input of the folders once and stops (-runs=0), under the limits of a
      # long run (scripts/fuzz.sh).
      add_test(NAME fuzz.${t} COMMAND fuzz_${t} -runs=0 -timeout=10 -rss_limit_mb=2048
                                      -malloc_limit_mb=2048 ${_inputs})
    else()
      add_test(NAME fuzz.${t} COMMAND fuzz_${t} ${_inputs})
    endif()
    set_tests_properties(fuzz.${t} PROPERTIES LABELS fuzz TIMEOUT 600)
  endif()
endforeach()
add_custom_target(fuzz_targets DEPENDS ${_all})

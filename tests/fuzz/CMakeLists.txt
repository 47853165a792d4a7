# Fuzz targets, one per input format (docs/testing.md). Every build links them to replay_main.cpp
# and replays the corpus once (ctest label fuzz): the seeds under corpus/<target>, the findings
# kept there, and the shipped experiments/. The fuzz preset (RCT_FUZZ: clang, ASan + UBSan +
# libFuzzer) links libFuzzer instead and adds fuzz_run_<target>, which fuzzes each target for
# RCT_FUZZ_SECONDS.
set(RCT_FUZZ_TARGETS experiment_file sweep_file calibration_file calibration_journal values_csv
                     run_config set_option csv_text sweep_shard sweep_manifest
                     robot_file path_file urdf_file)
set(RCT_FUZZ_SECONDS 60 CACHE STRING "Seconds each fuzz_run_<target> test fuzzes (fuzz preset)")

add_library(rct_fuzz_input STATIC fuzz_input.cpp)
target_link_libraries(rct_fuzz_input PUBLIC ${RCT_LIB})
target_compile_definitions(rct_fuzz_input
                           PRIVATE RCT_FUZZ_EXPERIMENTS_DIR="${CMAKE_SOURCE_DIR}/experiments")
if(NOT RCT_FUZZ)
  add_library(rct_fuzz_replay STATIC replay_main.cpp)
  target_link_libraries(rct_fuzz_replay PRIVATE rct_warnings)
endif()

math(EXPR fuzz_timeout "${RCT_FUZZ_SECONDS} + 600")
set(seeds ${CMAKE_SOURCE_DIR}/experiments ${CMAKE_SOURCE_DIR}/tests/data ${CMAKE_SOURCE_DIR}/robots
          ${CMAKE_SOURCE_DIR}/paths)
foreach(t IN LISTS RCT_FUZZ_TARGETS)
  add_executable(fuzz_${t} ${t}_fuzz.cpp)
  target_link_libraries(fuzz_${t} PRIVATE rct_fuzz_input)
  set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t})
  if(RCT_FUZZ)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
    add_test(NAME fuzz_replay_${t} COMMAND fuzz_${t} -runs=0 ${corpus} ${seeds})
    # New inputs go to the build tree and findings beside them; add a finding to corpus/<t> once
    # it is fixed.
    set(found ${CMAKE_CURRENT_BINARY_DIR}/found/${t})
    file(MAKE_DIRECTORY ${found})
    add_test(NAME fuzz_run_${t}
             COMMAND fuzz_${t} -max_total_time=${RCT_FUZZ_SECONDS} -timeout=10 -rss_limit_mb=2048
                     -artifact_prefix=${found}/ -print_final_stats=1 ${found} ${corpus} ${seeds})
    set_tests_properties(fuzz_run_${t} PROPERTIES LABELS "fuzz;fuzz_run"
                                                   TIMEOUT ${fuzz_timeout} DEPENDS fuzz_replay_${t})
  else()
    target_link_libraries(fuzz_${t} PRIVATE rct_fuzz_replay)
    add_test(NAME fuzz_replay_${t} COMMAND fuzz_${t} ${corpus} ${seeds})
  endif()
  set_tests_properties(fuzz_replay_${t} PROPERTIES LABELS fuzz)
endforeach()

include(GoogleTest)

# Every suite but the allocation counter (a binary of its own) and the fuzz targets; a suite lives
# at the path of what it tests (tests/<folder>/ mirrors src/rct/<folder>/).
file(GLOB_RECURSE RCT_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
list(FILTER RCT_TEST_SOURCES EXCLUDE REGEX "^${CMAKE_CURRENT_SOURCE_DIR}/(allocation|fuzz)/")
list(FILTER RCT_TEST_SOURCES EXCLUDE REGEX "/kdl_dynamics_test\\.cpp$")
add_executable(rct_tests ${RCT_TEST_SOURCES})
target_link_libraries(rct_tests PRIVATE ${RCT_LIB} GTest::gtest_main nlohmann_json::nlohmann_json)
target_include_directories(rct_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(rct_tests PRIVATE RCT_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
                                             RCT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(rct_tests DISCOVERY_TIMEOUT 60)

# Every shipped arm's dynamics against Orocos KDL, a test-only dependency (install-deps.sh installs
# liborocos-kdl-dev): a binary of its own where CMake finds it; without it the test skips, except
# under CI=true.
# kdl_parser is found by its library and header: its CMake package pulls in ROS 2's ament tooling.
find_package(orocos_kdl QUIET)
find_library(RCT_KDL_PARSER_LIBRARY kdl_parser)
find_path(RCT_KDL_PARSER_INCLUDE_DIR kdl_parser/kdl_parser.hpp)
if(orocos_kdl_FOUND AND RCT_KDL_PARSER_LIBRARY AND RCT_KDL_PARSER_INCLUDE_DIR)
  add_executable(rct_kdl_tests robot_file/kdl_dynamics_test.cpp)
  target_link_libraries(rct_kdl_tests PRIVATE ${RCT_LIB} GTest::gtest_main ${orocos_kdl_LIBRARIES}
                                              ${RCT_KDL_PARSER_LIBRARY})
  target_include_directories(rct_kdl_tests PRIVATE ${orocos_kdl_INCLUDE_DIRS}
                                                   ${RCT_KDL_PARSER_INCLUDE_DIR})
  target_compile_definitions(rct_kdl_tests PRIVATE RCT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  gtest_discover_tests(rct_kdl_tests DISCOVERY_TIMEOUT 60)
else()
  add_test(NAME kdl_dynamics
           COMMAND bash -c "echo 'Orocos KDL or kdl_parser not found (scripts/install-deps.sh installs liborocos-kdl-dev and libkdl-parser-dev)'; [ \"$CI\" = true ] && exit 1; exit 77")
  set_tests_properties(kdl_dynamics PROPERTIES SKIP_RETURN_CODE 77)
endif()

# Command-line behaviour: exit codes, one-line errors, no partial files.
add_test(NAME cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:rct_cli>
                          ${CMAKE_SOURCE_DIR})
set_tests_properties(cli PROPERTIES LABELS cli)

# Progress lines: whole lines in logs, one rewritten line on a terminal.
add_test(NAME progress COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/progress_test.sh
                               $<TARGET_FILE:rct_cli> ${CMAKE_SOURCE_DIR})
set_tests_properties(progress PROPERTIES LABELS cli)

# Allocation counting replaces malloc and its kin for the whole process: a binary of its own.
add_executable(rct_alloc_tests allocation/per_sample_allocation_test.cpp)
target_link_libraries(rct_alloc_tests PRIVATE ${RCT_LIB} GTest::gtest_main)
target_include_directories(rct_alloc_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(rct_alloc_tests PRIVATE RCT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
gtest_discover_tests(rct_alloc_tests DISCOVERY_TIMEOUT 60)

# Sweeps as real processes: SIGKILL/SIGINT and resume, shards, merge, Slurm scripts.
add_test(NAME sweep_cli COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sweep_cli_test.sh
                                $<TARGET_FILE:rct_cli> ${CMAKE_SOURCE_DIR})
set_tests_properties(sweep_cli PROPERTIES LABELS cli)

# A real single-node Slurm runs the emitted job array (needs install-deps.sh --with-slurm; skipped
# without it, except under CI=true).
add_test(NAME slurm COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_test.sh $<TARGET_FILE:rct_cli>
                            ${CMAKE_SOURCE_DIR})
set_tests_properties(slurm PROPERTIES LABELS slurm SKIP_RETURN_CODE 77 TIMEOUT 900)

# The studies' quick variants through rct sweep and rct report.
add_test(NAME studies_quick COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/studies_quick_test.sh
                                    $<TARGET_FILE:rct_cli> ${CMAKE_SOURCE_DIR})
set_tests_properties(studies_quick PROPERTIES LABELS studies)

# Every writer against a full or failing disk (ENOSPC, EIO, short writes, fsync and rename
# failing, a read-only file system), injected into the real binary by an LD_PRELOAD shim.
add_library(rct_fault_inject MODULE fault/fault_inject.cpp)
target_link_libraries(rct_fault_inject PRIVATE ${CMAKE_DL_LIBS})
add_test(NAME fault_injection
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/fault/fault_test.py $<TARGET_FILE:rct_cli>
                 $<TARGET_FILE:rct_fault_inject> ${CMAKE_CURRENT_BINARY_DIR}/fault_work)
set_tests_properties(fault_injection PROPERTIES LABELS "cli;reliability" TIMEOUT 600)

# The folders' layers (src/rct/README.md): no include climbs a layer; long files are named.
add_test(NAME layering COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/layering_test.py
                                ${CMAKE_SOURCE_DIR})

# clang-format (install-deps.sh installs it; skipped without it, except under CI=true).
add_test(NAME format COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/format_test.sh ${CMAKE_SOURCE_DIR})
set_tests_properties(format PROPERTIES SKIP_RETURN_CODE 77)

# The Python module (tests/python: pytest and the getting-started notebook); skipped when the
# module was not built, except under CI=true.
add_test(NAME python COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/python_test.sh ${CMAKE_BINARY_DIR}
                             ${CMAKE_SOURCE_DIR} $<TARGET_FILE:rct_cli> "${RCT_BUILD_PYTHON}"
                             "${Python_EXECUTABLE}")
set_tests_properties(python PROPERTIES LABELS python SKIP_RETURN_CODE 77 TIMEOUT 900)

# Both shipped calibration stages' --quick variants through rct calibrate.
add_test(NAME calibrate_quick COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/calibrate_quick_test.sh
                                      $<TARGET_FILE:rct_cli> ${CMAKE_SOURCE_DIR})
set_tests_properties(calibrate_quick PROPERTIES LABELS cli)

# The committed closed-form dynamics against their generator (python3-sympy; skipped without it,
# except under CI=true).
add_test(NAME generated_dynamics COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/generated_dynamics_test.sh
                                         ${CMAKE_SOURCE_DIR})
set_tests_properties(generated_dynamics PROPERTIES SKIP_RETURN_CODE 77)

# scripts/check-results.py, which CI uses to compare regenerated results with the committed ones.
add_test(NAME check_results COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_results_test.sh
                                    ${CMAKE_SOURCE_DIR})
set_tests_properties(check_results PROPERTIES LABELS cli)

# One fuzz target per input format; every build replays the corpus (label fuzz).
add_subdirectory(fuzz)

add_executable(rct_bench bench_main.cpp)
target_link_libraries(rct_bench PRIVATE ${RCT_LIB} benchmark::benchmark)
target_compile_definitions(rct_bench PRIVATE RCT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
# The shipped arms' circles, as the tests run them (tests/shipped_arm_tasks.hpp).
target_include_directories(rct_bench PRIVATE ${CMAKE_SOURCE_DIR}/tests)

add_executable(rct_bench bench_main.cpp)
target_link_libraries(rct_bench PRIVATE ${RCT_LIB} benchmark::benchmark)
target_compile_definitions(rct_bench PRIVATE RCT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

add_executable(rct_bench bench_main.cpp)
target_link_libraries(rct_bench PRIVATE rct benchmark::benchmark)

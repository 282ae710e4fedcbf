# Timings (Google Benchmark). Not tests: run them by hand, see README "Speed".
add_executable(smclab_bench bench_simulate.cpp)
target_link_libraries(smclab_bench PRIVATE smclab benchmark::benchmark)

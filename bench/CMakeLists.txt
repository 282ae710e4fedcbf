# Timings (Google Benchmark). Not tests: run them by hand, see docs/speed.md.
add_executable(smclab_bench bench_simulate.cpp)
target_link_libraries(smclab_bench PRIVATE smclab benchmark::benchmark)
add_executable(smclab_bench_tune bench_tune.cpp)
target_link_libraries(smclab_bench_tune PRIVATE smclab benchmark::benchmark)
add_executable(smclab_bench_dynamics bench_dynamics.cpp)
target_link_libraries(smclab_bench_dynamics PRIVATE smclab benchmark::benchmark)
add_executable(smclab_tune_floor tune_floor.cpp)
target_link_libraries(smclab_tune_floor PRIVATE smclab benchmark::benchmark)

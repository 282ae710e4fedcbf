# libFuzzer targets on the parsers that read user files: the INI configuration (with its
# includes and typed getters), the mass-profile table, the tuning checkpoint and the bench suite. Built with clang and
# -DSMCLAB_FUZZ=ON (.ci/fuzz); each runs from fuzz/corpus/<target>/.
foreach(target fuzz_config fuzz_mass_table fuzz_checkpoint fuzz_bench_suite)
  add_executable(${target} ${target}.cpp)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
target_link_libraries(fuzz_config PRIVATE smclab_core)
target_link_libraries(fuzz_mass_table PRIVATE smclab_plant)
target_link_libraries(fuzz_checkpoint PRIVATE smclab_exp)
target_link_libraries(fuzz_bench_suite PRIVATE smclab_exp)

# libFuzzer targets on the two parsers that read user files: the INI configuration (with its
# includes and typed getters) and the mass-profile table. Built with clang and
# -DSMCLAB_FUZZ=ON (.ci/fuzz); each runs from fuzz/corpus/<target>/.
foreach(target fuzz_config fuzz_mass_table)
  add_executable(${target} ${target}.cpp)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
target_link_libraries(fuzz_config PRIVATE smclab_core)
target_link_libraries(fuzz_mass_table PRIVATE smclab_plant)

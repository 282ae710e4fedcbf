# libFuzzer targets on the parsers that read user files: the INI configuration (with its
# includes and typed getters), the mass-profile table, the tuning checkpoint and the bench suite.
# With -DSMCLAB_FUZZ=ON (clang, .ci/fuzz) each is a libFuzzer program run from
# fuzz/corpus/<target>/; in the sanitizer build (-DSMCLAB_SANITIZE=ON, .ci/sanitize) each entry
# point is linked with replay.cpp instead and ctest runs it over its corpus and seeded
# mutations of it (FuzzCorpus.<target>).
set(smclab_fuzz_targets config mass_table checkpoint bench_suite)
set(smclab_fuzz_lib_config smclab_core)
set(smclab_fuzz_lib_mass_table smclab_plant)
set(smclab_fuzz_lib_checkpoint smclab_exp)
set(smclab_fuzz_lib_bench_suite smclab_exp)
foreach(t IN LISTS smclab_fuzz_targets)
  if(SMCLAB_FUZZ)
    add_executable(fuzz_${t} fuzz_${t}.cpp)
    target_compile_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
    target_link_options(fuzz_${t} PRIVATE -fsanitize=fuzzer)
    target_link_libraries(fuzz_${t} PRIVATE ${smclab_fuzz_lib_${t}})
  else()
    add_executable(fuzz_replay_${t} fuzz_${t}.cpp replay.cpp)
    set_target_properties(fuzz_replay_${t} PROPERTIES UNITY_BUILD OFF)
    target_link_libraries(fuzz_replay_${t} PRIVATE ${smclab_fuzz_lib_${t}})
    # 2000 mutations of each corpus file, seed 1: seconds under the sanitizers.
    add_test(NAME FuzzCorpus.${t}
             COMMAND fuzz_replay_${t} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t} 2000 1
             WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    set_tests_properties(FuzzCorpus.${t} PROPERTIES TIMEOUT 300)
  endif()
endforeach()

# smclab_module(<name> SOURCES ... DEPS ...): one static library per module, smclab_<name>.
function(smclab_module name)
  cmake_parse_arguments(M "" "" "SOURCES;DEPS" ${ARGN})
  add_library(smclab_${name} STATIC ${M_SOURCES})
  target_include_directories(smclab_${name} PUBLIC ${PROJECT_SOURCE_DIR}/include)
  target_link_libraries(smclab_${name} PUBLIC ${M_DEPS})
  # Position-independent (the Python module links these into a shared object) without paying
  # for it: with -fPIC a global function may be interposed at load time, so GCC will not inline
  # it across translation units even under LTO — the simulation ran 1.2x slower in the module
  # than in the executable (bench/python_sweep.py). Nothing interposes smclab's functions.
  set_target_properties(smclab_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_compile_options(smclab_${name} PRIVATE -fno-semantic-interposition)
endfunction()

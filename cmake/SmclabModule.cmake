# smclab_module(<name> SOURCES ... DEPS ...): one static library per module, smclab_<name>,
# installed and exported as smclab::smclab_<name> (SMCLAB_MODULES lists them, in order).
function(smclab_module name)
  set_property(GLOBAL APPEND PROPERTY SMCLAB_MODULES smclab_${name})
  cmake_parse_arguments(M "" "" "SOURCES;DEPS" ${ARGN})
  add_library(smclab_${name} STATIC ${M_SOURCES})
  target_include_directories(smclab_${name} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                                   $<INSTALL_INTERFACE:include>)
  target_link_libraries(smclab_${name} PUBLIC ${M_DEPS})
  # Position-independent (the Python module links these into a shared object) without paying
  # for it: with -fPIC a global function may be interposed at load time, so GCC will not inline
  # it across translation units even under LTO — the simulation ran 1.2x slower in the module
  # than in the executable (bench/python_sweep.py). Nothing interposes smclab's functions.
  set_target_properties(smclab_${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_compile_options(smclab_${name} PRIVATE -fno-semantic-interposition)
  # Fat LTO objects: machine code beside the LTO bytecode, so that a test binary can link the
  # modules without link-time optimisation (smclab_link_without_lto) while the command, the
  # Python module and the benchmarks get it.
  if(SMCLAB_IPO)
    target_compile_options(smclab_${name} PRIVATE -ffat-lto-objects)
  endif()
endfunction()

# smclab_link_without_lto(<target>): an executable that links the modules' machine code as
# compiled, without link-time optimisation. For the test binaries: a whole-library LTO link of
# smclab_tests took 2 of CI's 8 build minutes on 2 cores; the outputs are the same bytes
# either way (no -ffast-math, no FMA contraction without -march: CMakeLists.txt), and the
# timings that LTO is for are measured by bench/, which keeps it.
function(smclab_link_without_lto target)
  if(SMCLAB_IPO)
    set_target_properties(${target} PROPERTIES INTERPROCEDURAL_OPTIMIZATION OFF)
    target_link_options(${target} PRIVATE -fno-lto)
  endif()
endfunction()

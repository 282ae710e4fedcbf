# ctest Install.OutsideProject: `cmake --install` into a temporary prefix, then a CMake project
# outside the tree (tests/install/) found with find_package(smclab), built, and run with the
# installed data alone (SMCLAB_DATA_DIR, so the source tree cannot be what it reads). Its
# metrics.json must be the installed command's, byte for byte.
# cmake -DBUILD=<build dir> -DSOURCE=<source dir> -DWORK=<scratch dir> -DGENERATOR=<gen> -P ...
function(run)
  execute_process(COMMAND ${ARGV} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGV}\n${out}\n${err}")
  endif()
  set(run_output "${out}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
set(prefix ${WORK}/prefix)
run(${CMAKE_COMMAND} --install ${BUILD} --prefix ${prefix})
foreach(f lib/cmake/smclab/smclabConfig.cmake include/smclab/exp/run.hpp
          share/smclab/data/bench_suite.csv share/smclab/plots/plot_bench.py bin/smclab)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "not installed: ${f}")
  endif()
endforeach()
# Internal headers stay beside their sources.
if(EXISTS ${prefix}/include/smclab/sim/cvode_handles.hpp)
  message(FATAL_ERROR "an internal header was installed: sim/cvode_handles.hpp")
endif()
run(${CMAKE_COMMAND} -S ${SOURCE}/tests/install -B ${WORK}/build -G ${GENERATOR}
    -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH=${prefix})
run(${CMAKE_COMMAND} --build ${WORK}/build)
set(data ${prefix}/share/smclab)
run(${CMAKE_COMMAND} -E chdir ${WORK} ${CMAKE_COMMAND} -E env SMCLAB_DATA_DIR=${data}
    ${WORK}/build/smclab_outside ${WORK}/outside.json)
message(STATUS "outside project: ${run_output}")
if(NOT run_output MATCHES "^ok=1 rms1=[0-9.e-]+ data=${data}/data/mass_profile_default.csv")
  message(FATAL_ERROR "the outside project did not run on the installed data: ${run_output}")
endif()
run(${CMAKE_COMMAND} -E chdir ${WORK} ${CMAKE_COMMAND} -E env SMCLAB_DATA_DIR=${data}
    ${prefix}/bin/smclab simulate --controller nnbsmc --set sim.T=1 --out ${WORK}/cmd --quiet)
file(READ ${WORK}/outside.json a)
file(READ ${WORK}/cmd/metrics.json b)
if(NOT a STREQUAL b)
  message(FATAL_ERROR "the outside project's metrics.json differs from the installed command's")
endif()
file(REMOVE_RECURSE ${WORK})

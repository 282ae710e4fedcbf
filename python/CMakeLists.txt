# The Python package (docs/python.md): smclab/ (the documented API, pure Python) and _core (the
# C++ library through pybind11), laid out in the build tree as build/python/smclab/ so that
# PYTHONPATH=build/python finds it, and installed by cmake --install into Python's site folder.
pybind11_add_module(smclab_python module.cpp bridge.cpp views.cpp robot.cpp law.cpp loop.cpp problem.cpp)
set_target_properties(smclab_python PROPERTIES OUTPUT_NAME _core
                      LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python/smclab)
target_link_libraries(smclab_python PRIVATE smclab)
# The package's modules, one per job (__init__: the calls; _util, _result, _laws, _loop, _load).
set(SMCLAB_PYTHON_FILES __init__.py _util.py _result.py _laws.py _loop.py _load.py)
foreach(f IN LISTS SMCLAB_PYTHON_FILES)
  configure_file(smclab/${f} ${PROJECT_BINARY_DIR}/python/smclab/${f} COPYONLY)
endforeach()

# Debian's layout for a package installed under a prefix: <prefix>/lib/python3/dist-packages.
set(SMCLAB_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE STRING
    "Where cmake --install puts the smclab package, relative to the prefix")
install(TARGETS smclab_python LIBRARY DESTINATION ${SMCLAB_PYTHON_INSTALL_DIR}/smclab)
list(TRANSFORM SMCLAB_PYTHON_FILES PREPEND smclab/ OUTPUT_VARIABLE smclab_python_sources)
install(FILES ${smclab_python_sources} DESTINATION ${SMCLAB_PYTHON_INSTALL_DIR}/smclab)

if(SMCLAB_BUILD_TESTS)
  add_test(NAME Python.Tests
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(Python.Tests PROPERTIES
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;SMCLAB_BINARY=$<TARGET_FILE:smclab_cli>;SMCLAB_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    TIMEOUT 600 COST 80)  # started early under ctest -j (tests/CMakeLists.txt, Viewer.Browser)
  # The example notebook, executed so that it cannot rot (Debian python3-nbconvert and
  # python3-ipykernel; skipped when they are missing).
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import nbconvert, ipykernel"
                  RESULT_VARIABLE smclab_nbconvert_missing OUTPUT_QUIET ERROR_QUIET)
  if(smclab_nbconvert_missing EQUAL 0)
    # quickstart; your own law in Python, tuned and benchmarked; the loop in solve_ivp; task
    # space on the Panda with the animation (task_space is committed executed, with its outputs).
    foreach(smclab_notebook quickstart own_law closed_loop task_space)
      set(smclab_test Python.Notebook.${smclab_notebook})
      if(smclab_notebook STREQUAL "quickstart")
        set(smclab_test Python.Notebook)
      endif()
      add_test(NAME ${smclab_test}
               COMMAND ${Python3_EXECUTABLE} -m nbconvert --to notebook --execute
                       --ExecutePreprocessor.timeout=600
                       --output-dir ${PROJECT_BINARY_DIR}/examples
                       ${PROJECT_SOURCE_DIR}/examples/${smclab_notebook}.ipynb
               WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
      set_tests_properties(${smclab_test} PROPERTIES
        ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYDEVD_DISABLE_FILE_VALIDATION=1"
        TIMEOUT 600 COST 50)
    endforeach()
  else()
    message(STATUS "smclab: examples/quickstart.ipynb not tested (needs python3-nbconvert, "
                   "python3-ipykernel)")
  endif()
endif()

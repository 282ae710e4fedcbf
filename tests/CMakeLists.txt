find_package(GTest REQUIRED)
include(GoogleTest)

# One test binary for the library, one file per unit.
add_executable(smclab_tests
  core/config_test.cpp core/switching_test.cpp core/csv_test.cpp core/gene_test.cpp
  plant/two_link_arm_test.cpp plant/mass_profile_test.cpp plant/disturbance_test.cpp
  plant/reference_test.cpp plant/robot_test.cpp plant/urdf_test.cpp
  plant/kinematics_test.cpp plant/cartesian_reference_test.cpp
  control/rbf_network_test.cpp control/surface_test.cpp control/controller_contract_test.cpp
  control/unused_keys_test.cpp control/law_registry_test.cpp control/super_twisting_law.cpp
  control/task_space_law_test.cpp
  sim/simulate_test.cpp sim/discontinuity_test.cpp sim/integrator_test.cpp
  sim/filippov_test.cpp sim/actuator_test.cpp sim/arm_loop_test.cpp sim/task_space_test.cpp
 sim/joint_stops_test.cpp
  metrics/metrics_test.cpp
  tune/ga_test.cpp tune/nsga2_test.cpp
  exp/run_test.cpp exp/tuning_test.cpp exp/reproduction_test.cpp exp/workprec_test.cpp
  exp/bench_test.cpp exp/pareto_test.cpp exp/tune_request_test.cpp exp/animation_test.cpp)
target_link_libraries(smclab_tests PRIVATE smclab GTest::gtest_main)
if(SMCLAB_VIEWER)  # the page's test needs the bundled viewer (viewer/CMakeLists.txt)
  target_compile_definitions(smclab_tests PRIVATE SMCLAB_TEST_VIEWER)
endif()
smclab_link_without_lto(smclab_tests)
target_include_directories(smclab_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_definitions(smclab_tests PRIVATE SMCLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(smclab_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# The test binaries as unity builds (16 test files per compilation, Eigen's and GoogleTest's
# templates instantiated once per batch): their 35 files were a third of a clean build's
# compile time. Off for quicker rebuilds of one edited test: -DSMCLAB_UNITY_TESTS=OFF.
option(SMCLAB_UNITY_TESTS "Compile the test binaries as unity builds" ON)
if(SMCLAB_UNITY_TESTS)
  set_target_properties(smclab_tests PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 16)
endif()

# No allocation in the RHS or per step: every allocation of this binary is counted (operator new
# replaced in the test, malloc/calloc/realloc wrapped at link time).
add_executable(smclab_alloc_tests sim/allocation_test.cpp)
target_link_libraries(smclab_alloc_tests PRIVATE smclab GTest::gtest_main)
smclab_link_without_lto(smclab_alloc_tests)
target_link_options(smclab_alloc_tests PRIVATE -Wl,--wrap=malloc -Wl,--wrap=calloc
                    -Wl,--wrap=realloc)
gtest_discover_tests(smclab_alloc_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# The command line, end to end: exit codes, messages, files written or not.
add_executable(smclab_cli_tests cli/cli_test.cpp cli/bad_input_test.cpp cli/studies_cli_test.cpp
                                cli/reliability_test.cpp cli/urdf_cli_test.cpp
                                cli/hostile_matrix_test.cpp cli/animate_cli_test.cpp)
target_link_libraries(smclab_cli_tests PRIVATE GTest::gtest_main)
smclab_link_without_lto(smclab_cli_tests)
target_compile_definitions(smclab_cli_tests PRIVATE
  SMCLAB_BINARY="$<TARGET_FILE:smclab_cli>" SMCLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(smclab_cli_tests smclab_cli)
if(SMCLAB_UNITY_TESTS)
  set_target_properties(smclab_cli_tests PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 16)
endif()
gtest_discover_tests(smclab_cli_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
if(SMCLAB_VIEWER)
  target_compile_definitions(smclab_cli_tests PRIVATE SMCLAB_TEST_VIEWER)
endif()

# The page of smclab animate in a real browser: headless Chromium (Debian's chromium, installed
# by .ci/install-deps) driven by playwright-core (viewer/package.json). Not in the sanitizer
# build: the page is the same bytes, and the C++ that writes it is tested there
# (exp/animation_test.cpp, cli/animate_cli_test.cpp).
if(SMCLAB_VIEWER AND NOT SMCLAB_SANITIZE)
  add_test(NAME Viewer.Browser
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/viewer/run_browser_test.sh
                   $<TARGET_FILE:smclab_cli> ${CMAKE_CURRENT_BINARY_DIR}/viewer_browser)
  # COST: the long tests that are not GoogleTest cases start first under ctest -j, beside the
  # short ones, instead of last (a fresh build has no timings to order them by).
  set_tests_properties(Viewer.Browser PROPERTIES TIMEOUT 180 COST 90)
endif()

# The installed library, linked by a CMake project outside the tree (tests/install/). Not in the
# sanitizer build: its archives need the sanitizers' runtime, which an outside project does not
# link.
if(NOT SMCLAB_SANITIZE)
  add_test(NAME Install.OutsideProject
           COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DSOURCE=${PROJECT_SOURCE_DIR}
                   -DWORK=${PROJECT_BINARY_DIR}/install_test -DGENERATOR=${CMAKE_GENERATOR}
                   -P ${PROJECT_SOURCE_DIR}/tests/install_test.cmake)
  set_tests_properties(Install.OutsideProject PROPERTIES TIMEOUT 600 COST 100)
endif()

# Modules depend one way; an include that points backwards fails this test.
add_test(NAME layering COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR}
         -P ${PROJECT_SOURCE_DIR}/tests/layering_test.cmake)

# smclab across MPI ranks (mpirun -np 2 on loopback), when built with MPI.
if(SMCLAB_HAVE_MPI AND MPIEXEC_EXECUTABLE)
  add_executable(smclab_mpi_tests mpi/mpi_test.cpp)
  target_link_libraries(smclab_mpi_tests PRIVATE GTest::gtest_main)
  smclab_link_without_lto(smclab_mpi_tests)
  target_compile_definitions(smclab_mpi_tests PRIVATE
    SMCLAB_BINARY="$<TARGET_FILE:smclab_cli>" SMCLAB_MPIRUN="${MPIEXEC_EXECUTABLE}"
    SMCLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(smclab_mpi_tests smclab_cli)
  # RUN_SERIAL: each case starts two ranks; next to other tests they would oversubscribe 2 cores.
  gtest_discover_tests(smclab_mpi_tests DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)
endif()

# The house rules a reader feels: no function in src/ or python/ over 120 lines, no file in src/
# over 600 (tools/house.py names each offender).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME house COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/house.py
           ${PROJECT_SOURCE_DIR})
  # The house rules' own measure, on fixtures it once misread (brace initialisers, = {}).
  add_test(NAME house.Fixtures COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/house_test.py)
  # Every page and section the code and the docs cite exists (tools/doc_refs.py), and the
  # checker finds what is broken (its fixtures).
  add_test(NAME docs.References COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/doc_refs.py
           ${PROJECT_SOURCE_DIR})
  add_test(NAME docs.References.Fixtures
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tools/doc_refs_test.py)
endif()

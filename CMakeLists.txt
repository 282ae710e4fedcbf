cmake_minimum_required(VERSION 3.20)
project(smclab VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SMCLAB_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SMCLAB_BUILD_BENCH "Build the Google Benchmark timings" ON)
option(SMCLAB_SANITIZE "Build everything with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(SMCLAB_FUZZ "Build the libFuzzer targets in fuzz/ (needs clang)" OFF)

# SUNDIALS: the optimised build of .ci/build-sundials (.deps/sundials, static) when present, else
# the system package, which Debian builds without optimisation (docs/speed.md: 0.6x the time).
set(SMCLAB_SUNDIALS_COMPONENTS cvode arkode nvecserial sunmatrixdense sunlinsoldense)
set(SMCLAB_SUNDIALS_PREFIX "${PROJECT_SOURCE_DIR}/.deps/sundials" CACHE PATH
    "Where .ci/build-sundials installed the optimised SUNDIALS")
find_package(SUNDIALS 6.4 QUIET COMPONENTS ${SMCLAB_SUNDIALS_COMPONENTS}
             PATHS "${SMCLAB_SUNDIALS_PREFIX}" NO_DEFAULT_PATH)
if(SUNDIALS_FOUND)
  set(SMCLAB_SUNDIALS_KIND static)
  set(SMCLAB_SUNDIALS_OPTIMISED ON)
  message(STATUS "smclab: SUNDIALS ${SUNDIALS_VERSION} optimised build from ${SMCLAB_SUNDIALS_PREFIX}")
else()
  find_package(SUNDIALS 6 REQUIRED COMPONENTS ${SMCLAB_SUNDIALS_COMPONENTS})
  set(SMCLAB_SUNDIALS_KIND shared)
  set(SMCLAB_SUNDIALS_OPTIMISED OFF)
  message(WARNING "smclab: using the system SUNDIALS ${SUNDIALS_VERSION} (${SUNDIALS_DIR}), which "
                  "Debian builds without optimisation; run .ci/build-sundials for the optimised "
                  "build (about 20 s) and reconfigure")
endif()
set(SMCLAB_SUNDIALS_LIBS)
foreach(c IN LISTS SMCLAB_SUNDIALS_COMPONENTS)
  list(APPEND SMCLAB_SUNDIALS_LIBS SUNDIALS::${c}_${SMCLAB_SUNDIALS_KIND})
endforeach()
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(NLopt REQUIRED)
find_package(Boost 1.74 REQUIRED COMPONENTS program_options)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
# n-joint arms (docs/robots.md): Orocos KDL is the reference model, urdfdom reads URDF files
# (Debian liborocos-kdl-dev, liburdfdom-dev; not kdl_parser, which pulls in ROS 1).
find_package(orocos_kdl 1.4 REQUIRED)
find_package(urdfdom REQUIRED)

add_compile_options(-Wall -Wextra -Wpedantic)
# Link-time optimisation: the right-hand side crosses plant/, control/ and sim/ (a dozen small
# calls per evaluation); inlining them across modules takes ~0.85x the time (docs/speed.md) and
# leaves every output byte the same (no -ffast-math, no FMA contraction without -march).
option(SMCLAB_LTO "Link-time optimisation for optimised builds" ON)
if(SMCLAB_LTO AND NOT SMCLAB_SANITIZE AND NOT SMCLAB_FUZZ AND CMAKE_BUILD_TYPE MATCHES "Rel")
  include(CheckIPOSupported)
  check_ipo_supported(RESULT smclab_ipo_ok OUTPUT smclab_ipo_log LANGUAGES CXX)
  if(smclab_ipo_ok)
    set(CMAKE_INTERPROCEDURAL_OPTIMIZATION ON)
    set(SMCLAB_IPO ON)
  else()
    message(WARNING "smclab: link-time optimisation not supported here: ${smclab_ipo_log}")
  endif()
endif()
if(SMCLAB_SANITIZE OR SMCLAB_FUZZ)
  # Undefined behaviour is an error, not a warning that scrolls by (.ci/sanitize, .ci/fuzz).
  # UBSan's alignment, null and object-size checks are left out: they instrument every load and
  # store, which doubled the compile time of Eigen-heavy files, and what they find AddressSanitizer
  # reports too (a null or out-of-object access) or the CPU faults on (a misaligned SSE load).
  set(SMCLAB_SAN_FLAGS -fsanitize=address,undefined -fno-sanitize=alignment,null,object-size
                       -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  if(SMCLAB_FUZZ)
    if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
      message(FATAL_ERROR "SMCLAB_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++)")
    endif()
    list(APPEND SMCLAB_SAN_FLAGS -fsanitize=fuzzer-no-link)
  endif()
  add_compile_options(${SMCLAB_SAN_FLAGS})
  # Under AddressSanitizer Eigen stops trusting malloc's alignment and frees through its own
  # aligned allocator, which cannot free what the uninstrumented KDL library allocated (KDL's
  # solvers hold Eigen matrices; a heap-buffer-overflow in ~RobotKdl). glibc's and ASan's malloc
  # both align to 16 bytes on x86-64, which is what the flag asserts.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
  add_link_options(-fsanitize=address,undefined)
endif()
add_compile_definitions(SMCLAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                        SMCLAB_DATA_INSTALL_DIR="${CMAKE_INSTALL_PREFIX}/share/smclab"
                        SMCLAB_VIEWER_BUNDLE="${PROJECT_BINARY_DIR}/viewer/arm_viewer.js")

include(cmake/SmclabModule.cmake)

# Modules depend one way: core -> plant -> control -> sim -> metrics -> (tune -> exp) -> cli.
# tests/layering_test.cmake refuses an include that points backwards.
# The version (project()) and the commit this tree was configured at, compiled into
# src/core/version.cpp alone: --version, smclab.__version__, metrics.json, gains headers and
# histories (re-run cmake after a checkout to refresh the commit).
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                OUTPUT_VARIABLE SMCLAB_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE
                RESULT_VARIABLE smclab_git_failed ERROR_QUIET)
if(smclab_git_failed)
  set(SMCLAB_COMMIT "unknown")
endif()
set(SMCLAB_VERSION_DEFINES SMCLAB_VERSION="${PROJECT_VERSION}" SMCLAB_COMMIT="${SMCLAB_COMMIT}")
set_source_files_properties(src/core/version.cpp PROPERTIES COMPILE_DEFINITIONS
                            "${SMCLAB_VERSION_DEFINES}")
smclab_module(core
  SOURCES src/core/data_path.cpp src/core/config.cpp src/core/error.cpp src/core/switching.cpp src/core/csv.cpp
          src/core/atomic_file.cpp src/core/output_set.cpp src/core/gene.cpp src/core/limits.cpp src/core/parallel.cpp
          src/core/suggest.cpp src/core/version.cpp src/core/fields.cpp
  DEPS Eigen3::Eigen nlohmann_json::nlohmann_json Threads::Threads)
smclab_module(plant
  SOURCES src/plant/arm_params.cpp src/plant/two_link_arm.cpp src/plant/mass_profile.cpp
          src/plant/disturbance.cpp src/plant/reference.cpp src/plant/plant_config.cpp
          src/plant/manipulator.cpp src/plant/robot_model.cpp src/plant/robot_kinematics.cpp
          src/plant/robot_file.cpp src/plant/urdf_file.cpp src/plant/robot_kdl.cpp
          src/plant/cartesian_reference.cpp
  DEPS smclab_core ${orocos_kdl_LIBRARIES} urdfdom::urdfdom_model)
smclab_module(control
  SOURCES src/control/rbf_network.cpp src/control/surface.cpp src/control/controller.cpp
          src/control/nn_smc_controller.cpp src/control/baselines.cpp src/control/controller_spec.cpp
          src/control/presets.cpp src/control/gain_scale.cpp src/control/law.cpp src/control/laws.cpp
          src/control/task_space_law.cpp
  DEPS smclab_plant)
smclab_module(sim
  SOURCES src/sim/cvode_handles.cpp src/sim/integrator_cvode.cpp src/sim/integrator_odeint.cpp
          src/sim/integrator_arkode.cpp src/sim/integrator_auto.cpp
          src/sim/closed_loop.cpp src/sim/simulate.cpp src/sim/run_guards.cpp
          src/sim/sim_config.cpp src/sim/trajectory.cpp
  DEPS smclab_control ${SMCLAB_SUNDIALS_LIBS})
# Boost 1.74's uBLAS (rosenbrock4's state type) uses std::allocator::construct, removed in C++20;
# this one translation unit is compiled as C++17 (fixed upstream in Boost 1.75).
set_source_files_properties(src/sim/integrator_odeint.cpp PROPERTIES COMPILE_OPTIONS "-std=c++17")
smclab_module(metrics
  SOURCES src/metrics/metrics.cpp
  DEPS smclab_sim)

smclab_module(tune
  SOURCES src/tune/ga.cpp src/tune/relevance.cpp src/tune/nsga2.cpp src/tune/refine.cpp
          src/tune/cluster.cpp
  DEPS smclab_metrics NLopt::nlopt Threads::Threads)
# MPI (docs/cluster.md): on when found, off with -DSMCLAB_WITH_MPI=OFF; without it
# smclab is the same program for one process and refuses to be started for several.
option(SMCLAB_WITH_MPI "Build with MPI when it is found (tune and bench across ranks)" ON)
if(SMCLAB_WITH_MPI)
  enable_language(C)  # FindMPI probes the C API, which smclab calls from C++
  find_package(MPI COMPONENTS C)
endif()
if(SMCLAB_WITH_MPI AND MPI_C_FOUND)
  target_link_libraries(smclab_tune PUBLIC MPI::MPI_C)
  # The C API only: no MPI C++ bindings (deprecated, and a separate library in Open MPI).
  set_source_files_properties(src/tune/cluster.cpp PROPERTIES COMPILE_DEFINITIONS
                              "SMCLAB_HAVE_MPI;OMPI_SKIP_MPICXX;MPICH_SKIP_MPICXX")
  set(SMCLAB_HAVE_MPI ON)
  message(STATUS "smclab: MPI found (MPI ${MPI_C_VERSION}); mpirun -np K smclab tune|bench")
else()
  set(SMCLAB_HAVE_MPI OFF)
  message(STATUS "smclab: building without MPI")
endif()
smclab_module(exp
  SOURCES src/exp/run.cpp src/exp/loop_check.cpp src/exp/study_rows.cpp src/exp/plot_script.cpp src/exp/bench.cpp src/exp/bench_tables.cpp
          src/exp/bench_study.cpp src/exp/robot_study.cpp src/exp/animation.cpp
          src/exp/workprec.cpp
          src/exp/tuning/problem.cpp src/exp/tuning/scenario_sets.cpp
          src/exp/tuning/fingerprint.cpp src/exp/tuning/checkpoint.cpp
          src/exp/tuning/request.cpp src/exp/tuning/gains_file.cpp src/exp/tuning/campaign.cpp
          src/exp/tuning/ga_strategy.cpp src/exp/tuning/nsga2_strategy.cpp
          src/exp/reproduce/plan.cpp src/exp/reproduce/runs.cpp src/exp/reproduce/retune.cpp
          src/exp/reproduce/claims.cpp src/exp/reproduce/practical.cpp
          src/exp/reproduce/tables.cpp src/exp/reproduce/report.cpp
          src/exp/reproduce/reproduce.cpp
  DEPS smclab_tune nlohmann_json::nlohmann_json)

# The library users link: every module (smclab::smclab, here and installed).
add_library(smclab INTERFACE)
target_link_libraries(smclab INTERFACE smclab_exp)
add_library(smclab::smclab ALIAS smclab)

add_executable(smclab_cli src/cli/main.cpp src/cli/simulate_command.cpp src/cli/tune_args.cpp src/cli/tune_command.cpp
                          src/cli/reproduce_command.cpp src/cli/workprec_command.cpp
                          src/cli/bench_command.cpp src/cli/robot_command.cpp
                          src/cli/animate_command.cpp)
set_target_properties(smclab_cli PROPERTIES OUTPUT_NAME smclab)
target_link_libraries(smclab_cli PRIVATE smclab Boost::program_options)

# The arm viewer of `smclab animate` (viewer/: three.js from npm, bundled by esbuild).
add_subdirectory(viewer)


# Installed: the command, the library (its modules as static archives, exported as smclab::
# targets with smclabConfig.cmake, so that `find_package(smclab)` and `smclab::smclab` work
# from any CMake project: docs/architecture.md, "Linking smclab"), the public headers, and the
# data and plotting scripts a run finds under <prefix>/share/smclab (core::DataFile).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
get_property(smclab_modules GLOBAL PROPERTY SMCLAB_MODULES)
install(TARGETS smclab_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS smclab ${smclab_modules} EXPORT smclabTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/smclab DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(SMCLAB_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/smclab)
install(EXPORT smclabTargets NAMESPACE smclab:: DESTINATION ${SMCLAB_CMAKE_DIR})
# The optimised SUNDIALS the archives were built against goes with them (3.8 MB of static
# libraries with a relocatable config), so an installed smclab needs no source tree.
if(SMCLAB_SUNDIALS_KIND STREQUAL "static")
  install(DIRECTORY ${SMCLAB_SUNDIALS_PREFIX}/ DESTINATION ${CMAKE_INSTALL_LIBDIR}/smclab/sundials
          PATTERN "smclab-build-stamp" EXCLUDE)
endif()
configure_package_config_file(cmake/smclabConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/smclabConfig.cmake
                              INSTALL_DESTINATION ${SMCLAB_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/smclabConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/smclabConfig.cmake ${PROJECT_BINARY_DIR}/smclabConfigVersion.cmake
        DESTINATION ${SMCLAB_CMAKE_DIR})
# The data a run names as data/... (gains, scenarios, robots, mass tables, suites) and the
# figure scripts, found there by an installed smclab run from any folder.
install(DIRECTORY data DESTINATION share/smclab
        PATTERN "*.checkpoint.json" EXCLUDE PATTERN "*.lock" EXCLUDE
        PATTERN "reproduction" EXCLUDE PATTERN "benchmarks" EXCLUDE)
install(FILES experiments/figio.py experiments/plot_bench.py experiments/plot_paper.py
              experiments/plot_pareto.py experiments/plot_practical.py experiments/plot_run.py
              experiments/plot_workprec.py experiments/animate_arm.py
        DESTINATION share/smclab/plots)

if(SMCLAB_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# Python bindings (docs/python.md): on when pybind11 and Python's headers are found (Debian
# pybind11-dev, python3-dev; NumPy from python3-numpy at run time).
option(SMCLAB_PYTHON "Build the smclab Python package (pybind11)" ON)
if(SMCLAB_PYTHON AND NOT SMCLAB_FUZZ AND NOT SMCLAB_SANITIZE)
  # Debian's interpreter, whose NumPy and pytest come from python3-numpy/python3-pytest (a
  # pyenv or venv python3 earlier on PATH would have neither); -DPython3_EXECUTABLE overrides.
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module)
  find_package(pybind11 CONFIG QUIET)
  if(Python3_FOUND AND pybind11_FOUND)
    message(STATUS "smclab: Python package with pybind11 ${pybind11_VERSION} (build/python)")
    add_subdirectory(python)
  else()
    message(STATUS "smclab: no Python package (needs pybind11-dev and python3-dev)")
  endif()
endif()

# The fuzz targets: under libFuzzer with SMCLAB_FUZZ (clang), or replayed over their corpus and
# seeded mutations of it in the sanitizer build (fuzz/replay.cpp, run by ctest).
if(SMCLAB_FUZZ OR (SMCLAB_SANITIZE AND SMCLAB_BUILD_TESTS))
  add_subdirectory(fuzz)
endif()
if(SMCLAB_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

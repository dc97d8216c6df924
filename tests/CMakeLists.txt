# The test suite mirrors the source tree: one GoogleTest program per folder of tests/,
# each test registered with ctest on its own.
find_package(GTest REQUIRED)
include(GoogleTest)

# acausim_add_test(NAME [TIMEOUT seconds] SOURCES source...): one GoogleTest executable.
function(acausim_add_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT" "SOURCES" ${ARGN})
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 600)
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE acausim::acausim GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${ARG_TIMEOUT})
endfunction()

# ---- engine/ ----
acausim_add_test(test_engine_expr SOURCES engine/expr/test_expression.cpp engine/expr/test_differentiation.cpp engine/expr/test_gradient.cpp
                 engine/expr/test_node_search.cpp)
acausim_add_test(test_engine_model SOURCES engine/model/test_flatten.cpp engine/model/test_balance_check.cpp engine/model/test_drawing.cpp)
acausim_add_test(test_engine_structure SOURCES engine/structure/test_matching.cpp engine/structure/test_block_triangular.cpp)
acausim_add_test(test_engine_alias SOURCES engine/alias/test_alias_elimination.cpp)
acausim_add_test(test_engine_index SOURCES engine/index/test_pantelides.cpp engine/index/test_index_reduction.cpp
                                           engine/index/test_derivative_dependencies.cpp)
acausim_add_test(test_engine_compile SOURCES engine/compile/test_tape.cpp engine/compile/test_tape_specialization.cpp
                                             engine/compile/test_jacobian.cpp)
acausim_add_test(test_engine_selection SOURCES engine/selection/test_dummy_derivatives.cpp
                                               engine/selection/test_dummy_derivatives_sparse.cpp
                                               engine/selection/test_explicit_elimination.cpp)
acausim_add_test(test_engine_solve SOURCES engine/solve/test_simulation.cpp engine/solve/test_errors.cpp
                                           engine/solve/test_events.cpp engine/solve/test_integrator_session.cpp
                                           engine/solve/test_jacobian_assembly.cpp engine/solve/test_ode_integrators.cpp
                                           engine/solve/test_initialization.cpp engine/solve/test_sensitivities.cpp)
target_link_libraries(test_engine_solve PRIVATE Eigen3::Eigen)  # dense references in test_jacobian_assembly
acausim_add_test(test_engine_io SOURCES engine/io/test_mat_writer.cpp engine/io/test_atomic_file.cpp engine/io/test_linear_model_files.cpp
                 engine/io/test_json_writer.cpp engine/io/test_decimal_text.cpp)
# libmatio: the reference implementation the .mat writer and reader are checked against.
find_package(PkgConfig REQUIRED)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)
target_link_libraries(test_engine_io PRIVATE PkgConfig::MATIO)
acausim_add_test(test_engine_analysis SOURCES engine/analysis/test_linearization.cpp engine/analysis/test_dominant_period.cpp)

# ---- components/ ----
acausim_add_test(test_components_planar SOURCES components/planar/test_planar.cpp components/planar/test_contacts_stops.cpp
                                                components/planar/test_planar_drawing.cpp)
acausim_add_test(test_components_biped SOURCES components/biped/test_foot_contact.cpp)
acausim_add_test(test_components_control SOURCES components/control/test_blocks.cpp)
acausim_add_test(test_components_electrical SOURCES components/electrical/test_electrical.cpp)
acausim_add_test(test_components_equivalence SOURCES components/equivalence/test_dynamic_equivalence.cpp)

# ---- models/ ----
acausim_add_test(test_models SOURCES models/test_models.cpp models/test_equivalence_models.cpp
                                     models/test_capture_point_rimless.cpp models/test_pendulum_on_base.cpp
                                     models/test_flywheel_biped.cpp)
# Return maps and periodic gaits through `acausim gait` (closed form, a second formulation).
acausim_add_test(test_models_gait SOURCES models/test_gait.cpp)
acausim_add_test(test_models_four_mass_biped SOURCES models/test_four_mass_biped.cpp)
target_link_libraries(test_models_four_mass_biped PRIVATE Eigen3::Eigen)  # the test's own minimal-coordinate dynamics
# The 12-gait sweep (two threads, about a minute in Release on a loaded 2-core machine).
acausim_add_test(test_models_flywheel_biped_sweep TIMEOUT 300 SOURCES models/test_flywheel_biped_sweep.cpp)

# ---- testset/: the public DAE test set as acausim components (the problems are a library of
# their own so that bench/testset_bench.cpp runs the same definitions) ----
include(${CMAKE_CURRENT_SOURCE_DIR}/testset/sources.cmake)
acausim_add_test(test_testset SOURCES testset/test_testset.cpp)
target_link_libraries(test_testset PRIVATE acausim_testset_problems)

# ---- batch/ ----
acausim_add_test(test_batch_sweep SOURCES batch/test_sweep.cpp batch/test_sweep_robustness.cpp batch/test_spec_mutations.cpp)
# The kill-and-resume test SIGKILLs a separate sweep process.
add_dependencies(test_batch_sweep acausim)
target_compile_definitions(test_batch_sweep PRIVATE ACAUSIM_SWEEP_BINARY="$<TARGET_FILE:acausim>")
if(ACAUSIM_MPI)
  # The MPI mode of the sweep (batch/SweepMpi.h): runs `mpirun -n 3` on the acausim binary.
  acausim_add_test(test_batch_sweep_mpi SOURCES batch/test_sweep_mpi.cpp)
  add_dependencies(test_batch_sweep_mpi acausim acausim_mpi)
  target_compile_definitions(test_batch_sweep_mpi PRIVATE ACAUSIM_SWEEP_BINARY="$<TARGET_FILE:acausim>"
                                                          ACAUSIM_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()

# ---- bench/: the benchmark's hand-written references ----
acausim_add_test(test_bench_chain_reference SOURCES bench/test_chain_reference.cpp)
target_link_libraries(test_bench_chain_reference PRIVATE Eigen3::Eigen)

# ---- apps/ ----
acausim_add_test(test_apps_cli SOURCES apps/cli/test_command_line.cpp apps/cli/test_nothing_lost.cpp
                                       apps/cli/test_run_sensitivity.cpp)
# The memory-limit and loaded-library tests start the acausim program; the exit-code test
# reads the README.
add_dependencies(test_apps_cli acausim)
target_compile_definitions(test_apps_cli PRIVATE ACAUSIM_BINARY="$<TARGET_FILE:acausim>" ACAUSIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
acausim_add_test(test_apps_cli_linearize SOURCES apps/cli/test_linearize_command.cpp)
# The gait report (acausim gait --report), opened in headless Chromium where it is installed.
acausim_add_test(test_apps_cli_gait_report TIMEOUT 400 SOURCES apps/cli/test_gait_report.cpp)
acausim_add_test(test_apps_pictures SOURCES apps/pictures/test_pictures.cpp)
acausim_add_test(test_apps_picture_commands SOURCES apps/cli/test_picture_commands.cpp)
# Opens a run report in headless Chromium (skipped with a message where it is not installed).
acausim_add_test(test_apps_pictures_browser TIMEOUT 400 SOURCES apps/pictures/test_report_browser.cpp)
# Work-precision (issue 17): its command and cold runs execute the acausim program.
acausim_add_test(test_apps_workprecision SOURCES apps/workprecision/test_work_precision.cpp)
add_dependencies(test_apps_workprecision acausim)
target_compile_definitions(test_apps_workprecision PRIVATE ACAUSIM_BINARY="$<TARGET_FILE:acausim>")

# ---- examples/: the installed package, used as a user's project uses it ----
if(ACAUSIM_INSTALL AND ACAUSIM_BUILD_APPS)
  add_test(NAME InstalledPackage.ExampleBuildsAgainstItAndRunsThroughItsOwnCommandLine
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/examples/test_installed_example.sh ${PROJECT_BINARY_DIR}
                   ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/installed_example)
  set_tests_properties(InstalledPackage.ExampleBuildsAgainstItAndRunsThroughItsOwnCommandLine PROPERTIES TIMEOUT 600)
endif()

# ---- fuzz/: libFuzzer targets for the spec and command-line parsers (tests/fuzz), built
#      with clang when one that links -fsanitize=fuzzer is found (Debian: clang-14 and
#      libclang-rt-14-dev); each runs briefly as a test from the seeds. Longer runs:
#      build/fuzz/fuzz_spec_parser -max_total_time=600 CORPUS tests/fuzz/seeds/spec ----
# (Off by default in a sanitizer build: the fuzz targets are sanitized builds of their own.)
if(ACAUSIM_SANITIZE)
  set(fuzzDefault OFF)
else()
  set(fuzzDefault ON)
endif()
option(ACAUSIM_BUILD_FUZZ "Build the libFuzzer targets (needs clang with libFuzzer)" ${fuzzDefault})
if(ACAUSIM_BUILD_FUZZ)
  find_program(ACAUSIM_FUZZ_COMPILER NAMES clang++-14 clang++ DOC "clang++ for the libFuzzer targets")
  set(ACAUSIM_FUZZ_AVAILABLE FALSE)
  if(ACAUSIM_FUZZ_COMPILER)
    set(probe ${CMAKE_CURRENT_BINARY_DIR}/fuzz_probe.cpp)
    file(WRITE ${probe} "#include <cstddef>\n#include <cstdint>\nextern \"C\" int LLVMFuzzerTestOneInput(const std::uint8_t*, std::size_t) { return 0; }\n")
    execute_process(COMMAND ${ACAUSIM_FUZZ_COMPILER} -fsanitize=fuzzer ${probe} -o ${CMAKE_CURRENT_BINARY_DIR}/fuzz_probe
                    RESULT_VARIABLE probeResult OUTPUT_QUIET ERROR_QUIET)
    if(probeResult EQUAL 0)
      set(ACAUSIM_FUZZ_AVAILABLE TRUE)
    endif()
  endif()
  if(ACAUSIM_FUZZ_AVAILABLE)
    message(STATUS "acausim: libFuzzer targets on (${ACAUSIM_FUZZ_COMPILER})")
    include(ExternalProject)
    set(fuzzDir ${PROJECT_BINARY_DIR}/fuzz)
    ExternalProject_Add(acausim_fuzzers
      SOURCE_DIR ${CMAKE_CURRENT_SOURCE_DIR}/fuzz
      BINARY_DIR ${fuzzDir}
      CMAKE_ARGS -DCMAKE_CXX_COMPILER=${ACAUSIM_FUZZ_COMPILER} -DCMAKE_BUILD_TYPE=RelWithDebInfo
                 -DACAUSIM_SOURCE_DIR=${PROJECT_SOURCE_DIR} -DCMAKE_CXX_COMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}
      BUILD_ALWAYS ON
      INSTALL_COMMAND "")
    foreach(target spec_parser command_line)
      set(seeds ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/seeds/${target})
      if(target STREQUAL "spec_parser")
        set(seeds ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/seeds/spec)
      endif()
      add_test(NAME Fuzz.${target}
               COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=1
                       bash -c "mkdir -p '${fuzzDir}/corpus_${target}' && '${fuzzDir}/fuzz_${target}' -seed=1 -runs=20000 -max_len=4096 -timeout=10 -artifact_prefix='${fuzzDir}/' '${fuzzDir}/corpus_${target}' '${seeds}'")
      set_tests_properties(Fuzz.${target} PROPERTIES TIMEOUT 300)
    endforeach()
  else()
    message(STATUS "acausim: libFuzzer targets off (no clang++ that links -fsanitize=fuzzer: Debian clang-14, libclang-rt-14-dev)")
  endif()
endif()

# Google Benchmark programs (Debian: libbenchmark-dev). Skipped, with a note, where the
# library is not installed. Run them through scripts/bench.sh, which also writes
# bench/README.md from the results.

# acausim vs the hand-written chain under SUNDIALS CVODE (bench/chain_cvode_bench.cpp): a
# plain program, built whether or not Google Benchmark is installed; it runs the acausim
# program and acausim_chain_reference in fresh processes.
find_package(SUNDIALS REQUIRED COMPONENTS cvode nvecserial sunlinsoldense sunmatrixdense sunnonlinsolfixedpoint)

# The hand-written reference (bench/ChainReference.h) under CVODE as a lean program of its
# own (no acausim library), run in fresh processes by acausim_chain_cvode_bench.
# Linked as the acausim program is (SUNDIALS's static archives and the static C++ runtime by
# default: ACAUSIM_SUNDIALS_LINKAGE, acausim_link_static_runtime), so that the process times compare the programs, not the ways of linking them.
add_executable(acausim_chain_reference chain_reference.cpp)
target_link_libraries(acausim_chain_reference PRIVATE SUNDIALS::cvode${ACAUSIM_SUNDIALS_LINKAGE}
                      SUNDIALS::nvecserial${ACAUSIM_SUNDIALS_LINKAGE} SUNDIALS::sunlinsoldense${ACAUSIM_SUNDIALS_LINKAGE}
                      SUNDIALS::sunmatrixdense${ACAUSIM_SUNDIALS_LINKAGE}
                      SUNDIALS::sunnonlinsolfixedpoint${ACAUSIM_SUNDIALS_LINKAGE} Eigen3::Eigen)
acausim_link_static_runtime(acausim_chain_reference)
target_include_directories(acausim_chain_reference PRIVATE ${PROJECT_SOURCE_DIR})
add_executable(acausim_chain_cvode_bench chain_cvode_bench.cpp)
target_link_libraries(acausim_chain_cvode_bench PRIVATE acausim::acausim)
target_include_directories(acausim_chain_cvode_bench PRIVATE ${PROJECT_SOURCE_DIR})
add_dependencies(acausim_chain_cvode_bench acausim_chain_reference)
if(TARGET acausim)
  add_dependencies(acausim_chain_cvode_bench acausim)
endif()

# Compile time, memory and scale by model size (issue 13): a plain program printing tables.
add_executable(acausim_compile_bench compile_bench.cpp)
target_link_libraries(acausim_compile_bench PRIVATE acausim::acausim)
target_include_directories(acausim_compile_bench PRIVATE ${PROJECT_SOURCE_DIR})

# Run-start stages of the chain by size against its 1 s run (issue 13): a plain program.
add_executable(acausim_run_start_bench run_start_bench.cpp)
target_link_libraries(acausim_run_start_bench PRIVATE acausim::acausim)
target_include_directories(acausim_run_start_bench PRIVATE ${PROJECT_SOURCE_DIR})

# Event-based vs logistic stops and contacts (issue 3): a plain program printing a table.
add_executable(acausim_hybrid_bench hybrid_bench.cpp)
target_link_libraries(acausim_hybrid_bench PRIVATE acausim::acausim)
target_include_directories(acausim_hybrid_bench PRIVATE ${PROJECT_SOURCE_DIR})

# Wall time to simulate 20 steps of the flywheel biped (issue 6): a plain program.
add_executable(acausim_biped_bench biped_bench.cpp)
target_link_libraries(acausim_biped_bench PRIVATE acausim::acausim)
target_include_directories(acausim_biped_bench PRIVATE ${PROJECT_SOURCE_DIR})

# The public DAE test set (issue 18): digits, steps and failures per problem and tolerance,
# a plain program over the problem definitions of tests/testset.
include(${PROJECT_SOURCE_DIR}/tests/testset/sources.cmake)
add_executable(acausim_testset_bench testset_bench.cpp)
target_link_libraries(acausim_testset_bench PRIVATE acausim_testset_problems)

# The command line over the test-set problems (tests/testset/TestSetModels.h), as a user's
# own program over their own models would be: bench/workprecision.sh draws each problem's
# work-precision diagram with its `workprecision` against the published reference.
add_executable(acausim_testset testset_cli.cpp)
target_link_libraries(acausim_testset PRIVATE acausim_testset_problems)

# Process start of the acausim program against an empty process (issue 13): a plain program.
if(TARGET acausim)
  add_executable(acausim_process_start_bench process_start_bench.cpp)
  target_compile_definitions(acausim_process_start_bench PRIVATE ACAUSIM_BINARY="$<TARGET_FILE:acausim>")
  add_dependencies(acausim_process_start_bench acausim)
endif()

find_package(benchmark QUIET)
if(NOT benchmark_FOUND)
  message(STATUS "acausim: Google Benchmark not found; bench/ is not built")
  return()
endif()

add_executable(acausim_engine_bench engine_bench.cpp)
target_link_libraries(acausim_engine_bench PRIVATE acausim::acausim benchmark::benchmark)
target_include_directories(acausim_engine_bench PRIVATE ${PROJECT_SOURCE_DIR})

# Sweep throughput (--jobs 1 vs 2) and shared-model memory (issue 7): a plain program.
add_executable(acausim_sweep_bench sweep_bench.cpp)
target_link_libraries(acausim_sweep_bench PRIVATE acausim::acausim)
target_include_directories(acausim_sweep_bench PRIVATE ${PROJECT_SOURCE_DIR})

# Batch runs: sweeps (models/Sweep.h) and .mat results (engine/io/MatWriter.h).

acausim_add_test(test_sweep ../models/test_sweep.cpp)
add_dependencies(test_sweep acausim)
# The kill-and-resume test SIGKILLs a separate sweep process.
target_compile_definitions(test_sweep PRIVATE ACAUSIM_SWEEP_BINARY="$<TARGET_FILE:acausim>")
acausim_add_test(test_mat_writer ../engine/io/test_mat_writer.cpp)
if(ACAUSIM_MPI)
  # The MPI mode of the sweep (models/SweepMpi.h): runs `mpirun -n 3` on the acausim binary.
  acausim_add_test(test_sweep_mpi ../models/test_sweep_mpi.cpp)
  add_dependencies(test_sweep_mpi acausim)
  target_compile_definitions(test_sweep_mpi PRIVATE ACAUSIM_SWEEP_BINARY="$<TARGET_FILE:acausim>"
                                                    ACAUSIM_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()

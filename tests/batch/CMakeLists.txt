# Batch runs: sweeps (models/Sweep.h) and .mat results (engine/io/MatWriter.h).

acausim_add_test(test_sweep ../models/test_sweep.cpp)
add_dependencies(test_sweep acausim)
# The kill-and-resume test SIGKILLs a separate sweep process.
target_compile_definitions(test_sweep PRIVATE ACAUSIM_SWEEP_BINARY="$<TARGET_FILE:acausim>")
acausim_add_test(test_mat_writer ../engine/io/test_mat_writer.cpp)

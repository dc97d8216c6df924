#!/usr/bin/env bash
# Builds acausim (Release) into build/, runs the engine benchmark and regenerates
# bench/README.md from its JSON output (build/bench/engine.json).
#
#   scripts/bench.sh                      # everything
#   scripts/bench.sh --benchmark_filter=compile   # extra arguments go to the benchmark
#
# Environment: ACAUSIM_BENCH_DENSE_LARGE=1 also runs the dense-LU simulations at n = 1000
# (skipped by default: they take many minutes, see bench/README.md); ACAUSIM_BENCH_CVODE=1
# runs acausim against the hand-written chain (many minutes); ACAUSIM_BENCH_SCALE=1 compiles
# and runs chain n = 1000 (1 s) and mass_chain n = 25 000 (10 s) (many minutes).
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$root/build"

cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DACAUSIM_BUILD_BENCH=ON >/dev/null
cmake --build "$build" -j2 --target acausim_engine_bench acausim_hybrid_bench acausim_sweep_bench acausim_chain_cvode_bench \
  acausim_chain_reference acausim acausim_biped_bench acausim_compile_bench acausim_run_start_bench acausim_process_start_bench \
  acausim_testset_bench

exe="$build/bench/acausim_engine_bench"
if [[ ! -x "$exe" ]]; then
  echo "bench.sh: $exe was not built (is libbenchmark-dev installed?)" >&2
  exit 1
fi

mkdir -p "$build/bench"
json="$build/bench/engine.json"
# The console table goes to the terminal as the runs finish; the JSON goes to the file.
echo "bench.sh: running the engine benchmark (a few minutes)"
"$exe" --benchmark_out="$json.tmp" --benchmark_out_format=json "$@"
mv "$json.tmp" "$json"
echo "bench.sh: results in $json"

# Compile time and memory by size (issue 13): each size in a child process of its own.
echo "bench.sh: running the compile benchmark by size (a few minutes)"
"$build/bench/acausim_compile_bench" --json "$build/bench/compile.json"

# Scale (slow): chain n = 1000 compiled and run 1 s, mass_chain n = 25 000 run 10 s;
# report.py adds the table whenever build/bench/scale_*.json exist.
if [[ "${ACAUSIM_BENCH_SCALE:-0}" = "1" ]]; then
  echo "bench.sh: running the scale benchmark (many minutes)"
  "$build/bench/acausim_compile_bench" --model chain --sizes 1000 --run 1 --json "$build/bench/scale_chain.json"
  "$build/bench/acausim_compile_bench" --model mass_chain --sizes 25000 --run 10 --json "$build/bench/scale_mass_chain.json"
fi

# acausim vs the hand-written chain under CVODE BDF and Adams, cold and warm (slow: many
# minutes); ACAUSIM_BENCH_CVODE=1 runs it, and report.py adds its table whenever
# build/bench/chain_cvode.json exists.
if [[ "${ACAUSIM_BENCH_CVODE:-0}" = "1" ]]; then
  echo "bench.sh: running the chain benchmark against the hand-written program"
  "$build/bench/acausim_chain_cvode_bench" --sizes 5,10,20,40 --repeat 5 --out "$build/bench/chain_cvode.json"
fi

python3 "$root/bench/report.py" "$json" "$root/bench/README.md"

# Event-based vs logistic stops and contacts (issue 3) and sweep throughput (issue 7).
echo "bench.sh: running the hybrid and sweep benchmarks"
{
  echo
  echo "## Events vs logistic switches (issue 3)"
  echo
  echo "\`build/bench/acausim_hybrid_bench\` (bench/hybrid_bench.cpp): the same stop (thesis D.1"
  echo "if-branches with events vs D.2 logistic), the same stiff contact (event-switched linear law"
  echo "vs the C.3-style logistic switch), and a body dropped sideways on the thesis's contacts (C.2,"
  echo "sticky, touch-down anchored by an event, vs C.3, logistic), best wall time of five runs,"
  echo "outputs every 0.01 s. Compare the columns rather than trust the thesis's efficiency claim."
  echo
  "$build/bench/acausim_hybrid_bench"
  echo
  echo "## Sweep throughput and shared-model memory (issue 7)"
  echo
  echo "\`build/bench/acausim_sweep_bench\` (bench/sweep_bench.cpp), 200 runs of the chain, --jobs 1 and 2:"
  echo
  echo '```'
  "$build/bench/acausim_sweep_bench"
  echo '```'
  echo
  echo "## Run start of the chain by size (issue 13)"
  echo
  echo "\`build/bench/acausim_run_start_bench\` (bench/run_start_bench.cpp): the stages a run of \`chain\`"
  echo "pays before its first step (tape specialization, consistent initialization, the Jacobian at"
  echo "the initial point, state selection, integrator layout, explicit elimination: its plan on a"
  echo "model's first run, cold, from the memo on later runs, warm), best of three, against the"
  echo "wall time of the whole 1 s run; target: their share at most 10 % for every n up to 1000."
  echo
  "$build/bench/acausim_run_start_bench" --sizes 2,5,10,20,40,100,200,500,1000 --repeat 3
  echo
  echo "## Flywheel biped (issue 6)"
  echo
  echo "\`build/bench/acausim_biped_bench\` (bench/biped_bench.cpp): wall time to simulate 20 steps of"
  echo "\`flywheel_biped\` (defaults, rtol 1e-8, the run ends at the 20th touch-down), best of three,"
  echo "and its ratio to the simulated time; then the 40 s run with the integrator session reused"
  echo "through events and restarts against a new session at every start (issue 13)."
  echo
  "$build/bench/acausim_biped_bench"
  echo
  echo "## Process start (issue 13)"
  echo
  echo "\`build/bench/acausim_process_start_bench\` (bench/process_start_bench.cpp): wall time per process"
  echo "of 200 starts each, against an empty process, and the shared libraries loaded at start. MPI"
  echo "is a plugin that only \`sweep --mpi\` loads and .mat files are written without libmatio, so"
  echo "neither OpenMPI nor HDF5 is among them; SUNDIALS and KLU are linked from their static archives"
  echo "and the acausim program with the static C++ runtime (CMake options ACAUSIM_STATIC_SOLVERS and"
  echo "ACAUSIM_STATIC_RUNTIME, both on by default), so only libc, libm and the loader remain. The CSV"
  echo "run writes a 2-link chain's 101 rows of 112 columns and its run record (RESULT.run.json), each"
  echo "fsynced and renamed into place (engine/io/AtomicFile.h)."
  echo
  "$build/bench/acausim_process_start_bench"
  echo
  echo "## The public DAE test set (issue 18)"
  echo
  echo "\`build/bench/acausim_testset_bench\` (bench/testset_bench.cpp): the problems of tests/testset (Mazzia,"
  echo "Magherini et al., \"Test Set for IVP Solvers\", Bari) written as acausim components, at rtol = atol. Digits:"
  echo "the test set's mescd at the end time against its published reference solution, over the scored"
  echo "components (the seven angles for the squeezer, every component otherwise) and over all published"
  echo "components that are output columns (the squeezer's velocities and multipliers saturate near 6 digits"
  echo "at every tolerance below 1e-11)."
  echo
  "$build/bench/acausim_testset_bench"
  # Work-precision diagrams of the integrators (issue 17): bench/workprecision/*.svg and a
  # section with what they show (ACAUSIM_BENCH_WORKPRECISION=0 skips them; many minutes).
  if [[ "${ACAUSIM_BENCH_WORKPRECISION:-1}" = "1" ]]; then
    "$root/bench/workprecision.sh" "$build"
  fi
} >> "$root/bench/README.md"
echo "bench.sh: wrote $root/bench/README.md"

#!/usr/bin/env bash
# Builds acausim (Release) into build/, runs the engine benchmark and regenerates
# bench/README.md from its JSON output (build/bench/engine.json).
#
#   scripts/bench.sh                      # everything
#   scripts/bench.sh --benchmark_filter=compile   # extra arguments go to the benchmark
#
# Environment: ACAUSIM_BENCH_DENSE_LARGE=1 also runs the dense-LU simulations at n = 1000
# (skipped by default: they take many minutes, see bench/README.md).
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$root/build"

cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DACAUSIM_BUILD_BENCH=ON >/dev/null
cmake --build "$build" -j2 --target acausim_engine_bench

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

python3 "$root/bench/report.py" "$json" "$root/bench/README.md"
echo "bench.sh: wrote $root/bench/README.md"

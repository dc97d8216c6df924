#!/usr/bin/env bash
# Installs what is missing, builds Release into build/, and runs the main job: the index-3
# Cartesian pendulum (index reduction, dynamic state selection), writing its CSV and
# summary JSON under build/demo/. Idempotent.
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
install_missing_packages
build_release "$ROOT/build"
OUT="$ROOT/build/demo"
mkdir -p "$OUT"
echo
"$ROOT/build/acausim" describe pendulum_cartesian
echo
"$ROOT/build/acausim" run pendulum_cartesian --t-end 10 --rtol 1e-10 --atol 1e-10 \
  --out "$OUT/pendulum_cartesian.csv" --summary "$OUT/pendulum_cartesian.json"
echo
"$ROOT/build/acausim" run resistor_voltage --quiet --summary "$OUT/resistor_voltage.json"
"$ROOT/build/acausim" run resistor_current --quiet --summary "$OUT/resistor_current.json"
echo "results: $OUT/pendulum_cartesian.csv, $OUT/pendulum_cartesian.json, $OUT/resistor_*.json"

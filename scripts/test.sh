#!/usr/bin/env bash
# Installs what is missing, builds Release into build/, runs every test through ctest.
# Idempotent. ACAUSIM_SANITIZE=1 builds into build-asan/ with AddressSanitizer + UBSan.
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
install_missing_packages
if [ "${ACAUSIM_SANITIZE:-0}" = "1" ]; then
  DIR="$ROOT/build-asan"
  build_release "$DIR" -DACAUSIM_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo -DACAUSIM_BUILD_BENCH=OFF
else
  DIR="$ROOT/build"
  build_release "$DIR"
fi
cd "$DIR"
ctest -j2 --output-on-failure --timeout 900

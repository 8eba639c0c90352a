#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The whole test suite: host build + ctest, then the Cortex-M4 and Cortex-M3 cross builds and
# their ctest under qemu-system-arm. Stops at the first failing stage.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc 2>/dev/null || echo 2)
for preset in host cortex-m4 cortex-m3; do
  if ! grep -q "\"name\": \"$preset\"" CMakePresets.json; then continue; fi
  echo "=== $preset: configure, build, test"
  cmake --preset "$preset" >/dev/null
  cmake --build --preset "$preset" -j "$jobs"
  ctest --preset "$preset"
done

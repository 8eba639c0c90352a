#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The whole test suite: host build + ctest (its processor-in-the-loop tests, label pil, build the
# Cortex-M4 and Cortex-M3 flight images first: ctest fixture pil.images); the firmware core and
# CAN tests again under ASan and UBSan (host-asan: the code that parses bus frames and table
# files, where a memory error would hide); then the Cortex-M4 and Cortex-M3 cross builds and
# their ctest under qemu-system-arm.
# Stops at the first failing stage.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc 2>/dev/null || echo 2)
# Only these targets build under the sanitizers: the Bullet-based tests take minutes there.
asan_targets=(felis_fw_tests felis_fw_noalloc_test can_codec_test can_board_test can_slcan_test can_socketcan_host_test
              can_log_writer)
for preset in host host-asan cortex-m4 cortex-m3; do
  if ! grep -q "\"name\": \"$preset\"" CMakePresets.json; then continue; fi
  echo "=== $preset: configure, build, test"
  cmake --preset "$preset" >/dev/null
  if [[ $preset == host-asan ]]; then
    cmake --build --preset "$preset" -j "$jobs" --target "${asan_targets[@]}"
    # The fuzzer (built with ASan + UBSan already), the cross-build check and the benchmark
    # smoke runs ran in the host stage.
    ctest --preset "$preset" -L 'firmware|can' -LE 'fuzz|bench' -E 'cortexm3_build'
  else
    cmake --build --preset "$preset" -j "$jobs"
    ctest --preset "$preset"
  fi
done

// SPDX-License-Identifier: MIT
// Self-test image for the instruction-count plugin: a region of exactly 100 NOPs, measured
// 5 times, must count calib + 100 instructions every time (target_bench.py --selftest checks
// the numbers). Run without the plugin it just exits 0.
#include "bench_markers.hpp"

int main() {
  felis::bench::BenchCalibrate();
  for (int i = 0; i < 5; ++i) {
    bench_begin();
    asm volatile(".rept 100\n nop\n .endr" ::: "memory");
    bench_end();
    bench_tag_nop100();
  }
  return 0;
}

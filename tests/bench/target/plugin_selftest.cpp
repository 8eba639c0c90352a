// SPDX-License-Identifier: MIT
// Self-test image for the instruction-count plugin: a region of exactly 100 NOPs, measured
// 5 times, must count calib + 100 instructions every time (target_bench.py --selftest checks
// the numbers). Run without the plugin it just exits 0.
#include "bench_markers.hpp"

int main() {
  felis::bench::BenchCalibrate();
  for (int i = 0; i < 5; ++i) {
    asm volatile("bl bench_begin\n .rept 100\n nop\n .endr\n bl bench_end" ::
                     : "r0", "r1", "r2", "r3", "r12", "lr", "cc", "memory");
    bench_tag_nop100();
  }
  return 0;
}

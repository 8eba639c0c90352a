// SPDX-License-Identifier: MIT
// Markers for the instruction-count plugin (insncount.c): empty, never-inlined functions whose
// entry the plugin watches. Measure a region as
//   bench_begin(); <region>; bench_end(); bench_tag_<kind>();
// The count of a region in C++ includes whatever the compiler schedules between the two
// calls (for a call of Step(): its argument and result moves).
// Outside QEMU with the plugin they cost a few instructions and do nothing.
#pragma once

extern "C" {
void bench_begin();
void bench_end();
void bench_tag_calib();    // an empty region: the markers' own overhead
void bench_tag_held();     // controller tick while held
void bench_tag_falling();  // tick while falling without a policy decision
void bench_tag_policy();   // tick while falling with a policy decision
void bench_tag_landed();   // tick after landing
void bench_tag_nop100();   // plugin self-test: exactly 100 NOPs
}

namespace felis::bench {

// Measures the markers' own overhead once (tagged calib) so the report can subtract it: the
// two calls back to back in one asm block, so the compiler cannot schedule anything between
// them (the begin marker's return plus the call of the end marker).
inline void BenchCalibrate() {
  asm volatile("bl bench_begin\n bl bench_end" ::
                   : "r0", "r1", "r2", "r3", "r12", "lr", "cc", "memory");
  bench_tag_calib();
}

}  // namespace felis::bench

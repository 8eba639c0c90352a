// SPDX-License-Identifier: MIT
// Markers for the instruction-count plugin (insncount.c): empty, never-inlined functions whose
// entry the plugin watches. Measure a region as
//   BenchBegin(); <region>; BenchEnd(); BenchTag<Kind>();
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

// Measures the markers' overhead once (tagged calib) so the report can subtract it.
inline void BenchCalibrate() {
  bench_begin();
  bench_end();
  bench_tag_calib();
}

}  // namespace felis::bench

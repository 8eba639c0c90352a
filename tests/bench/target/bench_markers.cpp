// SPDX-License-Identifier: MIT
// The marker bodies: an empty asm keeps each a distinct, real function the compiler can
// neither inline nor merge (noinline + noipa), so the plugin sees its entry instruction.
#include "bench_markers.hpp"

#define FELIS_BENCH_MARKER(name)                                  \
  extern "C" __attribute__((noinline, noipa, used)) void name() { \
    asm volatile("" ::: "memory");                                \
  }

FELIS_BENCH_MARKER(bench_begin)
FELIS_BENCH_MARKER(bench_end)
FELIS_BENCH_MARKER(bench_tag_calib)
FELIS_BENCH_MARKER(bench_tag_held)
FELIS_BENCH_MARKER(bench_tag_falling)
FELIS_BENCH_MARKER(bench_tag_policy)
FELIS_BENCH_MARKER(bench_tag_landed)
FELIS_BENCH_MARKER(bench_tag_nop100)

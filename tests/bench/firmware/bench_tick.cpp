// SPDX-License-Identifier: MIT
// Host nanoseconds per 1 kHz controller tick (held, falling, policy): Google Benchmark.
#include <benchmark/benchmark.h>

#include "felis/fw/qtable.hpp"
#include "synthetic_table.hpp"
#include "tick_fixture.hpp"

namespace felis::bench {
namespace {

void BM_Tick(benchmark::State& state, TickKind kind) {
  static const std::vector<uint8_t> table = test::SyntheticPaperTable(1, fw::kValueInt16);
  TickFixture f(kind, table);
  for (auto _ : state) {
    benchmark::DoNotOptimize(f.controller().Step(f.Next()));
  }
  if (f.controller().phase() == fw::Phase::kFault) state.SkipWithError("fault during bench");
}

BENCHMARK_CAPTURE(BM_Tick, held, TickKind::kHeld);
BENCHMARK_CAPTURE(BM_Tick, falling, TickKind::kFalling);
BENCHMARK_CAPTURE(BM_Tick, policy, TickKind::kPolicy);

}  // namespace
}  // namespace felis::bench

BENCHMARK_MAIN();

// SPDX-License-Identifier: MIT
// Training throughput: Sarsa episodes per second (the firmware controller flying the Bullet
// plant, plus the table update) with 1 and 2 worker threads, side by side in one run. A round is
// 8 episodes, so 2 threads can split it evenly. Wall time (real time) is what matters here.
#include <benchmark/benchmark.h>

#include "felis/sim/state_spaces.hpp"
#include "felis/sim/trainer.hpp"
#include "felis/sim/variation.hpp"

namespace felis::sim {
namespace {

void TrainEpisodes(benchmark::State& state, bool extended) {
  const int threads = static_cast<int>(state.range(0));
  SarsaConfig cfg;
  cfg.batch = 8;
  cfg.episodes = 1 << 30;
  InitialSampler start = [](uint64_t) { return PostureDeg{180.0, 0.0}; };
  if (extended) start = [](uint64_t seed) { return RandomOrientation(seed); };
  Trainer trainer(DefaultRobotParams(), cfg,
                  extended ? ExtendedStateSpace() : fw::PaperStateSpace(), start);
  ThreadPool pool(threads);
  for (auto _ : state) trainer.RunRound(pool);
  state.counters["episodes/s"] = benchmark::Counter(
      static_cast<double>(state.iterations() * cfg.batch), benchmark::Counter::kIsRate);
}

void PaperEpisodes(benchmark::State& state) {
  TrainEpisodes(state, false);
}
void ExtendedEpisodes(benchmark::State& state) {
  TrainEpisodes(state, true);
}
BENCHMARK(PaperEpisodes)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(ExtendedEpisodes)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace felis::sim
BENCHMARK_MAIN();

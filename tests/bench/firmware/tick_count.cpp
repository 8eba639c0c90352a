// SPDX-License-Identifier: MIT
// Driver for callgrind_ticks.sh: `felis_fw_tick_count held|falling|policy N` parks a
// controller in that tick kind, then runs N ticks inside MeasuredTicks(), the only function
// callgrind collects (--toggle-collect), so set-up is not counted.
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "felis/fw/qtable.hpp"
#include "synthetic_table.hpp"
#include "tick_fixture.hpp"

extern "C" __attribute__((noinline)) uint32_t MeasuredTicks(felis::bench::TickFixture* f,
                                                            const felis::fw::TickInputs* in,
                                                            int n) {
  uint32_t sum = 0;
  for (int i = 0; i < n; ++i) {
    sum += static_cast<uint32_t>(f->controller().Step(in[i]).cmd[0].velocity_rad_s.raw());
  }
  return sum;
}

int main(int argc, char** argv) {
  using felis::bench::TickKind;
  if (argc != 3) {
    std::fprintf(stderr, "usage: felis_fw_tick_count held|falling|policy N\n");
    return 2;
  }
  const TickKind kind = std::strcmp(argv[1], "held") == 0      ? TickKind::kHeld
                        : std::strcmp(argv[1], "falling") == 0 ? TickKind::kFalling
                                                               : TickKind::kPolicy;
  const int n = std::atoi(argv[2]);
  static const std::vector<uint8_t> table =
      felis::test::SyntheticPaperTable(1, felis::fw::kValueInt16);
  felis::bench::TickFixture f(kind, table);
  std::vector<felis::fw::TickInputs> in;  // prepared outside the measured function
  for (int i = 0; i < n; ++i) in.push_back(f.Next());
  const uint32_t sum = MeasuredTicks(&f, in.data(), n);
  std::printf("%s %d ticks phase %d (%u)\n", felis::bench::KindName(kind), n,
              static_cast<int>(f.controller().phase()), sum);
  return f.controller().phase() == felis::fw::Phase::kFault ? 1 : 0;
}

// SPDX-License-Identifier: MIT
// Controllers parked in each kind of 1 kHz tick, shared by the Google Benchmark and the
// callgrind driver:
//   held:    held phase, accelerometer trusted (Mahony correction, bias blocks), no PD;
//   falling: in flight, gyro only, neither policy nor PD on the measured ticks;
//   policy:  in flight, every tick runs the policy (posture -> state -> argmax) and the PD.
// The rate dividers are stretched or shrunk (they are configuration) so each measured tick
// is of one kind only.
#ifndef FELIS_TESTS_BENCH_FIRMWARE_TICK_FIXTURE_HPP_
#define FELIS_TESTS_BENCH_FIRMWARE_TICK_FIXTURE_HPP_

#include <cstdint>
#include <string>
#include <vector>

#include "felis/fw/controller.hpp"

namespace felis::bench {

enum class TickKind { kHeld, kFalling, kPolicy };

class TickFixture {
 public:
  TickFixture(TickKind kind, const std::vector<uint8_t>& table);
  // The next tick's inputs (time advances 1 ms per call).
  const fw::TickInputs& Next();
  fw::Controller& controller() { return c_; }

 private:
  TickKind kind_;
  const std::vector<uint8_t>& table_;
  fw::Controller c_;
  fw::TickInputs in_;
  uint32_t t_us_ = 0;
};

const char* KindName(TickKind k);

}  // namespace felis::bench

#endif  // FELIS_TESTS_BENCH_FIRMWARE_TICK_FIXTURE_HPP_

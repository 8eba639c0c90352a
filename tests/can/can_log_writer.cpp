// SPDX-License-Identifier: MIT
// Writes a candump -L log of one frame of every felis kind plus a sweep of MIT servo commands
// (range ends, mid, random-ish values) and the CSV of the commands asked for, for
// check_logs.py (python-can LogReader, log2asc, DBC decode). Usage: can_log_writer OUT.log
#include <cstdio>
#include <string>

#include "felis/can/messages.hpp"
#include "felis/can/mit.hpp"
#include "felis/hal/socketcan/candump_log.hpp"

int main(int argc, char** argv) {
  namespace can = felis::can;
  if (argc != 2) {
    return 2;
  }
  const std::string log = argv[1];
  const std::string csv = log.substr(0, log.rfind('.')) + "_commands.csv";
  felis::hal::socketcan::CandumpLogger logger;
  std::FILE* out = std::fopen(csv.c_str(), "w");
  if (!logger.Open(log, "vcan0") || out == nullptr) {
    return 1;
  }
  std::fprintf(out, "servo,position_urad,velocity_urad_s,kd_unm_s_per_rad\n");
  int64_t t_ns = 1700000000000000000LL;
  const can::MotorConfig m[2] = {can::DefaultServoConfig(1), can::DefaultServoConfig(2)};
  uint32_t x = 12345;
  for (int i = 0; i < 200; ++i) {
    x = x * 1103515245U + 12345U;  // LCG: reproducible values over (and beyond) the ranges
    can::MitCommand c;
    c.position_urad =
        i == 0 ? -4000000 : (i == 1 ? 4000000 : static_cast<int32_t>(x % 8000001U) - 4000000);
    c.velocity_urad_s = i == 2 ? 0 : static_cast<int32_t>((x >> 8) % 32000001U) - 16000000;
    c.kd_unm_s_per_rad = static_cast<int32_t>((x >> 4) % 500001U);
    logger.Log(t_ns, can::EncodeMitCommand(m[i % 2], c, nullptr));
    std::fprintf(out, "%d,%d,%d,%d\n", i % 2 + 1, c.position_urad, c.velocity_urad_s,
                 c.kd_unm_s_per_rad);
    t_ns += 500000;
  }
  logger.Log(t_ns, can::EncodeMitSpecial(m[0], can::MitSpecial::kEnterMotorMode));
  logger.Log(t_ns, can::EncodeMitReply(m[1], can::MitReply{2, 1000, -2000, 3000}, nullptr));
  logger.Log(t_ns, can::EncodeImuGyro(can::ImuVector{1, {-32767, 0, 32767}}));
  logger.Log(t_ns, can::EncodeImuAccel(can::ImuVector{1, {0, 0, 2048}}));
  logger.Log(t_ns, can::Encode(can::TelemetryStatus{1, can::WirePhase::kFalling, 0, 300}));
  logger.Log(t_ns, can::Encode(can::TelemetryAttitude{-32768, 100, 1023, 3}));
  logger.Log(t_ns, can::Encode(can::TelemetryServo{{1, 2}, {3, 4}}));
  logger.Log(t_ns, can::Encode(can::TelemetryBus{1, 2, 3, 4}));
  logger.Log(t_ns, can::Encode(can::LockstepSync{7, 4}));
  logger.Log(t_ns, can::Encode(can::LockstepDone{7, 2, can::WirePhase::kHeld}));
  logger.Log(t_ns, can::Encode(can::LockstepControl{}));
  std::fclose(out);
  logger.Close();
  std::printf("wrote %s (%llu frames) and %s\n", log.c_str(),
              static_cast<unsigned long long>(logger.lines()), csv.c_str());
  return 0;
}

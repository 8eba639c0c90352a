// SPDX-License-Identifier: MIT
// hal/sim: the in-process board. The host plant (sim_host) writes what its sensors read into
// this board between ticks and reads the servo commands back; the firmware core sees exactly
// what a real board delivers: raw IMU counts, servo feedback in the servo's own resolution,
// timestamps on a microsecond clock. Static dispatch (BoardBase CRTP), no allocation.
//
// Calling pattern per 1 kHz tick: SetTimeUs(), PushImu(), PushServoFeedback() for each servo,
// Runner::Tick(), then TakeCommand() for each servo.
#pragma once

#include <cstdint>

#include "felis/fw/io.hpp"
#include "felis/hal/board.hpp"

namespace felis::hal::sim {

class SimBoard : public BoardBase<SimBoard> {
 public:
  void SetTimeUs(uint32_t now_us) { now_us_ = now_us; }
  void PushImu(const fw::ImuSample& sample);
  // angle_rad / velocity_rad_s as the servo reports them (already quantized by its encoder).
  void PushServoFeedback(int index, double angle_rad, double velocity_rad_s, uint32_t stamp_us);
  // The command the controller sent to servo `index` since the last call, if any.
  bool TakeCommand(int index, fw::ServoCommand* out);
  const fw::Telemetry& last_telemetry() const { return telemetry_; }

  // What a servo does with a command: the velocity-like input it applies, rad/s (0 when the
  // command is the safe, disabled one).
  static double CommandRadS(const fw::ServoCommand& cmd);
  static fw::BinaryAngle AngleFromRad(double angle_rad);
  static double RadFromAngle(fw::BinaryAngle angle);

  // BoardBase implementation.
  uint32_t NowUsImpl() const { return now_us_; }
  bool PollImuImpl(fw::ImuSample* out);
  bool PollServoImpl(int index, fw::ServoFeedback* out);
  void SendServoImpl(int index, const fw::ServoCommand& cmd);
  void PublishImpl(const fw::Telemetry& t) { telemetry_ = t; }

 private:
  uint32_t now_us_ = 0;
  fw::ImuSample imu_;
  bool imu_fresh_ = false;
  fw::ServoFeedback feedback_[fw::kNumServos];
  bool feedback_fresh_[fw::kNumServos] = {false, false};
  fw::ServoCommand command_[fw::kNumServos];
  bool command_fresh_[fw::kNumServos] = {false, false};
  fw::Telemetry telemetry_;
};

}  // namespace felis::hal::sim

// SPDX-License-Identifier: MIT
// The SocketCAN board: the firmware core's HAL seam (felis::hal::BoardBase) over one CAN
// interface. Servo commands go out as MIT Mini Cheetah frames, replies and IMU frames come in,
// telemetry goes out, every frame (both ways) is logged in candump -L format. Watchdogs turn
// a servo that stops replying or a silent IMU into a fault: both servos get the safe command
// (velocity 0, damped) and the fault bits appear in the telemetry status frame. In lockstep
// mode each tick waits for the plant's SYNC and ends with DONE (hal/socketcan/README.md).
//
//   SocketCanBoard board;  board.Open(config);
//   felis::hal::Runner<SocketCanBoard> runner(board, controller);
//   for (;;) { if (board.BeginTick(100) != TickStart::kReady) break; runner.Tick();
//   board.EndTick(); }
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>

#include "felis/can/decoder.hpp"
#include "felis/fw/io.hpp"
#include "felis/hal/board.hpp"
#include "felis/hal/socketcan/can_socket.hpp"
#include "felis/hal/socketcan/candump_log.hpp"
#include "felis/hal/socketcan/watchdog.hpp"

namespace felis::hal::socketcan {

struct BoardConfig {
  std::string iface = "vcan0";
  can::MotorConfig motors[fw::kNumServos] = {can::DefaultServoConfig(1),
                                             can::DefaultServoConfig(2)};
  int32_t kd_velocity_unm_s_per_rad = 20000;  // 0.02 N m s/rad velocity-tracking damping
  int64_t servo_timeout_ns = 60'000'000;      // > one 20 ms servo period plus jitter
  int64_t imu_timeout_ns = 10'000'000;        // 10 missed 1 kHz samples
  int64_t safe_resend_ns = 20'000'000;        // safe command repeated while faulted
  uint32_t telemetry_every_ticks = 10;        // 100 Hz telemetry at the 1 kHz tick
  bool lockstep = false;
  // Real time only: wall-clock ns per firmware ns (1 = real time). A plant too slow for real
  // time (Bullet in a TCG VM runs ~12x slower than native) and its controller both run slowed
  // by the same integer factor, so the loop stays free-running and asynchronous.
  int32_t time_scale = 1;
  std::string log_path;  // candump -L log of every frame; empty = no log
  // CSV of every MIT command sent (servo,position_urad,velocity_urad_s,kd_unm_s_per_rad,safe),
  // in bus order: what the controller asked for, to check the log against; empty = none.
  std::string commands_csv_path;
};

struct BoardStats {
  uint64_t ticks = 0;
  uint64_t servo_commands = 0;
  uint64_t safe_commands = 0;
  uint64_t imu_samples = 0;
  uint64_t imu_seq_gaps = 0;  // IMU samples lost (sequence jumps)
  uint64_t replies[fw::kNumServos] = {0, 0};
  uint64_t lockstep_missing = 0;  // SYNC said more data frames than arrived
  // First tick with a backend watchdog fault (can::kFault* bits then), NowUs() time; and the
  // watchdog feed times at that moment (last IMU sample, last reply per servo), NowUs() time.
  bool faulted = false;
  uint8_t first_fault_flags = 0;
  uint32_t first_fault_us = 0, last_imu_us = 0, last_reply_us[fw::kNumServos] = {0, 0};
};

enum class TickStart : uint8_t { kReady, kTimeout, kEnd, kDown };

class SocketCanBoard : public BoardBase<SocketCanBoard> {
 public:
  SocketCanBoard() = default;
  ~SocketCanBoard();
  SocketCanBoard(const SocketCanBoard&) = delete;
  SocketCanBoard& operator=(const SocketCanBoard&) = delete;
  bool Open(const BoardConfig& config);
  const std::string& error() const { return error_; }

  // Real time: drains pending frames and runs the watchdogs (returns kReady, or kEnd once the
  // plant sent CONTROL end). Lockstep: waits up to timeout_ms for the plant's SYNC; kEnd when
  // the plant sent CONTROL end.
  TickStart BeginTick(int timeout_ms);
  // Real time, before the first tick: receives for up to timeout_ms; true once a complete IMU
  // sample arrived (the plant is up; the watchdogs arm at the first tick after it).
  bool WaitForImu(int timeout_ms);
  // Lockstep: sends DONE(step, frames sent this tick). Real time: nothing.
  void EndTick();
  // Lockstep: announces this controller (CONTROL hello) so the plant starts.
  void SendHello(uint32_t run_id);

  // BoardBase seam (called by felis::hal::Runner).
  uint32_t NowUsImpl();
  bool PollImuImpl(fw::ImuSample* out);
  bool PollServoImpl(int index, fw::ServoFeedback* out);
  void SendServoImpl(int index, const fw::ServoCommand& cmd);
  void PublishImpl(const fw::Telemetry& t);

  // CAN fault bits (can::kFault*) asserted by the backend's own watchdogs and bus state.
  uint8_t fault_flags() const { return fault_flags_; }
  const BoardStats& stats() const { return stats_; }
  // Watchdogs run on NowUs() * 1000 (ns since Open in real time, step time in lockstep).
  const Watchdog& imu_watchdog() const { return imu_wd_; }
  const Watchdog& servo_watchdog(int i) const { return servo_wd_[i == 1 ? 1 : 0]; }
  const CanSocket& socket() const { return socket_; }
  const can::Decoder& decoder() const { return decoder_; }
  uint32_t step() const { return step_; }

 private:
  bool Transmit(const can::Frame& f);
  void SendMit(int index, const fw::ServoCommand& cmd, bool safe);
  void Handle(const can::Frame& f, int64_t ts_ns);
  void Drain(int timeout_ms);
  void RunWatchdogs();
  void SendSafe();

  BoardConfig config_;
  CanSocket socket_;
  CandumpLogger log_;
  std::FILE* commands_csv_ = nullptr;
  can::Decoder decoder_{nullptr, 0};
  Watchdog imu_wd_;
  Watchdog servo_wd_[fw::kNumServos];
  BoardStats stats_;
  std::string error_;
  // Latest inputs and whether they are new since the last poll.
  fw::ImuSample imu_;
  can::ImuVector gyro_, accel_;
  bool gyro_seen_ = false, imu_fresh_ = false;
  uint16_t imu_seq_last_ = 0;
  fw::ServoFeedback servo_[fw::kNumServos];
  bool servo_fresh_[fw::kNumServos] = {false, false};
  uint8_t fault_flags_ = 0;
  int64_t last_safe_ns_ = 0;
  fw::ServoCommand last_cmd_[fw::kNumServos];
  uint16_t telemetry_seq_ = 0;
  can::Phase phase_ = can::Phase::kHeld;
  // Lockstep state.
  uint32_t step_ = 0;
  bool sync_seen_ = false, end_seen_ = false;
  uint8_t frames_this_tick_ = 0;
  uint32_t data_frames_since_sync_ = 0;
  int64_t epoch_ns_ = 0;
};

}  // namespace felis::hal::socketcan

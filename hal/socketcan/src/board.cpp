// SPDX-License-Identifier: MIT
#include "felis/hal/socketcan/board.hpp"

#include <vector>

#include "felis/can/ids.hpp"
#include "felis/hal/socketcan/units.hpp"

namespace felis::hal::socketcan {
namespace {

constexpr uint8_t kWatchdogFaults =
    can::kFaultImuStale | can::kFaultServo1Stale | can::kFaultServo2Stale | can::kFaultBusDown;

int16_t Top16(fw::BinaryAngle a) {
  return static_cast<int16_t>(a.Signed() >> 16);
}

int16_t MilliSat(fw::Q16 v) {
  const int64_t m = (int64_t{v.raw()} * 1000) >> 16;
  return static_cast<int16_t>(m > INT16_MAX ? INT16_MAX : (m < INT16_MIN ? INT16_MIN : m));
}

}  // namespace

SocketCanBoard::~SocketCanBoard() {
  if (commands_csv_ != nullptr) {
    std::fclose(commands_csv_);
  }
}

bool SocketCanBoard::Open(const BoardConfig& config) {
  config_ = config;
  decoder_ = can::Decoder(config_.motors, fw::kNumServos);
  imu_wd_ = Watchdog(config_.imu_timeout_ns);
  for (int i = 0; i < fw::kNumServos; ++i) {
    servo_wd_[i] = Watchdog(config_.servo_timeout_ns);
  }
  const std::vector<Filter> filters = {{can::kMitMasterId},
                                       {can::kImuGyroId},
                                       {can::kImuAccelId},
                                       {can::kLockstepSyncId},
                                       {can::kLockstepControlId}};
  if (!socket_.Open(config_.iface, filters)) {
    error_ = socket_.error();
    return false;
  }
  if (!config_.log_path.empty() && !log_.Open(config_.log_path, config_.iface)) {
    error_ = "cannot write " + config_.log_path;
    return false;
  }
  if (!config_.commands_csv_path.empty()) {
    commands_csv_ = std::fopen(config_.commands_csv_path.c_str(), "w");
    if (commands_csv_ == nullptr) {
      error_ = "cannot write " + config_.commands_csv_path;
      return false;
    }
    std::fprintf(commands_csv_, "servo,position_urad,velocity_urad_s,kd_unm_s_per_rad,safe\n");
  }
  epoch_ns_ = MonotonicNs();
  return true;
}

uint32_t SocketCanBoard::NowUsImpl() {
  if (config_.lockstep) {
    return step_ * 1000U;  // plant time: one step = one 1 ms IMU period
  }
  const int64_t scale = config_.time_scale > 1 ? config_.time_scale : 1;
  return static_cast<uint32_t>((MonotonicNs() - epoch_ns_) / (1000 * scale));
}

bool SocketCanBoard::Transmit(const can::Frame& f) {
  if (socket_.Send(f) != SendResult::kOk) {
    return false;
  }
  log_.Log(RealtimeNs(), f);
  if (frames_this_tick_ < 255) {
    ++frames_this_tick_;
  }
  return true;
}

void SocketCanBoard::SendMit(int index, const fw::ServoCommand& cmd, bool safe) {
  const can::MitCommand m = ToMitCommand(cmd, config_.kd_velocity_unm_s_per_rad);
  if (!Transmit(can::EncodeMitCommand(config_.motors[index], m, nullptr))) {
    return;
  }
  if (safe) {
    ++stats_.safe_commands;
  } else {
    ++stats_.servo_commands;
  }
  if (commands_csv_ != nullptr) {
    std::fprintf(commands_csv_, "%d,%d,%d,%d,%d\n", index + 1, m.position_urad, m.velocity_urad_s,
                 m.kd_unm_s_per_rad, safe ? 1 : 0);
  }
}

void SocketCanBoard::Handle(const can::Frame& f, int64_t ts_ns) {
  log_.Log(ts_ns, f);
  can::Message m;
  if (decoder_.Decode(f, &m) != can::Status::kOk) {
    return;
  }
  const int64_t now = int64_t{NowUsImpl()} * 1000;
  switch (m.kind) {
    case can::Kind::kMitReply: {
      const uint32_t i = m.motor_index;
      servo_[i] = FromMitReply(m.mit_reply, NowUsImpl());
      servo_fresh_[i] = true;
      servo_wd_[i].Feed(now);
      ++stats_.replies[i];
      break;
    }
    case can::Kind::kImuGyro:
      gyro_ = m.imu;
      gyro_seen_ = true;
      break;
    case can::Kind::kImuAccel:
      if (!gyro_seen_ || gyro_.seq != m.imu.seq) {
        break;  // unpaired half: wait for the next
      }
      if (stats_.imu_samples > 0) {
        stats_.imu_seq_gaps += static_cast<uint16_t>(m.imu.seq - imu_seq_last_ - 1);
      }
      imu_seq_last_ = m.imu.seq;
      for (int a = 0; a < 3; ++a) {
        imu_.gyro_raw[a] = gyro_.raw[a];
        imu_.accel_raw[a] = m.imu.raw[a];
      }
      imu_.timestamp_us = NowUsImpl();
      imu_fresh_ = true;
      gyro_seen_ = false;
      imu_wd_.Feed(now);
      ++stats_.imu_samples;
      break;
    case can::Kind::kLockstepSync:
      if (m.sync.data_frames > data_frames_since_sync_) {
        ++stats_.lockstep_missing;
      }
      data_frames_since_sync_ = 0;
      step_ = m.sync.step;
      sync_seen_ = true;
      return;
    case can::Kind::kLockstepControl:
      if (m.control.op == can::LockstepOp::kEnd || m.control.op == can::LockstepOp::kAbort) {
        end_seen_ = true;
      }
      return;
    default:
      break;
  }
  ++data_frames_since_sync_;
}

void SocketCanBoard::Drain(int timeout_ms) {
  can::Frame f;
  int64_t ts = 0;
  uint32_t err_class = 0;
  for (int wait = timeout_ms;; wait = 0) {
    const RecvResult r = socket_.Receive(&f, &ts, wait, &err_class);
    if (r == RecvResult::kFrame) {
      Handle(f, ts);
    } else if (r == RecvResult::kErrorFrame) {
      f.id = err_class;
      log_.Log(ts, f, true);
    } else {
      return;
    }
    if (config_.lockstep && (sync_seen_ || end_seen_)) {
      return;
    }
  }
}

TickStart SocketCanBoard::BeginTick(int timeout_ms) {
  ++stats_.ticks;
  frames_this_tick_ = 0;
  if (!config_.lockstep) {
    Drain(0);
    RunWatchdogs();
    if (end_seen_) {
      return TickStart::kEnd;
    }
    return socket_.is_down() ? TickStart::kDown : TickStart::kReady;
  }
  sync_seen_ = false;
  const int64_t deadline = MonotonicNs() + int64_t{timeout_ms} * 1'000'000;
  while (!sync_seen_ && !end_seen_) {
    const int64_t left_ms = (deadline - MonotonicNs()) / 1'000'000;
    if (left_ms < 0) {
      break;
    }
    Drain(static_cast<int>(left_ms));
    if (socket_.is_down()) {
      return TickStart::kDown;
    }
  }
  if (end_seen_) {
    return TickStart::kEnd;
  }
  if (!sync_seen_) {
    return TickStart::kTimeout;
  }
  RunWatchdogs();
  return TickStart::kReady;
}

bool SocketCanBoard::WaitForImu(int timeout_ms) {
  const int64_t deadline = MonotonicNs() + int64_t{timeout_ms} * 1'000'000;
  while (stats_.imu_samples == 0 && !end_seen_) {
    const int64_t left_ms = (deadline - MonotonicNs()) / 1'000'000;
    if (left_ms < 0) {
      break;
    }
    Drain(static_cast<int>(left_ms));
  }
  return stats_.imu_samples > 0;
}

void SocketCanBoard::EndTick() {
  if (!config_.lockstep) {
    return;
  }
  const uint8_t sent = frames_this_tick_;
  Transmit(can::Encode(can::LockstepDone{step_, sent, phase_}));
  log_.Flush();
  if (commands_csv_ != nullptr) {
    std::fflush(commands_csv_);
  }
}

void SocketCanBoard::SendHello(uint32_t run_id) {
  can::LockstepControl c;
  c.op = can::LockstepOp::kHello;
  c.mode = config_.lockstep ? can::LockstepMode::kLockstep : can::LockstepMode::kRealTime;
  c.run_id = run_id;
  Transmit(can::Encode(c));
}

void SocketCanBoard::RunWatchdogs() {
  const int64_t now = int64_t{NowUsImpl()} * 1000;
  if (stats_.ticks == 1) {  // arm at the first tick, so start-up time is not a fault
    imu_wd_.Start(now);
    for (Watchdog& w : servo_wd_) {
      w.Start(now);
    }
  }
  uint8_t f = 0;
  if (imu_wd_.Expired(now)) {
    f |= can::kFaultImuStale;
  }
  if (servo_wd_[0].Expired(now)) {
    f |= can::kFaultServo1Stale;
  }
  if (servo_wd_[1].Expired(now)) {
    f |= can::kFaultServo2Stale;
  }
  if (socket_.is_down()) {
    f |= can::kFaultBusDown;
  }
  if (decoder_.counters().Errors() > 0) {
    f |= can::kFaultDecodeErrors;
  }
  const bool was_faulted = (fault_flags_ & kWatchdogFaults) != 0;
  fault_flags_ = f;
  if ((f & kWatchdogFaults) != 0 && !stats_.faulted) {
    stats_.faulted = true;
    stats_.first_fault_flags = f;
    stats_.first_fault_us = static_cast<uint32_t>(now / 1000);
    stats_.last_imu_us = static_cast<uint32_t>(imu_wd_.last_ns() / 1000);
    for (int i = 0; i < fw::kNumServos; ++i) {
      stats_.last_reply_us[i] = static_cast<uint32_t>(servo_wd_[i].last_ns() / 1000);
    }
  }
  if ((f & kWatchdogFaults) != 0 &&
      (!was_faulted || now - last_safe_ns_ >= config_.safe_resend_ns)) {
    last_safe_ns_ = now;
    SendSafe();
  }
}

void SocketCanBoard::SendSafe() {
  fw::ServoCommand safe;  // enabled = false: velocity 0, damped
  for (int i = 0; i < fw::kNumServos; ++i) {
    safe.target = last_cmd_[i].target;
    SendMit(i, safe, true);
  }
}

bool SocketCanBoard::PollImuImpl(fw::ImuSample* out) {
  if (!imu_fresh_) {
    return false;
  }
  *out = imu_;
  imu_fresh_ = false;
  return true;
}

bool SocketCanBoard::PollServoImpl(int index, fw::ServoFeedback* out) {
  if (index < 0 || index >= fw::kNumServos || !servo_fresh_[index]) {
    return false;
  }
  *out = servo_[index];
  servo_fresh_[index] = false;
  return true;
}

void SocketCanBoard::SendServoImpl(int index, const fw::ServoCommand& cmd) {
  if (index < 0 || index >= fw::kNumServos) {
    return;
  }
  last_cmd_[index] = cmd;
  // While a backend watchdog holds the servos safe, the controller's command is not sent.
  if ((fault_flags_ & kWatchdogFaults) != 0) {
    return;
  }
  SendMit(index, cmd, false);
}

void SocketCanBoard::PublishImpl(const fw::Telemetry& t) {
  phase_ = static_cast<can::Phase>(static_cast<uint8_t>(t.phase) & 3U);
  if (config_.telemetry_every_ticks == 0 || t.tick % config_.telemetry_every_ticks != 0) {
    return;
  }
  uint8_t flags = fault_flags_;
  if (t.flags & fw::flags::kImuStale) {
    flags |= can::kFaultImuStale;
  }
  if (t.flags & fw::flags::kServoStale) {
    flags |= can::kFaultServo1Stale | can::kFaultServo2Stale;
  }
  if (t.flags & fw::flags::kFaultMask & ~(fw::flags::kImuStale | fw::flags::kServoStale)) {
    flags |= can::kFaultController;
  }
  Transmit(can::Encode(can::TelemetryStatus{telemetry_seq_++, phase_, flags, t.time_us / 1000}));
  can::TelemetryAttitude a;
  a.psi_bam16 = Top16(t.psi);
  a.theta_bam16 = Top16(t.theta);
  a.action = t.action < can::kActionCount ? t.action : can::kNoAction;
  a.state_index = static_cast<uint16_t>(t.state_index > 0xFFFFU ? 0xFFFFU : t.state_index);
  Transmit(can::Encode(a));
  can::TelemetryServo s;
  for (int i = 0; i < fw::kNumServos; ++i) {
    s.target_bam16[i] = Top16(last_cmd_[i].target);
    s.command_mrad_s[i] = MilliSat(last_cmd_[i].velocity_rad_s);
  }
  Transmit(can::Encode(s));
}

}  // namespace felis::hal::socketcan

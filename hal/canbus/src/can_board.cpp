// SPDX-License-Identifier: MIT
#include "felis/hal/canbus/can_board.hpp"

#include "felis/can/ids.hpp"
#include "felis/hal/canbus/units.hpp"

namespace felis::hal::canbus {
namespace {

constexpr uint8_t kWatchdogFaults =
    can::kFaultImuStale | can::kFaultServo1Stale | can::kFaultServo2Stale | can::kFaultBusDown;
constexpr uint32_t kUsPerMs = 1000;

constexpr uint8_t Bit(bool on, uint8_t bit) {
  return on ? bit : uint8_t{0};
}

int16_t Top16(fw::BinaryAngle a) {
  return static_cast<int16_t>(a.Signed() >> 16);
}

int16_t MilliSat(fw::Q16 v) {
  const int64_t m = (int64_t{v.raw()} * 1000) >> 16;
  return static_cast<int16_t>(fw::Clamp<int64_t>(m, INT16_MIN, INT16_MAX));
}

}  // namespace

void CanBoard::Open(FramePort* port, const CanBoardConfig& config) {
  port_ = port;
  config_ = config;
  decoder_ = can::Decoder(config_.motors, fw::kNumServos);
  imu_wd_ = Watchdog(config_.imu_timeout_us);
  for (Watchdog& w : servo_wd_) {
    w = Watchdog(config_.servo_timeout_us);
  }
  stats_ = CanBoardStats{};
  gyro_seen_ = imu_fresh_ = sync_seen_ = end_seen_ = false;
  servo_fresh_[0] = servo_fresh_[1] = false;
  fault_flags_ = 0;
  step_ = 0;
  data_frames_since_sync_ = 0;
}

uint32_t CanBoard::NowUsImpl() {
  // Lockstep: plant time, one step = one 1 ms IMU period.
  return config_.lockstep ? step_ * kUsPerMs : port_->NowUs();
}

bool CanBoard::Transmit(const can::Frame& f) {
  if (!port_->Send(f)) {
    ++stats_.send_failed;
    return false;
  }
  if (frames_this_tick_ < UINT8_MAX) {
    ++frames_this_tick_;
  }
  return true;
}

void CanBoard::SendMit(int index, const fw::ServoCommand& cmd, bool safe) {
  const can::MitCommand m = ToMitCommand(cmd, config_.kd_velocity_unm_s_per_rad);
  if (!Transmit(can::EncodeMitCommand(config_.motors[index], m, nullptr))) {
    return;
  }
  ++(safe ? stats_.safe_commands : stats_.servo_commands);
  if (observer_ != nullptr) {
    observer_->OnServoCommand(index, m, safe);
  }
}

void CanBoard::HandleImuAccel(const can::ImuVector& accel, uint32_t now_us) {
  if (!gyro_seen_ || gyro_.seq != accel.seq) {
    return;  // unpaired half: wait for the next sample
  }
  if (stats_.imu_samples > 0) {
    stats_.imu_seq_gaps += static_cast<uint16_t>(accel.seq - imu_seq_last_ - 1);
  }
  imu_seq_last_ = accel.seq;
  for (int a = 0; a < 3; ++a) {
    imu_.gyro_raw[a] = gyro_.raw[a];
    imu_.accel_raw[a] = accel.raw[a];
  }
  imu_.timestamp_us = now_us;
  imu_fresh_ = true;
  gyro_seen_ = false;
  imu_wd_.Feed(now_us);
  ++stats_.imu_samples;
}

void CanBoard::Handle(const can::Frame& f) {
  can::Message m;
  if (decoder_.Decode(f, &m) != can::Status::kOk) {
    return;  // counted by the decoder; a lockstep SYNC then reports it missing
  }
  const uint32_t now_us = NowUsImpl();
  switch (m.kind) {
    case can::Kind::kMitReply: {
      const uint32_t i = m.motor_index;
      servo_[i] = FromMitReply(m.mit_reply, now_us);
      servo_fresh_[i] = true;
      servo_wd_[i].Feed(now_us);
      ++stats_.replies[i];
      break;
    }
    case can::Kind::kImuGyro:
      gyro_ = m.imu;
      gyro_seen_ = true;
      break;
    case can::Kind::kImuAccel:
      HandleImuAccel(m.imu, now_us);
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

void CanBoard::Drain(uint32_t wait_us) {
  can::Frame f;
  for (uint32_t wait = wait_us; port_->Receive(&f, wait); wait = 0) {
    Handle(f);
    if (config_.lockstep && (sync_seen_ || end_seen_)) {
      return;
    }
  }
}

TickStart CanBoard::BeginTick(uint32_t timeout_ms) {
  ++stats_.ticks;
  frames_this_tick_ = 0;
  if (!config_.lockstep) {
    Drain(0);
    RunWatchdogs();
    if (end_seen_) {
      return TickStart::kEnd;
    }
    return port_->IsDown() ? TickStart::kDown : TickStart::kReady;
  }
  sync_seen_ = false;
  const uint32_t start_us = port_->NowUs();
  const uint32_t timeout_us = timeout_ms * kUsPerMs;
  for (uint32_t waited_us = 0; !sync_seen_ && !end_seen_ && waited_us < timeout_us;
       waited_us = port_->NowUs() - start_us) {
    Drain(timeout_us - waited_us);
    if (port_->IsDown()) {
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

bool CanBoard::WaitForImu(uint32_t timeout_ms) {
  const uint32_t start_us = port_->NowUs();
  const uint32_t timeout_us = timeout_ms * kUsPerMs;
  for (uint32_t waited_us = 0; stats_.imu_samples == 0 && !end_seen_ && waited_us < timeout_us;
       waited_us = port_->NowUs() - start_us) {
    Drain(timeout_us - waited_us);
  }
  return stats_.imu_samples > 0;
}

void CanBoard::EndTick() {
  if (config_.lockstep) {
    const uint8_t sent = frames_this_tick_;
    Transmit(can::Encode(can::LockstepDone{step_, sent, phase_}));
  }
  port_->Flush();
}

void CanBoard::SendHello(uint32_t run_id) {
  can::LockstepControl c;
  c.op = can::LockstepOp::kHello;
  c.mode = config_.lockstep ? can::LockstepMode::kLockstep : can::LockstepMode::kRealTime;
  c.run_id = run_id;
  Transmit(can::Encode(c));
  port_->Flush();
}

void CanBoard::RunWatchdogs() {
  const uint32_t now = NowUsImpl();
  if (stats_.ticks == 1) {  // arm at the first tick, so start-up time is not a fault
    imu_wd_.Start(now);
    for (Watchdog& w : servo_wd_) {
      w.Start(now);
    }
  }
  const uint8_t f =
      static_cast<uint8_t>(Bit(imu_wd_.Expired(now), can::kFaultImuStale) |
                           Bit(servo_wd_[0].Expired(now), can::kFaultServo1Stale) |
                           Bit(servo_wd_[1].Expired(now), can::kFaultServo2Stale) |
                           Bit(port_->IsDown(), can::kFaultBusDown) |
                           Bit(decoder_.counters().Errors() > 0, can::kFaultDecodeErrors));
  const bool was_faulted = (fault_flags_ & kWatchdogFaults) != 0;
  fault_flags_ = f;
  if ((f & kWatchdogFaults) == 0) {
    return;
  }
  if (!stats_.faulted) {
    stats_.faulted = true;
    stats_.first_fault_flags = f;
    stats_.first_fault_us = now;
    stats_.last_imu_us = imu_wd_.last_us();
    for (int i = 0; i < fw::kNumServos; ++i) {
      stats_.last_reply_us[i] = servo_wd_[i].last_us();
    }
  }
  if (!was_faulted || now - last_safe_us_ >= config_.safe_resend_us) {
    last_safe_us_ = now;
    SendSafe();
  }
}

void CanBoard::SendSafe() {
  fw::ServoCommand safe;  // enabled = false: velocity 0, damped
  for (int i = 0; i < fw::kNumServos; ++i) {
    safe.target = last_cmd_[i].target;
    SendMit(i, safe, true);
  }
}

bool CanBoard::PollImuImpl(fw::ImuSample* out) {
  if (imu_device_ != nullptr) {
    if (!imu_device_->Poll(out)) {
      return false;
    }
    imu_wd_.Feed(NowUsImpl());
    ++stats_.imu_samples;
    return true;
  }
  if (!imu_fresh_) {
    return false;
  }
  *out = imu_;
  imu_fresh_ = false;
  return true;
}

bool CanBoard::PollServoImpl(int index, fw::ServoFeedback* out) {
  if (index < 0 || index >= fw::kNumServos || !servo_fresh_[index]) {
    return false;
  }
  *out = servo_[index];
  servo_fresh_[index] = false;
  return true;
}

void CanBoard::SendServoImpl(int index, const fw::ServoCommand& cmd) {
  if (index < 0 || index >= fw::kNumServos) {
    return;
  }
  last_cmd_[index] = cmd;
  // While a watchdog holds the servos safe, the controller's command is not sent.
  if ((fault_flags_ & kWatchdogFaults) != 0) {
    return;
  }
  SendMit(index, cmd, false);
}

void CanBoard::PublishImpl(const fw::Telemetry& t) {
  phase_ = ToWirePhase(t.phase);
  if (config_.telemetry_every_ticks != 0 && t.tick % config_.telemetry_every_ticks == 0) {
    PublishTelemetry(t);
  }
}

void CanBoard::PublishTelemetry(const fw::Telemetry& t) {
  constexpr uint16_t kOtherFaults =
      fw::flags::kFaultMask & ~(fw::flags::kImuStale | fw::flags::kServoStale);
  const uint8_t flags = static_cast<uint8_t>(
      fault_flags_ | Bit((t.flags & fw::flags::kImuStale) != 0, can::kFaultImuStale) |
      Bit((t.flags & fw::flags::kServoStale) != 0,
          can::kFaultServo1Stale | can::kFaultServo2Stale) |
      Bit((t.flags & kOtherFaults) != 0, can::kFaultController));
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

}  // namespace felis::hal::canbus

// SPDX-License-Identifier: MIT
#include "peer.hpp"

#include <cstdio>

#include "felis/can/decoder.hpp"
#include "felis/hal/socketcan/can_socket.hpp"

namespace felis::hil {
namespace {

namespace sc = felis::hal::socketcan;

can::Frame ReplyFor(const can::MotorConfig& m, const can::MitCommand& c) {
  return can::EncodeMitReply(m, can::MitReply{m.node_id, c.position_urad, c.velocity_urad_s, 0},
                             nullptr);
}

}  // namespace

int RunPeer(const PeerOptions& o) {
  const can::MotorConfig motors[2] = {can::DefaultServoConfig(1), can::DefaultServoConfig(2)};
  can::Decoder dec(motors, 2);
  sc::CanSocket s;
  if (!s.Open(o.iface, {{1}, {2}, {can::kLockstepDoneId}, {can::kLockstepControlId}})) {
    std::fprintf(stderr, "peer: %s\n", s.error().c_str());
    return 2;
  }
  can::Frame f;
  can::Message m;
  can::MitCommand last[2];
  int64_t ts = 0;
  if (!o.lockstep) {
    const int64_t end = sc::MonotonicNs() + int64_t{o.run_ms} * 1'000'000;
    int64_t next_imu = sc::MonotonicNs();
    uint16_t seq = 0;
    while (sc::MonotonicNs() < end) {
      const int64_t now = sc::MonotonicNs();
      if (o.imu && now >= next_imu) {
        can::ImuVector g{seq, {1, -2, 3}}, a{seq, {0, 0, 2048}};
        s.Send(can::EncodeImuGyro(g));
        s.Send(can::EncodeImuAccel(a));
        ++seq;
        next_imu += 1'000'000;
      }
      // poll() has 1 ms resolution: the IMU runs at about 1 kHz, replies go out at once.
      if (s.Receive(&f, &ts, 1) == sc::RecvResult::kFrame &&
          dec.Decode(f, &m) == can::Status::kOk && m.kind == can::Kind::kMitCommand) {
        last[m.motor_index] = m.mit_command;
        s.Send(ReplyFor(motors[m.motor_index], m.mit_command));
      }
    }
    return 0;
  }
  // Lockstep: wait for HELLO, then per step: IMU, both replies, SYNC; wait for DONE(step).
  for (;;) {
    if (s.Receive(&f, &ts, 5000) != sc::RecvResult::kFrame) {
      return 3;
    }
    if (dec.Decode(f, &m) == can::Status::kOk && m.kind == can::Kind::kLockstepControl &&
        m.control.op == can::LockstepOp::kHello) {
      break;
    }
  }
  int errors = 0;
  for (uint32_t step = 0; step < o.lockstep_steps; ++step) {
    const uint16_t seq = static_cast<uint16_t>(step);
    s.Send(can::EncodeImuGyro(can::ImuVector{seq, {static_cast<int16_t>(step & 0x7FF), 0, 0}}));
    s.Send(can::EncodeImuAccel(can::ImuVector{seq, {0, 0, 2048}}));
    s.Send(ReplyFor(motors[0], last[0]));
    s.Send(ReplyFor(motors[1], last[1]));
    s.Send(can::Encode(can::LockstepSync{step, 4}));
    bool done = false;
    while (!done) {
      if (s.Receive(&f, &ts, 2000) != sc::RecvResult::kFrame) {
        return 4;  // controller silent
      }
      if (dec.Decode(f, &m) != can::Status::kOk) {
        continue;
      }
      if (m.kind == can::Kind::kMitCommand) {
        last[m.motor_index] = m.mit_command;
      }
      if (m.kind == can::Kind::kLockstepDone) {
        if (m.done.step != step) {
          ++errors;
        }
        done = true;
      }
    }
  }
  can::LockstepControl end;
  end.op = can::LockstepOp::kEnd;
  s.Send(can::Encode(end));
  return errors == 0 ? 0 : 5;
}

}  // namespace felis::hil

// SPDX-License-Identifier: MIT
// HIL test of the lockstep handshake (docs/can.md) on a real kernel's vcan:
//   1. SocketCanBoard in lockstep against a forked plant stand-in (300 steps)
//   2. felis-fw (the firmware core on hal/socketcan) in lockstep through a scripted fall
// Prints "HIL_LOCKSTEP PASS" and exits 0 only if every check passed.
// Usage: hil_lockstep_test [--iface vcan0] [--log-dir DIR]
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "felis/can/decoder.hpp"
#include "felis/hal/canbus/can_board.hpp"
#include "felis/hal/canbus/units.hpp"
#include "felis/hal/socketcan/board.hpp"
#include "felis/hal/socketcan/can_socket.hpp"
#include "hil_common.hpp"
#include "peer.hpp"

namespace sc = felis::hal::socketcan;
namespace canbus = felis::hal::canbus;
namespace can = felis::can;
namespace fw = felis::fw;
using felis::hil::g_iface;
using felis::hil::g_log_dir;
using felis::hil::SleepUntil;
using felis::hil::StartPeer;
using felis::hil::StopPeer;

namespace {

void TestLockstep() {
  felis::hil::PeerOptions o;
  o.iface = g_iface;
  o.lockstep = true;
  o.lockstep_steps = 300;
  const pid_t pid = StartPeer(o);
  sc::BoardConfig cfg;
  cfg.iface = g_iface;
  cfg.bus.lockstep = true;
  cfg.log_path = g_log_dir + "/hil_lockstep.log";
  sc::SocketCanBoard board;
  CHECK(board.Open(cfg), "%s", board.error().c_str());
  canbus::CanBoard& bus = board.bus();
  bus.SendHello(1);
  uint32_t expected = 0, wrong = 0, hellos = 1;
  const int64_t t0 = sc::MonotonicNs();
  for (;;) {
    const canbus::TickStart t = bus.BeginTick(100);
    if (t == canbus::TickStart::kTimeout && expected == 0 && hellos < 50) {
      bus.SendHello(1);  // the plant may not have been listening yet
      ++hellos;
      continue;
    }
    if (t != canbus::TickStart::kReady) {
      break;
    }
    fw::ImuSample imu;
    const bool fresh = bus.PollImu(&imu);
    if (bus.step() != expected || bus.NowUs() != expected * 1000U || !fresh ||
        imu.gyro_raw[0] != static_cast<int16_t>(expected & 0x7FF)) {
      ++wrong;
    }
    if (expected % 20 == 0) {
      fw::ServoCommand c;
      c.enabled = true;
      c.velocity_rad_s = fw::Q16::FromInt(1);
      for (int i = 0; i < 2; ++i) {
        bus.SendServo(i, c);
      }
    }
    bus.EndTick();
    ++expected;
  }
  const double secs = static_cast<double>(sc::MonotonicNs() - t0) / 1e9;
  const int peer_rc = StopPeer(pid, false);
  CHECK(expected == o.lockstep_steps, "lockstep ran %u of %u steps", expected, o.lockstep_steps);
  CHECK(wrong == 0, "%u steps with wrong step/time/IMU", wrong);
  CHECK(peer_rc == 0, "plant stand-in exit %d", peer_rc);
  CHECK(bus.stats().lockstep_missing == 0, "missing data frames");
  std::printf("LOCKSTEP %u steps in %.3f s (%.0f steps/s, %u hello)\n", expected, secs,
              expected / secs, hellos);
}

std::string FindFelisFw() {
  if (const char* env = std::getenv("FELIS_FW")) {
    return env;
  }
  char self[4096];
  const ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
  if (n > 0) {
    self[n] = '\0';
    std::string dir(self);
    dir = dir.substr(0, dir.rfind('/'));
    if (access((dir + "/felis-fw").c_str(), X_OK) == 0) {
      return dir + "/felis-fw";
    }
  }
  return "/aux/felis-fw";
}

// felis-fw (the real firmware core on hal/socketcan) in lockstep against a scripted plant
// stand-in: held upside down (accel -1 local g on z) for 100 steps, free fall (0) until step
// 400, an impact (20000 counts, ~10 g) for 5 steps, then resting; CONTROL end at step 450.
// The firmware must report falling right after the release and landed at the impact, send
// its servo commands every 20 steps and publish telemetry, all decoding cleanly.
void TestFelisFwLockstep() {
  const std::string bin = FindFelisFw();
  const std::string log = g_log_dir + "/felis_fw_lockstep.log";
  CHECK(access(bin.c_str(), X_OK) == 0, "felis-fw not found at %s", bin.c_str());
  if (access(bin.c_str(), X_OK) != 0) {
    return;
  }
  sc::CanSocket s;
  CHECK(s.Open(g_iface, {{1},
                         {2},
                         {can::kLockstepDoneId},
                         {can::kLockstepControlId},
                         {can::kTelemetryStatusId},
                         {can::kTelemetryAttitudeId},
                         {can::kTelemetryServoId}}),
        "%s", s.error().c_str());
  std::fflush(stdout);
  const pid_t pid = fork();
  if (pid == 0) {
    const std::string csv = g_log_dir + "/felis_fw_lockstep_commands.csv";
    execl(bin.c_str(), "felis-fw", "--can", g_iface.c_str(), "--zero-table", "--lockstep", "--log",
          log.c_str(), "--commands", csv.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  const can::MotorConfig motors[2] = {can::DefaultServoConfig(1), can::DefaultServoConfig(2)};
  can::Decoder dec(motors, 2);
  can::Frame f;
  can::Message m;
  int64_t ts = 0;
  bool hello = false;
  for (int i = 0; i < 200 && !hello; ++i) {
    if (s.Receive(&f, &ts, 50) == sc::RecvResult::kFrame && dec.Decode(f, &m) == can::Status::kOk &&
        m.kind == can::Kind::kLockstepControl && m.control.op == can::LockstepOp::kHello) {
      hello = true;
    }
  }
  CHECK(hello, "no hello from felis-fw");
  can::MitCommand last[2];
  int release_step = -1, landed_step = -1, commands = 0, telemetry = 0, moving = 0;
  uint32_t fault_steps = 0, bad_done = 0;
  const uint32_t steps = hello ? 450 : 0;
  const int64_t t0 = sc::MonotonicNs();
  for (uint32_t k = 0; k < steps; ++k) {
    int16_t az = -512;
    if (k >= 100) {
      az = 0;
    }
    if (k >= 400) {
      az = 20000;
    }
    if (k >= 405) {
      az = 512;
    }
    const uint16_t seq = static_cast<uint16_t>(k);
    s.Send(can::EncodeImuGyro(can::ImuVector{seq, {0, 0, 0}}));
    s.Send(can::EncodeImuAccel(can::ImuVector{seq, {0, 0, az}}));
    for (int i = 0; i < 2; ++i) {
      s.Send(can::EncodeMitReply(
          motors[i], can::MitReply{motors[i].node_id, last[i].position_urad, 0, 0}, nullptr));
    }
    s.Send(can::Encode(can::LockstepSync{k, 4}));
    uint32_t frames = 0;
    for (bool done = false; !done;) {
      if (s.Receive(&f, &ts, 2000) != sc::RecvResult::kFrame) {
        CHECK(false, "felis-fw silent at step %u", k);
        k = steps;
        break;
      }
      if (dec.Decode(f, &m) != can::Status::kOk) {
        continue;
      }
      if (m.kind == can::Kind::kLockstepDone) {
        done = true;
        if (m.done.step != k || m.done.data_frames != frames) {
          ++bad_done;
        }
        if (m.done.phase == can::WirePhase::kFalling && release_step < 0) {
          release_step = static_cast<int>(k);
        }
        if (m.done.phase == can::WirePhase::kLanded && landed_step < 0) {
          landed_step = static_cast<int>(k);
        }
        if (m.done.phase == can::WirePhase::kFault) {
          ++fault_steps;
        }
        continue;
      }
      ++frames;
      if (m.kind == can::Kind::kMitCommand) {
        ++commands;
        last[m.motor_index] = m.mit_command;
        if (std::abs(m.mit_command.velocity_urad_s) > 100000) {
          ++moving;
        }
      } else if (m.kind == can::Kind::kTelemetryStatus) {
        ++telemetry;
      }
    }
  }
  can::LockstepControl end;
  end.op = can::LockstepOp::kEnd;
  s.Send(can::Encode(end));
  const double secs = static_cast<double>(sc::MonotonicNs() - t0) / 1e9;
  const int rc = StopPeer(pid, false);
  std::printf(
      "FELIS_FW lockstep: %u steps in %.3f s, release seen at step %d, landed at %d, "
      "%d servo commands (%d moving), %d telemetry status frames, exit %d\n",
      steps, secs, release_step, landed_step, commands, moving, telemetry, rc);
  CHECK(rc == 0, "felis-fw exit %d", rc);
  CHECK(bad_done == 0, "%u DONE frames with a wrong step or frame count", bad_done);
  CHECK(fault_steps == 0, "felis-fw in fault for %u steps", fault_steps);
  // Release after freefall_samples (3) free-fall samples; impact detected on its first sample.
  CHECK(release_step >= 100 && release_step <= 110, "release at step %d", release_step);
  CHECK(landed_step >= 400 && landed_step <= 405, "landed at step %d", landed_step);
  // One command per servo every 20 steps (23 servo ticks in 0..449); the policy ticks while
  // falling (release, +100, +200: at most 4) may add one each.
  CHECK(commands >= 2 * 23 && commands <= 2 * (23 + 4), "%d servo commands in 450 steps", commands);
  CHECK(moving > 0, "no servo command asked for motion during the fall");
  CHECK(telemetry >= 44, "%d telemetry status frames (100 Hz)", telemetry);
}

}  // namespace

int main(int argc, char** argv) {
  felis::hil::ParseArgs(argc, argv);
  TestLockstep();
  TestFelisFwLockstep();
  return felis::hil::Finish("HIL_LOCKSTEP");
}

// SPDX-License-Identifier: MIT
// HIL test of hal/socketcan on a real kernel's vcan (in the QEMU VM, or on a host vcan0):
//   1. raw sockets: delivery, ID filters, kernel timestamps
//   2. MIT command/reply round trip against a forked servo peer: latency (median, p99) and
//      pipelined frames/s (printed, never a pass/fail criterion)
//   3. the SocketCanBoard in real time: IMU pairing, replies, telemetry, candump log; then the
//      peer is stopped (SIGSTOP) and the watchdogs must raise the faults and put the safe
//      command on the bus within 50 ms of their timeouts
//   4. interface down/up: send reports down, the socket recovers once the interface is up
// Prints "HIL_SOCKETCAN PASS" and exits 0 only if every check passed (hil_lockstep_test does
// the lockstep handshake and felis-fw). Usage: hil_socketcan_test [--iface vcan0] [--log-dir DIR]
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

void TestRawSockets() {
  sc::CanSocket a, b;
  CHECK(a.Open(g_iface, {}), "%s", a.error().c_str());
  CHECK(b.Open(g_iface, {{can::kImuGyroId}}), "%s", b.error().c_str());
  can::ImuVector v{7, {1, 2, 3}};
  CHECK(a.Send(can::EncodeImuAccel(v)) == sc::SendResult::kOk, "send accel");
  CHECK(a.Send(can::EncodeImuGyro(v)) == sc::SendResult::kOk, "send gyro");
  can::Frame f;
  int64_t ts = 0;
  CHECK(b.Receive(&f, &ts, 1000) == sc::RecvResult::kFrame, "filtered receive");
  CHECK(f.id == can::kImuGyroId, "filter let 0x%X through (only 0x020 expected)", f.id);
  const int64_t age_ms = (sc::RealtimeNs() - ts) / 1'000'000;
  CHECK(age_ms >= 0 && age_ms < 1000, "kernel timestamp %lld ms old",
        static_cast<long long>(age_ms));
  CHECK(b.Receive(&f, &ts, 50) == sc::RecvResult::kNone, "nothing else may pass the filter");
  std::printf("raw: filtered delivery and kernel timestamps OK\n");
}

void TestRoundTrip() {
  felis::hil::PeerOptions o;
  o.iface = g_iface;
  o.imu = false;
  o.run_ms = 20000;
  const pid_t pid = StartPeer(o);
  sc::CanSocket s;
  CHECK(s.Open(g_iface, {{can::kMitMasterId}}), "%s", s.error().c_str());
  const can::MotorConfig m1 = can::DefaultServoConfig(1);
  const can::MotorConfig motors[1] = {m1};
  std::vector<double> rtt_us;
  const int n = 1000;
  int lost = 0, mismatched = 0;
  for (int i = 0; i < n; ++i) {
    can::MitCommand c;
    c.position_urad = (i % 2000 - 1000) * 1000;
    c.velocity_urad_s = (i % 100) * 10000;
    const can::Frame cmd = can::EncodeMitCommand(m1, c, nullptr);
    const int64_t t0 = sc::MonotonicNs();
    s.Send(cmd);
    can::Frame r;
    int64_t ts = 0;
    if (s.Receive(&r, &ts, 1000) != sc::RecvResult::kFrame) {
      ++lost;
      continue;
    }
    const int64_t t1 = sc::MonotonicNs();
    can::MitReply rep;
    if (can::DecodeMitReply(motors, 1, r, &rep, nullptr) != can::Status::kOk ||
        std::abs(rep.position_urad - c.position_urad) > 62) {
      ++mismatched;
    }
    rtt_us.push_back(static_cast<double>(t1 - t0) / 1000.0);
  }
  CHECK(lost == 0 && mismatched == 0, "lost %d, mismatched %d of %d", lost, mismatched, n);
  if (!rtt_us.empty()) {
    std::sort(rtt_us.begin(), rtt_us.end());
    auto pct = [&](double p) {
      return rtt_us[std::min(rtt_us.size() - 1,
                             static_cast<size_t>(p * static_cast<double>(rtt_us.size())))];
    };
    std::printf(
        "LATENCY mit round trip over %zu frames (us): min %.1f median %.1f p99 %.1f max %.1f\n",
        rtt_us.size(), rtt_us.front(), pct(0.5), pct(0.99), rtt_us.back());
  }
  // Pipelined: keep 16 commands outstanding; frames/s counts both directions.
  const int total = 5000, window = 16;
  int sent = 0, received = 0;
  const int64_t t0 = sc::MonotonicNs();
  while (received < total) {
    while (sent < total && sent - received < window) {
      if (s.Send(can::EncodeMitCommand(m1, can::MitCommand{}, nullptr)) != sc::SendResult::kOk) {
        break;
      }
      ++sent;
    }
    can::Frame r;
    int64_t ts = 0;
    if (s.Receive(&r, &ts, 1000) != sc::RecvResult::kFrame) {
      break;
    }
    ++received;
  }
  const double secs = static_cast<double>(sc::MonotonicNs() - t0) / 1e9;
  CHECK(received == total, "pipelined: %d of %d replies", received, total);
  std::printf("THROUGHPUT %.0f frames/s (%d commands + %d replies in %.3f s, window %d)\n",
              (sent + received) / secs, sent, received, secs, window);
  StopPeer(pid, true);
}

void TestBoardRealTimeAndWatchdogs() {
  felis::hil::PeerOptions o;
  o.iface = g_iface;
  o.run_ms = 5000;
  const pid_t pid = StartPeer(o);
  sc::CanSocket monitor;  // sees the safe commands on the bus
  CHECK(monitor.Open(g_iface, {{1}, {2}}), "%s", monitor.error().c_str());
  sc::BoardConfig cfg;
  cfg.iface = g_iface;
  cfg.log_path = g_log_dir + "/hil_realtime.log";
  // A loaded TCG host stalls the whole VM now and then (measured: up to ~180 ms at load 7 on
  // 2 cores), which trips the default timeouts (10 and 60 ms) with a live peer, correctly: the
  // data is stale. Longer timeouts keep the alive phase clean; the watchdog logic is the same.
  cfg.bus.imu_timeout_us = 100'000;
  cfg.bus.servo_timeout_us = 150'000;
  sc::SocketCanBoard board;
  CHECK(board.Open(cfg), "%s", board.error().c_str());
  canbus::CanBoard& bus = board.bus();
  std::FILE* cmd_csv = std::fopen((g_log_dir + "/hil_realtime_commands.csv").c_str(), "w");
  CHECK(cmd_csv != nullptr, "commands csv");
  if (cmd_csv) {
    std::fprintf(cmd_csv, "servo,position_urad,velocity_urad_s,kd_unm_s_per_rad\n");
  }
  // Wall-clock phases: 600 ms alive, then 400 ms with the peer stopped. Ticks are nominally
  // 1 ms, but a loaded TCG host can stall the VM for tens of ms, so the fault latencies are
  // measured on the clock, not in ticks.
  const int64_t alive_ns = 600'000'000, silent_ns = 400'000'000;
  const int64_t t_start = sc::MonotonicNs();
  int64_t next = t_start, t_stop = 0;
  uint8_t faults_while_alive = 0;
  uint64_t commands_alive[2] = {0, 0};
  int64_t imu_fault_ns = -1, servo_fault_ns = -1;
  int64_t imu_fault_age_ns = -1, servo_fault_age_ns = -1;  // fault time - last feed
  fw::Telemetry tel;
  for (int tick = 0;; ++tick) {
    const int64_t now = sc::MonotonicNs();
    if (t_stop == 0 && now - t_start >= alive_ns) {
      kill(pid, SIGSTOP);  // the peer goes silent: no IMU, no replies
      t_stop = sc::MonotonicNs();
    }
    if (t_stop != 0 && now - t_stop >= silent_ns) {
      break;
    }
    bus.BeginTick(0);
    fw::ImuSample imu;
    fw::ServoFeedback fb;
    bus.PollImu(&imu);
    for (int i = 0; i < 2; ++i) {
      bus.PollServo(i, &fb);
    }
    if (tick % 20 == 0) {
      for (int i = 0; i < 2; ++i) {
        fw::ServoCommand c;
        c.enabled = true;
        c.velocity_rad_s = fw::Q16::FromRaw((tick * 97 % 400000) - 200000 + i * 1000);
        c.target = fw::BinaryAngle::FromSigned(tick * 1000000 * (i == 0 ? 1 : -1));
        bus.SendServo(i, c);
        if (t_stop == 0) {
          ++commands_alive[i];
        }
        if (cmd_csv && (bus.fault_flags() & 0x0F) == 0) {
          const can::MitCommand m = canbus::ToMitCommand(c, cfg.bus.kd_velocity_unm_s_per_rad);
          std::fprintf(cmd_csv, "%d,%d,%d,%d\n", i + 1, m.position_urad, m.velocity_urad_s,
                       m.kd_unm_s_per_rad);
        }
      }
    }
    tel.tick = static_cast<uint32_t>(tick);
    tel.time_us = bus.NowUs();
    bus.Publish(tel);
    const uint8_t f = bus.fault_flags();
    const int64_t after = sc::MonotonicNs();
    if (t_stop == 0 && tick >= 50) {
      faults_while_alive |= f;
    }
    const int64_t board_ns = int64_t{bus.NowUs()} * 1000;
    if (t_stop != 0 && imu_fault_ns < 0 && (f & can::kFaultImuStale)) {
      imu_fault_ns = after - t_stop;
      imu_fault_age_ns = board_ns - int64_t{bus.imu_watchdog().last_us()} * 1000;
    }
    if (t_stop != 0 && servo_fault_ns < 0 && (f & can::kFaultServo1Stale) &&
        (f & can::kFaultServo2Stale)) {
      servo_fault_ns = after - t_stop;
      servo_fault_age_ns = board_ns - int64_t{std::min(bus.servo_watchdog(0).last_us(),
                                                       bus.servo_watchdog(1).last_us())} *
                                          1000;
    }
    next += 1'000'000;
    SleepUntil(next);
    if (sc::MonotonicNs() - next > 5'000'000) {
      next = sc::MonotonicNs();  // stalled: no burst
    }
  }
  if (cmd_csv) {
    std::fclose(cmd_csv);
  }
  const canbus::CanBoardStats& st = bus.stats();
  std::printf("board: %llu IMU samples (%llu lost), replies %llu/%llu, %llu commands, %llu safe\n",
              static_cast<unsigned long long>(st.imu_samples),
              static_cast<unsigned long long>(st.imu_seq_gaps),
              static_cast<unsigned long long>(st.replies[0]),
              static_cast<unsigned long long>(st.replies[1]),
              static_cast<unsigned long long>(st.servo_commands),
              static_cast<unsigned long long>(st.safe_commands));
  // vcan never loses frames: every IMU sample pairs up and the sequence has no gap.
  CHECK(st.imu_samples >= 100 && st.imu_seq_gaps == 0, "IMU samples %llu, %llu lost",
        static_cast<unsigned long long>(st.imu_samples),
        static_cast<unsigned long long>(st.imu_seq_gaps));
  // Every command sent while the peer was alive is answered (the last may be in flight).
  for (int i = 0; i < 2; ++i) {
    CHECK(commands_alive[i] >= 3 && st.replies[i] + 1 >= commands_alive[i],
          "servo %d: %llu replies to %llu commands", i + 1,
          static_cast<unsigned long long>(st.replies[i]),
          static_cast<unsigned long long>(commands_alive[i]));
  }
  CHECK(faults_while_alive == 0, "faults 0x%02X while the peer was alive", faults_while_alive);
  CHECK(bus.decoder().counters().Errors() == 0, "decode errors");
  // A fault is raised no earlier than the timeout after the last sample/reply and within 50 ms
  // of it; seen from the stop, within timeout + 50 ms.
  const long long imu_ms = imu_fault_ns / 1'000'000, servo_ms = servo_fault_ns / 1'000'000;
  const long long imu_age = imu_fault_age_ns / 1'000'000,
                  servo_age = servo_fault_age_ns / 1'000'000;
  const long long imu_to = cfg.bus.imu_timeout_us / 1000,
                  servo_to = cfg.bus.servo_timeout_us / 1000;
  std::printf(
      "WATCHDOG silent peer: IMU fault %lld ms after the stop, %lld ms after the last sample "
      "(timeout %lld); servo fault %lld ms after the stop, %lld ms after the last reply "
      "(timeout %lld)\n",
      imu_ms, imu_age, imu_to, servo_ms, servo_age, servo_to);
  CHECK(imu_fault_ns >= 0 && imu_ms <= imu_to + 50, "IMU fault %lld ms after stop", imu_ms);
  CHECK(servo_fault_ns >= 0 && servo_ms <= servo_to + 50, "servo fault %lld ms after stop",
        servo_ms);
  CHECK(imu_age >= imu_to && imu_age <= imu_to + 50, "IMU fault at age %lld ms", imu_age);
  CHECK(servo_age >= servo_to && servo_age <= servo_to + 50, "servo fault at age %lld ms",
        servo_age);
  CHECK(st.safe_commands >= 2, "safe commands %llu",
        static_cast<unsigned long long>(st.safe_commands));
  // The last servo frames on the bus must be safe commands: kp = 0, velocity within one step of 0.
  const can::MotorConfig motors[2] = {can::DefaultServoConfig(1), can::DefaultServoConfig(2)};
  can::Decoder dec(motors, 2);
  can::Frame f;
  int64_t ts = 0;
  can::Message last[2];
  while (monitor.Receive(&f, &ts, 0) == sc::RecvResult::kFrame) {
    can::Message m;
    if (dec.Decode(f, &m) == can::Status::kOk && m.kind == can::Kind::kMitCommand) {
      last[m.motor_index] = m;
    }
  }
  for (int i = 0; i < 2; ++i) {
    CHECK(last[i].kind == can::Kind::kMitCommand && last[i].mit_command.kp_unm_per_rad == 0 &&
              std::abs(last[i].mit_command.velocity_urad_s) <= 7815,
          "servo %d last command is not the safe command (v %d)", i + 1,
          last[i].mit_command.velocity_urad_s);
  }
  StopPeer(pid, true);
}

void TestInterfaceDownUp() {
  if (geteuid() != 0) {
    std::printf("NOTE iface down/up not tested: needs root to set %s down\n", g_iface.c_str());
    return;
  }
  sc::CanSocket s;
  CHECK(s.Open(g_iface, {}), "%s", s.error().c_str());
  const std::string down = "ip link set " + g_iface + " down",
                    up = "ip link set " + g_iface + " up";
  CHECK(std::system(down.c_str()) == 0, "%s", down.c_str());
  const sc::SendResult r = s.Send(can::Encode(can::TelemetryBus{}));
  CHECK(r == sc::SendResult::kDown, "send while down gave %d", static_cast<int>(r));
  can::Frame f;
  int64_t ts = 0;
  CHECK(s.Receive(&f, &ts, 10) == sc::RecvResult::kDown, "receive while down");
  CHECK(std::system(up.c_str()) == 0, "%s", up.c_str());
  usleep(30000);
  CHECK(s.Send(can::Encode(can::TelemetryBus{})) == sc::SendResult::kOk, "send after up: %s",
        s.error().c_str());
  CHECK(s.stats().down_events >= 1 && s.stats().recoveries >= 1, "down %llu recoveries %llu",
        static_cast<unsigned long long>(s.stats().down_events),
        static_cast<unsigned long long>(s.stats().recoveries));
  std::printf("iface: down detected, recovered after up (%llu recoveries)\n",
              static_cast<unsigned long long>(s.stats().recoveries));
}

}  // namespace

int main(int argc, char** argv) {
  felis::hil::ParseArgs(argc, argv);
  TestRawSockets();
  TestRoundTrip();
  TestBoardRealTimeAndWatchdogs();
  TestInterfaceDownUp();
  return felis::hil::Finish("HIL_SOCKETCAN");
}

// SPDX-License-Identifier: MIT
// HIL test of hal/socketcan on a real kernel's vcan (in the QEMU VM, or on a host vcan0):
//   1. raw sockets: delivery, ID filters, kernel timestamps
//   2. MIT command/reply round trip against a forked servo peer: latency (median, p99) and
//      pipelined frames/s (printed, never a pass/fail criterion)
//   3. the SocketCanBoard in real time: IMU pairing, replies, telemetry, candump log; then the
//      peer is stopped (SIGSTOP) and the watchdogs must raise the faults and put the safe
//      command on the bus within 50 ms of their timeouts
//   4. interface down/up: send reports down, the socket recovers once the interface is up
//   5. the lockstep handshake against a forked plant stand-in (300 steps)
//   6. felis-fw (the firmware core on hal/socketcan) in lockstep through a scripted fall
// Prints "HIL_SOCKETCAN PASS" and exits 0 only if every check passed.
// Usage: hil_socketcan_test [--iface vcan0] [--log-dir DIR]
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "felis/can/decoder.hpp"
#include "felis/hal/socketcan/board.hpp"
#include "felis/hal/socketcan/can_socket.hpp"
#include "felis/hal/socketcan/units.hpp"
#include "peer.hpp"

namespace sc = felis::hal::socketcan;
namespace can = felis::can;
namespace fw = felis::fw;

namespace {

int g_failures = 0;
#define CHECK(cond, ...)                                                  \
  do {                                                                    \
    if (!(cond)) {                                                        \
      ++g_failures;                                                       \
      std::printf("CHECK FAILED %s:%d: %s: ", __FILE__, __LINE__, #cond); \
      std::printf(__VA_ARGS__);                                           \
      std::printf("\n");                                                  \
    }                                                                     \
  } while (0)

std::string g_iface = "vcan0";
std::string g_log_dir = "/tmp";

pid_t StartPeer(const felis::hil::PeerOptions& o) {
  std::fflush(stdout);
  const pid_t pid = fork();
  if (pid == 0) {
    _exit(felis::hil::RunPeer(o));
  }
  usleep(100000);  // let the peer bind before the first frame
  return pid;
}

int StopPeer(pid_t pid, bool kill_it) {
  if (kill_it) {
    kill(pid, SIGKILL);
  }
  int st = 0;
  waitpid(pid, &st, 0);
  if (kill_it) {
    return 0;
  }
  return WIFEXITED(st) ? WEXITSTATUS(st) : 100;
}

void SleepUntil(int64_t t_ns) {
  const int64_t now = sc::MonotonicNs();
  if (t_ns > now) {
    usleep(static_cast<useconds_t>((t_ns - now) / 1000));
  }
}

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
  // A loaded TCG host stalls the VM for tens of ms: longer timeouts than the defaults (10 and
  // 60 ms) keep a live peer from tripping them; the watchdog logic is the same.
  cfg.imu_timeout_ns = 100'000'000;
  cfg.servo_timeout_ns = 150'000'000;
  sc::SocketCanBoard board;
  CHECK(board.Open(cfg), "%s", board.error().c_str());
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
    board.BeginTick(0);
    fw::ImuSample imu;
    fw::ServoFeedback fb;
    board.PollImu(&imu);
    for (int i = 0; i < 2; ++i) {
      board.PollServo(i, &fb);
    }
    if (tick % 20 == 0) {
      for (int i = 0; i < 2; ++i) {
        fw::ServoCommand c;
        c.enabled = true;
        c.velocity_rad_s = fw::Q16::FromRaw((tick * 97 % 400000) - 200000 + i * 1000);
        c.target = fw::BinaryAngle::FromSigned(tick * 1000000 * (i == 0 ? 1 : -1));
        board.SendServo(i, c);
        if (t_stop == 0) {
          ++commands_alive[i];
        }
        if (cmd_csv && (board.fault_flags() & 0x0F) == 0) {
          const can::MitCommand m = sc::ToMitCommand(c, cfg.kd_velocity_unm_s_per_rad);
          std::fprintf(cmd_csv, "%d,%d,%d,%d\n", i + 1, m.position_urad, m.velocity_urad_s,
                       m.kd_unm_s_per_rad);
        }
      }
    }
    tel.tick = static_cast<uint32_t>(tick);
    tel.time_us = board.NowUs();
    board.Publish(tel);
    const uint8_t f = board.fault_flags();
    const int64_t after = sc::MonotonicNs();
    if (t_stop == 0 && tick >= 50) {
      faults_while_alive |= f;
    }
    const int64_t board_ns = int64_t{board.NowUs()} * 1000;
    if (t_stop != 0 && imu_fault_ns < 0 && (f & can::kFaultImuStale)) {
      imu_fault_ns = after - t_stop;
      imu_fault_age_ns = board_ns - board.imu_watchdog().last_ns();
    }
    if (t_stop != 0 && servo_fault_ns < 0 && (f & can::kFaultServo1Stale) &&
        (f & can::kFaultServo2Stale)) {
      servo_fault_ns = after - t_stop;
      servo_fault_age_ns =
          board_ns - std::min(board.servo_watchdog(0).last_ns(), board.servo_watchdog(1).last_ns());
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
  const sc::BoardStats& st = board.stats();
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
    CHECK(commands_alive[i] >= 10 && st.replies[i] + 1 >= commands_alive[i],
          "servo %d: %llu replies to %llu commands", i + 1,
          static_cast<unsigned long long>(st.replies[i]),
          static_cast<unsigned long long>(commands_alive[i]));
  }
  CHECK(faults_while_alive == 0, "faults 0x%02X while the peer was alive", faults_while_alive);
  CHECK(board.decoder().counters().Errors() == 0, "decode errors");
  // A fault is raised no earlier than the timeout after the last sample/reply and within 50 ms
  // of it; seen from the stop, within timeout + 50 ms.
  const long long imu_ms = imu_fault_ns / 1'000'000, servo_ms = servo_fault_ns / 1'000'000;
  const long long imu_age = imu_fault_age_ns / 1'000'000,
                  servo_age = servo_fault_age_ns / 1'000'000;
  const long long imu_to = cfg.imu_timeout_ns / 1'000'000,
                  servo_to = cfg.servo_timeout_ns / 1'000'000;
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

void TestLockstep() {
  felis::hil::PeerOptions o;
  o.iface = g_iface;
  o.lockstep = true;
  o.lockstep_steps = 300;
  const pid_t pid = StartPeer(o);
  sc::BoardConfig cfg;
  cfg.iface = g_iface;
  cfg.lockstep = true;
  cfg.log_path = g_log_dir + "/hil_lockstep.log";
  sc::SocketCanBoard board;
  CHECK(board.Open(cfg), "%s", board.error().c_str());
  board.SendHello(1);
  uint32_t expected = 0, wrong = 0, hellos = 1;
  const int64_t t0 = sc::MonotonicNs();
  for (;;) {
    const sc::TickStart t = board.BeginTick(100);
    if (t == sc::TickStart::kTimeout && expected == 0 && hellos < 50) {
      board.SendHello(1);  // the plant may not have been listening yet
      ++hellos;
      continue;
    }
    if (t != sc::TickStart::kReady) {
      break;
    }
    fw::ImuSample imu;
    const bool fresh = board.PollImu(&imu);
    if (board.step() != expected || board.NowUs() != expected * 1000U || !fresh ||
        imu.gyro_raw[0] != static_cast<int16_t>(expected & 0x7FF)) {
      ++wrong;
    }
    if (expected % 20 == 0) {
      fw::ServoCommand c;
      c.enabled = true;
      c.velocity_rad_s = fw::Q16::FromInt(1);
      for (int i = 0; i < 2; ++i) {
        board.SendServo(i, c);
      }
    }
    board.EndTick();
    ++expected;
  }
  const double secs = static_cast<double>(sc::MonotonicNs() - t0) / 1e9;
  const int peer_rc = StopPeer(pid, false);
  CHECK(expected == o.lockstep_steps, "lockstep ran %u of %u steps", expected, o.lockstep_steps);
  CHECK(wrong == 0, "%u steps with wrong step/time/IMU", wrong);
  CHECK(peer_rc == 0, "plant stand-in exit %d", peer_rc);
  CHECK(board.stats().lockstep_missing == 0, "missing data frames");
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
        if (m.done.phase == can::Phase::kFalling && release_step < 0) {
          release_step = static_cast<int>(k);
        }
        if (m.done.phase == can::Phase::kLanded && landed_step < 0) {
          landed_step = static_cast<int>(k);
        }
        if (m.done.phase == can::Phase::kFault) {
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
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::strcmp(argv[i], "--iface") == 0) {
      g_iface = argv[i + 1];
    }
    if (std::strcmp(argv[i], "--log-dir") == 0) {
      g_log_dir = argv[i + 1];
    }
  }
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  TestRawSockets();
  TestRoundTrip();
  TestBoardRealTimeAndWatchdogs();
  TestInterfaceDownUp();
  TestLockstep();
  TestFelisFwLockstep();
  std::printf(g_failures == 0 ? "HIL_SOCKETCAN PASS\n" : "HIL_SOCKETCAN FAIL (%d checks)\n",
              g_failures);
  return g_failures == 0 ? 0 : 1;
}

// SPDX-License-Identifier: MIT
// HIL in real time and under faults on a real kernel's vcan: `felis plant --can`
// (wall-clock paced Bullet plant as both MIT servos and the IMU) against `felis-fw --can`
// (free-running 1 kHz firmware loop), two processes, no lockstep.
//   1. real time: the fall lands on its feet; frames sent/lost and the round trip are printed;
//   2. 5 % of the plant's frames dropped (in lockstep, so reproducible): still on its feet;
//   3. servo 2 silenced, 4. IMU silenced (and its frames 10 ms late): felis-fw's watchdog
//      fault comes within 50 ms of the watchdog time after the device's last frame, and from
//      then on only the safe command (velocity 0, kp 0) reaches the bus, for both servos (read
//      from the plant's candump log).
// The case is the extended policy from upside down, psi0 = 180 deg, theta0 = 0 (kCase*): the
// committed table lands it on its feet in-process (`felis drop --policy extended --psi0 180
// --json`, checked first, so a retrained table that no longer does fails loudly here, not as a
// HIL fault).
// Bullet in the TCG VM runs ~12x slower than native, too slow for 1 ms of physics per 1 ms of
// wall time, so both processes run slowed by a time scale: FELIS_HIL_TIME_SCALE, else three
// times what the in-process drop took here for the held-phase silence runs and twice that for
// the flight (doubled again while the plant cannot keep time); every time below (timeouts,
// silence, 50 ms) is plant/firmware time. The plant streams servo replies at 1 kHz (its
// default), as the in-process loop feeds the firmware.
// Files in /aux (run_vcan.sh --aux): felis, felis-fw, robot.json, extended.qtab.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "felis/can/decoder.hpp"
#include "felis/can/ids.hpp"
#include "felis/can/mit.hpp"
#include "felis/hal/socketcan/board.hpp"
#include "hil_common.hpp"

namespace sc = felis::hal::socketcan;
namespace can = felis::can;
using felis::hil::g_iface;
using felis::hil::g_log_dir;

namespace {

constexpr const char* kCasePsi0 = "180";
constexpr const char* kCaseTheta0 = "0";
constexpr int kImuTimeoutMs = 100;  // felis-fw watchdogs in the VM (README: TCG stalls)
constexpr int kServoTimeoutMs = 150;
constexpr double kFaultSlackMs = 50;  // fault within 50 ms of the watchdog time
std::string g_aux = "/aux";
int g_scale = 4;

struct LogFrame {
  int64_t t_us;  // candump timestamp, us
  can::Frame frame;
};

// Reads a candump -L log: "(sec.usec) iface ID#HEX".
std::vector<LogFrame> ReadCandump(const std::string& path) {
  std::vector<LogFrame> out;
  for (const std::string& line : felis::hil::ReadLines(path)) {
    long long sec = 0, usec = 0;
    char iface[32], body[64];
    if (std::sscanf(line.c_str(), "(%lld.%lld) %31s %63s", &sec, &usec, iface, body) != 4) continue;
    const std::string b = body;
    const size_t hash = b.find('#');
    if (hash == std::string::npos || hash > 3) continue;  // error frames: 8-digit IDs
    LogFrame f{sec * 1000000 + usec, {}};
    f.frame.id = static_cast<uint32_t>(std::strtoul(b.substr(0, hash).c_str(), nullptr, 16));
    const std::string hex = b.substr(hash + 1);
    f.frame.dlc = static_cast<uint8_t>(hex.size() / 2);
    for (size_t i = 0; i < f.frame.dlc && i < 8; ++i)
      f.frame.data[i] =
          static_cast<uint8_t>(std::strtoul(hex.substr(2 * i, 2).c_str(), nullptr, 16));
    out.push_back(f);
  }
  return out;
}

struct Run {
  int plant_rc = -1, fw_rc = -1;
  std::string landing, bus, fw_out;
  std::string plant_log;
};

Run Fly(const std::string& name, const std::vector<std::string>& plant_extra) {
  const std::string felis = g_aux + "/felis", fw = g_aux + "/felis-fw";
  const std::string robot = g_aux + "/robot.json", table = g_aux + "/extended.qtab";
  const std::string scale = std::to_string(g_scale);
  const std::string imu_to = std::to_string(kImuTimeoutMs),
                    servo_to = std::to_string(kServoTimeoutMs);
  Run r;
  r.plant_log = g_log_dir + "/" + name + "_plant.log";
  const std::string fw_log = g_log_dir + "/" + name + "_fw.log";
  const std::string fw_csv = g_log_dir + "/" + name + "_fw_commands.csv";
  const std::string plant_out = g_log_dir + "/" + name + "_plant.json";
  const std::string fw_out = g_log_dir + "/" + name + "_fw.txt";
  std::vector<std::string> pa = {
      felis,          "--robot", robot,      "plant",     "--can",           g_iface,
      "--psi0",       kCasePsi0, "--theta0", kCaseTheta0, "--seed",          "1",
      "--time-scale", scale,     "--log",    r.plant_log, "--hello-timeout", "10"};
  pa.insert(pa.end(), plant_extra.begin(), plant_extra.end());
  std::vector<const char*> pargv;
  for (const std::string& s : pa) pargv.push_back(s.c_str());
  pargv.push_back(nullptr);
  const char* fargv[] = {fw.c_str(),
                         "--can",
                         g_iface.c_str(),
                         "--table",
                         table.c_str(),
                         "--time-scale",
                         scale.c_str(),
                         "--imu-timeout-ms",
                         imu_to.c_str(),
                         "--servo-timeout-ms",
                         servo_to.c_str(),
                         "--log",
                         fw_log.c_str(),
                         "--commands",
                         fw_csv.c_str(),
                         "--hello-tries",
                         "100",
                         nullptr};
  const int64_t t0 = sc::MonotonicNs();
  const pid_t plant_pid = felis::hil::Spawn(pargv.data(), plant_out);
  const pid_t fw_pid = felis::hil::Spawn(fargv, fw_out);
  r.plant_rc = felis::hil::Wait(plant_pid);
  r.fw_rc = felis::hil::Wait(fw_pid);
  const std::vector<std::string> lines = felis::hil::ReadLines(plant_out);
  r.landing = lines.size() > 0 ? lines[0] : "";
  r.bus = lines.size() > 1 ? lines[1] : "";
  const std::vector<std::string> fw_lines = felis::hil::ReadLines(fw_out);
  for (const std::string& l : fw_lines) r.fw_out += l + "\n";
  std::printf("%s (%.1f s wall, time scale %d):\n  LANDING %s\n  BUS %s\n  %s", name.c_str(),
              static_cast<double>(sc::MonotonicNs() - t0) / 1e9, g_scale, r.landing.c_str(),
              r.bus.c_str(), r.fw_out.c_str());
  CHECK(r.plant_rc == 0, "%s: felis plant exit %d", name.c_str(), r.plant_rc);
  CHECK(r.fw_rc == 0, "%s: felis-fw exit %d", name.c_str(), r.fw_rc);
  return r;
}

// Returns the in-process drop's wall time, s.
double TestInProcessCaseLandsOnFeet() {
  const std::string felis = g_aux + "/felis";
  const std::string robot = g_aux + "/robot.json", table = g_aux + "/extended.qtab";
  const std::string out = g_log_dir + "/hil_rt_expected.json";
  const char* drop[] = {felis.c_str(), "--robot", robot.c_str(), "drop",     "--policy",
                        table.c_str(), "--psi0",  kCasePsi0,     "--theta0", kCaseTheta0,
                        "--seed",      "1",       "--json",      nullptr};
  const int64_t t0 = sc::MonotonicNs();
  const int rc = felis::hil::Wait(felis::hil::Spawn(drop, out));
  const double wall_s = static_cast<double>(sc::MonotonicNs() - t0) / 1e9;
  const std::string j = felis::hil::ReadFirstLine(out);
  std::printf("IN-PROCESS extended psi0 %s theta0 %s: %s\n", kCasePsi0, kCaseTheta0, j.c_str());
  CHECK(rc == 0 && j.find("\"on_feet\":true") != std::string::npos,
        "the committed extended table does not land this case on its feet in-process: choose "
        "another kCase in %s",
        __FILE__);
  return wall_s;
}

long JsonInt(const std::string& j, const char* key) {
  const size_t p = j.find(std::string("\"") + key + "\":");
  return p == std::string::npos ? -1
                                : std::strtol(j.c_str() + p + std::strlen(key) + 3, nullptr, 10);
}

// The landing is only a test of the loop if the plant kept time: a host too loaded for the
// scale (steps of the flight begun more than one period late) gets the run again at twice the
// scale, up to kMaxScale; if it never keeps time, that is a failure too, never a skip.
void TestRealTimeLandsOnFeet(const char* name) {
  constexpr long kMaxLateFlightSteps = 20;  // of ~950 flight steps
  constexpr int kMaxScale = 160;  // a machine shared with builds may need 80 or 160
  for (;;) {
    const Run r = Fly(name, {});
    const long late_flight = JsonInt(r.bus, "late_steps") - JsonInt(r.bus, "late_steps_held");
    if (late_flight > kMaxLateFlightSteps && g_scale * 2 <= kMaxScale) {
      std::printf(
          "%s: the plant fell behind the wall clock in %ld flight steps: again at time "
          "scale %d\n",
          name, late_flight, g_scale * 2);
      g_scale *= 2;
      continue;
    }
    CHECK(late_flight >= 0 && late_flight <= kMaxLateFlightSteps,
          "%s: the plant could not keep time (%ld late flight steps at time scale %d)", name,
          late_flight, g_scale);
    CHECK(r.landing.find("\"on_feet\":true") != std::string::npos, "%s: not on its feet", name);
    CHECK(r.bus.find("\"rtt_us\"") != std::string::npos, "%s: no round-trip figures", name);
    CHECK(r.fw_out.find("FAULT") == std::string::npos, "%s: felis-fw faulted", name);
    return;
  }
}

// 5 % of the plant's IMU and reply frames dropped, in lockstep: the drops are a function of the
// seed and the frame, so the run is reproducible whatever the host's load.
void TestLockstepLossLandsOnFeet() {
  const std::string felis = g_aux + "/felis", fw = g_aux + "/felis-fw";
  const std::string robot = g_aux + "/robot.json", table = g_aux + "/extended.qtab";
  const std::string plant_log = g_log_dir + "/hil_loss5_plant.log";
  const std::string fw_log = g_log_dir + "/hil_loss5_fw.log";
  const std::string fw_csv = g_log_dir + "/hil_loss5_fw_commands.csv";
  const std::string out = g_log_dir + "/hil_loss5_plant.json",
                    fw_out = g_log_dir + "/hil_loss5_fw.txt";
  const char* plant[] = {
      felis.c_str(),   "--robot",         robot.c_str(), "plant",           "--can",
      g_iface.c_str(), "--lockstep",      "--psi0",      kCasePsi0,         "--theta0",
      kCaseTheta0,     "--seed",          "1",           "--drop-fraction", "0.05",
      "--log",         plant_log.c_str(), nullptr};
  const char* ctrl[] = {fw.c_str(),    "--can",        g_iface.c_str(), "--table",
                        table.c_str(), "--lockstep",   "--log",         fw_log.c_str(),
                        "--commands",  fw_csv.c_str(), nullptr};
  const pid_t plant_pid = felis::hil::Spawn(plant, out);
  const pid_t fw_pid = felis::hil::Spawn(ctrl, fw_out);
  const int plant_rc = felis::hil::Wait(plant_pid), fw_rc = felis::hil::Wait(fw_pid);
  const std::vector<std::string> lines = felis::hil::ReadLines(out);
  std::printf("hil_loss5 (lockstep, 5 %% dropped):\n  LANDING %s\n  BUS %s\n  %s\n",
              lines.size() > 0 ? lines[0].c_str() : "", lines.size() > 1 ? lines[1].c_str() : "",
              felis::hil::ReadFirstLine(fw_out).c_str());
  CHECK(plant_rc == 0 && fw_rc == 0, "hil_loss5: plant exit %d, felis-fw exit %d", plant_rc, fw_rc);
  CHECK(lines.size() > 1 && lines[0].find("\"on_feet\":true") != std::string::npos,
        "hil_loss5: not on its feet");
  CHECK(lines.size() > 1 && lines[1].find("\"frames_dropped\":0,") == std::string::npos,
        "hil_loss5: nothing was dropped");
}

// Silences a device at 0.1 s and stops at 0.3 s plant time, the release: the fault (at most
// 0.1 + 0.15 + 0.05 s) comes in the held phase, when no physics runs, so the plant keeps time
// without a warm-up.
void TestSilence(const char* name, bool imu, int servo) {
  std::vector<std::string> extra = {"--silence-at-s", "0.1", "--max-time-s", "0.3", "--no-warm-up"};
  if (imu) {
    // Also every frame 10 ms late (--latency-ms): the watchdog counts from the last frame on
    // the bus, so the timing check below still holds.
    extra.insert(extra.end(), {"--silence-imu", "--latency-ms", "10"});
  } else {
    extra.insert(extra.end(), {"--silence-servo", std::to_string(servo)});
  }
  const Run r = Fly(name, extra);
  const double timeout_ms = imu ? kImuTimeoutMs : kServoTimeoutMs;
  const uint8_t bit =
      imu ? can::kFaultImuStale : (servo == 1 ? can::kFaultServo1Stale : can::kFaultServo2Stale);
  // From the plant's log: the device's last frame, the first telemetry status with the fault,
  // then the commands on the bus.
  const felis::hal::canbus::CanBoardConfig cfg;
  int64_t last_device_us = -1, fault_us = -1;
  int safe[2] = {0, 0}, unsafe_after = 0;
  for (const LogFrame& f : ReadCandump(r.plant_log)) {
    if (fault_us < 0) {
      const bool device = imu ? f.frame.id == can::kImuAccelId
                              : (f.frame.id == can::kMitMasterId && f.frame.data[0] == servo);
      if (device) last_device_us = f.t_us;
      can::TelemetryStatus st;
      if (f.frame.id == can::kTelemetryStatusId && can::Decode(f.frame, &st) == can::Status::kOk &&
          (st.fault_flags & bit) != 0) {
        fault_us = f.t_us;
      }
      continue;
    }
    if (f.frame.id != 1 && f.frame.id != 2) continue;
    can::MitCommand c;
    can::MitSpecial sp;
    if (can::DecodeMitCommand(cfg.motors[f.frame.id - 1], f.frame, &c, &sp) != can::Status::kOk)
      continue;
    // Safe: v_des 0 within half an LSB (32 rad/s / 4095), kp 0, damped.
    if (std::abs(c.velocity_urad_s) <= 4000 && c.kp_unm_per_rad == 0 && c.kd_unm_s_per_rad > 0) {
      ++safe[f.frame.id - 1];
    } else {
      ++unsafe_after;
    }
  }
  CHECK(last_device_us > 0 && fault_us > 0, "%s: no device frame or no fault in the log", name);
  const double after_ms = static_cast<double>(fault_us - last_device_us) / 1e3 / g_scale;
  std::printf(
      "%s: fault in telemetry %.1f ms (plant time) after the last frame, watchdog %.0f ms; "
      "then %d + %d safe commands, %d others\n",
      name, after_ms, timeout_ms, safe[0], safe[1], unsafe_after);
  CHECK(after_ms >= timeout_ms - 1 && after_ms <= timeout_ms + kFaultSlackMs,
        "%s: fault %.1f ms after the last frame (watchdog %.0f ms)", name, after_ms, timeout_ms);
  CHECK(safe[0] >= 2 && safe[1] >= 2 && unsafe_after == 0,
        "%s: after the fault %d/%d safe commands, %d others", name, safe[0], safe[1], unsafe_after);
  if (imu) {
    const size_t d = r.bus.find("\"delay_ms\":{");
    const size_t m = d == std::string::npos ? d : r.bus.find("\"median\":", d);
    const size_t lo = d == std::string::npos ? d : r.bus.find("\"min\":", d);
    const double median_ms =
        m == std::string::npos ? -1 : std::strtod(r.bus.c_str() + m + 9, nullptr) / g_scale;
    const double min_ms =
        lo == std::string::npos ? -1 : std::strtod(r.bus.c_str() + lo + 6, nullptr) / g_scale;
    std::printf(
        "%s: --latency-ms 10: frames written %.2f ms (min) / %.2f ms (median) after "
        "queueing, plant time\n",
        name, min_ms, median_ms);
    CHECK(min_ms >= 10.0 && median_ms < 10.0 + 5.0, "%s: latency min %.2f median %.2f ms", name,
          min_ms, median_ms);
  }
  // felis-fw's own account (firmware time): fault minus the watchdog's last feed.
  unsigned flags = 0, at = 0, last_imu = 0, last1 = 0, last2 = 0;
  const size_t p = r.fw_out.find("FAULT");
  CHECK(p != std::string::npos &&
            std::sscanf(r.fw_out.c_str() + p,
                        "FAULT 0x%X at %u us; last IMU sample %u us, last replies %u %u", &flags,
                        &at, &last_imu, &last1, &last2) == 5,
        "%s: felis-fw reported no fault", name);
  const unsigned fed = imu ? last_imu : (servo == 1 ? last1 : last2);
  const double fw_ms = (static_cast<double>(at) - fed) / 1e3;
  CHECK((flags & bit) != 0 && fw_ms > timeout_ms && fw_ms <= timeout_ms + kFaultSlackMs,
        "%s: felis-fw fault 0x%X %.1f ms after the last feed", name, flags, fw_ms);
}

}  // namespace

int main(int argc, char** argv) {
  felis::hil::ParseArgs(argc, argv);
  if (const char* env = std::getenv("FELIS_HIL_AUX")) g_aux = env;
  if (const char* env = std::getenv("FELIS_HIL_TIME_SCALE")) g_scale = std::atoi(env);
  const double drop_s = TestInProcessCaseLandsOnFeet();
  const bool scale_given = std::getenv("FELIS_HIL_TIME_SCALE") != nullptr;
  if (!scale_given) {
    // Three times what this host needs for the physics alone (a fall is ~1.25 s plant time;
    // the in-process run adds start-up, so this errs slow), at least 2.
    g_scale = std::max(2, std::min(40, static_cast<int>(std::ceil(3.0 * drop_s / 1.25))));
  }
  std::printf("in-process drop %.2f s wall: real-time runs at time scale %d (the fall: %d)\n",
              drop_s, g_scale, scale_given ? g_scale : 2 * g_scale);
  TestSilence("hil_rt_silence_servo2", false, 2);  // held phase only: the base scale will do
  TestSilence("hil_rt_silence_imu", true, 0);
  TestLockstepLossLandsOnFeet();
  if (!scale_given)
    g_scale *= 2;  // the flight: measured to need ~6x the in-process time on a loaded TCG host
  TestRealTimeLandsOnFeet("hil_rt");
  return felis::hil::Finish("HIL_REALTIME");
}

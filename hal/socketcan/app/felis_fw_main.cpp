// SPDX-License-Identifier: MIT
// felis-fw: the flight firmware on the SocketCAN backend as a Linux program (no Bullet, no
// plant), as it would run on a Linux controller next to real servos and an IMU on a CAN bus.
// The loop is hal/canbus's flight loop, the one the Cortex-M images run; only the frame port
// (a CAN_RAW socket with a candump log) and the pacing (clock_nanosleep) are Linux.
//
// Exit status: 0 on a normal end, 1 on bad arguments or bus errors, 2 if the table is refused.
#include <time.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "felis/fw/controller.hpp"
#include "felis/fw/qtable.hpp"
#include "felis/fw/robot_constants.hpp"
#include "felis/fw/state.hpp"
#include "felis/hal/canbus/flight_loop.hpp"
#include "felis/hal/socketcan/board.hpp"

namespace {

namespace fw = felis::fw;
namespace sc = felis::hal::socketcan;
namespace canbus = felis::hal::canbus;

constexpr int kExitBadArgs = 1;
constexpr int kExitBadTable = 2;

struct Options {
  sc::BoardConfig board;
  std::string table = "extended";
  bool zero_table = false;
  bool lockstep = false;
  canbus::FlightOptions flight;
  uint32_t imu_timeout_ms = 0, servo_timeout_ms = 0;
};

std::vector<uint8_t> ZeroTable() {
  fw::QTableSpec spec;
  spec.space = fw::PaperStateSpace();
  spec.num_levels = static_cast<uint8_t>(fw::robot::kNumActionLevels);
  for (int s = 0; s < fw::kNumServos; ++s) {
    for (int l = 0; l < fw::robot::kNumActionLevels; ++l) {
      spec.levels_ba[s][l] = fw::robot::kActionLevelsBa[l];
    }
  }
  const size_t n = fw::NumStates(spec.space) *
                   static_cast<size_t>(fw::robot::kNumActionLevels * fw::robot::kNumActionLevels);
  std::vector<int16_t> values(n, 0);
  std::vector<uint8_t> bytes(fw::QTableBytes(spec));
  bytes.resize(fw::WriteQTable(spec, values.data(), values.size(), bytes.data(), bytes.size()));
  return bytes;
}

// "paper" / "extended" name the committed tables (as in `felis --policy`); anything else is a
// path. Returns false with a message naming the file when it cannot be read.
bool ReadTable(const std::string& name, std::vector<uint8_t>* out, std::string* error) {
  const std::string path = (name == "paper" || name == "extended")
                               ? std::string(FELIS_POLICY_DIR) + "/" + name + ".qtab"
                               : name;
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    *error = path + ": " + std::strerror(errno);
    return false;
  }
  out->assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  if (in.bad()) {
    *error = path + ": read error (a directory?)";
    return false;
  }
  return true;
}

void AddOptions(CLI::App& app, Options& o) {
  app.add_option("--can", o.board.iface, "CAN interface (can0, vcan0)")->required();
  app.add_option("--table", o.table,
                 "policy table: paper, extended (the committed tables) or a file")
      ->capture_default_str();
  app.add_flag("--zero-table", o.zero_table,
               "fly an all-zero paper-space table (always action 0): for bus tests")
      ->excludes(app.get_option("--table"));
  app.add_flag("--lockstep", o.lockstep, "step on the plant's SYNC frames (the plant owns time)");
  app.add_option("--log", o.board.log_path, "candump -L log of every frame");
  app.add_option("--commands", o.board.commands_csv_path, "CSV of every MIT command sent");
  app.add_option("--ticks", o.flight.max_ticks, "real time: stop after N ticks (0: at CONTROL end)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--run-id", o.flight.run_id, "run id announced in CONTROL hello");
  app.add_option("--time-scale", o.board.time_scale,
                 "real time: run N times slower than the wall clock (a slow plant)")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  app.add_option("--imu-timeout-ms", o.imu_timeout_ms,
                 "IMU watchdog and the firmware's stale-IMU limit (default 10)")
      ->check(CLI::Range(1, 10000));
  app.add_option("--servo-timeout-ms", o.servo_timeout_ms,
                 "servo watchdog (default 60) and the firmware's stale-servo limit")
      ->check(CLI::Range(1, 10000));
  app.add_option("--hello-tries", o.flight.hello_tries,
                 "hellos, 100 ms apart, before giving up on the plant (0: wait forever)")
      ->check(CLI::Range(0, 1000000))
      ->capture_default_str();
}

class SleepPacer {
 public:
  explicit SleepPacer(int32_t time_scale) : period_ns_(1000000L * time_scale) {}
  void Start() { clock_gettime(CLOCK_MONOTONIC, &next_); }
  void WaitNextTick() {
    next_.tv_nsec += period_ns_;
    while (next_.tv_nsec >= 1000000000L) {
      next_.tv_nsec -= 1000000000L;
      ++next_.tv_sec;
    }
    clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next_, nullptr);
  }

 private:
  long period_ns_;
  timespec next_{};
};

void PrintSummary(const canbus::FlightResult& r, const fw::Controller& controller,
                  const canbus::CanBoard& bus) {
  const canbus::CanBoardStats& st = bus.stats();
  std::printf(
      "felis-fw: %u ticks, phase %d at the end, release tick %u, impact tick %u, "
      "%u servo commands, %u safe, %u IMU samples (%u lost), replies %u %u, "
      "faults 0x%02X, decode errors %u, end: %s\n",
      r.ticks, static_cast<int>(r.last_phase), controller.release_tick(), controller.impact_tick(),
      st.servo_commands, st.safe_commands, st.imu_samples, st.imu_seq_gaps, st.replies[0],
      st.replies[1], bus.fault_flags(), bus.decoder().counters().Errors(),
      canbus::FlightEndName(r.end));
  if (st.faulted) {
    // Firmware time (us): when the board's watchdog fired and when it was last fed.
    std::printf("felis-fw: FAULT 0x%02X at %u us; last IMU sample %u us, last replies %u %u us\n",
                st.first_fault_flags, st.first_fault_us, st.last_imu_us, st.last_reply_us[0],
                st.last_reply_us[1]);
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"felis-fw: the flight firmware on a SocketCAN interface (real time or lockstep)"};
  Options o;
  AddOptions(app, o);
  CLI11_PARSE(app, argc, argv);

  std::vector<uint8_t> table;
  std::string error;
  if (o.zero_table) {
    table = ZeroTable();
  } else if (!ReadTable(o.table, &table, &error)) {
    std::fprintf(stderr, "felis-fw: cannot read the table %s\n", error.c_str());
    return kExitBadTable;
  }
  fw::ControllerConfig ccfg = fw::DefaultControllerConfig();
  o.board.bus.lockstep = o.lockstep;
  if (o.imu_timeout_ms > 0) {
    o.board.bus.imu_timeout_us = o.imu_timeout_ms * 1000;
    ccfg.imu_timeout_us = o.imu_timeout_ms * 1000;
  }
  if (o.servo_timeout_ms > 0) {
    o.board.bus.servo_timeout_us = o.servo_timeout_ms * 1000;
    ccfg.servo_timeout_us = o.servo_timeout_ms * 1000;
  }
  fw::Controller controller(ccfg);
  const fw::QTableError terr = controller.Start(table.data(), table.size());
  if (terr != fw::QTableError::kOk) {
    std::fprintf(stderr, "felis-fw: table %s refused (error %d)\n",
                 o.zero_table ? "(zero)" : o.table.c_str(), static_cast<int>(terr));
    return kExitBadTable;
  }
  sc::SocketCanBoard board;
  if (!board.Open(o.board)) {
    std::fprintf(stderr, "felis-fw: %s\n", board.error().c_str());
    return kExitBadArgs;
  }
  SleepPacer pacer(o.board.time_scale);
  const canbus::FlightResult r =
      o.lockstep ? canbus::FlyLockstep(board.bus(), controller, o.flight)
                 : canbus::FlyRealTime(board.bus(), controller, o.flight, pacer);
  board.Flush();
  PrintSummary(r, controller, board.bus());
  if (r.end == canbus::FlightEnd::kNoPlant) {
    std::fprintf(stderr, "felis-fw: no %s on %s after %u hellos\n",
                 o.lockstep ? "SYNC" : "IMU sample", o.board.iface.c_str(), o.flight.hello_tries);
  } else if (r.end == canbus::FlightEnd::kTimeout || r.end == canbus::FlightEnd::kBusDown) {
    std::fprintf(stderr, "felis-fw: lockstep %s at step %u\n", canbus::FlightEndName(r.end),
                 board.bus().step());
  }
  const bool ok = r.end == canbus::FlightEnd::kEnd || r.end == canbus::FlightEnd::kMaxTicks;
  return ok ? 0 : kExitBadArgs;
}

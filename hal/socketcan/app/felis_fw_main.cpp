// SPDX-License-Identifier: MIT
// felis-fw: the firmware core with the SocketCAN backend, as its own small Linux program
// (no Bullet, no plant), as it would run on a Linux controller next to real servos and IMU.
//
//   felis-fw --can IFACE (--table FILE | --zero-table) [--lockstep] [--log FILE]
//            [--commands CSV] [--ticks N] [--run-id N]
//
// Real time (default): a 1 kHz loop on CLOCK_MONOTONIC for --ticks ticks (0 = forever).
// Lockstep: announces itself with CONTROL hello and steps on the plant's SYNC until CONTROL
// end (hal/socketcan/README.md). --zero-table flies an all-zero table of the paper's state
// space (always action 0): a valid policy for bus tests when no trained table is at hand.
// Exit status: 0 on a normal end, 1 on bad arguments or bus errors, 2 if the table is refused.
#include <time.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "felis/fw/controller.hpp"
#include "felis/fw/qtable.hpp"
#include "felis/fw/robot_constants.hpp"
#include "felis/fw/state.hpp"
#include "felis/hal/runner.hpp"
#include "felis/hal/socketcan/board.hpp"

namespace {

namespace fw = felis::fw;
namespace sc = felis::hal::socketcan;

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

int Usage() {
  std::fprintf(stderr,
               "usage: felis-fw --can IFACE (--table FILE | --zero-table) [--lockstep] "
               "[--log FILE] [--commands CSV] [--ticks N] [--run-id N]\n");
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  sc::BoardConfig cfg;
  cfg.iface.clear();
  std::string table_path;
  bool zero_table = false;
  long ticks = 0;
  uint32_t run_id = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool has_value = i + 1 < argc;
    if (a == "--can" && has_value) {
      cfg.iface = argv[++i];
    } else if (a == "--table" && has_value) {
      table_path = argv[++i];
    } else if (a == "--zero-table") {
      zero_table = true;
    } else if (a == "--lockstep") {
      cfg.lockstep = true;
    } else if (a == "--log" && has_value) {
      cfg.log_path = argv[++i];
    } else if (a == "--commands" && has_value) {
      cfg.commands_csv_path = argv[++i];
    } else if (a == "--ticks" && has_value) {
      ticks = std::strtol(argv[++i], nullptr, 10);
    } else if (a == "--run-id" && has_value) {
      run_id = static_cast<uint32_t>(std::strtoul(argv[++i], nullptr, 10));
    } else {
      return Usage();
    }
  }
  if (cfg.iface.empty() || (table_path.empty() == !zero_table)) {
    return Usage();
  }
  std::vector<uint8_t> table;
  if (zero_table) {
    table = ZeroTable();
  } else {
    std::ifstream in(table_path, std::ios::binary);
    table.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  fw::Controller controller(fw::DefaultControllerConfig());
  const fw::QTableError terr = controller.Start(table.data(), table.size());
  if (terr != fw::QTableError::kOk) {
    std::fprintf(stderr, "felis-fw: table refused (error %d)\n", static_cast<int>(terr));
    return 2;
  }
  sc::SocketCanBoard board;
  if (!board.Open(cfg)) {
    std::fprintf(stderr, "felis-fw: %s\n", board.error().c_str());
    return 1;
  }
  felis::hal::Runner<sc::SocketCanBoard> runner(board, controller);
  long n = 0;
  int rc = 0;
  fw::Phase last_phase = controller.phase();
  if (cfg.lockstep) {
    board.SendHello(run_id);
    int hellos = 1;
    for (;;) {
      const sc::TickStart t = board.BeginTick(100);
      if (t == sc::TickStart::kTimeout && n == 0 && hellos < 100) {
        board.SendHello(run_id);  // the plant may not be listening yet
        ++hellos;
        continue;
      }
      if (t == sc::TickStart::kEnd) {
        break;
      }
      if (t != sc::TickStart::kReady) {
        std::fprintf(stderr, "felis-fw: lockstep %s at step %u\n",
                     t == sc::TickStart::kTimeout ? "timeout" : "bus down", board.step());
        rc = 1;
        break;
      }
      last_phase = runner.Tick().telemetry.phase;
      board.EndTick();
      ++n;
    }
  } else {
    timespec next{};
    clock_gettime(CLOCK_MONOTONIC, &next);
    while (ticks == 0 || n < ticks) {
      board.BeginTick(0);
      last_phase = runner.Tick().telemetry.phase;
      ++n;
      next.tv_nsec += 1000000;
      if (next.tv_nsec >= 1000000000) {
        next.tv_nsec -= 1000000000;
        ++next.tv_sec;
      }
      clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr);
    }
  }
  const sc::BoardStats& st = board.stats();
  std::printf(
      "felis-fw: %ld ticks, phase %d at the end, release tick %u, impact tick %u, "
      "%llu servo commands, %llu safe, %llu IMU samples, faults 0x%02X, decode errors %u\n",
      n, static_cast<int>(last_phase), controller.release_tick(), controller.impact_tick(),
      static_cast<unsigned long long>(st.servo_commands),
      static_cast<unsigned long long>(st.safe_commands),
      static_cast<unsigned long long>(st.imu_samples), board.fault_flags(),
      board.decoder().counters().Errors());
  return rc;
}

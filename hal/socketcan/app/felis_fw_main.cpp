// SPDX-License-Identifier: MIT
// felis-fw: the firmware core with the SocketCAN backend, as its own small Linux program
// (no Bullet, no plant), as it would run on a Linux controller next to real servos and IMU.
//
//   felis-fw --can IFACE (--table FILE | --zero-table) [--lockstep] [--log FILE]
//            [--commands CSV] [--ticks N] [--run-id N] [--time-scale N]
//            [--imu-timeout-ms MS] [--servo-timeout-ms MS]
//
// Real time (default): announces itself with CONTROL hello (mode real time) every 100 ms until
// the first IMU sample arrives (at most --hello-tries times), then a 1 kHz loop on
// CLOCK_MONOTONIC for --ticks ticks (0 = until the plant's CONTROL end). --time-scale N runs
// that loop (and the firmware's clock) N times slower than the wall clock, for a plant that
// cannot keep real time (`felis plant --time-scale N`). The timeouts set both the backend's
// watchdogs and the firmware's own stale-data limits (firmware time; defaults 10 ms IMU,
// servo: backend 60 ms, firmware the servo's command timeout).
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

#include "felis/can/ids.hpp"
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
               "[--log FILE] [--commands CSV] [--ticks N] [--run-id N] [--time-scale N] "
               "[--imu-timeout-ms MS] [--servo-timeout-ms MS] [--hello-tries N]\n");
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
  long imu_timeout_ms = 0, servo_timeout_ms = 0, hello_tries = 200;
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
    } else if (a == "--time-scale" && has_value) {
      cfg.time_scale = static_cast<int32_t>(std::strtol(argv[++i], nullptr, 10));
      if (cfg.time_scale < 1 || cfg.time_scale > 100) {
        std::fprintf(stderr, "felis-fw: --time-scale must be an integer 1..100\n");
        return 1;
      }
    } else if ((a == "--imu-timeout-ms" || a == "--servo-timeout-ms") && has_value) {
      const long v = std::strtol(argv[++i], nullptr, 10);
      if (v < 1 || v > 10000) {
        std::fprintf(stderr, "felis-fw: %s must be 1..10000 ms\n", a.c_str());
        return 1;
      }
      (a == "--imu-timeout-ms" ? imu_timeout_ms : servo_timeout_ms) = v;
    } else if (a == "--hello-tries" && has_value) {
      hello_tries = std::strtol(argv[++i], nullptr, 10);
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
  fw::ControllerConfig ccfg = fw::DefaultControllerConfig();
  if (imu_timeout_ms > 0) {
    cfg.imu_timeout_ns = imu_timeout_ms * 1'000'000;
    ccfg.imu_timeout_us = static_cast<uint32_t>(imu_timeout_ms * 1000);
  }
  if (servo_timeout_ms > 0) {
    cfg.servo_timeout_ns = servo_timeout_ms * 1'000'000;
    ccfg.servo_timeout_us = static_cast<uint32_t>(servo_timeout_ms * 1000);
  }
  fw::Controller controller(ccfg);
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
      // 100 ms between hellos until the plant answers; then a step waits as long as the plant.
      const sc::TickStart t = board.BeginTick(n == 0 ? 100 : felis::can::kLockstepStepTimeoutMs);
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
    board.SendHello(run_id);
    for (long tries = 1; !board.WaitForImu(100); ++tries) {
      if (tries >= hello_tries) {
        std::fprintf(stderr, "felis-fw: no IMU sample on %s\n", cfg.iface.c_str());
        return 1;
      }
      board.SendHello(run_id);  // the plant may not be listening yet
    }
    timespec next{};
    clock_gettime(CLOCK_MONOTONIC, &next);
    while (ticks == 0 || n < ticks) {
      if (board.BeginTick(0) == sc::TickStart::kEnd) {
        break;
      }
      last_phase = runner.Tick().telemetry.phase;
      ++n;
      next.tv_nsec += 1000000L * cfg.time_scale;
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
      "%llu servo commands, %llu safe, %llu IMU samples (%llu lost), replies %llu %llu, "
      "faults 0x%02X, decode errors %u\n",
      n, static_cast<int>(last_phase), controller.release_tick(), controller.impact_tick(),
      static_cast<unsigned long long>(st.servo_commands),
      static_cast<unsigned long long>(st.safe_commands),
      static_cast<unsigned long long>(st.imu_samples),
      static_cast<unsigned long long>(st.imu_seq_gaps),
      static_cast<unsigned long long>(st.replies[0]),
      static_cast<unsigned long long>(st.replies[1]), board.fault_flags(),
      board.decoder().counters().Errors());
  if (st.faulted) {
    // Firmware time (us): when the backend's watchdog fired and when it was last fed.
    std::printf("felis-fw: FAULT 0x%02X at %u us; last IMU sample %u us, last replies %u %u us\n",
                st.first_fault_flags, st.first_fault_us, st.last_imu_us, st.last_reply_us[0],
                st.last_reply_us[1]);
  }
  return rc;
}

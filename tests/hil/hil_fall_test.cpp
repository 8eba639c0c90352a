// SPDX-License-Identifier: MIT
// HIL fall on a real kernel's vcan (lockstep): `felis plant --can --lockstep` (the
// Bullet plant as the two MIT servos and the IMU) and `felis-fw --can --lockstep` (the firmware
// core on hal/socketcan, no Bullet) as two processes fly a drop from 180 deg with the paper
// policy. The plant's landing JSON must equal, byte for byte, what the in-process closed loop
// (`felis drop --policy FILE --json`, same seed) prints: the bus model makes both loops compute
// identical integers (docs/can.md, "Lockstep").
// Files (copied to /aux by run_vcan.sh): felis, felis-fw, robot.json, paper.qtab.
// Usage: hil_fall_test [--iface vcan0] [--log-dir DIR]; env FELIS_HIL_AUX overrides /aux.
#include <cstdio>
#include <cstdlib>
#include <string>

#include "felis/hal/socketcan/can_socket.hpp"
#include "hil_common.hpp"

namespace sc = felis::hal::socketcan;
using felis::hil::g_iface;
using felis::hil::g_log_dir;
using felis::hil::ReadFirstLine;
using felis::hil::Spawn;
using felis::hil::Wait;

namespace {

std::string g_aux = "/aux";

void TestLockstepFallEqualsInProcess() {
  const std::string felis = g_aux + "/felis", fw = g_aux + "/felis-fw";
  const std::string robot = g_aux + "/robot.json", table = g_aux + "/paper.qtab";
  const std::string expected_path = g_log_dir + "/hil_fall_expected.json";
  const std::string got_path = g_log_dir + "/hil_fall_plant.json";

  // 1. The in-process closed loop (hal/sim through the bus model), same binary, same seed.
  const int64_t t0 = sc::MonotonicNs();
  const char* drop[] = {felis.c_str(), "--robot", robot.c_str(), "drop", "--policy",
                        table.c_str(), "--seed", "1", "--json", nullptr};
  const int drop_rc = Wait(Spawn(drop, expected_path));
  const double drop_s = static_cast<double>(sc::MonotonicNs() - t0) / 1e9;
  CHECK(drop_rc == 0 || drop_rc == 2, "felis drop exit %d", drop_rc);

  // 2. The same fall over vcan0: plant and controller as two processes in lockstep.
  const std::string plant_log = g_log_dir + "/hil_fall_plant.log";
  const std::string fw_log = g_log_dir + "/hil_fall_fw.log";
  const std::string fw_csv = g_log_dir + "/hil_fall_fw_commands.csv";
  const int64_t t1 = sc::MonotonicNs();
  const char* plant[] = {felis.c_str(), "--robot", robot.c_str(), "plant", "--can",
                         g_iface.c_str(), "--lockstep", "--seed", "1", "--log",
                         plant_log.c_str(), nullptr};
  const pid_t plant_pid = Spawn(plant, got_path);
  const char* ctrl[] = {fw.c_str(), "--can", g_iface.c_str(), "--table", table.c_str(),
                        "--lockstep", "--log", fw_log.c_str(), "--commands", fw_csv.c_str(),
                        nullptr};
  const pid_t fw_pid = Spawn(ctrl, "");
  const int plant_rc = Wait(plant_pid);
  const int fw_rc = Wait(fw_pid);
  const double hil_s = static_cast<double>(sc::MonotonicNs() - t1) / 1e9;
  CHECK(plant_rc == drop_rc, "felis plant exit %d, felis drop exit %d", plant_rc, drop_rc);
  CHECK(fw_rc == 0, "felis-fw exit %d", fw_rc);

  const std::string expected = ReadFirstLine(expected_path);
  const std::string got = ReadFirstLine(got_path);
  std::printf("IN-PROCESS %s\nHIL        %s\n", expected.c_str(), got.c_str());
  CHECK(!expected.empty() && expected.find("\"landed\":true") != std::string::npos,
        "in-process drop did not land");
  CHECK(got == expected, "the HIL landing differs from the in-process one");
  std::printf("HIL_FALL wall time: in-process %.3f s, lockstep over vcan %.3f s\n", drop_s, hil_s);
}

}  // namespace

int main(int argc, char** argv) {
  felis::hil::ParseArgs(argc, argv);
  if (const char* env = std::getenv("FELIS_HIL_AUX")) g_aux = env;
  TestLockstepFallEqualsInProcess();
  return felis::hil::Finish("HIL_FALL");
}

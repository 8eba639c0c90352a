// SPDX-License-Identifier: MIT
// `felis plant --lockstep` (tools/felis/plant_lockstep.cpp) against the flight firmware (the
// CAN board's lockstep flight loop and fw::Controller, as felis-fw runs them) over an in-memory
// link, without a VM: with the same fault schedule and seed it lands as the in-process loop
// (felis drop/eval --fault) bit for bit, and its bus counts the frames that loop counts.
#include <gtest/gtest.h>

#include <cstring>
#include <deque>

#include "felis/can/ids.hpp"
#include "felis/hal/canbus/can_board.hpp"
#include "felis/hal/runner.hpp"
#include "felis/sim/closed_loop.hpp"
#include "felis/sim/memory_port.hpp"
#include "felis/sim/policy_file.hpp"
#include "plant_link.hpp"
#include "plant_run.hpp"

namespace felis::tools {
namespace {

class FirmwareLink final : public PlantLink {
 public:
  explicit FirmwareLink(const sim::Policy& policy)
      : controller_(fw::DefaultControllerConfig()), runner_(board_, controller_) {
    if (controller_.Start(policy.bytes.data(), policy.bytes.size()) != fw::QTableError::kOk)
      throw std::runtime_error("table refused");
    hal::canbus::CanBoardConfig cfg;
    cfg.lockstep = true;
    board_.Open(&port_, cfg);
    board_.SendHello(1);
  }
  bool Send(const can::Frame& f) override {
    port_.to_controller.push_back(f);
    if (f.id == can::kLockstepSyncId &&
        board_.BeginTick(can::kLockstepStepTimeoutMs) == hal::canbus::TickStart::kReady) {
      runner_.Tick();
      board_.EndTick();
    }
    return true;
  }
  bool Receive(can::Frame* f, int64_t* rx_realtime_ns, int64_t) override {
    if (port_.to_plant.empty()) return false;
    *f = port_.to_plant.front();
    port_.to_plant.pop_front();
    *rx_realtime_ns = 0;
    return true;
  }
  const std::string& name() const override { return name_; }
  void Report(nlohmann::json*) const override {}

 private:
  sim::MemoryFramePort port_;  // the controller's end: each SYNC runs one tick
  hal::canbus::CanBoard board_;
  fw::Controller controller_;
  hal::Runner<hal::canbus::CanBoard> runner_;
  std::string name_ = "loopback";
};

bool SameBits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

TEST(PlantLoopback, LockstepBusPlantLandsAsTheInProcessLoopUnderTheSameFaults) {
  const sim::RobotParams nominal = sim::DefaultRobotParams();
  const sim::Policy policy = sim::LoadPolicy("extended", nominal);
  const sim::DropSetup setup{180.0, 0.0, 3};
  double clean_psi = 0.0;
  for (const char* spec : {"none", "loss=0.05", "servo2@0.5", "imu@release", "latency=3"}) {
    SCOPED_TRACE(spec);
    sim::RobotParams params = nominal;
    params.faults = sim::ParseFaultSpec(spec);
    const sim::Flight in_process = sim::FlyClosedLoop(params, setup, policy);
    PlantOptions o;
    o.lockstep = true;
    o.drop = setup;
    o.faults = params.faults;
    o.fault_seed = setup.seed;
    FirmwareLink link(policy);
    const PlantRun run = RunLockstep(params, o, link);
    const sim::LandingReport& a = in_process.landing;
    const sim::LandingReport& b = run.landing;
    EXPECT_TRUE(SameBits(a.psi_deg, b.psi_deg)) << a.psi_deg << " vs " << b.psi_deg;
    EXPECT_TRUE(SameBits(a.theta_deg, b.theta_deg));
    EXPECT_TRUE(SameBits(a.tilt_deg, b.tilt_deg));
    EXPECT_TRUE(SameBits(a.fall_time_s, b.fall_time_s));
    EXPECT_EQ(a.first_contact_box, b.first_contact_box);
    if (params.faults.Any()) {
      EXPECT_EQ(run.bus["frames_dropped"].get<uint64_t>(), in_process.bus.frames_lost);
      EXPECT_EQ(run.bus["frames_silenced"].get<uint64_t>(), in_process.bus.frames_silenced);
      EXPECT_FALSE(SameBits(a.psi_deg, clean_psi)) << "the fault changed nothing";
    } else {
      clean_psi = a.psi_deg;
    }
  }
}

}  // namespace
}  // namespace felis::tools

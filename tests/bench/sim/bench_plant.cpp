// SPDX-License-Identifier: MIT
// Plant throughput on one core at the default step: the Bullet plant (physics steps/s, whole
// open-loop falls/s) and the MuJoCo copy of the same model (RK4 steps/s, whole falls/s of the
// same joint trajectory replayed), with each engine's angular momentum drift side by side.
// The fall is Kane and Scher's bend-and-sweep from upside down (felis drop --actions ...).
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "felis/sim/mujoco/replay.hpp"
#include "felis/sim/open_loop.hpp"

namespace felis::sim {
namespace {

const std::vector<int> kBendAndSweep = {24, 20, 0, 4, 24, 20, 0, 4, 24};

struct Recorded {
  std::vector<JointSample> joints;  // Bullet's flight, every IMU period from release
  Eigen::Quaterniond front0;
  LandingReport landing;
};

const Recorded& BulletFlight() {
  static const Recorded r = [] {
    Recorded rec;
    bool first = true;
    rec.landing = RunOpenLoopDrop(DefaultRobotParams(), {}, kBendAndSweep, [&](const Plant& p) {
      if (p.stage() != DropStage::kFalling) return;
      const PlantState s = p.state();
      if (first) rec.front0 = s.front_to_world;
      first = false;
      rec.joints.push_back({s.time_s, s.joint_rad, s.joint_rad_s});
    });
    return rec;
  }();
  return r;
}

void BulletSteps(benchmark::State& state) {
  const RobotParams p = DefaultRobotParams();
  const int substeps = static_cast<int>(std::lround(1.0 / (p.imu.rate_hz * p.drop.physics_dt_s)));
  auto plant = std::make_unique<Plant>(p, DropSetup{});
  int64_t steps = 0;
  for (auto _ : state) {
    if (plant->stage() != DropStage::kFalling) {  // skip the held phase and restart after landing
      state.PauseTiming();
      plant = std::make_unique<Plant>(p, DropSetup{});
      while (plant->stage() == DropStage::kHeld) plant->StepImuPeriod();
      state.ResumeTiming();
    }
    plant->StepImuPeriod();
    steps += substeps;
  }
  state.counters["steps/s"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
}
BENCHMARK(BulletSteps);

void BulletFall(benchmark::State& state) {
  const RobotParams p = DefaultRobotParams();
  LandingReport landing;
  for (auto _ : state) {
    landing = RunOpenLoopDrop(p, {}, kBendAndSweep);
    benchmark::DoNotOptimize(landing);
  }
  state.counters["falls/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["drift"] = landing.angmom_drift_kg_m2_s;
  state.counters["drift/peak"] = landing.angmom_drift_kg_m2_s / landing.peak_body_angmom_kg_m2_s;
}
BENCHMARK(BulletFall)->Unit(benchmark::kMillisecond);

void MujocoSteps(benchmark::State& state) {
  const Recorded& rec = BulletFlight();
  MujocoRobot robot(DefaultRobotParams());
  robot.SetRestPose(Eigen::Vector3d::Zero(), rec.front0, {0.0, 0.0});
  size_t hint = 0;
  int64_t steps = 0;
  for (auto _ : state) {
    const double t = rec.joints.front().time_s + robot.time_s();
    if (t + robot.timestep_s() > rec.joints.back().time_s) {
      state.PauseTiming();
      robot.SetRestPose(Eigen::Vector3d::Zero(), rec.front0, {0.0, 0.0});
      hint = 0;
      state.ResumeTiming();
      continue;
    }
    const JointReference ref = InterpolateJoints(rec.joints, t, &hint);
    robot.StepTracking(ref.joint_rad, ref.joint_rad_s, ref.joint_rad_s2);
    ++steps;
  }
  state.counters["steps/s"] =
      benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
}
BENCHMARK(MujocoSteps);

// The bare engine: one RK4 step with the hinges free (no tracking torques computed).
void MujocoStepsFree(benchmark::State& state) {
  MujocoRobot robot(DefaultRobotParams());
  robot.SetRestPose(Eigen::Vector3d::Zero(), BulletFlight().front0, {0.0, 0.0});
  for (auto _ : state) robot.Step();
  state.counters["steps/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(MujocoStepsFree);

void MujocoFall(benchmark::State& state) {
  const Recorded& rec = BulletFlight();
  MujocoRobot robot(DefaultRobotParams());
  ReplayResult r;
  for (auto _ : state) {
    r = MujocoReplay(robot, rec.front0, rec.joints);
    benchmark::DoNotOptimize(r);
  }
  state.counters["falls/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["drift"] = r.angmom_drift_kg_m2_s;
  state.counters["drift/peak"] = r.angmom_drift_kg_m2_s / r.peak_front_angmom_kg_m2_s;
}
BENCHMARK(MujocoFall)->Unit(benchmark::kMillisecond);

void PrintSideBySide() {
  const RobotParams p = DefaultRobotParams();
  const Recorded& rec = BulletFlight();
  const ReplayResult mj = MujocoReplay(p, rec.front0, rec.joints);
  const double bullet_rel = rec.landing.angmom_drift_kg_m2_s / rec.landing.peak_body_angmom_kg_m2_s;
  const double mj_rel = mj.angmom_drift_kg_m2_s / mj.peak_front_angmom_kg_m2_s;
  std::printf(
      "\nbend-and-sweep fall, %.3f s of flight at dt %.3g ms (default step)\n"
      "%-8s %22s %22s\n%-8s %22.3e %22.3e\n%-8s %22.3e %22.3e\n",
      mj.end_time_s - rec.joints.front().time_s, p.drop.physics_dt_s * 1e3, "", "Bullet",
      "MuJoCo RK4", "drift", rec.landing.angmom_drift_kg_m2_s, mj.angmom_drift_kg_m2_s, "of peak",
      bullet_rel, mj_rel);
  std::printf("(drift: max |L(t) - L(0)| kg m^2/s about the COM; peak: the front body's |L|)\n");
}

}  // namespace
}  // namespace felis::sim

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  felis::sim::PrintSideBySide();
  return 0;
}

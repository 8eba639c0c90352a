// SPDX-License-Identifier: MIT
#include "demo_data.hpp"

#include <cmath>
#include <fstream>
#include <mutex>
#include <sstream>
#include <thread>

#include "felis/fw/qtable.hpp"
#include "felis/sim/closed_loop.hpp"
#include "felis/sim/evaluation.hpp"
#include "felis/sim/open_loop.hpp"
#include "felis/sim/posture.hpp"
#include "felis/sim/robot_model.hpp"
#include "felis/sim/sarsa.hpp"
#include "landing_json.hpp"
#include "progress.hpp"

namespace felis::tools {
namespace {

using nlohmann::json;
constexpr double kRadToDeg = 180.0 / M_PI;

// Replay and plot values are rounded so the page stays small; landings are kept exact.
double Round(double v, double scale) {
  return std::round(v * scale) / scale;
}

double BinaryAngleDeg(fw::BinaryAngle a) {
  return a.Signed() * (360.0 / 4294967296.0);
}

const char* LinkName(sim::Link link) {
  switch (link) {
    case sim::Link::kFront:
      return "front";
    case sim::Link::kBracket:
      return "bracket";
    case sim::Link::kRear:
      return "rear";
  }
  return "?";
}

// Appends one frame (box poses) and one plot sample of the plant's own posture.
class FlightRecorder {
 public:
  void Record(const sim::Plant& plant) {
    const sim::PlantState s = plant.state();
    j_["t_s"].push_back(Round(s.time_s, 1e4));
    json frame = json::array();
    for (const sim::Plant::BoxPose& b : plant.BoxPoses()) {
      for (int i = 0; i < 3; ++i) frame.push_back(Round(b.centre_m[i], 1e5));
      const Eigen::Quaterniond& q = b.orientation;
      for (double v : {q.w(), q.x(), q.y(), q.z()}) frame.push_back(Round(v, 1e5));
    }
    j_["poses"].push_back(std::move(frame));
    const Eigen::Matrix3d front = s.front_to_world.toRotationMatrix();
    const sim::PostureDeg p = sim::PostureFromOrientation(front);
    j_["psi_deg"].push_back(Round(p.psi_deg, 1e3));
    j_["theta_deg"].push_back(Round(p.theta_deg, 1e3));
    j_["tilt_deg"].push_back(Round(sim::TiltDeg(front, s.rear_to_world.toRotationMatrix()), 1e3));
    j_["joint1_deg"].push_back(Round(s.joint_rad[0] * kRadToDeg, 1e3));
    j_["joint2_deg"].push_back(Round(s.joint_rad[1] * kRadToDeg, 1e3));
    j_["phase"].push_back(static_cast<int>(s.stage));
  }
  void RecordFirmware(const sim::Plant& plant, const fw::TickOutputs& out) {
    for (int i = 0; i < fw::kNumServos; ++i) {
      const std::string n = std::to_string(i + 1);
      j_["target" + n + "_deg"].push_back(Round(BinaryAngleDeg(out.cmd[i].target), 1e3));
      j_["cmd" + n + "_rad_s"].push_back(Round(plant.servo_command(i), 1e4));
    }
    j_["est_psi_deg"].push_back(Round(BinaryAngleDeg(out.telemetry.psi), 1e3));
    j_["est_theta_deg"].push_back(Round(BinaryAngleDeg(out.telemetry.theta), 1e3));
    j_["fw_phase"].push_back(static_cast<int>(out.telemetry.phase));
  }
  json Take(const std::string& label, const sim::LandingReport& landing) {
    j_["label"] = label;
    j_["landing"] = LandingJson(landing);
    j_["frame_dt_s"] = kFrameTicks * 1e-3;
    return std::move(j_);
  }

 private:
  json j_ = json::object();
};

}  // namespace

json BuildModelJson(const sim::RobotParams& params) {
  const sim::RobotModel model = sim::BuildRobotModel(params);
  json boxes = json::array();
  for (const sim::BoxPart& b : model.boxes) {
    boxes.push_back(
        {{"name", b.name},
         {"link", LinkName(b.link)},
         {"half_extents_m", {b.half_extents_m.x(), b.half_extents_m.y(), b.half_extents_m.z()}},
         {"is_foot", b.is_foot}});
  }
  return {{"boxes", boxes}, {"ground_z_m", 0.0}};
}

json RecordUnlearnedFlight(const sim::RobotParams& params, const sim::DropSetup& setup) {
  FlightRecorder rec;
  long n = 0;
  const sim::LandingReport landing =
      sim::RunOpenLoopDrop(params, setup, {}, [&](const sim::Plant& p) {
        if (n++ % kFrameTicks == 0) rec.Record(p);
      });
  return rec.Take("unlearned: servos hold neutral", landing);
}

json RecordLearnedFlight(const sim::RobotParams& params, const sim::DropSetup& setup,
                         const sim::Policy& policy, const std::string& label) {
  FlightRecorder rec;
  long n = 0;
  // The observer runs after each tick: frames at kFrameTicks, 2 kFrameTicks ... ms (the page
  // looks frames up by time, so the open loop's extra frame at 0 does not matter).
  const sim::Flight flight =
      sim::FlyClosedLoop(params, setup, policy, [&](const sim::Plant& p, const fw::TickOutputs& o) {
        if (++n % kFrameTicks == 0) {
          rec.Record(p);
          rec.RecordFirmware(p, o);
        }
      });
  json j = rec.Take(label, flight.landing);
  j["decisions"] = json::array();
  for (const sim::PolicyDecision& d : flight.decisions) {
    j["decisions"].push_back({{"t_s", d.time_s}, {"state", d.state}, {"action", d.action}});
  }
  j["released"] = flight.released;
  return j;
}

json GridJson() {
  json out = json::array();
  for (const sim::PostureDeg& c : sim::TableTwoGrid()) {
    out.push_back({{"psi0_deg", c.psi_deg}, {"theta0_deg", c.theta_deg}});
  }
  return out;
}

json BuildGridJson(const sim::RobotParams& params, const sim::Policy& policy,
                   const std::string& name, int threads) {
  sim::ThreadPool pool(threads);
  const std::vector<sim::PostureDeg> cases = sim::TableTwoGrid();
  Progress progress("Table II, " + name, static_cast<long>(cases.size()));
  long done = 0;
  // Seed 1 and the nominal robot: the same cases `felis eval --initial grid` flies.
  const std::vector<sim::Flight> results = sim::FlyCases(
      cases, 1, policy, [&](uint64_t) { return params; }, pool, [&]() { progress.Update(++done); });
  progress.Finish();
  json out = {{"name", name}, {"available", true}, {"origin", policy.origin}};
  int on_feet = 0;
  for (size_t i = 0; i < cases.size(); ++i) {
    json c = LandingJson(results[i].landing);
    c["psi0_deg"] = cases[i].psi_deg;
    c["theta0_deg"] = cases[i].theta_deg;
    out["cases"].push_back(c);
    on_feet += results[i].landing.on_feet ? 1 : 0;
  }
  out["on_feet"] = on_feet;
  return out;
}

namespace {

// A results file's "cases" with only `keys` kept: {"available", "origin", "cases"}, or
// {"available": false, "reason"} when the file is missing, not `what`, or a case lacks a key.
json LoadCasesJson(const std::string& path, const std::string& what,
                   const std::vector<std::string>& keys) {
  std::ifstream in(path);
  if (!in) return {{"available", false}, {"reason", path + " not found"}};
  json doc = json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (doc.is_discarded() || !doc.contains("cases") || !doc["cases"].is_array()) {
    return {{"available", false}, {"reason", path + ": not " + what}};
  }
  json cases = json::array();
  for (const json& c : doc["cases"]) {
    json kept = json::object();
    for (const std::string& k : keys) {
      if (!c.contains(k)) return {{"available", false}, {"reason", path + ": a case without " + k}};
      kept[k] = c[k];
    }
    cases.push_back(kept);
  }
  return {{"available", true}, {"origin", path}, {"cases", cases}};
}

}  // namespace

json LoadBoundsJson(const std::string& path) {
  return LoadCasesJson(path, "a bound table", {"psi0_deg", "theta0_deg", "bound_tilt_deg"});
}

json LoadSphereJson(const std::string& path) {
  return LoadCasesJson(
      path, "felis eval --bound --json output",
      {"psi0_deg", "theta0_deg", "tilt_deg", "landed", "on_feet", "bound_tilt_deg"});
}

json LoadLearningJson(const std::string& csv_path, const std::string& name) {
  std::ifstream in(csv_path);
  if (!in) return {{"name", name}, {"available", false}, {"reason", csv_path + " not found"}};
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  {
    std::stringstream ss(line);
    for (std::string h; std::getline(ss, h, ',');) header.push_back(h);
  }
  auto col = [&](const std::string& key) {
    for (size_t i = 0; i < header.size(); ++i)
      if (header[i] == key) return static_cast<int>(i);
    throw std::runtime_error(csv_path + ": no column " + key);
  };
  const int c_reward = col("reward"), c_tilt = col("tilt_deg"), c_feet = col("on_feet"),
            c_eps = col("epsilon"), c_landed = col("landed");
  std::vector<std::array<double, 4>> rows;  // reward, tilt, on_feet, epsilon
  for (int n = 2; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    std::vector<double> v;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');)
      v.push_back(std::strtod(cell.c_str(), nullptr));
    if (v.size() < header.size())
      throw std::runtime_error(csv_path + ":" + std::to_string(n) + ": too few columns");
    // An episode that never landed has no tilt (its row holds 0): it counts as the worst.
    const double tilt = v[c_landed] != 0 ? v[c_tilt] : sim::kNotLandedTiltDeg;
    rows.push_back({v[c_reward], tilt, v[c_feet], v[c_eps]});
  }
  const size_t bin = std::max<size_t>(1, (rows.size() + 399) / 400);
  json out = {{"name", name},
              {"available", true},
              {"origin", csv_path},
              {"episodes", rows.size()},
              {"bin_episodes", bin}};
  for (size_t start = 0; start < rows.size(); start += bin) {
    const size_t end = std::min(rows.size(), start + bin);
    std::array<double, 4> sum{};
    for (size_t i = start; i < end; ++i)
      for (int k = 0; k < 4; ++k) sum[k] += rows[i][k];
    const double n = static_cast<double>(end - start);
    out["episode"].push_back(start);
    out["reward"].push_back(Round(sum[0] / n, 1e4));
    out["tilt_deg"].push_back(Round(sum[1] / n, 1e2));
    out["on_feet_rate"].push_back(Round(sum[2] / n, 1e4));
    out["epsilon"].push_back(Round(sum[3] / n, 1e4));
  }
  return out;
}

json BuildPolicyMapJson(const sim::Policy& policy, const std::string& name) {
  const fw::QTable& t = policy.table;
  constexpr int kBins = 32;
  const double scale = t.scale_q16 / 65536.0;
  // A deployable table keeps only the actions: no values to map, and its never-trained states
  // (all values equal in the source) look like any other state choosing action 0.
  const bool has_values = sim::HoldsQValues(policy);
  json out = {{"name", name},
              {"available", true},
              {"origin", policy.origin},
              {"has_values", has_values},
              {"bins", kBins},
              {"levels", t.num_levels},
              {"num_states", t.num_states},
              {"num_dims", t.space.num_dims}};
  for (int s = 0; s < fw::kNumServos; ++s) {
    json lv = json::array();
    for (int l = 0; l < t.num_levels; ++l) lv.push_back(Round(BinaryAngleDeg(t.levels[s][l]), 1e3));
    out["levels_deg"].push_back(lv);
  }
  // Bin centres: psi varies along the map's x axis, theta along its y axis.
  const uint32_t width = 4294967296ull / kBins;
  for (int it = 0; it < kBins; ++it) {
    for (int ip = 0; ip < kBins; ++ip) {
      fw::FeatureVector f;
      const int64_t lo = -2147483648ll;
      f.Set(fw::Feature::kPsi, static_cast<int32_t>(lo + int64_t{width} * ip + width / 2));
      f.Set(fw::Feature::kTheta, static_cast<int32_t>(lo + int64_t{width} * it + width / 2));
      const uint32_t state = fw::StateIndex(t.space, f);
      const uint16_t a = fw::ArgmaxAction(t, state);
      out["action"].push_back(a);
      // A row whose actions are all equal has no preference (never updated in training).
      bool flat = has_values;
      for (uint16_t b = 1; b < t.num_actions && flat; ++b)
        flat = fw::QValue(t, state, b) == fw::QValue(t, state, 0);
      out["flat"].push_back(flat ? 1 : 0);
      out["value"].push_back(has_values ? Round(fw::QValue(t, state, a) * scale, 1e4) : 0.0);
    }
  }
  return out;
}

}  // namespace felis::tools

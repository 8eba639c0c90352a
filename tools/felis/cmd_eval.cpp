// SPDX-License-Identifier: MIT
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <thread>

#include "commands.hpp"
#include "felis/sim/evaluation.hpp"
#include "felis/sim/sarsa.hpp"
#include "felis/sim/variation.hpp"
#include "progress.hpp"

namespace felis::tools {
namespace {

struct EvalOptions {
  std::string policy = "paper", initial = "grid", noise = "on";
  uint64_t seed = 1;
  double randomize_pct = 0;
  int threads = 0;
  bool json = false;
};

// The initial conditions: a file of "psi_deg,theta_deg" lines, the paper's Table II grid,
// random:N (any roll, |pitch| <= 15 deg) or sphere:N (feet-down direction uniform on the sphere).
std::vector<sim::PostureDeg> InitialConditions(const std::string& spec, uint64_t seed) {
  std::vector<sim::PostureDeg> out;
  std::mt19937_64 rng(seed ^ 0x1417ull);
  auto count = [&](const std::string& prefix) {
    const std::string n = spec.substr(prefix.size());
    size_t used = 0;
    long v = -1;
    try {
      v = std::stol(n, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != n.size() || v < 1 || v > 100000) {
      throw std::invalid_argument("--initial " + spec + ": N must be 1..100000");
    }
    return v;
  };
  if (spec == "grid") {
    out = sim::TableTwoGrid();
  } else if (spec.rfind("random:", 0) == 0) {
    const long n = count("random:");
    for (long i = 0; i < n; ++i)
      out.push_back(
          sim::RandomOrientation(sim::EpisodeSeed(seed ^ 0xe7a1ull, static_cast<int>(i))));
  } else if (spec.rfind("sphere:", 0) == 0) {
    std::normal_distribution<double> n01(0.0, 1.0);
    for (long i = count("sphere:"); i > 0; --i) {
      double x = n01(rng), y = n01(rng), z = n01(rng);
      const double norm = std::sqrt(x * x + y * y + z * z);
      x /= norm, y /= norm, z /= norm;
      // d: the body's z axis in world, uniform on the sphere. With R = Ry(-theta) Rx(psi),
      // d = (-cos(psi) sin(theta), -sin(psi), cos(psi) cos(theta)); take cos(theta) >= 0.
      const double cos_psi = (z >= 0 ? 1.0 : -1.0) * std::sqrt(x * x + z * z);
      const double psi = std::atan2(-y, cos_psi);
      const double theta = cos_psi != 0 ? std::atan2(-x / cos_psi, z / cos_psi) : 0.0;
      out.push_back({psi * 180.0 / M_PI, theta * 180.0 / M_PI});
    }
  } else {
    std::ifstream in(spec);
    if (!in)
      throw std::invalid_argument("--initial " + spec +
                                  ": not grid, random:N, sphere:N or a readable file");
    std::string line;
    for (int n = 1; std::getline(in, line); ++n) {
      const auto hash = line.find('#');
      if (hash != std::string::npos) line.resize(hash);
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
      double psi = 0, theta = 0;
      char comma = 0, extra = 0;
      std::istringstream ss(line);
      if (!(ss >> psi >> comma >> theta) || comma != ',' || (ss >> extra) || std::fabs(psi) > 180 ||
          std::fabs(theta) > 90) {
        throw std::invalid_argument(
            spec + ":" + std::to_string(n) +
            ": expected psi_deg,theta_deg with |psi| <= 180, |theta| <= 90");
      }
      out.push_back({psi, theta});
    }
    if (out.empty()) throw std::invalid_argument(spec + ": no initial conditions");
  }
  return out;
}

sim::RobotParams CaseParams(const sim::RobotParams& p, const EvalOptions& o, uint64_t case_seed) {
  const sim::RobotParams r = sim::RandomizeParams(p, o.randomize_pct, case_seed);
  return o.noise == "off" ? sim::WithoutSensorNoise(r) : r;
}

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const double idx = q * static_cast<double>(v.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(idx));
  const size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (v[hi] - v[lo]) * (idx - static_cast<double>(lo));
}

}  // namespace

Runner AddEvalCommand(CLI::App& app, const CommonOptions& common) {
  auto o = std::make_shared<EvalOptions>();
  app.add_option("--policy", o->policy, "paper, extended or a policy file")->capture_default_str();
  app.add_option("--initial", o->initial,
                 "FILE (psi_deg,theta_deg per line), grid, random:N or "
                 "sphere:N")
      ->capture_default_str();
  app.add_option("--seed", o->seed, "seed of the initial conditions and sensor noise")
      ->capture_default_str();
  app.add_option("--noise", o->noise, "IMU noise and bias")
      ->capture_default_str()
      ->check(CLI::IsMember({"on", "off"}));
  app.add_option("--randomize", o->randomize_pct, "randomize masses and servo figures by +-PCT %")
      ->check(CLI::Range(0.0, 50.0));
  app.add_option("--threads", o->threads, "worker threads (default: all cores)")
      ->check(CLI::Range(0, 256));
  app.add_flag("--json", o->json, "print the cases and a summary as JSON");
  return [&common, o]() {
    const sim::RobotParams params = sim::LoadRobotParams(common.robot_params_path);
    const sim::Policy policy = sim::LoadPolicy(o->policy, params);
    const std::vector<sim::PostureDeg> cases = InitialConditions(o->initial, o->seed);
    const int threads = o->threads > 0
                            ? o->threads
                            : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
    Progress progress("eval", static_cast<long>(cases.size()));
    long done = 0;
    const std::vector<sim::LandingReport> results = sim::FlyCases(
        cases, o->seed, policy,
        [&](uint64_t case_seed) { return CaseParams(params, *o, case_seed); }, threads,
        [&]() { progress.Update(++done); });
    progress.Finish();
    std::vector<double> tilts;
    int on_feet = 0;
    nlohmann::json jcases = nlohmann::json::array();
    for (size_t i = 0; i < cases.size(); ++i) {
      const auto& r = results[i];
      tilts.push_back(r.tilt_deg);
      on_feet += r.on_feet ? 1 : 0;
      jcases.push_back({{"psi0_deg", cases[i].psi_deg},
                        {"theta0_deg", cases[i].theta_deg},
                        {"psi_deg", r.psi_deg},
                        {"theta_deg", r.theta_deg},
                        {"tilt_deg", r.tilt_deg},
                        {"on_feet", r.on_feet},
                        {"landed", r.landed}});
    }
    const nlohmann::json summary = {{"n", cases.size()},
                                    {"on_feet_rate", on_feet / static_cast<double>(cases.size())},
                                    {"median_tilt_deg", Percentile(tilts, 0.5)},
                                    {"p95_tilt_deg", Percentile(tilts, 0.95)}};
    if (o->json) {
      std::printf("%s\n", nlohmann::json({{"cases", jcases}, {"summary", summary}}).dump().c_str());
      return 0;
    }
    std::printf("policy %s\n%10s %10s | %9s %9s %9s %8s\n", policy.origin.c_str(), "psi0 deg",
                "theta0 deg", "psi deg", "theta deg", "tilt deg", "on feet");
    for (size_t i = 0; i < cases.size(); ++i) {
      const auto& r = results[i];
      std::printf("%10.1f %10.1f | %9.1f %9.1f %9.1f %8s\n", cases[i].psi_deg, cases[i].theta_deg,
                  r.psi_deg, r.theta_deg, r.tilt_deg, r.on_feet ? "yes" : "no");
    }
    std::printf("n = %zu, on its feet %d (%.0f %%), median tilt %.1f deg, p95 %.1f deg\n",
                cases.size(), on_feet, 100.0 * on_feet / static_cast<double>(cases.size()),
                Percentile(tilts, 0.5), Percentile(tilts, 0.95));
    return 0;
  };
}

}  // namespace felis::tools

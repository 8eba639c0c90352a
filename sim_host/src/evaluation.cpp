// SPDX-License-Identifier: MIT
#include "felis/sim/evaluation.hpp"

#include <algorithm>
#include <cmath>

#include "felis/sim/result_pack.hpp"
#include "felis/sim/sarsa.hpp"

namespace felis::sim {

std::vector<PostureDeg> TableTwoGrid() {
  std::vector<PostureDeg> cases;
  for (double psi : {180.0, 135.0, 90.0, 45.0, -45.0, -90.0, -135.0}) {
    for (double theta : {0.0, 15.0, -15.0}) cases.push_back({psi, theta});
  }
  return cases;
}

double ScoredTiltDeg(const LandingReport& landing) {
  return landing.landed ? landing.tilt_deg : kNotLandedTiltDeg;
}

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const double idx = q * static_cast<double>(v.size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(idx));
  const size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (v[hi] - v[lo]) * (idx - static_cast<double>(lo));
}

uint64_t CaseSeed(uint64_t seed, size_t case_index) {
  return EpisodeSeed(seed, static_cast<int>(case_index));
}

std::vector<Flight> FlyCases(const std::vector<PostureDeg>& cases, uint64_t seed,
                             const Policy& policy, const CaseRobot& robot, WorkPool& pool,
                             const std::function<void()>& on_case_done) {
  return MapTyped<Flight>(
      pool, cases.size(),
      [&](size_t i) {
        const uint64_t case_seed = CaseSeed(seed, i);
        return FlyClosedLoop(robot(case_seed), {cases[i].psi_deg, cases[i].theta_deg, case_seed},
                             policy);
      },
      [](const Flight& f, Packer* p) { Pack(f, p); }, UnpackFlight,
      [&](size_t, const std::string&) {
        if (on_case_done) on_case_done();
      });
}

}  // namespace felis::sim

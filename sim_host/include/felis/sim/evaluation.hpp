// SPDX-License-Identifier: MIT
// Flying a policy from many initial conditions (felis eval, the demo's Table II): the firmware
// controller in the plant, one case per job of a WorkPool, results in case order.
#pragma once

#include <functional>
#include <vector>

#include "felis/sim/closed_loop.hpp"
#include "felis/sim/posture.hpp"
#include "felis/sim/work_pool.hpp"

namespace felis::sim {

// The paper's Table II-like grid: roll 180, 135, 90, 45, -45, -90, -135 deg, each at pitch 0,
// +15 and -15 deg, in that order.
std::vector<PostureDeg> TableTwoGrid();

// The robot for case seed s (noise, randomization); identity by default.
using CaseRobot = std::function<RobotParams(uint64_t case_seed)>;

// The seed of case i (IMU noise, randomization): what FlyCases uses, and what anything that must
// see the same robot as case i (felis eval --bound) uses.
uint64_t CaseSeed(uint64_t seed, size_t case_index);

// The tilt a summary (a median, a mean, a progress line) counts for a landing. A fall that never
// touched the ground within drop.max_fall_s has no tilt; counting the 0 of its empty report
// would make it the best result, so it counts as the worst one, upside down (and it is never
// on its feet). Per-case output shows no tilt for it (landed: false).
inline constexpr double kNotLandedTiltDeg = 180.0;
double ScoredTiltDeg(const LandingReport& landing);

// The q-quantile (0..1) of v, linear between order statistics; 0 for an empty v.
double Percentile(std::vector<double> v, double q);

// Case i flies with seed CaseSeed(seed, i) on the pool; on_case_done runs on the calling
// thread after each case (progress).
std::vector<Flight> FlyCases(const std::vector<PostureDeg>& cases, uint64_t seed,
                             const Policy& policy, const CaseRobot& robot, WorkPool& pool,
                             const std::function<void()>& on_case_done = {});

}  // namespace felis::sim

// SPDX-License-Identifier: MIT
// The initial conditions of `felis eval --initial SPEC`.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "felis/sim/posture.hpp"

namespace felis::tools {

// SPEC: a file of "psi_deg,theta_deg" lines (# comments), grid (the paper's Table II),
// random:N (any roll, |pitch| <= 15 deg), sphere:N (feet-down direction uniform on the
// sphere), drawn from `seed`, or rollgrid:STEP (roll 0..180 x pitch -90..90 deg by STEP, roll
// outer: every orientation up to the left-right mirror). Throws std::invalid_argument naming the
// spec (and line) on bad input.
std::vector<sim::PostureDeg> InitialConditions(const std::string& spec, uint64_t seed);

}  // namespace felis::tools

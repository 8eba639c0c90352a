// SPDX-License-Identifier: MIT
// The data of the demo report (`felis demo`), gathered as JSON for the page to draw: two
// recorded falls (the unlearned robot and the firmware flying a table), the paper's Table II
// grid for each policy, the learning curves and the policy maps. Each Build* function is
// independent; a policy or file that is absent gives {"available": false, "reason": ...} so
// the page can say so instead of failing.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "felis/sim/plant.hpp"
#include "felis/sim/policy_file.hpp"
#include "felis/sim/robot_params.hpp"

namespace felis::tools {

// Every kFrameTicks IMU ticks (1 ms each) one replay frame and one plot sample are kept.
inline constexpr int kFrameTicks = 5;

// The boxes as the page draws them: name, link (front|bracket|rear), half extents (m), foot.
nlohmann::json BuildModelJson(const sim::RobotParams& params);

// The unlearned robot (servos hold the neutral targets, open loop) from `setup`:
// {"label", "landing": {...}, "t_s": [...], "poses": [[x, y, z, qw, qx, qy, qz] per box ...]
// per frame, "psi_deg", "theta_deg", "tilt_deg", "joint1_deg", "joint2_deg", "phase"}.
nlohmann::json RecordUnlearnedFlight(const sim::RobotParams& params, const sim::DropSetup& setup);

// The firmware controller flying `policy` from `setup`: the fields above plus the policy's
// targets (deg), the PD driver's servo commands (rad/s), the firmware's own psi/theta
// estimate and its decisions (time, state, action). The landing is the plant's report, the
// same one `felis drop --policy P --json` prints for this setup.
nlohmann::json RecordLearnedFlight(const sim::RobotParams& params, const sim::DropSetup& setup,
                                   const sim::Policy& policy, const std::string& label);

// The Table II grid: [{"psi0_deg", "theta0_deg"}...], in the order BuildGridJson flies it.
nlohmann::json GridJson();

// The Table II grid (7 rolls x 3 pitches, as `felis eval --initial grid`), flown with the
// policy with `felis eval`'s case seeds (seed 1), so it equals `felis eval --policy P
// --initial grid --json`. Uses `threads` workers and shows progress.
nlohmann::json BuildGridJson(const sim::RobotParams& params, const sim::Policy& policy,
                             const std::string& name, int threads);

// config/policies/sphere.json when present (felis eval --bound --json over rollgrid:STEP):
// {"available", "origin", "cases": [{psi0_deg, theta0_deg, tilt_deg, landed, on_feet,
// bound_tilt_deg}]}, or {"available": false, "reason"}.
nlohmann::json LoadSphereJson(const std::string& path);
// config/policies/bounds.json when present ({"cases": [{"psi0_deg", "theta0_deg",
// "bound_tilt_deg"}...]}), else {"available": false}.
nlohmann::json LoadBoundsJson(const std::string& path);

// A learning curve CSV (`felis train`'s learning.csv) reduced to at most ~400 bins of
// consecutive episodes: mean reward, mean tilt, on-feet rate and epsilon per bin.
nlohmann::json LoadLearningJson(const std::string& csv_path, const std::string& name);

// The 32 x 32 map over psi x theta (bin centres over [-180, 180) deg) of the greedy action
// and its value (Q raw * scale), and whether the row is flat (all actions equal: never learned).
// Dimensions other than psi and theta (extended tables) are read at 0: joints neutral, body at
// rest.
nlohmann::json BuildPolicyMapJson(const sim::Policy& policy, const std::string& name);

}  // namespace felis::tools

// SPDX-License-Identifier: MIT
// felis eval --bound: each case's physical bound (sim::PlanDrop in the case's robot, seeded with
// what the policies flew there), one case per job of the work pool, so a machine or a cluster
// balances cases by what they really cost (a search varies several-fold from case to case).
//
// With a checkpoint file, every finished case is saved at once (written atomically by the
// leader rank); the same command run again reads the file, skips the cases it holds and
// searches the rest, and an interrupt saves and exits 130. The file records a fingerprint of
// everything the bounds depend on (cases, robot file, seeds, search settings, the policies'
// actions): a file from other settings is refused, never mixed in.
#pragma once

#include <string>
#include <vector>

#include "felis/sim/planner.hpp"
#include "felis/sim/posture.hpp"
#include "felis/sim/work_pool.hpp"

namespace felis::tools {

struct BoundJob {
  std::vector<sim::PostureDeg> cases;
  std::vector<sim::RobotParams> robots;              // case i's robot (randomized as it flew)
  std::vector<std::vector<std::vector<int>>> seeds;  // case i: the action sequences flown there
  std::vector<uint64_t> case_seeds;
  sim::PlanConfig plan;           // beam and refine (its seeds are set per case)
  std::string fingerprint_extra;  // what else the bounds depend on (robot file, options)
  std::string checkpoint_path;    // empty: none
};

// The scored bound tilt of every case (sim::ScoredTiltDeg), in case order.
std::vector<double> SearchBounds(const BoundJob& job, sim::WorkPool& pool);

}  // namespace felis::tools

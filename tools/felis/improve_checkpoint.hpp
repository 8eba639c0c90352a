// SPDX-License-Identifier: MIT
// felis improve's checkpoint: DIR/improve.json (settings, progress, the iteration's rollout
// samples), DIR/base.qtab (the table the iteration improves) and DIR/improve.csv (every drop's
// own landing, one row per drop). Written with WriteFileAtomic, improve.json last, so an
// interrupted run leaves the previous checkpoint whole.
#pragma once

#include <string>

#include "felis/sim/rollout.hpp"

namespace felis::tools {

struct ImproveCheckpoint {
  felis::sim::RolloutConfig cfg;
  bool sensor_noise = true;
  std::string source;  // the table the run started from (a name or path, for the record)
};

void SaveImproveCheckpoint(const std::string& dir, const ImproveCheckpoint& meta,
                           const felis::sim::RolloutImprover& improver);
// Reads DIR's checkpoint; throws naming the file and the fault if it is missing or corrupt.
ImproveCheckpoint LoadImproveMeta(const std::string& dir);
// Restores the run's progress into `improver` (built with LoadImproveMeta's settings).
void LoadImproveProgress(const std::string& dir, felis::sim::RolloutImprover* improver);
std::string ImproveCsv(const felis::sim::RolloutImprover& improver);

}  // namespace felis::tools

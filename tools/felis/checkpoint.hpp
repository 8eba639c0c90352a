// SPDX-License-Identifier: MIT
// Training checkpoints: DIR/checkpoint.json (settings, progress, CRC of the table) and
// DIR/q.f64 (the float table, little-endian doubles), DIR/learning.csv (one row per episode).
// Every file is written to a temporary name, flushed to disk and renamed, so an interrupted
// run leaves the previous checkpoint intact.
#pragma once

#include <string>
#include <vector>

#include "felis/sim/sarsa.hpp"

namespace felis::tools {

struct CheckpointMeta {
  std::string mode;
  felis::sim::SarsaConfig cfg;
  bool sensor_noise = true;  // the episodes' IMU noise and bias (felis train --noise)
  int episodes_done = 0;
};

// Creates DIR if missing; throws if it is not a writable directory.
void EnsureDirectory(const std::string& dir);
void WriteFileAtomic(const std::string& path, const std::string& bytes);
void SaveCheckpoint(const std::string& dir, const CheckpointMeta& meta,
                    const felis::sim::QFunction& q,
                    const std::vector<felis::sim::EpisodeResult>& history);
// Loads DIR's checkpoint into *q (whose shape must match) and *history. Throws with the file
// and the reason on a missing, corrupt or mismatched checkpoint.
CheckpointMeta LoadCheckpoint(const std::string& dir, felis::sim::QFunction* q,
                              std::vector<felis::sim::EpisodeResult>* history);
std::string LearningCsv(const std::vector<felis::sim::EpisodeResult>& history);

}  // namespace felis::tools

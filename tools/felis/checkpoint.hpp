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

// Creates DIR (and its parents) if missing; throws naming DIR and the reason if it is not a
// writable directory.
void EnsureDirectory(const std::string& dir);

// The files a train or improve run writes into its directory.
extern const char* const kRunFiles[7];
// A new run into DIR must not overwrite another one unawares: throws naming the run's files
// found there, unless `force`, which removes them (only them) first.
void PrepareNewRunDirectory(const std::string& dir, bool force);

// One setting of a run as the command line gives it and as the run's checkpoint holds it.
struct ResumeSetting {
  std::string option;  // "--seed"
  bool given = false;  // on this command line
  bool differs = false;
  std::string given_value, saved_value;  // given_value "" for a flag
};
// --resume continues the checkpoint's run: an option given with another value than the
// checkpoint's would be ignored, so it is refused, every such option named. `changeable` lists
// the options that may differ, for the message.
void RefuseResumeConflicts(const std::string& dir, const std::vector<ResumeSetting>& settings,
                           const std::string& changeable);
void WriteFileAtomic(const std::string& path, const std::string& bytes);
void SaveCheckpoint(const std::string& dir, const CheckpointMeta& meta,
                    const felis::sim::QFunction& q,
                    const std::vector<felis::sim::EpisodeResult>& history);
// Loads DIR's checkpoint into *q (whose shape must match) and *history. Throws with the file
// and the reason on a missing, corrupt or mismatched checkpoint.
CheckpointMeta LoadCheckpoint(const std::string& dir, felis::sim::QFunction* q,
                              std::vector<felis::sim::EpisodeResult>* history);
std::string LearningCsv(const std::vector<felis::sim::EpisodeResult>& history);
// The mode ("paper", "extended") of DIR's checkpoint, which fixes the table's shape.
std::string LoadCheckpointMode(const std::string& dir);

}  // namespace felis::tools

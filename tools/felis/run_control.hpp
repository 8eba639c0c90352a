// SPDX-License-Identifier: MIT
// What the long-running commands (train, improve) share: Ctrl-C / SIGTERM asks the work loop to
// stop at the next round so it can save a checkpoint, and the default thread count.
#pragma once

#include <chrono>

namespace felis::tools {

// Installs SIGINT and SIGTERM handlers that only set the flag StopRequested() reads.
void InstallStopSignals();
bool StopRequested();

// `requested` if > 0, else every core (at least 1).
int ThreadsOrAllCores(int requested);

// Wall-clock seconds since `start` (steady clock).
double SecondsSince(std::chrono::steady_clock::time_point start);

}  // namespace felis::tools

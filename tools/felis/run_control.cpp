// SPDX-License-Identifier: MIT
#include "run_control.hpp"

#include <algorithm>
#include <atomic>
#include <csignal>
#include <thread>

namespace felis::tools {
namespace {

std::atomic<bool> g_stop{false};
extern "C" void OnStopSignal(int) {
  g_stop = true;  // lock-free atomic store: async-signal-safe
}

}  // namespace

void InstallStopSignals() {
  std::signal(SIGINT, OnStopSignal);
  std::signal(SIGTERM, OnStopSignal);
}

bool StopRequested() {
  return g_stop;
}

int ThreadsOrAllCores(int requested) {
  return requested > 0 ? requested
                       : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace felis::tools

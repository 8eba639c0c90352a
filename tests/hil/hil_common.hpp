// SPDX-License-Identifier: MIT
// Shared helpers of the HIL test programs: a CHECK that counts failures instead of aborting
// (so one run reports every broken property), the --iface/--log-dir options, forked peers.
#pragma once

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "felis/hal/socketcan/can_socket.hpp"
#include "peer.hpp"

namespace felis::hil {

inline int g_failures = 0;
inline std::string g_iface = "vcan0";
inline std::string g_log_dir = "/tmp";

#define CHECK(cond, ...)                                                  \
  do {                                                                    \
    if (!(cond)) {                                                        \
      ++::felis::hil::g_failures;                                         \
      std::printf("CHECK FAILED %s:%d: %s: ", __FILE__, __LINE__, #cond); \
      std::printf(__VA_ARGS__);                                           \
      std::printf("\n");                                                  \
    }                                                                     \
  } while (0)

inline void ParseArgs(int argc, char** argv) {
  for (int i = 1; i + 1 < argc; i += 2) {
    if (std::strcmp(argv[i], "--iface") == 0) {
      g_iface = argv[i + 1];
    }
    if (std::strcmp(argv[i], "--log-dir") == 0) {
      g_log_dir = argv[i + 1];
    }
  }
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
}

// Prints "NAME PASS" or "NAME FAIL (n checks)"; returns the exit status.
inline int Finish(const char* name) {
  if (g_failures == 0) {
    std::printf("%s PASS\n", name);
  } else {
    std::printf("%s FAIL (%d checks)\n", name, g_failures);
  }
  return g_failures == 0 ? 0 : 1;
}

inline pid_t StartPeer(const PeerOptions& o) {
  std::fflush(stdout);
  const pid_t pid = fork();
  if (pid == 0) {
    _exit(RunPeer(o));
  }
  usleep(100000);  // let the peer bind before the first frame
  return pid;
}

// Waits for a peer (killing it first if asked); returns its exit status (0 when killed).
inline int StopPeer(pid_t pid, bool kill_it) {
  if (kill_it) {
    kill(pid, SIGKILL);
  }
  int st = 0;
  waitpid(pid, &st, 0);
  if (kill_it) {
    return 0;
  }
  return WIFEXITED(st) ? WEXITSTATUS(st) : 100;
}

inline void SleepUntil(int64_t t_ns) {
  const int64_t now = hal::socketcan::MonotonicNs();
  if (t_ns > now) {
    usleep(static_cast<useconds_t>((t_ns - now) / 1000));
  }
}

// Starts argv (argv[0] a path) with stdout to out_path (empty: inherited); returns the pid.
inline pid_t Spawn(const char* const* argv, const std::string& out_path) {
  std::fflush(stdout);
  const pid_t pid = fork();
  if (pid == 0) {
    if (!out_path.empty() && std::freopen(out_path.c_str(), "w", stdout) == nullptr) _exit(126);
    execv(argv[0], const_cast<char* const*>(argv));
    _exit(127);
  }
  return pid;
}

// Waits for a spawned process; returns its exit status (100 = killed by a signal).
inline int Wait(pid_t pid) {
  int st = 0;
  waitpid(pid, &st, 0);
  return WIFEXITED(st) ? WEXITSTATUS(st) : 100;
}

inline std::vector<std::string> ReadLines(const std::string& path) {
  std::vector<std::string> lines(1);
  if (std::FILE* f = std::fopen(path.c_str(), "r")) {
    for (int c = std::fgetc(f); c != EOF; c = std::fgetc(f)) {
      if (c == '\n') {
        lines.emplace_back();
      } else {
        lines.back().push_back(static_cast<char>(c));
      }
    }
    std::fclose(f);
  }
  if (lines.back().empty()) lines.pop_back();
  return lines;
}

inline std::string ReadFirstLine(const std::string& path) {
  const std::vector<std::string> lines = ReadLines(path);
  return lines.empty() ? std::string() : lines[0];
}

}  // namespace felis::hil

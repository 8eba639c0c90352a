// SPDX-License-Identifier: MIT
#include "ranks.hpp"

#include <fcntl.h>
#include <mpi.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <thread>
#include <vector>

#include "mpi_pool.hpp"
#include "run_control.hpp"

namespace felis::tools {
namespace {

bool g_mpi = false;
int g_rank = 0, g_ranks = 1;
int g_error_fd = STDERR_FILENO;  // this rank's stderr before a follower's went to /dev/null

// mpirun sets OMPI_COMM_WORLD_SIZE; srun sets PMIX_RANK (PMIx) or PMI_RANK (PMI-2).
bool LaunchedByMpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK"}) {
    if (std::getenv(v) != nullptr) return true;
  }
  return false;
}

void SilenceFollower() {
  g_error_fd = dup(STDERR_FILENO);
  std::fflush(stdout);
  std::fflush(stderr);
  const int null_fd = open("/dev/null", O_WRONLY);
  if (null_fd < 0) return;
  dup2(null_fd, STDOUT_FILENO);
  dup2(null_fd, STDERR_FILENO);
  close(null_fd);
}

}  // namespace

void StartRanks(int* argc, char*** argv) {
  if (!LaunchedByMpi()) return;
  int provided = 0;
  MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
  if (provided < MPI_THREAD_FUNNELED) {
    std::fprintf(stderr, "felis: error: the MPI library offers no MPI_THREAD_FUNNELED\n");
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
  g_mpi = true;
  MPI_Comm_rank(MPI_COMM_WORLD, &g_rank);
  MPI_Comm_size(MPI_COMM_WORLD, &g_ranks);
  if (g_rank != 0) SilenceFollower();
}

void FinishRanks(int status) {
  if (!g_mpi) return;
  std::fflush(stdout);
  std::fflush(stderr);
  if (status != 0 && g_ranks > 1) MPI_Abort(MPI_COMM_WORLD, status);
  MPI_Finalize();
  g_mpi = false;
}

bool UnderMpi() {
  return g_mpi;
}
int RankIndex() {
  return g_rank;
}
int RankCount() {
  return g_ranks;
}
bool IsLeaderRank() {
  return g_rank == 0;
}

std::unique_ptr<sim::WorkPool> MakeWorkPool(int threads) {
  const int n = ThreadsOrAllCores(threads);
  if (g_mpi) return MakeMpiPool(n);
  return std::make_unique<sim::ThreadPool>(n);
}

void RequireSingleRank(const std::string& command) {
  if (g_ranks > 1) {
    throw std::runtime_error("felis " + command +
                             " does not spread its work over MPI ranks: run it without mpirun "
                             "(train, improve, eval and plan do)");
  }
}

void ReportBalance(const sim::WorkPool& pool, double wall_s) {
  if (!g_mpi) return;
  const sim::WorkPool::Busy b = pool.busy();
  const double mine[3] = {static_cast<double>(b.jobs), b.busy_s, wall_s};
  std::vector<double> all(3 * static_cast<size_t>(g_ranks));
  MPI_Gather(mine, 3, MPI_DOUBLE, all.data(), 3, MPI_DOUBLE, 0, MPI_COMM_WORLD);
  if (g_rank != 0) return;
  double total = 0, most = 0;
  for (int r = 0; r < g_ranks; ++r) {
    const double busy = all[3 * r + 1];
    std::fprintf(stderr, "rank %d: %.0f jobs, busy %.1f s (thread-seconds) in %.1f s\n", r,
                 all[3 * r], busy, all[3 * r + 2]);
    total += busy;
    most = std::max(most, busy);
  }
  const double mean = total / g_ranks;
  std::fprintf(stderr, "balance: %d ranks x %d threads, busiest rank %.2f x the mean\n", g_ranks,
               pool.Workers() / g_ranks, mean > 0 ? most / mean : 1.0);
}

void ReportError(const std::string& message) {
  std::string line = g_ranks > 1 ? "felis (rank " + std::to_string(g_rank) + "): error: "
                                 : std::string("felis: error: ");
  line += message + "\n";
  if (write(g_error_fd, line.data(), line.size()) < 0) return;
}

void ExitInterrupted() {
  std::fflush(stdout);
  std::fflush(stderr);
  // A follower that ended first would make mpirun kill the job at once, the leader too, maybe
  // before its checkpoint is written: it waits for the leader's exit to end the job instead.
  if (g_mpi && g_rank != 0) std::this_thread::sleep_for(std::chrono::seconds(10));
  std::_Exit(130);
}

}  // namespace felis::tools

// SPDX-License-Identifier: MIT
// The processes of one `felis` run. Started by `mpirun` (or Slurm's `srun`), every rank runs the
// same command on the same inputs and the work pools share the jobs out between them (Open MPI;
// mpi_pool.cpp); rank 0, the leader, writes every file and prints every line. Started alone, felis
// never touches MPI and is one process with its threads, as it always was.
//
// Integration: main() calls StartRanks() first and FinishRanks(status) last. A command that spreads
// its work asks MakeWorkPool(threads); one that does not calls RequireSingleRank(name).
// Memory and time: no cost without mpirun; under it, MPI_Init once per process.
#pragma once

#include <memory>
#include <string>

#include "felis/sim/work_pool.hpp"

namespace felis::tools {

// Starts MPI when the environment says a launcher started this process (Open MPI's
// OMPI_COMM_WORLD_SIZE, or PMIx/PMI from srun), else nothing. On ranks other than 0, stdout and
// stderr go to /dev/null from here on (errors still reach the terminal: ReportError).
void StartRanks(int* argc, char*** argv);
// MPI_Finalize when MPI was started and `status` is 0. A rank that fails aborts the whole run
// (MPI_Abort with `status`): its partners would otherwise wait for it for ever.
void FinishRanks(int status);

// True when MPI was started (even with one rank). mpirun forwards Ctrl-C / SIGTERM to its
// ranks and kills them 1 s later, so a run under it saves at once instead of finishing the round.
bool UnderMpi();
int RankIndex();  // 0 without mpirun
int RankCount();  // 1 without mpirun
bool IsLeaderRank();

// A pool over every rank with `threads` threads each, every core when 0 (ThreadsOrAllCores);
// a ThreadPool without mpirun.
std::unique_ptr<sim::WorkPool> MakeWorkPool(int threads);
// Throws when more than one rank runs a command that does not spread its work.
void RequireSingleRank(const std::string& command);

// Collective under mpirun: the leader prints each rank's jobs and busy time (thread-seconds in
// jobs) and the busiest rank's share over the mean, after `wall_s` of work. Nothing without
// mpirun.
void ReportBalance(const sim::WorkPool& pool, double wall_s);

// An error line on the real stderr of this rank, tagged with the rank under mpirun.
void ReportError(const std::string& message);

// Ends the process with status 130, after flushing stdio: for the stop handler of a work pool,
// whose jobs may still be running (work_pool.hpp). The leader ends at once; a follower waits
// (10 s at most) for the leader's exit to end the job, so the leader's save is never cut short.
[[noreturn]] void ExitInterrupted();

}  // namespace felis::tools

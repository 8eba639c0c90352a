// SPDX-License-Identifier: MIT
// A WorkPool over the ranks of MPI_COMM_WORLD (work_pool.hpp), each with `threads` threads.
// Rank 0 hands out job indices on request, so a rank that drew long jobs simply asks less
// often: the work is balanced by its real cost, not by equal counts. Every rank gets every
// output (a broadcast at the end of the batch) and takes the same next step.
//
// Protocol (tags on MPI_COMM_WORLD): a rank asks rank 0 for k indices (k = its idle threads);
// rank 0 answers with up to k of them, or none once the batch is handed out, after which that
// rank asks no more; each finished job goes to rank 0 as (index, ok, bytes). Only the calling
// thread of each rank calls MPI (MPI_THREAD_FUNNELED); it polls every millisecond, so waiting
// costs no core. Map must be called by every rank with the same n (the same program).
#pragma once

#include <memory>

#include "felis/sim/work_pool.hpp"

namespace felis::tools {

// Requires MPI to be initialized with at least MPI_THREAD_FUNNELED.
std::unique_ptr<sim::WorkPool> MakeMpiPool(int threads);

}  // namespace felis::tools

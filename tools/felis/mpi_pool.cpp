// SPDX-License-Identifier: MIT
#include "mpi_pool.hpp"

#include <mpi.h>

#include <chrono>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>

namespace felis::tools {
namespace {

constexpr int kTagRequest = 7101;  // int: how many indices a rank can start now
constexpr int kTagAssign = 7102;   // int64[]: the indices given (none: the batch is handed out)
constexpr int kTagResult = 7103;   // bytes: uint64 index, uint8 ok, output or error message
constexpr auto kPoll = std::chrono::milliseconds(1);

using sim::JobOutcome;

std::string EncodeResult(size_t index, const JobOutcome& o) {
  sim::Packer p;
  p.Put<uint64_t>(index);
  p.Put<uint8_t>(o.ok ? 1 : 0);
  p.PutString(o.bytes);
  return p.Take();
}

// Receives one message of unknown length (after an MPI_Iprobe that found it).
std::string ReceiveBytes(const MPI_Status& probed, int tag) {
  int count = 0;
  MPI_Get_count(&probed, MPI_BYTE, &count);
  std::string bytes(static_cast<size_t>(count), '\0');
  MPI_Recv(bytes.data(), count, MPI_BYTE, probed.MPI_SOURCE, tag, MPI_COMM_WORLD,
           MPI_STATUS_IGNORE);
  return bytes;
}

class MpiPool final : public sim::WorkPool {
 public:
  MpiPool(int threads, int rank, int ranks) : threads_(threads), rank_(rank), ranks_(ranks) {}
  std::vector<std::string> Map(size_t n, const Job& job, const OnDone& on_done) override;
  int Workers() const override { return threads_ * ranks_; }

 private:
  // This rank's threads: they run the indices queued, until told the batch is over.
  struct Local {
    std::mutex mu;
    std::condition_variable work_cv, done_cv;
    std::deque<size_t> queue;
    std::deque<std::pair<size_t, JobOutcome>> finished;
    int running = 0;
    bool over = false;
  };
  void StartThreads(Local* l, const Job& job, std::vector<std::thread>* pool);
  void StopThreads(Local* l, std::vector<std::thread>* pool);
  std::vector<JobOutcome> Lead(size_t n, const Job& job, const OnDone& on_done);
  void Follow(size_t n, const Job& job);
  void Wait(MPI_Request* request) const;
  std::vector<JobOutcome> BroadcastOutcomes(std::vector<JobOutcome> outcomes) const;

  int threads_, rank_, ranks_;
};

}  // namespace

// Waits for a non-blocking call while polling the stop: a rank blocked in a collective whose
// partners have exited on a signal could otherwise never save its checkpoint.
void MpiPool::Wait(MPI_Request* request) const {
  for (int done = 0;;) {
    MPI_Test(request, &done, MPI_STATUS_IGNORE);
    if (done) return;
    PollStop();
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
}

// Every rank leaves with rank 0's outcomes: their total length, then the bytes in pieces that
// fit MPI's int counts.
std::vector<JobOutcome> MpiPool::BroadcastOutcomes(std::vector<JobOutcome> outcomes) const {
  const int rank = rank_;
  std::string all;
  if (rank == 0) {
    sim::Packer p;
    for (const JobOutcome& o : outcomes) {
      p.Put<uint8_t>(o.ok ? 1 : 0);
      p.PutString(o.bytes);
    }
    all = p.Take();
  }
  auto size = static_cast<uint64_t>(all.size());
  MPI_Request request;
  MPI_Ibcast(&size, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD, &request);
  Wait(&request);
  all.resize(size);
  constexpr uint64_t kPiece = 1u << 30;
  for (uint64_t at = 0; at < size; at += kPiece) {
    MPI_Ibcast(all.data() + at, static_cast<int>(std::min(kPiece, size - at)), MPI_BYTE, 0,
               MPI_COMM_WORLD, &request);
    Wait(&request);
  }
  if (rank == 0) return outcomes;
  sim::Unpacker u(all);
  for (JobOutcome& o : outcomes) {
    o.ok = u.Get<uint8_t>() != 0;
    o.bytes = u.GetString();
  }
  u.Done();
  return outcomes;
}

void MpiPool::StartThreads(Local* l, const Job& job, std::vector<std::thread>* pool) {
  for (int t = 0; t < threads_; ++t) {
    pool->emplace_back([this, l, &job]() {
      Busy mine;
      std::unique_lock<std::mutex> lock(l->mu);
      while (true) {
        l->work_cv.wait(lock, [&] { return !l->queue.empty() || l->over; });
        if (l->queue.empty()) break;
        const size_t i = l->queue.front();
        l->queue.pop_front();
        ++l->running;
        lock.unlock();
        JobOutcome o = sim::RunJob(job, i, &mine);
        lock.lock();
        --l->running;
        l->finished.emplace_back(i, std::move(o));
        l->done_cv.notify_one();
      }
      busy_.jobs += mine.jobs;  // under l->mu
      busy_.busy_s += mine.busy_s;
    });
  }
}

void MpiPool::StopThreads(Local* l, std::vector<std::thread>* pool) {
  {
    std::lock_guard<std::mutex> lock(l->mu);
    l->over = true;
  }
  l->work_cv.notify_all();
  for (auto& t : *pool) t.join();
}

std::vector<JobOutcome> MpiPool::Lead(size_t n, const Job& job, const OnDone& on_done) {
  std::vector<JobOutcome> outcomes(n);
  Local l;
  std::vector<std::thread> pool;
  StartThreads(&l, job, &pool);
  size_t next = 0, received = 0;
  int asking = ranks_ - 1;  // ranks not yet told that the batch is handed out
  auto record = [&](size_t i, JobOutcome o) {
    outcomes[i] = std::move(o);
    ++received;
    if (on_done && outcomes[i].ok) on_done(i, outcomes[i].bytes);
  };
  while (received < n || asking > 0) {
    int flag = 0;
    MPI_Status st;
    MPI_Iprobe(MPI_ANY_SOURCE, kTagRequest, MPI_COMM_WORLD, &flag, &st);
    if (flag) {
      int want = 0;
      MPI_Recv(&want, 1, MPI_INT, st.MPI_SOURCE, kTagRequest, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      std::vector<int64_t> give;
      {
        std::lock_guard<std::mutex> lock(l.mu);  // local threads take from `next` too
        while (static_cast<int>(give.size()) < want && next < n) give.push_back(next++);
      }
      if (give.empty()) --asking;
      MPI_Send(give.data(), static_cast<int>(give.size()), MPI_INT64_T, st.MPI_SOURCE, kTagAssign,
               MPI_COMM_WORLD);
    }
    MPI_Iprobe(MPI_ANY_SOURCE, kTagResult, MPI_COMM_WORLD, &flag, &st);
    if (flag) {
      const std::string bytes = ReceiveBytes(st, kTagResult);
      sim::Unpacker u(bytes);
      const auto i = static_cast<size_t>(u.Get<uint64_t>());
      JobOutcome o;
      o.ok = u.Get<uint8_t>() != 0;
      o.bytes = u.GetString();
      record(i, std::move(o));
    }
    std::unique_lock<std::mutex> lock(l.mu);
    // Keep this rank's own threads fed from the same counter.
    while (static_cast<int>(l.queue.size()) + l.running < threads_ && next < n) {
      l.queue.push_back(next++);
      l.work_cv.notify_one();
    }
    if (l.finished.empty()) l.done_cv.wait_for(lock, kPoll);
    std::deque<std::pair<size_t, JobOutcome>> done;
    done.swap(l.finished);
    lock.unlock();
    for (auto& [i, o] : done) record(i, std::move(o));
    PollStop();
  }
  StopThreads(&l, &pool);
  return outcomes;
}

void MpiPool::Follow(size_t n, const Job& job) {
  Local l;
  std::vector<std::thread> pool;
  StartThreads(&l, job, &pool);
  bool asked = false, handed_out = (n == 0);
  while (true) {
    std::unique_lock<std::mutex> lock(l.mu);
    const int idle = threads_ - static_cast<int>(l.queue.size()) - l.running;
    std::deque<std::pair<size_t, JobOutcome>> done;
    done.swap(l.finished);
    const bool idle_all = l.queue.empty() && l.running == 0;
    lock.unlock();
    for (const auto& [i, o] : done) {
      const std::string bytes = EncodeResult(i, o);
      MPI_Send(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, 0, kTagResult,
               MPI_COMM_WORLD);
    }
    if (handed_out && idle_all && done.empty()) break;
    if (!handed_out && !asked && idle > 0) {
      MPI_Send(&idle, 1, MPI_INT, 0, kTagRequest, MPI_COMM_WORLD);
      asked = true;
    }
    if (asked) {
      int flag = 0;
      MPI_Status st;
      MPI_Iprobe(0, kTagAssign, MPI_COMM_WORLD, &flag, &st);
      if (flag) {
        int count = 0;
        MPI_Get_count(&st, MPI_INT64_T, &count);
        std::vector<int64_t> got(static_cast<size_t>(count));
        MPI_Recv(got.data(), count, MPI_INT64_T, 0, kTagAssign, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        asked = false;
        handed_out = got.empty();
        lock.lock();
        for (int64_t i : got) l.queue.push_back(static_cast<size_t>(i));
        lock.unlock();
        l.work_cv.notify_all();
        continue;
      }
    }
    PollStop();
    lock.lock();
    if (l.finished.empty()) l.done_cv.wait_for(lock, kPoll);
  }
  StopThreads(&l, &pool);
}

std::vector<std::string> MpiPool::Map(size_t n, const Job& job, const OnDone& on_done) {
  // Every rank must be at the same batch: ranks that read different files (no shared file
  // system, a file changed under the run) would otherwise hand out each other's indices.
  const auto mine = static_cast<uint64_t>(n);
  uint64_t lo = 0, hi = 0;
  MPI_Request request;
  MPI_Iallreduce(&mine, &lo, 1, MPI_UINT64_T, MPI_MIN, MPI_COMM_WORLD, &request);
  Wait(&request);
  MPI_Iallreduce(&mine, &hi, 1, MPI_UINT64_T, MPI_MAX, MPI_COMM_WORLD, &request);
  Wait(&request);
  if (lo != hi) {
    throw std::runtime_error("MPI ranks disagree on the batch (" + std::to_string(lo) + " to " +
                             std::to_string(hi) +
                             " jobs): every rank must read the same input files");
  }
  std::vector<JobOutcome> outcomes;
  if (rank_ == 0) {
    outcomes = Lead(n, job, on_done);
  } else {
    Follow(n, job);
    outcomes.resize(n);
  }
  return sim::OutputsOrThrow(BroadcastOutcomes(std::move(outcomes)));
}

std::unique_ptr<sim::WorkPool> MakeMpiPool(int threads) {
  int rank = 0, ranks = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  return std::make_unique<MpiPool>(threads < 1 ? 1 : threads, rank, ranks);
}

}  // namespace felis::tools

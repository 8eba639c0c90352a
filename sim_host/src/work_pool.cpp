// SPDX-License-Identifier: MIT
#include "felis/sim/work_pool.hpp"

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <thread>

namespace felis::sim {

JobOutcome RunJob(const WorkPool::Job& job, size_t index, WorkPool::Busy* busy) {
  const auto start = std::chrono::steady_clock::now();
  JobOutcome out;
  try {
    out.bytes = job(index);
    out.ok = true;
  } catch (const std::exception& e) {
    out.bytes = e.what();
  }
  busy->jobs += 1;
  busy->busy_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

std::vector<std::string> OutputsOrThrow(std::vector<JobOutcome> outcomes) {
  std::vector<std::string> out;
  out.reserve(outcomes.size());
  for (JobOutcome& o : outcomes) {
    if (!o.ok) throw std::runtime_error(o.bytes);
    out.push_back(std::move(o.bytes));
  }
  return out;
}

std::vector<std::string> ThreadPool::Map(size_t n, const Job& job, const OnDone& on_done) {
  std::vector<JobOutcome> outcomes(n);
  std::mutex mu;
  std::condition_variable cv;
  std::deque<size_t> finished;  // indices done, not yet reported
  std::atomic<size_t> next{0};
  auto work = [&]() {
    Busy mine;
    for (size_t i = next++; i < n; i = next++) {
      JobOutcome o = RunJob(job, i, &mine);
      std::lock_guard<std::mutex> lock(mu);
      outcomes[i] = std::move(o);
      finished.push_back(i);
      cv.notify_one();
    }
    std::lock_guard<std::mutex> lock(mu);
    busy_.jobs += mine.jobs;
    busy_.busy_s += mine.busy_s;
  };
  const size_t workers = std::min(static_cast<size_t>(threads_), n);
  std::vector<std::thread> pool;
  for (size_t w = 0; w < workers; ++w) pool.emplace_back(work);
  // The calling thread reports completions and polls the stop; it computes nothing, so a stop
  // is seen within milliseconds even while every job is long.
  size_t reported = 0;
  std::unique_lock<std::mutex> lock(mu);
  while (reported < n) {
    cv.wait_for(lock, std::chrono::milliseconds(5), [&] { return !finished.empty(); });
    while (!finished.empty()) {
      const size_t i = finished.front();
      finished.pop_front();
      ++reported;
      if (on_done && outcomes[i].ok) {
        lock.unlock();
        on_done(i, outcomes[i].bytes);
        lock.lock();
      }
    }
    lock.unlock();
    PollStop();
    lock.lock();
  }
  lock.unlock();
  for (auto& t : pool) t.join();
  return OutputsOrThrow(std::move(outcomes));
}

}  // namespace felis::sim

// SPDX-License-Identifier: MIT
// Where the independent jobs of a batch run: training episodes, improvement drops, evaluation
// cases, the sequences of a bound search. Every parallel driver in felis (Trainer, the rollout
// improver, FlyCases, the planner) hands its batch to a WorkPool and gets the jobs' outputs back
// in index order, so what it computes next does not depend on where, or in which order, the
// jobs ran: the same seed gives the same bits on 1 thread, 8 threads or 64 MPI ranks.
//
// Integration: a job is a function of its index that returns its output as bytes (Packer
// below). ThreadPool runs jobs on threads of this process; the `felis` tool's MPI pool runs them
// across processes (each with its threads) and hands every process every output, so all of them
// take the same next step (the program runs the same code on every rank).
//
// Stop: a pool may be given a stop check; while it waits for a batch it calls it every few
// milliseconds and, when it answers true, calls the stop handler instead of returning. The
// handler must not return (it saves what is complete and ends the process): the batch's jobs may
// still be running, reading what the caller owns. Between batches the caller checks for itself.
//
// Errors: a job that throws makes Map throw the first such error (by index) once the batch is
// done; Unpacker throws std::runtime_error on bytes that do not hold what is read.
#pragma once

#include <cstdint>
#include <cstring>
#include <functional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace felis::sim {

class WorkPool {
 public:
  using Job = std::function<std::string(size_t index)>;
  // Called on the calling thread, in completion order, as each output arrives.
  using OnDone = std::function<void(size_t index, const std::string& output)>;

  virtual ~WorkPool() = default;
  // Runs job(i) for every i in [0, n); returns the outputs in index order.
  virtual std::vector<std::string> Map(size_t n, const Job& job, const OnDone& on_done = {}) = 0;
  // Jobs that can run at once (threads over all processes): a useful batch size.
  virtual int Workers() const = 0;

  // The check polled while waiting, and what runs when it answers true (it must not return).
  void SetStop(std::function<bool()> requested, std::function<void()> handler) {
    stop_requested_ = std::move(requested);
    stop_handler_ = std::move(handler);
  }

  // What this process's threads did so far.
  struct Busy {
    long jobs = 0;
    double busy_s = 0;  // summed over threads: time inside jobs
  };
  Busy busy() const { return busy_; }

 protected:
  void PollStop() const {
    if (stop_requested_ && stop_requested_() && stop_handler_) stop_handler_();
  }
  Busy busy_;

 private:
  std::function<bool()> stop_requested_;
  std::function<void()> stop_handler_;
};

// Jobs on `threads` threads of this process (the calling thread waits and polls the stop).
class ThreadPool final : public WorkPool {
 public:
  explicit ThreadPool(int threads) : threads_(threads < 1 ? 1 : threads) {}
  std::vector<std::string> Map(size_t n, const Job& job, const OnDone& on_done = {}) override;
  int Workers() const override { return threads_; }

 private:
  int threads_;
};

// Bytes of a job's output: little-endian host layout (every process runs the same binary on the
// same architecture), values copied bit for bit.
class Packer {
 public:
  template <class T>
  void Put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    const size_t at = bytes_.size();
    bytes_.resize(at + sizeof(T));
    std::memcpy(bytes_.data() + at, &v, sizeof(T));
  }
  void PutString(const std::string& s) {
    Put<uint64_t>(s.size());
    bytes_.append(s);
  }
  template <class T>
  void PutVector(const std::vector<T>& v) {
    Put<uint64_t>(v.size());
    for (const T& x : v) Put(x);
  }
  std::string Take() { return std::move(bytes_); }

 private:
  std::string bytes_;
};

class Unpacker {
 public:
  explicit Unpacker(const std::string& bytes) : bytes_(bytes) {}
  template <class T>
  T Get() {
    static_assert(std::is_trivially_copyable_v<T>);
    Need(sizeof(T));
    T v;
    std::memcpy(&v, bytes_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return v;
  }
  std::string GetString() {
    const size_t n = Count(1);
    std::string s = bytes_.substr(at_, n);
    at_ += n;
    return s;
  }
  template <class T>
  std::vector<T> GetVector() {
    std::vector<T> v(Count(sizeof(T)));
    for (T& x : v) x = Get<T>();
    return v;
  }
  // A count of items of `item_bytes` each, checked against what is left.
  size_t Count(size_t item_bytes) {
    const auto n = Get<uint64_t>();
    if (item_bytes > 0 && n > (bytes_.size() - at_) / item_bytes) Fail();
    return static_cast<size_t>(n);
  }
  // Every byte read: an output with bytes left over is not what the reader expects.
  void Done() const {
    if (at_ != bytes_.size()) Fail();
  }

 private:
  void Need(size_t n) const {
    if (bytes_.size() - at_ < n) Fail();
  }
  [[noreturn]] static void Fail() {
    throw std::runtime_error("work pool: a job's output does not hold what was expected");
  }
  const std::string& bytes_;
  size_t at_ = 0;
};

// How one job ended, as a pool carries it: its output, or the error it threw.
struct JobOutcome {
  bool ok = false;
  std::string bytes;  // the output, or the error's message
};
// Runs job(index), timing it into *busy; an exception becomes a failed outcome.
JobOutcome RunJob(const WorkPool::Job& job, size_t index, WorkPool::Busy* busy);
// The outputs of a finished batch; throws the lowest-index job's error as std::runtime_error.
std::vector<std::string> OutputsOrThrow(std::vector<JobOutcome> outcomes);

// Typed Map: job returns T; pack/unpack convert it. Outputs in index order.
template <class T, class JobFn, class PackFn, class UnpackFn>
std::vector<T> MapTyped(WorkPool& pool, size_t n, JobFn job, PackFn pack, UnpackFn unpack,
                        const WorkPool::OnDone& on_done = {}) {
  const std::vector<std::string> out = pool.Map(
      n,
      [&](size_t i) {
        Packer p;
        pack(job(i), &p);
        return p.Take();
      },
      on_done);
  std::vector<T> result;
  result.reserve(n);
  for (const std::string& bytes : out) {
    Unpacker u(bytes);
    result.push_back(unpack(&u));
    u.Done();
  }
  return result;
}

}  // namespace felis::sim

// SPDX-License-Identifier: MIT
#include "eval_bound.hpp"

#include <sys/stat.h>

#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "checkpoint.hpp"
#include "felis/sim/evaluation.hpp"
#include "felis/sim/file_read.hpp"
#include "progress.hpp"
#include "ranks.hpp"
#include "run_control.hpp"

namespace felis::tools {
namespace {

// FNV-1a, 64 bits: a fingerprint, not a defence against forgery.
uint64_t Fnv1a(const std::string& bytes) {
  uint64_t h = 14695981039346656037ull;
  for (const char c : bytes) {
    h ^= static_cast<uint8_t>(c);
    h *= 1099511628211ull;
  }
  return h;
}

std::string Fingerprint(const BoundJob& job) {
  sim::Packer p;
  p.PutString(job.fingerprint_extra);
  p.Put(job.plan.beam);
  p.Put(job.plan.refine_sweeps);
  for (size_t i = 0; i < job.cases.size(); ++i) {
    p.Put(job.cases[i].psi_deg);
    p.Put(job.cases[i].theta_deg);
    p.Put(job.case_seeds[i]);
    for (const auto& s : job.seeds[i]) p.PutVector(s);
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(Fnv1a(p.Take())));
  return hex;
}

// The bounds a checkpoint holds, by case index; none when there is no file.
std::map<size_t, double> LoadBounds(const std::string& path, const std::string& fingerprint,
                                    size_t cases) {
  struct stat st {};
  if (path.empty() || ::stat(path.c_str(), &st) != 0) return {};
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(sim::ReadWholeFile(path, "bound checkpoint"));
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path + ": not a bound checkpoint (" + e.what() + ")");
  }
  if (!j.is_object() || j.value("fingerprint", "") != fingerprint ||
      j.value("cases", size_t{0}) != cases || !j["bounds"].is_object()) {
    throw std::runtime_error(path +
                             ": a bound checkpoint of other cases or settings; remove it or "
                             "choose another --checkpoint");
  }
  std::map<size_t, double> out;
  for (const auto& [key, value] : j["bounds"].items()) {
    const size_t i = std::stoul(key);
    if (i >= cases || !value.is_number()) throw std::runtime_error(path + ": bad case " + key);
    out[i] = value.get<double>();
  }
  return out;
}

void SaveBounds(const std::string& path, const std::string& fingerprint, size_t cases,
                const std::map<size_t, double>& bounds) {
  nlohmann::json b = nlohmann::json::object();
  for (const auto& [i, v] : bounds) b[std::to_string(i)] = v;
  const nlohmann::json j = {{"fingerprint", fingerprint}, {"cases", cases}, {"bounds", b}};
  WriteFileAtomic(path, j.dump(1) + "\n");
}

}  // namespace

std::vector<double> SearchBounds(const BoundJob& job, sim::WorkPool& pool) {
  const std::string fp = Fingerprint(job);
  const size_t n = job.cases.size();
  std::map<size_t, double> done = LoadBounds(job.checkpoint_path, fp, n);
  if (!done.empty()) {
    std::fprintf(stderr, "%s: %zu of %zu bounds done, searching the rest\n",
                 job.checkpoint_path.c_str(), done.size(), n);
  }
  std::vector<size_t> todo;
  for (size_t i = 0; i < n; ++i) {
    if (done.count(i) == 0) todo.push_back(i);
  }
  const bool saving = !job.checkpoint_path.empty();
  if (saving) SaveBounds(job.checkpoint_path, fp, n, done);  // the file exists from the start
  Progress progress("bound", static_cast<long>(n), static_cast<long>(done.size()));
  pool.SetStop(StopRequested, [&]() {
    if (saving) {
      SaveBounds(job.checkpoint_path, fp, n, done);
      std::fprintf(stderr,
                   "\ninterrupted: %zu of %zu bounds saved in %s; the same command "
                   "continues\n",
                   done.size(), n, job.checkpoint_path.c_str());
    }
    ExitInterrupted();
  });
  const std::vector<double> found = sim::MapTyped<double>(
      pool, todo.size(),
      [&](size_t k) {
        const size_t i = todo[k];
        sim::PlanConfig plan = job.plan;
        plan.seeds = job.seeds[i];
        sim::ThreadPool serial(1);  // parallel over cases, not within one
        const sim::PlanResult best = sim::PlanDrop(
            job.robots[i], {job.cases[i].psi_deg, job.cases[i].theta_deg, job.case_seeds[i]}, plan,
            serial);
        return sim::ScoredTiltDeg(best.landing);
      },
      [](double v, sim::Packer* p) { p->Put(v); },
      [](sim::Unpacker* u) { return u->Get<double>(); },
      [&](size_t k, const std::string& bytes) {
        sim::Unpacker u(bytes);
        done[todo[k]] = u.Get<double>();
        if (saving) SaveBounds(job.checkpoint_path, fp, n, done);
        progress.Update(static_cast<long>(done.size()));
      });
  pool.SetStop({}, {});
  progress.Finish();
  for (size_t k = 0; k < todo.size(); ++k) done[todo[k]] = found[k];
  std::vector<double> out;
  for (size_t i = 0; i < n; ++i) out.push_back(done.at(i));
  return out;
}

}  // namespace felis::tools

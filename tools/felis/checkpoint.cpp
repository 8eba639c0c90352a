// SPDX-License-Identifier: MIT
#include "checkpoint.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "felis/fw/qtable.hpp"
#include "ranks.hpp"

namespace felis::tools {

void EnsureDirectory(const std::string& dir) {
  if (dir.empty()) throw std::runtime_error("an empty directory name");
  if (!IsLeaderRank()) return;  // under mpirun, rank 0 writes every file
  // Each prefix ending before a '/', then the whole: mkdir -p.
  for (size_t at = dir.find('/', 1);; at = dir.find('/', at + 1)) {
    const std::string part = dir.substr(0, at);
    struct stat st {};
    if (::stat(part.c_str(), &st) == 0) {
      if (!S_ISDIR(st.st_mode)) throw std::runtime_error(part + ": exists and is not a directory");
    } else if (::mkdir(part.c_str(), 0755) != 0 && errno != EEXIST) {
      throw std::runtime_error(part + ": cannot create directory: " + std::strerror(errno));
    }
    if (at == std::string::npos) break;
  }
  if (::access(dir.c_str(), W_OK) != 0) {
    throw std::runtime_error(dir + ": not writable: " + std::strerror(errno));
  }
}

const char* const kRunFiles[7] = {"checkpoint.json", "q.f64",     "learning.csv", "policy.qtab",
                                  "improve.json",    "base.qtab", "improve.csv"};

void PrepareNewRunDirectory(const std::string& dir, bool force) {
  // Under mpirun the leader decides (and fails the run for all); a follower looking later would
  // see the leader's first checkpoint as a run already there.
  if (!IsLeaderRank()) return;
  std::string found;
  for (const char* name : kRunFiles) {
    const std::string path = dir + "/" + name;
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0) continue;
    if (force) {
      if (std::remove(path.c_str()) != 0) {
        throw std::runtime_error(path + ": cannot remove: " + std::strerror(errno));
      }
    } else {
      found += (found.empty() ? "" : ", ") + std::string(name);
    }
  }
  if (!found.empty()) {
    throw std::runtime_error(dir + " already holds a run (" + found + "): --resume " + dir +
                             " continues it, --force overwrites it, or choose another --out");
  }
}

void RefuseResumeConflicts(const std::string& dir, const std::vector<ResumeSetting>& settings,
                           const std::string& changeable) {
  std::string conflicts;
  for (const ResumeSetting& s : settings) {
    if (!s.given || !s.differs) continue;
    conflicts += (conflicts.empty() ? "" : "; ") + s.option +
                 (s.given_value.empty() ? "" : " " + s.given_value) + " (the run has " +
                 s.saved_value + ")";
  }
  if (!conflicts.empty()) {
    throw std::runtime_error("--resume " + dir + " continues the run its checkpoint holds; " +
                             conflicts + ". Leave these out or start a new run (--out); only " +
                             changeable + " may change on --resume");
  }
}

void WriteFileAtomic(const std::string& path, const std::string& bytes) {
  if (!IsLeaderRank()) return;  // every rank holds the same bytes; rank 0 writes them
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) throw std::runtime_error(tmp + ": cannot write: " + std::strerror(errno));
  // A failure leaves neither a partial file at `path` nor the temporary one behind.
  auto fail = [&tmp](const std::string& what, int err) {
    std::remove(tmp.c_str());
    throw std::runtime_error(what + ": " + std::strerror(err));
  };
  size_t off = 0;
  while (off < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + off, bytes.size() - off);
    if (n <= 0) {
      const int err = n < 0 ? errno : ENOSPC;  // a zero-byte write: the disk is full
      ::close(fd);
      fail(tmp + ": write failed", err);
    }
    off += static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0) {
    const int err = errno;
    ::close(fd);
    fail(tmp + ": flush failed", err);
  }
  if (::close(fd) != 0) fail(tmp + ": flush failed", errno);
  if (std::rename(tmp.c_str(), path.c_str()) != 0) fail(path + ": rename failed", errno);
}

std::string LearningCsv(const std::vector<felis::sim::EpisodeResult>& history) {
  std::ostringstream out;
  out << "episode,psi0_deg,theta0_deg,epsilon,reward,landed,on_feet,psi_deg,theta_deg,tilt_deg\n";
  char line[256];
  for (size_t i = 0; i < history.size(); ++i) {
    const auto& r = history[i];
    std::snprintf(line, sizeof line, "%zu,%.17g,%.17g,%.17g,%.17g,%d,%d,%.17g,%.17g,%.17g\n", i,
                  r.psi0_deg, r.theta0_deg, r.epsilon, r.reward, r.landing.landed ? 1 : 0,
                  r.landing.on_feet ? 1 : 0, r.landing.psi_deg, r.landing.theta_deg,
                  r.landing.tilt_deg);
    out << line;
  }
  return out.str();
}

namespace {

nlohmann::json ConfigJson(const CheckpointMeta& meta) {
  const felis::sim::SarsaConfig& c = meta.cfg;
  return {{"mode", meta.mode},
          {"sensor_noise", meta.sensor_noise},
          {"prior_action", c.prior_action},
          {"reward", felis::sim::RewardName(c.reward)},
          {"alpha", c.alpha},
          {"gamma", c.gamma},
          {"lambda", c.lambda},
          {"expected", c.expected},
          {"mirror", c.mirror},
          {"q_init", c.q_init},
          {"epsilon_start", c.epsilon_start},
          {"epsilon_end", c.epsilon_end},
          {"episodes", c.episodes},
          {"batch", c.batch},
          {"seed", c.seed}};
}

}  // namespace

void SaveCheckpoint(const std::string& dir, const CheckpointMeta& meta,
                    const felis::sim::QFunction& q,
                    const std::vector<felis::sim::EpisodeResult>& history) {
  std::string table(q.q.size() * sizeof(double), '\0');
  std::memcpy(table.data(), q.q.data(), table.size());  // host is little-endian (x86-64, arm64)
  const uint32_t crc =
      felis::fw::Crc32(reinterpret_cast<const uint8_t*>(table.data()), table.size());
  WriteFileAtomic(dir + "/learning.csv", LearningCsv(history));
  WriteFileAtomic(dir + "/q.f64", table);
  nlohmann::json j = ConfigJson(meta);
  j["episodes_done"] = meta.episodes_done;
  j["num_states"] = q.num_states;
  j["num_actions"] = q.num_actions;
  j["q_crc32"] = crc;
  j["format"] = "felis-checkpoint-1";
  WriteFileAtomic(dir + "/checkpoint.json", j.dump(2) + "\n");  // last: it commits the others
}

namespace {

nlohmann::json ReadCheckpointJson(const std::string& dir) {
  const std::string meta_path = dir + "/checkpoint.json";
  std::ifstream in(meta_path);
  if (!in) throw std::runtime_error(meta_path + ": no checkpoint to resume from");
  nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.is_object() || j.value("format", "") != "felis-checkpoint-1") {
    throw std::runtime_error(meta_path + ": not a felis checkpoint (corrupt?)");
  }
  return j;
}

}  // namespace

std::string LoadCheckpointMode(const std::string& dir) {
  const nlohmann::json j = ReadCheckpointJson(dir);
  if (!j.contains("mode") || !j["mode"].is_string()) {
    throw std::runtime_error(dir + "/checkpoint.json: cannot resume: no mode");
  }
  return j["mode"].get<std::string>();
}

CheckpointMeta LoadCheckpoint(const std::string& dir, felis::sim::QFunction* q,
                              std::vector<felis::sim::EpisodeResult>* history) {
  const nlohmann::json j = ReadCheckpointJson(dir);
  CheckpointMeta m;
  try {
    m.mode = j.at("mode").get<std::string>();
    // Absent from checkpoints before --reward; RewardFromName throws on an unknown name.
    m.cfg.reward = felis::sim::RewardFromName(j.value("reward", std::string("landing")));
    m.cfg.alpha = j.at("alpha").get<double>();
    m.cfg.gamma = j.at("gamma").get<double>();
    m.cfg.lambda = j.at("lambda").get<double>();
    m.cfg.expected = j.at("expected").get<bool>();
    m.cfg.mirror = j.value("mirror", false);  // absent from checkpoints before --mirror
    m.cfg.epsilon_start = j.at("epsilon_start").get<double>();
    m.cfg.epsilon_end = j.at("epsilon_end").get<double>();
    m.cfg.episodes = j.at("episodes").get<int>();
    m.cfg.batch = j.at("batch").get<int>();
    m.cfg.seed = j.at("seed").get<uint64_t>();
    m.cfg.q_init = j.at("q_init").get<double>();
    m.cfg.prior_action = j.at("prior_action").get<int>();
    m.sensor_noise = j.at("sensor_noise").get<bool>();
    m.episodes_done = j.at("episodes_done").get<int>();
    if (j.at("num_states").get<uint32_t>() != q->num_states ||
        j.at("num_actions").get<uint32_t>() != q->num_actions) {
      throw std::runtime_error("table shape differs from this mode's");
    }
    const std::string qpath = dir + "/q.f64";
    std::ifstream qin(qpath, std::ios::binary);
    std::string table((std::istreambuf_iterator<char>(qin)), std::istreambuf_iterator<char>());
    if (table.size() != q->q.size() * sizeof(double))
      throw std::runtime_error("q.f64 has the wrong size");
    if (felis::fw::Crc32(reinterpret_cast<const uint8_t*>(table.data()), table.size()) !=
        j.at("q_crc32").get<uint32_t>()) {
      throw std::runtime_error("q.f64 CRC mismatch");
    }
    std::memcpy(q->q.data(), table.data(), table.size());
    // The learning curve up to the checkpoint.
    std::ifstream csv(dir + "/learning.csv");
    std::string line;
    std::getline(csv, line);
    history->clear();
    while (std::getline(csv, line) && static_cast<int>(history->size()) < m.episodes_done) {
      felis::sim::EpisodeResult r{};
      size_t idx = 0;
      int landed = 0, on_feet = 0;
      if (std::sscanf(line.c_str(), "%zu,%lf,%lf,%lf,%lf,%d,%d,%lf,%lf,%lf", &idx, &r.psi0_deg,
                      &r.theta0_deg, &r.epsilon, &r.reward, &landed, &on_feet, &r.landing.psi_deg,
                      &r.landing.theta_deg, &r.landing.tilt_deg) != 10 ||
          idx != history->size()) {
        throw std::runtime_error("learning.csv line " + std::to_string(history->size() + 2) +
                                 " is malformed");
      }
      r.landing.landed = landed != 0;
      r.landing.on_feet = on_feet != 0;
      history->push_back(r);
    }
    if (static_cast<int>(history->size()) != m.episodes_done) {
      throw std::runtime_error("learning.csv is shorter than the checkpoint");
    }
  } catch (const std::exception& e) {
    throw std::runtime_error(dir + ": cannot resume: " + e.what());
  }
  return m;
}

}  // namespace felis::tools

// SPDX-License-Identifier: MIT
#include "improve_checkpoint.hpp"

#include <cstdio>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "checkpoint.hpp"

namespace felis::tools {
namespace {

using nlohmann::json;
using sim::RolloutDrop;

constexpr const char* kFormat = "felis-improve-1";

json LandingJson(const RolloutDrop& d) {
  const auto& l = d.landing;
  return json::array(
      {d.psi0_deg, d.theta0_deg, l.landed, l.on_feet, l.psi_deg, l.theta_deg, l.tilt_deg});
}

RolloutDrop DropFromJson(const json& j) {
  RolloutDrop d;
  if (!j.is_array() || j.size() != 7) throw std::runtime_error("malformed drop record");
  d.psi0_deg = j[0].get<double>();
  d.theta0_deg = j[1].get<double>();
  d.landing.landed = j[2].get<bool>();
  d.landing.on_feet = j[3].get<bool>();
  d.landing.psi_deg = j[4].get<double>();
  d.landing.theta_deg = j[5].get<double>();
  d.landing.tilt_deg = j[6].get<double>();
  return d;
}

// A table's identity: the CRC-32 it ends with (the CRC of a whole table, CRC included, is the
// same constant for every table).
uint32_t TableCrc(const std::vector<uint8_t>& table) {
  if (table.size() < 4) return 0;
  const uint8_t* p = &table[table.size() - 4];
  return p[0] | (p[1] << 8) | (p[2] << 16) | (static_cast<uint32_t>(p[3]) << 24);
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot read");
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

json ReadMeta(const std::string& dir) {
  const std::string path = dir + "/improve.json";
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": no improve checkpoint to resume from");
  json j = json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.is_object() || j.value("format", "") != kFormat) {
    throw std::runtime_error(path + ": not a felis improve checkpoint (corrupt?)");
  }
  return j;
}

}  // namespace

void SaveImproveCheckpoint(const std::string& dir, const ImproveCheckpoint& meta,
                           const sim::RolloutImprover& improver) {
  const std::vector<uint8_t>& table = improver.table();
  WriteFileAtomic(dir + "/base.qtab", std::string(table.begin(), table.end()));
  WriteFileAtomic(dir + "/improve.csv", ImproveCsv(improver));
  const sim::RolloutConfig& c = meta.cfg;
  json j = {{"format", kFormat},
            {"seed", c.seed},
            {"drops", c.drops},
            {"iterations", c.iterations},
            {"min_samples", c.min_samples},
            {"margin_deg", c.margin_deg},
            {"mirror", c.mirror},
            {"sensor_noise", meta.sensor_noise},
            {"source", meta.source},
            {"iteration", improver.iteration()},
            {"base_crc32", TableCrc(table)}};
  json stats = json::array(), history = json::array(), drops = json::array();
  for (const auto& s : improver.stats()) stats.push_back({s.states_sampled, s.states_changed});
  for (const auto& d : improver.history()) history.push_back(LandingJson(d));
  for (const auto& d : improver.drops()) {
    json samples = json::array();
    for (const auto& s : d.samples) samples.push_back({s.state, s.action, s.cost_deg});
    drops.push_back({{"drop", LandingJson(d)}, {"samples", samples}});
  }
  j["stats"] = stats;
  j["history"] = history;
  j["current"] = drops;
  WriteFileAtomic(dir + "/improve.json", j.dump() + "\n");  // last: it commits the others
}

ImproveCheckpoint LoadImproveMeta(const std::string& dir) {
  const json j = ReadMeta(dir);
  ImproveCheckpoint m;
  try {
    m.cfg.seed = j.at("seed").get<uint64_t>();
    m.cfg.drops = j.at("drops").get<int>();
    m.cfg.iterations = j.at("iterations").get<int>();
    m.cfg.min_samples = j.at("min_samples").get<int>();
    m.cfg.margin_deg = j.at("margin_deg").get<double>();
    m.cfg.mirror = j.at("mirror").get<bool>();
    m.sensor_noise = j.at("sensor_noise").get<bool>();
    m.source = j.at("source").get<std::string>();
  } catch (const std::exception& e) {
    throw std::runtime_error(dir + "/improve.json: cannot resume: " + e.what());
  }
  return m;
}

void LoadImproveProgress(const std::string& dir, sim::RolloutImprover* improver) {
  const json j = ReadMeta(dir);
  try {
    const std::string bytes = ReadFile(dir + "/base.qtab");
    std::vector<uint8_t> table(bytes.begin(), bytes.end());
    if (TableCrc(table) != j.at("base_crc32").get<uint32_t>()) {
      throw std::runtime_error("base.qtab does not match the checkpoint (CRC)");
    }
    std::vector<sim::ImproveStats> stats;
    for (const auto& s : j.at("stats")) stats.push_back({s.at(0).get<int>(), s.at(1).get<int>()});
    std::vector<RolloutDrop> history, current;
    for (const auto& d : j.at("history")) history.push_back(DropFromJson(d));
    const int iteration = j.at("iteration").get<int>();
    const int drops = j.at("drops").get<int>();
    if (iteration < 0 || static_cast<int>(stats.size()) != iteration ||
        static_cast<long>(history.size()) != static_cast<long>(iteration) * drops) {
      throw std::runtime_error("iteration, stats and history disagree");
    }
    for (const auto& d : j.at("current")) {
      RolloutDrop r = DropFromJson(d.at("drop"));
      for (const auto& s : d.at("samples")) {
        r.samples.push_back(
            {s.at(0).get<uint32_t>(), s.at(1).get<uint16_t>(), s.at(2).get<std::vector<double>>()});
      }
      current.push_back(std::move(r));
    }
    if (static_cast<int>(current.size()) >= drops) throw std::runtime_error("too many drops");
    improver->Restore(iteration, std::move(table), std::move(current), std::move(history),
                      std::move(stats));
  } catch (const std::exception& e) {
    throw std::runtime_error(dir + ": cannot resume: " + e.what());
  }
}

std::string ImproveCsv(const sim::RolloutImprover& improver) {
  std::ostringstream out;
  out << "iteration,drop,psi0_deg,theta0_deg,landed,on_feet,psi_deg,theta_deg,tilt_deg\n";
  char line[256];
  auto row = [&](int iteration, int drop, const RolloutDrop& d) {
    const auto& l = d.landing;
    std::snprintf(line, sizeof line, "%d,%d,%.17g,%.17g,%d,%d,%.17g,%.17g,%.17g\n", iteration, drop,
                  d.psi0_deg, d.theta0_deg, l.landed ? 1 : 0, l.on_feet ? 1 : 0, l.psi_deg,
                  l.theta_deg, l.tilt_deg);
    out << line;
  };
  const int per = improver.config().drops;
  const auto& h = improver.history();
  for (size_t i = 0; i < h.size(); ++i) {
    row(static_cast<int>(i) / per, static_cast<int>(i) % per, h[i]);
  }
  for (size_t i = 0; i < improver.drops().size(); ++i) {
    row(improver.iteration(), static_cast<int>(i), improver.drops()[i]);
  }
  return out.str();
}

}  // namespace felis::tools

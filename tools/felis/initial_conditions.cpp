// SPDX-License-Identifier: MIT
#include "initial_conditions.hpp"

#include <cmath>
#include <random>
#include <sstream>
#include <stdexcept>

#include "felis/sim/evaluation.hpp"
#include "felis/sim/file_read.hpp"
#include "felis/sim/sarsa.hpp"
#include "felis/sim/variation.hpp"
#include "parse_int.hpp"

namespace felis::tools {

std::vector<sim::PostureDeg> InitialConditions(const std::string& spec, uint64_t seed) {
  std::vector<sim::PostureDeg> out;
  std::mt19937_64 rng(seed ^ 0x1417ull);
  auto count = [&](const std::string& prefix) {
    long v = -1;
    if (!ParseWholeLong(spec.substr(prefix.size()), &v) || v < 1 || v > 100000) {
      throw std::invalid_argument("--initial " + spec + ": N must be 1..100000");
    }
    return v;
  };
  if (spec == "grid") {
    out = sim::TableTwoGrid();
  } else if (spec.rfind("random:", 0) == 0) {
    const long n = count("random:");
    for (long i = 0; i < n; ++i)
      out.push_back(
          sim::RandomOrientation(sim::EpisodeSeed(seed ^ 0xe7a1ull, static_cast<int>(i))));
  } else if (spec.rfind("sphere:", 0) == 0) {
    std::normal_distribution<double> n01(0.0, 1.0);
    for (long i = count("sphere:"); i > 0; --i) {
      double x = n01(rng), y = n01(rng), z = n01(rng);
      const double norm = std::sqrt(x * x + y * y + z * z);
      x /= norm, y /= norm, z /= norm;
      // d: the body's z axis in world, uniform on the sphere. With R = Ry(-theta) Rx(psi),
      // d = (-cos(psi) sin(theta), -sin(psi), cos(psi) cos(theta)); take cos(theta) >= 0.
      const double cos_psi = (z >= 0 ? 1.0 : -1.0) * std::sqrt(x * x + z * z);
      const double psi = std::atan2(-y, cos_psi);
      const double theta = cos_psi != 0 ? std::atan2(-x / cos_psi, z / cos_psi) : 0.0;
      out.push_back({psi * 180.0 / M_PI, theta * 180.0 / M_PI});
    }
  } else if (spec.rfind("rollgrid:", 0) == 0) {
    const long step = count("rollgrid:");
    if (step > 90 || 180 % step != 0) {
      throw std::invalid_argument("--initial " + spec + ": STEP must divide 180 (e.g. 15)");
    }
    // Left-right symmetry: a roll of -psi is the mirror image of +psi, so 0..180 covers all.
    for (long psi = 0; psi <= 180; psi += step) {
      for (long theta = -90; theta <= 90; theta += step) {
        out.push_back({static_cast<double>(psi), static_cast<double>(theta)});
      }
    }
  } else {
    std::string text;
    try {
      text = sim::ReadWholeFile(spec, "initial conditions");
    } catch (const std::runtime_error& e) {
      throw std::invalid_argument(std::string("--initial: not grid, random:N, sphere:N, "
                                              "rollgrid:STEP or a readable file: ") +
                                  e.what());
    }
    std::istringstream in(text);
    std::string line;
    for (int n = 1; std::getline(in, line); ++n) {
      const auto hash = line.find('#');
      if (hash != std::string::npos) line.resize(hash);
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
      double psi = 0, theta = 0;
      char comma = 0, extra = 0;
      std::istringstream ss(line);
      // !(|x| <= limit) also refuses NaN, which compares false with everything.
      if (!(ss >> psi >> comma >> theta) || comma != ',' || (ss >> extra) ||
          !(std::fabs(psi) <= 180) || !(std::fabs(theta) <= 90)) {
        throw std::invalid_argument(
            spec + ":" + std::to_string(n) +
            ": expected psi_deg,theta_deg with |psi| <= 180, |theta| <= 90");
      }
      out.push_back({psi, theta});
    }
    if (out.empty()) throw std::invalid_argument(spec + ": no initial conditions");
  }
  return out;
}

}  // namespace felis::tools

// SPDX-License-Identifier: MIT
#include "trace.hpp"

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

namespace felis::test {
namespace {

constexpr double kPi = 3.14159265358979323846;

std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string cell;
  while (std::getline(ss, cell, ',')) out.push_back(cell);
  return out;
}

}  // namespace

std::vector<TraceRow> ReadTrace(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error("cannot open trace " + path);
  std::string line;
  std::getline(f, line);
  std::map<std::string, size_t> col;
  const auto header = Split(line);
  for (size_t i = 0; i < header.size(); ++i) col[header[i]] = i;
  auto need = [&](const std::string& name) {
    const auto it = col.find(name);
    if (it == col.end()) throw std::runtime_error(path + ": no column " + name);
    return it->second;
  };
  const size_t c_t = need("t_s"), c_phase = need("phase"), c_psi = need("psi_deg"),
               c_theta = need("theta_deg");
  const char* q_names[4] = {"q_front_w", "q_front_x", "q_front_y", "q_front_z"};
  const char* g_names[3] = {"gyro_x_raw", "gyro_y_raw", "gyro_z_raw"};
  const char* a_names[3] = {"accel_x_raw", "accel_y_raw", "accel_z_raw"};
  size_t c_q[4], c_g[3], c_a[3];
  for (int i = 0; i < 4; ++i) c_q[i] = need(q_names[i]);
  for (int i = 0; i < 3; ++i) c_g[i] = need(g_names[i]);
  for (int i = 0; i < 3; ++i) c_a[i] = need(a_names[i]);
  const size_t c_fb[2] = {need("fb1_rad"), need("fb2_rad")};
  const size_t c_fbv[2] = {need("fb1_rad_s"), need("fb2_rad_s")};
  std::vector<TraceRow> rows;
  while (std::getline(f, line)) {
    if (line.empty()) continue;
    const auto c = Split(line);
    if (c.size() != header.size()) throw std::runtime_error(path + ": short row");
    TraceRow r;
    r.t_s = std::stod(c[c_t]);
    r.phase = c[c_phase];
    for (int i = 0; i < 4; ++i) r.q_front[i] = std::stod(c[c_q[i]]);
    for (int i = 0; i < 3; ++i) r.gyro_raw[i] = std::stoi(c[c_g[i]]);
    for (int i = 0; i < 3; ++i) r.accel_raw[i] = std::stoi(c[c_a[i]]);
    for (int i = 0; i < 2; ++i) r.fb_rad[i] = std::stod(c[c_fb[i]]);
    for (int i = 0; i < 2; ++i) r.fb_rad_s[i] = std::stod(c[c_fbv[i]]);
    r.psi_deg = std::stod(c[c_psi]);
    r.theta_deg = std::stod(c[c_theta]);
    rows.push_back(r);
  }
  return rows;
}

fw::TickInputs ToInputs(const TraceRow& row) {
  fw::TickInputs in;
  const auto us = static_cast<uint32_t>(std::llround(row.t_s * 1e6));
  in.now_us = us;
  in.imu_fresh = true;
  in.imu.timestamp_us = us;
  for (int i = 0; i < 3; ++i) {
    in.imu.gyro_raw[i] = static_cast<int16_t>(row.gyro_raw[i]);
    in.imu.accel_raw[i] = static_cast<int16_t>(row.accel_raw[i]);
  }
  for (int i = 0; i < 2; ++i) {
    in.servo_fresh[i] = true;
    const int64_t ba = std::llround(row.fb_rad[i] / (2 * kPi) * 4294967296.0);
    in.servo[i].angle = fw::BinaryAngle::FromRaw(static_cast<uint32_t>(ba & 0xFFFFFFFF));
    in.servo[i].velocity_rad_s =
        fw::Q16::FromRaw(static_cast<int32_t>(std::llround(row.fb_rad_s[i] * 65536.0)));
    in.servo[i].timestamp_us = us;
  }
  return in;
}

int FirstRow(const std::vector<TraceRow>& rows, const std::string& phase) {
  for (size_t i = 0; i < rows.size(); ++i) {
    if (rows[i].phase == phase) return static_cast<int>(i);
  }
  return -1;
}

std::string DataPath(const std::string& name) {
  return std::string(FELIS_TEST_DATA_DIR) + "/" + name;
}

}  // namespace felis::test

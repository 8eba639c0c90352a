// SPDX-License-Identifier: MIT
// Test-only reader for the plant's trace CSV (`felis drop --trace`, columns in sim_host/include/felis/sim/trace.hpp)
// and its conversion into controller inputs.
#ifndef FELIS_TESTS_FIRMWARE_TRACE_HPP_
#define FELIS_TESTS_FIRMWARE_TRACE_HPP_

#include <array>
#include <string>
#include <vector>

#include "felis/fw/io.hpp"

namespace felis::test {

struct TraceRow {
  double t_s = 0;
  std::string phase;                // held | falling | landed
  std::array<double, 4> q_front{};  // w, x, y, z (body -> world)
  std::array<double, 2> fb_rad{};
  std::array<double, 2> fb_rad_s{};
  std::array<int, 3> gyro_raw{};
  std::array<int, 3> accel_raw{};
  double psi_deg = 0;
  double theta_deg = 0;
};

// Reads the file; throws std::runtime_error naming the file and the missing column.
std::vector<TraceRow> ReadTrace(const std::string& path);

// The tick's inputs as a backend would deliver them: a fresh IMU sample every row and fresh
// servo feedback every row, stamped with the row time.
fw::TickInputs ToInputs(const TraceRow& row);

// First row index with the given phase, or -1.
int FirstRow(const std::vector<TraceRow>& rows, const std::string& phase);

std::string DataPath(const std::string& name);  // FELIS_TEST_DATA_DIR/name

}  // namespace felis::test

#endif  // FELIS_TESTS_FIRMWARE_TRACE_HPP_

// SPDX-License-Identifier: MIT
// The plant trace: one CSV row per IMU sample (columns documented in tests/data/README.md and
// written by TraceHeader()). Rows are written with full double precision so that traces can be
// compared bit for bit.
#pragma once

#include <ostream>
#include <string>

#include "felis/sim/plant.hpp"

namespace felis::sim {

std::string TraceHeader();
void WriteTraceRow(const Plant& plant, std::ostream& out);

}  // namespace felis::sim

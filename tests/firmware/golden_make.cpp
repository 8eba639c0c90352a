// SPDX-License-Identifier: MIT
#include "golden_make.hpp"

#include <stdexcept>

#include "felis/fw/controller.hpp"
#include "golden_format.hpp"

namespace felis::test {

std::vector<uint8_t> MakeGolden(const std::vector<TraceRow>& rows,
                                const std::vector<uint8_t>& table) {
  const uint32_t n = static_cast<uint32_t>(rows.size());
  std::vector<uint8_t> file(golden::FileBytes(table.size(), n));
  const size_t rec_off = (golden::kHeaderBytes + table.size() + 3) & ~size_t{3};
  fw::Controller c(fw::DefaultControllerConfig());
  if (c.Start(table.data(), table.size()) != fw::QTableError::kOk) {
    throw std::runtime_error("golden: the table is refused");
  }
  for (uint32_t i = 0; i < n; ++i) {
    uint8_t* rec = file.data() + rec_off + size_t{i} * (golden::kInputBytes + golden::kOutputBytes);
    const fw::TickInputs in = ToInputs(rows[i]);
    golden::EncodeInputs(in, rec);
    // Through the encoding, so the replay sees exactly what the file holds.
    golden::EncodeOutputs(c.Step(golden::DecodeInputs(rec)), rec + golden::kInputBytes);
  }
  golden::SealFile(table.data(), table.size(), n, file.data());
  return file;
}

}  // namespace felis::test

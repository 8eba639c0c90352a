// SPDX-License-Identifier: MIT
// felis_golden_gen TRACE.csv OUT.bin [TABLE]: run the controller through a recorded fall with
// a table (default: the synthetic golden table) and write the golden-vector file
// (golden_format.hpp, tests/data/README.md).
#include <cstdio>
#include <fstream>
#include <iostream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include "felis/fw/qtable.hpp"
#include "golden_make.hpp"
#include "synthetic_table.hpp"
#include "trace.hpp"

int main(int argc, char** argv) {
  if (argc != 3 && argc != 4) {
    std::cerr << "usage: felis_golden_gen TRACE.csv OUT.bin [TABLE]\n";
    return 2;
  }
  try {
    const auto rows = felis::test::ReadTrace(argv[1]);
    std::vector<uint8_t> table;
    if (argc == 4) {
      std::ifstream in(argv[3], std::ios::binary);
      table.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
      felis::fw::QTable parsed;
      if (!in.good() && !in.eof()) throw std::runtime_error(std::string("cannot read ") + argv[3]);
      if (felis::fw::ParseQTable(table.data(), table.size(), &parsed) !=
          felis::fw::QTableError::kOk) {
        throw std::runtime_error(std::string(argv[3]) + ": not a valid policy table");
      }
    } else {
      table = felis::test::SyntheticPaperTable(felis::test::kGoldenSeed, felis::fw::kValueInt8);
    }
    const auto file = felis::test::MakeGolden(rows, table);
    std::ofstream out(argv[2], std::ios::binary);
    out.write(reinterpret_cast<const char*>(file.data()),
              static_cast<std::streamsize>(file.size()));
    if (!out) {
      std::cerr << "felis_golden_gen: cannot write " << argv[2] << "\n";
      return 1;
    }
    std::printf("%s: %zu records, %zu bytes\n", argv[2], rows.size(), file.size());
  } catch (const std::exception& e) {
    std::cerr << "felis_golden_gen: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

// SPDX-License-Identifier: MIT
// Checks every command-line value gets from its type, wherever its option is declared, so no
// option can forget one: CLI11 reads "nan" and "inf" as numbers (and NaN passes every
// CLI::Range), "-1" as a uint64_t 2^64 - 1, "010" as octal 8, and takes "" for a path.
#pragma once

#include <CLI/CLI.hpp>

namespace felis::tools {

// Adds to every option of `app` and of its subcommands, before their own checks:
//   floating point: a finite decimal number ("nan", "inf", "1e999", "1x", "" refused);
//   signed integer: decimal digits with an optional '-', that fit 64 bits (read as decimal);
//   unsigned integer: decimal digits, no sign, that fit 64 bits;
//   text: not empty (an empty path or name is a slip, never a choice).
// Call it once, after every option is declared.
void AddValueChecks(CLI::App& app);

}  // namespace felis::tools

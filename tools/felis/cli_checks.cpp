// SPDX-License-Identifier: MIT
#include "cli_checks.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <string>

namespace felis::tools {
namespace {

bool AllDigits(const std::string& s, size_t from) {
  if (from >= s.size()) return false;
  for (size_t i = from; i < s.size(); ++i) {
    if (s[i] < '0' || s[i] > '9') return false;
  }
  return true;
}

// Each returns "" when the value is good; it may rewrite it to the form CLI11 reads as meant.
std::string CheckFloat(std::string& value) {
  if (value.empty()) return "an empty value is not a number";
  errno = 0;
  char* end = nullptr;
  const double x = std::strtod(value.c_str(), &end);
  if (end != value.c_str() + value.size()) return "'" + value + "' is not a number";
  if (!std::isfinite(x)) return "'" + value + "' is not a finite number";
  // ERANGE also flags underflow (1e-400 reads as 0 or a denormal): too small to be meant.
  if (errno == ERANGE) return "'" + value + "' is beyond the range of a double";
  return "";
}

std::string CheckSigned(std::string& value) {
  if (!AllDigits(value, value.rfind('-', 0) == 0 ? 1 : 0))
    return "'" + value + "' is not a whole decimal number";
  errno = 0;
  const long long v = std::strtoll(value.c_str(), nullptr, 10);
  if (errno == ERANGE) return "'" + value + "' is too large";
  value = std::to_string(v);  // "010" is 10 here; CLI11 alone would read octal 8
  return "";
}

std::string CheckUnsigned(std::string& value) {
  if (value.rfind('-', 0) == 0) return "'" + value + "' is negative: it must be 0 or more";
  if (!AllDigits(value, 0)) return "'" + value + "' is not a whole decimal number";
  errno = 0;
  const unsigned long long v = std::strtoull(value.c_str(), nullptr, 10);
  if (errno == ERANGE) return "'" + value + "' is too large (at most 18446744073709551615)";
  value = std::to_string(v);
  return "";
}

std::string CheckText(std::string& value) {
  return value.empty() ? "must not be empty" : "";
}

// The base type CLI11 names an option's value by ("FLOAT:FLOAT in [0 - 1]" -> "FLOAT").
std::string BaseTypeName(const CLI::Option& opt) {
  const std::string full = opt.get_type_name();
  return full.substr(0, full.find(':'));
}

}  // namespace

void AddValueChecks(CLI::App& app) {
  for (CLI::Option* opt : app.get_options()) {
    if (opt->get_type_size() == 0) continue;  // a flag: no value to check
    const std::string type = BaseTypeName(*opt);
    std::string (*check)(std::string&) = nullptr;
    if (type == "FLOAT") check = CheckFloat;
    if (type == "INT") check = CheckSigned;
    if (type == "UINT") check = CheckUnsigned;
    if (type == "TEXT") check = CheckText;
    if (check == nullptr) continue;
    // transform() puts it before the option's own checks: "--psi0 1x" then says what is wrong
    // with "1x", not that it is out of range.
    opt->transform(CLI::Validator(check, ""));
  }
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) {
    AddValueChecks(*sub);
  }
}

}  // namespace felis::tools

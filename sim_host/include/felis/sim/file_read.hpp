// SPDX-License-Identifier: MIT
// Reading a whole input file with an error a person can act on: the path, what the file was
// for, and why it could not be read. A std::ifstream opens a directory without complaint and
// fails later with "basic_filebuf::underflow ... Is a directory", naming nothing.
#pragma once

#include <string>

namespace felis::sim {

// The bytes of the regular file `path`. Throws std::runtime_error
// "PATH: cannot read WHAT: REASON" (REASON: the system's, or "it is a directory").
std::string ReadWholeFile(const std::string& path, const std::string& what);

}  // namespace felis::sim

// SPDX-License-Identifier: MIT
// A minimal HTTP/1.0 server on 127.0.0.1 for `felis demo --serve`: GET / (or /report.html)
// returns the one file, anything else 404. Loopback only, one connection at a time: it shows a
// generated page to a local browser, it is not a web server.
#pragma once

#include <string>

namespace felis::tools {

// Binds 127.0.0.1:port (0: a free port chosen by the kernel), prints "serving <url>" on
// stdout, then serves until SIGINT/SIGTERM. Throws std::runtime_error if it cannot bind.
// The file is re-read on every request, so a regenerated report shows on reload.
void ServeFile(const std::string& path, int port);

}  // namespace felis::tools

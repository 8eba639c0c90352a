// SPDX-License-Identifier: MIT
#include "demo_serve.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace felis::tools {
namespace {

volatile std::sig_atomic_t g_stop = 0;
void OnSignal(int) {
  g_stop = 1;
}

void SendAll(int fd, const std::string& data) {
  size_t sent = 0;
  while (sent < data.size()) {
    const ssize_t n = ::send(fd, data.data() + sent, data.size() - sent, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;  // the browser went away; nothing to do
    sent += static_cast<size_t>(n);
  }
}

std::string Response(int code, const char* status, const char* type, const std::string& body) {
  std::ostringstream r;
  r << "HTTP/1.0 " << code << ' ' << status << "\r\nContent-Type: " << type
    << "\r\nContent-Length: " << body.size() << "\r\nCache-Control: no-store\r\n"
    << "Connection: close\r\n\r\n"
    << body;
  return r.str();
}

void Handle(int fd, const std::string& path) {
  std::string request;
  char buf[4096];
  // Read the request head (bounded: a local browser's GET is small).
  while (request.find("\r\n\r\n") == std::string::npos && request.size() < 65536) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, 5000) <= 0) return;
    const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
    if (n <= 0) return;
    request.append(buf, static_cast<size_t>(n));
  }
  std::istringstream line(request.substr(0, request.find("\r\n")));
  std::string method, target;
  line >> method >> target;
  if (method != "GET" && method != "HEAD") {
    SendAll(fd, Response(405, "Method Not Allowed", "text/plain", "GET only\n"));
    return;
  }
  const std::string file = target.substr(0, target.find('?'));
  if (file != "/" && file != "/report.html") {
    SendAll(fd, Response(404, "Not Found", "text/plain", "not found\n"));
    return;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    SendAll(fd, Response(500, "Internal Server Error", "text/plain", path + ": cannot read\n"));
    return;
  }
  std::ostringstream body;
  body << in.rdbuf();
  std::string r = Response(200, "OK", "text/html; charset=utf-8", body.str());
  if (method == "HEAD") r.resize(r.find("\r\n\r\n") + 4);
  SendAll(fd, r);
}

}  // namespace

void ServeFile(const std::string& path, int port) {
  const int srv = ::socket(AF_INET, SOCK_STREAM, 0);
  if (srv < 0) throw std::runtime_error(std::string("socket: ") + std::strerror(errno));
  const int one = 1;
  ::setsockopt(srv, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  addr.sin_port = htons(static_cast<uint16_t>(port));
  if (::bind(srv, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0 || ::listen(srv, 8) != 0) {
    const std::string err = std::strerror(errno);
    ::close(srv);
    throw std::runtime_error("cannot serve on 127.0.0.1:" + std::to_string(port) + ": " + err);
  }
  socklen_t len = sizeof addr;
  ::getsockname(srv, reinterpret_cast<sockaddr*>(&addr), &len);
  std::printf("serving http://127.0.0.1:%d/ (Ctrl-C stops)\n", ntohs(addr.sin_port));
  std::fflush(stdout);
  struct sigaction sa {};
  sa.sa_handler = OnSignal;  // no SA_RESTART: poll() returns on the signal
  ::sigaction(SIGINT, &sa, nullptr);
  ::sigaction(SIGTERM, &sa, nullptr);
  while (!g_stop) {
    pollfd p{srv, POLLIN, 0};
    if (::poll(&p, 1, 500) <= 0) continue;
    const int fd = ::accept(srv, nullptr, nullptr);
    if (fd < 0) continue;
    Handle(fd, path);
    ::close(fd);
  }
  ::close(srv);
  std::printf("stopped\n");
}

}  // namespace felis::tools

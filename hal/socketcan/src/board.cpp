// SPDX-License-Identifier: MIT
#include "felis/hal/socketcan/board.hpp"

#include <vector>

#include "felis/can/ids.hpp"

namespace felis::hal::socketcan {

bool SocketCanPort::Open(const BoardConfig& config, std::string* error) {
  const std::vector<Filter> filters = {{can::kMitMasterId},
                                       {can::kImuGyroId},
                                       {can::kImuAccelId},
                                       {can::kLockstepSyncId},
                                       {can::kLockstepControlId}};
  if (!socket_.Open(config.iface, filters)) {
    *error = socket_.error();
    return false;
  }
  if (!config.log_path.empty() && !log_.Open(config.log_path, config.iface)) {
    *error = "cannot write " + config.log_path;
    return false;
  }
  ns_per_us_ = int64_t{1000} * (config.time_scale > 1 ? config.time_scale : 1);
  epoch_ns_ = MonotonicNs();
  return true;
}

bool SocketCanPort::Send(const can::Frame& frame) {
  if (socket_.Send(frame) != SendResult::kOk) {
    return false;
  }
  log_.Log(RealtimeNs(), frame);
  return true;
}

bool SocketCanPort::Receive(can::Frame* frame, uint32_t wait_us) {
  // The socket waits in whole ms: round up, so a short wait still waits.
  int wait_ms = static_cast<int>((int64_t{wait_us} + 999) / 1000);
  for (;; wait_ms = 0) {
    can::Frame f;
    int64_t ts = 0;
    uint32_t err_class = 0;
    const RecvResult r = socket_.Receive(&f, &ts, wait_ms, &err_class);
    if (r == RecvResult::kFrame) {
      log_.Log(ts, f);
      *frame = f;
      return true;
    }
    if (r != RecvResult::kErrorFrame) {
      return false;
    }
    f.id = err_class;
    log_.Log(ts, f, true);
  }
}

uint32_t SocketCanPort::NowUs() {
  return static_cast<uint32_t>((MonotonicNs() - epoch_ns_) / ns_per_us_);
}

SocketCanBoard::~SocketCanBoard() {
  if (commands_csv_ != nullptr) {
    std::fclose(commands_csv_);
  }
}

bool SocketCanBoard::Open(const BoardConfig& config) {
  if (!port_.Open(config, &error_)) {
    return false;
  }
  if (!config.commands_csv_path.empty()) {
    commands_csv_ = std::fopen(config.commands_csv_path.c_str(), "w");
    if (commands_csv_ == nullptr) {
      error_ = "cannot write " + config.commands_csv_path;
      return false;
    }
    std::fprintf(commands_csv_, "servo,position_urad,velocity_urad_s,kd_unm_s_per_rad,safe\n");
  }
  bus_.Open(&port_, config.bus);
  bus_.SetCommandObserver(commands_csv_ != nullptr ? this : nullptr);
  return true;
}

void SocketCanBoard::Flush() {
  port_.Flush();
  if (commands_csv_ != nullptr) {
    std::fflush(commands_csv_);
  }
}

void SocketCanBoard::OnServoCommand(int index, const can::MitCommand& m, bool safe) {
  std::fprintf(commands_csv_, "%d,%d,%d,%d,%d\n", index + 1, m.position_urad, m.velocity_urad_s,
               m.kd_unm_s_per_rad, safe ? 1 : 0);
}

}  // namespace felis::hal::socketcan

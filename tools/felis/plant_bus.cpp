// SPDX-License-Identifier: MIT
#include "plant_bus.hpp"

#include <poll.h>
#include <time.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "felis/can/ids.hpp"
#include "felis/hal/canbus/can_board.hpp"
#include "felis/hal/socketcan/can_socket.hpp"

namespace felis::tools {
namespace {

namespace sc = hal::socketcan;

double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t rank = static_cast<size_t>(std::ceil(p * static_cast<double>(v.size())));
  return v[std::min(rank == 0 ? 0 : rank - 1, v.size() - 1)];
}

class SocketCanLink final : public PlantLink {
 public:
  explicit SocketCanLink(const std::string& iface) {
    const hal::canbus::CanBoardConfig cfg;  // servo node ids the controller also uses
    if (!socket_.Open(iface, {{cfg.motors[0].node_id},
                              {cfg.motors[1].node_id},
                              {can::kTelemetryStatusId, 0x7FC},  // 0x100..0x103
                              {can::kLockstepDoneId},
                              {can::kLockstepControlId}})) {
      throw std::runtime_error("plant: " + socket_.error());
    }
  }

  bool Send(const can::Frame& f) override { return socket_.Send(f) == sc::SendResult::kOk; }

  bool Receive(can::Frame* f, int64_t* rx_realtime_ns, int64_t timeout_ns) override {
    if (timeout_ns > 0 && socket_.fd() >= 0) {
      pollfd p{socket_.fd(), POLLIN, 0};
      const timespec ts{static_cast<time_t>(timeout_ns / 1000000000),
                        static_cast<long>(timeout_ns % 1000000000)};
      if (ppoll(&p, 1, &ts, nullptr) <= 0) return false;
    }
    return socket_.Receive(f, rx_realtime_ns, 0) == sc::RecvResult::kFrame;
  }

  const std::string& name() const override { return socket_.iface(); }

  void Report(nlohmann::json* report) const override {
    (*report)["socket_rx_overflows"] = socket_.stats().rx_overflows;
  }

 private:
  sc::CanSocket socket_;
};

}  // namespace

std::unique_ptr<PlantLink> OpenSocketCanLink(const std::string& iface) {
  return std::make_unique<SocketCanLink>(iface);
}

PlantBus::PlantBus(PlantLink& link, const std::string& log_path, double latency_ms)
    : link_(link), latency_ms_(latency_ms) {
  if (!log_path.empty() && !log_.Open(log_path, link_.name()))
    throw std::runtime_error(log_path + ": cannot write the candump log");
}

bool PlantBus::Write(const can::Frame& f) {
  if (!link_.Send(f)) {
    ++counters_.send_failed;
    return false;
  }
  const int64_t now = sc::RealtimeNs();
  if (log_.is_open()) log_.Log(now, f);
  ++counters_.sent;
  if (f.id == can::kImuAccelId) imu_write_ns_[imu_writes_++ % kImuRing] = now;
  return true;
}

bool PlantBus::SendDevice(const can::Frame& f, sim::FrameFate fate) {
  if (fate == sim::FrameFate::kSilenced) {
    ++counters_.silenced;
    return false;
  }
  if (fate == sim::FrameFate::kLost) {
    ++counters_.dropped;
    return false;
  }
  if (latency_ms_ > 0.0) {
    const int64_t now = sc::MonotonicNs();
    queue_.push_back({now, now + static_cast<int64_t>(latency_ms_ * 1e6), f});
    return true;
  }
  return Write(f);
}

bool PlantBus::SendControl(const can::Frame& f) {
  return Write(f);
}

void PlantBus::Pump(int64_t now_ns) {
  while (!queue_.empty() && queue_.front().due_ns <= now_ns) {
    if (Write(queue_.front().frame)) {
      delay_ms_.push_back(static_cast<double>(sc::MonotonicNs() - queue_.front().queued_ns) / 1e6);
    }
    queue_.pop_front();
  }
}

bool PlantBus::Receive(can::Frame* f, int64_t* rx_realtime_ns, int64_t timeout_ns) {
  if (!link_.Receive(f, rx_realtime_ns, timeout_ns)) return false;
  if (log_.is_open()) log_.Log(*rx_realtime_ns, *f);
  ++counters_.received;
  return true;
}

void PlantBus::NoteCommand(int64_t rx_realtime_ns) {
  // Walk back from the newest write to the latest one at or before the command's rx time.
  for (uint64_t i = imu_writes_; i > imu_sampled_ && i + kImuRing > imu_writes_; --i) {
    const int64_t w = imu_write_ns_[(i - 1) % kImuRing];
    if (w <= rx_realtime_ns) {
      imu_sampled_ = i;
      rtt_us_.push_back(static_cast<double>(rx_realtime_ns - w) / 1e3);
      return;
    }
  }
}

nlohmann::json PlantBus::Report() const {
  const BusCounters& c = counters_;
  nlohmann::json j = {{"frames_sent", c.sent},
                      {"frames_received", c.received},
                      {"frames_dropped", c.dropped},
                      {"frames_silenced", c.silenced},
                      {"frames_send_failed", c.send_failed},
                      {"imu_samples_sent", c.imu_samples},
                      {"replies_sent", c.replies},
                      {"commands_received", c.commands},
                      {"telemetry_received", c.telemetry}};
  link_.Report(&j);
  if (!rtt_us_.empty()) {
    j["rtt_us"] = {
        {"what",
         "wall us from the plant's write of IMU sample k (accel frame) to the kernel rx time, "
         "at the plant, of the first MIT command after it; one sample per command burst "
         "(every 20 ms); includes the controller's wait for its next 1 kHz tick"},
        {"n", rtt_us_.size()},
        {"median", Percentile(rtt_us_, 0.5)},
        {"p99", Percentile(rtt_us_, 0.99)},
        {"max", Percentile(rtt_us_, 1.0)}};
  }
  if (!delay_ms_.empty()) {
    j["delay_ms"] = {{"what", "wall ms from queueing a device frame to writing it (--latency-ms)"},
                     {"n", delay_ms_.size()},
                     {"min", Percentile(delay_ms_, 0.0)},
                     {"median", Percentile(delay_ms_, 0.5)},
                     {"max", Percentile(delay_ms_, 1.0)}};
  }
  return j;
}

}  // namespace felis::tools

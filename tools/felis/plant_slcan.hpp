// SPDX-License-Identifier: MIT
// A plant link (plant_link.hpp) over a byte stream carrying slcan lines (hal/canbus/slcan.hpp):
// `felis pil` joins it to the UART of a QEMU Cortex-M image through a unix socket, where the
// image's slcan frame port (hal/cortexm) is the other end. Lines are written whole as each
// frame is sent; received bytes are decoded by the same line codec the image runs, and lines
// that do not decode are counted (in the bus report) and dropped.
#pragma once

#include <cstdint>
#include <string>

#include "felis/hal/canbus/slcan.hpp"
#include "plant_link.hpp"

namespace felis::tools {

class SlcanStreamLink final : public PlantLink {
 public:
  // Takes ownership of `fd`, a connected stream (socket, pipe or tty); `name` is the bus
  // name of the candump log.
  SlcanStreamLink(int fd, std::string name);
  ~SlcanStreamLink() override;
  SlcanStreamLink(const SlcanStreamLink&) = delete;
  SlcanStreamLink& operator=(const SlcanStreamLink&) = delete;

  // Throws std::runtime_error when the stream is closed or stays full for 2 s.
  bool Send(const can::Frame& f) override;
  bool Receive(can::Frame* f, int64_t* rx_realtime_ns, int64_t timeout_ns) override;
  const std::string& name() const override { return name_; }
  void Report(nlohmann::json* report) const override;

  uint64_t bytes_sent() const { return bytes_sent_; }
  uint64_t bytes_received() const { return bytes_received_; }
  const hal::canbus::slcan::LineCounters& line_counters() const { return lines_.counters(); }

 private:
  int fd_;
  std::string name_;
  hal::canbus::slcan::LineDecoder lines_;
  uint8_t in_[4096];
  size_t in_pos_ = 0, in_len_ = 0;
  uint64_t bytes_sent_ = 0, bytes_received_ = 0;
};

}  // namespace felis::tools

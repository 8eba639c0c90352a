// SPDX-License-Identifier: MIT
// The plant's transport to the controller: the one thing that differs between `felis plant`
// (a CAN_RAW socket on a Linux interface) and `felis pil` (slcan lines over the UART of a QEMU
// Cortex-M image). PlantBus (plant_bus.hpp: candump log, fault injection, counters) and the
// lockstep and real-time plants above it are the same code for every link.
#pragma once

#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "felis/can/frame.hpp"

namespace felis::tools {

class PlantLink {
 public:
  virtual ~PlantLink() = default;
  // Sends one frame now. False when the link refused it (the caller counts it).
  virtual bool Send(const can::Frame& f) = 0;
  // Waits up to timeout_ns for a frame from the controller; *rx_realtime_ns is when it arrived
  // (CLOCK_REALTIME: the kernel's receive time where the link has one). False on timeout.
  // Throws std::runtime_error when the controller's end closed the link.
  virtual bool Receive(can::Frame* f, int64_t* rx_realtime_ns, int64_t timeout_ns) = 0;
  // The bus name the candump log writes (vcan0, can0, ...).
  virtual const std::string& name() const = 0;
  // Adds the link's own counters to the bus report.
  virtual void Report(nlohmann::json* report) const = 0;
};

// A CAN_RAW socket on `iface`, receiving only what a controller sends (MIT commands,
// telemetry, lockstep DONE and CONTROL). Throws std::runtime_error when it cannot be opened.
std::unique_ptr<PlantLink> OpenSocketCanLink(const std::string& iface);

}  // namespace felis::tools

// SPDX-License-Identifier: MIT
// Small abstract interfaces for backends that prefer run-time polymorphism and for the slow
// paths (start-up, logs, table loading), ArduPilot AP_HAL style. Only firmware types cross
// them. The 1 kHz path can avoid the virtual calls by using a CRTP board (board.hpp); a
// VirtualBoard adapts these interfaces to that seam when the cost does not matter.
// No exceptions, no allocation: results are bools and caller-owned structs.
#ifndef FELIS_HAL_INTERFACES_HPP_
#define FELIS_HAL_INTERFACES_HPP_

#include <cstddef>
#include <cstdint>

#include "felis/fw/io.hpp"

namespace felis::hal {

// Monotonic microsecond clock (wraps every 2^32 us; the core uses wrap-safe differences).
class Clock {
 public:
  virtual uint32_t NowUs() = 0;

 protected:
  ~Clock() = default;
};

// The IMU: the newest sample since the last call, if any.
class ImuDevice {
 public:
  // Returns true and fills *out when a new sample arrived since the previous call.
  virtual bool Poll(fw::ImuSample* out) = 0;

 protected:
  ~ImuDevice() = default;
};

// The waist servos: feedback in, commands out (servo index 0..fw::kNumServos-1).
class ServoBus {
 public:
  // Returns true and fills *out when servo `index` reported since the previous call.
  virtual bool PollFeedback(int index, fw::ServoFeedback* out) = 0;
  // Sends one command; called for every servo on each servo update and on faults.
  virtual void Send(int index, const fw::ServoCommand& cmd) = 0;

 protected:
  ~ServoBus() = default;
};

// Telemetry out (per tick; a backend may decimate).
class TelemetrySink {
 public:
  virtual void Publish(const fw::Telemetry& telemetry) = 0;

 protected:
  ~TelemetrySink() = default;
};

// Where the policy table comes from at start-up (flash, a file, a CAN download). The
// bytes must stay valid and unchanged for as long as the controller runs.
class TableSource {
 public:
  // Returns the table bytes and their size, or nullptr when there is none.
  virtual const uint8_t* Table(size_t* size) = 0;

 protected:
  ~TableSource() = default;
};

}  // namespace felis::hal

#endif  // FELIS_HAL_INTERFACES_HPP_

// SPDX-License-Identifier: MIT
// The per-tick seam (moteus style): a board is a class deriving from BoardBase<Self> that
// provides the four *Impl methods below; the Runner calls them through static dispatch, so
// the 1 kHz path has no virtual calls and the compiler can inline the backend.
//
//   class SimBoard : public felis::hal::BoardBase<SimBoard> {
//    public:
//     uint32_t NowUsImpl();
//     bool PollImuImpl(felis::fw::ImuSample* out);
//     bool PollServoImpl(int index, felis::fw::ServoFeedback* out);
//     void SendServoImpl(int index, const felis::fw::ServoCommand& cmd);
//     void PublishImpl(const felis::fw::Telemetry& t);  // optional (default: drop)
//   };
#ifndef FELIS_HAL_BOARD_HPP_
#define FELIS_HAL_BOARD_HPP_

#include <cstdint>

#include "felis/fw/io.hpp"
#include "felis/hal/interfaces.hpp"

namespace felis::hal {

template <class Derived>
class BoardBase {
 public:
  uint32_t NowUs() { return self().NowUsImpl(); }
  bool PollImu(fw::ImuSample* out) { return self().PollImuImpl(out); }
  bool PollServo(int index, fw::ServoFeedback* out) { return self().PollServoImpl(index, out); }
  void SendServo(int index, const fw::ServoCommand& cmd) { self().SendServoImpl(index, cmd); }
  void Publish(const fw::Telemetry& t) { self().PublishImpl(t); }

  // Default: telemetry dropped (a board without a telemetry channel).
  void PublishImpl(const fw::Telemetry&) {}

 protected:
  BoardBase() = default;
  ~BoardBase() = default;

 private:
  Derived& self() { return static_cast<Derived&>(*this); }
};

// Adapts the abstract interfaces of interfaces.hpp to the CRTP seam.
class VirtualBoard : public BoardBase<VirtualBoard> {
 public:
  VirtualBoard(Clock& clock, ImuDevice& imu, ServoBus& servos, TelemetrySink* sink)
      : clock_(clock), imu_(imu), servos_(servos), sink_(sink) {}
  uint32_t NowUsImpl() { return clock_.NowUs(); }
  bool PollImuImpl(fw::ImuSample* out) { return imu_.Poll(out); }
  bool PollServoImpl(int index, fw::ServoFeedback* out) { return servos_.PollFeedback(index, out); }
  void SendServoImpl(int index, const fw::ServoCommand& cmd) { servos_.Send(index, cmd); }
  void PublishImpl(const fw::Telemetry& t) {
    if (sink_ != nullptr) sink_->Publish(t);
  }

 private:
  Clock& clock_;
  ImuDevice& imu_;
  ServoBus& servos_;
  TelemetrySink* sink_;
};

}  // namespace felis::hal

#endif  // FELIS_HAL_BOARD_HPP_

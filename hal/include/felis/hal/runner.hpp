// SPDX-License-Identifier: MIT
// The HAL-driven loop around the pure controller step: once per 1 kHz tick, gather the
// inputs from the board, run fw::Controller::Step(), send the servo commands (when the
// controller recomputed them, and always while in fault so the safe output is asserted)
// and publish telemetry. Board: any BoardBase<> derivative (board.hpp).
#ifndef FELIS_HAL_RUNNER_HPP_
#define FELIS_HAL_RUNNER_HPP_

#include "felis/fw/controller.hpp"
#include "felis/fw/io.hpp"
#include "felis/hal/board.hpp"

namespace felis::hal {

template <class Board>
class Runner {
 public:
  Runner(Board& board, fw::Controller& controller) : board_(board), controller_(controller) {}

  // One tick; call at the IMU rate (1 kHz). Returns the tick's outputs for logging.
  const fw::TickOutputs& Tick() {
    in_.now_us = board_.NowUs();
    in_.imu_fresh = board_.PollImu(&in_.imu);
    for (int i = 0; i < fw::kNumServos; ++i) {
      in_.servo_fresh[i] = board_.PollServo(i, &in_.servo[i]);
    }
    out_ = controller_.Step(in_);
    if (out_.servo_update || out_.telemetry.phase == fw::Phase::kFault) {
      for (int i = 0; i < fw::kNumServos; ++i) board_.SendServo(i, out_.cmd[i]);
    }
    board_.Publish(out_.telemetry);
    return out_;
  }

  const fw::TickInputs& last_inputs() const { return in_; }

 private:
  Board& board_;
  fw::Controller& controller_;
  fw::TickInputs in_;  // keeps the last sample when a poll returns nothing new
  fw::TickOutputs out_;
};

}  // namespace felis::hal

#endif  // FELIS_HAL_RUNNER_HPP_

// SPDX-License-Identifier: MIT
// The SocketCAN backend: a frame port (canbus::FramePort) over one Linux CAN_RAW socket, with
// the Linux extras: every frame both ways in a candump -L log, every MIT command in a CSV, a
// slowed clock for plants that cannot keep real time. The bus protocol itself (MIT servos,
// IMU pairing, watchdogs, telemetry, lockstep) is the portable canbus::CanBoard, the same
// object code the Cortex-M images run.
//
//   SocketCanBoard board;  board.Open(config);
//   canbus::FlyLockstep(board.bus(), controller, options);   // or FlyRealTime, or by hand:
//   hal::Runner<canbus::CanBoard> runner(board.bus(), controller); ...
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>

#include "felis/hal/canbus/can_board.hpp"
#include "felis/hal/canbus/frame_port.hpp"
#include "felis/hal/socketcan/can_socket.hpp"
#include "felis/hal/socketcan/candump_log.hpp"

namespace felis::hal::socketcan {

struct BoardConfig {
  std::string iface = "vcan0";
  canbus::CanBoardConfig bus;
  // Real time only: wall-clock ns per firmware ns (1 = real time). A plant too slow for real
  // time (Bullet in a TCG VM runs ~12x slower than native) and its controller both run slowed
  // by the same integer factor, so the loop stays free-running and asynchronous.
  int32_t time_scale = 1;
  std::string log_path;  // candump -L log of every frame; empty = no log
  // CSV of every MIT command sent (servo,position_urad,velocity_urad_s,kd_unm_s_per_rad,safe),
  // in bus order: what the controller asked for, to check the log against; empty = none.
  std::string commands_csv_path;
};

// canbus::FramePort over a CanSocket: logs what it sends and receives, logs and skips error
// frames, and keeps the clock (CLOCK_MONOTONIC since Open, divided by the time scale).
class SocketCanPort final : public canbus::FramePort {
 public:
  bool Open(const BoardConfig& config, std::string* error);
  bool Send(const can::Frame& frame) override;
  bool Receive(can::Frame* frame, uint32_t wait_us) override;
  uint32_t NowUs() override;
  bool IsDown() override { return socket_.is_down(); }
  void Flush() override { log_.Flush(); }
  const CanSocket& socket() const { return socket_; }

 private:
  CanSocket socket_;
  CandumpLogger log_;
  int64_t epoch_ns_ = 0;
  int64_t ns_per_us_ = 1000;
};

class SocketCanBoard final : private canbus::CommandObserver {
 public:
  SocketCanBoard() = default;
  ~SocketCanBoard();
  SocketCanBoard(const SocketCanBoard&) = delete;
  SocketCanBoard& operator=(const SocketCanBoard&) = delete;
  bool Open(const BoardConfig& config);
  const std::string& error() const { return error_; }

  canbus::CanBoard& bus() { return bus_; }
  const canbus::CanBoard& bus() const { return bus_; }
  const SocketCanPort& port() const { return port_; }
  // Flushes the candump log and the CSV (a run's files are complete when this returns).
  void Flush();

 private:
  void OnServoCommand(int index, const can::MitCommand& command, bool safe) override;

  SocketCanPort port_;
  canbus::CanBoard bus_;
  std::FILE* commands_csv_ = nullptr;
  std::string error_;
};

}  // namespace felis::hal::socketcan

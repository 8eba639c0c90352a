// SPDX-License-Identifier: MIT
// The bus of `felis plant` and `felis pil`: one link to the controller (plant_link.hpp: a CAN_RAW
// socket or an slcan stream), every frame logged (candump -L). The plant's device frames (IMU,
// MIT replies) go out with their fate under the fault schedule (felis/sim/faults.hpp, decided
// by the caller with sim::FateOf, the same draw the in-process loop makes): lost and silenced
// frames are counted here, and in real time the schedule's latency queues the rest; all of it
// is reported in the plant's JSON (PlantBus::Report). Lockstep frames (SYNC, CONTROL) are never
// faulted.
#pragma once

#include <cstdint>
#include <deque>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "felis/can/frame.hpp"
#include "felis/hal/socketcan/candump_log.hpp"
#include "felis/sim/faults.hpp"
#include "plant_link.hpp"

namespace felis::tools {

// Counters of one run (plant side).
struct BusCounters {
  uint64_t sent = 0;         // frames written to the link
  uint64_t received = 0;     // frames read from the link (controller frames)
  uint64_t dropped = 0;      // device frames lost (the schedule's frame loss)
  uint64_t silenced = 0;     // device frames not sent because the device is silenced
  uint64_t send_failed = 0;  // link refused (ENOBUFS budget exhausted, interface down)
  uint64_t imu_samples = 0, replies = 0, commands = 0, telemetry = 0, other = 0;
};

class PlantBus {
 public:
  // Binds the bus to `link` (which must outlive it); device frames are queued latency_ms (wall
  // time) late, 0 for none (lockstep delays by whole steps itself, sim::DeviceDelayLine).
  // Throws std::runtime_error when the log cannot be opened.
  PlantBus(PlantLink& link, const std::string& log_path, double latency_ms);

  // A device frame (IMU, reply) with its fate: a lost or silenced one is counted, a sent one
  // written now or queued latency_ms late. Returns true if it was sent or queued.
  bool SendDevice(const can::Frame& f, sim::FrameFate fate);
  // A protocol frame (SYNC, CONTROL): sent at once. Returns false if the socket refused it.
  bool SendControl(const can::Frame& f);
  // Sends the queued (delayed) frames that are due at `now_ns` (CLOCK_MONOTONIC).
  void Pump(int64_t now_ns);
  int64_t next_due_ns() const { return queue_.empty() ? INT64_MAX : queue_.front().due_ns; }
  bool queue_empty() const { return queue_.empty(); }
  // Waits up to `timeout_ns` for a frame; *rx_realtime_ns is its receive time (CLOCK_REALTIME,
  // PlantLink::Receive).
  bool Receive(can::Frame* f, int64_t* rx_realtime_ns, int64_t timeout_ns);

  // Round-trip samples (real time): call with the kernel rx time of every MIT command. The
  // latest IMU accel frame written before that rx time gives one sample (rx - write, us) the
  // first time a command follows it; a command that arrived while the plant was busy is
  // matched by its kernel timestamp, not by when it was read.
  void NoteCommand(int64_t rx_realtime_ns);
  BusCounters& counters() { return counters_; }
  nlohmann::json Report() const;

 private:
  bool Write(const can::Frame& f);
  struct Queued {
    int64_t queued_ns, due_ns;
    can::Frame frame;
  };
  PlantLink& link_;
  hal::socketcan::CandumpLogger log_;
  double latency_ms_;
  BusCounters counters_;
  std::deque<Queued> queue_;
  // CLOCK_REALTIME of the latest IMU accel frame writes (ring), and how many were written.
  static constexpr int kImuRing = 256;
  int64_t imu_write_ns_[kImuRing] = {};
  uint64_t imu_writes_ = 0, imu_sampled_ = 0;  // imu_sampled_: 1 + index of the last sampled
  std::vector<double> rtt_us_;
  std::vector<double> delay_ms_;  // --latency-ms: queued -> written, wall ms, per frame
};

}  // namespace felis::tools

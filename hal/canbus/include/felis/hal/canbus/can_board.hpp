// SPDX-License-Identifier: MIT
// The portable CAN board: the firmware core's HAL seam (felis::hal::BoardBase) over one frame
// port (frame_port.hpp). It is the robot's bus protocol, written once for every board:
//   - servo commands out as MIT Mini Cheetah frames (velocity mode, units.hpp), the servos'
//     replies in as ServoFeedback;
//   - IMU samples in as two frames (gyro, accel) paired by their sequence number;
//   - watchdogs: a servo that stops replying or a silent IMU is a fault: both servos get the
//     safe command (velocity 0, damped) at once and every safe_resend_us after, the
//     controller's own commands are held back, and the fault bits go out in telemetry;
//   - telemetry (status, attitude, servo) every telemetry_every_ticks ticks;
//   - lockstep with a simulator that owns the clock (SYNC / DONE / CONTROL frames,
//     docs/can.md): the board's clock is then the step count, 1 ms per step.
// Integer-only and allocation-free, no exceptions or RTTI: the same object code runs on the
// Cortex-M images and in the Linux felis-fw (hal/socketcan adds its candump log and CSV).
//
// Integration (flight_loop.hpp does exactly this):
//   canbus::CanBoard board;   board.Open(&port, config);
//   hal::Runner<canbus::CanBoard> runner(board, controller);
//   for (;;) { if (board.BeginTick(timeout_ms) != TickStart::kReady) break;
//              runner.Tick(); board.EndTick(); }
//
// Error contract: no call fails loudly. Frames that do not decode are counted
// (decoder().counters()) and raise kFaultDecodeErrors in telemetry; frames the port refuses
// are counted in stats().send_failed; lost IMU samples are counted from sequence gaps.
#ifndef FELIS_HAL_CANBUS_CAN_BOARD_HPP_
#define FELIS_HAL_CANBUS_CAN_BOARD_HPP_

#include <cstdint>

#include "felis/can/decoder.hpp"
#include "felis/can/messages.hpp"
#include "felis/fw/io.hpp"
#include "felis/hal/board.hpp"
#include "felis/hal/interfaces.hpp"
#include "felis/hal/canbus/frame_port.hpp"
#include "felis/hal/canbus/watchdog.hpp"

namespace felis::hal::canbus {

struct CanBoardConfig {
  can::MotorConfig motors[fw::kNumServos] = {can::DefaultServoConfig(1),
                                             can::DefaultServoConfig(2)};
  int32_t kd_velocity_unm_s_per_rad = 20000;  // 0.02 N m s/rad velocity-tracking damping
  uint32_t servo_timeout_us = 60'000;         // > one 20 ms servo period plus jitter
  uint32_t imu_timeout_us = 10'000;           // 10 missed 1 kHz samples
  uint32_t safe_resend_us = 20'000;           // safe command repeated while faulted
  uint32_t telemetry_every_ticks = 10;        // 100 Hz telemetry at the 1 kHz tick
  bool lockstep = false;
};

struct CanBoardStats {
  uint32_t ticks = 0;
  uint32_t servo_commands = 0;
  uint32_t safe_commands = 0;
  uint32_t send_failed = 0;  // frames the port refused
  uint32_t imu_samples = 0;
  uint32_t imu_seq_gaps = 0;  // IMU samples lost (sequence jumps)
  uint32_t replies[fw::kNumServos] = {0, 0};
  uint32_t lockstep_missing = 0;  // SYNC said more data frames than arrived
  // First tick with a watchdog fault (can::kFault* bits then), board time; and the watchdog
  // feed times at that moment (last IMU sample, last reply per servo), board time.
  bool faulted = false;
  uint8_t first_fault_flags = 0;
  uint32_t first_fault_us = 0, last_imu_us = 0, last_reply_us[fw::kNumServos] = {0, 0};
};

enum class TickStart : uint8_t { kReady, kTimeout, kEnd, kDown };

// Sees every MIT command the board sends, before encoding (what the controller asked for):
// the Linux backend writes it to a CSV to check its bus log against.
class CommandObserver {
 public:
  virtual void OnServoCommand(int index, const can::MitCommand& command, bool safe) = 0;

 protected:
  ~CommandObserver() = default;
};

class CanBoard : public BoardBase<CanBoard> {
 public:
  CanBoard() = default;
  CanBoard(const CanBoard&) = delete;
  CanBoard& operator=(const CanBoard&) = delete;

  // Binds the board to its port (which must outlive it) and resets every counter.
  void Open(FramePort* port, const CanBoardConfig& config);
  void SetCommandObserver(CommandObserver* observer) { observer_ = observer; }
  // The IMU seam: a board whose IMU is wired to the MCU (SPI, I2C) passes its driver here, and
  // samples come from it instead of the bus's IMU frames (same watchdog, same counters).
  // nullptr (the default): the IMU is a node on the bus, as in HIL and PIL.
  void SetImuDevice(ImuDevice* imu) { imu_device_ = imu; }

  // Real time: drains pending frames and runs the watchdogs (kReady; kEnd once the plant sent
  // CONTROL end; kDown while the port is down). Lockstep: waits up to timeout_ms for the
  // plant's SYNC (kTimeout if none), then runs the watchdogs on the step's time.
  TickStart BeginTick(uint32_t timeout_ms);
  // Real time, before the first tick: receives for up to timeout_ms; true once a complete IMU
  // sample arrived (the plant is up; the watchdogs arm at the first tick).
  bool WaitForImu(uint32_t timeout_ms);
  // Lockstep: sends DONE(step, frames sent this tick). Then the port's Flush().
  void EndTick();
  // Announces this controller (CONTROL hello with its mode) so the plant starts.
  void SendHello(uint32_t run_id);

  // BoardBase seam (called by felis::hal::Runner).
  uint32_t NowUsImpl();
  bool PollImuImpl(fw::ImuSample* out);
  bool PollServoImpl(int index, fw::ServoFeedback* out);
  void SendServoImpl(int index, const fw::ServoCommand& cmd);
  void PublishImpl(const fw::Telemetry& t);

  // CAN fault bits (can::kFault*) asserted by the board's own watchdogs and bus state.
  uint8_t fault_flags() const { return fault_flags_; }
  const CanBoardStats& stats() const { return stats_; }
  const CanBoardConfig& config() const { return config_; }
  const Watchdog& imu_watchdog() const { return imu_wd_; }
  const Watchdog& servo_watchdog(int i) const { return servo_wd_[i == 1 ? 1 : 0]; }
  const can::Decoder& decoder() const { return decoder_; }
  uint32_t step() const { return step_; }
  bool end_seen() const { return end_seen_; }

 private:
  bool Transmit(const can::Frame& f);
  void SendMit(int index, const fw::ServoCommand& cmd, bool safe);
  void Handle(const can::Frame& f);
  void HandleImuAccel(const can::ImuVector& accel, uint32_t now_us);
  void Drain(uint32_t wait_us);
  void RunWatchdogs();
  void SendSafe();
  void PublishTelemetry(const fw::Telemetry& t);

  FramePort* port_ = nullptr;
  CommandObserver* observer_ = nullptr;
  ImuDevice* imu_device_ = nullptr;
  CanBoardConfig config_;
  can::Decoder decoder_{nullptr, 0};
  Watchdog imu_wd_;
  Watchdog servo_wd_[fw::kNumServos];
  CanBoardStats stats_;
  // Latest inputs and whether they are new since the last poll.
  fw::ImuSample imu_;
  can::ImuVector gyro_;
  bool gyro_seen_ = false, imu_fresh_ = false;
  uint16_t imu_seq_last_ = 0;
  fw::ServoFeedback servo_[fw::kNumServos];
  bool servo_fresh_[fw::kNumServos] = {false, false};
  uint8_t fault_flags_ = 0;
  uint32_t last_safe_us_ = 0;
  fw::ServoCommand last_cmd_[fw::kNumServos];
  uint16_t telemetry_seq_ = 0;
  can::WirePhase phase_ = can::WirePhase::kHeld;
  // Lockstep state.
  uint32_t step_ = 0;
  bool sync_seen_ = false, end_seen_ = false;
  uint8_t frames_this_tick_ = 0;
  uint32_t data_frames_since_sync_ = 0;
};

}  // namespace felis::hal::canbus

#endif  // FELIS_HAL_CANBUS_CAN_BOARD_HPP_

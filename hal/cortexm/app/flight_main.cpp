// SPDX-License-Identifier: MIT
// felis-fw.elf: the flight firmware. Boots, validates the policy embedded in flash, then flies
// the 1 kHz loop of hal/canbus (held, falling, landed, fault) on the board's CAN frame port,
// exactly as felis-fw does on Linux: the same controller, CAN board and flight loop objects;
// only the port and the time base are the board's. The loop ends at the plant's CONTROL end
// (or when no plant answers); the image then prints one summary line on UART0 and exits:
// 0 after a flight, 2 if the table is refused, 3 without a CAN port, 4 when no plant answered,
// 5 on a lockstep timeout or a bus down.
#include <cstdint>

#include "felis/fw/controller.hpp"
#include "felis/hal/canbus/flight_loop.hpp"
#include "felis/hal/cortexm/board.hpp"
#include "felis/hal/cortexm/console.hpp"
#include "felis/hal/cortexm/default_policy.hpp"
#include "felis/hal/cortexm/frame_port.hpp"
#include "felis/hal/cortexm/imu.hpp"
#include "felis/hal/cortexm/systick.hpp"

namespace cm = felis::hal::cortexm;
namespace canbus = felis::hal::canbus;
namespace fw = felis::fw;

namespace {

constexpr int kStatusFlown = 0;
constexpr int kStatusBadTable = 2;
constexpr int kStatusNoPort = 3;
constexpr int kStatusNoPlant = 4;
constexpr int kStatusBusError = 5;
constexpr uint32_t kTickRateHz = 1000;

// Static: the controller and the board live in .bss, not on the stack.
fw::Controller g_controller(fw::DefaultControllerConfig());
canbus::CanBoard g_board;

// Real time: one tick per SysTick period; the core sleeps in between.
class SysTickPacer {
 public:
  void Start() { next_ = cm::SysTickTimeBase::Ticks() + 1; }
  void WaitNextTick() {
    while (static_cast<int32_t>(cm::SysTickTimeBase::Ticks() - next_) < 0) {
      asm volatile("wfi");
    }
    ++next_;
  }

 private:
  uint32_t next_ = 0;
};

void WriteField(const char* name, int64_t value) {
  cm::ConsoleWrite(name);
  cm::ConsoleWriteInt(value);
}

void PrintSummary(const canbus::FlightResult& r) {
  const canbus::CanBoardStats& st = g_board.stats();
  cm::ConsoleWrite("felis-fw: ");
  cm::ConsoleWrite(canbus::FlightEndName(r.end));
  WriteField("; ticks ", r.ticks);
  WriteField(", phase ", static_cast<int>(r.last_phase));
  WriteField(", release tick ", g_controller.release_tick());
  WriteField(", impact tick ", g_controller.impact_tick());
  WriteField(", commands ", st.servo_commands);
  WriteField(", safe ", st.safe_commands);
  WriteField(", IMU samples ", st.imu_samples);
  WriteField(" (lost ", st.imu_seq_gaps);
  WriteField("), faults ", g_board.fault_flags());
  WriteField(", decode errors ", g_board.decoder().counters().Errors());
  WriteField(", send failed ", st.send_failed);
  WriteField("; stack ", cm::StackHighWaterBytes());
  WriteField("/", cm::StackReservedBytes());
  cm::ConsoleWrite(" B\n");
}

}  // namespace

int main() {
  cm::SysTickTimeBase::Start(kTickRateHz);
  cm::ConsoleWrite("felis-fw ");
  cm::ConsoleWrite(cm::BoardName());
  const fw::QTableError err = g_controller.Start(cm::kDefaultPolicy, cm::kDefaultPolicyBytes);
  if (err != fw::QTableError::kOk) {
    WriteField(": FAIL policy table refused, error ", static_cast<int>(err));
    cm::ConsoleWrite("\n");
    return kStatusBadTable;
  }
  WriteField(": policy ", static_cast<int64_t>(cm::kDefaultPolicyBytes));
  cm::ConsoleWrite(" B");
  canbus::FramePort* port = cm::BoardFramePort();
  if (port == nullptr) {
    cm::ConsoleWrite("; FAIL this board has no CAN frame port\n");
    return kStatusNoPort;
  }
  const bool lockstep = cm::BoardFlightClock() == cm::FlightClock::kLockstep;
  cm::ConsoleWrite(lockstep ? "; lockstep\n" : "; real time\n");
  canbus::CanBoardConfig config;
  config.lockstep = lockstep;
  g_board.Open(port, config);
  g_board.SetImuDevice(cm::BoardImu());
  const canbus::FlightOptions options;
  SysTickPacer pacer;
  const canbus::FlightResult r = lockstep
                                     ? canbus::FlyLockstep(g_board, g_controller, options)
                                     : canbus::FlyRealTime(g_board, g_controller, options, pacer);
  PrintSummary(r);
  switch (r.end) {
    case canbus::FlightEnd::kEnd:
    case canbus::FlightEnd::kMaxTicks:
      return kStatusFlown;
    case canbus::FlightEnd::kNoPlant:
      return kStatusNoPlant;
    default:
      return kStatusBusError;
  }
}

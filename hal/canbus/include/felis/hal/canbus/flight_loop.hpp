// SPDX-License-Identifier: MIT
// The flight controller's main loop on a CAN board, the same on every target: the Linux
// felis-fw and the Cortex-M images call Fly() after validating their table. It announces the
// controller (CONTROL hello, repeated every 100 ms until the plant answers: the plant may
// start later), then runs the 1 kHz hal::Runner tick through held, falling, landed and fault:
//   lockstep: one tick per SYNC of the simulator, which owns the clock;
//   real time: one tick per period of the board's time base (Pacer), until CONTROL end or
//   max_ticks.
// Pacer (real time only) is any class with `void Start()` (the first period begins now) and
// `void WaitNextTick()` (returns at the start of the next period): clock_nanosleep on Linux,
// SysTick + WFI on Cortex-M.
#ifndef FELIS_HAL_CANBUS_FLIGHT_LOOP_HPP_
#define FELIS_HAL_CANBUS_FLIGHT_LOOP_HPP_

#include <cstdint>

#include "felis/can/ids.hpp"
#include "felis/fw/controller.hpp"
#include "felis/hal/canbus/can_board.hpp"
#include "felis/hal/runner.hpp"

namespace felis::hal::canbus {

struct FlightOptions {
  uint32_t run_id = 1;
  uint32_t hello_tries = 200;  // hellos 100 ms apart before giving up (0: never give up)
  uint32_t max_ticks = 0;      // real time: stop after this many ticks (0: at CONTROL end)
};

enum class FlightEnd : uint8_t {
  kEnd,       // the plant sent CONTROL end (or abort)
  kMaxTicks,  // real time: max_ticks done
  kNoPlant,   // no answer to hello_tries hellos
  kTimeout,   // lockstep: the plant stopped sending SYNC mid-run
  kBusDown,   // the port went down (lockstep)
};

struct FlightResult {
  FlightEnd end = FlightEnd::kEnd;
  uint32_t ticks = 0;
  fw::Phase last_phase = fw::Phase::kHeld;
};

inline constexpr uint32_t kHelloIntervalMs = 100;

inline const char* FlightEndName(FlightEnd e) {
  switch (e) {
    case FlightEnd::kEnd:
      return "end";
    case FlightEnd::kMaxTicks:
      return "max ticks";
    case FlightEnd::kNoPlant:
      return "no plant answered";
    case FlightEnd::kTimeout:
      return "lockstep timeout";
    case FlightEnd::kBusDown:
      return "bus down";
  }
  return "?";
}

// True while another hello may go out (tries counts the hellos sent so far).
inline bool MayHelloAgain(const FlightOptions& o, uint32_t tries) {
  return o.hello_tries == 0 || tries < o.hello_tries;
}

inline FlightResult FlyLockstep(CanBoard& board, fw::Controller& controller,
                                const FlightOptions& options) {
  Runner<CanBoard> runner(board, controller);
  FlightResult r;
  r.last_phase = controller.phase();
  board.SendHello(options.run_id);
  for (uint32_t hellos = 1;;) {
    const uint32_t timeout_ms = r.ticks == 0 ? kHelloIntervalMs : can::kLockstepStepTimeoutMs;
    const TickStart t = board.BeginTick(timeout_ms);
    if (t == TickStart::kTimeout && r.ticks == 0) {
      if (!MayHelloAgain(options, hellos)) {
        r.end = FlightEnd::kNoPlant;
        return r;
      }
      board.SendHello(options.run_id);
      ++hellos;
      continue;
    }
    if (t != TickStart::kReady) {
      r.end = t == TickStart::kEnd
                  ? FlightEnd::kEnd
                  : (t == TickStart::kTimeout ? FlightEnd::kTimeout : FlightEnd::kBusDown);
      return r;
    }
    r.last_phase = runner.Tick().telemetry.phase;
    board.EndTick();
    ++r.ticks;
  }
}

template <class Pacer>
FlightResult FlyRealTime(CanBoard& board, fw::Controller& controller, const FlightOptions& options,
                         Pacer& pacer) {
  Runner<CanBoard> runner(board, controller);
  FlightResult r;
  r.last_phase = controller.phase();
  board.SendHello(options.run_id);
  for (uint32_t hellos = 1; !board.WaitForImu(kHelloIntervalMs); ++hellos) {
    if (board.end_seen()) {
      return r;
    }
    if (!MayHelloAgain(options, hellos)) {
      r.end = FlightEnd::kNoPlant;
      return r;
    }
    board.SendHello(options.run_id);
  }
  pacer.Start();
  while (options.max_ticks == 0 || r.ticks < options.max_ticks) {
    if (board.BeginTick(0) == TickStart::kEnd) {
      return r;
    }
    r.last_phase = runner.Tick().telemetry.phase;
    ++r.ticks;
    pacer.WaitNextTick();
  }
  r.end = FlightEnd::kMaxTicks;
  return r;
}

}  // namespace felis::hal::canbus

#endif  // FELIS_HAL_CANBUS_FLIGHT_LOOP_HPP_

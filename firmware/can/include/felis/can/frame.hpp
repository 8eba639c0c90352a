// SPDX-License-Identifier: MIT
// One classic CAN 2.0 data frame, independent of any OS (hal/socketcan maps SocketCAN's
// struct can_frame onto it), and the error accounting every decoder shares.
// Every felis frame uses a standard 11-bit identifier; extended, remote and error frames are
// filtered out by the bus backend before they reach a decoder.
#pragma once

#include <cstdint>

namespace felis::can {

inline constexpr uint32_t kMaxStandardId = 0x7FF;
inline constexpr uint8_t kMaxDlc = 8;

struct Frame {
  uint32_t id = 0;  // 11-bit standard identifier
  uint8_t dlc = 0;  // data length code, 0..8 (classic CAN)
  uint8_t data[kMaxDlc] = {};
};

// Result of a decode. Every value other than kOk is an error the caller counts and reports.
enum class Status : uint8_t {
  kOk = 0,
  kWrongDlc,    // DLC differs from the frame's definition in dbc/felis.dbc
  kUnknownId,   // identifier (or MIT reply node byte) not in the configured frame set
  kOutOfRange,  // a field holds a value its definition excludes (enum, flag bits, 0x8000 IMU)
};

// Human-readable name of a status, for logs ("ok", "wrong_dlc", ...). Never null.
const char* StatusName(Status status);

// Per-class decode counters. Wrapping is impossible in practice (2^32 frames at 4 kHz = 12
// days) but harmless: counters are only reported, never compared for control decisions.
struct ErrorCounters {
  uint32_t ok = 0;
  uint32_t wrong_dlc = 0;
  uint32_t unknown_id = 0;
  uint32_t out_of_range = 0;

  // Counts `status` in its class and returns it, so decoders can `return counters.Count(s)`.
  Status Count(Status status);
  uint32_t Errors() const { return wrong_dlc + unknown_id + out_of_range; }
};

// Little-endian field access for felis' own frames (IMU, telemetry, lockstep: Intel byte order
// in the DBC). MIT frames are big-endian and packed by hand in mit.cpp.
inline uint16_t GetU16Le(const uint8_t* p) {
  return static_cast<uint16_t>(p[0] | (p[1] << 8));
}
inline int16_t GetI16Le(const uint8_t* p) {
  // Two's-complement reinterpretation through uint16_t: well defined, no signed overflow.
  const uint16_t u = GetU16Le(p);
  return static_cast<int16_t>(u >= 0x8000U ? static_cast<int32_t>(u) - 0x10000 : u);
}
inline uint32_t GetU32Le(const uint8_t* p) {
  return static_cast<uint32_t>(p[0]) | (static_cast<uint32_t>(p[1]) << 8) |
         (static_cast<uint32_t>(p[2]) << 16) | (static_cast<uint32_t>(p[3]) << 24);
}
inline void PutU16Le(uint8_t* p, uint16_t v) {
  p[0] = static_cast<uint8_t>(v & 0xFFU);
  p[1] = static_cast<uint8_t>(v >> 8);
}
inline void PutI16Le(uint8_t* p, int16_t v) {
  PutU16Le(p, static_cast<uint16_t>(v));
}
inline void PutU32Le(uint8_t* p, uint32_t v) {
  for (int i = 0; i < 4; ++i) {
    p[i] = static_cast<uint8_t>((v >> (8 * i)) & 0xFFU);
  }
}

}  // namespace felis::can

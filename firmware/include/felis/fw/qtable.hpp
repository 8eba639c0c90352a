// SPDX-License-Identifier: MIT
// The quantized Q-table: a self-describing binary blob in caller-owned const memory (flash
// on the target), validated once, then read in place. Format version 1, little-endian:
//
//   off  size  field
//   0    4     magic "FQTB"
//   4    2     version (1)
//   6    2     header_bytes: offset of the values = 24 + 12 * num_dims + 4 * servos * levels
//   8    1     num_dims (1..kMaxStateDims)
//   9    1     value_type: 1 = int8, 2 = int16
//   10   1     num_servos (must equal kNumServos)
//   11   1     num_levels (1..kMaxLevels)
//   12   4     num_states (= product of the dims' bins)
//   16   2     num_actions (= num_levels ^ num_servos)
//   18   2     reserved, 0
//   20   4     scale_q16: Q value = raw * scale (host side; > 0, argmax does not need it)
//   24   12*D  dims: feature u8, flags u8 (bit 0: wrap), bins u16, lo i32, width u32
//   ..   4*S*L levels: target binary angle (i32) of level l of servo s, at (s * L + l)
//   ..   V     values: num_states rows of num_actions raws, row-major
//   end  4     CRC-32 (IEEE 802.3, reflected, poly 0xEDB88320) of every byte before it
//
// Action a encodes one level per servo, servo 0 most significant: a = l0 * L + l1.
#ifndef FELIS_FW_QTABLE_HPP_
#define FELIS_FW_QTABLE_HPP_

#include <cstddef>
#include <cstdint>

#include "felis/fw/angle.hpp"
#include "felis/fw/io.hpp"
#include "felis/fw/state.hpp"

namespace felis::fw {

inline constexpr uint32_t kQTableVersion = 1;
inline constexpr int kMaxLevels = 8;
inline constexpr uint8_t kValueInt8 = 1;
inline constexpr uint8_t kValueInt16 = 2;

enum class QTableError : uint8_t {
  kOk = 0,
  kTooSmall,  // fewer bytes than the fixed header
  kBadMagic,
  kBadVersion,
  kBadSize,  // header_bytes or total size inconsistent with the counts
  kBadCrc,
  kBadDims,     // invalid state space or num_states != product of bins
  kBadActions,  // servos, levels, num_actions or value type unusable
  kBadField,    // reserved field non-zero or scale <= 0
};

// A validated table: points into the caller's bytes (which must outlive it).
struct QTable {
  StateSpace space;
  uint32_t num_states = 0;
  uint16_t num_actions = 0;
  uint8_t num_levels = 0;
  uint8_t value_type = 0;
  int32_t scale_q16 = 0;
  BinaryAngle levels[kNumServos][kMaxLevels];
  const uint8_t* values = nullptr;
};

// Validate and parse `size` bytes. On any error *out is left invalid (num_states 0).
QTableError ParseQTable(const uint8_t* data, size_t size, QTable* out);

// Raw value of (state, action); state < num_states, action < num_actions.
int32_t QValue(const QTable& t, uint32_t state, uint16_t action);

// argmax over the state's row; ties go to the lowest action index. A state out of range
// (impossible for a StateIndex of the table's own space) gives action 0.
uint16_t ArgmaxAction(const QTable& t, uint32_t state);

// Target angle the action asks of servo `servo`.
BinaryAngle ActionTarget(const QTable& t, uint16_t action, int servo);

// What the writer needs; values are int16 raws (for int8 tables they must fit int8).
struct QTableSpec {
  StateSpace space;
  uint8_t value_type = kValueInt16;
  uint8_t num_levels = 0;
  int32_t levels_ba[kNumServos][kMaxLevels] = {};
  int32_t scale_q16 = 1 << 16;
};

// Bytes WriteQTable needs, or 0 for an invalid spec.
size_t QTableBytes(const QTableSpec& spec);

// Write the table into out[0..capacity): allocation-free. Returns the bytes written, or 0
// if the spec is invalid, value_count is wrong, a value does not fit, or out is too small.
size_t WriteQTable(const QTableSpec& spec, const int16_t* values, size_t value_count, uint8_t* out,
                   size_t capacity);

// CRC-32 (IEEE), continuing from `crc` (0 to start).
uint32_t Crc32(const uint8_t* data, size_t size, uint32_t crc = 0);

}  // namespace felis::fw

#endif  // FELIS_FW_QTABLE_HPP_

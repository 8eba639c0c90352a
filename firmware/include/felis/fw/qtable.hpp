// SPDX-License-Identifier: MIT
// The quantized Q-table: a self-describing binary blob in caller-owned const memory (flash
// on the target), validated once, then read in place. Format version 1, little-endian:
//
//   off  size  field
//   0    4     magic "FQTB"
//   4    2     version (1)
//   6    2     header_bytes: offset of the values = 24 + 12 * num_dims + 4 * servos * levels
//   8    1     num_dims (1..kMaxStateDims)
//   9    1     value_type: 1 = int8 Q values, 2 = int16 Q values, 3 = action index (u8)
//   10   1     num_servos (must equal kNumServos)
//   11   1     num_levels (1..kMaxLevels)
//   12   4     num_states (= product of the dims' bins)
//   16   2     num_actions (= num_levels ^ num_servos)
//   18   2     reserved, 0
//   20   4     scale_q16: Q value = raw * scale (host side; > 0, argmax does not need it);
//              exactly 65536 (1.0) in an action-index table
//   24   12*D  dims: feature u8, flags u8 (bit 0: wrap), bins u16, lo i32, width u32
//   ..   4*S*L levels: target binary angle (i32) of level l of servo s, at (s * L + l)
//   ..   V     values, value_type 1 and 2: num_states rows of num_actions raws, row-major
//              (V = num_states * num_actions * value_type); value_type 3: one action index
//              per state, each < num_actions (V = num_states)
//   end  4     CRC-32 (IEEE 802.3, reflected, poly 0xEDB88320) of every byte before it
//
// Action a encodes one level per servo, servo 0 most significant: a = l0 * L + l1.
//
// Two forms of one format. A Q-value table (value_type 1 or 2) is what training writes and
// what rollout improvement reads. The flight controller only ever asks for ArgmaxAction, so
// the deployable form (value_type 3, written by WriteActionTable from a Q-value table) keeps
// just that: per state, the action ArgmaxAction gives for the Q-value table, one byte. It
// flies exactly as its source does in num_states bytes of values instead of num_states *
// num_actions * 2 (the extended policy: 320,128 B -> 6,528 B), so it fits a small MCU's flash.
// Its Q values are gone: QValue reads 1 for the stored action and 0 for every other, so the
// argmax of those values (lowest index on ties) is the stored action.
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
inline constexpr uint8_t kValueAction = 3;  // the deployable form: one action index per state
// The scale an action-index table carries: its "Q values" are 0 and 1 (see QValue).
inline constexpr int32_t kActionTableScaleQ16 = 1 << 16;
static_assert(kNumServos == 2 && kMaxLevels * kMaxLevels <= 256,
              "every action index must fit the deployable form's one byte");

enum class QTableError : uint8_t {
  kOk = 0,
  kTooSmall,  // fewer bytes than the fixed header
  kBadMagic,
  kBadVersion,
  kBadSize,  // header_bytes or total size inconsistent with the counts
  kBadCrc,
  kBadDims,     // invalid state space or num_states != product of bins
  kBadActions,  // servos, levels, num_actions or value type unusable
  kBadField,    // reserved field non-zero, scale <= 0, or an action table's scale not 1.0
  kBadAction,   // an action-index table stores an action >= num_actions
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

// Bytes of values one state takes: num_actions * value_type for Q values, 1 for an action
// index; 0 for an unknown value type.
size_t StateValueBytes(uint8_t value_type, uint32_t num_actions);

// Raw value of (state, action); state < num_states, action < num_actions. An action-index
// table holds no Q values: 1 for the stored action, 0 for the others.
int32_t QValue(const QTable& t, uint32_t state, uint16_t action);

// argmax over the state's row; ties go to the lowest action index. An action-index table
// returns its stored action (the argmax of the table it was written from). A state out of
// range (impossible for a StateIndex of the table's own space) gives action 0.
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

// Bytes WriteQTable needs, or 0 for an invalid spec (value_type must be int8 or int16: the
// deployable form is written from a parsed table, by WriteActionTable).
size_t QTableBytes(const QTableSpec& spec);

// Write the table into out[0..capacity): allocation-free. Returns the bytes written, or 0
// if the spec is invalid, value_count is wrong, a value does not fit, or out is too small.
size_t WriteQTable(const QTableSpec& spec, const int16_t* values, size_t value_count, uint8_t* out,
                   size_t capacity);

// Bytes WriteActionTable needs for the deployable form of src, or 0 if src is not a parsed
// table.
size_t ActionTableBytes(const QTable& src);

// Write the deployable form of a parsed table into out[0..capacity): src's state space and
// levels, value_type kValueAction, scale 1.0, and for each state ArgmaxAction(src, state), so
// it flies bit for bit as src does. Allocation-free. Returns the bytes written, or 0 if src
// is not a parsed table or out is too small. Of an action-index table it writes an equal copy.
size_t WriteActionTable(const QTable& src, uint8_t* out, size_t capacity);

// CRC-32 (IEEE), continuing from `crc` (0 to start).
uint32_t Crc32(const uint8_t* data, size_t size, uint32_t crc = 0);

}  // namespace felis::fw

#endif  // FELIS_FW_QTABLE_HPP_

// SPDX-License-Identifier: MIT
#include "felis/fw/qtable.hpp"

#include <cstring>

namespace felis::fw {
namespace {

constexpr size_t kFixedHeader = 24;
constexpr size_t kDimBytes = 12;

uint16_t Get16(const uint8_t* p) {
  return static_cast<uint16_t>(p[0] | (p[1] << 8));
}
// Little-endian int16 at any alignment: one load on a little-endian target (Cortex-M3/M4
// read unaligned halfwords), the portable byte form elsewhere.
int32_t GetS16(const uint8_t* p) {
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
  int16_t v;
  std::memcpy(&v, p, sizeof v);
  return v;
#else
  const uint16_t u = Get16(p);
  return u < 32768 ? int32_t{u} : int32_t{u} - 65536;
#endif
}
uint32_t Get32(const uint8_t* p) {
  return uint32_t{p[0]} | (uint32_t{p[1]} << 8) | (uint32_t{p[2]} << 16) | (uint32_t{p[3]} << 24);
}
int32_t GetI32(const uint8_t* p) {
  return BinaryAngle::FromRaw(Get32(p)).Signed();
}
void Put16(uint8_t* p, uint32_t v) {
  p[0] = static_cast<uint8_t>(v);
  p[1] = static_cast<uint8_t>(v >> 8);
}
void Put32(uint8_t* p, uint32_t v) {
  Put16(p, v & 0xFFFFu);
  Put16(p + 2, v >> 16);
}
uint32_t AsU32(int32_t v) {
  return BinaryAngle::FromSigned(v).raw();
}

uint32_t IntPow(uint32_t base, uint32_t exp) {
  uint32_t r = 1;
  for (uint32_t i = 0; i < exp; ++i) r *= base;
  return r;
}

// Header size and total size from the counts; 0 when they do not fit size_t sensibly.
size_t HeaderBytes(size_t dims, size_t levels) {
  return kFixedHeader + kDimBytes * dims + 4 * kNumServos * levels;
}

// Everything before the values (one writer for both forms, so their headers cannot drift).
// The caller has checked the spec; returns the header size.
size_t WriteHeader(const QTableSpec& spec, uint32_t states, uint32_t actions, uint8_t* out) {
  const uint8_t dims = spec.space.num_dims;
  const size_t header = HeaderBytes(dims, spec.num_levels);
  out[0] = 'F';
  out[1] = 'Q';
  out[2] = 'T';
  out[3] = 'B';
  Put16(out + 4, kQTableVersion);
  Put16(out + 6, static_cast<uint32_t>(header));
  out[8] = dims;
  out[9] = spec.value_type;
  out[10] = kNumServos;
  out[11] = spec.num_levels;
  Put32(out + 12, states);
  Put16(out + 16, actions);
  Put16(out + 18, 0);
  Put32(out + 20, AsU32(spec.scale_q16));
  for (int i = 0; i < dims; ++i) {
    uint8_t* p = out + kFixedHeader + kDimBytes * static_cast<size_t>(i);
    const StateDim& d = spec.space.dim[i];
    p[0] = static_cast<uint8_t>(d.feature);
    p[1] = d.wrap ? 1 : 0;
    Put16(p + 2, d.bins);
    Put32(p + 4, AsU32(d.lo));
    Put32(p + 8, d.width);
  }
  uint8_t* lv = out + kFixedHeader + kDimBytes * dims;
  for (int s = 0; s < kNumServos; ++s) {
    for (int l = 0; l < spec.num_levels; ++l) {
      Put32(lv + 4 * (s * spec.num_levels + l), AsU32(spec.levels_ba[s][l]));
    }
  }
  return header;
}

}  // namespace

size_t StateValueBytes(uint8_t value_type, uint32_t num_actions) {
  if (value_type == kValueInt8 || value_type == kValueInt16) {
    return size_t{num_actions} * value_type;
  }
  return value_type == kValueAction ? 1 : 0;
}

uint32_t Crc32(const uint8_t* data, size_t size, uint32_t crc) {
  // Nibble-table CRC-32 (16 entries: small in flash, 2 lookups per byte).
  static constexpr uint32_t kNibble[16] = {0x00000000u, 0x1DB71064u, 0x3B6E20C8u, 0x26D930ACu,
                                           0x76DC4190u, 0x6B6B51F4u, 0x4DB26158u, 0x5005713Cu,
                                           0xEDB88320u, 0xF00F9344u, 0xD6D6A3E8u, 0xCB61B38Cu,
                                           0x9B64C2B0u, 0x86D3D2D4u, 0xA00AE278u, 0xBDBDF21Cu};
  crc = ~crc;
  for (size_t i = 0; i < size; ++i) {
    crc ^= data[i];
    crc = (crc >> 4) ^ kNibble[crc & 0xFu];
    crc = (crc >> 4) ^ kNibble[crc & 0xFu];
  }
  return ~crc;
}

QTableError ParseQTable(const uint8_t* data, size_t size, QTable* out) {
  *out = QTable{};
  if (data == nullptr || size < kFixedHeader + 4) return QTableError::kTooSmall;
  if (data[0] != 'F' || data[1] != 'Q' || data[2] != 'T' || data[3] != 'B') {
    return QTableError::kBadMagic;
  }
  if (Get16(data + 4) != kQTableVersion) return QTableError::kBadVersion;
  // CRC before interpreting anything else: a corrupted count must not drive the parse.
  if (Crc32(data, size - 4) != Get32(data + size - 4)) return QTableError::kBadCrc;
  const size_t header = Get16(data + 6);
  const uint8_t dims = data[8];
  const uint8_t type = data[9];
  const uint8_t servos = data[10];
  const uint8_t levels = data[11];
  const uint32_t states = Get32(data + 12);
  const uint16_t actions = Get16(data + 16);
  if (dims == 0 || dims > kMaxStateDims) return QTableError::kBadDims;
  const size_t value_bytes = StateValueBytes(type, actions);
  if (servos != kNumServos || levels == 0 || levels > kMaxLevels ||
      actions != IntPow(levels, servos) || value_bytes == 0) {
    return QTableError::kBadActions;
  }
  if (header != HeaderBytes(dims, levels)) return QTableError::kBadSize;
  const uint64_t total = uint64_t{header} + uint64_t{states} * value_bytes + 4;
  if (total != size) return QTableError::kBadSize;
  if (Get16(data + 18) != 0) return QTableError::kBadField;
  const int32_t scale = GetI32(data + 20);
  if (scale <= 0 || (type == kValueAction && scale != kActionTableScaleQ16)) {
    return QTableError::kBadField;
  }
  QTable& t = *out;  // filled in place (small stack); valid only once num_states is set
  t.space.num_dims = dims;
  for (int i = 0; i < dims; ++i) {
    const uint8_t* p = data + kFixedHeader + kDimBytes * static_cast<size_t>(i);
    if ((p[1] & ~1u) != 0) return QTableError::kBadDims;
    t.space.dim[i].feature = static_cast<Feature>(p[0]);
    t.space.dim[i].wrap = (p[1] & 1u) != 0;
    t.space.dim[i].bins = Get16(p + 2);
    t.space.dim[i].lo = GetI32(p + 4);
    t.space.dim[i].width = Get32(p + 8);
  }
  if (NumStates(t.space) != states) return QTableError::kBadDims;
  if (type == kValueAction) {
    // Once here, so ArgmaxAction can return a stored action without a check per decision.
    const uint8_t* stored = data + header;
    for (uint32_t s = 0; s < states; ++s) {
      if (stored[s] >= actions) return QTableError::kBadAction;
    }
  }
  const uint8_t* lv = data + kFixedHeader + kDimBytes * dims;
  for (int s = 0; s < kNumServos; ++s) {
    for (int l = 0; l < levels; ++l) {
      t.levels[s][l] = BinaryAngle::FromRaw(Get32(lv + 4 * (s * levels + l)));
    }
  }
  t.num_actions = actions;
  t.num_levels = levels;
  t.value_type = type;
  t.scale_q16 = scale;
  t.values = data + header;
  t.num_states = states;  // last: marks the table valid
  return QTableError::kOk;
}

int32_t QValue(const QTable& t, uint32_t state, uint16_t action) {
  if (t.value_type == kValueAction) return t.values[state] == action ? 1 : 0;
  const size_t i = size_t{state} * t.num_actions + action;
  if (t.value_type == kValueInt8) {
    const uint8_t b = t.values[i];
    return b < 128 ? int32_t{b} : int32_t{b} - 256;
  }
  const uint16_t v = Get16(t.values + 2 * i);
  return v < 32768 ? int32_t{v} : int32_t{v} - 65536;
}

uint16_t ArgmaxAction(const QTable& t, uint32_t state) {
  if (state >= t.num_states) return 0;
  if (t.value_type == kValueAction) return t.values[state];  // validated < num_actions
  // QValue's decoding, one loop per value type (the row is contiguous).
  const size_t first = size_t{state} * t.num_actions;
  uint16_t best = 0;
  if (t.value_type == kValueInt8) {
    const uint8_t* row = t.values + first;
    int32_t best_value = row[0] < 128 ? int32_t{row[0]} : int32_t{row[0]} - 256;
    for (uint16_t a = 1; a < t.num_actions; ++a) {
      const int32_t v = row[a] < 128 ? int32_t{row[a]} : int32_t{row[a]} - 256;
      if (v > best_value) {  // strict: the first maximum wins ties
        best_value = v;
        best = a;
      }
    }
    return best;
  }
  const uint8_t* row = t.values + 2 * first;
  int32_t best_value = QValue(t, state, 0);
  for (uint16_t a = 1; a < t.num_actions; ++a) {
    const int32_t v = GetS16(row + 2 * a);
    if (v > best_value) {  // strict: the first maximum wins ties
      best_value = v;
      best = a;
    }
  }
  return best;
}

BinaryAngle ActionTarget(const QTable& t, uint16_t action, int servo) {
  // Digit `servo` of the action in base num_levels, servo 0 most significant.
  uint32_t a = action;
  for (int s = kNumServos - 1; s > servo; --s) a /= t.num_levels;
  return t.levels[servo][a % t.num_levels];
}

size_t QTableBytes(const QTableSpec& spec) {
  const uint32_t states = NumStates(spec.space);
  if (states == 0 || spec.num_levels == 0 || spec.num_levels > kMaxLevels) return 0;
  if (spec.value_type != kValueInt8 && spec.value_type != kValueInt16) return 0;
  if (spec.scale_q16 <= 0) return 0;
  const uint32_t actions = IntPow(spec.num_levels, kNumServos);
  return HeaderBytes(spec.space.num_dims, spec.num_levels) +
         size_t{states} * StateValueBytes(spec.value_type, actions) + 4;
}

size_t WriteQTable(const QTableSpec& spec, const int16_t* values, size_t value_count, uint8_t* out,
                   size_t capacity) {
  const size_t bytes = QTableBytes(spec);
  const uint32_t states = NumStates(spec.space);
  const uint32_t actions = IntPow(spec.num_levels, kNumServos);
  if (bytes == 0 || bytes > capacity || values == nullptr ||
      value_count != size_t{states} * actions) {
    return 0;
  }
  const size_t header = WriteHeader(spec, states, actions, out);
  uint8_t* v = out + header;
  for (size_t i = 0; i < value_count; ++i) {
    const int16_t x = values[i];
    if (spec.value_type == kValueInt8) {
      if (x < -128 || x > 127) return 0;
      v[i] = static_cast<uint8_t>(x & 0xFF);
    } else {
      Put16(v + 2 * i, static_cast<uint16_t>(x));
    }
  }
  Put32(out + bytes - 4, Crc32(out, bytes - 4));
  return bytes;
}

size_t ActionTableBytes(const QTable& src) {
  if (src.num_states == 0) return 0;
  return HeaderBytes(src.space.num_dims, src.num_levels) + size_t{src.num_states} + 4;
}

size_t WriteActionTable(const QTable& src, uint8_t* out, size_t capacity) {
  const size_t bytes = ActionTableBytes(src);
  if (bytes == 0 || bytes > capacity || out == nullptr) return 0;
  QTableSpec spec;  // src's header as parsed, with the deployable value type and scale
  spec.space = src.space;
  spec.value_type = kValueAction;
  spec.num_levels = src.num_levels;
  for (int s = 0; s < kNumServos; ++s) {
    for (int l = 0; l < src.num_levels; ++l) spec.levels_ba[s][l] = src.levels[s][l].Signed();
  }
  spec.scale_q16 = kActionTableScaleQ16;
  const size_t header = WriteHeader(spec, src.num_states, src.num_actions, out);
  // The firmware's own argmax, so the deployable form decides as src does by construction.
  for (uint32_t s = 0; s < src.num_states; ++s) {
    out[header + s] = static_cast<uint8_t>(ArgmaxAction(src, s));
  }
  Put32(out + bytes - 4, Crc32(out, bytes - 4));
  return bytes;
}

}  // namespace felis::fw

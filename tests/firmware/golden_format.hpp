// SPDX-License-Identifier: MIT
// Golden-vector file: the inputs and outputs of the controller through one recorded fall,
// replayable bit for bit on the host and on the target. Portable: only <cstddef>, <cstdint>
// and firmware headers; no allocation, no I/O (the caller provides the bytes: a file on the
// host, an embedded array or semihosting on the target). Format (little-endian, documented
// in tests/data/README.md):
//
//   header (32 bytes): magic "FGLD", u16 version 1, u16 header_bytes (32),
//     u32 table_bytes T, u32 num_records N, u16 input_record_bytes (48),
//     u16 output_record_bytes (60), u32 table_offset (32), u32 records_offset (32 + T
//     rounded up to 4), u32 reserved 0
//   the Q-table (T bytes, fw::ParseQTable format), zero padding to 4
//   N records: input (48 bytes) then output (60 bytes)
//   u32 CRC-32 of every byte before it
//
// The controller runs with fw::DefaultControllerConfig() (the generated constants) and the
// embedded table.
#ifndef FELIS_TESTS_FIRMWARE_GOLDEN_FORMAT_HPP_
#define FELIS_TESTS_FIRMWARE_GOLDEN_FORMAT_HPP_

#include <cstddef>
#include <cstdint>

#include "felis/fw/controller.hpp"
#include "felis/fw/io.hpp"
#include "felis/fw/qtable.hpp"

namespace felis::golden {

inline constexpr size_t kHeaderBytes = 32;
inline constexpr size_t kInputBytes = 48;
inline constexpr size_t kOutputBytes = 60;
inline constexpr uint16_t kVersion = 1;

namespace detail {
inline void Put32(uint8_t* p, uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<uint8_t>(v >> (8 * i));
}
inline void Put16(uint8_t* p, uint32_t v) {
  p[0] = static_cast<uint8_t>(v);
  p[1] = static_cast<uint8_t>(v >> 8);
}
inline uint32_t Get32(const uint8_t* p) {
  return uint32_t{p[0]} | (uint32_t{p[1]} << 8) | (uint32_t{p[2]} << 16) | (uint32_t{p[3]} << 24);
}
inline uint16_t Get16(const uint8_t* p) {
  return static_cast<uint16_t>(p[0] | (p[1] << 8));
}
inline uint32_t U(int32_t v) {
  return fw::BinaryAngle::FromSigned(v).raw();
}
inline int32_t S(uint32_t v) {
  return fw::BinaryAngle::FromRaw(v).Signed();
}
inline int16_t S16(uint16_t v) {
  return static_cast<int16_t>(v < 32768 ? int32_t{v} : int32_t{v} - 65536);
}
}  // namespace detail

// Input record: u32 now_us, u8 fresh bits (0: imu, 1: servo 0, 2: servo 1), 3 bytes 0,
// i16 gyro[3], i16 accel[3], u32 imu timestamp, then per servo: u32 angle, i32 velocity
// (Q16 rad/s), u32 timestamp.
inline void EncodeInputs(const fw::TickInputs& in, uint8_t* p) {
  using namespace detail;
  for (size_t i = 0; i < kInputBytes; ++i) p[i] = 0;
  Put32(p, in.now_us);
  p[4] = static_cast<uint8_t>((in.imu_fresh ? 1 : 0) | (in.servo_fresh[0] ? 2 : 0) |
                              (in.servo_fresh[1] ? 4 : 0));
  for (int i = 0; i < 3; ++i) Put16(p + 8 + 2 * i, static_cast<uint16_t>(in.imu.gyro_raw[i]));
  for (int i = 0; i < 3; ++i) Put16(p + 14 + 2 * i, static_cast<uint16_t>(in.imu.accel_raw[i]));
  Put32(p + 20, in.imu.timestamp_us);
  for (int s = 0; s < fw::kNumServos; ++s) {
    uint8_t* q = p + 24 + 12 * s;
    Put32(q, in.servo[s].angle.raw());
    Put32(q + 4, U(in.servo[s].velocity_rad_s.raw()));
    Put32(q + 8, in.servo[s].timestamp_us);
  }
}

inline fw::TickInputs DecodeInputs(const uint8_t* p) {
  using namespace detail;
  fw::TickInputs in;
  in.now_us = Get32(p);
  in.imu_fresh = (p[4] & 1) != 0;
  in.servo_fresh[0] = (p[4] & 2) != 0;
  in.servo_fresh[1] = (p[4] & 4) != 0;
  for (int i = 0; i < 3; ++i) in.imu.gyro_raw[i] = S16(Get16(p + 8 + 2 * i));
  for (int i = 0; i < 3; ++i) in.imu.accel_raw[i] = S16(Get16(p + 14 + 2 * i));
  in.imu.timestamp_us = Get32(p + 20);
  for (int s = 0; s < fw::kNumServos; ++s) {
    const uint8_t* q = p + 24 + 12 * s;
    in.servo[s].angle = fw::BinaryAngle::FromRaw(Get32(q));
    in.servo[s].velocity_rad_s = fw::Q16::FromRaw(S(Get32(q + 4)));
    in.servo[s].timestamp_us = Get32(q + 8);
  }
  return in;
}

// Output record: u8 servo_update, u8 phase, u8 action, u8 enabled bits (bit s: servo s),
// u16 flags, u16 0, u32 tick, u32 time_us, u32 state_index, u32 psi, u32 theta,
// i32 quat[4] (Q30 w x y z), then per servo: i32 velocity (Q16 rad/s), u32 target angle.
inline void EncodeOutputs(const fw::TickOutputs& out, uint8_t* p) {
  using namespace detail;
  for (size_t i = 0; i < kOutputBytes; ++i) p[i] = 0;
  const fw::Telemetry& t = out.telemetry;
  p[0] = out.servo_update ? 1 : 0;
  p[1] = static_cast<uint8_t>(t.phase);
  p[2] = t.action;
  p[3] = static_cast<uint8_t>((out.cmd[0].enabled ? 1 : 0) | (out.cmd[1].enabled ? 2 : 0));
  Put16(p + 4, t.flags);
  Put32(p + 8, t.tick);
  Put32(p + 12, t.time_us);
  Put32(p + 16, t.state_index);
  Put32(p + 20, t.psi.raw());
  Put32(p + 24, t.theta.raw());
  for (int i = 0; i < 4; ++i) Put32(p + 28 + 4 * i, U(t.quat[i].raw()));
  for (int s = 0; s < fw::kNumServos; ++s) {
    Put32(p + 44 + 8 * s, U(out.cmd[s].velocity_rad_s.raw()));
    Put32(p + 48 + 8 * s, out.cmd[s].target.raw());
  }
}

struct FileView {
  const uint8_t* table = nullptr;
  size_t table_bytes = 0;
  const uint8_t* records = nullptr;
  uint32_t num_records = 0;
};

// Checks the header, the sizes and the CRC. Returns false for a damaged or foreign file.
inline bool ParseFile(const uint8_t* data, size_t size, FileView* v) {
  using namespace detail;
  if (data == nullptr || size < kHeaderBytes + 4) return false;
  if (data[0] != 'F' || data[1] != 'G' || data[2] != 'L' || data[3] != 'D') return false;
  if (Get16(data + 4) != kVersion || Get16(data + 6) != kHeaderBytes) return false;
  if (Get16(data + 16) != kInputBytes || Get16(data + 18) != kOutputBytes) return false;
  const uint64_t table_bytes = Get32(data + 8);
  const uint64_t n = Get32(data + 12);
  const uint64_t table_off = Get32(data + 20);
  const uint64_t rec_off = Get32(data + 24);
  if (table_off != kHeaderBytes || rec_off != ((kHeaderBytes + table_bytes + 3) & ~uint64_t{3})) {
    return false;
  }
  if (rec_off + n * (kInputBytes + kOutputBytes) + 4 != size) return false;
  if (fw::Crc32(data, size - 4) != Get32(data + size - 4)) return false;
  v->table = data + table_off;
  v->table_bytes = static_cast<size_t>(table_bytes);
  v->records = data + rec_off;
  v->num_records = static_cast<uint32_t>(n);
  return true;
}

struct ReplayResult {
  bool file_ok = false;
  bool table_ok = false;
  uint32_t records = 0;
  int64_t first_mismatch = -1;  // record index, -1 when all match
  uint32_t mismatches = 0;
};

// Replays every record through a fresh controller and compares the encoded outputs byte
// for byte. `controller` is caller-owned storage (static on the target).
inline ReplayResult Replay(const uint8_t* data, size_t size, fw::Controller* controller) {
  ReplayResult r;
  FileView v;
  if (!ParseFile(data, size, &v)) return r;
  r.file_ok = true;
  r.table_ok = controller->Start(v.table, v.table_bytes) == fw::QTableError::kOk;
  if (!r.table_ok) return r;
  for (uint32_t i = 0; i < v.num_records; ++i) {
    const uint8_t* rec = v.records + size_t{i} * (kInputBytes + kOutputBytes);
    const fw::TickOutputs out = controller->Step(DecodeInputs(rec));
    uint8_t enc[kOutputBytes];
    EncodeOutputs(out, enc);
    bool same = true;
    for (size_t k = 0; k < kOutputBytes; ++k) same = same && enc[k] == rec[kInputBytes + k];
    if (!same) {
      if (r.first_mismatch < 0) r.first_mismatch = i;
      ++r.mismatches;
    }
    ++r.records;
  }
  return r;
}

// Bytes of a file with table_bytes of table and n records.
constexpr size_t FileBytes(size_t table_bytes, size_t n) {
  return ((kHeaderBytes + table_bytes + 3) & ~size_t{3}) + n * (kInputBytes + kOutputBytes) + 4;
}

// Writes the header, table and trailing CRC around records already placed at their offset
// (the generator encodes records in place, then calls this).
inline void SealFile(const uint8_t* table, size_t table_bytes, uint32_t n, uint8_t* out) {
  using namespace detail;
  const size_t rec_off = (kHeaderBytes + table_bytes + 3) & ~size_t{3};
  const size_t size = FileBytes(table_bytes, n);
  for (size_t i = 0; i < rec_off; ++i) out[i] = 0;
  out[0] = 'F';
  out[1] = 'G';
  out[2] = 'L';
  out[3] = 'D';
  Put16(out + 4, kVersion);
  Put16(out + 6, kHeaderBytes);
  Put32(out + 8, static_cast<uint32_t>(table_bytes));
  Put32(out + 12, n);
  Put16(out + 16, kInputBytes);
  Put16(out + 18, kOutputBytes);
  Put32(out + 20, kHeaderBytes);
  Put32(out + 24, static_cast<uint32_t>(rec_off));
  for (size_t i = 0; i < table_bytes; ++i) out[kHeaderBytes + i] = table[i];
  Put32(out + size - 4, fw::Crc32(out, size - 4));
}

}  // namespace felis::golden

#endif  // FELIS_TESTS_FIRMWARE_GOLDEN_FORMAT_HPP_

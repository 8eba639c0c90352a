// SPDX-License-Identifier: MIT
// libFuzzer target for every felis::can decoder (built with clang-14, ASan + UBSan; see
// CMakeLists.txt). Input: id lo, id hi (any 16 bits, so non-11-bit IDs are exercised), dlc
// (any byte, so DLC > 8 is exercised), then up to 8 data bytes. Beyond "no crash, no UB" it
// checks two properties: a decoded frame re-encodes to the very same bytes (every felis field
// is lossless at the raw level), and the counters add up to the number of frames seen.
// The same input is also an slcan byte stream (hal/canbus/slcan.hpp, the processor-in-the-loop
// link): every frame a line yields is a valid classic frame whose own line decodes back to it,
// each line end is counted exactly once, and the input's frame, where a line can carry it,
// survives the round trip through its line.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "felis/can/decoder.hpp"
#include "felis/hal/canbus/slcan.hpp"

namespace {

using felis::can::Frame;
using felis::can::Kind;
using felis::can::Message;
namespace slcan = felis::hal::canbus::slcan;

bool SameBytes(const Frame& a, const Frame& b) {
  return a.id == b.id && a.dlc == b.dlc && std::memcmp(a.data, b.data, a.dlc) == 0;
}

Frame Reencode(const felis::can::Decoder& dec, const Message& m) {
  namespace c = felis::can;
  const c::MotorConfig& motor = dec.motor(m.motor_index);
  switch (m.kind) {
    case Kind::kMitCommand:
      return c::EncodeMitCommand(motor, m.mit_command, nullptr);
    case Kind::kMitSpecial:
      return c::EncodeMitSpecial(motor, m.mit_special);
    case Kind::kMitReply:
      return c::EncodeMitReply(motor, m.mit_reply, nullptr);
    case Kind::kImuGyro:
      return c::EncodeImuGyro(m.imu);
    case Kind::kImuAccel:
      return c::EncodeImuAccel(m.imu);
    case Kind::kTelemetryStatus:
      return c::Encode(m.status);
    case Kind::kTelemetryAttitude:
      return c::Encode(m.attitude);
    case Kind::kTelemetryServo:
      return c::Encode(m.servo);
    case Kind::kTelemetryBus:
      return c::Encode(m.bus);
    case Kind::kLockstepSync:
      return c::Encode(m.sync);
    case Kind::kLockstepDone:
      return c::Encode(m.done);
    case Kind::kLockstepControl:
      return c::Encode(m.control);
    case Kind::kNone:
      break;
  }
  std::abort();  // an ok decode always names a kind
}

// Decodes the line of `f` with a fresh decoder; aborts unless it yields f again.
void CheckLineRoundTrip(const Frame& f) {
  char line[slcan::kMaxLineBytes];
  const size_t n = slcan::EncodeLine(f, line, sizeof line);
  if (n == 0) {
    std::abort();
  }
  slcan::LineDecoder again;
  Frame g;
  bool got = false;
  for (size_t i = 0; i < n; ++i) {
    got = again.Push(static_cast<uint8_t>(line[i]), &g);
  }
  if (!got || !SameBytes(f, g)) {
    std::abort();
  }
}

void FuzzSlcanStream(const uint8_t* data, size_t size, felis::can::Decoder& dec) {
  slcan::LineDecoder lines;
  uint32_t ends = 0;
  for (size_t i = 0; i < size; ++i) {
    ends += data[i] == '\r' || data[i] == '\n' || data[i] == 0x07 ? 1 : 0;
    Frame f;
    if (!lines.Push(data[i], &f)) {
      continue;
    }
    if (f.id > felis::can::kMaxStandardId || f.dlc > felis::can::kMaxDlc) {
      std::abort();
    }
    CheckLineRoundTrip(f);
    Message m;
    dec.Decode(f, &m);  // what a frame port hands the board
  }
  const slcan::LineCounters& c = lines.counters();
  if (c.frames + c.malformed + c.overlong + c.ignored != ends) {
    std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 3) {
    return 0;
  }
  const felis::can::MotorConfig motors[2] = {felis::can::DefaultServoConfig(1),
                                             felis::can::DefaultServoConfig(2)};
  felis::can::Decoder dec(motors, 2);
  Frame f;
  f.id = static_cast<uint32_t>(data[0] | (data[1] << 8));
  f.dlc = data[2];
  const size_t n = size - 3 < 8 ? size - 3 : 8;
  std::memcpy(f.data, data + 3, n);
  Message m;
  if (dec.Decode(f, &m) == felis::can::Status::kOk) {
    // Trailing bytes beyond the DLC are not part of the frame.
    Frame g = Reencode(dec, m);
    if (!SameBytes(f, g)) {
      std::abort();
    }
  }
  const auto& k = dec.counters();
  if (k.ok + k.Errors() != 1) {
    std::abort();
  }
  if (f.id <= felis::can::kMaxStandardId && f.dlc <= felis::can::kMaxDlc) {
    CheckLineRoundTrip(f);
  }
  felis::can::Decoder stream_dec(motors, 2);
  FuzzSlcanStream(data, size, stream_dec);
  return 0;
}

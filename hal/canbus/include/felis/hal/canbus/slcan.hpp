// SPDX-License-Identifier: MIT
// slcan, the Lawicel CAN232/CANUSB ASCII protocol, for classic standard-ID data frames:
//   't' <ID: 3 hex digits> <DLC: one digit 0..8> <data: 2 hex digits per byte> '\r'
// e.g. "t0218E803000000000000\r" (ID 0x021, 8 bytes). It is the serial transport of the QEMU
// processor-in-the-loop frame port (hal/cortexm, frame_port_slcan_uart.cpp) and of its peer
// in `felis pil`, and what Linux's slcan line discipline speaks, so the same serial line can
// also be attached as a SocketCAN interface (slcand).
//
// Both sides share this code: integer-only, no heap, no exceptions, no 64-bit arithmetic.
// A line decoder never fails loudly: a malformed or overlong line is counted and dropped, and
// the decoder resynchronises at the next line end, so a corrupted byte costs one frame.
#ifndef FELIS_HAL_CANBUS_SLCAN_HPP_
#define FELIS_HAL_CANBUS_SLCAN_HPP_

#include <cstddef>
#include <cstdint>

#include "felis/can/frame.hpp"

namespace felis::hal::canbus::slcan {

// The longest frame line: 't', 3 ID digits, the DLC digit, 16 data digits, '\r'.
inline constexpr size_t kMaxLineBytes = 1 + 3 + 1 + 2 * can::kMaxDlc + 1;

// Writes the line of `frame` (uppercase hex, ending in '\r', no NUL) into buf. Returns its
// length, or 0 when the frame has no slcan 't' line (ID above 0x7FF, DLC above 8) or the line
// does not fit in `size` bytes.
size_t EncodeLine(const can::Frame& frame, char* buf, size_t size);

struct LineCounters {
  uint32_t frames = 0;     // 't' lines decoded into frames
  uint32_t malformed = 0;  // 't' lines with a non-hex digit, an ID above 0x7FF, a DLC above 8
                           // or a length that disagrees with their DLC
  uint32_t overlong = 0;   // lines longer than any frame line (dropped up to their end)
  uint32_t ignored = 0;    // well-formed lines that carry no data frame for us: empty lines
                           // (an slcan ACK), BEL-terminated ones (a NACK), setup commands
                           // (S, O, C, ...), extended 'T' and remote 'r'/'R' frames
  uint32_t Dropped() const { return malformed + overlong; }
};

// Assembles lines from a byte stream. A line ends at '\r' (slcan), '\n' (so "\r\n" from a
// terminal program costs nothing but an empty line) or BEL (0x07, an slcan device's NACK).
class LineDecoder {
 public:
  // Feeds one byte. Returns true when the byte ended a valid 't' line; *frame is then that
  // frame (otherwise it is left unchanged).
  bool Push(uint8_t byte, can::Frame* frame);
  const LineCounters& counters() const { return counters_; }
  // Forgets a partial line (the counters stay).
  void Reset() {
    length_ = 0;
    overlong_ = false;
  }

 private:
  bool EndLine(bool nack, can::Frame* frame);

  char line_[kMaxLineBytes] = {};
  uint8_t length_ = 0;  // bytes of the current line in line_ (the terminator excluded)
  bool overlong_ = false;
  LineCounters counters_;
};

}  // namespace felis::hal::canbus::slcan

#endif  // FELIS_HAL_CANBUS_SLCAN_HPP_

// SPDX-License-Identifier: MIT
// Test helpers: a CAN frame's payload as a comparable byte array, and a frame from bytes.
#pragma once

#include <array>
#include <cstdint>

#include "felis/can/frame.hpp"

namespace felis::can {

using Bytes = std::array<uint8_t, 8>;

inline Bytes DataOf(const Frame& f) {
  Bytes b{};
  for (int i = 0; i < 8; ++i) {
    b[i] = f.data[i];
  }
  return b;
}

inline Frame FrameOf(uint32_t id, uint8_t dlc, Bytes b) {
  Frame f;
  f.id = id;
  f.dlc = dlc;
  for (int i = 0; i < 8; ++i) {
    f.data[i] = b[i];
  }
  return f;
}

}  // namespace felis::can

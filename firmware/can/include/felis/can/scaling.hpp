// SPDX-License-Identifier: MIT
// Linear integer quantization of a physical value to an unsigned N-bit field, as the MIT
// Mini Cheetah protocol does (float_to_uint / uint_to_float in Ben Katz's motor controller
// firmware, https://github.com/bgkatz/motorcontrol), but in integers only.
//
//   raw = round((x - min) * (2^bits - 1) / (max - min)),  x saturated to [min, max]
//   x   = min + round(raw * (max - min) / (2^bits - 1))
//
// This rounds to nearest where the reference truncates, so decode(encode(x)) is within half a
// step of x and the DBC's factor/offset decode of a raw field agrees to half a unit. Units are
// the caller's (felis uses micro-SI integers: urad, urad/s, uN m ...); the range must satisfy
// min < max, otherwise Quantize returns 0 and Dequantize returns min (never a division by 0).
#pragma once

#include <cstdint>

namespace felis::can {

struct Range {
  int32_t min = 0;
  int32_t max = 0;
};

inline constexpr bool IsValid(Range r) {
  return r.min < r.max;
}

// bits in [1, 16]. *saturated (if non-null) is set to true when x was outside [min, max]; it
// is never cleared, so one flag can collect several fields.
uint32_t Quantize(int32_t x, Range r, unsigned bits, bool* saturated);
int32_t Dequantize(uint32_t raw, Range r, unsigned bits);

}  // namespace felis::can

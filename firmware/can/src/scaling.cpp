// SPDX-License-Identifier: MIT
#include "felis/can/scaling.hpp"

namespace felis::can {
namespace {

// 2^bits - 1 for bits in [1, 16]; anything else is clamped so the shift is always defined.
int64_t FullScale(unsigned bits) {
  const unsigned b = bits < 1U ? 1U : (bits > 16U ? 16U : bits);
  return (int64_t{1} << b) - 1;
}

}  // namespace

uint32_t Quantize(int32_t x, Range r, unsigned bits, bool* saturated) {
  if (!IsValid(r)) {
    return 0;
  }
  int64_t v = x;
  if (v < r.min || v > r.max) {
    if (saturated != nullptr) {
      *saturated = true;
    }
    v = v < r.min ? r.min : r.max;
  }
  // span < 2^32 and full scale < 2^16, so the product stays below 2^48: no int64 overflow.
  const int64_t span = int64_t{r.max} - r.min;
  const int64_t num = (v - r.min) * FullScale(bits);
  return static_cast<uint32_t>((num + span / 2) / span);
}

int32_t Dequantize(uint32_t raw, Range r, unsigned bits) {
  if (!IsValid(r)) {
    return r.min;
  }
  const int64_t full = FullScale(bits);
  const int64_t q = raw > static_cast<uint64_t>(full) ? full : static_cast<int64_t>(raw);
  const int64_t span = int64_t{r.max} - r.min;
  // Result lies in [min, max] by construction, so the narrowing cast is exact.
  return static_cast<int32_t>(r.min + (q * span + full / 2) / full);
}

}  // namespace felis::can

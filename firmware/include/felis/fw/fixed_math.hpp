// SPDX-License-Identifier: MIT
// Integer square root, inverse square root, atan2 and sin/cos for the fixed-point core.
// atan2 and sin/cos are CORDIC (Volder 1959; Walther 1971) on 32-bit integers with a table
// of atan(2^-i) in binary-angle units. Error bounds (checked against IEEE binary64 math over
// the whole domain by tests/firmware/fixed_math_test.cpp):
//   Isqrt64:      exact floor(sqrt(x)).
//   Sqrt<F>:      within 1 LSB of sqrt.
//   InvSqrtRaw:   within 1 LSB + 2^-29 relative of 1/sqrt (saturated at INT32_MAX).
//   Atan2:        within kAtan2MaxErrorLsb binary-angle LSB (2^-32 turn) of atan2.
//   SinCos:       within kSinCosMaxErrorLsb Q30 LSB of sin and cos.
#ifndef FELIS_FW_FIXED_MATH_HPP_
#define FELIS_FW_FIXED_MATH_HPP_

#include <cstdint>

#include "felis/fw/angle.hpp"
#include "felis/fw/fixed.hpp"

namespace felis::fw {

inline constexpr int64_t kAtan2MaxErrorLsb = 32;   // 32 / 2^32 turn = 2.7e-6 deg (measured 14)
inline constexpr int64_t kSinCosMaxErrorLsb = 32;  // 32 / 2^30 = 3.0e-8 (measured 18)

// floor(sqrt(x)), exact, for all x.
uint32_t Isqrt64(uint64_t x);

// sqrt(x) of a Q<F> value (negative input gives 0), rounded to nearest.
template <int F>
Q<F> Sqrt(Q<F> x) {
  if (x.raw() <= 0) return Q<F>::FromRaw(0);
  const uint64_t scaled = static_cast<uint64_t>(x.raw()) << F;  // (raw/2^F) * 2^(2F)
  const uint32_t r = Isqrt64(scaled);
  // Round: r or r + 1, whichever square is nearer (compare with (r + 0.5)^2).
  const uint64_t mid = uint64_t{r} * r + r;  // (r + 0.5)^2 - 0.25
  const uint32_t rounded = scaled > mid ? r + 1 : r;
  return Q<F>::FromRaw(static_cast<int32_t>(rounded > uint32_t{kQMax} ? uint32_t{kQMax} : rounded));
}

// 1 / sqrt(x / 2^frac_in) as a raw value with frac_out fraction bits, rounded, saturated to
// INT32_MAX (also for x == 0: never a division by zero).
int32_t InvSqrtRaw(uint64_t x, int frac_in, int frac_out);

template <int F>
Q<F> InvSqrt(Q<F> x) {
  if (x.raw() <= 0) return Q<F>::Max();
  return Q<F>::FromRaw(InvSqrtRaw(static_cast<uint64_t>(x.raw()), F, F));
}

// The angle of the vector (x, y), any common scale; (0, 0) gives 0.
BinaryAngle Atan2(int32_t y, int32_t x);

inline constexpr int kCordicIterations = 30;

// Atan2's vectoring CORDIC, resumable: after RunTo(n) the angle is that of n iterations, and
// the finished Atan2(y, x) (RunTo(kCordicIterations), the same bits) lies within
// bound_lsb() of it (mod 2^32). Lets a caller that only needs a quantized angle stop early
// when no bin edge is that close, and finish otherwise, without starting again.
class Atan2Cordic {
 public:
  Atan2Cordic(int32_t y, int32_t x);
  void RunTo(int iterations);  // continue up to `iterations` (<= kCordicIterations) in total
  BinaryAngle angle() const { return BinaryAngle::FromRaw(z_); }
  uint32_t bound_lsb() const;  // 0 once finished
  int iterations_done() const { return done_; }

 private:
  int32_t x_ = 0;
  int32_t y_ = 0;
  uint32_t z_ = 0;  // angle so far, including the 180 deg offset of a left-half-plane input
  int done_ = 0;
};

struct SinCosQ30 {
  Q30 sin;
  Q30 cos;
};
SinCosQ30 SinCos(BinaryAngle a);

// Scale the integer vector v (any common scale) to unit length in Q30. Returns false for
// the zero vector (out set to zero).
bool Normalize3(const int32_t v[3], Q30 out[3]);

}  // namespace felis::fw

#endif  // FELIS_FW_FIXED_MATH_HPP_

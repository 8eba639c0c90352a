// SPDX-License-Identifier: MIT
// Typed fixed point: Q<F> holds a signed 32-bit raw value meaning raw / 2^F. The format is
// part of the type, so mixing formats does not compile; conversions are explicit
// (Convert<G>()), products name their result format (Mul<G>()). Every operation that can
// overflow saturates to [INT32_MIN, INT32_MAX]; nothing relies on signed overflow (all wide
// arithmetic is done in int64_t with values proven to fit). Rounding is to nearest, ties
// away from zero, wherever bits are dropped.
#ifndef FELIS_FW_FIXED_HPP_
#define FELIS_FW_FIXED_HPP_

#include <cstdint>

namespace felis::fw {

inline constexpr int32_t kQMax = INT32_MAX;
inline constexpr int32_t kQMin = INT32_MIN;

// v limited to [lo, hi] (lo <= hi): the one clamp of the integer code (firmware, hal/canbus),
// usable above it too. Integer compares only, so the same bits on every target.
template <class T>
constexpr T Clamp(T v, T lo, T hi) {
  return v > hi ? hi : (v < lo ? lo : v);
}

// Clamp an int64 into int32 range.
constexpr int32_t SatToI32(int64_t v) {
  return static_cast<int32_t>(Clamp<int64_t>(v, kQMin, kQMax));
}

// v / 2^n rounded to nearest, ties away from zero; n in [0, 62]. Division-free and
// branch-free: for v < 0, -((-v + half) >> n) = ceil((v - half) / 2^n)
// = floor((v - half + 2^n - 1) / 2^n) = floor((v + half - 1) / 2^n), and v >> 63 is -1 for
// v < 0 (0 otherwise), so both signs are (v + half + (v >> 63)) >> n (arithmetic shift, as
// GCC and Clang define it). As before, v + half must not overflow int64.
constexpr int64_t RoundShiftRight(int64_t v, int n) {
  if (n <= 0) return v;
  const int64_t half = int64_t{1} << (n - 1);
  return (v + half + (v >> 63)) >> n;
}

// v * 2^n saturated to int32; n in [0, 31]. Done by multiplication: a left shift of a
// negative value is undefined in C++17.
constexpr int32_t SatShiftLeft(int64_t v, int n) {
  const int64_t limit = int64_t{1} << (62 - n);  // keep v * 2^n inside int64
  if (v >= limit) return kQMax;
  if (v <= -limit) return kQMin;
  return SatToI32(v * (int64_t{1} << n));
}

template <int F>
class Q {
  static_assert(F >= 0 && F <= 31, "Q<F>: F in [0, 31]");

 public:
  static constexpr int kFracBits = F;
  constexpr Q() = default;
  // Raw constructor is explicit and named so a plain integer never silently becomes a Q.
  static constexpr Q FromRaw(int32_t raw) { return Q(raw); }
  // An integer value n (saturated).
  static constexpr Q FromInt(int32_t n) { return Q(SatShiftLeft(n, F)); }
  // The rational num/den (den > 0), rounded to nearest and saturated; for constants.
  static constexpr Q FromRatio(int64_t num, int64_t den) {
    const int64_t scaled = num * (int64_t{1} << F);
    const int64_t q = (scaled >= 0 ? scaled + den / 2 : scaled - den / 2) / den;
    return Q(SatToI32(q));
  }
  static constexpr Q Max() { return Q(kQMax); }
  static constexpr Q Min() { return Q(kQMin); }

  constexpr int32_t raw() const { return raw_; }

  // Change format: more fraction bits saturate, fewer round to nearest.
  template <int G>
  constexpr Q<G> Convert() const {
    if constexpr (G >= F) {
      return Q<G>::FromRaw(SatShiftLeft(raw_, G - F));
    } else {
      return Q<G>::FromRaw(SatToI32(RoundShiftRight(raw_, F - G)));
    }
  }

  friend constexpr Q operator+(Q a, Q b) { return Q(SatToI32(int64_t{a.raw_} + int64_t{b.raw_})); }
  friend constexpr Q operator-(Q a, Q b) { return Q(SatToI32(int64_t{a.raw_} - int64_t{b.raw_})); }
  friend constexpr Q operator-(Q a) { return Q(SatToI32(-int64_t{a.raw_})); }
  constexpr Q& operator+=(Q b) { return *this = *this + b; }
  constexpr Q& operator-=(Q b) { return *this = *this - b; }
  friend constexpr bool operator==(Q a, Q b) { return a.raw_ == b.raw_; }
  friend constexpr bool operator!=(Q a, Q b) { return a.raw_ != b.raw_; }
  friend constexpr bool operator<(Q a, Q b) { return a.raw_ < b.raw_; }
  friend constexpr bool operator>(Q a, Q b) { return a.raw_ > b.raw_; }
  friend constexpr bool operator<=(Q a, Q b) { return a.raw_ <= b.raw_; }
  friend constexpr bool operator>=(Q a, Q b) { return a.raw_ >= b.raw_; }

  // Multiply by 2^n (n >= 0) saturated, or divide by 2^-n rounded (n < 0).
  constexpr Q Shift(int n) const {
    return n >= 0 ? Q(SatShiftLeft(raw_, n)) : Q(SatToI32(RoundShiftRight(raw_, -n)));
  }
  // Multiply by a plain integer, saturated.
  constexpr Q Scale(int32_t k) const { return Q(SatToI32(int64_t{raw_} * k)); }

 private:
  constexpr explicit Q(int32_t raw) : raw_(raw) {}
  int32_t raw_ = 0;
};

// Product of two fixed-point values in the format the caller names, rounded and saturated.
// Exact up to the final rounding (the int64 product of two int32 cannot overflow).
template <int G, int FA, int FB>
constexpr Q<G> Mul(Q<FA> a, Q<FB> b) {
  const int64_t p = int64_t{a.raw()} * int64_t{b.raw()};
  constexpr int kDrop = FA + FB - G;
  if constexpr (kDrop >= 0) {
    return Q<G>::FromRaw(SatToI32(RoundShiftRight(p, kDrop)));
  } else {
    // Only reached for G > FA + FB; the product fits 62 bits, so shift with saturation.
    static_assert(-kDrop <= 31, "Mul: result format too fine");
    const int64_t limit = int64_t{1} << (62 + kDrop);
    if (p >= limit) return Q<G>::Max();
    if (p <= -limit) return Q<G>::Min();
    return Q<G>::FromRaw(SatToI32(p * (int64_t{1} << -kDrop)));
  }
}

// Same-format product (the common case): Mul<F>(a, b).
template <int F>
constexpr Q<F> operator*(Q<F> a, Q<F> b) {
  return Mul<F>(a, b);
}

// The formats the core uses, by meaning.
using Q16 = Q<16>;  // Q15.16: rates in rad/s, gains, general values
using Q20 = Q<20>;  // Q11.20: estimator body rates in rad/s
using Q30 = Q<30>;  // Q1.30: unit quaternions, unit vectors, sin/cos

}  // namespace felis::fw

#endif  // FELIS_FW_FIXED_HPP_

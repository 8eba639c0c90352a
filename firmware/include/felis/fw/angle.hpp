// SPDX-License-Identifier: MIT
// Binary angles: a full turn is 2^32, so +-180 deg wraps for free in unsigned arithmetic.
// The raw value is kept unsigned (wrap-around is defined); Signed() gives the angle in
// [-2^31, 2^31) = [-180, 180) deg without implementation-defined conversions.
#ifndef FELIS_FW_ANGLE_HPP_
#define FELIS_FW_ANGLE_HPP_

#include <cstdint>

namespace felis::fw {

class BinaryAngle {
 public:
  constexpr BinaryAngle() = default;
  static constexpr BinaryAngle FromRaw(uint32_t raw) { return BinaryAngle(raw); }
  // From a signed turn fraction: s / 2^32 turns, s in [-2^31, 2^31).
  static constexpr BinaryAngle FromSigned(int32_t s) {
    return BinaryAngle(s >= 0 ? static_cast<uint32_t>(s)
                              : ~static_cast<uint32_t>(-(int64_t{s} + 1)));
  }
  // Whole degrees (exact only for multiples of 45; for constants and tests).
  static constexpr BinaryAngle FromDegrees(int32_t deg) {
    const int64_t turns_q32 = int64_t{deg} * (int64_t{1} << 32) / 360;
    return BinaryAngle(static_cast<uint32_t>(static_cast<uint64_t>(turns_q32) & 0xFFFFFFFFu));
  }

  constexpr uint32_t raw() const { return raw_; }
  // The angle in [-2^31, 2^31): [-180, 180) deg.
  constexpr int32_t Signed() const {
    return raw_ < 0x80000000u ? static_cast<int32_t>(raw_)
                              : static_cast<int32_t>(-int64_t{~raw_} - 1);
  }
  // Half the angle taken in [-180, 180): result in [-90, 90) deg.
  constexpr BinaryAngle HalfSigned() const { return FromSigned(Signed() / 2); }

  friend constexpr BinaryAngle operator+(BinaryAngle a, BinaryAngle b) {
    return BinaryAngle(a.raw_ + b.raw_);
  }
  friend constexpr BinaryAngle operator-(BinaryAngle a, BinaryAngle b) {
    return BinaryAngle(a.raw_ - b.raw_);
  }
  friend constexpr BinaryAngle operator-(BinaryAngle a) { return BinaryAngle(0u - a.raw_); }
  friend constexpr bool operator==(BinaryAngle a, BinaryAngle b) { return a.raw_ == b.raw_; }
  friend constexpr bool operator!=(BinaryAngle a, BinaryAngle b) { return a.raw_ != b.raw_; }

 private:
  constexpr explicit BinaryAngle(uint32_t raw) : raw_(raw) {}
  uint32_t raw_ = 0;
};

}  // namespace felis::fw

#endif  // FELIS_FW_ANGLE_HPP_

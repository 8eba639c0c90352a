// SPDX-License-Identifier: MIT
#include "felis/fw/state.hpp"

namespace felis::fw {

uint16_t QuantizeDim(const StateDim& d, int32_t value) {
  if (d.bins <= 1 || d.width == 0) return 0;
  if (d.wrap) {
    // Offset from lo modulo 2^32 (unsigned arithmetic wraps by definition).
    const uint32_t off = static_cast<uint32_t>(value) - static_cast<uint32_t>(d.lo);
    return static_cast<uint16_t>((off / d.width) % d.bins);
  }
  const int64_t off = int64_t{value} - int64_t{d.lo};
  if (off < 0) return 0;
  // 0 <= off < 2^32: a 32-bit division (one UDIV on Cortex-M, not a 64-bit library call).
  const uint32_t bin = static_cast<uint32_t>(off) / d.width;
  return static_cast<uint16_t>(bin >= d.bins ? d.bins - 1u : bin);
}

uint32_t StateIndex(const StateSpace& s, const FeatureVector& f) {
  uint32_t index = 0;
  for (int i = 0; i < s.num_dims && i < kMaxStateDims; ++i) {
    const StateDim& d = s.dim[i];
    index = index * d.bins + QuantizeDim(d, f.Get(d.feature));
  }
  return index;
}

uint32_t NumStates(const StateSpace& s) {
  if (s.num_dims == 0 || s.num_dims > kMaxStateDims) return 0;
  uint64_t n = 1;
  for (int i = 0; i < s.num_dims; ++i) {
    const StateDim& d = s.dim[i];
    const int feature = static_cast<int>(d.feature);
    if (d.bins == 0 || d.width == 0 || feature < 1 || feature >= kNumFeatures) return 0;
    if (d.wrap && uint64_t{d.bins} * d.width != (uint64_t{1} << 32)) return 0;
    n *= d.bins;
    if (n > kMaxStates) return 0;
  }
  return static_cast<uint32_t>(n);
}

StateSpace PaperStateSpace() {
  StateSpace s;
  s.num_dims = 2;
  const Feature features[2] = {Feature::kPsi, Feature::kTheta};
  for (int i = 0; i < 2; ++i) {
    s.dim[i].feature = features[i];
    s.dim[i].wrap = true;
    s.dim[i].bins = 32;
    s.dim[i].lo = INT32_MIN;    // -180 deg
    s.dim[i].width = 1u << 27;  // 11.25 deg
  }
  return s;
}

}  // namespace felis::fw

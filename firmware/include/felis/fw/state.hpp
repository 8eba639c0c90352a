// SPDX-License-Identifier: MIT
// The policy's state: N quantized dimensions, each reading one feature of the robot. The
// paper's state (Sec. II-C) is psi x theta, 32 x 32 bins over [-180, 180) deg; extended
// states (joint angles, body rates, the decision count) add dimensions with the same code. A Q-table
// carries its StateSpace in its header, so the table says what it was trained on.
#ifndef FELIS_FW_STATE_HPP_
#define FELIS_FW_STATE_HPP_

#include <cstdint>

namespace felis::fw {

// What a state dimension measures, and the raw unit of its value:
// angles are binary angles as int32 (2^32 per turn), rates are Q16 rad/s.
enum class Feature : uint8_t {
  kPsi = 1,         // front body roll (posture.hpp)
  kTheta = 2,       // long axis pitch
  kJoint1 = 3,      // servo 1 measured angle
  kJoint2 = 4,      // servo 2 measured angle
  kRollRate = 5,    // front body rate about body x, rad/s Q16
  kPitchRate = 6,   // about body y
  kYawRate = 7,     // about body z
  kJoint1Rate = 8,  // servo 1 measured velocity, rad/s Q16
  kJoint2Rate = 9,
  kDecision = 10,  // policy decisions since release: 0 at the first (time left in the fall)
};
inline constexpr int kNumFeatures = 11;  // indexable by Feature value (0 unused)

struct FeatureVector {
  int32_t value[kNumFeatures] = {};
  void Set(Feature f, int32_t v) { value[static_cast<int>(f)] = v; }
  int32_t Get(Feature f) const { return value[static_cast<int>(f)]; }
};

// Bin i covers [lo + i * width, lo + (i + 1) * width). A wrapping dimension (angles) takes
// the value modulo 2^32 first, so bins * width == 2^32 covers the whole circle and +-180
// deg are the same bin edge; a non-wrapping one clamps into the first and last bins.
struct StateDim {
  Feature feature = Feature::kPsi;
  bool wrap = false;
  uint16_t bins = 1;
  int32_t lo = 0;
  uint32_t width = 1;
};

inline constexpr int kMaxStateDims = 8;
inline constexpr uint32_t kMaxStates = 1u << 20;

struct StateSpace {
  uint8_t num_dims = 0;
  StateDim dim[kMaxStateDims];
};

// Bin of one value; always < d.bins for a valid dimension.
uint16_t QuantizeDim(const StateDim& d, int32_t value);

// Row-major index: dim 0 varies slowest. index = ((i0 * n1 + i1) * n2 + i2) ...
uint32_t StateIndex(const StateSpace& s, const FeatureVector& f);

// Product of the bins, or 0 if the space is invalid (no dims, too many, a zero bin count or
// width, an unknown feature, more than kMaxStates states, or a wrapping dimension whose
// bins do not tile the circle exactly).
uint32_t NumStates(const StateSpace& s);

// The paper's space: psi then theta, each 32 bins over [-180, 180) deg, wrapping.
StateSpace PaperStateSpace();

}  // namespace felis::fw

#endif  // FELIS_FW_STATE_HPP_

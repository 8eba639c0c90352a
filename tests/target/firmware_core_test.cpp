// SPDX-License-Identifier: MIT
// The firmware core's building blocks, cross-compiled and run on the target CPU: the same
// sources the host tests check, here against values known exactly in advance (so a
// compiler or ABI difference on Cortex-M, e.g. 32-bit long, shows up as a failure).
#include <cstdint>

#include "felis/fw/fixed.hpp"
#include "felis/fw/fixed_math.hpp"
#include "felis/fw/qtable.hpp"
#include "felis/fw/state.hpp"
#include "target_check.hpp"

namespace fw = felis::fw;

namespace {

int64_t AngleDiff(fw::BinaryAngle a, uint32_t expected_raw) {
  const int64_t d = (a - fw::BinaryAngle::FromRaw(expected_raw)).Signed();
  return d < 0 ? -d : d;
}

int64_t Abs(int64_t v) {
  return v < 0 ? -v : v;
}

void FixedPoint(felis::target::Checker& c) {
  const fw::Q16 max = fw::Q16::Max();
  const fw::Q16 one_lsb = fw::Q16::FromRaw(1);
  c.ExpectEq((max + one_lsb).raw(), INT32_MAX, "Q16 add saturates high");
  c.ExpectEq((fw::Q16::Min() - one_lsb).raw(), INT32_MIN, "Q16 sub saturates low");
  c.ExpectEq((-fw::Q16::Min()).raw(), INT32_MAX, "Q16 negate of min saturates");
  c.ExpectEq(fw::Mul<16>(fw::Q16::FromInt(3), fw::Q16::FromInt(-7)).raw(), -21 * 65536,
             "Q16 multiply exact");
  c.ExpectEq(fw::Mul<16>(fw::Q16::FromInt(30000), fw::Q16::FromInt(30000)).raw(), INT32_MAX,
             "Q16 multiply saturates");
  c.ExpectEq(fw::Q16::FromRaw(3).Convert<15>().raw(), 2, "Q16->Q15 rounds 1.5 away from 0");
  c.ExpectEq(fw::Q16::FromRaw(-3).Convert<15>().raw(), -2, "Q16->Q15 rounds -1.5 away from 0");
  c.ExpectEq(fw::Q16::FromInt(1 << 15).Convert<17>().raw(), INT32_MAX, "Q16->Q17 saturates");
}

void Math(felis::target::Checker& c) {
  c.ExpectEq(fw::Isqrt64(0), 0, "isqrt 0");
  c.ExpectEq(fw::Isqrt64(uint64_t{4294967295u} * 4294967295u), 4294967295, "isqrt (2^32-1)^2");
  c.ExpectEq(fw::Isqrt64(uint64_t{4294967295u} * 4294967295u - 1u), 4294967294,
             "isqrt (2^32-1)^2 - 1");
  c.ExpectEq(fw::Isqrt64(UINT64_MAX), 4294967295, "isqrt 2^64-1");
  c.ExpectEq(fw::Isqrt64(1000000007ull * 1000000007ull), 1000000007, "isqrt of a square");
  c.ExpectEq(fw::Sqrt(fw::Q16::FromInt(2)).raw(), 92682, "sqrt 2 in Q16 (1.41421 * 65536)");

  const int64_t bound = fw::kAtan2MaxErrorLsb;
  c.Expect(AngleDiff(fw::Atan2(0, 1000), 0u) <= bound, "atan2(0, +x) = 0");
  c.Expect(AngleDiff(fw::Atan2(1000, 0), 0x40000000u) <= bound, "atan2(+y, 0) = 90 deg");
  c.Expect(AngleDiff(fw::Atan2(0, -1000), 0x80000000u) <= bound, "atan2(0, -x) = 180 deg");
  c.Expect(AngleDiff(fw::Atan2(-1000, 0), 0xC0000000u) <= bound, "atan2(-y, 0) = -90 deg");
  c.Expect(AngleDiff(fw::Atan2(-77, -77), 0xA0000000u) <= bound, "atan2(-1, -1) = -135 deg");
  c.Expect(AngleDiff(fw::Atan2(INT32_MAX, INT32_MAX), 0x20000000u) <= bound,
           "atan2 at full scale = 45 deg");
  c.ExpectEq(fw::Atan2(0, 0).raw(), 0, "atan2(0, 0) = 0");

  const int64_t sc_bound = fw::kSinCosMaxErrorLsb;
  const fw::SinCosQ30 s30 = fw::SinCos(fw::BinaryAngle::FromRaw(0x15555555u));  // 30 deg
  c.Expect(Abs(int64_t{s30.sin.raw()} - (1 << 29)) <= sc_bound + 1, "sin 30 deg = 0.5");
  const fw::SinCosQ30 s90 = fw::SinCos(fw::BinaryAngle::FromRaw(0x40000000u));
  c.Expect(Abs(int64_t{s90.sin.raw()} - (1 << 30)) <= sc_bound && Abs(s90.cos.raw()) <= sc_bound,
           "sin, cos 90 deg = 1, 0");
  const fw::SinCosQ30 s180 = fw::SinCos(fw::BinaryAngle::FromRaw(0x80000000u));
  c.Expect(Abs(int64_t{s180.cos.raw()} + (1 << 30)) <= sc_bound && Abs(s180.sin.raw()) <= sc_bound,
           "sin, cos 180 deg = 0, -1");
  const int32_t zero[3] = {0, 0, 0};
  fw::Q30 unit[3];
  c.Expect(!fw::Normalize3(zero, unit) && unit[0].raw() == 0, "normalize zero vector refused");
  const int32_t v[3] = {0, -3, 4};  // |v| = 5
  c.Expect(fw::Normalize3(v, unit) && Abs(unit[1].raw() + 644245094) <= 2 &&
               Abs(unit[2].raw() - 858993459) <= 2,
           "normalize (0, -3, 4) = (0, -0.6, 0.8)");
}

void State(felis::target::Checker& c) {
  const fw::StateSpace space = fw::PaperStateSpace();
  c.ExpectEq(fw::NumStates(space), 1024, "paper space has 1024 states");
  fw::FeatureVector f;
  c.ExpectEq(fw::StateIndex(space, f), 16 * 32 + 16, "upright (0, 0) is state 528");
  f.Set(fw::Feature::kPsi, INT32_MIN);  // -180 deg = +180 deg
  c.ExpectEq(fw::StateIndex(space, f), 0 * 32 + 16, "psi -180 deg in bin 0");
  f.Set(fw::Feature::kPsi, INT32_MIN + 0x08000000 - 1);  // just below -168.75 deg
  c.ExpectEq(fw::StateIndex(space, f), 0 * 32 + 16, "psi bin 0 upper edge");
  f.Set(fw::Feature::kPsi, INT32_MAX);      // just below +180 deg
  f.Set(fw::Feature::kTheta, -0x08000000);  // -11.25 deg: first value of bin 15
  c.ExpectEq(fw::StateIndex(space, f), 31 * 32 + 15, "psi 179.99 bin 31, theta -11.25 bin 15");
}

// A small table, written and parsed on the target; every single-byte corruption refused.
uint8_t g_table[512];
size_t g_table_bytes = 0;
int16_t g_values[4 * 25];

void Table(felis::target::Checker& c) {
  fw::QTableSpec spec;
  spec.space.num_dims = 1;
  spec.space.dim[0] = fw::StateDim{fw::Feature::kPsi, true, 4, INT32_MIN, 0x40000000u};
  spec.value_type = fw::kValueInt16;
  spec.num_levels = 5;
  for (int s = 0; s < fw::kNumServos; ++s) {
    for (int l = 0; l < 5; ++l) spec.levels_ba[s][l] = (l - 2) * 0x20000000;  // 45 deg steps
  }
  for (int i = 0; i < 100; ++i) g_values[i] = static_cast<int16_t>((i * 37) % 101 - 50);
  g_values[2 * 25 + 7] = 900;  // state 2: action 7 wins...
  g_values[2 * 25 + 3] = 900;  // ...unless a tie, which goes to the lower index: 3
  const size_t n = fw::WriteQTable(spec, g_values, 100, g_table, sizeof g_table);
  g_table_bytes = n;
  c.ExpectEq(static_cast<int64_t>(n), 24 + 12 + 4 * 2 * 5 + 2 * 100 + 4, "table size");
  fw::QTable t;
  c.Expect(fw::ParseQTable(g_table, n, &t) == fw::QTableError::kOk, "written table parses");
  c.ExpectEq(fw::QValue(t, 3, 24), g_values[3 * 25 + 24], "value round trip");
  c.ExpectEq(fw::ArgmaxAction(t, 2), 3, "argmax tie goes to the lowest action");
  c.ExpectEq(fw::ActionTarget(t, 3, 1).Signed(), 0x20000000, "action 3 = levels (0, 3)");
  bool all_refused = true;
  for (size_t i = 0; i < n; ++i) {
    for (uint8_t flip = 1; flip != 0; flip = static_cast<uint8_t>(flip << 1)) {
      g_table[i] ^= flip;
      all_refused = all_refused && fw::ParseQTable(g_table, n, &t) != fw::QTableError::kOk;
      g_table[i] ^= flip;
    }
  }
  c.Expect(all_refused, "every single-bit corruption refused");
  c.Expect(fw::ParseQTable(g_table, n - 1, &t) != fw::QTableError::kOk, "truncation refused");
}

// The deployable form (one action per state) of Table's table, written and parsed on the
// target. Its CRC-32 is the one the host computes for the same table (tests/firmware/
// qtable_test.cpp, TargetTestTableHasTheTargetsBytes): the same bytes on both.
constexpr uint32_t kDeployableCrc = 0x2144DF1Cu;
uint8_t g_deployable[128];

void DeployableTable(felis::target::Checker& c) {
  fw::QTable q, t;
  c.Expect(fw::ParseQTable(g_table, g_table_bytes, &q) == fw::QTableError::kOk,
           "source table parses");
  const size_t n = fw::WriteActionTable(q, g_deployable, sizeof g_deployable);
  c.ExpectEq(static_cast<int64_t>(n), 24 + 12 + 4 * 2 * 5 + 4 + 4, "deployable size");
  c.ExpectEq(fw::WriteActionTable(q, g_deployable, n - 1), 0, "too small a buffer refused");
  c.ExpectEq(fw::Crc32(g_deployable, n), kDeployableCrc, "deployable bytes as on the host");
  c.Expect(fw::ParseQTable(g_deployable, n, &t) == fw::QTableError::kOk, "deployable parses");
  c.ExpectEq(t.value_type, fw::kValueAction, "value type action index");
  bool same = true;
  for (uint32_t s = 0; s < 4; ++s) same = same && fw::ArgmaxAction(t, s) == fw::ArgmaxAction(q, s);
  c.Expect(same, "deployable argmax equals the Q values' at every state");
  c.ExpectEq(fw::ArgmaxAction(t, 2), 3, "stored tie-break: the lowest action");
  c.ExpectEq(fw::QValue(t, 2, 3), 1, "QValue 1 at the stored action");
  c.ExpectEq(fw::QValue(t, 2, 7), 0, "QValue 0 elsewhere");
  bool all_refused = true;
  for (size_t i = 0; i < n; ++i) {
    for (uint8_t flip = 1; flip != 0; flip = static_cast<uint8_t>(flip << 1)) {
      g_deployable[i] ^= flip;
      all_refused = all_refused && fw::ParseQTable(g_deployable, n, &t) != fw::QTableError::kOk;
      g_deployable[i] ^= flip;
    }
  }
  c.Expect(all_refused, "every single-bit corruption of the deployable form refused");
  // Action 25 of 25 in state 1, CRC re-sealed: only the range check can refuse it.
  constexpr size_t kValuesAt = 24 + 12 + 4 * 2 * 5;
  g_deployable[kValuesAt + 1] = 25;
  const uint32_t crc = fw::Crc32(g_deployable, n - 4);
  for (int k = 0; k < 4; ++k) g_deployable[n - 4 + k] = static_cast<uint8_t>(crc >> (8 * k));
  c.Expect(fw::ParseQTable(g_deployable, n, &t) == fw::QTableError::kBadAction,
           "out-of-range action with a valid CRC refused");
}

}  // namespace

int main() {
  felis::target::Checker check("firmware_core");
  FixedPoint(check);
  Math(check);
  State(check);
  Table(check);
  DeployableTable(check);
  return check.Finish();
}

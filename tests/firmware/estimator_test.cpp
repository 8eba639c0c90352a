// SPDX-License-Identifier: MIT
// The attitude estimator: synthetic cases with known answers, degenerate inputs, and the
// plant's recorded falls against the double-precision reference filter and the truth.
#include "felis/fw/estimator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "felis/fw/controller.hpp"
#include "felis/fw/posture.hpp"
#include "reference_filter.hpp"
#include "synthetic_table.hpp"
#include "trace.hpp"

namespace felis::fw {
namespace {

using test::AngleBetweenDeg;
using test::Quatd;
using test::ToDouble;

constexpr double kPi = 3.14159265358979323846;

ImuSample Sample(const int16_t g[3], const int16_t a[3], uint32_t t_us) {
  ImuSample s;
  for (int i = 0; i < 3; ++i) {
    s.gyro_raw[i] = g[i];
    s.accel_raw[i] = a[i];
  }
  s.timestamp_us = t_us;
  return s;
}

double QuatNorm(const Quat& q) {
  const Quatd d = ToDouble(q);
  return std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2] + d[3] * d[3]);
}

TEST(EstimatorTest, FirstTrustedSampleSetsRollAndPitch) {
  // Upside down at g/4: the accelerometer reads -512 counts on z (specific force is up,
  // which is the body's -z when upside down).
  for (const auto& c : {std::array<int, 3>{0, 0, -512}, {0, 512, 0}, {256, 0, 443}}) {
    Estimator e(DefaultEstimatorConfig());
    const int16_t g[3] = {0, 0, 0};
    const int16_t a[3] = {static_cast<int16_t>(c[0]), static_cast<int16_t>(c[1]),
                          static_cast<int16_t>(c[2])};
    const ImuSample s = Sample(g, a, 0);
    e.Update(s, Summarize(s), 0, true);
    ASSERT_TRUE(e.initialized());
    const Posture p = PostureFromQuat(e.attitude());
    const double psi = p.psi.Signed() * 360.0 / 4294967296.0;
    const double theta = p.theta.Signed() * 360.0 / 4294967296.0;
    const double psi_ref = std::atan2(c[1], c[2]) * 180 / kPi;
    const double theta_ref = std::atan2(c[0], std::hypot(c[1], c[2])) * 180 / kPi;
    EXPECT_NEAR(std::remainder(psi - psi_ref, 360.0), 0.0, 1e-5) << c[0] << c[1] << c[2];
    EXPECT_NEAR(theta, theta_ref, 1e-5);
  }
}

TEST(EstimatorTest, GyroIntegrationOfAKnownRotation) {
  // 500 dps (8200 counts) about body x for 360 samples = 180 deg, accelerometer gated off.
  Estimator e(DefaultEstimatorConfig());
  const int16_t g[3] = {8200, 0, 0};
  const int16_t a[3] = {0, 0, 0};
  for (int i = 0; i < 360; ++i) {
    const ImuSample s = Sample(g, a, static_cast<uint32_t>(i) * 1000);
    e.Update(s, Summarize(s), 1, false);
  }
  const double angle = 8200 / 16.4 * 0.360;  // 180 deg exactly
  const Quatd ref{std::cos(angle / 2 * kPi / 180), std::sin(angle / 2 * kPi / 180), 0, 0};
  EXPECT_LT(AngleBetweenDeg(ToDouble(e.attitude()), ref), 1e-4);
  EXPECT_NEAR(QuatNorm(e.attitude()), 1.0, 1e-8);
  EXPECT_FALSE(e.accel_used());
}

TEST(EstimatorTest, DroppedSamplesIntegrateTheElapsedPeriods) {
  Estimator a(DefaultEstimatorConfig()), b(DefaultEstimatorConfig());
  const int16_t g[3] = {0, 1640, 0};  // 100 dps about y
  const int16_t z[3] = {0, 0, 0};
  for (int i = 0; i < 100; ++i) {
    const ImuSample s = Sample(g, z, static_cast<uint32_t>(i) * 1000);
    a.Update(s, Summarize(s), 1, false);
    if (i % 4 == 3) b.Update(s, Summarize(s), 4, false);  // three of four samples lost
  }
  EXPECT_LT(AngleBetweenDeg(ToDouble(a.attitude()), ToDouble(b.attitude())), 1e-3);
}

TEST(EstimatorTest, ZeroAndSaturatedInputsGiveDefinedOutput) {
  Estimator e(DefaultEstimatorConfig());
  const int16_t g0[3] = {0, 0, 0};
  const int16_t a0[3] = {0, 0, 0};
  ImuSample s = Sample(g0, a0, 0);
  e.Update(s, Summarize(s), 1, true);  // zero accel while allowed: gated, no division
  EXPECT_FALSE(e.initialized());
  EXPECT_FALSE(e.accel_used());
  EXPECT_NEAR(QuatNorm(e.attitude()), 1.0, 1e-8);
  const int16_t gs[3] = {INT16_MAX, INT16_MIN, INT16_MAX};
  const int16_t as[3] = {INT16_MIN, INT16_MAX, INT16_MIN};
  for (int i = 0; i < 2000; ++i) {
    s = Sample(gs, as, static_cast<uint32_t>(i) * 1000);
    e.Update(s, Summarize(s), i % 20 == 0 ? 16 : 1, true);
    ASSERT_TRUE(e.gyro_saturated());
    ASSERT_FALSE(e.accel_used());  // saturated accel is never trusted
    ASSERT_NEAR(QuatNorm(e.attitude()), 1.0, 1e-7);
  }
  EXPECT_TRUE(Summarize(s).saturated);
  // A huge elapsed time is clamped, not overflowed.
  e.Update(s, Summarize(s), 0xFFFFFFFFu, false);
  EXPECT_NEAR(QuatNorm(e.attitude()), 1.0, 1e-7);
}

TEST(EstimatorTest, AccelCorrectsATiltedEstimateWhileHeld) {
  // Start from a wrong attitude (initialised on one sample), then hold level: the Mahony
  // gain (2 /s) pulls the estimate to the accelerometer's roll with time constant 0.5 s.
  Estimator e(DefaultEstimatorConfig());
  const int16_t g[3] = {0, 0, 0};
  const int16_t tilted[3] = {0, 256, 443};  // 30 deg roll
  const int16_t level[3] = {0, 0, 512};
  ImuSample s = Sample(g, tilted, 0);
  e.Update(s, Summarize(s), 0, true);
  for (int i = 1; i <= 3000; ++i) {
    s = Sample(g, level, static_cast<uint32_t>(i) * 1000);
    e.Update(s, Summarize(s), 1, true);
  }
  const Posture p = PostureFromQuat(e.attitude());
  EXPECT_NEAR(p.psi.Signed() * 360.0 / 4294967296.0, 0.0, 30.0 * std::exp(-6.0) * 1.5);
}

TEST(EstimatorTest, BiasIsCalibratedWhileHeldStill) {
  Estimator e(DefaultEstimatorConfig());
  const int16_t g[3] = {8, -5, 3};  // 0.49, -0.30, 0.18 dps bias
  const int16_t a[3] = {0, 0, 512};
  for (int i = 0; i < 64; ++i) {
    const ImuSample s = Sample(g, a, static_cast<uint32_t>(i) * 1000);
    e.Update(s, Summarize(s), 1, true);
  }
  ASSERT_TRUE(e.bias_calibrated());
  EXPECT_EQ(e.bias_counts_q8()[0], 8 * 256);
  EXPECT_EQ(e.bias_counts_q8()[1], -5 * 256);
  EXPECT_EQ(e.bias_counts_q8()[2], 3 * 256);
  // Now the same reading integrates to nothing.
  const Quat before = e.attitude();
  for (int i = 0; i < 1000; ++i) {
    const ImuSample s = Sample(g, a, static_cast<uint32_t>(64 + i) * 1000);
    e.Update(s, Summarize(s), 1, false);
  }
  EXPECT_LT(AngleBetweenDeg(ToDouble(before), ToDouble(e.attitude())), 1e-4);
}

struct FallStats {
  double max_ref_err_deg = 0;    // fixed vs double reference, attitude
  double max_ref_psi_theta = 0;  // fixed vs double reference, psi/theta (away from gimbal)
  double max_truth_err_deg = 0;  // fixed vs the plant's true front attitude, in flight
  int release_tick = -1, impact_tick = -1, first_falling = -1, first_landed = -1;
  int first_flight = -1;  // first row whose IMU reading is taken in free fall
};

FallStats FlyTrace(const std::string& file) {
  const auto rows = test::ReadTrace(test::DataPath(file));
  const auto table = test::ConstantPaperTable(12);
  Controller c(DefaultControllerConfig());
  EXPECT_EQ(c.Start(table.data(), table.size()), QTableError::kOk);
  test::ReferenceFilter ref(DefaultEstimatorConfig());
  FallStats st;
  st.first_falling = test::FirstRow(rows, "falling");
  st.first_landed = test::FirstRow(rows, "landed");
  // The release instant is the end of the hold (drop.hold_s = 0.3 s when the traces were
  // recorded); the first in-flight IMU reading is the first row after it.
  for (size_t i = 0; i < rows.size() && st.first_flight < 0; ++i) {
    if (rows[i].phase == "falling" && rows[i].t_s > 0.3 + 1e-9)
      st.first_flight = static_cast<int>(i);
  }
  uint32_t prev_us = 0;

  for (size_t i = 0; i < rows.size(); ++i) {
    const TickInputs in = test::ToInputs(rows[i]);
    const bool allowed = c.phase() == Phase::kHeld || c.phase() == Phase::kLanded;
    // Elapsed IMU periods from the timestamps, rounded, as the controller counts them (the
    // plant's last row is the contact instant, a fraction of a period after the previous).
    const unsigned periods = i == 0 ? 1 : (in.imu.timestamp_us - prev_us + 500) / 1000;
    prev_us = in.imu.timestamp_us;
    ref.Update(in.imu, periods, allowed);

    const TickOutputs out = c.Step(in);
    EXPECT_NE(out.telemetry.phase, Phase::kFault) << i;
    const Quatd qf = ToDouble(c.estimator().attitude());
    if (c.estimator().initialized()) {
      st.max_ref_err_deg = std::fmax(st.max_ref_err_deg, AngleBetweenDeg(qf, ref.q()));
      double psi_f, th_f, psi_r, th_r;
      test::PsiThetaDeg(qf, &psi_f, &th_f);
      test::PsiThetaDeg(ref.q(), &psi_r, &th_r);
      if (std::fabs(th_r) < 80) {
        st.max_ref_psi_theta = std::fmax(
            st.max_ref_psi_theta,
            std::fmax(std::fabs(std::remainder(psi_f - psi_r, 360.0)), std::fabs(th_f - th_r)));
      }
    }
    if (rows[i].phase == "falling") {
      st.max_truth_err_deg = std::fmax(
          st.max_truth_err_deg, AngleBetweenDeg(qf, Quatd{rows[i].q_front[0], rows[i].q_front[1],
                                                          rows[i].q_front[2], rows[i].q_front[3]}));
    }
    if (st.release_tick < 0 && c.phase() == Phase::kFalling) st.release_tick = static_cast<int>(i);
    if (st.impact_tick < 0 && c.phase() == Phase::kLanded) st.impact_tick = static_cast<int>(i);
  }
  std::printf("%s: vs reference %.2e deg (psi/theta %.2e), vs truth in flight %.3f deg\n",
              file.c_str(), st.max_ref_err_deg, st.max_ref_psi_theta, st.max_truth_err_deg);
  return st;
}

// Stated bounds: fixed vs double reference 0.001 deg over the whole fall (the aim was 0.1);
// vs the plant's truth 2 deg (the accelerometer bias of up to 20 mg against g/4 and the
// gyro noise make the truth error physical, not arithmetic; measured about 0.8 deg).
constexpr double kRefBoundDeg = 1e-3;
constexpr double kTruthBoundDeg = 2.0;

class FallTraceTest : public ::testing::TestWithParam<const char*> {};

TEST_P(FallTraceTest, FixedPointTracksTheReferenceAndTheTruth) {
  const FallStats st = FlyTrace(GetParam());
  EXPECT_LT(st.max_ref_err_deg, kRefBoundDeg);
  EXPECT_LT(st.max_ref_psi_theta, kRefBoundDeg);
  EXPECT_LT(st.max_truth_err_deg, kTruthBoundDeg);
}

TEST_P(FallTraceTest, ReleaseAndImpactAtTheRightSample) {
  const FallStats st = FlyTrace(GetParam());
  ASSERT_GT(st.first_falling, 0);
  ASSERT_GT(st.first_landed, st.first_falling);
  ASSERT_GE(st.first_flight, st.first_falling);
  // The detector wants 3 free-fall readings in a row: the third in-flight row.
  EXPECT_EQ(st.release_tick, st.first_flight + 2);
  EXPECT_EQ(st.impact_tick, st.first_landed);
}

std::string TraceName(const ::testing::TestParamInfo<const char*>& p) {
  const std::string file = p.param;
  return file.substr(0, file.find('.'));  // fall_180.csv -> fall_180
}

INSTANTIATE_TEST_SUITE_P(Plant, FallTraceTest, ::testing::Values("fall_180.csv", "fall_90.csv"),
                         TraceName);

}  // namespace
}  // namespace felis::fw

// SPDX-License-Identifier: MIT
#include "felis/sim/mujoco/replay.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace felis::sim {

JointReference InterpolateJoints(const std::vector<JointSample>& s, double t_s, size_t* hint) {
  t_s = std::clamp(t_s, s.front().time_s, s.back().time_s);
  size_t k = std::min(*hint, s.size() - 2);
  while (k > 0 && s[k].time_s > t_s) --k;
  while (k + 2 < s.size() && s[k + 1].time_s <= t_s) ++k;
  *hint = k;
  const JointSample &a = s[k], &b = s[k + 1];
  const double h = b.time_s - a.time_s;
  const double u = (t_s - a.time_s) / h;  // h > 0: MujocoReplay checks the sample times
  // Cubic Hermite basis (value and derivative at both ends).
  const double h00 = (1 + 2 * u) * (1 - u) * (1 - u), h10 = u * (1 - u) * (1 - u);
  const double h01 = u * u * (3 - 2 * u), h11 = u * u * (u - 1);
  const double d00 = 6 * u * (u - 1), d10 = (1 - u) * (1 - 3 * u);
  const double d01 = -d00, d11 = u * (3 * u - 2);
  const double s00 = 12 * u - 6, s10 = 6 * u - 4, s01 = -s00, s11 = 6 * u - 2;
  JointReference r{};
  for (int j = 0; j < 2; ++j) {
    const double p0 = a.joint_rad[j], p1 = b.joint_rad[j];
    const double m0 = a.joint_rad_s[j] * h, m1 = b.joint_rad_s[j] * h;
    r.joint_rad[j] = h00 * p0 + h10 * m0 + h01 * p1 + h11 * m1;
    r.joint_rad_s[j] = (d00 * p0 + d10 * m0 + d01 * p1 + d11 * m1) / h;
    r.joint_rad_s2[j] = (s00 * p0 + s10 * m0 + s01 * p1 + s11 * m1) / (h * h);
  }
  return r;
}

ReplayResult MujocoReplay(MujocoRobot& robot, const Eigen::Quaterniond& front_to_world,
                          const std::vector<JointSample>& samples) {
  if (samples.size() < 2) throw std::invalid_argument("MujocoReplay: need at least two samples");
  for (size_t k = 1; k < samples.size(); ++k) {
    if (!(samples[k].time_s > samples[k - 1].time_s)) {
      throw std::invalid_argument("MujocoReplay: sample times must increase");
    }
  }
  const double t0 = samples.front().time_s;
  robot.SetRestPose(Eigen::Vector3d::Zero(), front_to_world, samples.front().joint_rad);
  const Eigen::Vector3d angmom0 = robot.AngularMomentum();
  const double dt = robot.timestep_s();
  const long steps = std::lround((samples.back().time_s - t0) / dt);
  ReplayResult r;
  size_t hint = 0;
  JointReference ref = InterpolateJoints(samples, t0, &hint);
  for (long n = 0; n < steps; ++n) {
    const double t_n = t0 + static_cast<double>(n) * dt;
    const JointReference mid = InterpolateJoints(samples, t_n + 0.5 * dt, &hint);
    robot.StepTracking(ref.joint_rad, ref.joint_rad_s, mid.joint_rad_s2);
    ref = InterpolateJoints(samples, t_n + dt, &hint);
    const std::array<double, 2> now = robot.joint_rad();
    for (int j = 0; j < 2; ++j) {
      r.max_tracking_error_rad =
          std::max(r.max_tracking_error_rad, std::fabs(now[j] - ref.joint_rad[j]));
    }
    r.angmom_drift_kg_m2_s =
        std::max(r.angmom_drift_kg_m2_s, (robot.AngularMomentum() - angmom0).norm());
    r.peak_front_angmom_kg_m2_s =
        std::max(r.peak_front_angmom_kg_m2_s, robot.FrontAngularMomentum().norm());
  }
  r.end_time_s = t0 + static_cast<double>(steps) * dt;
  r.front_to_world = robot.front_to_world();
  r.rear_to_world = robot.rear_to_world();
  r.joint_rad = robot.joint_rad();
  r.steps = steps;
  return r;
}

ReplayResult MujocoReplay(const RobotParams& params, const Eigen::Quaterniond& front_to_world,
                          const std::vector<JointSample>& samples, const MujocoOptions& options) {
  MujocoRobot robot(params, options);
  return MujocoReplay(robot, front_to_world, samples);
}

}  // namespace felis::sim

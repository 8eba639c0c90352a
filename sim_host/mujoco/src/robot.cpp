// SPDX-License-Identifier: MIT
#include "felis/sim/mujoco/robot.hpp"

#include <mujoco/mujoco.h>

#include <Eigen/Dense>
#include <cstring>
#include <memory>
#include <stdexcept>

namespace felis::sim {
namespace {

constexpr int kFrontBody = 1, kRearBody = 3;  // world = 0, then front, bracket, rear
constexpr int kDofs = 8;                      // free joint (6), two hinges

using RowMajor3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;

Eigen::Vector3d V3(const mjtNum* p) {
  return {p[0], p[1], p[2]};
}
Eigen::Matrix3d M3(const mjtNum* p) {
  return Eigen::Map<const RowMajor3>(p);
}

mjModel* LoadFromString(const std::string& xml) {
  auto vfs = std::make_unique<mjVFS>();  // about 2 MB of fixed tables: not on the stack
  mj_defaultVFS(vfs.get());
  const char* kName = "felis.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), kName, static_cast<int>(xml.size())) != 0) {
    throw std::runtime_error("MuJoCo: cannot create the in-memory MJCF file");
  }
  std::memcpy(vfs->filedata[mj_findFileVFS(vfs.get(), kName)], xml.data(), xml.size());
  char error[1000] = "";
  mjModel* m = mj_loadXML(kName, vfs.get(), error, sizeof error);
  mj_deleteVFS(vfs.get());
  if (m == nullptr) throw std::runtime_error(std::string("MuJoCo rejected the MJCF: ") + error);
  return m;
}

}  // namespace

MujocoRobot::MujocoRobot(const RobotParams& params, const MujocoOptions& options) {
  const double dt = options.timestep_s > 0 ? options.timestep_s : params.drop.physics_dt_s;
  if (!(options.tracking_rad_s > 0) || options.tracking_rad_s * dt > 0.5) {
    throw std::invalid_argument("MujocoOptions: tracking_rad_s * timestep_s must be in (0, 0.5]");
  }
  m_ = LoadFromString(RobotMjcf(params, BuildRobotModel(params), dt));
  d_ = mj_makeData(m_);
  if (d_ == nullptr) {
    mj_deleteModel(m_);
    throw std::runtime_error("MuJoCo: mj_makeData failed");
  }
  for (int j = 0; j < 2; ++j) {
    const std::string name = "servo" + std::to_string(j + 1);
    const int id = mj_name2id(m_, mjOBJ_JOINT, name.c_str());
    hinge_qpos_[j] = m_->jnt_qposadr[id];
    hinge_dof_[j] = m_->jnt_dofadr[id];
  }
  if (m_->nv != kDofs) throw std::runtime_error("MuJoCo model: expected 8 degrees of freedom");
  const double w = options.tracking_rad_s;
  kp_per_s2_ = w * w;
  kv_per_s_ = 2.0 * w;
  SetRestPose(Eigen::Vector3d::Zero(), Eigen::Quaterniond::Identity(), {0.0, 0.0});
}

MujocoRobot::~MujocoRobot() {
  mj_deleteData(d_);
  mj_deleteModel(m_);
}

void MujocoRobot::SetRestPose(const Eigen::Vector3d& front_origin_m,
                              const Eigen::Quaterniond& front_to_world,
                              const std::array<double, 2>& joint_rad) {
  mj_resetData(m_, d_);
  const Eigen::Quaterniond q = front_to_world.normalized();
  const double qpos[7] = {
      front_origin_m.x(), front_origin_m.y(), front_origin_m.z(), q.w(), q.x(), q.y(), q.z()};
  std::copy(qpos, qpos + 7, d_->qpos);  // the free joint comes first
  for (int j = 0; j < 2; ++j) d_->qpos[hinge_qpos_[j]] = joint_rad[j];
  mj_forward(m_, d_);
  mj_subtreeVel(m_, d_);
}

void MujocoRobot::StepTracking(const std::array<double, 2>& joint_rad,
                               const std::array<double, 2>& joint_rad_s,
                               const std::array<double, 2>& joint_rad_s2) {
  // Computed torque (e.g. Siciliano et al., Robotics, sec. 8.5.2) for a floating base: with the
  // mass matrix M and bias forces c (gravity, Coriolis) split into base (b, 6 dofs) and hinge
  // (h, 2 dofs) blocks, no force on the base, and the wanted hinge acceleration a_h:
  //   a_b = -M_bb^-1 (M_bh a_h + c_b),   tau_h = M_hb a_b + M_hh a_h + c_h.
  mj_checkPos(m_, d_);
  mj_checkVel(m_, d_);
  mj_forward(m_, d_);
  Eigen::Matrix<double, kDofs, kDofs> mass;
  mj_fullM(m_, mass.data(), d_->qM);  // symmetric: row- or column-major alike
  const Eigen::Map<const Eigen::Matrix<double, kDofs, 1>> bias(d_->qfrc_bias);
  Eigen::Vector2d a_h;
  for (int j = 0; j < 2; ++j) {
    const double e = joint_rad[j] - d_->qpos[hinge_qpos_[j]];
    const double e_dot = joint_rad_s[j] - d_->qvel[hinge_dof_[j]];
    a_h(j) = joint_rad_s2[j] + kp_per_s2_ * e + kv_per_s_ * e_dot;
  }
  const auto m_bb = mass.topLeftCorner<6, 6>();
  const auto m_bh = mass.topRightCorner<6, 2>();
  const Eigen::Matrix<double, 6, 1> a_b = -m_bb.ldlt().solve(m_bh * a_h + bias.head<6>());
  const Eigen::Vector2d tau_h =
      mass.bottomLeftCorner<2, 6>() * a_b + mass.bottomRightCorner<2, 2>() * a_h + bias.tail<2>();
  for (int k = 0; k < 6; ++k) d_->qfrc_applied[k] = 0.0;
  for (int j = 0; j < 2; ++j) d_->qfrc_applied[hinge_dof_[j]] = tau_h(j);
  // mj_step less its own full mj_forward: position and velocity stages are current, only the
  // accelerations change with the new torques.
  mj_forwardSkip(m_, d_, mjSTAGE_VEL, 1);
  mj_checkAcc(m_, d_);
  mj_RungeKutta(m_, d_, 4);
  Refresh();
}

void MujocoRobot::Step() {
  for (int k = 0; k < kDofs; ++k) d_->qfrc_applied[k] = 0.0;
  mj_step(m_, d_);
  Refresh();
}

void MujocoRobot::Refresh() {
  // After an RK4 step the derived quantities are from the last stage: recompute what we read.
  mj_kinematics(m_, d_);
  mj_comPos(m_, d_);
  mj_comVel(m_, d_);
  mj_subtreeVel(m_, d_);
}

double MujocoRobot::time_s() const {
  return d_->time;
}
double MujocoRobot::timestep_s() const {
  return m_->opt.timestep;
}

Eigen::Quaterniond MujocoRobot::front_to_world() const {
  const mjtNum* q = d_->xquat + 4 * kFrontBody;
  return Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized();
}
Eigen::Quaterniond MujocoRobot::rear_to_world() const {
  const mjtNum* q = d_->xquat + 4 * kRearBody;
  return Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized();
}
Eigen::Vector3d MujocoRobot::front_origin_m() const {
  return V3(d_->xpos + 3 * kFrontBody);
}
std::array<double, 2> MujocoRobot::joint_rad() const {
  return {d_->qpos[hinge_qpos_[0]], d_->qpos[hinge_qpos_[1]]};
}

Eigen::Vector3d MujocoRobot::AngularMomentum() const {
  return V3(d_->subtree_angmom + 3 * kFrontBody);  // the front body is the root of the tree
}

Eigen::Vector3d MujocoRobot::FrontAngularMomentum() const {
  mjtNum vel[6];  // [angular; linear] at the front body's COM, world axes
  mj_objectVelocity(m_, d_, mjOBJ_BODY, kFrontBody, vel, 0);
  const Eigen::Matrix3d r = M3(d_->ximat + 9 * kFrontBody);
  const Eigen::Matrix3d inertia =
      r * V3(m_->body_inertia + 3 * kFrontBody).asDiagonal() * r.transpose();
  const Eigen::Vector3d arm = V3(d_->xipos + 3 * kFrontBody) - ComWorldM();
  const Eigen::Vector3d rel_v = V3(vel + 3) - V3(d_->subtree_linvel + 3 * kFrontBody);
  return m_->body_mass[kFrontBody] * arm.cross(rel_v) + inertia * V3(vel);
}

double MujocoRobot::TotalMassKg() const {
  return m_->body_subtreemass[kFrontBody];
}
Eigen::Vector3d MujocoRobot::ComWorldM() const {
  return V3(d_->subtree_com + 3 * kFrontBody);
}

Eigen::Matrix3d MujocoRobot::InertiaAboutComWorld() const {
  const Eigen::Vector3d com = ComWorldM();
  Eigen::Matrix3d total = Eigen::Matrix3d::Zero();
  for (int b = kFrontBody; b < m_->nbody; ++b) {
    const Eigen::Matrix3d r = M3(d_->ximat + 9 * b);
    const Eigen::Vector3d d = V3(d_->xipos + 3 * b) - com;
    total += r * V3(m_->body_inertia + 3 * b).asDiagonal() * r.transpose() +
             m_->body_mass[b] * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
  }
  return total;
}

double MujocoRobot::LowestPointZM() const {
  double lowest = 1e300;
  for (int g = 0; g < m_->ngeom; ++g) {
    const Eigen::Matrix3d r = M3(d_->geom_xmat + 9 * g);
    const Eigen::Vector3d half = V3(m_->geom_size + 3 * g);
    lowest = std::min(lowest, d_->geom_xpos[3 * g + 2] - r.row(2).cwiseAbs().dot(half));
  }
  return lowest;
}

}  // namespace felis::sim

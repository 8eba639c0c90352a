// SPDX-License-Identifier: MIT
#include "felis/sim/plant.hpp"

#include <BulletCollision/CollisionDispatch/btCollisionObject.h>
#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointLimitConstraint.h>
#include <BulletDynamics/Featherstone/btMultiBodyJointMotor.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>
#include <btBulletDynamicsCommon.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "felis/sim/posture.hpp"

#ifndef BT_USE_DOUBLE_PRECISION
#error "felis needs Bullet in double precision (pkg-config bullet-float64)"
#endif

namespace felis::sim {
namespace {

btVector3 BtVec(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}
Eigen::Vector3d ToEigen(const btVector3& v) {
  return {v.x(), v.y(), v.z()};
}
Eigen::Matrix3d ToEigen(const btMatrix3x3& m) {
  Eigen::Matrix3d r;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) r(i, j) = m[i][j];
  }
  return r;
}
btMatrix3x3 BtMat(const Eigen::Matrix3d& m) {
  return {m(0, 0), m(0, 1), m(0, 2), m(1, 0), m(1, 1), m(1, 2), m(2, 0), m(2, 1), m(2, 2)};
}
btQuaternion ToBtQuat(const Eigen::Matrix3d& m) {
  btQuaternion q;
  BtMat(m).getRotation(q);
  return q;
}

// The 8 corners of a box, in its link's geometric frame.
std::array<Eigen::Vector3d, 8> BoxCorners(const BoxPart& box) {
  std::array<Eigen::Vector3d, 8> corners;
  for (int c = 0; c < 8; ++c) {
    const Eigen::Vector3d sign(c & 1 ? 1 : -1, c & 2 ? 1 : -1, c & 4 ? 1 : -1);
    corners[c] = box.centre_m + sign.cwiseProduct(box.half_extents_m);
  }
  return corners;
}

// Bullet link index of a model link: the front body is the base (-1).
int BulletIndex(Link link) {
  return static_cast<int>(link) - 1;
}

}  // namespace

const char* DropStageName(DropStage stage) {
  switch (stage) {
    case DropStage::kHeld:
      return "held";
    case DropStage::kFalling:
      return "falling";
    case DropStage::kLanded:
      return "landed";
  }
  return "?";
}

// Bullet objects; declared in order of construction, destroyed in reverse.
struct Plant::Bullet {
  btDefaultCollisionConfiguration collision_config;
  btCollisionDispatcher dispatcher{&collision_config};
  btDbvtBroadphase broadphase;
  btMultiBodyConstraintSolver solver;
  btMultiBodyDynamicsWorld world{&dispatcher, &broadphase, &solver, &collision_config};
  std::unique_ptr<btMultiBody> body;
  std::vector<std::unique_ptr<btBoxShape>> boxes;
  std::vector<std::unique_ptr<btCompoundShape>> compounds;
  std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders;
  btStaticPlaneShape ground_shape{btVector3(0, 0, 1), 0};
  btCollisionObject ground;
  std::vector<std::unique_ptr<btMultiBodyConstraint>> constraints;
  std::array<btMultiBodyJointMotor*, 2> motors{};

  ~Bullet() {
    for (auto& c : constraints) world.removeMultiBodyConstraint(c.get());
    for (auto& c : colliders) world.removeCollisionObject(c.get());
    world.removeCollisionObject(&ground);
    if (body) world.removeMultiBody(body.get());
  }
};

Plant::Plant(const RobotParams& params, const DropSetup& setup)
    : params_(params),
      model_(BuildRobotModel(params)),
      setup_(setup),
      bullet_(std::make_unique<Bullet>()),
      servos_{ServoModel(params.servo), ServoModel(params.servo)},
      imu_model_(params.imu, setup.seed) {
  const double imu_dt_s = 1.0 / params_.imu.rate_hz;
  substeps_per_imu_ = static_cast<int>(std::lround(imu_dt_s / params_.drop.physics_dt_s));
  bullet_->world.setGravity(btVector3(0, 0, -params_.drop.gravity_m_s2));
  BuildMultiBody();
  PlaceAtDropHeight();
  AddColliders();
  AddMotorsAndLimits();
  btAlignedObjectArray<btQuaternion> scratch_q;
  btAlignedObjectArray<btVector3> scratch_m;
  bullet_->body->forwardKinematics(scratch_q, scratch_m);
  bullet_->body->updateCollisionObjectWorldTransforms(scratch_q, scratch_m);

  // The first sample: held still.
  specific_force_m_s2_ =
      state().front_to_world.inverse() * Eigen::Vector3d(0, 0, params_.drop.gravity_m_s2);
  imu_raw_ = imu_model_.Sample(Eigen::Vector3d::Zero(), specific_force_m_s2_);
}

// The three links and two revolute joints, about each link's principal axes; no damping (free
// flight keeps its angular momentum), gyroscopic terms on.
void Plant::BuildMultiBody() {
  Bullet& b = *bullet_;
  const auto& links = model_.links;
  auto principal = [&](Link l) { return links[static_cast<int>(l)].principal_to_geom; };
  const LinkInertia& front = links[0];
  b.body = std::make_unique<btMultiBody>(2, front.mass_kg, BtVec(front.principal_kg_m2),
                                         /*fixedBase=*/false, /*canSleep=*/false);
  for (int j = 0; j < 2; ++j) {
    const auto& joint = model_.joints[j];
    const LinkInertia& child = links[static_cast<int>(joint.child)];
    const LinkInertia& parent = links[static_cast<int>(joint.parent)];
    const Eigen::Matrix3d pc = principal(joint.child), pp = principal(joint.parent);
    b.body->setupRevolute(BulletIndex(joint.child), child.mass_kg, BtVec(child.principal_kg_m2),
                          BulletIndex(joint.parent), ToBtQuat(pc.transpose() * pp),
                          BtVec(pc.transpose() * joint.axis),
                          BtVec(pp.transpose() * (joint.pivot_in_parent_m - parent.com_m)),
                          BtVec(pc.transpose() * (child.com_m - joint.pivot_in_child_m)),
                          /*disableParentCollision=*/true);
  }
  b.body->finalizeMultiDof();
  b.body->setLinearDamping(0);
  b.body->setAngularDamping(0);
  b.body->setHasSelfCollision(false);
  b.body->setUseGyroTerm(true);
}

// Orientation from (psi0, theta0), lowest box corner at drop.height_m.
void Plant::PlaceAtDropHeight() {
  Bullet& b = *bullet_;
  const LinkInertia& front = model_.links[0];
  const Eigen::Matrix3d r0 =
      OrientationFromPosture(setup_.psi0_deg, setup_.theta0_deg).toRotationMatrix();
  std::array<Eigen::Vector3d, kLinkCount> origin_in_front;  // geometric origins, zero pose
  origin_in_front[0].setZero();
  origin_in_front[1] = model_.joints[0].pivot_in_parent_m;
  origin_in_front[2] =
      origin_in_front[1] + model_.joints[1].pivot_in_parent_m - model_.joints[1].pivot_in_child_m;
  double lowest_z = std::numeric_limits<double>::infinity();
  for (const BoxPart& box : model_.boxes) {
    for (const Eigen::Vector3d& corner : BoxCorners(box)) {
      const Eigen::Vector3d p = r0 * (origin_in_front[static_cast<int>(box.link)] + corner);
      lowest_z = std::min(lowest_z, p.z());
    }
  }
  const Eigen::Vector3d front_origin(0, 0, params_.drop.height_m - lowest_z);
  btTransform base;
  base.setOrigin(BtVec(front_origin + r0 * front.com_m));
  base.setBasis(BtMat(r0 * front.principal_to_geom));
  b.body->setBaseWorldTransform(base);
  b.world.addMultiBody(b.body.get());
}

// Colliders: one compound per link, children placed relative to the principal frame; the
// links collide with the ground only.
void Plant::AddColliders() {
  Bullet& b = *bullet_;
  const auto& links = model_.links;
  b.colliders.resize(kLinkCount);
  for (int l = 0; l < kLinkCount; ++l) {
    auto compound = std::make_unique<btCompoundShape>(false);
    const Eigen::Matrix3d pt = links[l].principal_to_geom.transpose();
    for (const BoxPart& box : model_.boxes) {
      if (static_cast<int>(box.link) != l) continue;
      auto shape = std::make_unique<btBoxShape>(BtVec(box.half_extents_m));
      shape->setMargin(params_.contact.collision_margin_m);
      btTransform t;
      t.setOrigin(BtVec(pt * (box.centre_m - links[l].com_m)));
      t.setBasis(BtMat(pt));
      compound->addChildShape(t, shape.get());
      b.boxes.push_back(std::move(shape));
    }
    const int bi = l - 1;
    auto col = std::make_unique<btMultiBodyLinkCollider>(b.body.get(), bi);
    col->setCollisionShape(compound.get());
    col->setFriction(params_.contact.friction);
    col->setRestitution(params_.contact.restitution);
    b.world.addCollisionObject(col.get(), /*group=*/2, /*mask=*/1);  // ground only
    if (bi < 0) {
      b.body->setBaseCollider(col.get());
    } else {
      b.body->getLink(bi).m_collider = col.get();
    }
    b.compounds.push_back(std::move(compound));
    b.colliders[l] = std::move(col);
  }
  b.ground.setCollisionShape(&b.ground_shape);
  b.ground.setFriction(params_.contact.friction);
  b.ground.setRestitution(params_.contact.restitution);
  b.world.addCollisionObject(&b.ground, /*group=*/1, /*mask=*/2);
}

// Each joint: a velocity motor whose impulse per step is the servo's stall torque, and the
// joint limits.
void Plant::AddMotorsAndLimits() {
  Bullet& b = *bullet_;
  const double limit_rad = params_.waist.joint_limit_deg * M_PI / 180.0;
  const double max_impulse = params_.servo.torque_limit_n_m * params_.drop.physics_dt_s;
  for (int j = 0; j < 2; ++j) {
    auto motor = std::make_unique<btMultiBodyJointMotor>(b.body.get(), j, 0.0, max_impulse);
    b.motors[j] = motor.get();
    b.world.addMultiBodyConstraint(motor.get());
    b.constraints.push_back(std::move(motor));
    auto lim =
        std::make_unique<btMultiBodyJointLimitConstraint>(b.body.get(), j, -limit_rad, limit_rad);
    b.world.addMultiBodyConstraint(lim.get());
    b.constraints.push_back(std::move(lim));
  }
}

Plant::~Plant() = default;

void Plant::SetServoCommand(int servo, double command_rad_s) {
  servos_.at(static_cast<size_t>(servo)).Command(command_rad_s, time_s_);
}

ServoFeedback Plant::servo_feedback(int servo) const {
  const btMultiBody& mb = *bullet_->body;
  return servos_.at(static_cast<size_t>(servo))
      .Report(mb.getJointPos(servo), mb.getJointVel(servo));
}

void Plant::PhysicsStep() {
  const double dt = params_.drop.physics_dt_s;
  for (int j = 0; j < 2; ++j) {
    bullet_->motors[j]->setVelocityTarget(servos_[j].Advance(dt, time_s_), 1.0);
  }
  bullet_->world.stepSimulation(dt, 0, dt);
  time_s_ += dt;
}

Eigen::Vector3d Plant::ImuPointVelocityWorld() const {
  const btMultiBody& mb = *bullet_->body;
  const Eigen::Vector3d imu_in_front(params_.imu.x_in_front_m, 0.0, params_.imu.z_in_front_m);
  const Eigen::Vector3d r_local =
      model_.links[0].principal_to_geom.transpose() * (imu_in_front - model_.links[0].com_m);
  const Eigen::Vector3d r_world = ToEigen(mb.localDirToWorld(-1, BtVec(r_local)));
  return ToEigen(mb.getBaseVel()) + ToEigen(mb.getBaseOmega()).cross(r_world);
}

void Plant::StepImuPeriod() {
  if (done_) return;
  const double imu_dt_s = 1.0 / params_.imu.rate_hz;
  Eigen::Vector3d rate_world = Eigen::Vector3d::Zero();
  if (stage_ == DropStage::kHeld && time_s_ >= params_.drop.hold_s - 1e-12) {
    stage_ = DropStage::kFalling;  // released from rest
  }
  if (stage_ == DropStage::kHeld) {
    time_s_ += imu_dt_s;
    for (auto& s : servos_) s.Advance(imu_dt_s, time_s_);
  } else {
    for (int k = 0; k < substeps_per_imu_ && !done_; ++k) {
      if (stage_ == DropStage::kFalling) pre_step_state_ = state();
      PhysicsStep();
      if (stage_ == DropStage::kFalling) {
        // A step whose solver saw ground contact is the landing; its impulses are not flight.
        DetectContact();
        if (stage_ == DropStage::kFalling) {
          const PlantState s = state();
          landing_.angmom_drift_kg_m2_s =
              std::max(landing_.angmom_drift_kg_m2_s, (s.angmom_kg_m2_s - angmom0_).norm());
          landing_.peak_body_angmom_kg_m2_s =
              std::max(landing_.peak_body_angmom_kg_m2_s, s.front_angmom_kg_m2_s.norm());
        }
      } else if (time_s_ - contact_time_s_ >= params_.drop.post_contact_s - 1e-12) {
        done_ = true;
      }
      if (stage_ == DropStage::kFalling &&
          time_s_ - params_.drop.hold_s > params_.drop.max_fall_s) {
        done_ = true;  // never touched the ground: landed stays false
      }
    }
    rate_world = ToEigen(bullet_->body->getBaseOmega());
  }
  const Eigen::Vector3d v = ImuPointVelocityWorld();
  const Eigen::Vector3d accel = (v - last_imu_velocity_m_s_) / imu_dt_s;
  last_imu_velocity_m_s_ = v;
  const Eigen::Matrix3d world_to_front = state().front_to_world.inverse().toRotationMatrix();
  specific_force_m_s2_ =
      world_to_front * (accel + Eigen::Vector3d(0, 0, params_.drop.gravity_m_s2));
  imu_raw_ = imu_model_.Sample(world_to_front * rate_world, specific_force_m_s2_);
}

void Plant::DetectContact() {
  btDispatcher& d = bullet_->dispatcher;
  bool touching = false;
  for (int i = 0; i < d.getNumManifolds() && !touching; ++i) {
    const btPersistentManifold* m = d.getManifoldByIndexInternal(i);
    for (int c = 0; c < m->getNumContacts(); ++c) {
      // Bullet's contacts are speculative: the solver may push before the gap closes, so an
      // applied impulse counts as touching too.
      const btManifoldPoint& pt = m->getContactPoint(c);
      if (pt.getDistance() <= 0.0 || pt.getAppliedImpulse() > 0.0) touching = true;
    }
  }
  if (!touching) return;
  stage_ = DropStage::kLanded;
  contact_time_s_ = time_s_;
  const PlantState& s = pre_step_state_;  // the flight's last instant, before contact impulses
  const PostureDeg posture = PostureFromOrientation(s.front_to_world.toRotationMatrix());
  landing_.landed = true;
  landing_.fall_time_s = s.time_s - params_.drop.hold_s;
  landing_.psi_deg = posture.psi_deg;
  landing_.theta_deg = posture.theta_deg;
  landing_.tilt_deg =
      TiltDeg(s.front_to_world.toRotationMatrix(), s.rear_to_world.toRotationMatrix());
  // The touching box is the one reaching lowest (flat ground).
  const btMultiBody& mb = *bullet_->body;
  double lowest = std::numeric_limits<double>::infinity();
  const BoxPart* first = nullptr;
  for (const BoxPart& box : model_.boxes) {
    const int l = static_cast<int>(box.link);
    const Eigen::Matrix3d pt = model_.links[l].principal_to_geom.transpose();
    for (const Eigen::Vector3d& corner : BoxCorners(box)) {
      const Eigen::Vector3d local = pt * (corner - model_.links[l].com_m);
      const double z = mb.localPosToWorld(l - 1, BtVec(local)).z();
      if (z < lowest) {
        lowest = z;
        first = &box;
      }
    }
  }
  landing_.first_contact_box = first->name;
  landing_.on_feet = first->is_foot && landing_.tilt_deg < kOnFeetMaxTiltDeg;
}

PlantState Plant::state() const {
  const btMultiBody& mb = *bullet_->body;
  PlantState s{};
  s.time_s = time_s_;
  s.stage = stage_;
  std::array<Eigen::Matrix3d, kLinkCount> rot;
  std::array<Eigen::Vector3d, kLinkCount> pos, vel, omega;
  btVector3 w_local[kLinkCount], v_local[kLinkCount];
  mb.compTreeLinkVelocities(w_local, v_local);  // link frames, index 0 = base
  double mass = 0;
  s.com_m.setZero();
  s.com_velocity_m_s.setZero();
  for (int l = 0; l < kLinkCount; ++l) {
    rot[l] = ToEigen(mb.localFrameToWorld(l - 1, btMatrix3x3::getIdentity()));
    pos[l] = ToEigen(mb.localPosToWorld(l - 1, btVector3(0, 0, 0)));
    vel[l] = ToEigen(mb.localDirToWorld(l - 1, v_local[l]));
    omega[l] = ToEigen(mb.localDirToWorld(l - 1, w_local[l]));
    const double m = model_.links[l].mass_kg;
    mass += m;
    s.com_m += m * pos[l];
    s.com_velocity_m_s += m * vel[l];
  }
  s.com_m /= mass;
  s.com_velocity_m_s /= mass;
  s.angmom_kg_m2_s.setZero();
  for (int l = 0; l < kLinkCount; ++l) {
    const double m = model_.links[l].mass_kg;
    const Eigen::Matrix3d inertia =
        rot[l] * model_.links[l].principal_kg_m2.asDiagonal() * rot[l].transpose();
    const Eigen::Vector3d share =
        m * (pos[l] - s.com_m).cross(vel[l] - s.com_velocity_m_s) + inertia * omega[l];
    s.angmom_kg_m2_s += share;
    if (l == 0) s.front_angmom_kg_m2_s = share;
  }
  s.front_to_world =
      Eigen::Quaterniond(rot[0] * model_.links[0].principal_to_geom.transpose()).normalized();
  s.rear_to_world =
      Eigen::Quaterniond(rot[2] * model_.links[2].principal_to_geom.transpose()).normalized();
  s.front_omega_body_rad_s = s.front_to_world.inverse() * omega[0];
  for (int j = 0; j < 2; ++j) {
    s.joint_rad[j] = mb.getJointPos(j);
    s.joint_rad_s[j] = mb.getJointVel(j);
  }
  return s;
}

std::vector<Plant::BoxPose> Plant::BoxPoses() const {
  const btMultiBody& mb = *bullet_->body;
  std::vector<BoxPose> poses;
  poses.reserve(model_.boxes.size());
  for (const BoxPart& box : model_.boxes) {
    const int l = static_cast<int>(box.link);
    const Eigen::Matrix3d pt = model_.links[l].principal_to_geom.transpose();
    const Eigen::Matrix3d link_to_world =
        ToEigen(mb.localFrameToWorld(l - 1, btMatrix3x3::getIdentity()));
    const Eigen::Vector3d centre =
        ToEigen(mb.localPosToWorld(l - 1, BtVec(pt * (box.centre_m - model_.links[l].com_m))));
    poses.push_back({centre, Eigen::Quaterniond(link_to_world * pt).normalized()});
  }
  return poses;
}

double Plant::BulletTotalMassKg() const {
  const btMultiBody& mb = *bullet_->body;
  return mb.getBaseMass() + mb.getLinkMass(0) + mb.getLinkMass(1);
}

Eigen::Vector3d Plant::BulletComWorldM() const {
  const btMultiBody& mb = *bullet_->body;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (int l = -1; l < 2; ++l) {
    const double m = l < 0 ? mb.getBaseMass() : mb.getLinkMass(l);
    c += m * ToEigen(mb.localPosToWorld(l, btVector3(0, 0, 0)));
  }
  return c / BulletTotalMassKg();
}

Eigen::Matrix3d Plant::BulletInertiaAboutComWorld() const {
  const btMultiBody& mb = *bullet_->body;
  const Eigen::Vector3d c = BulletComWorldM();
  Eigen::Matrix3d total = Eigen::Matrix3d::Zero();
  for (int l = -1; l < 2; ++l) {
    const double m = l < 0 ? mb.getBaseMass() : mb.getLinkMass(l);
    const Eigen::Vector3d diag = ToEigen(l < 0 ? mb.getBaseInertia() : mb.getLinkInertia(l));
    const Eigen::Matrix3d r = ToEigen(mb.localFrameToWorld(l, btMatrix3x3::getIdentity()));
    const Eigen::Vector3d d = ToEigen(mb.localPosToWorld(l, btVector3(0, 0, 0))) - c;
    total += r * diag.asDiagonal() * r.transpose() +
             m * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
  }
  return total;
}

}  // namespace felis::sim

// SPDX-License-Identifier: MIT
#include "felis/sim/trace.hpp"

#include <cstdio>

#include "felis/sim/posture.hpp"

namespace felis::sim {

std::string TraceHeader() {
  return "t_s,phase,q_front_w,q_front_x,q_front_y,q_front_z,q_rear_w,q_rear_x,q_rear_y,q_rear_z,"
         "joint1_rad,joint2_rad,joint1_rad_s,joint2_rad_s,cmd1_rad_s,cmd2_rad_s,"
         "fb1_rad,fb2_rad,fb1_rad_s,fb2_rad_s,"
         "gyro_x_raw,gyro_y_raw,gyro_z_raw,accel_x_raw,accel_y_raw,accel_z_raw,"
         "omega_front_x,omega_front_y,omega_front_z,L_x,L_y,L_z,psi_deg,theta_deg,tilt_deg";
}

void WriteTraceRow(const Plant& plant, std::ostream& out) {
  const PlantState s = plant.state();
  const PostureDeg posture = PostureFromOrientation(s.front_to_world.toRotationMatrix());
  const double tilt =
      TiltDeg(s.front_to_world.toRotationMatrix(), s.rear_to_world.toRotationMatrix());
  const ServoFeedback fb0 = plant.servo_feedback(0), fb1 = plant.servo_feedback(1);
  const ImuRaw& imu = plant.imu();
  char buf[1024];
  const auto& qf = s.front_to_world;
  const auto& qr = s.rear_to_world;
  std::snprintf(buf, sizeof buf,
                "%.6f,%s,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,"
                "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%d,%d,%d,%d,%d,%d,%.17g,%.17g,%.17g,%.17g,"
                "%.17g,%.17g,%.17g,%.17g,%.17g\n",
                s.time_s, DropStageName(s.stage), qf.w(), qf.x(), qf.y(), qf.z(), qr.w(), qr.x(),
                qr.y(), qr.z(), s.joint_rad[0], s.joint_rad[1], s.joint_rad_s[0], s.joint_rad_s[1],
                plant.servo_command(0), plant.servo_command(1), fb0.angle_rad, fb1.angle_rad,
                fb0.velocity_rad_s, fb1.velocity_rad_s, imu.gyro[0], imu.gyro[1], imu.gyro[2],
                imu.accel[0], imu.accel[1], imu.accel[2], s.front_omega_body_rad_s.x(),
                s.front_omega_body_rad_s.y(), s.front_omega_body_rad_s.z(), s.angmom_kg_m2_s.x(),
                s.angmom_kg_m2_s.y(), s.angmom_kg_m2_s.z(), posture.psi_deg, posture.theta_deg,
                tilt);
  out << buf;
}

}  // namespace felis::sim

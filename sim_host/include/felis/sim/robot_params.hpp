// SPDX-License-Identifier: MIT
// The robot model's numbers (config/robot.json), loaded and range-checked in one place.
// Every consumer (Bullet plant, MuJoCo copy, firmware constants generator) reads this file.
#pragma once

#include <array>
#include <stdexcept>
#include <string>
#include <vector>

#include "felis/sim/faults.hpp"

namespace felis::sim {

// Thrown for a missing, unknown, mistyped or out-of-range key; what() names the key.
class ParamError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct BodyParams {
  double length_m, width_m, height_m;  // each body is one box, long axis = body x
  double front_mass_kg, rear_mass_kg;
};

// Each leg is two boxes fused to its body: a hip box reaching sideways (long along y) and a
// shin box hanging down at its outer end (long along z). Two legs per body, left and right,
// at x = +-x_from_body_centre_m towards the body's outer end.
struct LegParams {
  double box_long_m, box_short_m, box_mass_kg, x_from_body_centre_m;
};

// Two servos in series (not an ideal universal joint): servo 1 on the front body turns a bracket
// about the front body's y axis; the bracket carries servo 2, whose output turns the rear body
// about its z axis. The offsets make the robot asymmetric, as in the paper's Fig. 1.
struct WaistParams {
  double bracket_mass_kg, bracket_size_m;
  double servo1_pivot_in_front_x_m, servo1_pivot_in_front_z_m;
  double servo2_from_servo1_x_m, servo2_from_servo1_y_m, servo2_from_servo1_z_m;
  double rear_from_servo2_x_m;
  double joint_limit_deg;
};

struct ServoParams {
  double speed_limit_rad_s, torque_limit_n_m, time_constant_s;
  int encoder_bits;
  double command_timeout_s;
};

struct ImuParams {
  double x_in_front_m, z_in_front_m;
  int rate_hz;
  double gyro_lsb_per_dps, accel_lsb_per_g;
  double gyro_noise_dps_rthz, accel_noise_ug_rthz, noise_bandwidth_hz;
  double gyro_bias_max_dps, accel_bias_max_mg;
};

struct DropParams {
  double gravity_m_s2, height_m, physics_dt_s, servo_dt_s, policy_dt_s;
  double hold_s, post_contact_s, max_fall_s;
};

struct ContactParams {
  double friction, restitution, collision_margin_m;
};

struct ControllerParams {
  double kp_per_s, kd;
  std::vector<double> action_levels_deg;  // per servo; actions = levels^2 pairs
};

struct RobotParams {
  BodyParams body;
  LegParams leg;
  WaistParams waist;
  ServoParams servo;
  ImuParams imu;
  DropParams drop;
  ContactParams contact;
  ControllerParams controller;
  // Not a key of the robot file: the device faults this robot flies with (faults.hpp; felis drop
  // and felis eval --fault). None by default; with any, the in-process loop flies the firmware
  // behind the CAN board (bus_loop.hpp).
  FaultSchedule faults;

  int ActionCount() const {
    const int n = static_cast<int>(controller.action_levels_deg.size());
    return n * n;
  }
};

// A value given on the command line for one key (felis drop --height): it replaces the file's
// and is checked as the file's own value is; errors then name the options with the file.
struct ParamOverride {
  std::string key;  // "drop.height_m"
  double value;
  std::string option;  // "--height"
};

// Loads and validates a parameter file. Every key is required; unknown keys (except ones
// starting with '_', which are comments) are rejected to catch typos, and so is a key given
// twice. Errors (ParamError) name the file, the key and the fault.
RobotParams LoadRobotParams(const std::string& path,
                            const std::vector<ParamOverride>& overrides = {});
RobotParams ParseRobotParams(const std::string& json_text, const std::string& origin,
                             const std::vector<ParamOverride>& overrides = {});

// The defaults (identical to the committed config/robot.json; a test checks that).
RobotParams DefaultRobotParams();

// One row per key: "section.key  default  unit  [min, max]  doc", for `felis params`.
std::string DescribeRobotParamSchema();

// Path of the committed parameter file (compiled in); FELIS_ROBOT_PARAMS overrides it.
std::string DefaultRobotParamsPath();

}  // namespace felis::sim

// SPDX-License-Identifier: MIT
#include "felis/sim/robot_params.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <variant>

#include "felis/sim/file_read.hpp"

#ifndef FELIS_SOURCE_DIR
#error "FELIS_SOURCE_DIR must be defined by the build"
#endif

namespace felis::sim {
namespace {

using Json = nlohmann::json;

// One scalar key of the schema: where it lives in RobotParams, its unit, range and default.
struct Entry {
  const char* key;
  const char* unit;
  double min, max, def;
  std::variant<double*, int*> field;
  const char* doc;
};

// The single source of every default and range. The defaults are the committed robot.json.
std::vector<Entry> Schema(RobotParams* p) {
  return {
      {"body.length_m", "m", 0.01, 1.0, 0.10, &p->body.length_m, "body box length (paper: 10 cm)"},
      {"body.width_m", "m", 0.002, 0.5, 0.01, &p->body.width_m, "body box width (paper: 1 cm)"},
      {"body.height_m", "m", 0.002, 0.5, 0.01, &p->body.height_m, "body box height (paper: 1 cm)"},
      {"body.front_mass_kg", "kg", 0.001, 10.0, 0.100, &p->body.front_mass_kg,
       "front body box incl. servo 1 (paper: 100 g)"},
      {"body.rear_mass_kg", "kg", 0.001, 10.0, 0.099, &p->body.rear_mass_kg,
       "rear body box; with the 1 g bracket the rear half weighs the paper's 100 g"},
      {"leg.box_long_m", "m", 0.002, 0.5, 0.02, &p->leg.box_long_m, "leg box long side (2 cm)"},
      {"leg.box_short_m", "m", 0.002, 0.5, 0.01, &p->leg.box_short_m, "leg box short sides (1 cm)"},
      {"leg.box_mass_kg", "kg", 0.0001, 1.0, 0.010, &p->leg.box_mass_kg, "each leg box (10 g)"},
      {"leg.x_from_body_centre_m", "m", 0.0, 0.5, 0.040, &p->leg.x_from_body_centre_m,
       "legs' x distance from their body's centre, towards its outer end"},
      {"waist.bracket_mass_kg", "kg", 0.0001, 1.0, 0.001, &p->waist.bracket_mass_kg,
       "bracket between the servos (servo 2 housing mount)"},
      {"waist.bracket_size_m", "m", 0.001, 0.1, 0.01, &p->waist.bracket_size_m,
       "bracket cube edge"},
      {"waist.servo1_pivot_in_front_x_m", "m", -0.5, 0.5, -0.045,
       &p->waist.servo1_pivot_in_front_x_m, "servo 1 axis point, front body frame x"},
      {"waist.servo1_pivot_in_front_z_m", "m", -0.1, 0.1, 0.005,
       &p->waist.servo1_pivot_in_front_z_m, "servo 1 axis point, front body frame z"},
      {"waist.servo2_from_servo1_x_m", "m", -0.1, 0.1, -0.010, &p->waist.servo2_from_servo1_x_m,
       "servo 2 axis point from servo 1 axis, bracket frame x"},
      {"waist.servo2_from_servo1_y_m", "m", -0.1, 0.1, 0.003, &p->waist.servo2_from_servo1_y_m,
       "servo 2 axis lateral offset (the asymmetry of two stacked servos)"},
      {"waist.servo2_from_servo1_z_m", "m", -0.1, 0.1, -0.005, &p->waist.servo2_from_servo1_z_m,
       "servo 2 axis point from servo 1 axis, bracket frame z"},
      {"waist.rear_from_servo2_x_m", "m", -0.5, 0.0, -0.035, &p->waist.rear_from_servo2_x_m,
       "rear body centre from servo 2 axis, rear frame x (bodies notched at the waist)"},
      {"waist.joint_limit_deg", "deg", 10.0, 180.0, 100.0, &p->waist.joint_limit_deg,
       "mechanical limit of each servo"},
      {"servo.speed_limit_rad_s", "rad/s", 0.1, 100.0, 10.47, &p->servo.speed_limit_rad_s,
       "no-load speed, MG90S class 0.10 s/60 deg"},
      {"servo.torque_limit_n_m", "N m", 0.001, 10.0, 0.22, &p->servo.torque_limit_n_m,
       "stall torque, MG90S class 2.2 kg cm"},
      {"servo.time_constant_s", "s", 0.0005, 0.5, 0.010, &p->servo.time_constant_s,
       "first-order lag from command to velocity"},
      {"servo.encoder_bits", "bit", 6, 20, 12, &p->servo.encoder_bits,
       "position sensor resolution per turn"},
      {"servo.command_timeout_s", "s", 0.005, 10.0, 0.1, &p->servo.command_timeout_s,
       "servo zeroes its command if none arrives within this"},
      {"imu.x_in_front_m", "m", -0.1, 0.1, 0.0, &p->imu.x_in_front_m, "IMU x in front body frame"},
      {"imu.z_in_front_m", "m", -0.1, 0.1, 0.005, &p->imu.z_in_front_m,
       "IMU z in front body frame"},
      {"imu.rate_hz", "Hz", 100, 8000, 1000, &p->imu.rate_hz, "IMU output data rate"},
      {"imu.gyro_lsb_per_dps", "LSB/(deg/s)", 1.0, 1000.0, 16.4, &p->imu.gyro_lsb_per_dps,
       "ICM-42688-P at +-2000 dps"},
      {"imu.accel_lsb_per_g", "LSB/g", 100.0, 100000.0, 2048.0, &p->imu.accel_lsb_per_g,
       "ICM-42688-P at +-16 g"},
      {"imu.gyro_noise_dps_rthz", "(deg/s)/sqrt(Hz)", 0.0, 1.0, 0.0028, &p->imu.gyro_noise_dps_rthz,
       "gyro rate noise density"},
      {"imu.accel_noise_ug_rthz", "ug/sqrt(Hz)", 0.0, 10000.0, 70.0, &p->imu.accel_noise_ug_rthz,
       "accelerometer noise density"},
      {"imu.noise_bandwidth_hz", "Hz", 1.0, 4000.0, 500.0, &p->imu.noise_bandwidth_hz,
       "noise bandwidth (ODR/2)"},
      {"imu.gyro_bias_max_dps", "deg/s", 0.0, 10.0, 0.5, &p->imu.gyro_bias_max_dps,
       "zero-rate offset, drawn per seed in +-this"},
      {"imu.accel_bias_max_mg", "mg", 0.0, 200.0, 20.0, &p->imu.accel_bias_max_mg,
       "zero-g offset, drawn per seed in +-this"},
      {"drop.gravity_m_s2", "m/s^2", 0.1, 30.0, 2.4516625, &p->drop.gravity_m_s2,
       "gravity (paper: g/4)"},
      {"drop.height_m", "m", 0.05, 100.0, 1.0, &p->drop.height_m,
       "height of the robot's lowest point at release"},
      {"drop.physics_dt_s", "s", 1e-5, 0.001, 0.0002, &p->drop.physics_dt_s,
       "internal physics step (<= 1 ms: momentum drift scales with it)"},
      {"drop.servo_dt_s", "s", 0.001, 0.1, 0.02, &p->drop.servo_dt_s, "servo loop (paper: 0.02 s)"},
      {"drop.policy_dt_s", "s", 0.01, 1.0, 0.1, &p->drop.policy_dt_s,
       "policy period (paper: 0.1 s)"},
      {"drop.hold_s", "s", 0.0, 10.0, 0.3, &p->drop.hold_s, "held still before release"},
      {"drop.post_contact_s", "s", 0.0, 1.0, 0.05, &p->drop.post_contact_s,
       "simulated after first contact (the impact the IMU sees)"},
      {"drop.max_fall_s", "s", 0.1, 60.0, 5.0, &p->drop.max_fall_s,
       "give up if no contact by then"},
      {"contact.friction", "1", 0.0, 5.0, 0.8, &p->contact.friction, "ground/robot friction"},
      {"contact.restitution", "1", 0.0, 1.0, 0.0, &p->contact.restitution, "ground restitution"},
      {"contact.collision_margin_m", "m", 1e-5, 0.005, 0.0005, &p->contact.collision_margin_m,
       "Bullet collision margin of every shape"},
      {"controller.kp_per_s", "1/s", 0.0, 1000.0, 18.0, &p->controller.kp_per_s,
       "PD proportional gain, target angle error -> velocity command (paper: 18)"},
      {"controller.kd", "1", 0.0, 10.0, 0.1, &p->controller.kd, "PD derivative gain (paper: 0.1)"},
  };
}

const std::vector<double> kDefaultActionLevelsDeg = {-90.0, -45.0, 0.0, 45.0, 90.0};

void Fail(const std::string& origin, const std::string& key, const std::string& what) {
  throw ParamError(origin + ": " + key + ": " + what);
}

// Checks the values that relate keys to each other (each key alone is range-checked).
void CheckConsistency(const RobotParams& p, const std::string& origin) {
  const double servo_ratio = p.drop.servo_dt_s / p.drop.physics_dt_s;
  if (std::fabs(servo_ratio - std::round(servo_ratio)) > 1e-9) {
    Fail(origin, "drop.servo_dt_s", "must be a whole multiple of drop.physics_dt_s");
  }
  const double policy_ratio = p.drop.policy_dt_s / p.drop.servo_dt_s;
  if (std::fabs(policy_ratio - std::round(policy_ratio)) > 1e-9) {
    Fail(origin, "drop.policy_dt_s", "must be a whole multiple of drop.servo_dt_s");
  }
  const double imu_dt_s = 1.0 / p.imu.rate_hz;
  const double imu_ratio = imu_dt_s / p.drop.physics_dt_s;
  if (std::fabs(imu_ratio - std::round(imu_ratio)) > 1e-9) {
    Fail(origin, "imu.rate_hz", "its period must be a whole multiple of drop.physics_dt_s");
  }
  const auto& levels = p.controller.action_levels_deg;
  for (double level : levels) {
    if (std::fabs(level) > p.waist.joint_limit_deg) {
      Fail(origin, "controller.action_levels_deg", "a level exceeds waist.joint_limit_deg");
    }
  }
}

// Parses JSON text, refusing what nlohmann::json accepts quietly: a key given twice in one
// object (the later value would win, so a file could say one thing and mean another), and a
// number beyond double range (its own error names neither the file nor the key).
Json ParseRejectingDuplicates(const std::string& text, const std::string& origin) {
  struct Frame {
    bool object;
    std::set<std::string> keys;
    std::string key;  // the key whose value is being read
  };
  std::vector<Frame> frames;
  auto path = [&frames]() {
    std::string out;
    for (const Frame& f : frames) {
      if (f.object && !f.key.empty()) out += (out.empty() ? "" : ".") + f.key;
    }
    return out.empty() ? std::string("(top level)") : out;
  };
  auto on_event = [&](int /*depth*/, Json::parse_event_t event, Json& parsed) {
    switch (event) {
      case Json::parse_event_t::object_start:
        frames.push_back({true, {}, ""});
        break;
      case Json::parse_event_t::array_start:
        frames.push_back({false, {}, ""});
        break;
      case Json::parse_event_t::object_end:
      case Json::parse_event_t::array_end:
        frames.pop_back();
        break;
      case Json::parse_event_t::key: {
        Frame& f = frames.back();
        f.key = parsed.get<std::string>();
        if (!f.keys.insert(f.key).second) {
          throw ParamError(origin + ": " + path() + ": given twice (one key, one value)");
        }
        break;
      }
      case Json::parse_event_t::value:
        break;
    }
    return true;
  };
  try {
    return Json::parse(text, on_event);
  } catch (const Json::parse_error& e) {
    throw ParamError(origin + ": not valid JSON: " + e.what());
  } catch (const Json::out_of_range& e) {  // 406: a number that overflows a double
    std::string what = e.what();
    const size_t tag_end = what.find("] ");
    if (tag_end != std::string::npos) what.erase(0, tag_end + 2);
    throw ParamError(origin + ": " + path() + ": " + what);
  }
}

}  // namespace

RobotParams DefaultRobotParams() {
  RobotParams p{};
  for (const Entry& e : Schema(&p)) {
    if (auto* d = std::get_if<double*>(&e.field)) {
      **d = e.def;
    } else {
      *std::get<int*>(e.field) = static_cast<int>(e.def);
    }
  }
  p.controller.action_levels_deg = kDefaultActionLevelsDeg;
  return p;
}

RobotParams ParseRobotParams(const std::string& json_text, const std::string& origin,
                             const std::vector<ParamOverride>& overrides) {
  Json doc = ParseRejectingDuplicates(json_text, origin);
  if (!doc.is_object()) throw ParamError(origin + ": top level must be a JSON object");
  std::string where = origin;  // what errors name: the file, and the overrides when there are
  if (!overrides.empty()) {
    std::ostringstream with;
    with << origin << " (with";
    for (const ParamOverride& o : overrides) with << " " << o.option << " " << o.value;
    with << ")";
    where = with.str();
  }
  {
    RobotParams scratch{};
    const std::vector<Entry> schema = Schema(&scratch);
    for (const ParamOverride& o : overrides) {
      const bool known_key =
          std::any_of(schema.begin(), schema.end(), [&](const Entry& e) { return o.key == e.key; });
      if (!known_key) throw std::logic_error(o.option + ": overrides unknown key " + o.key);
      const auto dot = o.key.find('.');
      doc[o.key.substr(0, dot)][o.key.substr(dot + 1)] = o.value;
    }
  }
  RobotParams p = DefaultRobotParams();
  std::set<std::string> known;
  for (const Entry& e : Schema(&p)) {
    known.insert(e.key);
    const std::string key = e.key;
    const auto dot = key.find('.');
    const std::string section = key.substr(0, dot), name = key.substr(dot + 1);
    if (!doc.contains(section) || !doc[section].is_object())
      Fail(where, section, "missing section");
    const Json& sec = doc[section];
    if (!sec.contains(name)) Fail(where, key, std::string("missing (unit ") + e.unit + ")");
    const Json& v = sec[name];
    if (!v.is_number()) Fail(where, key, "must be a number");
    const double x = v.get<double>();
    if (!std::isfinite(x) || x < e.min || x > e.max) {
      std::ostringstream msg;
      msg << "value " << x << " " << e.unit << " out of range [" << e.min << ", " << e.max << "]";
      Fail(where, key, msg.str());
    }
    if (auto* d = std::get_if<double*>(&e.field)) {
      **d = x;
    } else {
      if (std::floor(x) != x) Fail(where, key, "must be a whole number");
      *std::get<int*>(e.field) = static_cast<int>(x);
    }
  }
  // The one array-valued key.
  known.insert("controller.action_levels_deg");
  const Json* levels = doc.contains("controller") ? &doc["controller"] : nullptr;
  if (levels == nullptr || !levels->contains("action_levels_deg")) {
    Fail(where, "controller.action_levels_deg", "missing (unit deg)");
  }
  const Json& arr = (*levels)["action_levels_deg"];
  if (!arr.is_array() || arr.size() < 2 || arr.size() > 9) {
    Fail(where, "controller.action_levels_deg", "must be an array of 2..9 numbers");
  }
  p.controller.action_levels_deg.clear();
  for (const Json& v : arr) {
    if (!v.is_number()) Fail(where, "controller.action_levels_deg", "must hold numbers");
    p.controller.action_levels_deg.push_back(v.get<double>());
  }
  // Unknown keys are typos until proven otherwise.
  for (auto sec = doc.begin(); sec != doc.end(); ++sec) {
    if (sec.key().rfind('_', 0) == 0) continue;
    if (!sec->is_object()) Fail(where, sec.key(), "unknown key");
    for (auto it = sec->begin(); it != sec->end(); ++it) {
      const std::string full = sec.key() + "." + it.key();
      if (it.key().rfind('_', 0) != 0 && known.count(full) == 0) Fail(where, full, "unknown key");
    }
  }
  CheckConsistency(p, where);
  return p;
}

RobotParams LoadRobotParams(const std::string& path, const std::vector<ParamOverride>& overrides) {
  std::string text;
  try {
    text = ReadWholeFile(path, "robot parameter file");
  } catch (const std::runtime_error& e) {
    throw ParamError(e.what());
  }
  return ParseRobotParams(text, path, overrides);
}

std::string DescribeRobotParamSchema() {
  RobotParams p{};
  std::ostringstream out;
  char line[256];
  for (const Entry& e : Schema(&p)) {
    std::snprintf(line, sizeof line, "%-36s %12.10g %-18s [%g, %g]  %s\n", e.key, e.def, e.unit,
                  e.min, e.max, e.doc);
    out << line;
  }
  out << "controller.action_levels_deg          [-90,-45,0,45,90] deg  each within "
         "+-waist.joint_limit_deg; actions = levels^2\n";
  return out.str();
}

std::string DefaultRobotParamsPath() {
  if (const char* env = std::getenv("FELIS_ROBOT_PARAMS")) return env;
  return std::string(FELIS_SOURCE_DIR) + "/config/robot.json";
}

}  // namespace felis::sim

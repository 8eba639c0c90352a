// SPDX-License-Identifier: MIT
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "felis/sim/robot_params.hpp"

namespace felis::sim {
namespace {

std::string CommittedFile() {
  std::ifstream in(std::string(FELIS_SOURCE_DIR) + "/config/robot.json");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Expects parsing `doc` to fail with a message naming `key`.
void ExpectRejected(const nlohmann::json& doc, const std::string& key) {
  try {
    ParseRobotParams(doc.dump(), "test.json");
    FAIL() << "accepted a file that should fail on " << key;
  } catch (const ParamError& e) {
    EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
  }
}

TEST(RobotParams, CommittedFileEqualsSchemaDefaults) {
  const RobotParams file = ParseRobotParams(CommittedFile(), "robot.json");
  const RobotParams def = DefaultRobotParams();
  EXPECT_EQ(file.body.front_mass_kg, def.body.front_mass_kg);
  EXPECT_EQ(file.drop.gravity_m_s2, def.drop.gravity_m_s2);
  EXPECT_EQ(file.drop.physics_dt_s, def.drop.physics_dt_s);
  EXPECT_EQ(file.servo.encoder_bits, def.servo.encoder_bits);
  EXPECT_EQ(file.controller.action_levels_deg, def.controller.action_levels_deg);
  // Every schema row's default appears in the file (the describe text lists them all).
  const nlohmann::json doc = nlohmann::json::parse(CommittedFile());
  std::istringstream rows(DescribeRobotParamSchema());
  std::string key;
  double value = 0;
  int n = 0;
  while (rows >> key >> value) {
    const auto dot = key.find('.');
    ASSERT_TRUE(doc[key.substr(0, dot)].contains(key.substr(dot + 1))) << key;
    EXPECT_DOUBLE_EQ(doc[key.substr(0, dot)][key.substr(dot + 1)].get<double>(), value) << key;
    rows.ignore(1 << 12, '\n');
    ++n;
  }
  EXPECT_GT(n, 40);
}

TEST(RobotParams, PaperDefaults) {
  const RobotParams p = DefaultRobotParams();
  EXPECT_DOUBLE_EQ(p.drop.gravity_m_s2 * 4.0, 9.80665);  // g/4
  EXPECT_DOUBLE_EQ(p.drop.servo_dt_s, 0.02);
  EXPECT_DOUBLE_EQ(p.drop.policy_dt_s, 0.1);
  EXPECT_LE(p.drop.physics_dt_s, 0.001);
  EXPECT_DOUBLE_EQ(p.controller.kp_per_s, 18.0);
  EXPECT_DOUBLE_EQ(p.controller.kd, 0.1);
  EXPECT_EQ(p.ActionCount(), 25);
}

TEST(RobotParams, MissingKeyIsNamed) {
  nlohmann::json doc = nlohmann::json::parse(CommittedFile());
  doc["servo"].erase("torque_limit_n_m");
  ExpectRejected(doc, "servo.torque_limit_n_m");
}

TEST(RobotParams, OutOfRangeIsNamed) {
  nlohmann::json doc = nlohmann::json::parse(CommittedFile());
  doc["drop"]["physics_dt_s"] = 0.01;  // > 1 ms: momentum drift would let the cat cheat
  ExpectRejected(doc, "drop.physics_dt_s");
  doc = nlohmann::json::parse(CommittedFile());
  doc["body"]["front_mass_kg"] = -0.1;
  ExpectRejected(doc, "body.front_mass_kg");
}

TEST(RobotParams, WrongTypeUnknownKeyAndBadJson) {
  nlohmann::json doc = nlohmann::json::parse(CommittedFile());
  doc["imu"]["rate_hz"] = "fast";
  ExpectRejected(doc, "imu.rate_hz");
  doc = nlohmann::json::parse(CommittedFile());
  doc["servo"]["torque_limit_nm"] = 0.2;  // typo of a real key
  ExpectRejected(doc, "servo.torque_limit_nm");
  doc = nlohmann::json::parse(CommittedFile());
  doc["imu"]["rate_hz"] = 999.5;
  ExpectRejected(doc, "imu.rate_hz");
  EXPECT_THROW(ParseRobotParams("{ \"body\": ", "cut.json"), ParamError);
  EXPECT_THROW(LoadRobotParams("/nonexistent/robot.json"), ParamError);
}

TEST(RobotParams, InconsistentRatesAreRejected) {
  nlohmann::json doc = nlohmann::json::parse(CommittedFile());
  doc["drop"]["policy_dt_s"] = 0.05 + 0.0123;
  ExpectRejected(doc, "drop.policy_dt_s");
  doc = nlohmann::json::parse(CommittedFile());
  doc["controller"]["action_levels_deg"] = {-120.0, 0.0, 120.0};
  ExpectRejected(doc, "controller.action_levels_deg");
}

// Expects ParseRobotParams(text) to fail naming every string of `names`.
void ExpectTextRejected(const std::string& text, std::initializer_list<std::string> names) {
  try {
    ParseRobotParams(text, "test.json");
    FAIL() << "accepted: " << text.substr(0, 200);
  } catch (const ParamError& e) {
    for (const std::string& name : names) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  }
}

TEST(RobotParams, KeyGivenTwiceIsNamed) {
  // nlohmann::json keeps the later value: the file would say 0.099 and fly 5.0.
  std::string text = CommittedFile();
  const std::string key = "\"rear_mass_kg\": 0.099";
  const size_t at = text.find(key);
  ASSERT_NE(at, std::string::npos);
  text.insert(at + key.size(), ", \"rear_mass_kg\": 5.0");
  ExpectTextRejected(text, {"test.json", "body.rear_mass_kg", "given twice"});
  // The same name in two objects is two keys.
  EXPECT_NO_THROW(ParseRobotParams(CommittedFile(), "robot.json"));
}

TEST(RobotParams, NumberBeyondDoubleNamesFileAndKey) {
  std::string text = CommittedFile();
  const std::string key = "\"rear_mass_kg\": 0.099";
  const size_t at = text.find(key);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, key.size(), "\"rear_mass_kg\": 1e999");
  ExpectTextRejected(text, {"test.json", "body.rear_mass_kg", "1e999"});
}

TEST(RobotParams, UnreadableFileNamesPathAndReason) {
  try {
    LoadRobotParams(FELIS_SOURCE_DIR);  // a directory
    FAIL() << "read a directory";
  } catch (const ParamError& e) {
    EXPECT_NE(std::string(e.what()).find(std::string(FELIS_SOURCE_DIR) + ": cannot read"),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("directory"), std::string::npos) << e.what();
  }
  try {
    LoadRobotParams("/nonexistent/robot.json");
    FAIL() << "read a missing file";
  } catch (const ParamError& e) {
    EXPECT_NE(std::string(e.what()).find("No such file"), std::string::npos) << e.what();
  }
}

TEST(RobotParams, OverrideIsCheckedAsTheFileAndNamesTheOption) {
  const std::string path = std::string(FELIS_SOURCE_DIR) + "/config/robot.json";
  EXPECT_DOUBLE_EQ(LoadRobotParams(path, {{"drop.height_m", 0.5, "--height"}}).drop.height_m, 0.5);
  try {
    LoadRobotParams(path, {{"drop.height_m", -1.0, "--height"}});
    FAIL() << "accepted a negative height";
  } catch (const ParamError& e) {
    EXPECT_NE(std::string(e.what()).find("--height -1"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("drop.height_m"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace felis::sim

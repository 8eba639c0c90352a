// SPDX-License-Identifier: MIT
// The bus model: the in-process loop's view of the CAN quantization equals what the portable
// CAN board derives from the plant's frames.
#include <gtest/gtest.h>

#include <cmath>

#include "felis/can/decoder.hpp"
#include "felis/can/mit.hpp"
#include "felis/hal/canbus/units.hpp"
#include "felis/sim/bus_model.hpp"

namespace felis::sim {
namespace {

using hal::canbus::FromMitReply;
using hal::canbus::ToMitCommand;

// The in-process helpers must give exactly what the CAN board derives from the frames.
TEST(BusModel, FeedbackViaBusEqualsTheBoardsDecodeOfThePlantsFrame) {
  const can::MotorConfig m = can::DefaultServoConfig(2);
  for (double a = -1.9; a < 1.9; a += 0.0137) {
    const double v = a * 5.1;
    const can::Frame f = can::EncodeMitReply(m, ReplyFromPlant(m, a, v, 0.01), nullptr);
    can::Decoder dec(&m, 1);
    can::Message msg;
    ASSERT_EQ(dec.Decode(f, &msg), can::Status::kOk);
    const fw::ServoFeedback board = FromMitReply(msg.mit_reply, 77);
    const fw::ServoFeedback local = FeedbackViaBus(m, a, v, 0.01, 77);
    ASSERT_EQ(board.angle.raw(), local.angle.raw()) << a;
    ASSERT_EQ(board.velocity_rad_s.raw(), local.velocity_rad_s.raw()) << a;
    // And the bus costs at most half a 16-bit step (61 urad) plus the conversions' rounding.
    EXPECT_NEAR(static_cast<double>(local.angle.Signed()) * 2 * M_PI / 4294967296.0, a, 62e-6);
  }
}

TEST(BusModel, CommandViaBusIsWhatThePlantDecodes) {
  const can::MotorConfig m = can::DefaultServoConfig(1);
  fw::ServoCommand c;
  c.enabled = true;
  c.velocity_rad_s = fw::Q16::FromRaw(-300000);  // -4.5776 rad/s
  const can::Frame f = can::EncodeMitCommand(m, ToMitCommand(c, 20000), nullptr);
  can::MitCommand d;
  ASSERT_EQ(can::DecodeMitCommand(m, f, &d, nullptr), can::Status::kOk);
  EXPECT_EQ(CommandViaBus(m, c, 20000), VelocityFromCommand(d));
  EXPECT_NEAR(CommandViaBus(m, c, 20000), -300000 / 65536.0, 32.0 / 4095 / 2 + 1e-6);
  c.enabled = false;
  EXPECT_NEAR(CommandViaBus(m, c, 20000), 0.0, 32.0 / 4095 / 2 + 1e-6);
}

}  // namespace
}  // namespace felis::sim
// SPDX-License-Identifier: MIT
#include "felis/sim/device_bus.hpp"

#include "felis/can/messages.hpp"
#include "felis/sim/bus_model.hpp"

namespace felis::sim {

StepFrames DeviceFramesOfStep(const Plant& plant, uint32_t k, const can::MotorConfig* motors,
                              const FaultSchedule& faults, uint64_t seed) {
  const double t_s = plant.time_s(), release_s = plant.release_time_s();
  const uint16_t seq = static_cast<uint16_t>(k);
  const ImuRaw& imu = plant.imu();
  can::ImuVector gyro{seq, {}}, accel{seq, {}};
  for (int i = 0; i < 3; ++i) {
    gyro.raw[i] = ImuRawViaBus(imu.gyro[i]);
    accel.raw[i] = ImuRawViaBus(imu.accel[i]);
  }
  StepFrames out;
  out[0].frame = can::EncodeImuGyro(gyro);
  out[1].frame = can::EncodeImuAccel(accel);
  out[0].fate = FateOf(faults, seed, FaultDevice::kImu, out[0].frame.id, k, t_s, release_s);
  out[1].fate = FateOf(faults, seed, FaultDevice::kImu, out[1].frame.id, k, t_s, release_s);
  for (int j = 0; j < fw::kNumServos; ++j) {
    const ServoFeedback fb = plant.servo_feedback(j);
    DeviceFrame& d = out[2 + j];
    // The plant models no servo torque sensing: the reply carries 0 N m.
    d.frame = can::EncodeMitReply(
        motors[j], ReplyFromPlant(motors[j], fb.angle_rad, fb.velocity_rad_s, 0.0), nullptr);
    d.device = ServoDevice(j);
    d.fate = FateOf(faults, seed, d.device, d.frame.id,
                    uint64_t{k} * fw::kNumServos + static_cast<uint64_t>(j), t_s, release_s);
  }
  return out;
}

}  // namespace felis::sim

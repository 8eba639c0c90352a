// SPDX-License-Identifier: MIT
// Null CAN port: the QEMU MPS2 boards have no CAN controller. A real board replaces this file
// with its peripheral driver (see can_port.hpp).
#include "felis/hal/cortexm/can_port.hpp"

namespace felis::hal::cortexm {

bool CanPortInit(uint32_t /*bitrate_bps*/) {
  return false;
}
bool CanPortSend(const can::Frame& /*frame*/) {
  return false;
}
bool CanPortReceive(can::Frame* /*frame*/) {
  return false;
}

}  // namespace felis::hal::cortexm

// SPDX-License-Identifier: MIT
// The outputs of felis's jobs as WorkPool bytes (work_pool.hpp): every field, bit for bit, so a
// result computed in another process is the one computed here.
#pragma once

#include "felis/sim/closed_loop.hpp"
#include "felis/sim/rollout.hpp"
#include "felis/sim/work_pool.hpp"

namespace felis::sim {

void Pack(const LandingReport& r, Packer* p);
LandingReport UnpackLanding(Unpacker* u);

void Pack(const Flight& f, Packer* p);
Flight UnpackFlight(Unpacker* u);

void Pack(const RolloutDrop& d, Packer* p);
RolloutDrop UnpackRolloutDrop(Unpacker* u);

}  // namespace felis::sim

// SPDX-License-Identifier: MIT
// The landing as JSON, one definition for every command that prints or embeds one.
#pragma once

#include <nlohmann/json.hpp>

#include "felis/sim/plant.hpp"

namespace felis::tools {

// A fall that never touched the ground has no landing posture: its psi, theta, tilt, fall time
// and first contact are null, never the zeros of an empty report (0 deg would read as perfect).
inline nlohmann::json LandingJson(const sim::LandingReport& r) {
  const nlohmann::json none = nullptr;
  return {{"landed", r.landed},
          {"on_feet", r.on_feet},
          {"fall_time_s", r.landed ? nlohmann::json(r.fall_time_s) : none},
          {"psi_deg", r.landed ? nlohmann::json(r.psi_deg) : none},
          {"theta_deg", r.landed ? nlohmann::json(r.theta_deg) : none},
          {"tilt_deg", r.landed ? nlohmann::json(r.tilt_deg) : none},
          {"first_contact", r.landed ? nlohmann::json(r.first_contact_box) : none},
          {"angmom_drift", r.angmom_drift_kg_m2_s},
          {"peak_body_angmom", r.peak_body_angmom_kg_m2_s}};
}

}  // namespace felis::tools

// SPDX-License-Identifier: MIT
// The landing as JSON, one definition for every command that prints or embeds one.
#pragma once

#include <nlohmann/json.hpp>

#include "felis/sim/plant.hpp"

namespace felis::tools {

inline nlohmann::json LandingJson(const sim::LandingReport& r) {
  return {{"landed", r.landed},
          {"on_feet", r.on_feet},
          {"fall_time_s", r.fall_time_s},
          {"psi_deg", r.psi_deg},
          {"theta_deg", r.theta_deg},
          {"tilt_deg", r.tilt_deg},
          {"first_contact", r.first_contact_box},
          {"angmom_drift", r.angmom_drift_kg_m2_s},
          {"peak_body_angmom", r.peak_body_angmom_kg_m2_s}};
}

}  // namespace felis::tools

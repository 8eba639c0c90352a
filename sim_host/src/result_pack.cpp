// SPDX-License-Identifier: MIT
#include "felis/sim/result_pack.hpp"

namespace felis::sim {

// A field added to these types must be packed below too; the sizes here make that a build
// error rather than a value silently lost between processes.
static_assert(sizeof(LandingReport) == 88 && sizeof(Flight) == 192 && sizeof(RolloutSample) == 32,
              "a result type changed: update its Pack and Unpack");

void Pack(const LandingReport& r, Packer* p) {
  p->Put(r.landed);
  p->Put(r.on_feet);
  p->Put(r.fall_time_s);
  p->Put(r.psi_deg);
  p->Put(r.theta_deg);
  p->Put(r.tilt_deg);
  p->PutString(r.first_contact_box);
  p->Put(r.angmom_drift_kg_m2_s);
  p->Put(r.peak_body_angmom_kg_m2_s);
}

LandingReport UnpackLanding(Unpacker* u) {
  LandingReport r;
  r.landed = u->Get<bool>();
  r.on_feet = u->Get<bool>();
  r.fall_time_s = u->Get<double>();
  r.psi_deg = u->Get<double>();
  r.theta_deg = u->Get<double>();
  r.tilt_deg = u->Get<double>();
  r.first_contact_box = u->GetString();
  r.angmom_drift_kg_m2_s = u->Get<double>();
  r.peak_body_angmom_kg_m2_s = u->Get<double>();
  return r;
}

void Pack(const Flight& f, Packer* p) {
  Pack(f.landing, p);
  p->PutVector(f.decisions);
  p->Put(f.final_phase);
  p->Put(f.released);
  p->Put(f.bus);  // plain numbers (trivially copyable)
}

Flight UnpackFlight(Unpacker* u) {
  Flight f;
  f.landing = UnpackLanding(u);
  f.decisions = u->GetVector<PolicyDecision>();
  f.final_phase = u->Get<fw::Phase>();
  f.released = u->Get<bool>();
  f.bus = u->Get<BusFlightReport>();
  return f;
}

void Pack(const RolloutDrop& d, Packer* p) {
  p->Put(d.psi0_deg);
  p->Put(d.theta0_deg);
  Pack(d.landing, p);
  p->Put<uint64_t>(d.samples.size());
  for (const RolloutSample& s : d.samples) {
    p->Put(s.state);
    p->Put(s.action);
    p->PutVector(s.cost_deg);
  }
}

RolloutDrop UnpackRolloutDrop(Unpacker* u) {
  RolloutDrop d;
  d.psi0_deg = u->Get<double>();
  d.theta0_deg = u->Get<double>();
  d.landing = UnpackLanding(u);
  d.samples.resize(u->Count(sizeof(uint32_t) + sizeof(uint16_t) + sizeof(uint64_t)));
  for (RolloutSample& s : d.samples) {
    s.state = u->Get<uint32_t>();
    s.action = u->Get<uint16_t>();
    s.cost_deg = u->GetVector<double>();
  }
  return d;
}

}  // namespace felis::sim

// SPDX-License-Identifier: MIT
#include "felis/sim/faults.hpp"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace felis::sim {
namespace {

// SplitMix64 (Steele, Lea, Flood 2014): a well-mixed 64-bit hash of one word.
uint64_t SplitMix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

[[noreturn]] void Refuse(const std::string& item, const std::string& why) {
  throw FaultSpecError("'" + item + "': " + why);
}

// A finite decimal number (no sign, no hex, no nan or inf) within [lo, hi].
double Number(const std::string& item, const std::string& text, double lo, double hi) {
  const bool decimal = !text.empty() &&
                       text.find_first_not_of("0123456789.eE+-") == std::string::npos &&
                       (text[0] >= '0' && text[0] <= '9');
  char* end = nullptr;
  const double v = decimal ? std::strtod(text.c_str(), &end) : 0.0;
  if (!decimal || end != text.c_str() + text.size() || !std::isfinite(v))
    Refuse(item, "'" + text + "' is not a number");
  if (v < lo || v > hi) {
    std::ostringstream range;
    range << "must be in [" << lo << ", " << hi << "]";
    Refuse(item, range.str());
  }
  return v;
}

std::string Shortest(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

bool DeviceOf(const std::string& name, FaultDevice* d) {
  for (int i = 0; i < kFaultDevices; ++i) {
    if (name == FaultDeviceName(static_cast<FaultDevice>(i))) {
      *d = static_cast<FaultDevice>(i);
      return true;
    }
  }
  return false;
}

void ParseItem(const std::string& item, FaultSchedule* f, bool* loss_seen, bool* latency_seen) {
  const size_t eq = item.find('='), at = item.find('@');
  FaultDevice d;
  if (eq != std::string::npos) {
    const std::string key = item.substr(0, eq), value = item.substr(eq + 1);
    bool* seen = key == "loss" ? loss_seen : key == "latency" ? latency_seen : nullptr;
    if (seen == nullptr) Refuse(item, "unknown key (loss=F or latency=MS)");
    if (*seen) Refuse(item, key + " given twice");
    *seen = true;
    if (key == "loss") f->frame_loss = Number(item, value, 0.0, kMaxFrameLoss);
    if (key == "latency") f->latency_ms = Number(item, value, 0.0, kMaxLatencyMs);
    return;
  }
  if (!DeviceOf(item.substr(0, at), &d))
    Refuse(item, "unknown item (servo1@T, servo2@T, imu@T, loss=F, latency=MS or none)");
  Silence& s = f->of(d);
  if (s.on) Refuse(item, std::string(FaultDeviceName(d)) + " given twice");
  s.on = true;
  if (at == std::string::npos) return;  // silent from 0
  const std::string when = item.substr(at + 1);
  if (when == "release") {
    s.at_release = true;
  } else {
    s.at_s = Number(item, when, 0.0, kMaxSilenceAtS);
  }
}

}  // namespace

const char* FaultDeviceName(FaultDevice d) {
  switch (d) {
    case FaultDevice::kServo1:
      return "servo1";
    case FaultDevice::kServo2:
      return "servo2";
    case FaultDevice::kImu:
      return "imu";
  }
  return "?";
}

bool FaultSchedule::Any() const {
  for (const Silence& s : silence) {
    if (s.on) return true;
  }
  return frame_loss > 0.0 || latency_ms > 0.0;
}

bool FaultSchedule::Silenced(FaultDevice d, double t_s, double release_s) const {
  const Silence& s = of(d);
  // From the release: at the tick the plant releases (plant.cpp, the same tolerance on its
  // summed time).
  return s.on && (s.at_release ? t_s >= release_s - 1e-12 : t_s >= s.at_s);
}

bool FrameLost(double loss, uint64_t seed, uint32_t can_id, uint64_t stream_index) {
  if (loss <= 0.0) return false;
  const uint64_t h = SplitMix64(SplitMix64(seed ^ 0xD509F4A3C1E2B6A7ULL) ^
                                (uint64_t{can_id} << 48) ^ stream_index);
  return static_cast<double>(h >> 11) * 0x1.0p-53 < loss;  // top 53 bits: uniform in [0, 1)
}

FrameFate FateOf(const FaultSchedule& f, uint64_t seed, FaultDevice device, uint32_t can_id,
                 uint64_t stream_index, double t_s, double release_s) {
  if (f.Silenced(device, t_s, release_s)) return FrameFate::kSilenced;
  return FrameLost(f.frame_loss, seed, can_id, stream_index) ? FrameFate::kLost : FrameFate::kSent;
}

uint32_t LatencyTicks(const FaultSchedule& f, uint32_t imu_period_us) {
  if (f.latency_ms <= 0.0) return 0;
  const double ticks = f.latency_ms * 1000.0 / static_cast<double>(imu_period_us);
  return static_cast<uint32_t>(std::ceil(ticks - 1e-9));
}

FaultSchedule ParseFaultSpec(const std::string& spec) {
  FaultSchedule f;
  if (spec == "none") return f;
  if (spec.empty()) throw FaultSpecError("empty (none, or items such as servo1@release,loss=0.05)");
  bool loss_seen = false, latency_seen = false;
  size_t begin = 0;
  for (;;) {
    const size_t comma = spec.find(',', begin);
    const std::string item = spec.substr(begin, comma == std::string::npos ? comma : comma - begin);
    if (item.empty()) throw FaultSpecError("'" + spec + "': an empty item");
    if (item == "none") Refuse(item, "none cannot be combined with other items");
    ParseItem(item, &f, &loss_seen, &latency_seen);
    if (comma == std::string::npos) break;
    begin = comma + 1;
  }
  return f;
}

std::string FaultSpecText(const FaultSchedule& f) {
  std::string out;
  auto add = [&out](const std::string& item) { out += (out.empty() ? "" : ",") + item; };
  for (int i = 0; i < kFaultDevices; ++i) {
    const Silence& s = f.silence[i];
    if (!s.on) continue;
    const std::string name = FaultDeviceName(static_cast<FaultDevice>(i));
    add(name + "@" + (s.at_release ? std::string("release") : Shortest(s.at_s)));
  }
  if (f.frame_loss > 0.0) add("loss=" + Shortest(f.frame_loss));
  if (f.latency_ms > 0.0) add("latency=" + Shortest(f.latency_ms));
  return out.empty() ? "none" : out;
}

}  // namespace felis::sim

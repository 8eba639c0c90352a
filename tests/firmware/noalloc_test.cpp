// SPDX-License-Identifier: MIT
// No allocation: operator new and malloc are replaced by versions that fail the test while
// armed; the controller then runs 10^5 ticks through held, falling and landed phases (and a
// second run into a fault). Plain main(), no GoogleTest: the framework allocates.
#include <cstdio>
#include <cstdlib>
#include <new>
#include <vector>

#include "felis/fw/controller.hpp"
#include "synthetic_table.hpp"

// The replacements below pair new with malloc on purpose.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

namespace {
bool g_armed = false;
int g_allocations = 0;
void Note() {
  if (g_armed) ++g_allocations;
}
}  // namespace

void* operator new(std::size_t n) {
  Note();
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  return operator new(n);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}

#if !defined(__SANITIZE_ADDRESS__)
// glibc: forward to the real allocator, counting calls made while armed.
extern "C" void* __libc_malloc(std::size_t);
extern "C" void* __libc_calloc(std::size_t, std::size_t);
extern "C" void* __libc_realloc(void*, std::size_t);
extern "C" void* malloc(std::size_t n) {
  Note();
  return __libc_malloc(n);
}
extern "C" void* calloc(std::size_t a, std::size_t b) {
  Note();
  return __libc_calloc(a, b);
}
extern "C" void* realloc(void* p, std::size_t n) {
  Note();
  return __libc_realloc(p, n);
}
#endif

int main() {
  using namespace felis::fw;
  const std::vector<uint8_t> table = felis::test::SyntheticPaperTable(5, kValueInt16);
  static Controller c(DefaultControllerConfig());
  // Self-check: the detector sees an allocation (so this test can fail).
  g_armed = true;
  delete new int(1);
  std::free(std::malloc(16));
  g_armed = false;
  const int expected = 1
#if !defined(__SANITIZE_ADDRESS__)
                       + 2  // operator new's own malloc, and the explicit malloc
#endif
      ;
  if (g_allocations != expected) {
    std::printf("FAIL: allocation detector saw %d of %d\n", g_allocations, expected);
    return 1;
  }
  g_allocations = 0;
  g_armed = true;
  uint32_t checksum = 0;
  for (int run = 0; run < 2; ++run) {
    if (c.Start(table.data(), table.size()) != QTableError::kOk) return 2;
    for (uint32_t i = 0; i < 50000; ++i) {
      TickInputs in;
      in.now_us = i * 1000;
      in.imu_fresh = !(run == 1 && i > 40000);  // run 1 ends in an IMU fault
      in.imu.timestamp_us = in.now_us;
      const uint32_t phase_t = i % 5000;
      in.imu.gyro_raw[0] = static_cast<int16_t>(phase_t > 300 ? 6000 : 3);
      in.imu.accel_raw[2] =
          static_cast<int16_t>(phase_t < 300 ? -512 : (phase_t == 1200 ? 30000 : 20));
      for (int s = 0; s < kNumServos; ++s) {
        in.servo_fresh[s] = true;
        in.servo[s].angle = BinaryAngle::FromRaw(i * 99991u);
        in.servo[s].timestamp_us = in.now_us;
      }
      const TickOutputs out = c.Step(in);
      checksum = checksum * 31u + out.cmd[0].velocity_rad_s.raw() + out.telemetry.state_index;
    }
  }
  g_armed = false;
  std::printf("100000 ticks, %d allocations, checksum %08x\n", g_allocations, checksum);
  return g_allocations == 0 ? 0 : 1;
}

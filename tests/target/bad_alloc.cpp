// SPDX-License-Identifier: MIT
// Gate self-test, deliberately bad: allocates with operator new. It gets its own _sbrk so it
// even links; check_image.sh must still reject it by symbol (expect_status.cmake wants 1).
#include <cstddef>
#include <cstdint>

extern "C" void* _sbrk(std::ptrdiff_t) {
  return reinterpret_cast<void*>(-1);
}

volatile int32_t g_value = 5;
int32_t* volatile g_escape = nullptr;  // the allocation escapes, so it cannot be elided

int main() {
  g_escape = new int32_t(g_value);
  const int32_t v = *g_escape;
  delete g_escape;
  return v == 5 ? 0 : 1;
}

// SPDX-License-Identifier: MIT
// Gate self-test for the FPU-less build, deliberately bad: single and double arithmetic that
// the Cortex-M3 can only do through __aeabi_f*/__aeabi_d* helpers; check_image.sh --no-float
// must reject the image (expect_status.cmake wants 1).
volatile float g_f = 1.5f;
volatile double g_d = 2.5;

int main() {
  return static_cast<int>(g_f * 3.0f + static_cast<float>(g_d * g_d)) == 9 ? 0 : 1;
}

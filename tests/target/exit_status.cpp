// SPDX-License-Identifier: MIT
// Harness self-test: returns 3. expect_status.cmake checks that exactly 3 comes back through
// qemu-run.sh, so a failing target test really fails ctest (and no test passes by accident).
int main() {
  return 3;
}

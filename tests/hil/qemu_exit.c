/* SPDX-License-Identifier: MIT */
/* qemu_exit N: writes N to the isa-debug-exit port 0xf4; QEMU then exits with (N << 1) | 1. */
#include <stdio.h>
#include <stdlib.h>
#include <sys/io.h>

int main(int argc, char** argv) {
  if (ioperm(0xf4, 4, 1)) {
    perror("ioperm");
    return 1;
  }
  outl((unsigned)atoi(argc > 1 ? argv[1] : "0"), 0xf4);
  return 0;
}

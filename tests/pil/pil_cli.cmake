# SPDX-License-Identifier: MIT
# felis pil: what goes wrong is said clearly, with a non-zero exit: no image, not an ARM image,
# no QEMU, a machine QEMU does not know, and an image that stops without flying (its console
# is shown). -DFELIS=felis -DIMAGE_DIR=<cross build>/bin
include(${CMAKE_CURRENT_LIST_DIR}/../sim/cli_helpers.cmake)

expect_fail("no such file" pil --image ${IMAGE_DIR}/no-such-image.elf)
expect_fail("not a 32-bit ARM executable" pil --image ${FELIS})
expect_fail("not found or not executable" pil --image ${IMAGE_DIR}/felis-fw.elf
            --qemu /nonexistent/qemu-system-arm)
expect_fail("QEMU ended before connecting" pil --image ${IMAGE_DIR}/felis-fw.elf
            --machine no-such-machine)
# The self-test image boots on the same board but never says hello: it prints its verdict and
# exits, and felis pil must say so, showing that console line.
expect_fail("the image stopped before the end of its flight" pil --image
            ${IMAGE_DIR}/felis-fw-selftest.elf)
expect_fail("felis-fw-selftest mps2-" pil --image ${IMAGE_DIR}/felis-fw-selftest.elf)
expect_fail("--silence-at-s needs" pil --image ${IMAGE_DIR}/felis-fw.elf --silence-at-s 0.1)
expect_fail("latency-ms" pil --image ${IMAGE_DIR}/felis-fw.elf --latency-ms 5)

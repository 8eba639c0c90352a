#!/bin/sh
# SPDX-License-Identifier: MIT
# The M4 flight image as a node on a real SocketCAN interface: boots the HIL VM
# (tests/hil/run_vcan.sh --mcu) with the image's UART on the VM's ttyS2 and runs
# hil_slcan_pil.sh there. Usage: run_hil_slcan.sh CROSS_BUILD FELIS QEMU_EXIT WORK
set -eu
here=$(cd "$(dirname "$0")" && pwd)
build=$1 felis=$2 qemu_exit=$3 work=$4
image=$build/bin/felis-fw.elf
policy=$(cat "$build/bin/felis-fw.policy.txt")
[ -f "$image" ] && [ -f "$policy" ] || { echo "HIL FAIL: no $image or its table"; exit 1; }
mkdir -p "$work/aux"
basename "$policy" > "$work/aux/mcu_policy"
exec "$here/../hil/run_vcan.sh" --work "$work" --qemu-exit "$qemu_exit" --mcu "$image" \
  --aux "$felis" --aux "$here/../../config/robot.json" --aux "$policy" \
  --aux "$work/aux/mcu_policy" --aux "$(command -v slcand)" --aux "$(command -v candump)" \
  -- "$here/hil_slcan_pil.sh"

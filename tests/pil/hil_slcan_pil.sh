#!/bin/sh
# SPDX-License-Identifier: MIT
# Runs inside the HIL VM (tests/hil/run_vcan.sh --mcu ELF): the Cortex-M4 flight image, in its
# own qemu-system-arm on the host, is a node on a real SocketCAN interface. Its slcan UART
# arrives here as /dev/ttyS2; slcand (can-utils) attaches it as slcan0 through the kernel's
# slcan driver, `felis plant --can slcan0 --lockstep` flies the plant against it, and candump
# records the bus as for any other node. The landing must equal, byte for byte, what
# `felis drop --policy P --json` prints here, P being the table the image embeds.
# Files in /aux (run_vcan.sh --aux): felis, robot.json, the table, mcu_policy (its file name),
# slcand, candump. Usage: hil_slcan_pil.sh [--iface IGNORED] [--log-dir DIR]
log_dir=/tmp
while [ $# -gt 0 ]; do
  case "$1" in
    --log-dir) log_dir=$2; shift 2 ;;
    *) shift ;;
  esac
done
aux=${FELIS_HIL_AUX:-/aux}
fail() { echo "HIL_SLCAN FAIL: $*"; exit 1; }
policy=$aux/$(cat "$aux/mcu_policy")
[ -f "$policy" ] || fail "no table $policy"

# -o open the channel, -c close it first, -s8 1 Mbit/s (what a USB adapter would be told; the
# emulated line has no bit rate), -F stay in the foreground (as our child).
"$aux/slcand" -o -c -s8 -F /dev/ttyS2 slcan0 &
slcand_pid=$!
i=0
until ip link show slcan0 >/dev/null 2>&1; do
  i=$((i + 1)); [ $i -gt 50 ] && fail "slcand did not create slcan0"
  sleep 0.1
done
ip link set slcan0 up || fail "ip link set slcan0 up"
"$aux/candump" -L slcan0 > "$log_dir/hil_slcan_candump.log" &
candump_pid=$!

"$aux/felis" --robot "$aux/robot.json" drop --policy "$policy" --json > /tmp/slcan_expected.json
t0=$(cut -d' ' -f1 /proc/uptime)
"$aux/felis" --robot "$aux/robot.json" plant --can slcan0 --lockstep --hello-timeout 120 \
  --log "$log_dir/hil_slcan_plant.log" > /tmp/slcan_plant.json &
plant_pid=$!
sleep 0.5
echo "MCU_READY"  # run_vcan.sh starts the image now
wait $plant_pid; plant_rc=$?
t1=$(cut -d' ' -f1 /proc/uptime)
sleep 0.2
kill $candump_pid $slcand_pid 2>/dev/null
expected=$(head -n 1 /tmp/slcan_expected.json)
got=$(head -n 1 /tmp/slcan_plant.json)
echo "IN-PROCESS  $expected"
echo "SLCAN0 HIL  $got"
echo "BUS $(sed -n 2p /tmp/slcan_plant.json)"
echo "HIL_SLCAN wall time: plant over slcan0 $(awk -v a="$t0" -v b="$t1" 'BEGIN{printf "%.1f", b-a}') s (VM uptime clock)"
echo "candump saw $(wc -l < "$log_dir/hil_slcan_candump.log") frames on slcan0"
[ "$plant_rc" = 0 ] || [ "$plant_rc" = 2 ] || fail "felis plant exit $plant_rc"
[ -n "$got" ] && [ "$got" = "$expected" ] || fail "the landing over slcan0 differs from felis drop"
grep -q ' 7F1#' "$log_dir/hil_slcan_candump.log" || fail "candump saw no DONE frame from the MCU"
echo "HIL_SLCAN PASS"

#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# HIL benchmark: boots the vcan VM of tests/hil/run_vcan.sh once with the lockstep
# fall, the bus round-trip/throughput test and the real-time runs, and prints side by side:
#   - the same fall (paper policy, 180 deg, seed 1) flown in-process (`felis drop`, natively on
#     this host and inside the VM) and over vcan in lockstep (`felis plant --lockstep` +
#     `felis-fw --lockstep`, in the VM), wall time;
#   - MIT round trip (median, p99) and frames/s over vcan (hil_socketcan_test);
#   - the real-time runs' round trip and frame counts (hil_realtime_test, plant's JSON).
# Usage: tests/bench/hil/run_hil_bench.sh [BUILD_DIR]   (default build/host; build it first)
# Figures depend heavily on the host's load (the VM is TCG-emulated); they are printed, never
# asserted.
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/../../.." && pwd)
B=$(cd "${1:-$ROOT/build/host}" && pwd)
A=$B/tests/hil/aux
WORK=$B/bench-hil
for f in "$B/bin/felis" "$B/bin/felis-fw" "$B/bin/qemu_exit" "$B/bin/hil_fall_test" \
         "$B/bin/hil_socketcan_test" "$B/bin/hil_realtime_test" "$A/paper.qtab" "$A/extended.qtab"; do
  [ -e "$f" ] || { echo "run_hil_bench: $f missing: build $B first" >&2; exit 2; }
done
# Native in-process drop, best of 3 (the loop only: no VM).
native=$(for _ in 1 2 3; do
  s=$(date +%s.%N); "$B/bin/felis" --robot "$A/robot.json" drop --policy "$A/paper.qtab" --seed 1 --json >/dev/null || true
  awk -v a="$s" -v b="$(date +%s.%N)" 'BEGIN{printf "%.3f\n", b-a}'; done | sort -n | head -1)
FELIS_DBC=$ROOT/dbc/felis.dbc QEMU_TIMEOUT_S=${QEMU_TIMEOUT_S:-300} \
  "$ROOT/tests/hil/run_vcan.sh" --work "$WORK" --qemu-exit "$B/bin/qemu_exit" \
  --aux "$B/bin/felis-fw" --aux "$B/bin/felis" --aux "$A/robot.json" --aux "$A/paper.qtab" \
  --aux "$A/extended.qtab" -- "$B/bin/hil_fall_test" "$B/bin/hil_socketcan_test" \
  "$B/bin/hil_realtime_test" > "$WORK.out" 2>&1 || { tail -30 "$WORK.out"; echo "run_hil_bench: VM run failed" >&2; exit 1; }
C=$WORK/console.log
echo "== HIL benchmark ($(date -u +%F' '%H:%M) UTC, load $(cut -d' ' -f1-3 /proc/loadavg), VM: $(grep -o 'kernel [^)]*' "$WORK.out" | tail -1))"
grep -a '^HIL_FALL wall time' "$C" | sed -E 's/.*in-process ([0-9.]+) s, lockstep over vcan ([0-9.]+) s/\1 \2/' |
  while read -r vm_in lock; do
    printf '%-44s %8s s\n' "fall, in-process felis drop (native host)" "$native"
    printf '%-44s %8s s\n' "fall, in-process felis drop (in the VM)" "$vm_in"
    printf '%-44s %8s s   (%.1fx the in-VM in-process loop)\n' "fall, lockstep over vcan (plant + felis-fw)" "$lock" \
      "$(awk -v a="$lock" -v b="$vm_in" 'BEGIN{print a/b}')"
  done
grep -a '^LATENCY\|^THROUGHPUT\|^LOCKSTEP ' "$C" || true
# Real-time runs: the plant's bus report (second JSON line) from the copied files.
for j in "$WORK"/out/hil_rt*_plant.json "$WORK"/out/hil_loss5_plant.json; do
  [ -f "$j" ] || continue
  /usr/bin/python3 - "$j" <<'PY'
import json, os, sys
lines = open(sys.argv[1]).read().splitlines()
land, bus = json.loads(lines[0]), json.loads(lines[1])['bus']
rtt = bus.get('rtt_us')
r = (f"rtt median {rtt['median']:.0f} p99 {rtt['p99']:.0f} max {rtt['max']:.0f} us wall (n {rtt['n']})"
     if rtt else 'no rtt (lockstep)')
print(f"{os.path.basename(sys.argv[1]):32s} {bus['mode']:9s} scale {bus.get('time_scale', 1):>2} "
      f"sent {bus['frames_sent']} recv {bus['frames_received']} dropped {bus['frames_dropped']} "
      f"silenced {bus['frames_silenced']} late {bus.get('late_steps', 0)}; {r}; "
      f"on_feet {land['on_feet']} tilt {land['tilt_deg']:.1f}")
PY
done

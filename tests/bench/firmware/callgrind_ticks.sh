#!/bin/sh
# SPDX-License-Identifier: MIT
# Instructions per 1 kHz controller tick on the host, from valgrind --tool=callgrind:
#   tests/bench/firmware/callgrind_ticks.sh build/<dir>/bin/felis_fw_tick_count [N]
# Prints one line per tick kind: kind, instructions per tick (Ir inside MeasuredTicks / N).
set -eu
bin=${1:?usage: callgrind_ticks.sh PATH/felis_fw_tick_count [N]}
n=${2:-2000}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for kind in held falling policy; do
  valgrind --tool=callgrind --callgrind-out-file="$tmp/cg.$kind" \
    --toggle-collect=MeasuredTicks "$bin" "$kind" "$n" >"$tmp/log.$kind" 2>&1 || {
    cat "$tmp/log.$kind"
    exit 1
  }
  ir=$(sed -n 's/^summary: *\([0-9]*\).*/\1/p' "$tmp/cg.$kind")
  [ -n "$ir" ] || ir=$(sed -n 's/^totals: *\([0-9]*\).*/\1/p' "$tmp/cg.$kind")
  [ -n "$ir" ] || { echo "no instruction total for $kind" >&2; exit 1; }
  echo "$kind instructions_per_tick $((ir / n)) (Ir $ir over $n ticks)"
done

#!/bin/sh
# SPDX-License-Identifier: MIT
# gen_constants.py refuses a robot file with a missing key, naming the key.
set -u
gen=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
printf '{"imu": {"rate_hz": 1000}}\n' >"$tmp/robot.json"
if python3 "$gen" "$tmp/robot.json" "$tmp/out.hpp" 2>"$tmp/err"; then
  echo "FAIL: accepted an incomplete robot file"; exit 1
fi
grep -q "missing key 'imu.gyro_lsb_per_dps'" "$tmp/err" || { cat "$tmp/err"; exit 1; }
[ ! -e "$tmp/out.hpp" ] || { echo "FAIL: wrote output"; exit 1; }
echo ok

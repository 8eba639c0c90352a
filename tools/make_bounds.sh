#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Computes the physical bound (felis plan) of each drop of the Table II grid and writes
# config/policies/bounds.json, the data the demo report shows next to the policies.
#   tools/make_bounds.sh [FELIS] [BEAM] [REFINE]
set -euo pipefail
cd "$(dirname "$0")/.."
felis=${1:-build/host/bin/felis}
beam=${2:-1}
refine=${3:-0}
out=config/policies/bounds.json
tmp=$(mktemp)
echo '{"beam": '"$beam"', "refine": '"$refine"', "cases": [' > "$tmp"
first=1
for psi in 180 135 90 45 -45 -90 -135; do
  for theta in 0 15 -15; do
    line=$("$felis" plan --psi0 "$psi" --theta0 "$theta" --beam "$beam" --refine "$refine" --json 2>/dev/null)
    bound=$(python3 -c 'import json,sys; d=json.loads(sys.argv[1]); print(json.dumps({"psi0_deg": d["psi0_deg"], "theta0_deg": d["theta0_deg"], "bound_tilt_deg": d["tilt_deg"], "on_feet": d["on_feet"], "actions": d["actions"]}))' "$line")
    [ $first -eq 1 ] || echo ',' >> "$tmp"
    first=0
    echo "$bound" >> "$tmp"
    echo "bound ($psi, $theta): $bound" >&2
  done
done
echo ']}' >> "$tmp"
python3 -m json.tool "$tmp" > "$out"
rm -f "$tmp"
echo "wrote $out"

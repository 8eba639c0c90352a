#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# The extended policy and the physical bound over every drop orientation: felis eval --bound on
# the roll x pitch grid (rollgrid:STEP, noise and 10 % randomization as in the README's
# results), spread over MPI ranks, checkpointed in out/sphere/ (run it again to continue after
# an interrupt). Writes config/policies/sphere.json, the data of the demo report's sphere maps.
#   tools/make_sphere.sh [RANKS] [STEP] [FELIS]    (a hostfile: MPIRUN_ARGS="--hostfile FILE")
set -euo pipefail
cd "$(dirname "$0")/.."
ranks=${1:-$(nproc)}
step=${2:-15}
felis=${3:-build/host/bin/felis}
mkdir -p out/sphere
root=()
[ "$(id -u)" -eq 0 ] && root=(--allow-run-as-root)
# shellcheck disable=SC2086 # MPIRUN_ARGS is a list of mpirun options
mpirun "${root[@]}" --oversubscribe -np "$ranks" ${MPIRUN_ARGS:-} "$felis" eval --policy extended \
  --initial "rollgrid:$step" --randomize 10 --bound --checkpoint "out/sphere/bounds-$step.json" \
  --threads 1 --json > out/sphere/sphere.json.tmp
mv out/sphere/sphere.json.tmp config/policies/sphere.json
echo "wrote config/policies/sphere.json"

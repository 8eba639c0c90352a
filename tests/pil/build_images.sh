#!/bin/sh
# SPDX-License-Identifier: MIT
# Builds the flight image of a cross build tree for the processor-in-the-loop tests (ctest
# fixture pil.images), configuring the tree from its preset first if it is not configured yet.
# A failure here fails every pil test that needs the image: they never skip.
#   build_images.sh SOURCE_DIR BUILD_DIR PRESET
set -eu
src=$1 build=$2 preset=$3
if [ ! -f "$build/build.ninja" ] && [ ! -f "$build/Makefile" ]; then
  echo "pil: configuring $build (cmake --preset $preset)"
  (cd "$src" && cmake -S . -B "$build" --preset "$preset" >/dev/null)
fi
# felis-fw flies; pil.cli also runs felis-fw-selftest, which boots but never says hello.
echo "pil: building $build: felis-fw felis-fw-selftest"
cmake --build "$build" --target felis-fw felis-fw-selftest
for elf in felis-fw felis-fw-selftest; do
  test -f "$build/bin/$elf.elf" || { echo "pil: no $build/bin/$elf.elf after the build"; exit 1; }
done
test -f "$build/bin/felis-fw.policy.txt" || { echo "pil: no $build/bin/felis-fw.policy.txt"; exit 1; }

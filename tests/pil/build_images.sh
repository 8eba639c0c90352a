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
echo "pil: building $build: felis-fw"
cmake --build "$build" --target felis-fw
test -f "$build/bin/felis-fw.elf" || { echo "pil: no $build/bin/felis-fw.elf after the build"; exit 1; }
test -f "$build/bin/felis-fw.policy.txt" || { echo "pil: no $build/bin/felis-fw.policy.txt"; exit 1; }

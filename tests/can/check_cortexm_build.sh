#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Compiles the CAN codec for a Cortex-M3 (no FPU) with arm-none-eabi-g++ and fails if the
# objects reference any floating-point helper (__aeabi_f*/__aeabi_d*), allocation, exceptions
# or unwinding. Usage: ARM_GXX CODEC_DIR OUT_DIR
set -euo pipefail
gxx=$1 codec=$2 out=$3
nm=${gxx%g++}nm
mkdir -p "$out"
objs=()
for src in "$codec"/src/*.cpp; do
  obj="$out/$(basename "${src%.cpp}").o"
  "$gxx" -std=c++17 -mcpu=cortex-m3 -mthumb -mfloat-abi=soft -O2 -ffreestanding \
    -fno-exceptions -fno-rtti -Wall -Wextra -Werror -Wconversion -Wno-sign-conversion \
    -I"$codec/include" -c "$src" -o "$obj"
  objs+=("$obj")
done
undef=$("$nm" -u "${objs[@]}" | awk 'NF >= 2 {print $2}' | sort -u)
echo "undefined symbols of the Cortex-M3 codec objects:"; echo "${undef:-<none>}"
bad=$(echo "$undef" | grep -E '^(__aeabi_[fd]|__aeabi_.*2[fd]|malloc|free|calloc|realloc|_sbrk|_Zn[wa]|_Zd[la]|__cxa_|__gxx_personality|_Unwind_)' || true)
if [ -n "$bad" ]; then echo "FAIL: forbidden symbols:"; echo "$bad"; exit 1; fi
echo "PASS: no float helpers, no allocation, no exceptions"

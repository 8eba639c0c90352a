#!/bin/sh
# SPDX-License-Identifier: MIT
# Build gate on a linked Cortex-M image (run POST_BUILD, so a violation fails the build).
#
#   check_image.sh [--no-float] ELF
#
# Always: no allocation and no exception machinery in the image: no malloc family, sbrk,
# operator new/delete, C++ exception or unwinder symbols, RTTI, guarded/atexit statics, or
# printf (newlib's printf allocates). --no-float (the Cortex-M3 build): no soft-float helper
# (__aeabi_f*, __aeabi_d*, int<->float conversions, libgcc's __*sf*/__*df* routines); the
# firmware core is integer-only, so any of these means float crept in.
set -eu
no_float=0
if [ "${1:-}" = "--no-float" ]; then no_float=1; shift; fi
elf="$1"
nm_tool="${FELIS_NM:-arm-none-eabi-nm}"
syms=$("$nm_tool" "$elf" | awk 'NF >= 2 {print $NF}')

alloc_re='^(malloc|free|calloc|realloc|reallocf|memalign|aligned_alloc|posix_memalign|_malloc_r|_free_r|_calloc_r|_realloc_r|_sbrk|_sbrk_r|sbrk|__malloc_lock|_Zn[wa].*|_Zd[la].*|__cxa_throw|__cxa_rethrow|__cxa_allocate_exception|__cxa_begin_catch|__cxa_end_catch|__gxx_personality_v0|_Unwind_.*|__aeabi_unwind_cpp_pr[0-9]|__cxa_guard_.*|__cxa_atexit|atexit|__register_exitproc|__cxa_pure_virtual|_ZTI.*|_ZTS.*|printf|_printf_r|_vfprintf_r|_svfprintf_r|puts|_puts_r|__sinit)$'
float_re='^(__aeabi_(f|d|cf|cd|cdr|cfr)[a-z0-9]*|__aeabi_[a-z0-9]*2[fd][a-z0-9]*|__[a-z]+[sd]f[0-9]?|__float.*|__fix.*|__extend.*|__trunc.*)$'

status=0
hits=$(printf '%s\n' "$syms" | grep -E "$alloc_re" | sort -u || true)
if [ -n "$hits" ]; then
  echo "check_image: FAIL $elf: allocation/exception/RTTI symbols:" >&2
  printf '  %s\n' $hits >&2
  status=1
fi
if [ "$no_float" = 1 ]; then
  # __fixunsdfsi etc. are float; integer helpers (__aeabi_idiv, __aeabi_uldivmod, __clzsi2,
  # __muldi3 ...) do not match: their names end in si/di, not sf/df.
  fhits=$(printf '%s\n' "$syms" | grep -E "$float_re" | sort -u || true)
  if [ -n "$fhits" ]; then
    echo "check_image: FAIL $elf: floating-point helpers on an FPU-less build:" >&2
    printf '  %s\n' $fhits >&2
    status=1
  fi
fi
if [ "$status" = 0 ]; then
  if [ "$no_float" = 1 ]; then what="no heap/exception/RTTI symbols, no float helpers"
  else what="no heap/exception/RTTI symbols"; fi
  echo "check_image: OK $(basename "$elf"): $what"
fi
exit "$status"

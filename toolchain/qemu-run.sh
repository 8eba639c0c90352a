#!/bin/sh
# SPDX-License-Identifier: MIT
# Run a felis Cortex-M ELF in qemu-system-arm and return the guest's exit status.
#
#   qemu-run.sh --machine mps2-an386 [--timeout S] [--plugin LIB[,ARGS]] ELF [ARG...]
#
# ctest prepends "qemu-run.sh --machine M" to every target test (CMAKE_CROSSCOMPILING_EMULATOR).
# The guest talks semihosting (console, SYS_GET_CMDLINE = "ELF ARG...", host file reads) and
# ends with SYS_EXIT_EXTENDED, whose status becomes qemu's exit status, hence ours. UART0 is
# connected to our stdout (the firmware image prints its result line there). A guest that hangs
# is killed after the timeout (status 124); qemu's own errors give 1. Environment:
#   FELIS_QEMU_TIMEOUT_S  default timeout in seconds (60)
#   FELIS_QEMU_PLUGIN     TCG plugin "LIB,ARGS" (same as --plugin; used by the benchmark)
set -eu
machine=""
timeout_s="${FELIS_QEMU_TIMEOUT_S:-60}"
plugin="${FELIS_QEMU_PLUGIN:-}"
while [ $# -gt 0 ]; do
  case "$1" in
    --machine) machine="$2"; shift 2 ;;
    --timeout) timeout_s="$2"; shift 2 ;;
    --plugin) plugin="$2"; shift 2 ;;
    --) shift; break ;;
    -*) echo "qemu-run.sh: unknown option $1" >&2; exit 2 ;;
    *) break ;;
  esac
done
if [ -z "$machine" ] || [ $# -lt 1 ]; then
  echo "usage: qemu-run.sh --machine M [--timeout S] [--plugin LIB[,ARGS]] ELF [ARG...]" >&2
  exit 2
fi
elf="$1"
# Semihosting command line: each argument is one arg=...; a comma in QEMU options is doubled.
semi="enable=on,target=native"
for a in "$@"; do
  semi="$semi,arg=$(printf '%s' "$a" | sed 's/,/,,/g')"
done
set -- -M "$machine" -nodefaults -nographic -monitor none -serial stdio \
  -semihosting-config "$semi" -kernel "$elf"
if [ -n "$plugin" ]; then
  set -- "$@" -plugin "$plugin" -d plugin
fi
exec timeout --kill-after=5 "$timeout_s" qemu-system-arm "$@" </dev/null

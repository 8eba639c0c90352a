#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Runs felis' HIL test binaries on a vcan0 of a real Linux kernel and checks their candump logs.
#   - host kernel has CAN (vcan0 exists or `ip link add dev vcan0 type vcan` works): run there;
#   - otherwise (this machine, CI): boot Debian's own kernel (linux-image-amd64, -amd64 flavour)
#     in qemu-system-x86_64 (TCG) with a busybox initramfs that loads can, can-raw, can-dev and
#     vcan, creates vcan0 and runs the binaries. The result comes back three ways (isa-debug-exit
#     code, a second serial port, the console) and all must agree. If the VM cannot start, the
#     test FAILS: it never skips.
# Then the logs (copied out of the VM over the console) are read by python-can's LogReader and
# can-utils' log2asc, and the servo commands in them are decoded with the DBC's scaling and
# compared with the commands the test logged (check_logs.py).
# With --mcu ELF (always in the VM): a Cortex-M flight image joins the VM as a CAN node. It runs
# in its own qemu-system-arm on this host, its slcan UART (UART1, hal/cortexm) joined through a
# unix socket to the VM's third serial line, /dev/ttyS2, which the test attaches as a SocketCAN
# interface (slcand, the kernel's slcan module, loaded here). The image is started when the VM
# console says MCU_READY (the test has attached the line and started its plant), so none of
# its hellos fall on a line nobody reads; its console is printed after the run.
# Usage: run_vcan.sh --work DIR --qemu-exit BIN [--aux BIN]... [--mcu ELF] -- TEST_BIN...
# Env: FELIS_DBC (default: ../../dbc/felis.dbc), FELIS_HIL_FORCE_VM=1, QEMU_TIMEOUT_S (120),
#      QEMU_SMP (default 1: on a loaded host one vCPU is faster, because a frame to a process
#      on the other, halted vCPU waits for the host to schedule that vCPU's thread: measured
#      median round trip 144 us with 1 vCPU against 4-12 ms with 2, at load 7 on 2 cores),
#      FELIS_HIL_KERNEL (a vmlinuz to boot instead of Debian's; the harness's own test uses a
#      broken one to prove that a VM that cannot start fails the test)
set -euo pipefail
HERE=$(cd "$(dirname "$0")" && pwd)
WORK= QEMU_EXIT= AUX=() MCU=
while [ $# -gt 0 ]; do
  case "$1" in
    --work) WORK=$2; shift 2 ;;
    --qemu-exit) QEMU_EXIT=$2; shift 2 ;;
    --aux) AUX+=("$2"); shift 2 ;;  # helper binary the tests start (copied to /aux, not run)
    --mcu) MCU=$2; shift 2 ;;
    --) shift; break ;;
    *) echo "run_vcan: unknown argument $1" >&2; exit 2 ;;
  esac
done
[ -n "$WORK" ] && [ $# -gt 0 ] || { echo "usage: $0 --work DIR --qemu-exit BIN -- TEST_BIN..." >&2; exit 2; }
DBC=${FELIS_DBC:-$HERE/../../dbc/felis.dbc}
mkdir -p "$WORK"
OUT=$WORK/out; rm -rf "$OUT"; mkdir -p "$OUT"
t() { date +%s.%N; }
el() { awk -v a="$1" -v b="$(t)" 'BEGIN{printf "%.1f", b-a}'; }
fail() { echo "HIL FAIL: $*"; exit 1; }

# A test binary prints "NOTE <check> not tested: <why>" for a check it cannot run here (the
# iface down/up check without root). The rest passed, but the whole must not count as passed:
# exit 77, which ctest reports as skipped (SKIP_RETURN_CODE in tests/hil/CMakeLists.txt).
report_untested() {
  local notes
  notes=$(grep -E '^NOTE .*not tested' "$1" || true)
  [ -z "$notes" ] && return 0
  echo "$notes"
  echo "HIL SKIPPED: the checks above did not run; every other check passed ($2)"
  exit 77
}

check_logs() {
  local n=0
  for log in "$OUT"/*.log; do
    [ -f "$log" ] || continue
    n=$((n + 1))
    /usr/bin/python3 "$HERE/check_logs.py" --dbc "$DBC" --log "$log" || fail "log check $log"
  done
  [ "$n" -gt 0 ] || fail "no candump logs came back from the test"
}

# ---------- 1. host kernel with CAN: run directly ----------
host_vcan=0
if [ "${FELIS_HIL_FORCE_VM:-0}" != 1 ] && [ -z "$MCU" ]; then
  if ip link show vcan0 >/dev/null 2>&1; then
    ip link set vcan0 up 2>/dev/null || true; host_vcan=1
  elif ip link add dev vcan0 type vcan 2>/dev/null && ip link set vcan0 up; then
    host_vcan=1
  fi
fi
if [ "$host_vcan" = 1 ]; then
  echo "HIL: host kernel has CAN: running on the host's vcan0"
  # The tests find their helper files in FELIS_HIL_AUX (in the VM: /aux).
  mkdir -p "$WORK/aux"
  for b in ${AUX[@]+"${AUX[@]}"}; do cp "$b" "$WORK/aux/"; done
  export FELIS_HIL_AUX=$WORK/aux
  rc=0
  : > "$WORK/host-output.log"
  for b in "$@"; do
    set +e
    "$b" --iface vcan0 --log-dir "$OUT" 2>&1 | tee -a "$WORK/host-output.log"
    r=${PIPESTATUS[0]}
    set -e
    [ "$r" = 0 ] || rc=$r
  done
  [ "$rc" = 0 ] || fail "test binaries exit $rc on host vcan0"
  check_logs
  report_untested "$WORK/host-output.log" "host vcan0"
  echo "HIL PASS (host vcan0)"; exit 0
fi

# ---------- 2. QEMU VM with Debian's kernel ----------
echo "HIL: no CAN in this kernel ($(uname -r)): running in a QEMU VM"
command -v qemu-system-x86_64 >/dev/null || fail "qemu-system-x86_64 missing (tools/setup-debian.sh installs qemu-system-x86)"
# The initramfs holds busybox alone, without libraries: it must be the static build. Debian's
# busybox-static installs it as /bin/busybox (and replaces the dynamic busybox package).
command -v file >/dev/null || fail "the file command is missing (tools/setup-debian.sh installs the package file)"
[ -x /bin/busybox ] || fail "/bin/busybox missing (tools/setup-debian.sh installs busybox-static)"
busybox_kind=$(file -bL /bin/busybox)
case "$busybox_kind" in
  *"statically linked"* | *"static-pie linked"*) ;;
  *) fail "/bin/busybox is not statically linked ($busybox_kind): install busybox-static" ;;
esac
[ -n "$QEMU_EXIT" ] && [ -x "$QEMU_EXIT" ] || fail "qemu_exit helper missing"
T0=$(t)
KPKG=$(dpkg-query -W -f='${Depends}' linux-image-amd64 2>/dev/null | grep -oE 'linux-image-[0-9][^ ,]*-amd64' | head -1 || true)
[ -n "$KPKG" ] || fail "linux-image-amd64 is not installed (tools/setup-debian.sh installs it)"
KVER=${KPKG#linux-image-}
if [ -r "/boot/vmlinuz-$KVER" ] && [ -d "/lib/modules/$KVER/kernel/net/can" ]; then
  KROOT=""; VMLINUZ=/boot/vmlinuz-$KVER
else  # kernel package not unpacked on this host: take vmlinuz + CAN modules from the .deb
  KROOT=$WORK/kernel-$KVER; VMLINUZ=$KROOT/boot/vmlinuz-$KVER
  if [ ! -f "$VMLINUZ" ]; then
    mkdir -p "$WORK/dl" "$KROOT"
    (cd "$WORK/dl" && apt-get download -q "$KPKG" >/dev/null) || fail "cannot download $KPKG"
    dpkg-deb --fsys-tarfile "$WORK/dl/${KPKG}"_*.deb | tar -x -C "$KROOT" --wildcards \
      "./boot/vmlinuz-$KVER" "./lib/modules/$KVER/modules.*" \
      "./lib/modules/$KVER/kernel/net/can/*" "./lib/modules/$KVER/kernel/drivers/net/can/*"
    depmod -b "$KROOT" "$KVER"; rm -f "$WORK/dl/${KPKG}"_*.deb
  fi
fi
modprobe_dir=(); [ -n "$KROOT" ] && modprobe_dir=(-d "$KROOT")
[ -n "${FELIS_HIL_KERNEL:-}" ] && VMLINUZ=$FELIS_HIL_KERNEL

IR=$WORK/initramfs; rm -rf "$IR"
mkdir -p "$IR"/{bin,sbin,proc,sys,dev,tmp,test,aux,lib/modules}
cp /bin/busybox "$IR/bin/busybox"
: > "$IR/lib/modules/load.order"
modules="can can-raw can-dev vcan"
if [ -n "$MCU" ]; then
  [ -f "$MCU" ] || fail "--mcu $MCU: no such image"
  command -v qemu-system-arm >/dev/null || fail "qemu-system-arm missing (tools/setup-debian.sh installs qemu-system-arm)"
  # The QEMU machine the image names (the section its slcan frame port writes).
  MCU_MACHINE=$(readelf -p .felis.qemu_machine "$MCU" 2>/dev/null | awk '/\[/{print $NF; exit}')
  [ -n "$MCU_MACHINE" ] || fail "--mcu $MCU: the image names no QEMU machine (.felis.qemu_machine)"
  modules="$modules slcan"
fi
for m in $modules; do
  modprobe "${modprobe_dir[@]}" -S "$KVER" --show-depends "$m" | awk '$1=="insmod"{print $2}'
done | awk '!seen[$0]++' | while read -r ko; do
  b=$(basename "$ko")
  case "$b" in
    *.ko.xz)  xz -dc "$ko" > "$IR/lib/modules/${b%.xz}"; b=${b%.xz} ;;
    *.ko.zst) zstd -qdc "$ko" > "$IR/lib/modules/${b%.zst}"; b=${b%.zst} ;;
    *)        cp "$ko" "$IR/lib/modules/$b" ;;
  esac
  echo "$b" >> "$IR/lib/modules/load.order"
done
grep -q '^vcan.ko$' "$IR/lib/modules/load.order" || fail "vcan module not found for $KVER"
copy_with_libs() {  # binary + its shared libraries + ld-linux at the same absolute paths
  cp "$1" "$IR/$2"
  # A data file (robot.json, a policy) has no libraries: ldd and grep fail, that is fine.
  { ldd "$1" 2>/dev/null || true; } | { grep -oE '/[^ ]+' || true; } | while read -r lib; do
    mkdir -p "$IR$(dirname "$lib")"; cp -L "$lib" "$IR$lib"
  done
}
copy_with_libs "$QEMU_EXIT" sbin/qemu_exit
for b in "$@"; do copy_with_libs "$b" "test/$(basename "$b")"; done
for b in ${AUX[@]+"${AUX[@]}"}; do copy_with_libs "$b" "aux/$(basename "$b")"; done
cat > "$IR/init" <<'INIT'
#!/bin/busybox sh
/bin/busybox --install -s /bin
export PATH=/bin:/sbin
mount -t proc proc /proc; mount -t sysfs sys /sys; mount -t devtmpfs dev /dev
echo "VM_USERSPACE_UP uptime=$(cut -d' ' -f1 /proc/uptime)"
rc=0
for m in $(cat /lib/modules/load.order); do insmod /lib/modules/$m || rc=10; done
ip link add dev vcan0 type vcan || rc=11
ip link set vcan0 up || rc=12
if [ $rc -eq 0 ]; then
  mkdir -p /tmp/out
  for t in /test/*; do
    echo "RUN $t"; "$t" --iface vcan0 --log-dir /tmp/out; r=$?; echo "EXIT $t $r"
    [ $r -ne 0 ] && rc=$r
  done
  for f in /tmp/out/*; do
    [ -f "$f" ] || continue
    echo "FELIS_FILE_BEGIN $(basename "$f")"; cat "$f"; echo "FELIS_FILE_END"
  done
fi
echo "VCAN_RESULT rc=$rc uptime=$(cut -d' ' -f1 /proc/uptime)"
echo "rc=$rc" > /dev/ttyS1
/sbin/qemu_exit $rc
poweroff -f
INIT
chmod +x "$IR/init"
(cd "$IR" && find . | cpio -o -H newc --quiet | gzip -1) > "$WORK/initrd.gz"
echo "TIME kernel+initramfs: $(el "$T0") s ($KPKG, initrd $(du -h "$WORK/initrd.gz" | cut -f1))"

T0=$(t)
rm -f "$WORK/result.txt" "$WORK/console.log"
set +e
mcu_serial=()
if [ -n "$MCU" ]; then
  rm -f "$WORK/mcu.sock" "$WORK/mcu-console.txt" "$WORK/vm.done" "$WORK/console.raw"
  mcu_serial=(-chardev "socket,id=mcu,path=$WORK/mcu.sock,server=on,wait=off" -serial chardev:mcu)
  # Started in the background once the test in the VM is ready for it; it ends by itself
  # after the plant's CONTROL end (or when the VM's end of the socket goes away).
  (
    until grep -q '^MCU_READY' "$WORK/console.raw" 2>/dev/null; do
      [ -f "$WORK/vm.done" ] && exit 3  # the VM ended first: the MCU never ran
      sleep 0.2
    done
    echo "HIL: starting the MCU: qemu-system-arm -M $MCU_MACHINE $(basename "$MCU")"
    exec timeout "${QEMU_TIMEOUT_S:-120}" qemu-system-arm -M "$MCU_MACHINE" -nodefaults \
      -nographic -monitor none -chardev "file,id=con,path=$WORK/mcu-console.txt" \
      -serial chardev:con -chardev "socket,id=can0,path=$WORK/mcu.sock" -serial chardev:can0 \
      -semihosting-config enable=on,target=native -kernel "$MCU" </dev/null 2>"$WORK/mcu-qemu.stderr"
  ) &
  mcu_pid=$!
fi
timeout "${QEMU_TIMEOUT_S:-120}" qemu-system-x86_64 \
  -machine pc -accel tcg -cpu max -smp "${QEMU_SMP:-1}" -m 384M \
  -kernel "$VMLINUZ" -initrd "$WORK/initrd.gz" \
  -append "console=ttyS0 panic=-1 quiet loglevel=3" \
  -display none -no-reboot -nodefaults \
  -serial "file:$WORK/console.raw" -serial "file:$WORK/result.txt" ${mcu_serial[@]+"${mcu_serial[@]}"} \
  -device isa-debug-exit,iobase=0xf4,iosize=0x04 </dev/null
qrc=$?
if [ -n "$MCU" ]; then
  touch "$WORK/vm.done"
  mrc=0; wait "$mcu_pid" || mrc=$?
  [ "$mrc" = 3 ] && [ ! -f "$WORK/mcu-console.txt" ] && mrc=never
  echo "HIL: the MCU (qemu-system-arm) exit $mrc; its console:"
  tr -d '\r' < "$WORK/mcu-console.txt" 2>/dev/null | sed 's/^/  /' || true
fi
set -e
tr -d '\r' < "$WORK/console.raw" > "$WORK/console.log"
# Console without the copied files, for the ctest output.
awk '/^FELIS_FILE_BEGIN/{skip=1; print; next} /^FELIS_FILE_END/{skip=0} !skip' "$WORK/console.log"
echo "TIME qemu boot+test+shutdown: $(el "$T0") s; qemu exit $qrc; result port: $(tr -d '\r' < "$WORK/result.txt" 2>/dev/null)"
[ "$qrc" = 124 ] && fail "QEMU timed out after ${QEMU_TIMEOUT_S:-120} s"
if [ -n "$MCU" ] && [ "$mrc" != 0 ]; then
  sed 's/^/  qemu-system-arm: /' "$WORK/mcu-qemu.stderr" 2>/dev/null || true
  fail "the MCU image did not finish its flight (exit $mrc; never = no MCU_READY from the VM)"
fi
grep -q '^VM_USERSPACE_UP' "$WORK/console.log" || fail "the VM did not start (qemu exit $qrc)"
awk -v out="$OUT" '/^FELIS_FILE_BEGIN /{f=out "/" $2; printf "" > f; next}
  /^FELIS_FILE_END/{close(f); f=""; next} f!=""{print >> f}' "$WORK/console.log"
if [ "$qrc" = 1 ] && grep -q '^rc=0' "$WORK/result.txt" && grep -q '^VCAN_RESULT rc=0' "$WORK/console.log"; then
  check_logs
  report_untested "$WORK/console.log" "QEMU VM, kernel $KVER"
  echo "HIL PASS (QEMU VM, kernel $KVER)"; exit 0
fi
fail "in-VM tests failed (qemu exit $qrc, want 1 = qemu_exit 0)"

#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# Installs every Debian 12 package felis builds, tests or runs with. Idempotent: packages that are
# already installed are not touched, and apt is only called when something is missing.
set -euo pipefail

packages=(
  # build
  build-essential cmake ninja-build pkg-config python3 git
  # host libraries
  libbullet-dev libeigen3-dev libcli11-dev nlohmann-json3-dev libfmt-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  # scale-out over processes and machines (mpirun, srun)
  openmpi-bin libopenmpi-dev
  # test oracles: MuJoCo (its CMake config needs qhull and OpenGL: libOpenGL, libGLX and the
  # GL headers, though felis never draws with it), libfixmath
  libmujoco-dev libqhull-dev libopengl-dev libglx-dev libgl-dev libfixmath-dev valgrind
  # cross build and target tests
  gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib qemu-system-arm
  # CAN: codec fuzzing, candump log tools, and the vcan VM (Debian's kernel has the CAN modules;
  # the VM's initramfs is the static busybox, which tests/hil/run_vcan.sh checks with `file`)
  clang-14 libclang-rt-14-dev can-utils python3-can qemu-system-x86 linux-image-amd64 busybox-static
  file cpio kmod python3-canmatrix
  # ---- demo report (tools/report): headless Chromium for its browser test, node
  chromium nodejs
)
# ---- demo report: npm ships inside some nodejs builds (NodeSource) and as Debian's own package
# otherwise; three and playwright-core then come from tools/report/package-lock.json (below).
command -v npm >/dev/null 2>&1 || packages+=(npm)
setup_report_packages() {
  local dir
  dir="$(cd "$(dirname "$0")" && pwd)/report"
  if [ "$dir/node_modules/.package-lock.json" -nt "$dir/package-lock.json" ]; then
    echo "setup: tools/report npm packages present"
  else
    echo "setup: npm ci in tools/report"
    (cd "$dir" && npm ci --no-audit --no-fund)
  fi
}
# ---- end demo report

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} Debian packages present"
  setup_report_packages
  exit 0
fi
echo "setup: installing ${missing[*]}"
sudo_cmd=()
[ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
setup_report_packages

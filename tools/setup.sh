#!/usr/bin/env bash
# Installs everything qsmf needs on a Debian 12 machine (run as root). Idempotent: it installs
# only what is missing, so running it before every build costs a few dpkg queries.
set -euo pipefail
packages=(
  cmake ninja-build g++ clang libclang-rt-14-dev      # host toolchains (clang for libFuzzer)
  ccache                                              # every build compiles through it (cmake/ccache.cmake)
  clang-format-14                                     # tools/check-format.sh
  libgtest-dev libgmock-dev libbenchmark-dev          # tests and benchmarks
  valgrind                                            # callgrind: deterministic instruction counts
  gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib   # firmware
  g++-aarch64-linux-gnu                               # the bank's AArch64 vectorisation check
  qemu-system-arm                                     # runs the firmware (mps2-an385/an386)
  user-mode-linux kmod iproute2 can-utils             # a real vcan0 where the host kernel has no CAN
  procps                                              # pgrep: vcan-run and its tests check nothing is left
  python3 python3-numpy python3-scipy python3-matplotlib python3-can python3-canmatrix  # references, plots, DBC
  help2man lintian systemd dpkg-dev pkgconf           # packages: man pages, lintian, systemd-analyze, pkg-config
  strace util-linux                                   # the node's sandbox check (system calls), setpriv
  g++-aarch64-linux-gnu qemu-user-static              # the arm64 Linux build, run under qemu-user
  python3-dev pybind11-dev python3-pybind11 python3-pytest   # the qsmf Python module (tools/python) and its tests
  emscripten chromium chromium-driver python3-selenium        # the browser playground (tools/web) and its test
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  if [[ $(id -u) -ne 0 ]]; then
    echo "setup: missing packages: ${missing[*]}; run this script as root (or sudo) to install them" >&2
    exit 1
  fi
  echo "setup: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -q
  apt-get install -y -q --no-install-recommends "${missing[@]}"
else
  echo "setup: all ${#packages[@]} packages present"
fi
# npm fetches the playground's one script library (tools/web/package-lock.json). Debian's npm
# package only where no npm is installed: a NodeSource nodejs brings its own, and Debian's would
# conflict with it.
if ! command -v npm >/dev/null; then
  if [[ $(id -u) -ne 0 ]]; then
    echo "setup: npm is missing; run this script as root (or sudo) to install it" >&2
    exit 1
  fi
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends npm
fi

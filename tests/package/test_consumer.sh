#!/usr/bin/env bash
# The consumer tests (issue 12): tests/package/consumer built against qsmf the ways a user would.
#   test_consumer.sh install     BUILD PREFIX        cmake --install BUILD into the temporary PREFIX
#   test_consumer.sh host        PREFIX WORK         find_package(qsmf) + qsmf::core/hal/hal_host/
#                                                    hal_linux; runs both programs
#   test_consumer.sh firmware    PREFIX WORK HOSTOUT the same source cross-compiled for Cortex-M4F
#                                                    with the installed toolchain file, checked
#                                                    freestanding with nm/objdump, run under qemu;
#                                                    its line must equal the host's (HOSTOUT)
#   test_consumer.sh fetchcontent SOURCE WORK        FetchContent_Declare(qsmf SOURCE_DIR ...)
#   test_consumer.sh pkgconfig   PREFIX WORK         c++ $(pkg-config --cflags qsmf) ...
# Every failure prints FAIL: and the reason; a missing tool is a failure, not a skip.
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
src=$here/consumer
mode=${1:-}
fail() { echo "FAIL: $*"; exit 1; }
need() { for t in "$@"; do command -v "$t" >/dev/null || fail "$t not found (tools/setup.sh installs it)"; done; }
# The consumer's own build is quick; a launcher in the environment (ccache) is passed on.
configure() {  # configure BUILD_DIR ARGS...
  local dir=$1; shift
  rm -rf "$dir"
  cmake -S "$src" -B "$dir" -G Ninja "$@" >"$dir.configure.log" 2>&1 ||
    { cat "$dir.configure.log"; fail "configure of the consumer failed ($*)"; }
  cmake --build "$dir" >"$dir.build.log" 2>&1 || { cat "$dir.build.log"; fail "build of the consumer failed"; }
}
expect_line() {  # expect_line OUTPUT: the consumer's result line, settled and with frames
  grep -Eq '^consumer fnv=0x[0-9a-f]{8} frames=[1-9][0-9]* settled=1$' <<<"$1" ||
    fail "unexpected consumer output: $1"
}

case $mode in
install)
  build=$2 prefix=$3
  rm -rf "$prefix"
  cmake --install "$build" --prefix "$prefix" >"$prefix.log" 2>&1 || { cat "$prefix.log"; fail "cmake --install failed"; }
  for f in share/cmake/qsmf/qsmfConfig.cmake share/cmake/qsmf/qsmfConfigVersion.cmake \
           share/pkgconfig/qsmf.pc include/qsmf/qsmf.hpp include/qsmf/hal/channel.hpp \
           share/qsmf/qsmf.dbc share/qsmf/PROTOCOL.md share/qsmf/toolchains/arm-none-eabi.cmake \
           bin/qsmf-node bin/qsmf-filter bin/qsmf-sim share/qsmf/sim/budgets.txt \
           share/qsmf/sim/scenarios/step.ini etc/qsmf/qsmf-node.example.conf \
           lib/systemd/system/qsmf-node@.service share/man/man1/qsmf-node.1.gz; do
    [[ -e $prefix/$f ]] || fail "cmake --install did not install $f"
  done
  # The python3-qsmf package's copy of the module (component python_deb) is cpack's alone.
  [[ ! -e $prefix/lib/python3/dist-packages && ! -e $prefix/share/doc/python3-qsmf ]] ||
    fail "cmake --install installed the Debian package's python_deb component"
  # An installed qsmf-sim finds its scenarios in the install, not in the source tree.
  list=$("$prefix/bin/qsmf-sim" --list 2>&1) || fail "installed qsmf-sim --list failed: $list"
  grep -q "^scenarios in $prefix/share/qsmf/sim/scenarios:" <<<"$list" ||
    fail "installed qsmf-sim does not use its installed data: $(head -1 <<<"$list")"
  grep -qF "ExecStart=$prefix/bin/qsmf-node --config $prefix/etc/qsmf/%i.conf --interface %i" \
    "$prefix/lib/systemd/system/qsmf-node@.service" || fail "the unit does not name the installed program and config"
  echo "ok: installed into $prefix; qsmf-sim reads $prefix/share/qsmf/sim"
  ;;
host)
  prefix=$2 work=$3
  mkdir -p "$work"
  configure "$work/build" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=RelWithDebInfo
  grep -q "qsmf_DIR:PATH=$prefix/share/cmake/qsmf" "$work/build/CMakeCache.txt" ||
    fail "find_package(qsmf) did not take the staged install ($(grep qsmf_DIR "$work/build/CMakeCache.txt"))"
  out=$("$work/build/qsmf-consumer") || fail "qsmf-consumer exited $?: $out"
  expect_line "$out"
  echo "$out" >"$work/host.out"
  host=$("$work/build/qsmf-consumer-host") || fail "qsmf-consumer-host exited $?: $host"
  sim=$("$work/build/qsmf-consumer-sim") || fail "qsmf-consumer-sim exited $?: $sim"
  echo "ok: host consumer: $out"
  echo "ok: host libraries: $host; $sim"
  # A version from another major line is refused (SameMajorVersion).
  rm -rf "$work/v9" && mkdir -p "$work/v9"
  printf 'cmake_minimum_required(VERSION 3.25)\nproject(v9 CXX)\nfind_package(qsmf 9 CONFIG REQUIRED)\n' >"$work/v9/CMakeLists.txt"
  if cmake -S "$work/v9" -B "$work/v9/build" -DCMAKE_PREFIX_PATH="$prefix" >"$work/v9.log" 2>&1; then
    fail "find_package(qsmf 9) accepted version $(grep -o 'PACKAGE_VERSION "[^"]*"' -m1 "$prefix/share/cmake/qsmf/qsmfConfigVersion.cmake")"
  fi
  grep -Eq "not accepted|not compatible" "$work/v9.log" || { cat "$work/v9.log"; fail "find_package(qsmf 9) failed for another reason"; }
  echo "ok: find_package(qsmf 9) is refused (SameMajorVersion)"
  ;;
firmware)
  prefix=$2 work=$3 hostout=$4
  need arm-none-eabi-g++ arm-none-eabi-nm arm-none-eabi-objdump qemu-system-arm
  [[ -s $hostout ]] || fail "no host result in $hostout (the host consumer test runs first)"
  mkdir -p "$work"
  configure "$work/build" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_TOOLCHAIN_FILE="$prefix/share/qsmf/toolchains/arm-none-eabi.cmake" -DQSMF_MCU=cortex-m4f
  elf=$work/build/qsmf-consumer.elf
  [[ -s $elf ]] || fail "no $elf"
  # Freestanding as the boards' images: fully linked with -nostdlib (so no libc, libm or heap
  # could be linked at all), and no exception, RTTI or double-precision helper from libgcc.
  undef=$(arm-none-eabi-nm -u "$elf")
  [[ -z $undef ]] || fail "$elf has undefined symbols: $undef"
  syms=$(arm-none-eabi-nm "$elf" | awk '{print $NF}')
  [[ $(wc -l <<<"$syms") -gt 10 ]] || fail "nm listed almost nothing in $elf"
  bad=$(grep -E '^(malloc|free|calloc|realloc|_malloc_r|_free_r|_sbrk|_sbrk_r|sbrk|sqrtf?|sqrtl|__ieee754_.*|__errno|errno|__cxa_.*|__gxx_personality.*|__aeabi_unwind_cpp_pr[0-2]|_Unwind_.*|_Zn[wa].*|_Zd[la].*|_ZTI.*|__aeabi_d.*|__aeabi_.*2d)$' <<<"$syms")
  [[ -z $bad ]] || fail "$elf links what firmware must not: $(echo $bad)"
  dis=$(arm-none-eabi-objdump -d "$elf")
  grep -qE '\svsqrt\.f32\s' <<<"$dis" || fail "$elf has no vsqrt.f32: the float step is not on the FPU"
  ! grep -qE '\svfm[as]\.f32\s' <<<"$dis" || fail "$elf has a fused multiply-add: -ffp-contract=off did not reach it"
  out=$(timeout 60 qemu-system-arm -M mps2-an386 -nographic -monitor none -serial none \
        -semihosting-config enable=on,target=native -kernel "$elf" 2>&1)
  rc=$?
  [[ $rc -eq 0 ]] || fail "the firmware exited $rc under qemu: $out"
  expect_line "$out"
  [[ $out == "$(cat "$hostout")" ]] || fail "firmware and host differ: '$out' vs '$(cat "$hostout")'"
  echo "ok: Cortex-M4F consumer, no heap/libm/EH/RTTI/soft-double, vsqrt.f32, no vfma: $out (= host)"
  # The host libraries are refused to a firmware build, with the reason.
  rm -rf "$work/host-comp" && mkdir -p "$work/host-comp"
  printf 'cmake_minimum_required(VERSION 3.25)\nproject(h CXX)\nfind_package(qsmf CONFIG REQUIRED COMPONENTS host)\n' \
    >"$work/host-comp/CMakeLists.txt"
  if cmake -S "$work/host-comp" -B "$work/host-comp/build" -DCMAKE_PREFIX_PATH="$prefix" \
       -DCMAKE_TOOLCHAIN_FILE="$prefix/share/qsmf/toolchains/arm-none-eabi.cmake" >"$work/host-comp.log" 2>&1; then
    fail "a Cortex-M build found qsmf's host libraries"
  fi
  grep -q "host libraries are built for" "$work/host-comp.log" || { cat "$work/host-comp.log"; fail "no reason given for the missing host component"; }
  echo "ok: COMPONENTS host is refused to the Cortex-M build, with the reason"
  ;;
fetchcontent)
  source=$2 work=$3
  mkdir -p "$work"
  configure "$work/build" -DQSMF_CONSUMER_FETCHCONTENT=ON -DQSMF_SOURCE_DIR="$source"
  out=$("$work/build/qsmf-consumer") || fail "qsmf-consumer exited $?: $out"
  expect_line "$out"
  "$work/build/qsmf-consumer-host" >/dev/null || fail "qsmf-consumer-host failed"
  # A subproject builds only what its parent links, and installs nothing of its own.
  ! grep -Eq 'qsmf-node|qsmf-sim|qsmf_firmware|gtest' "$work/build.build.log" ||
    fail "the parent's build built qsmf's own programs or tests: $(grep -Eo 'qsmf-node|qsmf-sim|qsmf_firmware|gtest' "$work/build.build.log" | sort -u | tr '\n' ' ')"
  rm -rf "$work/inst"
  cmake --install "$work/build" --prefix "$work/inst" >/dev/null 2>&1 || fail "install of the parent failed"
  [[ -z $(find "$work/inst" -type f 2>/dev/null) ]] || fail "the parent's install carries qsmf files: $(find "$work/inst" -type f | head -3)"
  echo "ok: FetchContent consumer: $out; qsmf built only qsmf_hal_host/hal_linux, installed nothing"
  ;;
pkgconfig)
  prefix=$2 work=$3
  need pkg-config c++
  mkdir -p "$work"
  export PKG_CONFIG_PATH=$prefix/share/pkgconfig:$(echo "$prefix"/lib/*/pkgconfig | tr ' ' ':'):$prefix/lib/pkgconfig
  [[ $(pkg-config --modversion qsmf) =~ ^[0-9]+\.[0-9]+\.[0-9]+$ ]] || fail "pkg-config --modversion qsmf: $(pkg-config --modversion qsmf 2>&1)"
  cflags=$(pkg-config --cflags qsmf) || fail "pkg-config --cflags qsmf failed"
  [[ $cflags == *-ffp-contract=off* ]] || fail "qsmf.pc Cflags lack -ffp-contract=off: $cflags"
  # shellcheck disable=SC2086
  c++ -std=c++20 -Wall -Wextra -Werror $cflags "$src/consumer.cpp" "$src/host_main.cpp" -o "$work/consumer" ||
    fail "c++ \$(pkg-config --cflags qsmf) did not compile"
  out=$("$work/consumer") || fail "the pkg-config consumer exited $?: $out"
  expect_line "$out"
  # shellcheck disable=SC2046
  c++ -std=c++20 -Wall -Wextra -Werror $(pkg-config --cflags qsmf-host) "$src/host_libs.cpp" \
    $(pkg-config --libs qsmf-host) -o "$work/consumer-host" || fail "c++ with qsmf-host.pc did not build"
  "$work/consumer-host" >/dev/null || fail "the qsmf-host.pc consumer failed"
  echo "ok: pkg-config $(pkg-config --modversion qsmf): $cflags -> $out; qsmf-host: $(pkg-config --libs qsmf-host)"
  ;;
*)
  echo "usage: $0 install|host|firmware|fetchcontent|pkgconfig ..." >&2
  exit 2
  ;;
esac

#!/usr/bin/env bash
# The channel bank vectorises without flags demanded of the user (issue 11). Compiles
# bank_probe.cpp at plain -O2 and -O3 (no -ffast-math, no -fno-math-errno; -ffp-contract=off as
# qsmf::core adds it) with -ffreestanding -nostdinc++, by GCC and by clang, for
#   x86-64 SSE2 (the default), -mavx2, -mavx512f      and      AArch64 (NEON, the default there)
# once per probe (float step, double step, float step_broadcast), and checks the disassembly of
# all the object's code (the probe and whatever of the bank it did not inline):
#   - the square root is packed at the target's widest width: sqrtps/sqrtpd on %xmm (SSE2),
#     vsqrtps/vsqrtpd on %ymm (AVX2) or %zmm (AVX-512), fsqrt on v*.4s / v*.2d (AArch64);
#   - no scalar square root, and the object references no symbol at all (nm -u: no sqrtf, no
#     errno, no library call of any kind);
#   - no data-dependent branch: at most one conditional branch (the lane loop's back edge), and
#     no scalar floating-point compare (comiss/ucomisd..., fcmp), which only a branch would use.
# Usage: check_bank_vectorised.sh INCLUDE_DIR WORK_DIR             the real check
#        check_bank_vectorised.sh --self-test INCLUDE_DIR WORK_DIR  plants a scalar loop and a
#                                                                   data-dependent branch and
#                                                                   requires the check to fail
# A missing compiler or binutils is a failure, never a skip (tools/setup.sh installs them).
set -uo pipefail

self_test=0
if [[ ${1:-} == --self-test ]]; then self_test=1; shift; fi
if [[ $# -ne 2 ]]; then echo "usage: $0 [--self-test] INCLUDE_DIR WORK_DIR" >&2; exit 2; fi
inc=$1
work=$2
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$work"

for tool in g++ clang++ objdump nm aarch64-linux-gnu-g++ aarch64-linux-gnu-objdump aarch64-linux-gnu-nm; do
  if ! command -v "$tool" >/dev/null 2>&1; then
    echo "FAIL: $tool not found: run tools/setup.sh (g++-aarch64-linux-gnu for the AArch64" \
         "check); the vectorisation check cannot be skipped" >&2
    exit 1
  fi
done

common=(-std=c++20 -ffp-contract=off -ffreestanding -nostdinc++ -fno-exceptions -fno-rtti -Wall
        -Wextra -Werror -I"$inc" -c)

# The disassembly of every function in an object, or of one (NAME).
code_of() {  # code_of OBJDUMP OBJ [NAME]
  if [[ $# -eq 3 ]]; then
    "$1" -d --no-show-raw-insn "$2" | awk -v f="<$3>:" '$2 == f { on = 1; next } on && /^$/ { exit } on'
  else
    "$1" -d --no-show-raw-insn "$2" | grep -E '^\s+[0-9a-f]+:'
  fi
}

# check_function ARCH WIDTH TYPE DISASSEMBLY UNDEFINED LABEL: prints what it found, returns 1 on a
# violation. UNDEFINED: the object's undefined symbols (nm -u).
check_function() {
  local arch=$1 width=$2 type=$3 dis=$4 undefined=$5 label=$6 packed scalar branches fcmp
  if [[ -z $dis ]]; then echo "FAIL: $label: no code found in the object"; return 1; fi
  if [[ $arch == x86 ]]; then
    local insn=sqrtps; [[ $type == double ]] && insn=sqrtpd
    case $width in
      sse2) packed="(^|\s)$insn\s+%xmm" ;;
      avx2) packed="(^|\s)v$insn\s+%ymm" ;;
      avx512) packed="(^|\s)v$insn\s+%zmm" ;;
    esac
    scalar='v?sqrts[sd]\s'
    branches=$(grep -cE '\sj(a|ae|b|be|c|e|g|ge|l|le|na|nae|nb|nbe|nc|ne|ng|nge|nl|nle|no|np|ns|nz|o|p|pe|po|s|z)\s' <<<"$dis")
    fcmp=$(grep -cE '\sv?u?comis[sd]\s' <<<"$dis")
  else
    packed='\sfsqrt\s+v[0-9]+\.4s'; [[ $type == double ]] && packed='\sfsqrt\s+v[0-9]+\.2d'
    scalar='\sfsqrt\s+[sd][0-9]'
    branches=$(grep -cE '\s(b\.[a-z]{2}|cbn?z|tbn?z)\s' <<<"$dis")
    fcmp=$(grep -cE '\sfcmpe?\s' <<<"$dis")
  fi
  local bad=0
  grep -qE "$packed" <<<"$dis" || { echo "FAIL: $label: no packed square root ($packed)"; bad=1; }
  if grep -qE "$scalar" <<<"$dis"; then echo "FAIL: $label: a scalar square root"; bad=1; fi
  if [[ -n $undefined ]]; then echo "FAIL: $label: references $(echo $undefined)"; bad=1; fi
  if (( branches > 1 )); then
    echo "FAIL: $label: $branches conditional branches (only the loop's back edge may branch)"; bad=1
  fi
  if (( fcmp > 0 )); then echo "FAIL: $label: a scalar floating-point compare"; bad=1; fi
  if (( bad == 0 )); then
    echo "ok: $label: packed square root, no scalar root, no external symbol, $branches conditional branch(es), no scalar compare"
  fi
  return $bad
}

if [[ $self_test -eq 0 ]]; then
  status=0
  # compiler | arch | width | extra flags | binutils prefix
  configs=(
    "g++|x86|sse2||" "g++|x86|avx2|-mavx2|" "g++|x86|avx512|-mavx512f|"
    "clang++|x86|sse2||" "clang++|x86|avx2|-mavx2|" "clang++|x86|avx512|-mavx512f|"
    "aarch64-linux-gnu-g++|arm64|neon||aarch64-linux-gnu-"
    "clang++ --target=aarch64-linux-gnu|arm64|neon||aarch64-linux-gnu-"
  )
  for cfg in "${configs[@]}"; do
    IFS='|' read -r cxx arch width extra bin <<<"$cfg"
    for opt in -O2 -O3; do
      for probe in 1:float:step 2:double:step 3:float:step_broadcast; do
        IFS=':' read -r n type what <<<"$probe"
        tag="$(echo "$cxx" | tr -c 'a-z0-9' '_')${width}${opt}_$n"
        obj=$work/bank_$tag.o
        label="$cxx $opt ${extra:-(default)} Bank<$type, 64>::$what"
        # shellcheck disable=SC2086
        if ! $cxx "${common[@]}" $opt $extra -DQSMF_PROBE=$n "$here/bank_probe.cpp" -o "$obj"; then
          echo "FAIL: $label: bank_probe.cpp did not compile"; status=1; continue
        fi
        check_function "$arch" "$width" "$type" "$(code_of "${bin}objdump" "$obj")" \
          "$("${bin}nm" -u "$obj" | awk '{print $NF}')" "$label" || status=1
      done
    done
  done
  [[ $status -eq 0 ]] && echo "PASS: the bank step is packed and branch-free for SSE2, AVX2, AVX-512 and AArch64, GCC and clang"
  exit $status
fi

# Self-test: the check must reject a scalar loop (sqrtf with its errno call) and a packed loop
# with a data-dependent branch, each in an object of its own.
cat >"$work/plant.cpp" <<'SRC'
#include "qsmf/detail/simd.hpp"
#if PLANT == 1
extern "C" void plant(const float* u, float* y) {
  for (int i = 0; i < 64; ++i) y[i] = __builtin_sqrtf(u[i]);
}
#else
extern "C" void plant(const float* u, float* y) {
  for (int i = 0; i < 64; i += 4) {
    const auto r = qsmf::detail::vsqrt(qsmf::detail::vload<16>(u + i));
    if (r[0] > 1.0f) y[i] = 0.0f;
    else qsmf::detail::vstore(y + i, r);
  }
}
#endif
SRC
status=0
for plant in 1:scalar_loop 2:data_branch; do
  n=${plant%%:*}; what=${plant#*:}
  if ! g++ "${common[@]}" -O2 -DPLANT=$n "$work/plant.cpp" -o "$work/plant_$n.o"; then
    echo "FAIL: self-test: the planted $what did not compile"; status=1; continue
  fi
  if check_function x86 sse2 float "$(code_of objdump "$work/plant_$n.o")" \
      "$(nm -u "$work/plant_$n.o" | awk '{print $NF}')" "$what" | sed 's/^FAIL:/  caught:/'; then
    echo "FAIL: self-test: the planted $what was accepted"; status=1
  else
    echo "ok: self-test: the planted $what is rejected (above)"
  fi
done
exit $status

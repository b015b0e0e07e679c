#!/usr/bin/env bash
# Freestanding proof on the targets (issue 2, section 5). Compiles arm_probe.cpp with
# arm-none-eabi-g++ at plain -O2 (no -fno-math-errno, no -ffast-math: users' firmware flags vary)
#   M4F: -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16   (Filter<float> + Filter<q16_16>)
#   M3:  -mcpu=cortex-m3 -mthumb                                       (Filter<q16_16> only)
# with -ffreestanding -fno-exceptions -fno-rtti, and inspects the objects with nm -u and objdump:
#   both: no undefined reference to operator new/delete, malloc/calloc/realloc/free, __cxa_*,
#         __gxx_personality*, _Unwind_*, abort
#   M4F:  the float step's square root is a vsqrt.f32 instruction; no reference to sqrtf/sqrt
#   M3:   no soft-float helper (__aeabi_f*, __aeabi_d*, __aeabi_*2f, __aeabi_*2d), no libm name,
#         and no floating-point instruction (every VFP mnemonic starts with 'v')
# Usage: check_arm_objects.sh INCLUDE_DIR WORK_DIR            the real check
#        check_arm_objects.sh --self-test INCLUDE_DIR WORK_DIR plants each violation once and
#                                                              requires every check to catch it
# A missing toolchain is a failure, never a skip.
set -uo pipefail

self_test=0
if [[ ${1:-} == --self-test ]]; then self_test=1; shift; fi
if [[ $# -ne 2 ]]; then echo "usage: $0 [--self-test] INCLUDE_DIR WORK_DIR" >&2; exit 2; fi
inc=$1
work=$2
here=$(cd "$(dirname "$0")" && pwd)
mkdir -p "$work"

for tool in arm-none-eabi-g++ arm-none-eabi-nm arm-none-eabi-objdump; do
  if ! command -v "$tool" >/dev/null 2>&1; then
    echo "FAIL: $tool not found: install gcc-arm-none-eabi (tools/setup.sh does); the freestanding" \
         "proof cannot be skipped" >&2
    exit 1
  fi
done

common=(-std=c++20 -O2 -ffreestanding -fno-exceptions -fno-rtti -Wall -Wextra -Wpedantic -Wconversion
        -Wsign-conversion -Wdouble-promotion -Wshadow -Werror -I"$inc" -c)
m4f=(-mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16)
m3=(-mcpu=cortex-m3 -mthumb)

compile() {  # compile OUT SRC FLAGS...
  local out=$1 src=$2; shift 2
  if ! arm-none-eabi-g++ "${common[@]}" "$@" "$src" -o "$out"; then
    echo "FAIL: arm-none-eabi-g++ $* $src did not compile" >&2
    return 1
  fi
}

# Each check prints what it found and returns 1 on a violation.
check_no_runtime() {  # no heap, no exception or RTTI runtime
  local obj=$1 bad
  bad=$(arm-none-eabi-nm -u "$obj" | awk '{print $NF}' |
        grep -E '^(_Znw|_Zna|_Zdl|_Zda|malloc$|calloc$|realloc$|free$|__cxa_|__gxx_personality|_Unwind_|abort$)' || true)
  if [[ -n $bad ]]; then echo "FAIL: $obj references the hosted runtime: $(echo $bad)"; return 1; fi
  echo "ok: $obj: no operator new/delete, malloc/free, __cxa_*, unwinder"
}
check_vsqrt_no_sqrtf() {
  local obj=$1 bad
  bad=$(arm-none-eabi-nm -u "$obj" | awk '{print $NF}' | grep -E '^(sqrtf|sqrt|sqrtl|__errno|errno)$' || true)
  if [[ -n $bad ]]; then echo "FAIL: $obj references libm/errno: $(echo $bad)"; return 1; fi
  local dis
  dis=$(arm-none-eabi-objdump -d "$obj")  # not piped into grep -q: pipefail would see SIGPIPE
  if ! grep -qE '\svsqrt\.f32\s' <<<"$dis"; then
    echo "FAIL: $obj has no vsqrt.f32 instruction"; return 1
  fi
  echo "ok: $obj: square root is vsqrt.f32, no sqrtf/errno reference"
}
check_no_float() {
  local obj=$1 bad insn
  bad=$(arm-none-eabi-nm -u "$obj" | awk '{print $NF}' |
        grep -E '^(__aeabi_(c?[fd][a-z0-9]*|[a-z0-9]*2[fd])|__(add|sub|mul|div|neg|cmp|eq|ne|lt|le|gt|ge|unord|fix|float|extend|trunc)[a-z0-9]*[sd]f[0-9]*|sqrtf?|sqrtl)$' || true)
  if [[ -n $bad ]]; then echo "FAIL: $obj references soft-float helpers: $(echo $bad)"; return 1; fi
  insn=$(arm-none-eabi-objdump -d "$obj" | grep -E '^\s+[0-9a-f]+:\s+([0-9a-f]{4} ?){1,2}\s+v[a-z]' || true)
  if [[ -n $insn ]]; then echo "FAIL: $obj contains floating-point instructions:"; echo "$insn" | head -5; return 1; fi
  echo "ok: $obj: no soft-float helper, no floating-point instruction"
}

if [[ $self_test -eq 0 ]]; then
  status=0
  compile "$work/probe_m4f.o" "$here/arm_probe.cpp" "${m4f[@]}" || exit 1
  compile "$work/probe_m3.o" "$here/arm_probe.cpp" "${m3[@]}" -DQSMF_PROBE_FIXED_ONLY || exit 1
  for obj in "$work/probe_m4f.o" "$work/probe_m3.o"; do
    echo "-- $obj: undefined symbols: $(arm-none-eabi-nm -u "$obj" | awk '{print $NF}' | tr '\n' ' ')"
  done
  check_no_runtime "$work/probe_m4f.o" || status=1
  check_vsqrt_no_sqrtf "$work/probe_m4f.o" || status=1
  check_no_runtime "$work/probe_m3.o" || status=1
  check_no_float "$work/probe_m3.o" || status=1
  # The probe must really contain the steps (a probe that compiled to nothing would pass).
  syms_m4f=$(arm-none-eabi-nm "$work/probe_m4f.o")
  syms_m3=$(arm-none-eabi-nm "$work/probe_m3.o")
  for sym in qsmf_probe_float_step qsmf_probe_fixed_step; do
    grep -q " T $sym\$" <<<"$syms_m4f" || { echo "FAIL: $sym missing in probe_m4f.o"; status=1; }
  done
  grep -q " T qsmf_probe_fixed_step\$" <<<"$syms_m3" || { echo "FAIL: fixed step missing in probe_m3.o"; status=1; }
  [[ $status -eq 0 ]] && echo "PASS: freestanding objects for Cortex-M4F and Cortex-M3"
  exit $status
fi

# Self-test: every check must reject an object that has exactly the violation it looks for.
status=0
expect_fail() {  # expect_fail NAME CHECK OBJ
  local name=$1 check=$2 obj=$3
  if "$check" "$obj" >/dev/null; then echo "FAIL: self-test '$name': $check accepted $obj"; status=1
  else echo "ok: self-test '$name': $check rejects it"; fi
}
cat >"$work/plant_sqrtf.cpp" <<'SRC'
extern "C" float sqrtf(float);
extern "C" float planted(float x) { return x > 0.0f ? sqrtf(x) : 0.0f; }
SRC
cat >"$work/plant_heap.cpp" <<'SRC'
extern "C" int* planted(int v) { return new int(v); }
SRC
cat >"$work/plant_malloc.cpp" <<'SRC'
extern "C" void* malloc(unsigned int);
extern "C" void* planted(unsigned int n) { return malloc(n); }
SRC
cat >"$work/plant_float.cpp" <<'SRC'
extern "C" float planted(float a, float b) { return a * b; }
extern "C" int planted_conv(int a) { return int(float(a) * 0.5f); }
SRC
cat >"$work/plant_nosqrt.cpp" <<'SRC'
extern "C" float planted(float a, float b) { return a * b + 1.0f; }
SRC
compile "$work/plant_sqrtf_m4f.o" "$work/plant_sqrtf.cpp" "${m4f[@]}" || exit 1
compile "$work/plant_heap_m4f.o" "$work/plant_heap.cpp" "${m4f[@]}" || exit 1
compile "$work/plant_malloc_m3.o" "$work/plant_malloc.cpp" "${m3[@]}" || exit 1
compile "$work/plant_float_m3.o" "$work/plant_float.cpp" "${m3[@]}" || exit 1
compile "$work/plant_float_m4f.o" "$work/plant_float.cpp" "${m4f[@]}" || exit 1
compile "$work/plant_nosqrt_m4f.o" "$work/plant_nosqrt.cpp" "${m4f[@]}" || exit 1
expect_fail "sqrtf reference" check_vsqrt_no_sqrtf "$work/plant_sqrtf_m4f.o"
expect_fail "no vsqrt.f32" check_vsqrt_no_sqrtf "$work/plant_nosqrt_m4f.o"
expect_fail "operator new" check_no_runtime "$work/plant_heap_m4f.o"
expect_fail "malloc" check_no_runtime "$work/plant_malloc_m3.o"
expect_fail "soft-float helper" check_no_float "$work/plant_float_m3.o"
expect_fail "VFP instructions" check_no_float "$work/plant_float_m4f.o"
[[ $status -eq 0 ]] && echo "PASS: every check catches its planted violation"
exit $status

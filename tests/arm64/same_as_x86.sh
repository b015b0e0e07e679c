#!/usr/bin/env bash
# The arm64 build's programs give byte-identical output to the x86-64 build's on the same input.
#   same_as_x86.sh node|filter X86_BUILD ARM64_WRAPPERS SOURCE WORK
# node:   qsmf-node --replay on a seeded sensor log with malformed frames (make_sensor_log.py),
#         under three configs (float/double at T, Q16.16 angle, double from sensor timestamps):
#         the output logs and the --stats counters;
# filter: qsmf-filter on tools/qsmf-filter/example.txt for qsmf in double, float and the four
#         fixed-point formats, and the comparators.
# ARM64_WRAPPERS holds scripts that run the arm64 programs under qemu-aarch64-static.
set -uo pipefail
what=$1 x86=$2 arm=$3 src=$4 work=$5
fail() { echo "FAIL: $*"; exit 1; }
[[ -n $x86 && -x $x86/bin/qsmf-node && -x $x86/bin/qsmf-filter ]] ||
  fail "no x86-64 build at '$x86' (QSMF_X86_BUILD; build the ci preset first, as tools/test.sh does)"
rm -rf "$work" && mkdir -p "$work"
compare() {  # compare NAME X86_FILE ARM_FILE
  [[ -s $2 ]] || fail "$1: the x86-64 output is empty"
  cmp -s "$2" "$3" || { diff "$2" "$3" | head -5; fail "$1: arm64 output differs from x86-64's"; }
  echo "ok: $1: $(wc -l <"$2") lines byte-identical"
}
case $what in
node)
  /usr/bin/python3 "$src/tests/integration/make_sensor_log.py" "$work/in.log" --frames 6000 \
    --malformed --skip 700,701,702,1500 || fail "make_sensor_log.py failed"
  for conf in "$src/boards/linux/qsmf-node.example.conf" "$src/tests/integration/node_test.conf" \
              "$src/tests/arm64/fixed_node.conf"; do
    name=$(basename "$conf" .conf)
    for arch in x86 arm; do
      if [[ $arch == x86 ]]; then node=$x86/bin/qsmf-node; else node=$arm/qsmf-node; fi
      "$node" --config "$conf" --replay "$work/in.log" --write "$work/$name.$arch.log" \
        --stats "$work/$name.$arch.stats" --quiet || fail "$arch qsmf-node --replay with $name failed"
    done
    compare "qsmf-node --replay $name" "$work/$name.x86.log" "$work/$name.arm.log"
    compare "qsmf-node --stats $name" "$work/$name.x86.stats" "$work/$name.arm.stats"
  done
  ;;
filter)
  ex=$src/tools/qsmf-filter/example.txt
  i=0
  while read -r args; do
    i=$((i + 1))
    # shellcheck disable=SC2086
    "$x86/bin/qsmf-filter" $args <"$ex" >"$work/$i.x86" 2>&1 || fail "x86 qsmf-filter $args failed"
    # shellcheck disable=SC2086
    "$arm/qsmf-filter" $args <"$ex" >"$work/$i.arm" 2>&1 || fail "arm64 qsmf-filter $args failed"
    compare "qsmf-filter $args" "$work/$i.x86" "$work/$i.arm"
  done <<'ARGS'
--F 200 --alpha 4 --T 0.001
--F 200 --alpha 4 --T 0.001 --type float
--F 200 --alpha 1 --T 0.001 --type q16_16
--F 200 --alpha 4 --T 0.001 --type q8_24
--F 200 --alpha 4 --T 0.001 --type q24_8
--F 20 --alpha 2 --T 0.001 --type q1_15
--filter esds-euler --F 200 --T 0.001
--filter esds-rk4 --F 200 --T 0.001 --type float
--filter butterworth --cutoff 20 --T 0.001 --type float
--filter butterworth --cutoff 20 --T 0.001 --type q16_16
--filter median --window 9 --T 0.001
--filter one-euro --T 0.001 --min-cutoff 2 --beta 0.01
ARGS
  ;;
*) fail "usage: same_as_x86.sh node|filter X86_BUILD ARM64_WRAPPERS SOURCE WORK" ;;
esac

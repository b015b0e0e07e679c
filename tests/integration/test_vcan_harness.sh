#!/bin/bash
# tools/vcan/vcan-run checks itself: what the command prints and its exit status come back,
# the caller's environment and working directory are re-established, vcan0 is live, a hung
# command is killed at the timeout (124), and a harness failure is loud (125, never 77).
#   test_vcan_harness.sh VCAN_RUN LAUNCHER
set -u
run=$1 launch=$2
fails=0
t() { if eval "$2"; then echo "ok    $1"; else echo "FAIL  $1"; fails=$((fails + 1)); fi; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"

t0=$(date +%s.%N)
out=$(QSMF_TEST_VAR='a b$c' "$run" --launcher "$launch" -- bash -c 'echo "$QSMF_TEST_VAR|$PWD"; echo err >&2; exit 7' 2>"$tmp/err")
rc=$?
t1=$(date +%s.%N)
t "exit status 7 relayed" "[[ $rc -eq 7 ]]"
t "stdout relayed, environment and cwd carried in" "[[ \$out == 'a b\$c|$tmp' ]]"
t "stderr relayed" "grep -qx err '$tmp/err'"
echo "boot-to-exit overhead of one run: $(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.2f", b - a }') s"

out=$("$run" --launcher "$launch" -- bash -c 'candump -n 1 vcan0 & sleep 0.3; cansend vcan0 123#C0FFEE; wait' 2>/dev/null)
t "vcan0 is live: cansend -> candump" "[[ \$out == *'123   [3]  C0 FF EE'* ]]"

"$run" --launcher "$launch" -- true 2>/dev/null
t "exit status 0 relayed" "[[ $? -eq 0 ]]"

"$run" --launcher "$launch" --timeout 3 -- sleep 60 2>"$tmp/err"
rc=$?
t "a hung command is killed at the timeout: 124" "[[ $rc -eq 124 ]] && grep -q 'timed out after 3 s' '$tmp/err'"

printf '#!/bin/sh\nexit 0\n' >"$tmp/fake-uml"
chmod +x "$tmp/fake-uml"
QSMF_UML_KERNEL=$tmp/fake-uml QSMF_VCAN_MODE=uml "$run" --launcher "$launch" -- true 2>"$tmp/err"
rc=$?
t "a kernel that never runs the command: loud failure 125" "[[ $rc -eq 125 ]] && grep -q 'without reporting' '$tmp/err'"

QSMF_UML_KERNEL=/nonexistent/linux.uml QSMF_VCAN_MODE=uml "$run" --launcher "$launch" -- true 2>"$tmp/err"
rc=$?
t "no user-mode Linux: loud failure 125 naming the package" "[[ $rc -eq 125 ]] && grep -q 'apt-get install user-mode-linux' '$tmp/err'"

# Two at once, each with its own vcan0: neither sees the other's frame.
( "$run" --launcher "$launch" -- bash -c 'candump -T 1500 vcan0 & sleep 0.3; cansend vcan0 111#01; wait' >"$tmp/a" 2>/dev/null ) &
( "$run" --launcher "$launch" -- bash -c 'candump -T 1500 vcan0 & sleep 0.3; cansend vcan0 222#02; wait' >"$tmp/b" 2>/dev/null ) &
wait
t "parallel runs are isolated" "grep -q ' 111 ' '$tmp/a' && ! grep -q ' 222 ' '$tmp/a' && grep -q ' 222 ' '$tmp/b' && ! grep -q ' 111 ' '$tmp/b'"
[[ $fails -eq 0 ]] && echo "vcan-run: all checks passed"
exit $((fails > 0))

#!/bin/bash
# tools/vcan/vcan-run checks itself: what the command prints and its exit status come back,
# the caller's environment and working directory are re-established, vcan0 is live and carries
# CAN FD (MTU 72), a hung command is killed at the timeout (124), a harness failure is loud
# (125, never 77), and no process a run starts outlives it, however the run ends: exit, failure,
# timeout, or the caller killing vcan-run with SIGTERM or SIGKILL.
#   test_vcan_harness.sh VCAN_RUN LAUNCHER
set -u
run=$1 launch=$2
fails=0
t() { if eval "$2"; then echo "ok    $1"; else echo "FAIL  $1"; fails=$((fails + 1)); fi; }
tmp=$(mktemp -d)
cd "$tmp"

# What a run leaves behind: each case puts its run directories under $tmp/CASE/ (TMPDIR), and
# every host process user-mode Linux makes names its run directory on its command line
# (init=..., uml_dir=...); a command that runs on the host itself (host mode) names $tmp/CASE/
# through bash -c's $0 where it matters.
vrun() {  # CASE vcan-run-arguments...
  local c=$1
  shift
  mkdir -p "$tmp/$c"
  TMPDIR=$tmp/$c "$run" --launcher "$launch" "$@"
}
leftovers() {  # CASE: "pid stat args" of each process whose command line names $tmp/CASE/
  local p
  p=$(pgrep -f -- "$tmp/$1/" | tr '\n' ,) || true
  [[ -n $p ]] && ps -o pid=,stat=,args= -p "${p%,}" | cut -c1-150
  return 0
}
left=""
none_left() {  # CASE [SECONDS]: nothing is left (within SECONDS, for a kernel teardown under way)
  local until=$((SECONDS + ${2:-0}))
  left=$(leftovers "$1")
  while [[ -n $left ]] && ((SECONDS < until)); do sleep 0.2; left=$(leftovers "$1"); done
  t "$1: no process of the run is left" '[[ -z $left ]]'
  if [[ -n $left ]]; then  # show them, and kill them (this test started them)
    sed 's/^/        left: /' <<<"$left"
    kill -KILL $(awk '{ print $1 }' <<<"$left") 2>/dev/null
  fi
}
trap 'kill -KILL $(pgrep -f -- "$tmp/") 2>/dev/null; rm -rf "$tmp"' EXIT

t0=$(date +%s.%N)
out=$(QSMF_TEST_VAR='a b$c' vrun exit7 -- bash -c 'echo "$QSMF_TEST_VAR|$PWD"; echo err >&2; exit 7' 2>"$tmp/err")
rc=$?
t1=$(date +%s.%N)
t "exit status 7 relayed" "[[ $rc -eq 7 ]]"
t "stdout relayed, environment and cwd carried in" "[[ \$out == 'a b\$c|$tmp' ]]"
t "stderr relayed" "grep -qx err '$tmp/err'"
none_left exit7
echo "boot-to-exit overhead of one run: $(awk -v a="$t0" -v b="$t1" 'BEGIN { printf "%.2f", b - a }') s"

out=$("$run" --launcher "$launch" -- bash -c 'candump -n 1 vcan0 & sleep 0.3; cansend vcan0 123#C0FFEE; wait' 2>/dev/null)
t "vcan0 is live: cansend -> candump" "[[ \$out == *'123   [3]  C0 FF EE'* ]]"

out=$("$run" --launcher "$launch" -- bash -c 'cat /sys/class/net/vcan0/mtu; candump -n 1 vcan0 & sleep 0.3; cansend vcan0 123##1112233445566778899AABBCC; wait' 2>/dev/null)
t "vcan0 carries CAN FD: MTU 72, a 12-byte FD frame cansend -> candump" "[[ \$out == 72$'\n'*'123  [12]  11 22 33 44 55 66 77 88 99 AA BB CC'* ]]"

vrun exit0 -- true 2>/dev/null
t "exit status 0 relayed" "[[ $? -eq 0 ]]"
none_left exit0

# Inside UML in its fxsave FPU mode only x87/SSE registers survive a context switch, so the
# harness turns glibc's AVX string copies off for every command it runs (uml-fxsave-launch.c):
# the programs under test (qsmf-sim, qsmf-node) carry no workaround of their own.
where=$(vrun avx -- bash -c 'grep -q "User Mode Linux" /proc/cpuinfo && echo uml || echo host; echo "$GLIBC_TUNABLES"' 2>/dev/null)
if [[ ${where%%$'\n'*} == uml && $("$launch" --probe) == fxsave ]]; then
  t "fxsave UML: the command runs with glibc's AVX memmove off" "[[ \$where == *-AVX_Fast_Unaligned_Load* && \$where == *-AVX2* ]]"
else
  echo "n/a   AVX memmove off: not in fxsave UML here (${where%%$'\n'*}), nothing to turn off"
fi
none_left avx

vrun timeout --timeout 3 -- sleep 60 2>"$tmp/err"
rc=$?
t "a hung command is killed at the timeout: 124" "[[ $rc -eq 124 ]] && grep -q 'timed out after 3 s' '$tmp/err'"
none_left timeout
# A timeout that hits while UML boots left one stopped (state T), orphaned UML process behind in
# about half the runs (4 of 4 at 8 s, 2 of 4 at 5 s with the host loaded, boot taking > 8 s): so
# four more, at 2, 4, 6 and 8 s, two at a time, to hit the boot wherever it is.
for pair in "2 4" "6 8"; do
  for s in $pair; do vrun "timeout_at_$s" --timeout "$s" -- sleep 60 2>/dev/null & done
  wait
  for s in $pair; do none_left "timeout_at_$s"; done
done

# The caller stops vcan-run while the command runs: SIGTERM (vcan-run exits 143 once the run is
# gone) and SIGKILL (vcan-run cannot act; the kernel empties the run's PID namespace).
started() {  # FILE: wait up to 90 s for the command inside to have started
  local i
  for i in $(seq 450); do [[ -e $1 ]] && return 0; sleep 0.2; done
  return 1
}
mkdir -p "$tmp/sigterm" "$tmp/sigkill"  # not through vrun: $! must be vcan-run itself
TMPDIR=$tmp/sigterm "$run" --launcher "$launch" --timeout 150 -- bash -c 'touch "$0.started"; sleep 120' "$tmp/sigterm/cmd" 2>/dev/null &
p_term=$!
TMPDIR=$tmp/sigkill "$run" --launcher "$launch" --timeout 150 -- bash -c 'touch "$0.started"; sleep 120' "$tmp/sigkill/cmd" 2>/dev/null &
p_kill=$!
started "$tmp/sigterm/cmd.started"
kill -TERM $p_term
wait $p_term
rc=$?
t "vcan-run stopped by SIGTERM exits 143" "[[ $rc -eq 143 ]]"
none_left sigterm
started "$tmp/sigkill/cmd.started"
kill -KILL $p_kill
wait $p_kill 2>/dev/null
none_left sigkill 5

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

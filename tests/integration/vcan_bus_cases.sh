#!/bin/bash
# The bus half of the vcan integration tests: runs on a live vcan0 (inside tools/vcan/vcan-run)
# and uses only qsmf-node, can-utils and iproute2. test_vcan_node.py prepares the inputs on the
# host before and checks the results after (Python does not start inside user-mode Linux in its
# FXSAVE mode, see tools/vcan/uml-fxsave-launch.c, so no Python runs here).
#   vcan_bus_cases.sh CASE WORK NODE CONFIG
set -u
case_name=$1 work=$2 node=$3 config=$4
IF=vcan0
cd "$work" || exit 2

log() { echo "bus[$case_name]: $*"; }
die() { echo "bus[$case_name]: error: $*" >&2; exit 1; }

# candump -L on vcan0, line-buffered, returning once it provably hears frames (a frame on 0x7F0,
# which nobody consumes, is sent until it shows up in the file).
cd_pid=""
start_candump() {
  : >"$1"
  stdbuf -oL candump -r 16777216 -L "$IF" >"$1" &
  cd_pid=$!
  local i
  for i in $(seq 200); do
    cansend "$IF" "7F0#$(printf %02X $((i % 256)))"
    sleep 0.02
    grep -q "7F0#" "$1" && return 0
  done
  die "candump did not start listening on $IF"
}
stop_candump() { kill -TERM "$cd_pid"; wait "$cd_pid" 2>/dev/null; cd_pid=""; }

# Waits until the node has worked through its receive queue: the frames candump logs (other than
# status and sync frames) stop growing for 1 s. On a loaded machine the node may lag the senders;
# stopping it earlier would leave frames unread in its socket.
wait_quiet() {  # CANDUMP_FILE
  local last=-1 now i
  for i in $(seq 120); do
    now=$(grep -cv -e ' 700#' -e ' 7F0#' "$1")
    [[ $now -eq $last ]] && return 0
    last=$now
    sleep 1
  done
  die "the bus did not become quiet within 120 s"
}

node_pid=""
start_node() {  # NAME [extra args]
  local name=$1; shift
  rm -f "$name.ready"
  # A large receive buffer: the machine may be loaded (ctest -j, UML), and a starved node must not
  # lose frames in the functional cases (the burst case counts what it loses).
  "$node" --config "$config" --interface "$IF" --rcvbuf "${RCVBUF:-16777216}" --ready "$name.ready" --stats "$name.stats" "$@" 2>"$name.stderr" &
  node_pid=$!
  local i
  for i in $(seq 400); do
    [[ -f $name.ready ]] && return 0
    kill -0 "$node_pid" 2>/dev/null || { while IFS= read -r l; do echo "$l" >&2; done <"$name.stderr"; die "qsmf-node exited at start-up"; }
    sleep 0.01
  done
  die "qsmf-node did not become ready"
}
stop_node() {  # NAME: SIGTERM, wait, record the exit status
  kill -TERM "$node_pid"
  wait "$node_pid"
  echo $? >"$1.rc"
  while IFS= read -r l; do echo "$l"; done <"$1.stderr"  # (no cat: see vcan-run)
  node_pid=""
}

case $case_name in
  filter)
    start_candump candump.log
    start_node node
    while read -r _ _ frame; do cansend "$IF" "$frame"; done <head.log  # one cansend per frame
    canplayer -I rest.log                                                 # at the log's own pace
    wait_quiet candump.log
    stop_node node
    stop_candump ;;
  lost)
    start_candump candump.log
    start_node node
    canplayer -I in.log
    wait_quiet candump.log
    stop_node node
    stop_candump ;;
  malformed)
    start_node node --no-status
    start_candump candump.log
    while read -r frame; do cansend "$IF" "$frame"; sleep 0.01; done <frames.txt
    sleep 0.3
    stop_node node
    stop_candump ;;
  recovery)
    # candump itself stops at ENETDOWN/ENODEV ("read: Network is down"): one per phase.
    start_node node --no-status
    start_candump candump0.log
    canplayer -I chunk0.log
    wait_quiet candump0.log
    stop_candump
    log "link down"
    ip link set "$IF" down
    sleep 0.3
    cansend "$IF" 100#00 2>/dev/null && die "cansend on a down link succeeded"
    log "link up"
    ip link set "$IF" up
    sleep 0.3
    start_candump candump1.log
    canplayer -I chunk1.log
    wait_quiet candump1.log
    stop_candump
    log "delete $IF"
    ip link del "$IF"
    sleep 0.4
    kill -0 "$node_pid" 2>/dev/null && echo 1 >alive-after-delete || echo 0 >alive-after-delete
    log "re-create $IF"
    ip link add dev "$IF" type vcan && ip link set up "$IF"
    sleep 0.5  # the node looks for the interface every 20 ms
    start_candump candump2.log
    canplayer -I chunk2.log
    wait_quiet candump2.log
    stop_candump
    stop_node node ;;
  burst)
    RCVBUF=212992  # the kernel's default: the burst may overflow it, and must count what it loses
    # Same run: the node and candump listen; canplayer sends as fast as it can (-t -g 0).
    start_node node --no-status
    start_candump candump.log
    t0=$(date +%s.%N)
    canplayer -t -g 0 -I burst.log
    t1=$(date +%s.%N)
    echo "$t0 $t1" >burst.times
    wait_quiet candump.log
    # SO_RXQ_OVFL arrives with the next frame read: one more frame after the queue has drained
    # reports the drops that happened after the last frame the node read.
    canplayer -I trailer.log
    wait_quiet candump.log
    stop_node node
    stop_candump
    ip -s link show "$IF" >iplink.txt ;;
  *) die "unknown case $case_name" ;;
esac
exit 0

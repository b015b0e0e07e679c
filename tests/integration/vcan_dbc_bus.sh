#!/bin/bash
# The bus half of test_vcan_node_dbc.py, on a live vcan0 (inside tools/vcan/vcan-run; no Python
# runs there, see vcan_bus_cases.sh): qsmf-node with sensor = dbc channels, candump -L logging
# the bus, and one cansend per line of WORK/frames.txt (CAN FD frames as "ID##FLAGS...").
#   vcan_dbc_bus.sh WORK NODE CONFIG
set -u
work=$1 node=$2 config=$3
IF=vcan0
cd "$work" || exit 2
die() { echo "bus[dbc]: error: $*" >&2; exit 1; }

: >candump.log
stdbuf -oL candump -L "$IF" >candump.log &
cd_pid=$!
for i in $(seq 200); do  # until candump provably hears (0x7F0: consumed by nobody)
  cansend "$IF" "7F0#$(printf %02X $((i % 256)))"
  sleep 0.02
  grep -q "7F0#" candump.log && break
  [[ $i -eq 200 ]] && die "candump did not start listening on $IF"
done

rm -f node.ready
"$node" --config "$config" --interface "$IF" --ready node.ready --stats node.stats 2>node.stderr &
node_pid=$!
for i in $(seq 400); do
  [[ -f node.ready ]] && break
  kill -0 "$node_pid" 2>/dev/null || { while IFS= read -r l; do echo "$l" >&2; done <node.stderr; die "qsmf-node exited at start-up"; }
  sleep 0.01
  [[ $i -eq 400 ]] && die "qsmf-node did not become ready"
done

while read -r frame; do cansend "$IF" "$frame" || die "cansend $frame failed"; done <frames.txt

# Until the node has answered every input (the outputs stop growing for 1 s).
last=-1
for i in $(seq 120); do
  now=$(grep -c -e ' 601##' -e ' 603#' candump.log)
  [[ $now -eq $last ]] && break
  last=$now
  sleep 1
done
kill -TERM "$node_pid"
wait "$node_pid"
echo $? >node.rc
while IFS= read -r l; do echo "$l"; done <node.stderr
kill -TERM "$cd_pid"
wait "$cd_pid" 2>/dev/null

# A classical-only interface (vcan defaults to MTU 72: set 16) for a config that needs CAN FD:
# refused at start-up (timeout: a node that starts anyway fails the check, not the harness).
ip link add dev vcan1 type vcan && ip link set vcan1 mtu 16 && ip link set vcan1 up || die "cannot make vcan1"
timeout 20 "$node" --config "$config" --interface vcan1 2>mtu.stderr </dev/null &
wait $!
echo $? >mtu.rc
exit 0

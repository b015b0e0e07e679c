#!/usr/bin/env bash
# Figures for the README, measured on vcan0 (through vcan-run: inside user-mode Linux on a kernel
# without CAN). Not a test: it reports what it measures.
#   tools/vcan/measure.sh BUILD_DIR [N_BURST] [N_PACED]
# 1. Throughput, one run: canplayer -t -g 0 sends N_BURST encoder frames as fast as it can;
#    qsmf-node and candump (filtered to the same input id) read them on the same vcan0, both with
#    a 64 MiB receive buffer so neither drops. Rates: frames / (time the reader was done - kernel
#    receive time of the first frame). The node is done at its last published output (its --log
#    time); candump when `candump -n N_BURST` exits.
# 2. Latency: canplayer sends N_PACED frames at the log's 1 kHz pace; candump logs the inputs and
#    the node's outputs with kernel receive timestamps (SO_TIMESTAMP); latency of sample k =
#    t(output k) - t(input k), both kernel times on the same socket.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
build=$(cd "${1:?usage: measure.sh BUILD_DIR [N_BURST] [N_PACED]}" && pwd)
nb=${2:-50000}
np=${3:-5000}
py=/usr/bin/python3
work=$(mktemp -d "${TMPDIR:-/tmp}/qsmf-measure.XXXXXX")
node=$build/bin/qsmf-node
[[ -x $node ]] || { echo "measure.sh: $node not built" >&2; exit 1; }

cat >"$work/node.conf" <<'EOF'
# one encoder channel, as in tests/integration/node_test.conf
[node]
status_period_ms = 0
[channel wheel]
sensor = encoder
input_id = 0x100
output_id = 0x201
counts_per_rev = 4096
max_abs_delta = 100000
F = 20000
alpha = 4
T = 0.001
policy = float
EOF
# Encoder frames only (every line with 100#).
"$py" "$root/tests/integration/make_sensor_log.py" "$work/all.log" --frames "$((nb > np ? nb : np))"
awk -v n="$nb" '/ 100#/ && k++ < n' "$work/all.log" >"$work/burst.log"
awk -v n="$np" '/ 100#/ && k++ < n' "$work/all.log" >"$work/paced.log"

cat >"$work/bus.sh" <<EOF
set -eu
cd "$work"
now() { date +%s.%N; }
"$node" --config node.conf --interface vcan0 --rcvbuf 67108864 --log node-burst.log --ready r1 --quiet &
n=\$!
while [ ! -f r1 ]; do sleep 0.01; done
candump -r 67108864 -n $nb -L vcan0,100:7FF >cd-burst.log &
c=\$!
sleep 0.5
canplayer -t -g 0 -I burst.log
now >sender-done
wait \$c
now >candump-done
# the node is done when its log stops growing
last=-1; while :; do cur=\$(wc -l <node-burst.log); [ "\$cur" = "\$last" ] && break; last=\$cur; sleep 1; done
kill -TERM \$n; wait \$n
"$node" --config node.conf --interface vcan0 --rcvbuf 67108864 --ready r2 --quiet &
n=\$!
while [ ! -f r2 ]; do sleep 0.01; done
candump -r 67108864 -L vcan0 >cd-paced.log &
c=\$!
sleep 0.5
canplayer -I paced.log
sleep 1
kill -TERM \$n; wait \$n
kill -TERM \$c; wait \$c || true
EOF
"$here/vcan-run" --launcher "$build/bin/qsmf-uml-launch" --timeout 600 -- bash "$work/bus.sh"

"$py" - "$work" "$nb" "$np" <<'EOF'
import sys
work, nb, np_ = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
def log(path):
    out = []
    for line in open(path):
        if line.startswith("("):
            ts, _, fr = line.split()[:3]
            out.append((float(ts.strip("()")), int(fr.split("#")[0], 16)))
    return out
cd = log(work + "/cd-burst.log")
t_first = cd[0][0]
t_last_in = cd[-1][0]
t_cd = float(open(work + "/candump-done").read())
nl = log(work + "/node-burst.log")
t_node = nl[-1][0]
rate = lambda n, dt: n / dt
print("| vcan0, %d frames, canplayer -t -g 0 | frames/s |" % nb)
print("|---|---|")
print("| canplayer send rate (kernel timestamps, first to last frame) | %.0f |" % rate(len(cd) - 1, t_last_in - t_first))
print("| candump receive rate (until `candump -n` exits) | %.0f |" % rate(len(cd), t_cd - t_first))
print("| qsmf-node sustained rate (until its last output, %d outputs) | %.0f |" % (len(nl), rate(len(nl) + 1, t_node - t_first)))
p = log(work + "/cd-paced.log")
ins = [t for t, i in p if i == 0x100]
outs = [t for t, i in p if i == 0x201]
lat = sorted((o - i) * 1e6 for i, o in zip(ins[1:], outs))  # the first input only primes
q = lambda f: lat[min(len(lat) - 1, int(f * len(lat)))]
print()
print("| receive-to-publish latency, %d frames at 1 kHz (kernel timestamps) | us |" % len(lat))
print("|---|---|")
print("| p50 | %.0f |" % q(0.50))
print("| p99 | %.0f |" % q(0.99))
print("| max | %.0f |" % lat[-1])
print()
print("inputs %d, outputs %d (the first input only primes the velocity difference)" % (len(ins), len(outs)))
EOF
echo "measure.sh: work files in $work"

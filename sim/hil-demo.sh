#!/usr/bin/env bash
# The hardware-in-the-loop demo: builds qsmf-sim, qsmf-node and the UML launcher, makes a vcan0
# (on the host kernel if it has vcan, else inside user-mode Linux, through tools/vcan/vcan-run),
# plays the ultrasonic and encoder scenarios' sensor frames onto it at their sample rates, lets
# qsmf-node filter them with the F and alpha of the headline qsmf row (qsmf-tune's choice from the
# noisy input), scores the node's output frames against the truth exactly as offline,
# prints the table and writes the plots.
#   sim/hil-demo.sh [OUT_DIR] [extra qsmf-sim options, e.g. --speed 5]
# QSMF_BUILD_DIR picks the build directory (default build/default, the default preset's).
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-sim-out}
shift || true
build=${QSMF_BUILD_DIR:-build/default}
cmake --preset default -B "$build" >/dev/null
cmake --build "$build" -j "$(nproc)" --target qsmf-sim qsmf-node qsmf-uml-launch
bin=$build/bin
echo "== HIL: ultrasonic (T = 10 ms) and encoder (T = 1 ms) frames onto vcan0, qsmf-node filtering"
tools/vcan/vcan-run --launcher "$bin/qsmf-uml-launch" -- \
  "$bin/qsmf-sim" --hil --check --scenario ultrasonic-0cm,ultrasonic-80cm,encoder --out "$out" "$@"
echo "== plots"
/usr/bin/python3 sim/plots/plot_traces.py "$out"

#!/usr/bin/env bash
# The README's main job, on a fresh Debian 12 machine after tools/setup.sh:
#   1. build qsmf's programs and Python module (default preset), the ones the README goes on to
#      use, and run qsmf-filter on the built-in example (a noisy step);
#   2. the hardware-in-the-loop demo: start a real vcan0 (user-mode Linux where the host kernel has
#      no CAN), play the paper's ultrasonic and encoder scenarios onto it as sensor frames,
#      let qsmf-node filter them with the headline row's F and alpha (qsmf-tune's choice from the
#      noisy input), score its output frames against the truth exactly as offline,
#      print the comparison table and write the plots (sim-out/*.png).
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-sim-out}
cmake --preset default >/dev/null
# What the README uses after the demo: the four tools, the benchmarks and the Python module
# (when the preset builds it), not the tests.
targets=(qsmf-filter qsmf-tune qsmf-sim qsmf-node qsmf-uml-launch)
have=$(cmake --build --preset default --target help)
for t in qsmf-bench qsmf_python_module; do  # built when Google Benchmark / pybind11 are there
  grep -q "^$t:" <<<"$have" && targets+=("$t")
done
cmake --build --preset default -j "$(nproc)" --target "${targets[@]}"
echo "== qsmf-filter on a noisy step with impulses (tools/qsmf-filter/example.txt), every 100th sample: x1 x2"
build/default/bin/qsmf-filter --F 200 --alpha 4 --T 0.001 < tools/qsmf-filter/example.txt | awk 'NR % 100 == 1'
bash sim/hil-demo.sh "$out"
echo "== demo done: table above, CSVs and plots in $out/"

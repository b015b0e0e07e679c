#!/usr/bin/env bash
# The README's main job: build qsmf and run the demo.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake --preset default >/dev/null
cmake --build --preset default -j "$(nproc)" --target qsmf-filter
echo "== qsmf-filter on a noisy step with impulses (tools/qsmf-filter/example.txt): every 50th sample"
build/default/bin/qsmf-filter --F 200 --alpha 4 --T 0.001 < tools/qsmf-filter/example.txt | awk 'NR % 50 == 1'

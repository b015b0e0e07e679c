#!/usr/bin/env bash
# The plot script renders PNGs from what qsmf-sim writes (step and ultrasonic scenarios).
set -euo pipefail
sim=$1 python=$2 script=$3 out=$4
rm -rf "$out" && mkdir -p "$out"
"$sim" --quiet --scenario step,ultrasonic-0cm --out "$out" >/dev/null
"$python" "$script" "$out" >/dev/null
for n in step ultrasonic-0cm; do
  f=$out/$n.png
  [[ -s $f ]] || { echo "plot_test: $f was not written" >&2; exit 1; }
  # A PNG starts with \x89PNG.
  [[ $(head -c 4 "$f" | od -An -tx1 | tr -d ' ') == 89504e47 ]] || { echo "plot_test: $f is not a PNG" >&2; exit 1; }
done
echo "plots ok"

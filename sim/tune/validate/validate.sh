#!/usr/bin/env bash
# The full validation table of docs/tuning.md: qsmf::tune against the truth on 12 recordings of
# every class (seeds 1-12; the ctest tune.validation checks seeds 1-3), as markdown, and one CSV
# row per recording (tuned, oracle and old-rule settings and RMSEs, the tuner's warnings).
#   sim/tune/validate/validate.sh [BUILD_DIR] [OUT_DIR]     (defaults: build/default, tune-out)
set -euo pipefail
build=${1:-build/default}
out=${2:-tune-out}
mkdir -p "$out"
"$build/bin/qsmf-tune-validate" --seeds 12 --markdown --rows "$out/rows.csv" | tee "$out/table.md"
echo "wrote $out/table.md and $out/rows.csv" >&2

#!/usr/bin/env bash
# The long soak: streams SOAK_FRAMES (default 10 000 000) valid sensor frames at SOAK_RATE frames/s
# (default 6000, what qsmf-node sustains without kernel drops inside user-mode Linux on 2 cores)
# through qsmf-node on a live vcan0 (tools/vcan/vcan-run), sampling the node's RSS and open file
# descriptors every second, and checks: sent = in + kernel drops (nothing unaccounted), the
# node's own balance, RSS at most 256 kB above its value after the first second, no fd growth.
# The short version (200 000 frames) is the ctest vcan_fault_soak.
#
#   tools/soak/soak.sh [BUILD_DIR]          # BUILD_DIR default build/ci (configured and built)
#   SOAK_FRAMES=1000000 SOAK_RATE=8000 tools/soak/soak.sh build/ci
# Prints the checks and a FIGURES line (frames, lost, frames/s, RSS and fd margins); exits non-zero
# if a check fails.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build=$(cd "${1:-$root/build/ci}" && pwd)
frames=${SOAK_FRAMES:-10000000}
rate=${SOAK_RATE:-6000}
for b in qsmf-node qsmf-fault-tool qsmf-uml-launch; do
  [[ -x $build/bin/$b ]] || { echo "soak: $build/bin/$b missing: build first (cmake --build $build)" >&2; exit 1; }
done
work=$(mktemp -d "${TMPDIR:-/tmp}/qsmf-soak.XXXXXX")
# Time for the stream at the nominal rate, twice over, plus start-up and drain.
limit=$((frames * 2 / rate + 120))
echo "soak: $frames frames at $rate frames/s (about $((frames / rate)) s), work dir $work, limit $limit s"
exec "$root/tools/vcan/vcan-run" --timeout "$limit" --launcher "$build/bin/qsmf-uml-launch" -- \
  env SOAK_FRAMES="$frames" SOAK_RATE="$rate" \
  bash "$root/tests/reliability/vcan_faults.sh" soak "$work" "$build/bin/qsmf-node" \
  "$build/bin/qsmf-fault-tool" "$root/tests/reliability/reliability_node.conf"

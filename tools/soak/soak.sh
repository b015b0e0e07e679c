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
work=${SOAK_WORK:-$build/soak/$(date +%Y%m%d-%H%M%S)}
mkdir -p "$work"
# Time for the stream at the nominal rate, twice over, plus start-up and drain.
limit=$((frames * 2 / rate + 120))
echo "soak: $frames frames at $rate frames/s (about $((frames / rate)) s), work dir $work, limit $limit s"
rc=0
"$root/tools/vcan/vcan-run" --timeout "$limit" --launcher "$build/bin/qsmf-uml-launch" -- \
  env SOAK_FRAMES="$frames" SOAK_RATE="$rate" \
  bash "$root/tests/reliability/vcan_faults.sh" soak "$work" "$build/bin/qsmf-node" \
  "$build/bin/qsmf-fault-tool" "$root/tests/reliability/reliability_node.conf" || rc=$?

# The same checks again on the host, from the files the run left in $work, so that the figures
# survive even if the relay of the run's output failed.
stat() { awk -v k="$2" '$1 == k { print $2; found = 1 } END { if (!found) print -1 }' "$1"; }
[[ -f $work/node.stats && -f $work/stream.stats && -f $work/node.samples ]] ||
  { echo "soak: the run left no results in $work (vcan-run exit $rc)" >&2; exit 1; }
sent=$(stat "$work/stream.stats" sent) ms=$(stat "$work/stream.stats" elapsed_ms)
in=$(stat "$work/node.stats" frames_in) ovfl=$(stat "$work/node.stats" rx_overflow) lost=$(stat "$work/node.stats" lost)
read -r rss1 rss_max fd1 fd_max n < <(awk 'NR == 1 { r = $2; f = $3 } { if ($2 > m) m = $2; if ($3 > fm) fm = $3 }
  END { print r, m, f, fm, NR }' "$work/node.samples")
fails=0
verdict() { if (( $1 )); then echo "ok    $2"; else echo "FAIL  $2"; fails=$((fails + 1)); fi; }
verdict "$(cat "$work/node.rc") == 0" "qsmf-node exited 0"
verdict "$(stat "$work/node.stats" balanced) == 1" "in = filtered + primed + held + rejected"
verdict "sent == frames" "sent $sent of $frames frames"
verdict "sent == in + ovfl" "sent $sent = in $in + kernel drops $ovfl (unaccounted: $((sent - in - ovfl)))"
verdict "rss_max - rss1 <= 256" "RSS after 1 s $rss1 kB, at most $rss_max kB over $n samples"
verdict "fd_max == fd1" "open fds $fd1, at most $fd_max"
echo "SOAK frames=$sent in=$in kernel_drops=$ovfl alive_gaps=$lost unaccounted=$((sent - in - ovfl)) seconds=$((ms / 1000)) frames_per_s=$((sent * 1000 / (ms > 0 ? ms : 1))) rss_kb=$rss1..$rss_max fds=$fd1..$fd_max"
# vcan-run's own failure (125: e.g. its run directory vanished, so the output was not relayed)
# does not hide the result: the host-side checks above decide then. A failed check inside does.
((rc == 125)) && echo "soak: vcan-run reported a harness failure (125); the host-side checks above stand"
((fails == 0 && (rc == 0 || rc == 125)))

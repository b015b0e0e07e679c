#!/bin/bash
# Fault injection on a live vcan0 (run inside tools/vcan/vcan-run): qsmf-node runs under a
# steady stream of valid sensor frames from qsmf-fault-tool while one fault is injected; then the
# node must still be running (or, for a bad config, refuse cleanly), must have recovered by
# itself (it filters and publishes again), and its counters must account for every frame:
#   in = filtered + primed + held + rejected      (the node's own balance)
#   sent = in + lost                               (every frame the kernel accepted from the sender
#                                                  was read, or is missing from the alive counter)
#   sent = in + rx_overflow                        (where the kernel dropped them: SIGSTOP, flood)
# Only bash, awk, can-utils, iproute2 and the two binaries run here (no Python inside UML).
#   vcan_faults.sh CASE WORK NODE TOOL CONFIG
# Cases: downup delete errors flood sigstop stopdrain badconfig soak (soak: SOAK_FRAMES, SOAK_RATE).
set -u
case_name=$1 work=$2 node=$3 tool=$4 config=$5
IF=vcan0
mkdir -p "$work" && cd "$work" || exit 2
rm -f ./*.stats ./*.err ./*.ready ./stop ./*.samples

fails=0
check() {  # CONDITION-AS-STRING MESSAGE: evaluated by bash arithmetic
  if (( $1 )); then echo "ok    $2"; else echo "FAIL  $2"; fails=$((fails + 1)); fi
}
die() { echo "faults[$case_name]: error: $*" >&2; exit 1; }
stat() { awk -v k="$2" '$1 == k { print $2; found = 1 } END { if (!found) print -1 }' "$1"; }

node_pid=""
start_node() {  # NAME [extra args]
  local name=$1; shift
  # Absolute paths, so that the node's command line names $work (see left_behind).
  "$node" --config "$config" --interface "$IF" --ready "$work/$name.ready" --stats "$work/$name.stats" "$@" 2>"$name.err" &
  local i
  for i in $(seq 500); do
    [[ -s $name.ready ]] && { node_pid=$(cat "$name.ready"); return 0; }
    sleep 0.01
  done
  cat "$name.err" >&2
  die "qsmf-node did not become ready"
}
stop_node() {  # NAME: SIGTERM, wait, exit status into NAME.rc
  kill -TERM "$node_pid"
  wait "$node_pid"
  echo $? >"$1.rc"
}
stream_pid=""
start_stream() {  # RATE
  "$tool" stream "$IF" --rate "$1" --stop-file "$work/stop" >stream.stats 2>stream.err &
  stream_pid=$!
}
stop_stream() {
  touch "$work/stop"
  wait "$stream_pid" || die "the stream sender failed: $(cat stream.err)"
}
# The processes this case started that still run: the node and the senders name $work/ on their
# command lines. None may be left once the case has stopped them (the node killed by SIGTERM).
left_behind() { echo $(pgrep -f -- "$work/"); }
# The node publishes again: 50 output frames within 10 s of the fault ending.
recovered() { timeout 10 candump -n 50 "$IF,201:7FF,210:7FF" >/dev/null 2>&1; }
alive() { kill -0 "$node_pid" 2>/dev/null; }

# Common end of a case: stop the stream, stop the node, check the balance. No wait in between:
# on SIGTERM the node reads what is still queued for it before it exits (case stopdrain).
finish() {  # EXPECT: "gaps" (sent = in + lost) or "overflow" (sent = in + rx_overflow)
  stop_stream
  stop_node node
  local rc sent in filtered primed held rejected lost ovfl bal
  rc=$(cat node.rc) sent=$(stat stream.stats sent) in=$(stat node.stats frames_in)
  filtered=$(stat node.stats filtered) primed=$(stat node.stats primed) held=$(stat node.stats held)
  rejected=$(stat node.stats rejected) lost=$(stat node.stats lost) ovfl=$(stat node.stats rx_overflow)
  bal=$(stat node.stats balanced)
  check "rc == 0" "qsmf-node ran to the end and exits 0 after SIGTERM (rc $rc)"
  check "bal == 1 && in == filtered + primed + held + rejected" \
    "in $in = filtered $filtered + primed $primed + held $held + rejected $rejected"
  if [[ $1 == gaps ]]; then
    check "sent == in + lost" "sent $sent = in $in + lost $lost (alive-counter gaps; kernel drops $ovfl)"
  else
    check "sent + ${EXTRA_CONSUMED:-0} == in + ovfl" \
      "sent $sent + flood ${EXTRA_CONSUMED:-0} = in $in + kernel drops (SO_RXQ_OVFL) $ovfl"
  fi
  echo "FIGURES case=$case_name sent=$sent in=$in filtered=$filtered rejected=$rejected lost=$lost rx_overflow=$ovfl"
  local left
  left=$(left_behind)
  check "${#left} == 0" "no process this case started is left (${left:-none})"
}

case $case_name in
  downup)
    start_node node --rcvbuf 16777216
    start_stream 2000
    sleep 1
    for round in 1 2 3; do
      ip link set "$IF" down; sleep 0.3
      ip link set "$IF" up; sleep 0.5
      alive || break
    done
    check "$(alive && echo 1 || echo 0)" "qsmf-node survives 3 link down/up cycles under a stream"
    recovered; check "$? == 0" "it publishes again after the link came back"
    finish gaps
    check "$(stat node.stats bus_link_down) >= 1 && $(stat node.stats bus_link_up) >= 1" \
      "the link changes were seen: down $(stat node.stats bus_link_down), up $(stat node.stats bus_link_up)"
    check "$(stat stream.stats failed_down) > 0" "the sender was refused while down ($(stat stream.stats failed_down) tries)" ;;
  delete)
    start_node node --rcvbuf 16777216
    start_stream 2000
    sleep 1
    for round in 1 2; do
      ip link del "$IF"; sleep 0.4
      alive || break
      ip link add dev "$IF" type vcan && ip link set up "$IF"; sleep 0.6
    done
    check "$(alive && echo 1 || echo 0)" "qsmf-node survives 2 interface deletions under a stream"
    recovered; check "$? == 0" "it publishes again on the re-created interface"
    finish gaps
    check "$(stat node.stats bus_gone) >= 1 && $(stat node.stats bus_reopened) >= 1" \
      "the deletions were seen: gone $(stat node.stats bus_gone), reopened $(stat node.stats bus_reopened)" ;;
  errors)
    start_node node --rcvbuf 16777216
    start_stream 2000
    sleep 0.5
    "$tool" errors "$IF" --each 5 >errors.stats || die "the error injector failed"
    sleep 0.5
    check "$(alive && echo 1 || echo 0)" "qsmf-node survives error frames of every class"
    recovered; check "$? == 0" "it still publishes"
    finish gaps
    sent_err=$(stat errors.stats error_frames)
    check "$(stat node.stats bus_errors) == sent_err" "bus errors $(stat node.stats bus_errors) = error frames sent $sent_err"
    check "$(stat node.stats rejected) == 0 && $(stat node.stats lost) == 0" "error frames neither rejected data nor broke the alive counters"
    # Every class the injector sent (class_<name>, the node's names) counted as often.
    classes=0
    while read -r key want; do
      [[ $key == class_* ]] || continue
      name=${key#class_} got=$(stat node.stats "bus_error_class_$name")
      check "got == want && want > 0" "error class $name: counted $got, sent $want"
      classes=$((classes + 1))
    done <errors.stats
    check "classes == 10" "the injector reported $classes of the 10 error classes" ;;
  flood)
    start_node node  # the default receive buffer: the flood may overflow it, and must be counted
    start_stream 2000
    sleep 0.5
    "$tool" flood "$IF" --seconds 3 >flood.stats || die "the flooder failed"
    check "$(alive && echo 1 || echo 0)" "qsmf-node survives a 3 s flood"
    recovered; check "$? == 0" "it publishes again after the flood"
    EXTRA_CONSUMED=$(stat flood.stats flood_consumed) finish overflow
    ovfl=$(stat node.stats rx_overflow)
    if (( ovfl == 0 )); then
      check "$(stat node.stats rejected_crc) == $(stat flood.stats flood_rejected_crc)" \
        "no kernel drops: every bad-CRC frame counted ($(stat node.stats rejected_crc) of $(stat flood.stats flood_rejected_crc))"
      check "$(stat node.stats rejected_length) == $(stat flood.stats flood_rejected_length)" \
        "and every wrong-length frame ($(stat node.stats rejected_length) of $(stat flood.stats flood_rejected_length))"
    fi
    check "$(stat node.stats rejected_id) == 0" "the kernel filter kept $(stat flood.stats flood_foreign) foreign frames away (rejected_id 0)"
    echo "FIGURES case=flood flood_frames=$(( $(stat flood.stats flood_consumed) + $(stat flood.stats flood_foreign) ))" ;;
  sigstop)
    start_node node --rcvbuf 32768  # small: the stopped node's queue overflows quickly
    start_stream 2000
    sleep 0.5
    kill -STOP "$node_pid"; sleep 2; kill -CONT "$node_pid"
    sleep 0.5
    check "$(alive && echo 1 || echo 0)" "qsmf-node runs on after SIGSTOP/SIGCONT"
    recovered; check "$? == 0" "it publishes again"
    finish overflow
    check "$(stat node.stats rx_overflow) > 0" "the receive-queue overflow was counted (SO_RXQ_OVFL $(stat node.stats rx_overflow))"
    check "$(stat node.stats lost) > 0" "and seen as alive-counter gaps ($(stat node.stats lost), modulo 256 per channel)" ;;
  stopdrain)
    # SIGTERM while frames wait in the node's queue: they are read and counted before it exits.
    # The node is stopped while they are sent, so all of them are still queued when SIGTERM and
    # SIGCONT arrive together.
    start_node node --rcvbuf 16777216
    kill -STOP "$node_pid"
    "$tool" stream "$IF" --rate 0 --count 500 >stream.stats 2>stream.err || die "the stream sender failed: $(cat stream.err)"
    kill -TERM "$node_pid"
    kill -CONT "$node_pid"
    wait "$node_pid"
    rc=$? sent=$(stat stream.stats sent) in=$(stat node.stats frames_in) drained=$(stat node.stats drained_at_stop)
    check "rc == 0" "qsmf-node exits 0 after SIGTERM (rc $rc)"
    check "sent == 500 && in == sent" "all $sent frames sent while it was stopped were read: in $in"
    check "drained > 0 && drained <= in" "$drained of them after the stop request (drained_at_stop)"
    left=$(left_behind)
    check "${#left} == 0" "no process this case started is left (${left:-none})"
    check "$(stat node.stats balanced) == 1 && $(stat node.stats rx_overflow) == 0" \
      "in $in = filtered $(stat node.stats filtered) + primed $(stat node.stats primed) + held $(stat node.stats held) + rejected $(stat node.stats rejected), no kernel drops"
    echo "FIGURES case=stopdrain sent=$sent in=$in drained_at_stop=$drained" ;;
  badconfig)
    # Each bad config: exit status 1, a message naming file:line and the key, nothing bound.
    n=0
    while IFS='|' read -r name line key text; do
      [[ -z $name || $name == \#* ]] && continue
      printf '%b' "$text" >"$name.conf"
      rm -f "$name.ready"
      "$node" --config "$name.conf" --interface "$IF" --ready "$name.ready" 2>"$name.err" &
      p=$!
      ( sleep 10; kill -TERM $p 2>/dev/null ) &
      w=$!
      wait $p; rc=$?
      kill $w 2>/dev/null; wait $w 2>/dev/null
      msg=$(head -n1 "$name.err")
      ok=1
      [[ $rc -eq 1 ]] || ok=0
      [[ $msg == *"$name.conf:$line:"* ]] || ok=0
      if [[ $key == \[* ]]; then [[ $msg == *"$key"* ]] || ok=0; else [[ -z $key || $msg == *"'$key'"* ]] || ok=0; fi
      [[ ! -e $name.ready ]] || ok=0
      check "ok == 1" "$name: exit $rc, \"$msg\""
      n=$((n + 1))
    done <<'ROWS'
# name|line|key|config text (printf %b)
unknown_key|3|colour|[channel a]\nsensor = encoder\ncolour = red\n
F_not_a_number|4|F|[channel a]\nsensor = encoder\ninput_id = 0x100\nF = fast\nalpha = 4\nT = 0.001\n
F_zero|4|F|[channel a]\nsensor = encoder\ninput_id = 0x100\nF = 0\nalpha = 4\nT = 0.001\n
alpha_below_1|5|alpha|[channel a]\nsensor = encoder\ninput_id = 0x100\nF = 200\nalpha = 0.5\nT = 0.001\n
T_negative|6|T|[channel a]\nsensor = encoder\ninput_id = 0x100\nF = 200\nalpha = 4\nT = -1\n
id_out_of_range|3|input_id|[channel a]\nsensor = encoder\ninput_id = 0x800\nF = 200\nalpha = 4\nT = 0.001\n
bad_sensor|2|sensor|[channel a]\nsensor = lidar\n
bad_policy|7|policy|[channel a]\nsensor = encoder\ninput_id = 0x100\nF = 200\nalpha = 4\nT = 0.001\npolicy = quad\n
no_equals|2||[channel a]\nsensor encoder\n
fixed_overflow|1|[channel a]|[channel a]\nsensor = encoder\ninput_id = 0x100\nF = 1e6\nalpha = 4\nT = 0.1\npolicy = fixed\n
duplicate_input|7|[channel b]|[channel a]\nsensor = encoder\ninput_id = 0x100\nF = 200\nalpha = 4\nT = 0.001\n[channel b]\nsensor = encoder\ninput_id = 0x100\nF = 200\nalpha = 4\nT = 0.001\n
ROWS
    # A config file that is not there at all.
    "$node" --config "$work/missing.conf" --interface "$IF" 2>missing.err; rc=$?
    check "rc == 1" "missing file: exit $rc, \"$(head -n1 missing.err)\""
    n=$((n + 1))
    echo "FIGURES case=badconfig configs=$n" ;;
  soak)
    frames=${SOAK_FRAMES:-200000} rate=${SOAK_RATE:-6000}
    start_node node --rcvbuf 16777216
    "$tool" stream "$IF" --rate "$rate" --count "$frames" >stream.stats 2>stream.err &
    stream_pid=$!
    sleep 1
    rss1=$(awk '/^VmRSS/ { print $2 }' "/proc/$node_pid/status") fd1=$(ls "/proc/$node_pid/fd" | wc -l)
    max_rss=$rss1 max_fd=$fd1
    while kill -0 "$stream_pid" 2>/dev/null; do
      r=$(awk '/^VmRSS/ { print $2 }' "/proc/$node_pid/status") f=$(ls "/proc/$node_pid/fd" | wc -l)
      echo "$(date +%s) $r $f" >>node.samples
      (( r > max_rss )) && max_rss=$r
      (( f > max_fd )) && max_fd=$f
      sleep 1
    done
    wait "$stream_pid" || die "the stream sender failed: $(cat stream.err)"
    rss2=$(awk '/^VmRSS/ { print $2 }' "/proc/$node_pid/status") fd2=$(ls "/proc/$node_pid/fd" | wc -l)
    stop_node node
    sent=$(stat stream.stats sent) in=$(stat node.stats frames_in) lost=$(stat node.stats lost) ovfl=$(stat node.stats rx_overflow)
    ms=$(stat stream.stats elapsed_ms)
    check "$(cat node.rc) == 0" "qsmf-node exits 0 after the soak"
    check "$(stat node.stats balanced) == 1" "in $in = filtered $(stat node.stats filtered) + primed $(stat node.stats primed) + held $(stat node.stats held) + rejected $(stat node.stats rejected)"
    check "sent == in + ovfl" "sent $sent = in $in + kernel drops (SO_RXQ_OVFL) $ovfl: nothing unaccounted"
    check "lost <= ovfl + $(stat node.stats rejected_repeated)" "alive-counter gaps $lost: no frame missing beyond the kernel's drops"
    check "sent == frames" "the sender sent all $frames frames"
    # Flat memory: at most 256 kB above the RSS after the first second, and no fd growth.
    check "max_rss - rss1 <= 256" "RSS after 1 s $rss1 kB, at most $max_rss kB, at the end $rss2 kB"
    check "max_fd == fd1 && fd2 == fd1" "open fds after 1 s $fd1, at most $max_fd, at the end $fd2"
    echo "FIGURES case=soak frames=$sent lost=$lost rx_overflow=$ovfl seconds=$((ms / 1000)) frames_per_s=$((sent * 1000 / (ms > 0 ? ms : 1))) rss_start_kb=$rss1 rss_max_kb=$max_rss rss_end_kb=$rss2 fd_start=$fd1 fd_end=$fd2" ;;
  *) die "unknown case $case_name" ;;
esac
if (( fails > 0 )); then  # every counter, for the reader of a failed run's log
  for f in node.stats stream.stats; do [[ -f $f ]] && { echo "--- $f"; tr '\n' ' ' <"$f"; echo; }; done
fi
echo "faults[$case_name]: $fails failure(s)"
(( fails == 0 ))

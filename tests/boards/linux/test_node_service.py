#!/usr/bin/python3
"""qsmf-node as a service, without systemd, on a live vcan0 (run inside tools/vcan/vcan-run).

  test_node_service.py notify|reload|unprivileged|sandbox|auto --node NODE --config CONF --work DIR

notify: the test binds a unix datagram socket and starts the node with NOTIFY_SOCKET pointing at
  it and WATCHDOG_USEC = 1 s. READY=1 must come first, once the socket is bound (frames sent right
  after it are all counted); WATCHDOG=1 every ~0.5 s (every gap shorter than WATCHDOG_USEC, the
  mean within 0.35..0.65 s) while frames flow and while the bus is idle; STATUS= carries the
  frame counters (its frames_in equals the frames sent) after the version qsmf-node --version
  names, which the start-up log names too; STOPPING=1 at SIGTERM. With WATCHDOG_PID of
  another process there is no WATCHDOG=1, but STATUS= still comes.
reload: SIGHUP mid-stream. The node runs config A; batch 1 is sent; the node is stopped
  (SIGSTOP) while batch 2 is queued in its socket; config B (other tuning and output
  identifiers) replaces the file, SIGHUP, SIGCONT; batch 3; an invalid config C replaces the
  file, SIGHUP (refused: "FILE:LINE: key 'F'" on stderr, the node keeps B); batch 4; SIGTERM.
  Every frame is accounted for: frames in (kept across the reload) = frames sent, no kernel
  drop; reloads 1, reload_refused 1; outputs on A's identifiers only before the reload and on
  B's only after; RELOADING=1 then READY=1 around the reload.
unprivileged: the node as the unit runs it, with no privilege: user nobody, no capability in any
  set (setpriv --bounding-set=-all), no new privileges. It binds, filters, time-stamps and sends on
  vcan0 (every frame counted, outputs sent), and --rcvbuf beyond net.core.rmem_max falls back
  to SO_RCVBUF and says so (SO_RCVBUFFORCE needs CAP_NET_ADMIN).
sandbox: the unit's sandbox against what the node really does, without systemd: the node runs
  under strace (frames, a reload, the link down and up, the interface deleted and re-created,
  a stop) and every system call it made must pass the unit's SystemCallFilter= lines (expanded
  by systemd-analyze syscall-filter) and every socket it opened must be of a family in its
  RestrictAddressFamilies= (both read from the unit file, --unit).
auto: a channel with F = auto (case_auto).
Prints FAIL: lines and exits 1 on any failure.
"""
import argparse
import os
import re
import shutil
import signal
import socket
import struct
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
SO_TIMESTAMP = getattr(socket, "SO_TIMESTAMP", 29)  # asm-generic/socket.h (Python has no name)
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
from checks import FAILS, fail, ok  # noqa: E402


class Notify:
    """The service manager's end of $NOTIFY_SOCKET: an abstract datagram socket."""

    def __init__(self, tag):
        self.name = "@qsmf-notify-%s-%d" % (tag, os.getpid())
        self.sock = socket.socket(socket.AF_UNIX, socket.SOCK_DGRAM)
        self.sock.bind("\0" + self.name[1:])
        self.messages = []  # (monotonic time, text)
        # When the node sent each message (the kernel's SO_TIMESTAMP, realtime clock): the
        # watchdog's gaps are the node's, not this process's (which may be scheduled late).
        self.sock.setsockopt(socket.SOL_SOCKET, SO_TIMESTAMP, 1)
        self.sent_at = []

    def collect(self, seconds):
        end = time.monotonic() + seconds
        while True:
            left = end - time.monotonic()
            if left <= 0:
                return
            self.sock.settimeout(left)
            try:
                data, anc, _, _ = self.sock.recvmsg(4096, socket.CMSG_SPACE(16))
            except socket.timeout:
                return
            stamp = None
            for level, kind, raw in anc:
                if level == socket.SOL_SOCKET and kind == SO_TIMESTAMP:
                    sec, usec = struct.unpack("qq", raw[:16])
                    stamp = sec + usec * 1e-6
            if stamp is None:
                sys.exit("FAIL: no SO_TIMESTAMP on a notify message")
            self.messages.append((time.monotonic(), data.decode()))
            self.sent_at.append(stamp)

    def wait_for(self, key, seconds, after=0):
        """The first message from index `after` on with the line `key`: (time, text, index)."""
        return self.wait_until(lambda m: key in m.split("\n"), seconds, after)

    def wait_until(self, matches, seconds, after=0):
        """The first message from index `after` on that `matches`: (time, text, index)."""
        end = time.monotonic() + seconds
        while True:
            for i in range(after, len(self.messages)):
                t, m = self.messages[i]
                if matches(m):
                    return t, m, i
            after = len(self.messages)
            if time.monotonic() >= end:
                return None
            self.collect(min(0.1, max(0.0, end - time.monotonic())))

    def status(self):
        for _, m in reversed(self.messages):
            for line in m.split("\n"):
                if line.startswith("STATUS="):
                    return line[len("STATUS="):]
        return ""


def status_value(text, key):
    m = re.search(r"(?:^|[ ,;])%s (\d+)" % re.escape(key), text)
    return int(m.group(1)) if m else None


def start_node(a, conf, env_extra, stats, extra=()):
    env = dict(os.environ, **env_extra)
    err = open(os.path.join(a.work, os.path.basename(stats) + ".stderr"), "w")
    p = subprocess.Popen([a.node, "--config", conf, "--interface", "vcan0", "--stats", stats,
                          "--rcvbuf", "4000000", *extra], env=env, stderr=err,
                         stdout=subprocess.DEVNULL)
    return p, err.name


def send(log, gap_ms=0):
    r = subprocess.run(["canplayer", "-t", "-g", str(gap_ms), "-I", log, "vcan0=vcan0"],
                       capture_output=True, text=True)
    if r.returncode != 0:
        fail("canplayer -I %s: %s" % (log, r.stderr))


def read_stats(path):
    out = {}
    for line in open(path):
        k, v = line.split()
        out[k] = float(v) if k.endswith(".F") or k.endswith(".alpha") else int(v)
    return out


def make_log(a, frames):
    log = os.path.join(a.work, "sensors.log")
    r = subprocess.run([sys.executable, os.path.join(a.source, "tests", "integration",
                                                     "make_sensor_log.py"), log,
                        "--frames", str(frames)], capture_output=True, text=True)
    if r.returncode != 0:
        print(r.stderr)
        sys.exit("FAIL: make_sensor_log.py")
    return [l for l in open(log) if l.startswith("(")]


def write_batch(a, lines, name):
    path = os.path.join(a.work, name)
    with open(path, "w") as f:
        f.writelines(lines)
    return path


def stop(p, seconds=10):
    p.send_signal(signal.SIGTERM)
    try:
        return p.wait(seconds)
    except subprocess.TimeoutExpired:
        p.kill()
        return -999


def case_notify(a):
    lines = make_log(a, 600)
    first, second = write_batch(a, lines[:200], "b1.log"), write_batch(a, lines[200:], "b2.log")
    n = Notify("notify")
    stats = os.path.join(a.work, "notify.stats")
    t0 = time.monotonic()
    p, errf = start_node(a, a.config, {"NOTIFY_SOCKET": n.name, "WATCHDOG_USEC": "1000000"}, stats)
    got = n.wait_for("READY=1", 15)
    if got is None:
        fail("no READY=1 within 15 s (stderr: %s)" % open(errf).read()[-300:])
        p.kill()
        return
    if n.messages[0][1].split("\n")[0] != "READY=1":
        fail("the first message is not READY=1: %r" % n.messages[0][1])
    ok("READY=1 after %.2f s: %r" % (got[0] - t0, got[1]))
    send(first)      # right after READY: the socket is bound, none of these may be missed
    n.collect(2.0)   # idle
    send(second)
    n.collect(2.5)
    code = stop(p)
    n.collect(1.0)
    if code != 0:
        fail("node exit status %d: %s" % (code, open(errf).read()[-300:]))
    pings = [n.sent_at[i] for i, (_, m) in enumerate(n.messages) if "WATCHDOG=1" in m.split("\n")]
    gaps = [b - a_ for a_, b in zip([n.sent_at[got[2]]] + pings, pings)]
    if len(pings) < 6:
        fail("only %d WATCHDOG=1 in %.1f s (want one per 0.5 s)" % (len(pings), n.messages[-1][0] - got[0]))
    elif max(gaps) >= 1.0 or not 0.35 <= sum(gaps) / len(gaps) <= 0.65:
        fail("WATCHDOG=1 gaps %s s: want every gap < 1.0 s and a mean of 0.5 s" % ["%.2f" % g for g in gaps])
    else:
        ok("%d WATCHDOG=1, gaps %.2f..%.2f s, mean %.3f s (WATCHDOG_USEC 1 s)" % (
            len(pings), min(gaps), max(gaps), sum(gaps) / len(gaps)))
    sent = len(lines)
    st = read_stats(stats)
    before_stop = [m for _, m in n.messages if "STOPPING=1" not in m]
    last = ""
    for m in reversed(before_stop):
        for line in m.split("\n"):
            if line.startswith("STATUS=") and not last:
                last = line[7:]
    if status_value(last, "frames_in") != sent:
        fail("the last STATUS= before the stop says in %s, %d frames were sent: %r" % (
            status_value(last, "frames_in"), sent, last))
    else:
        ok("STATUS=%s" % last)
    if st.get("frames_in") != sent:
        fail("--stats in %s != %d sent" % (st.get("frames_in"), sent))
    # The build that runs, as its --version names it, leads STATUS= and the start-up log.
    v = subprocess.run([a.node, "--version"], capture_output=True, text=True).stdout.splitlines()
    summary = "qsmf " + v[0].split(" (qsmf) ")[-1] + (" (%s)" % v[1] if len(v) > 1 else "")
    if not last.startswith(summary + ": frames_in "):
        fail("STATUS= does not start with the version %r: %r" % (summary, last))
    elif "qsmf-node: %s\n" % summary not in open(errf).read():
        fail("the start-up log does not name the version %r: %s" % (summary, open(errf).read()[:300]))
    else:
        ok("STATUS= and the start-up log name %s" % summary)
    if not any("STOPPING=1" in m.split("\n") for _, m in n.messages):
        fail("no STOPPING=1 at SIGTERM")

    # The watchdog of another process: STATUS= only.
    n2 = Notify("otherpid")
    p, errf = start_node(a, a.config, {"NOTIFY_SOCKET": n2.name, "WATCHDOG_USEC": "1000000",
                                       "WATCHDOG_PID": "1"}, stats + "2")
    if n2.wait_for("READY=1", 15) is None:
        fail("WATCHDOG_PID=1: no READY=1")
    n2.collect(2.2)
    stop(p)
    if any("WATCHDOG=1" in m.split("\n") for _, m in n2.messages):
        fail("WATCHDOG=1 sent although WATCHDOG_PID names another process")
    elif not any(m.startswith("STATUS=") for _, m in n2.messages):
        fail("WATCHDOG_PID=1: no STATUS= in 2 s")
    else:
        ok("WATCHDOG_PID of another process: no WATCHDOG=1, %d STATUS= messages" % sum(
            m.startswith("STATUS=") for _, m in n2.messages))


def case_reload(a):
    lines = make_log(a, 3000)
    q = len(lines) // 6
    batches = [lines[:2 * q], lines[2 * q:3 * q], lines[3 * q:5 * q], lines[5 * q:]]
    logs = [write_batch(a, b, "batch%d.log" % i) for i, b in enumerate(batches, 1)]
    conf = os.path.join(a.work, "node.conf")
    shutil.copy(a.config, conf)
    dump = open(os.path.join(a.work, "candump.log"), "w")
    cd = subprocess.Popen(["candump", "-L", "vcan0"], stdout=dump)
    n = Notify("reload")
    stats = os.path.join(a.work, "reload.stats")
    p, errf = start_node(a, conf, {"NOTIFY_SOCKET": n.name}, stats)
    if n.wait_for("READY=1", 15) is None:
        fail("no READY=1: %s" % open(errf).read()[-300:])
        p.kill()
        cd.kill()
        return
    send(logs[0])
    # Stop the node only once it has read the first batch (its STATUS= every second says how
    # many frames it read): a fixed half second was too short on a loaded machine, and the rest
    # of the batch, read after the SIGCONT but before the reload, came out on A's identifiers
    # after the reload's time stamp.
    def read_all(m):
        got = re.search(r"frames_in (\d+)", m)
        return got is not None and int(got.group(1)) >= len(batches[0])

    if n.wait_until(read_all, 20) is None:
        fail("the node had not read the first %d frames after 20 s" % len(batches[0]))
    p.send_signal(signal.SIGSTOP)
    send(logs[1])  # queued in the stopped node's socket
    shutil.copy(a.config_b, conf)
    t_reload = time.time()  # candump's time stamps are CLOCK_REALTIME too
    seen = len(n.messages)
    p.send_signal(signal.SIGHUP)
    p.send_signal(signal.SIGCONT)
    reloading = n.wait_for("RELOADING=1", 10, after=seen)
    ready = n.wait_for("READY=1", 10, after=reloading[2] + 1) if reloading else None
    if ready is None:
        fail("no RELOADING=1 then READY=1 after the SIGHUP with a valid config")
    else:
        ok("RELOADING=1, then %r" % ready[1])
    send(logs[2])
    time.sleep(0.5)
    shutil.copy(a.config_bad, conf)
    p.send_signal(signal.SIGHUP)
    time.sleep(1.0)
    if p.poll() is not None:
        fail("the node exited (%d) after an invalid config" % p.returncode)
        return
    send(logs[3])
    time.sleep(0.5)
    code = stop(p)
    time.sleep(0.3)
    cd.send_signal(signal.SIGINT)
    cd.wait(5)
    dump.close()
    err = open(errf).read()
    if code != 0:
        fail("node exit status %d: %s" % (code, err[-400:]))
    st = read_stats(stats)
    sent = len(lines)
    got = st.get("frames_in", -1) + st.get("rx_overflow", 0)
    if st.get("frames_in") != sent or st.get("rx_overflow", 0) != 0:
        fail("frames in %s + kernel drops %s != %d sent" % (st.get("frames_in"), st.get("rx_overflow"), sent))
    else:
        ok("every frame accounted for: %d sent = %d in (kept across the reload), 0 kernel drops; "
           "%d were queued while the node was stopped and read after the reload" % (
               sent, got, len(batches[1])))
    if st.get("reloads") != 1 or st.get("reload_refused") != 1:
        fail("reloads %s, reload_refused %s: want 1 and 1" % (st.get("reloads"), st.get("reload_refused")))
    else:
        ok("reloads 1, reload_refused 1")
    m = re.search(r"refused the new config: %s:(\d+): key 'F'" % re.escape(conf), err)
    if not m:
        fail("no 'FILE:LINE: key' refusal on stderr: %s" % err[-500:])
    else:
        ok("invalid config refused: %s" % err[m.start():].split("\n")[0])
    if st.get("balanced") != 1 or st.get("rejected") != 0 or st.get("lost") != 0:
        fail("in = filtered + primed + held + rejected does not hold, or frames were rejected or "
             "lost across the reload: %s" % st)
    # Output identifiers: A's before the reload, B's after.
    frames = [(float(l.split()[0].strip("()")), l.split()[2].split("#")[0])
              for l in open(dump.name) if l.startswith("(")]
    a_ids, b_ids = set(a.a_outputs.split(",")), set(a.b_outputs.split(","))
    before = [i for t, i in frames if t < t_reload]
    after = [i for t, i in frames if t >= t_reload]
    if any(i in b_ids for i in before) or not any(i in a_ids for i in before):
        fail("before the reload the node published %s" % sorted(set(before) & (a_ids | b_ids)))
    elif any(i in a_ids for i in after) or not any(i in b_ids for i in after):
        fail("after the reload the node published %s" % sorted(set(after) & (a_ids | b_ids)))
    else:
        ok("outputs on %s before the reload (%d), on %s after (%d)" % (
            sorted(a_ids), sum(i in a_ids for i in before), sorted(b_ids), sum(i in b_ids for i in after)))


def case_unprivileged(a):
    lines = make_log(a, 1000)
    log = write_batch(a, lines, "all.log")
    os.chmod(a.work, 0o777)
    stats = os.path.join(a.work, "unpriv.stats")
    n = Notify("unpriv")
    env = dict(os.environ, NOTIFY_SOCKET=n.name)
    err = open(os.path.join(a.work, "unpriv.stderr"), "w")
    p = subprocess.Popen(["setpriv", "--reuid=65534", "--regid=65534", "--clear-groups",
                          "--inh-caps=-all", "--bounding-set=-all", "--no-new-privs", "--",
                          a.node, "--config", a.config, "--interface", "vcan0", "--stats", stats,
                          "--rcvbuf", "64000000"], env=env, stderr=err, stdout=subprocess.DEVNULL)
    if n.wait_for("READY=1", 15) is None:
        fail("unprivileged: no READY=1: %s" % open(err.name).read()[-300:])
        p.kill()
        return
    caps = {}
    for line in open("/proc/%d/status" % p.pid):
        k, _, v = line.partition(":")
        if k in ("Uid", "CapEff", "CapPrm", "CapBnd", "CapAmb", "NoNewPrivs"):
            caps[k] = v.split()[0]
    if caps.get("Uid") != "65534" or any(int(caps.get(k, "1"), 16) for k in
                                         ("CapEff", "CapPrm", "CapBnd", "CapAmb")):
        fail("the node is not unprivileged: %s" % caps)
    send(log, gap_ms=1)  # its receive buffer is the unprivileged default: do not flood it
    time.sleep(0.5)
    # The kernel reports drops (SO_RXQ_OVFL) with the next frame it queues: drops at the end of
    # the stream show only once one more frame arrives after the node has read the queue dry.
    send(write_batch(a, lines[-1:], "last_again.log"))
    time.sleep(0.5)
    lines = lines + lines[-1:]
    code = stop(p)
    err.close()
    text = open(err.name).read()
    if code != 0:
        fail("unprivileged node exit %d: %s" % (code, text[-300:]))
        return
    st = read_stats(stats)
    if (st.get("frames_in", 0) + st.get("rx_overflow", 0) != len(lines) or st.get("frames_in", 0) < len(lines) // 2
            or st.get("frames_out", 0) < st.get("frames_in", 0) - 2 or st.get("bus_tx_frames", 0) < st.get("frames_out", 0)):
        fail("unprivileged: in %s + kernel drops %s, outputs %s, tx %s for %d frames sent" % (
            st.get("frames_in"), st.get("rx_overflow"), st.get("frames_out"), st.get("bus_tx_frames"), len(lines)))
    else:
        ok("unprivileged (%s): %d sent = %d in + %d kernel drops; %d outputs sent, %d frames on the bus" % (
            " ".join("%s %s" % kv for kv in sorted(caps.items())), len(lines), st["frames_in"],
            st.get("rx_overflow", 0), st["frames_out"], st["bus_tx_frames"]))
    if "SO_RCVBUFFORCE" not in text:
        fail("no word of the refused SO_RCVBUFFORCE on stderr: %s" % text[-300:])
    else:
        ok([l for l in text.split("\n") if "SO_RCVBUFFORCE" in l][0])


def unit_settings(path):
    """The unit file's settings, key -> list of values (repeated keys in order)."""
    out = {}
    for line in open(path):
        line = line.strip()
        if line and not line.startswith(("#", "[")) and "=" in line:
            k, v = line.split("=", 1)
            out.setdefault(k, []).append(v)
    return out


def syscall_group(name, seen=None):
    """The system calls of a systemd group (@system-service ...), nested groups expanded."""
    seen = set() if seen is None else seen
    r = subprocess.run(["systemd-analyze", "syscall-filter", name], capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit("FAIL: systemd-analyze syscall-filter %s: %s" % (name, r.stderr))
    calls = set()
    for line in r.stdout.splitlines():
        w = line.strip()
        if not w or w.startswith("#") or w == name or w.endswith(":"):
            continue
        if w.startswith("@"):
            if w not in seen:
                seen.add(w)
                calls |= syscall_group(w, seen)
        else:
            calls.add(w)
    return calls


def case_sandbox(a):
    u = unit_settings(a.unit)
    allowed, denied = set(), set()
    for v in u.get("SystemCallFilter", []):
        deny = v.startswith("~")
        names = set()
        for w in v.lstrip("~").split():
            names |= syscall_group(w) if w.startswith("@") else {w}
        (denied if deny else allowed).update(names)
    families = set(" ".join(u.get("RestrictAddressFamilies", [])).split())
    if not allowed or not families:
        fail("no SystemCallFilter= or RestrictAddressFamilies= in %s" % a.unit)
        return
    lines = make_log(a, 1000)
    log = write_batch(a, lines, "all.log")
    trace = os.path.join(a.work, "strace.txt")
    n = Notify("sandbox")
    conf = os.path.join(a.work, "node.conf")
    shutil.copy(a.config, conf)
    env = dict(os.environ, NOTIFY_SOCKET=n.name, WATCHDOG_USEC="400000")
    err = open(os.path.join(a.work, "sandbox.stderr"), "w")
    ready = os.path.join(a.work, "ready")
    p = subprocess.Popen(["strace", "-f", "-qq", "-o", trace, a.node, "--config", conf,
                          "--interface", "vcan0", "--ready", ready], env=env, stderr=err,
                         stdout=subprocess.DEVNULL)
    if n.wait_for("READY=1", 20) is None:
        fail("sandbox: no READY=1 under strace: %s" % open(err.name).read()[-300:])
        p.kill()
        return
    pid = int(open(ready).read())
    send(log, gap_ms=1)
    shutil.copy(a.config_b, conf)
    os.kill(pid, signal.SIGHUP)
    n.collect(0.5)
    for cmd in (["ip", "link", "set", "vcan0", "down"], ["ip", "link", "set", "vcan0", "up"],
                ["ip", "link", "del", "vcan0"], ["ip", "link", "add", "dev", "vcan0", "type", "vcan"],
                ["ip", "link", "set", "vcan0", "up"]):
        subprocess.run(cmd, check=False)
        time.sleep(0.3)
    send(log, gap_ms=1)
    n.collect(0.5)
    os.kill(pid, signal.SIGTERM)
    p.wait(20)
    err.close()
    text = open(err.name).read()
    for want in ("link down", "interface back", "SIGHUP: reloaded"):
        if want not in text:
            fail("sandbox: the run did not go through '%s': %s" % (want, text[-400:]))
    calls, fams = set(), set()
    for line in open(trace):
        m = re.match(r"^\d+\s+([a-z_0-9]+)\(", line)
        if m:
            calls.add(m.group(1))
        m = re.match(r"^\d+\s+socket\((AF_[A-Z0-9]+)", line)
        if m:
            fams.add(m.group(1))
    calls.discard("execve")  # strace's own start of the program (systemd execs it before the filter)
    outside = sorted(c for c in calls if c not in allowed or c in denied)
    if len(calls) < 20:
        fail("sandbox: strace saw only %d system calls" % len(calls))
    elif outside:
        fail("sandbox: system calls outside the unit's SystemCallFilter=: %s" % " ".join(outside))
    else:
        ok("sandbox: %d distinct system calls, all allowed by SystemCallFilter= (%s)" % (
            len(calls), " ".join(sorted(calls))))
    if not fams or not fams <= families:
        fail("sandbox: socket families %s, the unit allows %s" % (sorted(fams), sorted(families)))
    else:
        ok("sandbox: socket families %s within RestrictAddressFamilies=%s" % (
            " ".join(sorted(fams)), " ".join(sorted(families))))


def case_auto(a):
    """A channel with F = auto (--config: service/node_auto.conf) on vcan0: STATUS=, --stats and
    --write-config report the live F, alpha and switches, consistently, and they are what a replay
    of the same frames computes (the live node ran the same filter on every frame). --write-config
    is written at SIGHUP (from the channels before the reload, which then start afresh) and at
    exit; the config it writes loads, with the learned F."""
    lines = make_log(a, 16000)
    batches = [lines[i:i + 4400] for i in range(0, len(lines), 4400)]  # 4000 encoder frames each
    hup = 2  # batches before the SIGHUP
    n = Notify("auto")
    stats = os.path.join(a.work, "auto.stats")
    learned = os.path.join(a.work, "learned.conf")
    p, errf = start_node(a, a.config, {"NOTIFY_SOCKET": n.name}, stats,
                         ["--write-config", learned])
    if n.wait_for("READY=1", 15) is None:
        fail("no READY=1 within 15 s (stderr: %s)" % open(errf).read()[-300:])
        p.kill()
        return
    for k, b in enumerate(batches):
        if k == hup:
            p.send_signal(signal.SIGHUP)  # --write-config now, from the running channels
            if n.wait_for("READY=1", 10, after=len(n.messages)) is None:
                fail("no READY=1 after the SIGHUP")
            at_hup = open(learned).read() if os.path.exists(learned) else ""
        send(write_batch(a, b, "a%d.log" % k))
        n.collect(1.0)
    n.collect(1.0)
    status = n.status()
    code = stop(p)
    if code != 0:
        fail("node exit status %d: %s" % (code, open(errf).read()[-300:]))
        return
    st = read_stats(stats)
    sent = sum(1 for l in lines if " 100#" in l)  # the kernel filter passes the channel's input
    if st.get("frames_in") != sent or st.get("rx_overflow") != 0:
        fail("frames_in %s, rx_overflow %s: %d frames were sent" % (
            st.get("frames_in"), st.get("rx_overflow"), sent))
    F, alpha, switches = (st.get("channel.wheel." + k) for k in ("F", "alpha", "switches"))
    if F is None or not 1e4 <= F <= 1e10 or alpha != 4 or switches is None:
        fail("--stats: channel.wheel.F %s, .alpha %s, .switches %s" % (F, alpha, switches))
        return
    ok("--stats: channel.wheel.F %r alpha %r switches %d" % (F, alpha, switches))
    m = re.search(r"; wheel F (\S+) alpha (\S+) switches (\d+)", status)
    if not m or float(m.group(1)) != float("%.6g" % F) or int(m.group(3)) != switches:
        fail("STATUS= does not carry the live tuning of --stats: %r" % status)
    else:
        ok("STATUS=...%s" % m.group(0))

    def replay(part, name):
        log = write_batch(a, part, name + ".log")
        out = os.path.join(a.work, name + ".stats")
        r = subprocess.run([a.node, "--config", a.config, "--replay", log, "--write", os.devnull,
                            "--stats", out, "--quiet"], capture_output=True, text=True)
        if r.returncode != 0:
            fail("replay %s: %s" % (name, r.stderr))
            return {}
        return read_stats(out)

    def learned_F(text):
        m = re.search(r"^F = (\S+)$", text, re.M)
        return float(m.group(1)) if m else None

    before = replay([l for b in batches[:hup] for l in b], "before_hup")
    after = replay([l for b in batches[hup:] for l in b], "after_hup")
    if (after.get("channel.wheel.F"), after.get("channel.wheel.switches")) != (F, switches):
        fail("replay of the frames after the reload: F %s switches %s; live: %r %d" % (
            after.get("channel.wheel.F"), after.get("channel.wheel.switches"), F, switches))
    else:
        ok("live = replay after the reload: F %r in %d switches" % (F, switches))
    text = open(learned).read()
    if learned_F(text) != F or "# F_min = 1e4" not in text:
        fail("--write-config at exit: %r" % text)
    elif learned_F(at_hup) != before.get("channel.wheel.F") or "# F_max = 1e10" not in at_hup:
        fail("--write-config at SIGHUP: F %s, a replay of the frames before it: %s (%r)" % (
            learned_F(at_hup), before.get("channel.wheel.F"), at_hup))
    else:
        ok("--write-config: F %r at SIGHUP (as its replay), %r at exit" % (learned_F(at_hup), F))
    r = subprocess.run([a.node, "--config", learned, "--replay", write_batch(a, lines, "all.log"),
                        "--write", os.devnull, "--quiet"], capture_output=True, text=True)
    if r.returncode != 0:
        fail("the written config does not load: %s" % r.stderr)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("case", choices=["notify", "reload", "unprivileged", "sandbox", "auto"])
    ap.add_argument("--unit", help="the systemd unit file (sandbox)")
    ap.add_argument("--node", required=True)
    ap.add_argument("--config", required=True)
    ap.add_argument("--config-b")
    ap.add_argument("--config-bad")
    ap.add_argument("--a-outputs", default="201,210")
    ap.add_argument("--b-outputs", default="301,310")
    ap.add_argument("--source", required=True)
    ap.add_argument("--work", required=True)
    a = ap.parse_args()
    for tool in ("canplayer", "candump", "strace", "systemd-analyze", "setpriv"):
        if shutil.which(tool) is None:
            sys.exit("FAIL: %s not found (tools/setup.sh installs it)" % tool)
    shutil.rmtree(a.work, ignore_errors=True)
    os.makedirs(a.work)
    {"notify": case_notify, "reload": case_reload, "unprivileged": case_unprivileged,
     "sandbox": case_sandbox, "auto": case_auto}[a.case](a)
    if FAILS:
        return 1
    print("PASS: " + a.case)
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""qsmf.decode: one qsmf-node channel of a candump log, against three things it does not compute
itself: the built qsmf-node --replay's output frames (decoded with hal/qsmf.dbc by canmatrix), the
stats it counts, and, for the samples, the wire reference of the integration tests
(tests/integration/qsmf_wire.py); then qsmf.filter on decode's (u, dt) gives decode's (x1, x2)
bit for bit, in every policy. The log is tests/integration/make_sensor_log.py's (encoder and
ultrasonic, lost and malformed frames).
"""
import os
import subprocess
import sys

import canmatrix
import canmatrix.formats
import numpy as np
import pytest

import qsmf
from conftest import env_path

SRC = env_path("QSMF_SOURCE_DIR")
sys.path.insert(0, os.path.join(SRC, "tests", "integration"))
import qsmf_wire as w  # noqa: E402

HEAD = """[node]
status_id = 0x700
status_period_ms = 0
"""
WHEEL = """
[channel wheel]
sensor = encoder
input_id = 0x100
output_id = 0x201
mode = velocity
counts_per_rev = 4096
max_abs_delta = 100000
F = 20000
alpha = 4
"""
RANGE = """
[channel range]
sensor = ultrasonic
input_id = 0x110
output_id = 0x210
temperature = 20
max_range_cm = 80
F = 200
alpha = 2
"""
# (name, wheel's policy and period lines, range's): every policy, nominal and timestamped
# periods, no-echo as a value and as a hold.
CONFIGS = [
    ("double-float", "T = 0.001\npolicy = double\n",
     "T = 0.01\npolicy = float\nno_echo = max-range\n"),
    ("fixed-double", "T = 0.001\npolicy = fixed\n",
     "T = from-timestamps\ntimestamps = sensor\nnominal_T = 0.01\npolicy = double\n"
     "no_echo = no-sample\n"),
    ("float-fixed", "T = from-timestamps\ntimestamps = receive\nnominal_T = 0.001\n"
     "policy = float\n", "T = 0.01\npolicy = fixed\nno_echo = zero\n"),
]
SIGNALS = {"wheel": (0x201, "Velocity", "Acceleration"), "range": (0x210, "Distance", "Velocity")}
EPS = {"float32": 2.0**-23, "float64": 2.0**-52, "q16_16": 0.0}


@pytest.fixture(scope="module")
def logs(tmp_path_factory):
    d = tmp_path_factory.mktemp("decode")
    make = os.path.join(SRC, "tests", "integration", "make_sensor_log.py")
    out = {}
    for name, opts in (("clean", ["--skip", "100,101,102,500,2001"]),
                       ("malformed", ["--malformed", "--skip", "700"])):
        path = d / f"{name}.log"
        subprocess.run([sys.executable, make, str(path), "--frames", "3000", *opts], check=True,
                       timeout=120)
        out[name] = path
    return d, out


def write_config(d, name, wheel, rng):
    path = d / f"{name}.conf"
    path.write_text(HEAD + WHEEL + wheel + RANGE + rng)
    return path


def replay(d, conf, log):
    out, st = d / (conf.stem + "-" + log.stem + ".out.log"), d / (conf.stem + ".stats")
    subprocess.run([env_path("QSMF_NODE"), "--config", str(conf), "--replay", str(log), "--write",
                    str(out), "--stats", str(st), "--quiet", "--no-status"], check=True,
                   timeout=120)
    stats = dict(line.split() for line in st.read_text().splitlines())
    frames = [w.parse_log_line(x) for x in out.read_text().splitlines() if x.startswith("(")]
    return frames, {k: int(v) for k, v in stats.items()}


@pytest.fixture(scope="module")
def dbc():
    return canmatrix.formats.loadp_flat(os.path.join(SRC, "hal", "qsmf.dbc"))


@pytest.mark.parametrize("log_name", ["clean", "malformed"])
@pytest.mark.parametrize("name,wheel,rng", CONFIGS, ids=[c[0] for c in CONFIGS])
def test_outputs_are_qsmf_node_replays(logs, dbc, name, wheel, rng, log_name):
    d, paths = logs
    conf = write_config(d, name, wheel, rng)
    frames = qsmf.read_candump(paths[log_name])
    node_out, stats = replay(d, conf, paths[log_name])
    rejected = {}
    for channel, (out_id, value_sig, rate_sig) in SIGNALS.items():
        r = qsmf.decode(frames, conf, channel)
        p = r["params"]
        got = [dbc.frame_by_id(canmatrix.ArbitrationId(out_id)).decode(data)
               for _, _, cid, data in node_out if cid == out_id]
        pub = np.flatnonzero(r["published"])
        assert len(pub) == len(got) > 0, (channel, len(pub), len(got))
        for col, sig in (("x1", value_sig), ("x2", rate_sig)):
            phys = np.array([float(g[sig].phys_value) for g in got])
            lsb = float(dbc.frame_by_id(canmatrix.ArbitrationId(out_id)).signal_by_name(sig).factor)
            x = r[col][pub]
            # The node rounds V's value times the output scale to the LSB (in V's arithmetic).
            tol = 0.5 * lsb * (1 + 1e-9) + 4 * EPS[p["dtype"]] * np.abs(x) + 1e-9
            worst = np.max(np.abs(phys - x) - tol)
            assert worst <= 0, f"{channel} {col}: off the node's output by {worst} beyond tol"
        for reason in set(r["reject"]) - {""}:
            rejected[reason] = rejected.get(reason, 0) + int(np.sum(r["reject"] == reason))
        assert int(r["lost"].sum()) >= 0
    # Every rejection the node counted by reason is a row of one of the two channels, but
    # 'id' (unknown identifiers route to no channel).
    for key, n in stats.items():
        if key.startswith("rejected_") and key != "rejected_id":
            assert rejected.get(key[len("rejected_"):], 0) == n, (key, n, rejected)
    if log_name == "malformed":
        assert sum(rejected.values()) > 0


@pytest.mark.parametrize("name,wheel,rng", CONFIGS, ids=[c[0] for c in CONFIGS])
def test_qsmf_filter_on_u_dt_gives_x1_x2(logs, name, wheel, rng):
    d, paths = logs
    conf = write_config(d, name, wheel, rng)
    frames = qsmf.read_candump(paths["malformed"])
    kinds = set()
    for channel in SIGNALS:
        r = qsmf.decode(frames, conf, channel)
        p = r["params"]
        m = np.isin(r["kind"], ("sample", "hold"))
        kinds |= set(r["kind"][m])
        assert np.all(np.isnan(r["u"][r["kind"] != "sample"]))
        kw = {} if p["dtype"] == "q16_16" else {"dt": r["dt"][m]}
        f = qsmf.Filter(p["F"], p["alpha"], p["T"], dtype=p["dtype"])
        x1, x2 = f(np.ascontiguousarray(r["u"][m]), **kw)
        x1, x2 = np.asarray(x1, np.float64), np.asarray(x2, np.float64)
        assert np.array_equal(x1, r["x1"][m]) and np.array_equal(x2, r["x2"][m]), (name, channel)
        assert f.rejected == int(np.sum(r["kind"][m] == "hold"))
    if name == "fixed-double":
        assert kinds == {"sample", "hold"}  # no_echo = no-sample: holds were exercised


def test_samples_are_the_wire_reference(logs):
    """wheel (encoder, velocity mode, nominal T) in double: u = delta counts * 360/4096 / (T k)
    and dt = k T after k - 1 lost frames (as qsmf_wire.EncoderVelocityChannel computes them)."""
    d, paths = logs
    conf = write_config(d, *CONFIGS[0])
    r = qsmf.decode(qsmf.read_candump(paths["clean"]), conf, "wheel")
    want_u, want_dt = [], []
    last = alive = None
    for _, _, cid, data in (w.parse_log_line(x) for x in open(paths["clean"])):
        if cid != 0x100:
            continue
        count = int.from_bytes(data[0:4], "little")
        if last is None:
            want_u.append(np.nan)
            want_dt.append(np.nan)
        else:
            periods = (data[6] - alive) % 256  # lost + 1
            dlt = (count - last) & 0xFFFFFFFF
            dlt = dlt - (1 << 32) if dlt & 0x80000000 else dlt
            want_u.append(dlt * (360.0 / 4096) / (0.001 * periods))
            want_dt.append(0.001 * periods)
        last, alive = count, data[6]
    want_u, want_dt = np.array(want_u), np.array(want_dt)
    assert len(want_u) == len(r["u"]) and int(r["lost"].sum()) == 5
    assert np.allclose(r["u"], want_u, rtol=4e-16, atol=0, equal_nan=True)
    assert np.allclose(r["dt"], want_dt, rtol=4e-16, atol=0, equal_nan=True)
    assert list(r["kind"][:2]) == ["none", "sample"]
    assert np.all(r["reject"] == "")


def test_errors(logs, tmp_path):
    d, paths = logs
    conf = write_config(d, *CONFIGS[0])
    frames = qsmf.read_candump(paths["clean"])
    with pytest.raises(ValueError, match=r"no \[channel nope\] \(the channels are 'wheel', "
                                         r"'range'\)"):
        qsmf.decode(frames, conf, "nope")
    bad = tmp_path / "bad.conf"
    bad.write_text(HEAD + WHEEL.replace("F = 20000", "F = fast") + "T = 0.001\n")
    with pytest.raises(ValueError, match=r"bad\.conf:12: key 'F'"):
        qsmf.decode(frames, bad, "wheel")
    with pytest.raises(ValueError, match="cannot"):
        qsmf.decode(frames, tmp_path / "missing.conf", "wheel")
    with pytest.raises(ValueError, match=r"\[channel left\] is a sensor = dbc channel"):
        qsmf.decode(frames, os.path.join(SRC, "boards/linux/examples/diffdrive/diffdrive.conf"),
                    "left")
    with pytest.raises(TypeError, match="qsmf.frame_dtype"):
        qsmf.decode(np.zeros(3), conf, "wheel")
    with pytest.raises(TypeError, match="1-D"):
        qsmf.decode(frames.reshape(1, -1), conf, "wheel")
    # A strided view is read as its rows; no rows, no output.
    r = qsmf.decode(frames[::2], conf, "wheel")
    assert np.array_equal(r["frame"], np.flatnonzero(frames[::2]["id"] == 0x100))
    assert len(qsmf.decode(frames[:0], conf, "wheel")["u"]) == 0

"""qsmf.auto / qsmf.filter(u, "auto", ...) / qsmf.AutoFilter (issue 21): qsmf::AutoFilter through
the registry's kind auto. Between switches its output is (21) at the live F it reports, so the
two are checked together against (21) as written (an independent loop here); the functions give
qsmf-filter --F auto's bits, and their default range is the one qsmf-tune searches.
"""
import copy
import math
import pickle
import re

import numpy as np
import pytest

import qsmf

T = 0.001


def noisy_sine(n, sigma, seed):
    rng = np.random.default_rng(seed)
    k = np.arange(n)
    return 10 * np.sin(2 * np.pi * 0.5 * k * T) + sigma * rng.standard_normal(n)


def gsat(a, z, b):
    return b if z > b else (a if z < a else z)


def qsmf_switching(u, Fs, alpha):
    """(21) as written, from the first sample at rest; sample k steps with Fs[k - 1] (the live F
    after sample k - 1: a switch takes effect on the next sample, the state carried over)."""
    x1, x2 = float(u[0]), 0.0
    out = [(x1, x2)]
    for k in range(1, len(u)):
        F = Fs[k - 1]
        d = x1 - u[k]
        x2s = math.copysign(1.0, d) * (F * T - math.sqrt(F * F * T * T + 2 * F * abs(d))) if d else 0.0
        x2 = x2 - gsat(gsat(-alpha * T * F, x2, -T * F), x2 - x2s, gsat(T * F, x2, alpha * T * F))
        x1 = T * x2 + x1
        out.append((x1, x2))
    return np.array(out)


def test_output_is_21_at_the_live_F():
    # Started about 100 times too high: it switches down, and each sample is (21) at the F it
    # reported after the sample before.
    u = noisy_sine(8000, 0.05, seed=21)
    f = qsmf.AutoFilter(T, 1.0, 1e7, F_start=4e6, memory_s=0.5)
    x1, Fs = [], []
    for s in u:
        x1.append(f.step(s))
        Fs.append(f.F)
    assert f.switches >= 1 and Fs[-1] < 4e5
    assert f.alpha == 4.0
    assert len(set(Fs)) >= 2
    want = qsmf_switching(u, Fs, 4.0)
    assert np.max(np.abs(np.array(x1) - want[:, 0])) < 1e-9


def test_functions_and_cli_agree_bit_for_bit(cli):
    u = noisy_sine(3000, 0.05, seed=22)
    a1, a2 = qsmf.auto(u, T)
    b1, b2 = qsmf.filter(u, "auto", T=T)
    assert np.array_equal(a1, b1) and np.array_equal(a2, b2)
    rc, out, err = cli(["--F", "auto", "--T", repr(T)], "".join(f"{x!r}\n" for x in u))
    assert rc == 0, err
    got = np.array([[float(v) for v in line.split()] for line in out.splitlines()])
    assert np.array_equal(got[:, 0], a1) and np.array_equal(got[:, 1], a2)
    # The range both took: the one qsmf-tune searches, the start 7/8 of the way up it on a log scale.
    lo, hi = (float(x) for x in re.search(r"F in \[(\S+), (\S+)\]", err).groups())
    f = qsmf.AutoFilter(T, lo, hi)
    assert f.F == pytest.approx(lo ** 0.125 * hi ** 0.875, rel=1e-12)
    c1, _ = f(u)
    assert np.array_equal(c1, a1)


def test_float32_and_dt():
    u = noisy_sine(1000, 0.05, seed=23)
    x1, _ = qsmf.auto(u, T, 10.0, 1e5, dtype="float32")
    assert x1.dtype == np.float32
    y1, _ = qsmf.auto(u, T, 10.0, 1e5, dt=np.full(u.size, T))  # dt == T is step(u)
    z1, _ = qsmf.auto(u, T, 10.0, 1e5)
    assert np.array_equal(y1, z1)


def test_copy_and_pickle_continue_the_same():
    u = noisy_sine(4000, 0.05, seed=24)
    f = qsmf.AutoFilter(T, 1.0, 1e7, F_start=4e6, memory_s=0.5)
    f(u[:2000])
    g, h = copy.copy(f), pickle.loads(pickle.dumps(f))
    want = f(u[2000:])[0]
    assert np.array_equal(g(u[2000:])[0], want) and np.array_equal(h(u[2000:])[0], want)
    assert f.params["objective"] == "value" and f.params["adapt_alpha"] is False


def test_objective_derivative():
    # Started 100 times above x2's best fixed F (about 560 on this sine; x1's about 4e4): x2's
    # error chosen, it ends far below the objective value's F and its x2 is closer to the slope;
    # the function, the class and qsmf.filter agree.
    n = 60000
    u = noisy_sine(n, 0.2, seed=26)
    slope = 10 * np.pi * np.cos(np.pi * np.arange(n) * T)
    d = qsmf.AutoFilter(T, 1.0, 1e7, F_start=5.6e4, objective="derivative")
    v = qsmf.AutoFilter(T, 1.0, 1e7, F_start=5.6e4)
    _, d2 = d(u)
    _, v2 = v(u)
    assert d.params["objective"] == "derivative"
    assert d.switches >= 1 and d.F < 2000 and v.F / d.F > 10
    rmse = lambda x2: np.sqrt(np.mean((x2[40000:] - slope[40000:]) ** 2))
    assert rmse(d2) < 0.5 * rmse(v2)
    a1, a2 = qsmf.auto(u, T, 1.0, 1e7, F_start=5.6e4, objective="derivative")
    b1, b2 = qsmf.filter(u, "auto", T=T, F_min=1.0, F_max=1e7, F_start=5.6e4, objective="derivative")
    assert np.array_equal(a2, d2) and np.array_equal(a1, b1) and np.array_equal(a2, b2)


def test_alpha_auto():
    # qsmf.filter(u, "auto", "auto", T) is auto(adapt_alpha=True), qsmf-filter --alpha auto's bits
    u = noisy_sine(4000, 0.05, seed=26)
    a1, a2 = qsmf.filter(u, "auto", "auto", T, F_min=1.0, F_max=1e6)
    b1, b2 = qsmf.auto(u, T, 1.0, 1e6, adapt_alpha=True)
    assert np.array_equal(a1, b1) and np.array_equal(a2, b2)
    f = qsmf.AutoFilter(T, 1.0, 1e6, adapt_alpha=True)
    for x in u:
        f.step(x)
    assert f.alpha in (1.0, 2.0, 4.0, 8.0)


def test_refusals_say_why():
    u = noisy_sine(1000, 0.05, seed=25)
    with pytest.raises(ValueError, match="alpha"):  # adapt_alpha takes alphas in [1, 8] only
        qsmf.auto(u, T, 1.0, 1e4, alpha=10.0, adapt_alpha=True)
    with pytest.raises(ValueError, match="objective: expected 'value' or 'derivative'"):
        qsmf.auto(u, T, 1.0, 1e4, objective="speed")
    with pytest.raises(ValueError, match="F_min and F_max: give both"):
        qsmf.auto(u, T, 1.0)
    with pytest.raises(ValueError, match=r"F_min=100 with F_max=10 \(0 < F_min <= F_start <= F_max\): F must be"):
        qsmf.auto(u, T, 100.0, 10.0)
    with pytest.raises(ValueError, match="give F_min and F_max"):
        qsmf.auto(u[:10], T)
    with pytest.raises(TypeError, match="it is for F='auto'"):
        qsmf.filter(u, 200.0, 4.0, T, F_min=1.0)


def test_decode_of_an_F_auto_channel_is_qsmf_auto(tmp_path, source_dir):
    # qsmf.decode runs the node's own channel (an AutoFilter for F = auto); qsmf.auto on the
    # samples it decodes, with the channel's params, gives its outputs bit for bit (both start
    # at the first sample by reset alone, as the node does).
    import subprocess
    import sys
    log = tmp_path / "s.log"
    subprocess.run([sys.executable, f"{source_dir}/tests/integration/make_sensor_log.py", str(log),
                    "--frames", "12000"], check=True, capture_output=True)
    conf = tmp_path / "auto.conf"
    conf.write_text("[channel wheel]\nsensor = encoder\ninput_id = 0x100\nmode = velocity\n"
                    "max_abs_delta = 100000\nF = auto\nF_min = 100\nF_max = 1e9\nalpha = 4\n"
                    "T = 0.001\npolicy = float\n")
    d = qsmf.decode(qsmf.read_candump(str(log)), str(conf), "wheel")
    p = d["params"]
    assert p["F_auto"] and (p["F_min"], p["F_max"]) == (100.0, 1e9)
    m = np.isin(d["kind"], ("sample", "hold"))
    f = qsmf.AutoFilter(p["T"], p["F_min"], p["F_max"], F_start=p["F"], alpha=p["alpha"],
                        dtype=p["dtype"])
    x1, x2 = f(d["u"][m].astype(np.float32), d["dt"][m].astype(np.float32))
    assert np.array_equal(x1, d["x1"][m].astype(np.float32))
    assert np.array_equal(x2, d["x2"][m].astype(np.float32))


def test_search_hill(cli):
    # search='hill' (qsmf-filter --search hill): started about 100 times too high it switches
    # down, each sample (21) at the F it reported after the sample before, as the ladder's; the
    # function, qsmf.filter and qsmf-filter give the same bits, so does the default search
    # ('auto': hill for the objective value), and the ladder's are others.
    u = noisy_sine(8000, 0.05, seed=27)
    f = qsmf.AutoFilter(T, 1.0, 1e7, F_start=4e6, memory_s=0.5, search="hill")
    x1, Fs = [], []
    for s in u:
        x1.append(f.step(s))
        Fs.append(f.F)
    assert f.params["search"] == "hill"
    assert f.switches >= 2 and Fs[-1] < 4e5 and len(set(Fs)) >= 3
    assert np.max(np.abs(np.array(x1) - qsmf_switching(u, Fs, 4.0)[:, 0])) < 1e-9
    a1, a2 = qsmf.auto(u, T, 1.0, 1e7, F_start=4e6, memory_s=0.5, search="hill")
    b1, b2 = qsmf.filter(u, "auto", T=T, F_min=1.0, F_max=1e7, F_start=4e6, memory_s=0.5,
                         search="hill")
    assert np.array_equal(a1, np.array(x1)) and np.array_equal(a1, b1) and np.array_equal(a2, b2)
    rc, out, err = cli(["--F", "auto", "--T", repr(T), "--F-min", "1", "--F-max", "1e7",
                        "--F-start", "4e6", "--memory-s", "0.5", "--search", "hill"],
                       "".join(f"{x!r}\n" for x in u))
    assert rc == 0, err
    got = np.array([[float(v) for v in line.split()] for line in out.splitlines()])
    assert np.array_equal(got[:, 0], a1) and np.array_equal(got[:, 1], a2)
    default, _ = qsmf.auto(u, T, 1.0, 1e7, F_start=4e6, memory_s=0.5)
    assert np.array_equal(default, a1)
    assert qsmf.AutoFilter(T, 1.0, 1e7).params["search"] == "auto"
    ladder, _ = qsmf.auto(u, T, 1.0, 1e7, F_start=4e6, memory_s=0.5, search="ladder")
    assert not np.array_equal(ladder, a1)
    # What the hill search cannot do is refused, saying why; a search it does not know too.
    with pytest.raises(ValueError, match=r"search=hill with objective=derivative \(the hill search"):
        qsmf.auto(u, T, 1.0, 1e7, search="hill", objective="derivative")
    with pytest.raises(ValueError, match=r"search=hill with adapt_alpha=yes|search=hill with adapt_alpha"):
        qsmf.auto(u, T, 1.0, 1e7, search="hill", adapt_alpha=True)
    with pytest.raises(ValueError, match="search: expected 'ladder', 'hill' or 'auto', got 'climb'"):
        qsmf.auto(u, T, 1.0, 1e7, search="climb")
    rc, _, err = cli(["--F", "auto", "--alpha", "auto", "--T", repr(T), "--F-min", "1",
                      "--F-max", "1e7", "--search", "hill"], "1\n")
    assert rc == 2 and "--search hill with --alpha auto (the hill search" in err, err

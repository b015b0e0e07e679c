"""No leaks: 10^4 calls of every entry point (successful and failing) leave the reference counts
of their arguments as they were, the Python heap as it was (tracemalloc: every Python object,
numpy's array data included), and the process's resident memory within a bound far below what
a leak of one filter or one output array per call would add.
"""
import copy
import gc
import os
import pickle
import sys
import tracemalloc
import warnings

import numpy as np
import pytest

import qsmf

CALLS = 10_000
U = np.random.default_rng(4).normal(size=1000)
U_NAN = np.r_[U[:10], np.nan, U[10:]]
F = qsmf.Filter(200, 4, 0.001)
M = qsmf.Median(101, 0.001, dtype="q16_16")


def expect(exc, fn):
    try:
        fn()
    except exc:
        return
    raise AssertionError(f"{fn} did not raise {exc}")


def rss_bytes():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


OPS = {
    "filter": lambda: qsmf.filter(U, 200, 4, 0.001),
    "filter_q16_16_dt_none": lambda: qsmf.filter(U, 200, 4, 0.001, dtype="q16_16"),
    "median_q16_16_object": lambda: qsmf.Median(101, 0.001, dtype="q16_16")(U),
    "call_shared": lambda: M(U),
    "call_with_dt": lambda: F(U, np.full(len(U), 0.001)),
    "call_list": lambda: F([0.5, 1.5, 2.5]),
    "step": lambda: F.step(0.5),
    "step_dt": lambda: F.step(0.5, 0.001),
    "properties": lambda: (F.value, F.derivative, F.rejected, F.state, F.coeffs, F.params,
                           repr(F)),
    "reset": lambda: F.reset(0.5, 1.0),
    "copy": lambda: copy.deepcopy(M),
    "pickle": lambda: pickle.loads(pickle.dumps(M)),
    "validate": lambda: qsmf.validate(200, 0.5, 0.001).reason,
    "rejected_warning": lambda: qsmf.filter(U_NAN, 200, 4, 0.001),
    "bad_parameter": lambda: expect(ValueError, lambda: qsmf.Filter(200, 0.5, 0.001)),
    "bad_input": lambda: expect(TypeError, lambda: F(np.zeros((2, 2)))),
    "bad_dt": lambda: expect(ValueError, lambda: F(U, U[:3])),
    "bad_dtype": lambda: expect(ValueError, lambda: qsmf.Filter(200, 4, 1e-3, dtype="x")),
}


@pytest.fixture(scope="module")
def logs(tmp_path_factory):
    d = tmp_path_factory.mktemp("logs")
    good, bad = d / "good.log", d / "bad.log"
    good.write_text("".join("(1436509053.%06d) vcan0 123#%02X\n" % (i, i % 256)
                            for i in range(200)))
    bad.write_text("(1436509053.000000) vcan0 123#00\n(1436509053.000001) vcan0 123#0\n")
    conf = d / "node.conf"
    conf.write_text("[channel wheel]\nsensor = encoder\ninput_id = 0x123\noutput_id = 0x201\n"
                    "F = 200\nalpha = 4\nT = 0.001\n")
    return good, bad, conf, qsmf.read_candump(good)


@pytest.mark.parametrize("name", list(OPS) + ["read_candump", "read_candump_error", "decode",
                                               "decode_error"])
def test_no_leak_over_10000_calls(name, logs):
    if name == "read_candump":
        op = lambda: qsmf.read_candump(logs[0])  # noqa: E731
    elif name == "read_candump_error":
        op = lambda: expect(ValueError, lambda: qsmf.read_candump(logs[1]))  # noqa: E731
    elif name == "decode":  # 200 frames routed to wheel, each refused (length)
        op = lambda: qsmf.decode(logs[3], logs[2], "wheel")  # noqa: E731
    elif name == "decode_error":
        op = lambda: expect(ValueError, lambda: qsmf.decode(logs[3], logs[2], "x"))  # noqa: E731
    else:
        op = OPS[name]
    watched = [U, U_NAN, F, M, logs[0], logs[2], logs[3]]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", qsmf.RejectedSampleWarning)
        for _ in range(200):  # warm-up: caches, interned strings, malloc arenas
            op()
        gc.collect()
        refs = [sys.getrefcount(w) for w in watched]
        rss = rss_bytes()
        tracemalloc.start()
        heap = tracemalloc.get_traced_memory()[0]
        for _ in range(CALLS):
            op()
        gc.collect()
        heap_growth = tracemalloc.get_traced_memory()[0] - heap
        tracemalloc.stop()
        rss_growth = rss_bytes() - rss
    assert [sys.getrefcount(w) for w in watched] == refs
    # Measured: 32 bytes (tracemalloc's own), 1.5 kB for pickle. One leaked float per call
    # would be 240 kB, one output array 80 MB.
    assert heap_growth < 16 * 1024, f"{name}: the Python heap grew by {heap_growth} bytes"
    # Measured: 0 for every entry point but read_candump (136 kB once: a malloc arena). 64
    # leaked bytes per call would be 800 kB (with malloc's own header).
    assert rss_growth < 512 * 1024, f"{name}: resident memory grew by {rss_growth} bytes"


def test_results_hold_no_hidden_references():
    x1, x2 = qsmf.filter(U, 200, 4, 0.001)
    assert sys.getrefcount(x1) == 2 and sys.getrefcount(x2) == 2  # the name and the argument
    assert x1.base is None or sys.getrefcount(x1.base) == 2
    f = qsmf.Filter(200, 4, 0.001)
    assert sys.getrefcount(f) == 2
    g = copy.copy(f)
    assert sys.getrefcount(f) == 2 and sys.getrefcount(g) == 2

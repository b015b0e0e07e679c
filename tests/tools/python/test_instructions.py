"""The speed of qsmf.filter's loop in deterministic counts: under callgrind, the module's loop
over an array (Box<double, Filter<double>>::run) executes within 5 % (GCC; 15 % clang) of the
instructions per sample of the plain C++ loop a user writes (_qsmf._bench_core_loop's pass(): x1[i] = f.step(u[i]);
x2[i] = f.derivative()). Wall-clock figures are in tools/python/bench.py (docs/python.md).
"""
import os
import re
import subprocess
import sys

from conftest import env_path

N = 20_000
SCRIPT = f"""
import numpy as np, qsmf
from qsmf import _qsmf
u = np.random.default_rng(1).normal(size={N})
u[::97] += 5.0
qsmf.filter(u, 200, 4, 0.001)
qsmf.filter(u.astype(np.float32), 200, 4, 0.001, dtype="float32")
_qsmf._bench_core_loop(u, 200, 4, 0.001, 1)   # pass() twice: new buffers and reused buffers
"""


def inclusive(annotated, pattern):
    for line in annotated.splitlines():
        m = re.match(r"\s*([\d,]+) \([^)]*\)\s+\S*:" + pattern, line)
        if m:
            return int(m.group(1).replace(",", ""))
    raise AssertionError(f"no callgrind entry for {pattern}")


def test_module_loop_costs_what_the_cpp_loop_costs(tmp_path):
    out = tmp_path / "callgrind.out"
    env = dict(os.environ)
    p = subprocess.run(["valgrind", "--tool=callgrind", f"--callgrind-out-file={out}",
                        sys.executable, "-c", SCRIPT], env=env, capture_output=True, text=True,
                       timeout=600)
    assert p.returncode == 0, p.stderr[-2000:]
    a = subprocess.run(["callgrind_annotate", "--inclusive=yes", "--threshold=100", str(out)],
                       capture_output=True, text=True, timeout=120)
    assert a.returncode == 0, a.stderr
    module = inclusive(a.stdout, r"qsmf::registry::Box<double, qsmf::Filter<double> >::run")
    module32 = inclusive(a.stdout, r"qsmf::registry::Box<float, qsmf::Filter<float> >::run")
    plain = inclusive(a.stdout, r"qsmf::python::\(anonymous namespace\)::pass") / 2
    print(f"instructions per sample: C++ loop {plain / N:.2f}, module float64 {module / N:.2f}, "
          f"module float32 {module32 / N:.2f}")
    assert plain / N > 10  # the loop was counted
    # Measured, GCC 12: 38.5 (C++ loop) and 39.5 (module, both types): one more instruction per
    # sample (the refused-sample count, compared after each step), plus the call itself.
    # clang 14: 58.65 and 65.4: clang keeps the core's saturating counter and the comparison
    # with it (mov, inc, cmove, xor, cmp, setne, add: 6.7 more), which GCC folds into one.
    ratio = 1.15 if os.environ.get("QSMF_CXX_COMPILER_ID") == "Clang" else 1.05
    assert module <= plain * ratio + 2000
    assert module32 <= plain * ratio + 2000

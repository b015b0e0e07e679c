"""The package as users get it: from the build tree with the one documented PYTHONPATH line, and
installed by cmake --install (component python) into Debian's dist-packages layout, each run by
Debian's /usr/bin/python3 in a fresh process (the issue's "done when" command).
"""
import os
import subprocess
import sys

import pytest

from conftest import env_path

DONE_WHEN = "import qsmf; print(qsmf.filter([0, 1, 1, 1], 200, 4, 0.001))"
EXPECTED = "(array([0.    , 0.0002, 0.0006, 0.0012]), array([0. , 0.2, 0.4, 0.6]))"
PYTHON = "/usr/bin/python3"


def run_python(pythonpath, cwd, code):
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PYTHONPATH"] = pythonpath
    p = subprocess.run([PYTHON, "-c", code], env=env, cwd=cwd, capture_output=True, text=True,
                       timeout=120)
    assert p.returncode == 0, p.stderr
    return p.stdout.strip().splitlines()


def test_from_the_build_tree(tmp_path):
    build = env_path("QSMF_BUILD_DIR")
    tree = os.path.join(build, "tools", "python")  # docs/python.md: PYTHONPATH=build/<preset>/tools/python
    out = run_python(tree, tmp_path, DONE_WHEN + "; print(qsmf.__file__)")
    assert out[0] == EXPECTED
    assert out[1] == os.path.join(tree, "qsmf", "__init__.py")


def test_cmake_install_into_dist_packages(tmp_path):
    build, cmake = env_path("QSMF_BUILD_DIR"), env_path("QSMF_CMAKE")
    prefix = tmp_path / "prefix"
    p = subprocess.run([cmake, "--install", build, "--component", "python", "--prefix",
                        str(prefix)], capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stdout + p.stderr
    rel = f"lib/python{sys.version_info.major}.{sys.version_info.minor}/dist-packages"
    site = prefix / rel
    installed = sorted(f.name for f in (site / "qsmf").iterdir())
    assert installed[0] == "__init__.py" and installed[1].startswith("_qsmf.cpython-")
    # Debian's python3 looks there for the prefixes /usr/local and /usr (cmake's default is
    # /usr/local), so an installed qsmf imports without PYTHONPATH.
    assert os.path.join("/usr/local", rel) in sys.path and os.path.join("/usr", rel) in sys.path
    out = run_python(str(site), tmp_path, DONE_WHEN + "; print(qsmf.__file__)")
    assert out[0] == EXPECTED
    assert out[1] == str(site / "qsmf" / "__init__.py")


@pytest.mark.parametrize("code", [
    "import qsmf, pickle; f = qsmf.Median(5, 0.001); f([1.0, 2.0]); "
    "print(pickle.loads(pickle.dumps(f)).value)",
])
def test_pickles_name_the_public_package(tmp_path, code):
    tree = os.path.join(env_path("QSMF_BUILD_DIR"), "tools", "python")
    assert run_python(tree, tmp_path, code) == ["1.0"]

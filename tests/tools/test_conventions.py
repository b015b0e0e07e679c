#!/usr/bin/python3
"""What a user expects of every qsmf program alike (issue 25): GNU's --version, and the same words
and exit status for the same mistake.

  test_conventions.py --version V --source DIR [--python-path DIR]
                      --tool NAME=PATH[@OPTION]... [--foreign-help NAME]...

For every tool:
  --version        exit 0, nothing on standard error; "NAME (qsmf) V" (V: the CMake project's
                   PROJECT_VERSION), then "git REV" where REV is `git -C DIR describe --always
                   --dirty` when DIR is the top of a git checkout, and no other line;
  --help           exit 0 and lists --version (not for a --foreign-help tool: Google Benchmark
                   answers qsmf-bench's --help);
  --bogus-option   exit 2, nothing on standard output, and on standard error exactly
                   "NAME: unknown option '--bogus-option' (see --help)";
  OPTION (given)   an option that takes a value, given last without one: exit 2 and exactly
                   "NAME: OPTION needs a value (see --help)".
With --python-path, Debian's /usr/bin/python3 imports qsmf from there: qsmf.__version__ is V and
qsmf.__git_revision__ is REV (None outside a checkout).
Prints FAIL: lines and exits 1 on any failure.
"""
import argparse
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from checks import FAILS, fail, ok  # noqa: E402


def run(cmd, env=None):
    return subprocess.run(cmd, stdin=subprocess.DEVNULL, capture_output=True, text=True,
                          timeout=60, env=env)


def git_revision(source):
    """The revision the build should have printed, by the rule cmake/git_revision.cmake follows:
    only when the source tree is the top of a checkout (not a tree inside another repository)."""
    try:
        top = run(["git", "-C", source, "rev-parse", "--show-toplevel"])
    except FileNotFoundError:
        return None
    if top.returncode != 0 or os.path.realpath(top.stdout.strip()) != os.path.realpath(source):
        return None
    d = run(["git", "-C", source, "describe", "--always", "--dirty"])
    return d.stdout.strip() if d.returncode == 0 else None


def check_tool(name, path, value_option, version, revision, foreign_help):
    r = run([path, "--version"])
    want = ["%s (qsmf) %s" % (name, version)] + (["git " + revision] if revision else [])
    got = r.stdout.splitlines()
    if r.returncode != 0 or r.stderr or got != want:
        fail("%s --version: exit %d, stdout %r, stderr %r; expected exit 0 and %r%s" % (
            name, r.returncode, r.stdout, r.stderr, want,
            " (rebuild if the tree changed since the build)" if revision else ""))
    else:
        ok("%s --version: %s" % (name, " / ".join(got)))

    if not foreign_help:
        r = run([path, "--help"])
        if r.returncode != 0 or "--version" not in r.stdout:
            fail("%s --help: exit %d, --version %s" % (
                name, r.returncode, "listed" if "--version" in r.stdout else "not listed"))

    r = run([path, "--bogus-option"])
    want = "%s: unknown option '--bogus-option' (see --help)\n" % name
    if r.returncode != 2 or r.stdout or r.stderr != want:
        fail("%s --bogus-option: exit %d, stdout %r, stderr %r; expected exit 2 and %r" % (
            name, r.returncode, r.stdout, r.stderr, want))
    else:
        ok("%s --bogus-option: exit 2, %s" % (name, r.stderr.strip()))

    if value_option:
        r = run([path, value_option])
        want = "%s: %s needs a value (see --help)\n" % (name, value_option)
        if r.returncode != 2 or r.stdout or r.stderr != want:
            fail("%s %s: exit %d, stdout %r, stderr %r; expected exit 2 and %r" % (
                name, value_option, r.returncode, r.stdout, r.stderr, want))
        else:
            ok("%s %s: exit 2, %s" % (name, value_option, r.stderr.strip()))


def check_python(path, version, revision):
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PYTHONPATH"] = path
    r = run(["/usr/bin/python3", "-c",
             "import qsmf; print(qsmf.__version__); print(qsmf.__git_revision__)"], env=env)
    got = r.stdout.splitlines()
    want = [version, revision if revision else "None"]
    if r.returncode != 0 or got != want:
        fail("qsmf.__version__, qsmf.__git_revision__: exit %d, %r (stderr %r); expected %r" % (
            r.returncode, got, r.stderr[-400:], want))
    else:
        ok("python3: qsmf.__version__ %s, qsmf.__git_revision__ %s" % tuple(got))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--version", required=True)
    ap.add_argument("--source", required=True)
    ap.add_argument("--python-path")
    ap.add_argument("--tool", action="append", default=[])
    ap.add_argument("--foreign-help", action="append", default=[])
    a = ap.parse_args()
    revision = git_revision(a.source)
    print("source %s: %s" % (a.source, "git " + revision if revision else "not a git checkout"))
    if len(a.tool) < 6:
        fail("only %d tools given: %s" % (len(a.tool), a.tool))
    for spec in a.tool:
        name, _, rest = spec.partition("=")
        path, _, value_option = rest.partition("@")
        check_tool(name, path, value_option, a.version, revision, name in a.foreign_help)
    if a.python_path:
        check_python(a.python_path, a.version, revision)
    if not FAILS:
        print("PASS: every program's --version, unknown option and missing value")
    return 1 if FAILS else 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/python3
"""The Debian packages (issues 12, 25): builds them with cpack from the build tree and checks them.

  check_debs.py --build BUILD --source SOURCE --work WORK --version VERSION

1. `cpack -G DEB` makes libqsmf-dev and qsmf-tools in WORK/packages, and python3-qsmf where the
   Python module is built (the manifest names it).
2. Contents (dpkg-deb -c): every header of the installed include/ directories (the source
   tree's and the generated qsmf/version.hpp), the host libraries, the CMake and pkg-config
   files, the DBC, PROTOCOL.md and the toolchain file in the dev package; every program with its
   man page, the sim's data, /etc/qsmf and the systemd unit in the tools package; the module in
   /usr/lib/python3/dist-packages/qsmf in python3-qsmf (build/qsmf-package/manifest.txt lists
   the programs, libraries and module the build registered); nothing outside the paths qsmf
   owns; /etc files conffiles. Every package's Version is VERSION (the CMake project's), and so
   are qsmfConfigVersion.cmake's, qsmf.pc's and qsmf/version.hpp's.
3. lintian: no error and no warning (info tags are printed, not failed).
4. systemd-analyze verify on the unit inside the extracted package (with systemd's own units
   beside it) prints nothing; a copy with a misspelt key must make it print (the check works);
   systemd-analyze security's exposure must stay at or below 2.0.
5. The programs extracted from the package run: --help; --version names VERSION; qsmf-sim
   --list finds the packaged scenarios; qsmf-node --replay with the packaged example config and
   qsmf-filter give output byte-identical to the build tree's programs on the same input.
   Debian's /usr/bin/python3
   imports qsmf from the extracted python3-qsmf (PYTHONPATH=ROOT/usr/lib/python3/dist-packages):
   qsmf.__version__ is VERSION and a filter call gives the build tree's numbers.
Prints FAIL: lines and exits 1 on any failure; needs dpkg-deb, lintian and systemd-analyze.
"""
import argparse
import glob
import os
import re
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from checks import FAILS, fail, ok  # noqa: E402


def run(cmd, **kw):
    return subprocess.run(cmd, capture_output=True, text=True, **kw)


def need(*tools):
    missing = [t for t in tools if shutil.which(t) is None]
    if missing:
        print("FAIL: not found: %s (tools/setup.sh installs them)" % " ".join(missing))
        sys.exit(1)


def deb_files(deb):
    r = run(["dpkg-deb", "-c", deb])
    if r.returncode != 0:
        fail("dpkg-deb -c %s: %s" % (deb, r.stderr))
        return set()
    files = set()
    for line in r.stdout.splitlines():
        name = line.split(None, 5)[5]
        name = name.split(" -> ")[0]
        if not name.endswith("/"):
            files.add(name[2:] if name.startswith("./") else name)
    return files


def check_python(a, root):
    """Debian's python3 imports qsmf from the extracted python3-qsmf, with the version and the
    numbers of the module in the build tree."""
    site = os.path.join(root, "usr", "lib", "python3", "dist-packages")
    code = ("import qsmf, numpy, hashlib; u = numpy.loadtxt(%r); "
            "x1, x2 = qsmf.filter(u, 200, 4, 0.001); "
            "print(qsmf.__version__); print(qsmf.__file__); print(len(x1)); "
            "print(hashlib.sha256(x1.tobytes() + x2.tobytes()).hexdigest())" % os.path.join(
                a.source, "tools", "qsmf-filter", "example.txt"))
    outs = []
    for path in (site, os.path.join(a.build, "tools", "python")):
        env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
        env["PYTHONPATH"] = path
        r = run(["/usr/bin/python3", "-c", code], env=env, cwd=a.work)
        if r.returncode != 0:
            fail("/usr/bin/python3 with PYTHONPATH=%s: import qsmf or its filter failed: %s" % (
                path, r.stderr[-600:]))
            return
        outs.append(r.stdout.splitlines())
    pkg, tree = outs
    if pkg[0] != a.version:
        fail("the packaged qsmf.__version__ is %r, the project's %s" % (pkg[0], a.version))
    elif pkg[1] != os.path.join(site, "qsmf", "__init__.py"):
        fail("import qsmf found %s, not the packaged module in %s" % (pkg[1], site))
    elif pkg[2:] != tree[2:] or int(pkg[2]) < 100:
        fail("the packaged qsmf.filter differs from the build tree's: %s vs %s" % (pkg[2:], tree[2:]))
    else:
        ok("python3-qsmf: /usr/bin/python3 imports %s, __version__ %s, qsmf.filter on %s "
           "samples identical to the build tree's" % (pkg[1], pkg[0], pkg[2]))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", required=True)
    ap.add_argument("--source", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--version", required=True)
    a = ap.parse_args()
    need("cpack", "dpkg-deb", "lintian", "systemd-analyze")
    shutil.rmtree(a.work, ignore_errors=True)
    os.makedirs(a.work)

    manifest = {"program": [], "hostlib": [], "headers": [], "libdir": [], "python": []}
    with open(os.path.join(a.build, "qsmf-package", "manifest.txt")) as f:
        for line in f:
            kind, value = line.split(None, 1)
            manifest[kind].append(value.strip())
    libdir = manifest["libdir"][0]
    programs = manifest["program"]
    for p in ("qsmf-node", "qsmf-filter", "qsmf-sim", "qsmf-tune"):
        if p not in programs:
            fail("the build registered no %s for installation" % p)

    # 1. cpack
    pkgdir = os.path.join(a.work, "packages")
    r = run(["cpack", "-G", "DEB", "--config", os.path.join(a.build, "CPackConfig.cmake"),
             "-B", pkgdir])
    if r.returncode != 0:
        print(r.stdout + r.stderr)
        fail("cpack -G DEB failed")
        return 1
    debs = {}
    for deb in glob.glob(os.path.join(pkgdir, "*.deb")):
        debs[os.path.basename(deb).split("_")[0]] = deb
    want_debs = ["libqsmf-dev", "qsmf-tools"] + (["python3-qsmf"] if manifest["python"] else [])
    if sorted(debs) != sorted(want_debs):
        fail("cpack made %s, expected %s" % (sorted(debs), " and ".join(sorted(want_debs))))
        return 1
    ok("cpack -G DEB: " + ", ".join(os.path.basename(d) for d in sorted(debs.values())))

    # 2. contents
    dev = deb_files(debs["libqsmf-dev"])
    tools = deb_files(debs["qsmf-tools"])
    python = deb_files(debs["python3-qsmf"]) if "python3-qsmf" in debs else set()
    pydir = "usr/lib/python3/dist-packages/qsmf/"
    want_dev = {
        "usr/share/cmake/qsmf/qsmfConfig.cmake", "usr/share/cmake/qsmf/qsmfConfigVersion.cmake",
        "usr/share/cmake/qsmf/qsmf-targets.cmake", "usr/share/cmake/qsmf/qsmf-host-targets.cmake",
        "usr/share/pkgconfig/qsmf.pc", "usr/%s/pkgconfig/qsmf-host.pc" % libdir,
        "usr/share/qsmf/qsmf.dbc", "usr/share/qsmf/PROTOCOL.md",
        "usr/share/qsmf/toolchains/arm-none-eabi.cmake",
        "usr/share/doc/libqsmf-dev/copyright", "usr/share/doc/libqsmf-dev/changelog.gz",
    }
    for lib in manifest["hostlib"]:
        want_dev.add("usr/%s/%s" % (libdir, lib))
    n_headers = 0
    for d in manifest["headers"]:
        for h in glob.glob(os.path.join(d, "**", "*.hpp"), recursive=True):
            want_dev.add("usr/include/" + os.path.relpath(h, d))
            n_headers += 1
    if n_headers < 30:
        fail("only %d headers found in %s" % (n_headers, manifest["headers"]))
    want_tools = {
        "etc/qsmf/qsmf-node.example.conf", "lib/systemd/system/qsmf-node@.service",
        "usr/share/qsmf/sim/budgets.txt", "usr/share/doc/qsmf-tools/copyright",
        "usr/share/doc/qsmf-tools/changelog.gz",
    }
    for p in programs:
        want_tools |= {"usr/bin/" + p, "usr/share/man/man1/%s.1.gz" % p}
    for s in glob.glob(os.path.join(a.source, "sim", "scenarios", "*")):
        want_tools.add("usr/share/qsmf/sim/scenarios/" + os.path.basename(s))
    want_python = {pydir + "__init__.py", "usr/share/doc/python3-qsmf/copyright",
                   "usr/share/doc/python3-qsmf/changelog.gz"} | {pydir + m for m in manifest["python"]}
    checks = [("libqsmf-dev", dev, want_dev), ("qsmf-tools", tools, want_tools)]
    if python:
        checks.append(("python3-qsmf", python, want_python))
    for name, have, want in checks:
        missing = sorted(want - have)
        if missing:
            fail("%s lacks %d file(s): %s" % (name, len(missing), " ".join(missing[:8])))
        else:
            ok("%s holds all %d expected files" % (name, len(want)))
    owned = re.compile(r"^(usr/include/qsmf/|usr/%s/(libqsmf_[a-z0-9_]+\.a|pkgconfig/qsmf-host\.pc)$|"
                       r"usr/share/(cmake/qsmf/|pkgconfig/qsmf\.pc$|qsmf/|"
                       r"doc/(libqsmf-dev|qsmf-tools|python3-qsmf)/|"
                       r"man/man1/qsmf-[a-z-]+\.1\.gz$)|usr/bin/qsmf-[a-z-]+$|etc/qsmf/|"
                       r"usr/lib/python3/dist-packages/qsmf/|"
                       r"lib/systemd/system/qsmf-node@\.service$)" % re.escape(libdir))
    stray = sorted(f for f in dev | tools | python if not owned.match(f))
    if stray:
        fail("files outside qsmf's own paths: " + " ".join(stray[:8]))
    shared = (dev & tools) | (dev & python) | (tools & python)
    if shared:
        fail("files in two packages: " + " ".join(sorted(shared)[:8]))
    if any(f.startswith(pydir) for f in dev | tools):
        fail("the Python module in the dev or tools package")
    if any(f.startswith(("usr/bin/", "etc/", "lib/systemd")) for f in dev):
        fail("programs or service files in the dev package")
    if any(f.startswith(("usr/include/", "usr/share/cmake/")) for f in tools):
        fail("headers or CMake files in the tools package")
    r = run(["dpkg-deb", "-f", debs["qsmf-tools"], "Depends"])
    if "libc6" not in r.stdout:
        fail("qsmf-tools has no libc6 dependency (dpkg-shlibdeps): '%s'" % r.stdout.strip())
    if "procps" not in r.stdout:
        fail("qsmf-tools does not depend on procps (the unit's ExecReload= runs /bin/kill): '%s'"
             % r.stdout.strip())
    ctl = os.path.join(a.work, "control-tools")
    run(["dpkg-deb", "-e", debs["qsmf-tools"], ctl])
    conffiles = open(os.path.join(ctl, "conffiles")).read().split() if os.path.exists(
        os.path.join(ctl, "conffiles")) else []
    etc = sorted("/" + f for f in tools if f.startswith("etc/"))
    if sorted(conffiles) != etc:
        fail("conffiles %s != files in /etc %s" % (conffiles, etc))
    else:
        ok("conffiles: " + " ".join(conffiles) + "; depends: " + r.stdout.strip())
    for name, deb in sorted(debs.items()):
        v = run(["dpkg-deb", "-f", deb, "Version"]).stdout.strip()
        if v != a.version:
            fail("%s has Version %s, the project's is %s" % (name, v, a.version))
    if python:
        f = {k: run(["dpkg-deb", "-f", debs["python3-qsmf"], k]).stdout.strip()
             for k in ("Depends", "Section")}
        if f["Section"] != "python" or not all(
                d in f["Depends"] for d in ("python3 (>= ", "python3 (<< ", "python3-numpy", "libc6")):
            fail("python3-qsmf: Section %r, Depends %r: want python, and python3 (>= 3.x), "
                 "python3 (<< 3.y), python3-numpy and libc6 (dpkg-shlibdeps)" % (
                     f["Section"], f["Depends"]))
        else:
            ok("python3-qsmf: Section python; depends: " + f["Depends"])

    # 3. lintian
    r = run(["lintian", "--display-info"] + sorted(debs.values()))
    tags = [l for l in r.stdout.splitlines() if re.match(r"^[EWI]: ", l)]
    bad = [t for t in tags if t[0] in "EW"]
    for t in bad:
        fail("lintian: " + t)
    if r.returncode != 0 and not bad:
        fail("lintian exited %d: %s" % (r.returncode, r.stderr.strip()))
    info = sorted({t.split(": ")[2].split()[0] for t in tags if t[0] == "I"})
    ok("lintian: no errors, no warnings; %d info tags (%s)" % (
        sum(t[0] == "I" for t in tags), ", ".join(info)))

    # Extract the packages into one root, as dpkg would install them.
    root = os.path.join(a.work, "root")
    for deb in debs.values():
        r = run(["dpkg-deb", "-x", deb, root])
        if r.returncode != 0:
            fail("dpkg-deb -x %s: %s" % (deb, r.stderr))
            return 1

    # The project's version wherever the packages state one.
    for rel, text in (("usr/share/cmake/qsmf/qsmfConfigVersion.cmake",
                       'set(PACKAGE_VERSION "%s")' % a.version),
                      ("usr/share/pkgconfig/qsmf.pc", "\nVersion: %s\n" % a.version),
                      ("usr/include/qsmf/version.hpp",
                       '#define QSMF_VERSION_STRING "%s"' % a.version)):
        path = os.path.join(root, rel)
        if not os.path.exists(path) or text not in open(path).read():
            fail("%s does not say %r" % (rel, text.strip()))
    ok("qsmfConfigVersion.cmake, qsmf.pc, qsmf/version.hpp and every package: version " + a.version)

    # 4. systemd-analyze verify, in a root with systemd's own units (sysinit.target ...) beside.
    verify_root = os.path.join(a.work, "verify-root")
    shutil.copytree(root, verify_root, symlinks=True)
    units = os.path.join(verify_root, "lib", "systemd", "system")
    for u in glob.glob("/lib/systemd/system/*"):
        dst = os.path.join(units, os.path.basename(u))
        if not os.path.lexists(dst):
            if os.path.islink(u):
                os.symlink(os.readlink(u), dst)
            elif os.path.isfile(u):
                shutil.copy(u, dst)
    # The programs the unit runs from the packages qsmf-tools depends on, as they would be
    # installed (ExecReload=/bin/kill: procps).
    os.makedirs(os.path.join(verify_root, "bin"), exist_ok=True)
    shutil.copy("/bin/kill", os.path.join(verify_root, "bin", "kill"))
    env = dict(os.environ, MANPATH=os.path.join(verify_root, "usr", "share", "man"))

    def verify(unit):
        r = run(["systemd-analyze", "verify", "--root=" + verify_root, "--man=yes", unit], env=env)
        return r.returncode, (r.stdout + r.stderr).strip()

    rc, out = verify("qsmf-node@vcan0.service")
    if rc != 0 or out:
        fail("systemd-analyze verify qsmf-node@vcan0.service (exit %d): %s" % (rc, out))
    else:
        ok("systemd-analyze verify qsmf-node@vcan0.service: clean")
    planted = open(os.path.join(units, "qsmf-node@.service")).read()
    planted = planted.replace("Restart=on-failure", "Restart=on-failur")
    open(os.path.join(units, "qsmf-planted@.service"), "w").write(planted)
    rc, out = verify("qsmf-planted@vcan0.service")
    if not out:
        fail("systemd-analyze verify printed nothing for a misspelt Restart= (the check is blind)")
    r = run(["systemd-analyze", "security", "--offline=yes", "--root=" + verify_root,
             "--threshold=20", "qsmf-node@vcan0.service"])
    m = re.search(r"Overall exposure level for \S+: ([0-9.]+)", r.stdout + r.stderr)
    if r.returncode != 0 or not m:
        fail("systemd-analyze security: exposure above 2.0 or not read: %s" % (r.stdout + r.stderr)[-400:])
    else:
        ok("systemd-analyze security: exposure %s (threshold 2.0)" % m.group(1))

    # 5. The extracted programs run.
    bindir = os.path.join(root, "usr", "bin")
    for p in programs:
        r = run([os.path.join(bindir, p), "--help"])
        if r.returncode != 0 or len(r.stdout) < 200:
            fail("%s --help from the package: exit %d, %d bytes" % (p, r.returncode, len(r.stdout)))
    ok("--help of %s from the package" % ", ".join(programs))
    for p in programs:
        r = run([os.path.join(bindir, p), "--version"])
        first = r.stdout.splitlines()[0] if r.stdout else ""
        if r.returncode != 0 or first != "%s (qsmf) %s" % (p, a.version):
            fail("%s --version from the package: exit %d, %r" % (p, r.returncode, r.stdout))
    ok("--version of %s from the package: %s" % (", ".join(programs), a.version))
    r = run([os.path.join(bindir, "qsmf-sim"), "--list"])
    want_dir = os.path.join(root, "usr", "share", "qsmf", "sim", "scenarios")
    if r.returncode != 0 or ("scenarios in %s:" % want_dir) not in r.stderr or "ultrasonic-0cm" not in r.stdout:
        fail("packaged qsmf-sim --list does not read the packaged scenarios: %s" % (r.stderr + r.stdout)[:300])
    else:
        ok("packaged qsmf-sim --list reads " + want_dir)
    log = os.path.join(a.work, "sensors.log")
    r = run([sys.executable, os.path.join(a.source, "tests", "integration", "make_sensor_log.py"),
             log, "--frames", "3000", "--malformed"],
            cwd=os.path.join(a.source, "tests", "integration"))
    if r.returncode != 0:
        fail("make_sensor_log.py: " + r.stderr)
        return 1
    conf = os.path.join(root, "etc", "qsmf", "qsmf-node.example.conf")
    outs = []
    for node in (os.path.join(bindir, "qsmf-node"), os.path.join(a.build, "bin", "qsmf-node")):
        out = os.path.join(a.work, "replay-%d.log" % len(outs))
        r = run([node, "--config", conf, "--replay", log, "--write", out, "--quiet"])
        if r.returncode != 0:
            fail("%s --replay: exit %d: %s" % (node, r.returncode, r.stderr))
            return 1
        outs.append(open(out, "rb").read())
    if not outs[0] or outs[0] != outs[1]:
        fail("packaged qsmf-node --replay differs from the build tree's (%d vs %d bytes)" % (
            len(outs[0]), len(outs[1])))
    else:
        ok("packaged qsmf-node --replay: %d output frames, byte-identical to the build tree's" %
           outs[0].count(b"\n"))
    example = open(os.path.join(a.source, "tools", "qsmf-filter", "example.txt")).read()
    res = []
    for f in (os.path.join(bindir, "qsmf-filter"), os.path.join(a.build, "bin", "qsmf-filter")):
        r = run([f, "--F", "200", "--alpha", "4", "--T", "0.001"], input=example)
        res.append((r.returncode, r.stdout))
    if res[0][0] != 0 or res[0] != res[1] or res[0][1].count("\n") < 100:
        fail("packaged qsmf-filter differs from the build tree's")
    else:
        ok("packaged qsmf-filter: %d lines, identical to the build tree's" % res[0][1].count("\n"))

    if python:
        check_python(a, root)

    if not FAILS:
        print("PASS: the Debian packages")
    return 1 if FAILS else 0


if __name__ == "__main__":
    sys.exit(main())

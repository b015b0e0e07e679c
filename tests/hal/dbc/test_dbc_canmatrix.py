#!/usr/bin/python3
"""qsmf's DBC reader against python3-canmatrix (Debian's, written by others).

For each DBC file given:
  1. structure: the messages and signals qsmf reads (dbc_decode --describe) are the ones
     canmatrix reads, with the same identifier, length, CAN FD flag, start bit (canmatrix keeps
     Motorola start bits in MSB0 numbering; converted here), length, byte order, sign, IEEE type,
     multiplexing, factor, offset, min, max and unit; the messages qsmf marks unsupported are
     the ones canmatrix reads as extended-multiplexed or J1939;
  2. decoding: random payloads (seeded) for every supported message, plus payloads built by
     canmatrix from chosen raw values (every multiplexor value, IEEE NaN, infinities, zeros,
     denormals, extremes), decoded by both: the same signals present (multiplexing), the same raw
     bits, and the same physical value within the DBC's float arithmetic (qsmf computes
     raw * factor + offset in double, canmatrix in decimal.Decimal: |difference| <= 6 * 2^-53 *
     (|raw * factor| + |offset|)); the same in-range verdict except within that tolerance of a
     bound;
  3. writing: format_dbc's text for the file reads back, in canmatrix and in qsmf, as the same
     messages and signals (the unsupported messages left out);
  4. encoding: each raw value inserted alone into a zeroed payload is the payload canmatrix
     packs from it (signals_to_bytes), and qsmf's from_physical() of the physical value gives
     the raw value back (integers below 2^50, IEEE signals with offset 0 and a power-of-two
     factor).
Prints one summary line per file (the figures docs/dbc.md quotes) and exits 1 on any mismatch.
Usage: test_dbc_canmatrix.py path/to/qsmf_dbc_decode [--frames N] FILE.dbc...
"""
import argparse
import decimal
import logging
import math
import random
import struct
import os
import subprocess
import sys
import tempfile

logging.disable(logging.WARNING)  # canmatrix warns about formats it cannot import (ldf, ...)
import canmatrix  # noqa: E402
import canmatrix.formats  # noqa: E402

EPS = 2.0 ** -53


class Failures:
    def __init__(self):
        self.count = 0

    def __call__(self, msg):
        self.count += 1
        if self.count <= 30:
            print("MISMATCH:", msg)


def msb0(start):
    return 8 * (start // 8) + 7 - start % 8


def dbc_id(frame):
    a = frame.arbitration_id
    return a.id | (0x80000000 if a.extended else 0)


def describe(driver, path):
    out = subprocess.run([driver, "--describe", path], capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(f"{path}: qsmf refused the file: {out.stderr.strip()}")
    msgs, sigs = {}, {}
    for line in out.stdout.splitlines():
        f = line.split("\t")
        if f[0] == "M":
            msgs[f[1]] = dict(id=int(f[2]), len=int(f[3]), fd=f[4] == "1", unsupported=f[5] == "1", n=int(f[6]))
        else:
            sigs[(f[1], f[2])] = dict(start=int(f[3]), length=int(f[4]), intel=f[5] == "1", signed=f[6] == "1",
                                      type=int(f[7]), mux=f[8], factor=float(f[9]), offset=float(f[10]),
                                      min=float(f[11]), max=float(f[12]), unit=f[13] if len(f) > 13 else "")
    return msgs, sigs


def check_structure(db, msgs, sigs, fail, path):
    # canmatrix 0.9.5 keeps Vector's pseudo-message of unassigned signals (0xC0000000) as a frame of
    # identifier 0 (its check looks for 0x40000000); qsmf drops it, as Vector means it.
    frames = {f.name: f for f in db.frames if f.name != "VECTOR__INDEPENDENT_SIG_MSG"}
    if set(frames) != set(msgs):
        fail(f"{path}: messages differ: qsmf only {sorted(set(msgs) - set(frames))}, canmatrix only {sorted(set(frames) - set(msgs))}")
    for name, m in msgs.items():
        fr = frames.get(name)
        if fr is None:
            continue
        theirs_unsupported = bool(fr.is_complex_multiplexed or getattr(fr, "is_j1939", False))
        got = (dbc_id(fr), fr.size, bool(fr.is_fd), theirs_unsupported, len(fr.signals))
        want = (m["id"], m["len"], m["fd"], m["unsupported"], m["n"])
        if got != want:
            fail(f"{path}: {name}: canmatrix (id, len, fd, unsupported, signals) {got}, qsmf {want}")
        for s in fr.signals:
            q = sigs.get((name, s.name))
            if q is None:
                fail(f"{path}: {name}.{s.name}: not read by qsmf")
                continue
            start = s.start_bit if s.is_little_endian else msb0(s.start_bit)  # back to DBC numbering
            if s.is_multiplexer and not fr.is_complex_multiplexed:
                mux = "M"
            elif s.multiplex is not None and s.multiplex != "Multiplexor":
                mux = str(int(s.multiplex))
            else:
                mux = "-"
            qtype = q["type"]
            ttype = 0 if not s.is_float else (1 if s.size == 32 else 2)
            got = (start, s.size, bool(s.is_little_endian), bool(s.is_signed), ttype, mux,
                   float(s.factor), float(s.offset), float(s.min), float(s.max), s.unit)
            want = (q["start"], q["length"], q["intel"], q["signed"], qtype, q["mux"], q["factor"], q["offset"],
                    q["min"], q["max"], q["unit"])
            if fr.is_complex_multiplexed:  # canmatrix rewrites mNM signals; compare the bits only
                got, want = got[:5], want[:5]
            if got != want:
                fail(f"{path}: {name}.{s.name}: canmatrix {got}, qsmf {want}")


def frame_text(fr, data):
    a = fr.arbitration_id
    ident = f"{a.id:08X}" if a.extended else f"{a.id:03X}"
    return f"{ident}##0{data.hex().upper()}" if fr.is_fd else f"{ident}#{data.hex().upper()}"


SPECIAL32 = [math.nan, math.inf, -math.inf, 0.0, -0.0, 1.4e-45, -1.17549435e-38, 3.4028234663852886e38, 1.0, -2.5]
SPECIAL64 = [math.nan, math.inf, -math.inf, 0.0, -0.0, 5e-324, -2.2250738585072014e-308, 1.7976931348623157e308, 1.0, -2.5]


def raw_range(s):
    if s.is_signed:
        return -(1 << (s.size - 1)), (1 << (s.size - 1)) - 1
    return 0, (1 << s.size) - 1


def payloads(fr, rng, n):
    """Random payloads, then payloads packed by canmatrix from chosen raw values."""
    out = [bytes(rng.getrandbits(8) for _ in range(fr.size)) for _ in range(n)]
    muxer = next((s for s in fr.signals if s.is_multiplexer), None)
    mux_values = sorted({int(s.multiplex) for s in fr.signals if s.multiplex not in (None, "Multiplexor")})
    for k in range(12):
        raws = {}
        for s in fr.signals:
            if s.is_float:
                sp = SPECIAL32 if s.size == 32 else SPECIAL64
                raws[s.name] = sp[(k + len(raws)) % len(sp)]
            else:
                lo, hi = raw_range(s)
                raws[s.name] = [lo, hi, 0, rng.randint(lo, hi)][k % 4]
        if muxer is not None:
            vals = mux_values + [max(mux_values) + 1 if mux_values else 0]
            raws[muxer.name] = vals[k % len(vals)] & ((1 << muxer.size) - 1)
        out.append(bytes(fr.signals_to_bytes(raws)))
    for v in mux_values:  # random payloads with each multiplexor value
        for _ in range(3):
            data = bytearray(rng.getrandbits(8) for _ in range(fr.size))
            raws = {muxer.name: v}
            # overlay the multiplexor's bits: pack it alone, and a mask of its bits
            mask = bytes(fr.signals_to_bytes({muxer.name: (1 << muxer.size) - 1}))
            bits = bytes(fr.signals_to_bytes(raws))
            out.append(bytes((d & ~mk) | b for d, mk, b in zip(data, mask, bits)))
    return out


def raw_bits(s, raw):
    if s.is_float:
        return None if math.isnan(raw) else int.from_bytes(struct.pack(">f" if s.size == 32 else ">d", raw), "big")
    return int(raw) & ((1 << s.size) - 1)


def check_writer(driver, path, msgs, sigs, fail, tmpdir):
    """format_dbc's text: canmatrix reads the same structure from it, and so does qsmf."""
    out = subprocess.run([driver, "--format", path], capture_output=True, text=True, check=True).stdout
    rewritten = os.path.join(tmpdir, "rewritten_" + os.path.basename(path))
    with open(rewritten, "w") as f:
        f.write(out)
    kept = {n: m for n, m in msgs.items() if not m["unsupported"]}
    kept_sigs = {k: v for k, v in sigs.items() if k[0] in kept}
    check_structure(canmatrix.formats.loadp_flat(rewritten), kept, kept_sigs, fail, rewritten)
    again, again_sigs = describe(driver, rewritten)
    if (again, again_sigs) != (kept, kept_sigs):
        fail(f"{rewritten}: qsmf reads its own rewrite of {path} differently")


def check_file(driver, path, nframes, fail, tmpdir):
    db = canmatrix.formats.loadp_flat(path)
    msgs, sigs = describe(driver, path)
    check_structure(db, msgs, sigs, fail, path)
    check_writer(driver, path, msgs, sigs, fail, tmpdir)
    rng = random.Random(sum(map(ord, path.rsplit("/", 1)[-1])))  # per file, reproducible
    frames, lines = [], []
    for fr in db.frames:
        m = msgs.get(fr.name)
        if fr.name == "VECTOR__INDEPENDENT_SIG_MSG":
            continue
        if m is None or m["unsupported"]:
            continue
        for data in payloads(fr, rng, nframes):
            frames.append((fr, data))
            lines.append(frame_text(fr, data))
    out = subprocess.run([driver, path], input="\n".join(lines) + "\n", capture_output=True, text=True)
    if out.returncode != 0:
        fail(f"{path}: qsmf_dbc_decode failed: {out.stderr.strip()}")
        return None
    ours = {}
    for line in out.stdout.splitlines():
        f = line.split("\t")
        if f[0] == "N":
            fail(f"{path}: frame {f[1]} ({lines[int(f[1])]}) found no supported message in qsmf")
            continue
        ours.setdefault(int(f[1]), {})[f[2]] = (int(f[3], 16), float(f[4]), f[5] == "1", bytes.fromhex(f[6]), f[7])
    stats = dict(frames=len(frames), values=0, exact=0, max_rel=0.0, ieee_special=0, packed=0, reencoded=0)
    for i, (fr, data) in enumerate(frames):
        theirs = fr.decode(bytearray(data))
        mine = ours.get(i, {})
        if set(theirs) != set(mine):
            fail(f"{path}: {lines[i]}: signals present: canmatrix {sorted(theirs)}, qsmf {sorted(mine)}")
            continue
        for name, dec in theirs.items():
            s = fr.signal_by_name(name)
            raw, phys, in_range, packed, re = mine[name]
            stats["values"] += 1
            want_bits = raw_bits(s, dec.raw_value)
            if want_bits is None:
                is_nan = (raw >> 23 & 0xFF) == 0xFF and raw & 0x7FFFFF if s.size == 32 else (raw >> 52 & 0x7FF) == 0x7FF and raw & ((1 << 52) - 1)
                if not is_nan:
                    fail(f"{path}: {lines[i]}: {name}: canmatrix raw NaN, qsmf raw {raw:X}")
            elif want_bits != raw:
                fail(f"{path}: {lines[i]}: {name}: raw canmatrix {want_bits:X}, qsmf {raw:X}")
            tp = dec.phys_value
            number = float(dec.raw_value)
            if s.is_float and (math.isnan(number) or math.isinf(number)):
                stats["ieee_special"] += 1
                t = float(tp)
                same = (math.isnan(t) and math.isnan(phys)) or t == phys
                if not same:
                    fail(f"{path}: {lines[i]}: {name}: canmatrix {tp}, qsmf {phys}")
                if in_range:
                    fail(f"{path}: {lines[i]}: {name}: qsmf calls {phys} in range")
                continue
            t = float(tp)
            tol = 6 * EPS * (abs(number * float(s.factor)) + abs(float(s.offset)))
            err = abs(phys - t)
            if err == 0:
                stats["exact"] += 1
            elif t != 0:
                stats["max_rel"] = max(stats["max_rel"], err / abs(t))
            if not err <= tol:
                fail(f"{path}: {lines[i]}: {name}: canmatrix {tp}, qsmf {phys!r} (|diff| {err:.3g} > tol {tol:.3g})")
            # range verdict, independently: finite, and [min|max] (unless 0|0) with the documented slack
            lo, hi = float(s.min), float(s.max)
            if lo == 0 and hi == 0:
                expect = math.isfinite(t)
            else:
                big = max(abs(lo), abs(hi))
                slack = abs(float(s.factor)) / 2 if not s.is_float else big * (2.0 ** -23 if s.size == 32 else 2.0 ** -52)
                expect = lo - slack <= t <= hi + slack
                near = min(abs(t - (lo - slack)), abs(t - (hi + slack))) <= tol
                if near:
                    expect = in_range
            if expect != in_range:
                fail(f"{path}: {lines[i]}: {name}: {t} in [{lo}|{hi}]: expected {expect}, qsmf {in_range}")
            # packing
            if not (s.is_float and math.isnan(dec.raw_value)):
                want = bytes(fr.signals_to_bytes({name: dec.raw_value}))
                stats["packed"] += 1
                if want != packed:
                    fail(f"{path}: {lines[i]}: {name}: raw {dec.raw_value} packed: canmatrix {want.hex()}, qsmf {packed.hex()}")
            # IEEE -0 decodes to the physical value +0 (+ offset 0), which encodes as +0: not a raw round trip.
            exact_float = (s.is_float and float(s.offset) == 0 and math.frexp(float(s.factor))[0] == 0.5 and
                           not (number == 0 and math.copysign(1, number) < 0))
            if (not s.is_float and abs(number) < 2.0 ** 50) or exact_float:
                stats["reencoded"] += 1
                if re == "-" or int(re, 16) != want_bits:
                    fail(f"{path}: {lines[i]}: {name}: from_physical({phys!r}) = {re}, the raw value is {want_bits:X}")
    return stats


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("driver")
    ap.add_argument("dbc", nargs="+")
    ap.add_argument("--frames", type=int, default=30, help="random payloads per message")
    a = ap.parse_args()
    decimal.getcontext().prec = 40
    fail = Failures()
    total = 0
    tmp = tempfile.TemporaryDirectory()
    for path in a.dbc:
        st = check_file(a.driver, path, a.frames, fail, tmp.name)
        if st is None:
            continue
        total += st["values"]
        print(f"{path.rsplit('/', 1)[-1]}: {st['frames']} frames, {st['values']} signal values: {st['exact']} bit-equal, "
              f"max relative difference {st['max_rel']:.3g}; {st['ieee_special']} IEEE NaN/Inf equal; "
              f"{st['packed']} packings equal; {st['reencoded']} raw values re-encoded exactly")
    if total == 0:
        fail("no signal value was compared")
    if fail.count:
        print(f"FAILED: {fail.count} mismatches")
        return 1
    print(f"ok: {total} signal values agree with canmatrix")
    return 0


if __name__ == "__main__":
    sys.exit(main())

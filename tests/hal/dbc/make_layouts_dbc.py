#!/usr/bin/python3
"""Writes generated/layouts.dbc (committed; rerun after editing; an optional argument names another
output directory, which the reproducibility test uses): every signal layout
the DBC reader must decode, so that the canmatrix comparison (test_dbc_canmatrix.py) covers them
all, not only the layouts the hand-written files happen to use:
  - every length 1..64, Intel and Motorola, unsigned and signed, at a random start bit that
    fits, in 64-byte CAN FD messages (8 signals per message, overlapping freely: each signal is
    decoded on its own), and again in 8-byte classical messages for lengths up to 64;
  - IEEE float (32) and double (64) signals at unaligned start bits, both byte orders;
  - a spread of factors and offsets (negative, tiny, huge, non-binary decimals);
  - every CAN FD length (12, 16, 20, 24, 32, 48, 64) with a signal in its last bits.
Deterministic: a fixed seed.
"""
import os
import random
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
SCALES = [(1, 0), (0.1, -40), (0.001, 0), (2.5, 1000), (1e-06, 0), (-0.5, 3), (0.0625, -273.15),
          (100, 0), (3.0517578125e-05, 0), (0.392157, 0), (1, -125), (7, 0.25)]


def msb0(start):
    return 8 * (start // 8) + 7 - start % 8


def lsb0_from_msb0(m):
    return 8 * (m // 8) + 7 - m % 8


def place(rng, length, order, nbytes):
    """A start bit (as DBC writes it) for which the signal fits nbytes."""
    bits = 8 * nbytes
    first = rng.randrange(0, bits - length + 1)  # first bit in its own numbering
    return first if order == 1 else lsb0_from_msb0(first)


def sg(name, start, length, order, signed, factor, offset, unit="", mux=""):
    sign = "-" if signed else "+"
    m = f" {mux}" if mux else ""
    return f" SG_ {name}{m} : {start}|{length}@{order}{sign} ({factor},{offset}) [0|0] \"{unit}\" Vector__XXX\n"


def main():
    rng = random.Random(20240614)
    out = ['VERSION ""\n\n\nNS_ :\n\tCM_\n\tBA_DEF_\n\tBA_\n\tBA_DEF_DEF_\n\tSIG_VALTYPE_\n\nBS_:\n\nBU_: Tester\n\n']
    fd_ids = []
    valtypes = []
    mid = 0x100
    signals = [(length, order, signed) for length in range(1, 65) for order in (1, 0) for signed in (False, True)]
    # 64-byte FD messages, 8 signals each.
    for k in range(0, len(signals), 8):
        name = f"FD64_{k // 8:02d}"
        out.append(f"BO_ {mid} {name}: 64 Tester\n")
        for j, (length, order, signed) in enumerate(signals[k:k + 8]):
            f, o = SCALES[rng.randrange(len(SCALES))]
            out.append(sg(f"L{length}_{'I' if order else 'M'}{'s' if signed else 'u'}_{j}",
                          place(rng, length, order, 64), length, order, signed, f, o))
        fd_ids.append(mid)
        mid += 1
        out.append("\n")
    # 8-byte classical messages, 4 signals each.
    for k in range(0, len(signals), 4):
        out.append(f"BO_ {mid} C8_{k // 4:03d}: 8 Tester\n")
        for j, (length, order, signed) in enumerate(signals[k:k + 4]):
            f, o = SCALES[rng.randrange(len(SCALES))]
            out.append(sg(f"S{j}", place(rng, length, order, 8), length, order, signed, f, o))
        mid += 1
        out.append("\n")
    # IEEE float and double at unaligned starts (32 and 64 bytes, FD; and 8 bytes classical).
    for nbytes, fd in ((8, False), (32, True), (64, True)):
        name = f"IEEE_{nbytes}"
        out.append(f"BO_ {mid} {name}: {nbytes} Tester\n")
        n = 0
        for length, vt in ((32, 1), (64, 2)):
            for order in (1, 0):
                for rep in range(2 if nbytes > 8 else 1):
                    f, o = [(1, 0), (0.5, -1), (1e-3, 100)][rng.randrange(3)]
                    sname = f"F{length}_{'I' if order else 'M'}_{rep}"
                    out.append(sg(sname, place(rng, length, order, nbytes), length, order, True, f, o))
                    valtypes.append((mid, sname, vt))
                    n += 1
        if fd:
            fd_ids.append(mid)
        mid += 1
        out.append("\n")
    # Every FD length, a signal ending in the last bit, 29-bit identifiers.
    for n in (12, 16, 20, 24, 32, 48, 64):
        ext = 0x80000000 | (0x1ABC0000 + n)
        out.append(f"BO_ {ext} FDLEN_{n}: {n} Tester\n")
        out.append(sg("Tail_I", 8 * n - 13, 13, 1, True, 0.5, 0))
        out.append(sg("Tail_M", lsb0_from_msb0(8 * n - 11), 11, 0, False, 1, -1024))
        out.append(sg("Head", 0, 8, 1, False, 1, 0))
        fd_ids.append(ext)
        out.append("\n")
    out.append("\n")
    out.append('BA_DEF_ BO_  "VFrameFormat" ENUM  "StandardCAN","ExtendedCAN","reserved","J1939PG","reserved",'
               '"reserved","reserved","reserved","reserved","reserved","reserved","reserved","reserved",'
               '"reserved","StandardCAN_FD","ExtendedCAN_FD";\n')
    out.append('BA_DEF_DEF_  "VFrameFormat" "StandardCAN";\n')
    for i in fd_ids:
        out.append(f'BA_ "VFrameFormat" BO_ {i} {15 if i & 0x80000000 else 14};\n')
    for m, s, vt in valtypes:
        out.append(f"SIG_VALTYPE_ {m} {s} : {vt};\n")
    out_dir = sys.argv[1] if len(sys.argv) > 1 else os.path.join(HERE, "generated")
    os.makedirs(out_dir, exist_ok=True)
    with open(os.path.join(out_dir, "layouts.dbc"), "w") as f:
        f.write("".join(out))


if __name__ == "__main__":
    main()

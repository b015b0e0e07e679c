#!/usr/bin/python3
"""Why the qsmf frames use CRC8H2F (0x2F) and not SAE J1850 (0x1D): the Hamming distance over our
longest codeword, 32 data-ID bits + 56 payload bits + 8 CRC bits = 96 bits.

A CRC is linear: an error pattern e goes undetected iff e(x) is divisible by g(x), i.e. the XOR of
the syndromes x^i mod g(x) of its bits is 0. We search patterns of weight 1, 2, 3 exhaustively.
Exit status 0 iff 0x2F detects every pattern of weight <= 3 at 96 bits and 0x1D does not.
"""
import itertools
import sys

BITS = 96


def syndromes(poly, n):
    out, r = [], 1
    for _ in range(n):
        out.append(r)
        r <<= 1
        if r & 0x100:
            r ^= 0x100 | poly
    return out


def min_undetected_weight(poly, n, max_weight=3):
    s = syndromes(poly, n)
    for w in range(1, max_weight + 1):
        for combo in itertools.combinations(range(n), w):
            x = 0
            for i in combo:
                x ^= s[i]
            if x == 0:
                return w, combo
    return None, None


def main():
    ok = True
    for poly, name in ((0x2F, "CRC8H2F (AUTOSAR)"), (0x1D, "SAE J1850")):
        w, combo = min_undetected_weight(poly, BITS)
        if w is None:
            print(f"0x{poly:02X} {name}: every error of weight <= 3 in {BITS} bits detected (HD >= 4)")
        else:
            print(f"0x{poly:02X} {name}: undetected weight-{w} error at bits {combo} (HD = {w})")
        ok &= (w is None) == (poly == 0x2F)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/python3
"""Independent reference for the sim's PRNG: splitmix64 seeding xoshiro256** 1.0, written from
the published algorithms (Vigna; Blackman and Vigna) in Python's unbounded integers, and the
uniform double (top 53 bits * 2^-53). Writes tests/sim/golden/prng.csv."""
import os
import sys

M = (1 << 64) - 1


def splitmix64(state):
    state = (state + 0x9E3779B97F4A7C15) & M
    z = state
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & M
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & M
    return state, z ^ (z >> 31)


def rotl(x, k):
    return ((x << k) | (x >> (64 - k))) & M


class Xoshiro:
    def __init__(self, seed):
        self.s = []
        x = seed
        for _ in range(4):
            x, w = splitmix64(x)
            self.s.append(w)

    def next(self):
        s = self.s
        r = (rotl((s[1] * 5) & M, 7) * 9) & M
        t = (s[1] << 17) & M
        s[2] ^= s[0]
        s[3] ^= s[1]
        s[1] ^= s[2]
        s[0] ^= s[3]
        s[2] ^= t
        s[3] = rotl(s[3], 45)
        return r


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "..", "golden", "prng.csv")
    with open(out, "w") as f:
        f.write("seed,index,word_hex,uniform\n")
        for seed in (0, 1, 42, 0xDEADBEEFCAFEF00D):
            g = Xoshiro(seed)
            for i in range(8):
                w = g.next()
                f.write(f"{seed},{i},{w:016x},{(w >> 11) * 2.0 ** -53!r}\n")


if __name__ == "__main__":
    main()

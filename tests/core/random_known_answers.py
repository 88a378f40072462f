#!/usr/bin/env python3
"""Known answers for tests/core/random_test.cpp, computed independently of any C++ library.

MT19937-64 is written out from Matsumoto and Nishimura's reference (mt19937-64.c) and checked
against the C++ standard's value for the 10000th output of a default-seeded engine; the
derived draws follow the algorithms documented in core/include/syncseg/core/random.hpp, with
every rounding done exactly (fractions.Fraction, whose float() is correctly rounded).
Run: python3 tests/core/random_known_answers.py
"""
import math
from fractions import Fraction

MASK = (1 << 64) - 1


class MT19937_64:
    N, M = 312, 156

    def __init__(self, seed):
        self.mt = [seed & MASK]
        for i in range(1, self.N):
            prev = self.mt[-1]
            self.mt.append((6364136223846793005 * (prev ^ (prev >> 62)) + i) & MASK)
        self.index = self.N

    def __call__(self):
        if self.index == self.N:
            for i in range(self.N):
                y = (self.mt[i] & 0xFFFFFFFF80000000) | (self.mt[(i + 1) % self.N] & 0x7FFFFFFF)
                self.mt[i] = self.mt[(i + self.M) % self.N] ^ (y >> 1) ^ (0xB5026F5AA96619E9 if y & 1 else 0)
            self.index = 0
        x = self.mt[self.index]
        self.index += 1
        x ^= (x >> 29) & 0x5555555555555555
        x ^= (x << 17) & 0x71D67FFFEDA60000
        x ^= (x << 37) & 0xFFF7EEE000000000
        x ^= x >> 43
        return x


def uniform01(rng):
    return (rng() >> 11) * 2.0**-53  # exact: a 53-bit integer times a power of two


def uniform(rng, a, b):
    u = uniform01(rng)
    x = float(Fraction(b - a) * Fraction(u) + Fraction(a))  # std::fma(b - a, u, a)
    return x if x < b else math.nextafter(b, a)


def uniform_below(rng, n):
    threshold = (2**64 - n) % n  # 2^64 mod n: words below it are redrawn
    while True:
        x = rng()
        if x >= threshold:
            return x % n


def shuffle(values, rng):
    for i in range(len(values) - 1, 0, -1):
        j = uniform_below(rng, i + 1)
        values[i], values[j] = values[j], values[i]


def standard_normal_pair(rng):
    while True:
        u = 2.0 * uniform01(rng) - 1.0
        v = 2.0 * uniform01(rng) - 1.0
        s = float(Fraction(u) * Fraction(u) + Fraction(v * v))  # std::fma(u, u, v * v)
        if 0.0 < s < 1.0:
            factor = math.sqrt(-2.0 * math.log(s) / s)
            return u * factor, v * factor


ref = MT19937_64(5489)
for _ in range(9999):
    ref()
assert ref() == 9981545732273789042, "MT19937-64 does not match the C++ standard"

SEED = 20240614
r = MT19937_64(SEED)
print("engine:", [r() for _ in range(3)])
r = MT19937_64(SEED)
print("uniform01:", [repr(uniform01(r)) for _ in range(3)])
r = MT19937_64(SEED)
print("uniform(-3, 5):", [repr(uniform(r, -3.0, 5.0)) for _ in range(3)])
r = MT19937_64(SEED)
print("uniform_below(10):", [uniform_below(r, 10) for _ in range(8)])
r = MT19937_64(SEED)
print("uniform_below(2^63 + 1):", [uniform_below(r, (1 << 63) + 1) for _ in range(3)])
r = MT19937_64(SEED)
v = list(range(10))
shuffle(v, r)
print("shuffle(0..9):", v)
r = MT19937_64(SEED)
print("standard_normal_pair:", [tuple(map(repr, standard_normal_pair(r))) for _ in range(3)])

"""The first doubles of many boards' random streams at once, bit for bit numpy's.

Board ``k`` of root ``seed`` draws from ``numpy.random.default_rng(SeedSequence(seed,
spawn_key=(k,)))`` (``validation.linear_mc.board_seed``): a ``SeedSequence`` hashes the entropy
into a pool and the state (``numpy/random/bit_generator.pyx``), ``PCG64`` seeds its 128-bit
LCG from it and ``Generator.random`` turns each 64-bit output into a double
(``numpy/random/src/pcg64``). Building one ``Generator`` per board costs about 40 us; this
module runs the same arithmetic on arrays of boards (uint32 hashing, the 128-bit LCG in two
uint64 halves), so 100,000 boards' uniform draws take a fraction of a second.
``tests/test_linear_mc.py`` checks it against numpy's generators.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

__all__ = ["uniform_doubles"]

U64 = npt.NDArray[np.uint64]
_M32 = np.uint64(0xFFFFFFFF)
_INIT_A, _MULT_A = 0x43B0D7E5, 0x931E8875
_INIT_B, _MULT_B = 0x8B51F9DD, 0x58F38DED
_MIX_L, _MIX_R = 0xCA01F9DD, 0x4973F715
_POOL = 4
_MUL_HI, _MUL_LO = np.uint64(2549297995355413924), np.uint64(4865540595714422341)
_S32, _S64, _S11 = np.uint64(32), np.uint64(64), np.uint64(11)


class _Hash:
    """SeedSequence's running hash constant (it does not depend on the data)."""

    def __init__(self) -> None:
        self.const = _INIT_A

    def mix(self, value: U64) -> U64:
        value = value ^ np.uint64(self.const)
        self.const = (self.const * _MULT_A) & 0xFFFFFFFF
        value = (value * np.uint64(self.const)) & _M32
        return value ^ (value >> np.uint64(16))


def _mix(x: U64, y: U64) -> U64:
    result = (np.uint64(_MIX_L) * x - np.uint64(_MIX_R) * y) & _M32
    return result ^ (result >> np.uint64(16))


def _words(value: int) -> list[int]:
    words = []
    while True:
        words.append(value & 0xFFFFFFFF)
        value >>= 32
        if not value:
            return words


def _pool(seed: int, indices: U64) -> list[U64]:
    """The mixed pool of ``SeedSequence(seed, spawn_key=(index,))`` for every index."""
    if indices.size and int(indices.max()) > 0xFFFFFFFF:
        raise ValueError("board indices must be below 2**32")
    run = _words(seed) + [0] * max(0, _POOL - len(_words(seed)))
    count = len(indices)
    entropy = [np.full(count, w, dtype=np.uint64) for w in run] + [indices.astype(np.uint64)]
    h = _Hash()
    mixer = [h.mix(entropy[i]) for i in range(_POOL)]
    for src in range(_POOL):
        for dst in range(_POOL):
            if src != dst:
                mixer[dst] = _mix(mixer[dst], h.mix(mixer[src]))
    for src in range(_POOL, len(entropy)):
        for dst in range(_POOL):
            mixer[dst] = _mix(mixer[dst], h.mix(entropy[src]))
    return mixer


def _state_words(pool: list[U64]) -> list[U64]:
    """``generate_state(4, uint64)``: eight uint32 words, paired little-endian."""
    const, words = _INIT_B, []
    for k in range(8):
        value = pool[k % _POOL] ^ np.uint64(const)
        const = (const * _MULT_B) & 0xFFFFFFFF
        value = (value * np.uint64(const)) & _M32
        words.append(value ^ (value >> np.uint64(16)))
    return [words[2 * k] | (words[2 * k + 1] << _S32) for k in range(4)]


def _mul_hi(a: U64, b: np.uint64) -> U64:
    """The high 64 bits of the 128-bit product of uint64s."""
    a0, a1, b0, b1 = a & _M32, a >> _S32, b & _M32, b >> _S32
    p00, p01, p10, p11 = a0 * b0, a0 * b1, a1 * b0, a1 * b1
    mid = (p00 >> _S32) + (p01 & _M32) + (p10 & _M32)
    high: U64 = p11 + (p01 >> _S32) + (p10 >> _S32) + (mid >> _S32)
    return high


def _step(hi: U64, lo: U64, inc_hi: U64, inc_lo: U64) -> tuple[U64, U64]:
    """state = state * multiplier + inc (mod 2**128)."""
    new_hi = hi * _MUL_LO + lo * _MUL_HI + _mul_hi(lo, _MUL_LO)
    new_lo = lo * _MUL_LO
    out_lo = new_lo + inc_lo
    carry = (out_lo < new_lo).astype(np.uint64)
    return new_hi + inc_hi + carry, out_lo


def uniform_doubles(seed: int, indices: npt.ArrayLike, count: int) -> npt.NDArray[np.float64]:
    """The first ``count`` doubles ``Generator.random`` gives each board (len(indices), count):
    ``default_rng(SeedSequence(seed, spawn_key=(k,))).random(count)`` for every k."""
    keys = np.asarray(indices, dtype=np.uint64).reshape(-1)
    s_hi, s_lo, i_hi, i_lo = _state_words(_pool(seed, keys))
    with np.errstate(over="ignore"):
        inc_hi = (i_hi << np.uint64(1)) | (i_lo >> np.uint64(63))
        inc_lo = (i_lo << np.uint64(1)) | np.uint64(1)
        zero = np.zeros_like(keys)
        hi, lo = _step(zero, zero, inc_hi, inc_lo)
        lo_sum = lo + s_lo
        hi = hi + s_hi + (lo_sum < lo).astype(np.uint64)
        hi, lo = _step(hi, lo_sum, inc_hi, inc_lo)
        out = np.empty((len(keys), count))
        for k in range(count):
            hi, lo = _step(hi, lo, inc_hi, inc_lo)
            x, rot = hi ^ lo, hi >> np.uint64(58)
            word = (x >> rot) | (x << ((_S64 - rot) & np.uint64(63)))
            out[:, k] = (word >> _S11).astype(np.float64) * (1.0 / 9007199254740992.0)
    return out

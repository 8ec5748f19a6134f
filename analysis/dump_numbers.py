"""The numbers of a LAMMPS text dump's atom lines, parsed by a compiled
kernel (numba): a dump of 900 disks and 200 frames holds 1.6 million
numbers, which Python's float() or numpy's text readers take seconds to
read (analysis.trajectory.read_dump checks the layout and calls it)."""
from numba import njit


@njit(cache=True)
def _is_space(byte) -> bool:
    return byte == 32 or byte == 9 or byte == 13 or byte == 10


@njit(cache=True)
def parse_atoms(buf, ncols, out, hard):
    """The atom lines' numbers of every frame of a dump's bytes `buf` into
    out (frames, atoms, ncols), each frame's 9 header lines skipped.
    Decimal numbers as the decks write them (%.12g: a mantissa, then an
    exponent). A mantissa of at most 15 digits and a power of ten up to
    1e22 are exact in doubles, so their product or ratio is the correctly
    rounded value, as strtod's; any other number is left to the caller,
    its flat index into out and its first byte in a row of `hard` (as many
    as it holds). Returns (the index of a byte that is not part of such a
    number, or -1 when all were read; how many numbers were left)."""
    flat = out.reshape(-1)
    p, n, n_hard, k = 0, len(buf), 0, 0
    for f in range(out.shape[0]):
        skipped = 0
        while skipped < 9 and p < n:
            skipped += buf[p] == 10
            p += 1
        for _ in range(out.shape[1] * ncols):
            while p < n and _is_space(buf[p]):
                p += 1
            start = p
            sign = 1.0
            if p < n and (buf[p] == 45 or buf[p] == 43):
                sign = -1.0 if buf[p] == 45 else 1.0
                p += 1
            mant, digits, exp10, seen = 0, 0, 0, False
            while p < n and 48 <= buf[p] <= 57:
                if digits < 18:
                    mant = mant * 10 + (buf[p] - 48)
                    digits += mant > 0
                else:
                    exp10 += 1
                seen = True
                p += 1
            if p < n and buf[p] == 46:
                p += 1
                while p < n and 48 <= buf[p] <= 57:
                    if digits < 18:
                        mant = mant * 10 + (buf[p] - 48)
                        digits += mant > 0
                        exp10 -= 1
                    seen = True
                    p += 1
            if not seen:
                return start, n_hard
            if p < n and (buf[p] == 101 or buf[p] == 69):
                p += 1
                esign = 1
                if p < n and (buf[p] == 45 or buf[p] == 43):
                    esign = -1 if buf[p] == 45 else 1
                    p += 1
                e, eseen = 0, False
                while p < n and 48 <= buf[p] <= 57:
                    e = e * 10 + (buf[p] - 48)
                    eseen = True
                    p += 1
                if not eseen:
                    return start, n_hard
                exp10 += esign * e
            if p < n and not _is_space(buf[p]):
                return start, n_hard
            if digits <= 15 and 0 <= exp10 <= 22:
                flat[k] = sign * (mant * 10.0 ** exp10)
            elif digits <= 15 and -22 <= exp10 < 0:
                flat[k] = sign * (mant / 10.0 ** (-exp10))
            else:
                if n_hard < hard.shape[0]:
                    hard[n_hard, 0] = k
                    hard[n_hard, 1] = start
                n_hard += 1
            k += 1
        while p < n and buf[p] != 10:
            if not _is_space(buf[p]):
                return p, n_hard
            p += 1
        p += 1
    return -1, n_hard

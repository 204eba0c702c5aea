"""Exact rational matrices for chapter 7: the Loewner order, certified bounds of ``lambda_min``.

Matrices are tuples of rows of :class:`fractions.Fraction` (``QMat``), hashable and exact.  The
decisions a certificate needs are made without a tolerance:

* :func:`is_psd` -- ``A >= 0`` by an exact LDL^T factorisation (a zero pivot must have a zero
  column below it), so :func:`loewner_ge` decides ``A >= alpha I``;
* :func:`lambda_min_bounds` -- rationals ``lo <= lambda_min(A) <= hi``: ``lo`` is a float estimate
  rounded down and *verified* by :func:`loewner_ge`, ``hi`` the exact Rayleigh quotient of a
  rational vector (every Rayleigh quotient is ``>= lambda_min``);
* :func:`nullspace` -- an exact rational basis of ``N(A)``;
* :func:`cayley` -- a rational orthogonal matrix ``(I - K)(I + K)^{-1}`` from a skew ``K``;
* :func:`ldl_rows` -- ``A = sum_i d_i v_i v_i^T`` with rational ``d_i >= 0`` and ``v_i``, so a
  regressor with ``phi^T phi = A`` is ``rows sqrt(d_i) v_i^T``.

Arb matrices (weights such as ``(k+1)^(-1/2)`` are irrational) are handled by
:func:`arb_ge`, which decides ``A - alpha I > 0`` on balls (``None`` when undecidable).
"""

from __future__ import annotations

from collections.abc import Sequence
from fractions import Fraction
from typing import Any

import flint
import numpy as np

from oracles.numerics.backends import ArbBackend, UndecidableError, parse_exact

__all__ = [
    "QMat",
    "qmat",
    "qvec",
    "zeros",
    "eye",
    "add",
    "sub",
    "scale",
    "matmul",
    "transpose",
    "outer",
    "quad",
    "trace",
    "is_symmetric",
    "is_psd",
    "is_pd",
    "loewner_ge",
    "lambda_min_bounds",
    "nullspace",
    "cayley",
    "is_orthogonal",
    "ldl_rows",
    "to_float",
    "to_arb",
    "arb_ge",
    "mat_text",
    "short_rational_below",
]

QMat = tuple[tuple[Fraction, ...], ...]


def qmat(rows: Any) -> QMat:
    """An exact matrix from nested rows of exact numbers (ints, Fractions, decimal/rational strings)."""
    return tuple(tuple(parse_exact(x) for x in r) for r in rows)


def qvec(v: Any) -> tuple[Fraction, ...]:
    return tuple(parse_exact(x) for x in v)


def zeros(n: int) -> QMat:
    return tuple(tuple(Fraction(0) for _ in range(n)) for _ in range(n))


def eye(n: int) -> QMat:
    return tuple(tuple(Fraction(int(i == j)) for j in range(n)) for i in range(n))


def add(A: QMat, B: QMat) -> QMat:
    return tuple(tuple(a + b for a, b in zip(ra, rb)) for ra, rb in zip(A, B))


def sub(A: QMat, B: QMat) -> QMat:
    return tuple(tuple(a - b for a, b in zip(ra, rb)) for ra, rb in zip(A, B))


def scale(c: Fraction | int, A: QMat) -> QMat:
    c = Fraction(c)
    return tuple(tuple(c * a for a in r) for r in A)


def matmul(A: QMat, B: QMat) -> QMat:
    Bt = list(zip(*B))
    return tuple(tuple(sum((a * b for a, b in zip(r, c)), Fraction(0)) for c in Bt) for r in A)


def transpose(A: QMat) -> QMat:
    return tuple(tuple(c) for c in zip(*A))


def outer(v: Sequence[Fraction]) -> QMat:
    return tuple(tuple(a * b for b in v) for a in v)


def quad(A: QMat, x: Sequence[Fraction]) -> Fraction:
    """``x^T A x``."""
    return sum((x[i] * A[i][j] * x[j] for i in range(len(x)) for j in range(len(x))), Fraction(0))


def trace(A: QMat) -> Fraction:
    return sum((A[i][i] for i in range(len(A))), Fraction(0))


def is_symmetric(A: QMat) -> bool:
    n = len(A)
    return all(len(r) == n for r in A) and all(A[i][j] == A[j][i] for i in range(n) for j in range(i))


def is_psd(A: QMat) -> bool:
    """``A >= 0`` (symmetric ``A``), decided exactly by LDL^T with zero pivots."""
    M = [list(r) for r in A]
    n = len(M)
    for j in range(n):
        d = M[j][j]
        if d == 0:
            if any(M[i][j] != 0 for i in range(j + 1, n)):
                return False
            continue
        if d < 0:
            return False
        for i in range(j + 1, n):
            f = M[i][j] / d
            if f:
                for c in range(j + 1, n):
                    M[i][c] -= f * M[j][c]
    return True


def is_pd(A: QMat) -> bool:
    """``A > 0`` (symmetric ``A``), decided exactly by LDL^T with positive pivots."""
    M = [list(r) for r in A]
    n = len(M)
    for j in range(n):
        d = M[j][j]
        if d <= 0:
            return False
        for i in range(j + 1, n):
            f = M[i][j] / d
            if f:
                for c in range(j + 1, n):
                    M[i][c] -= f * M[j][c]
    return True


def loewner_ge(A: QMat, alpha: Fraction | int) -> bool:
    """``A >= alpha I`` exactly."""
    alpha = Fraction(alpha)
    return is_psd(tuple(tuple(a - (alpha if i == j else 0) for j, a in enumerate(r)) for i, r in enumerate(A)))


def to_float(A: QMat) -> np.ndarray:
    return np.array([[float(x) for x in r] for r in A], dtype=float)


def short_rational_below(x: float, bits: int = 40) -> Fraction:
    """A dyadic rational with ``bits`` significant bits, at most ``x``."""
    if x == 0:
        return Fraction(0)
    q = Fraction(x)
    m, e = np.frexp(x)
    den = Fraction(2) ** (bits - int(e))
    return Fraction(int(np.floor(q * den)), 1) / den


def lambda_min_bounds(A: QMat) -> tuple[Fraction, Fraction]:
    """Rationals ``lo <= lambda_min(A) <= hi``, both certified exactly (see the module docstring).

    ``lo`` is within about ``1e-9`` relative (or ``1e-300`` absolute) of the float estimate when
    that estimate verifies; otherwise it is lowered until :func:`loewner_ge` holds (0 at worst for
    a positive-semidefinite ``A``; a negative ``lo`` is returned for indefinite ``A``).
    """
    n = len(A)
    if n == 1:
        return A[0][0], A[0][0]
    F = to_float(A)
    w, V = np.linalg.eigh(0.5 * (F + F.T))
    est = float(w[0])
    x = [Fraction(float(v)).limit_denominator(2**40) for v in V[:, 0]]
    if all(v == 0 for v in x):
        x = [Fraction(int(i == 0)) for i in range(n)]
    hi = quad(A, x) / sum((v * v for v in x), Fraction(0))
    simple = Fraction(est).limit_denominator(10**6)  # an exact simple eigenvalue (1, 1/2, ...) verifies
    if simple <= hi and loewner_ge(A, simple):
        return simple, hi
    scale_ = max(abs(est), float(np.max(np.abs(F))) * 1e-15, 1e-300)
    gap = scale_ * 1e-9
    lo = short_rational_below(est - gap)
    for _ in range(60):
        if loewner_ge(A, lo):
            return min(lo, hi), hi
        gap *= 16
        lo = short_rational_below(est - gap)
    # fall back to a crude certified bound
    lo = Fraction(-1) * sum((abs(a) for r in A for a in r), Fraction(0))
    return lo, hi


def nullspace(A: QMat) -> list[tuple[Fraction, ...]]:
    """An exact rational basis of the null space of ``A`` (Gauss-Jordan)."""
    M = [list(r) for r in A]
    r_, c_ = len(M), (len(M[0]) if M else 0)
    piv: list[int] = []
    top = 0
    for j in range(c_):
        i = next((i for i in range(top, r_) if M[i][j] != 0), None)
        if i is None:
            continue
        M[top], M[i] = M[i], M[top]
        pv = M[top][j]
        M[top] = [x / pv for x in M[top]]
        for t in range(r_):
            if t != top and M[t][j] != 0:
                f = M[t][j]
                M[t] = [a - f * b for a, b in zip(M[t], M[top])]
        piv.append(j)
        top += 1
        if top == r_:
            break
    free = [j for j in range(c_) if j not in piv]
    basis = []
    for fj in free:
        v = [Fraction(0)] * c_
        v[fj] = Fraction(1)
        for row, pj in enumerate(piv):
            v[pj] = -M[row][fj]
        # clear denominators for readability
        den = 1
        for x in v:
            den = den * x.denominator // _gcd(den, x.denominator)
        v = [x * den for x in v]
        g = 0
        for x in v:
            g = _gcd(g, abs(x.numerator))
        if g > 1:
            v = [x / g for x in v]
        basis.append(tuple(v))
    return basis


def _gcd(a: int, b: int) -> int:
    while b:
        a, b = b, a % b
    return abs(a)


def cayley(skew: Sequence[int | Fraction], n: int) -> QMat:
    """The rational orthogonal matrix ``(I - K)(I + K)^{-1}``, ``K`` skew with upper triangle
    ``skew`` (row by row)."""
    K = [[Fraction(0)] * n for _ in range(n)]
    it = iter(skew)
    for i in range(n):
        for j in range(i + 1, n):
            v = Fraction(next(it))
            K[i][j], K[j][i] = v, -v
    Id = flint.fmpq_mat([[int(i == j) for j in range(n)] for i in range(n)])
    Km = flint.fmpq_mat([[flint.fmpq(x.numerator, x.denominator) for x in r] for r in K])
    Q = (Id - Km) * (Id + Km).inv()
    return tuple(tuple(Fraction(int(Q[i, j].p), int(Q[i, j].q)) for j in range(n)) for i in range(n))


def is_orthogonal(R: QMat) -> bool:
    return matmul(transpose(R), R) == eye(len(R))


def ldl_rows(A: QMat) -> list[tuple[Fraction, tuple[Fraction, ...]]]:
    """``A = sum_i d_i v_i v_i^T`` with ``d_i > 0`` (exact LDL^T of a positive-semidefinite ``A``)."""
    n = len(A)
    M = [list(r) for r in A]
    out = []
    for j in range(n):
        d = M[j][j]
        if d == 0:
            continue
        v = [Fraction(0)] * n
        for i in range(j, n):
            v[i] = M[i][j] / d
        out.append((d, tuple(v)))
        for i in range(j, n):
            for c in range(j, n):
                M[i][c] -= d * v[i] * v[c]
    return out


def to_arb(A: Any) -> flint.arb_mat:
    """An ``arb_mat`` (exact entries) from a ``QMat``; an ``arb_mat`` is returned as is."""
    if isinstance(A, flint.arb_mat):
        return A
    return flint.arb_mat([[flint.arb(flint.fmpq(x.numerator, x.denominator)) for x in r] for r in A])


def arb_ge(A: Any, alpha: Fraction | int, *, prec: int = 128) -> bool | None:
    """Whether ``A - alpha I`` is positive definite, decided on Arb balls (``None`` if undecidable).

    For an exact ``QMat`` use :func:`loewner_ge` (which also decides the semidefinite boundary)."""
    b = ArbBackend(prec=prec)
    with b.scope():
        M = to_arb(A)
        n = M.nrows()
        a = b.num(Fraction(alpha))
        rows = [[M[i, j] - (a if i == j else 0) for j in range(n)] for i in range(n)]
        try:
            return b.is_positive_definite(b.matrix(rows))
        except UndecidableError:
            return None


def mat_text(A: QMat) -> list[list[str]]:
    """JSON form of an exact matrix: rational strings."""
    return [[(str(x.numerator) if x.denominator == 1 else f"{x.numerator}/{x.denominator}") for x in r] for r in A]

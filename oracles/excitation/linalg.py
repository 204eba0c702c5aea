"""Exact rational matrices for chapter 7: the toolkit's hashable matrices over the exact layer.

Matrices are tuples of rows of :class:`fractions.Fraction` (``QMat``), hashable and exact.  The
decisions a certificate needs are made without a tolerance by the exact layer
(:mod:`oracles.numerics.exact`), whose functions this module re-exports under the toolkit's names:

* :func:`is_psd`, :func:`is_pd`, :func:`loewner_ge` -- ``A >= 0``, ``A > 0``, ``A >= alpha I``
  exactly (``qmat`` is :func:`oracles.numerics.exact.qrows`);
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

import numpy as np

from oracles.numerics import exact
from oracles.numerics.exact import (
    QMat,
    arb_ge,
    is_pd,
    is_psd,
    is_symmetric,
    lambda_min_bounds,
    loewner_ge,
    parse_exact,
    qrows,
    short_rational_below,
    to_arb,
)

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

#: An exact matrix (a :data:`QMat`) from nested rows of exact numbers, or from an ``fmpq_mat``.
qmat = qrows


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


def to_float(A: QMat) -> np.ndarray:
    return np.array([[float(x) for x in r] for r in A], dtype=float)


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
    return qrows(exact.cayley(skew, n))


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


def mat_text(A: QMat) -> list[list[str]]:
    """JSON form of an exact matrix: rational strings."""
    return [[(str(x.numerator) if x.denominator == 1 else f"{x.numerator}/{x.denominator}") for x in r] for r in A]

"""Number backends: one small interface, three number systems (after mpmath's contexts).

A reference algorithm is written once against a :class:`~oracles.numerics.interface.Backend`
object passed as an argument (never a global; the interface, its conversions and its decisions
are described in :mod:`oracles.numerics.interface`) and runs unchanged in

* :class:`MpmathBackend` -- mpmath floating point with ``digits`` decimal digits (a private
  ``MPContext``, so the global ``mpmath.mp`` is never touched);
* :class:`ArbBackend` -- Arb midpoint-radius balls via python-flint: every number is an
  enclosure of the exact result, so the output radius certifies the result
  (:mod:`oracles.numerics.arb`, with :func:`certify`, which reruns a computation at increasing
  precision until its outputs are certified);
* :class:`ExactBackend` -- exact rationals (flint ``fmpq``): no rounding at all.

:func:`backend` and :func:`resolve` give a backend by name.  This module is the one to import
from: it re-exports the interface, the errors, the Arb backend and :func:`certify`.
"""

from __future__ import annotations

import math
from fractions import Fraction
from typing import Any

import flint
import mpmath

from oracles.numerics.arb import ArbBackend, Certified, PrecisionNotReached, certify
from oracles.numerics.exact import RATIONAL, mpf_fraction, parse_exact, to_fmpq
from oracles.numerics.interface import (
    Backend,
    FlintBackend,
    SingularError,
    UndecidableError,
    as_rows,
    is_float,
    is_native,
)

__all__ = [
    "Backend",
    "MpmathBackend",
    "ArbBackend",
    "ExactBackend",
    "backend",
    "resolve",
    "certify",
    "Certified",
    "PrecisionNotReached",
    "SingularError",
    "UndecidableError",
    "is_native",
]


class MpmathBackend(Backend):
    """mpmath floating point at ``digits`` decimal digits (default 50) in a private context.

    Not rigorous: comparisons are decided on the rounded values, and :meth:`rank_factor` treats a
    pivot as zero when it is below ``10**(-0.8 * digits)`` times the largest entry.
    """

    name = "mpmath"

    def __init__(self, digits: int = 50):
        self.digits = int(digits)
        self.ctx = mpmath.MPContext()
        self.ctx.dps = self.digits
        self.prec = int(self.ctx.prec)
        self._mpf = self.ctx.mpf
        self._rank_tol = self.ctx.mpf(10) ** (-int(0.8 * self.digits))

    def num(self, x: Any) -> Any:
        if isinstance(x, self._mpf):
            return x
        if is_float(x) or (isinstance(x, int) and not isinstance(x, bool)):
            parse_exact(x)  # rejects inf/nan and bools
            return self._mpf(float(x) if is_float(x) else x)  # a float converts exactly at >= 53 bits
        if isinstance(x, str) and not RATIONAL.match(x):
            parse_exact(x)  # validates the syntax
            return self._mpf(x.strip())
        q = parse_exact(x)
        return self._mpf(q.numerator) / q.denominator

    def sqrt(self, x: Any) -> Any:
        return self.ctx.sqrt(x)

    def pow(self, x: Any, a: Any) -> Any:
        return self.ctx.power(x, self.num(a))

    def to_float(self, x: Any) -> float:
        return float(x)

    def to_fraction(self, x: Any) -> Fraction:
        return mpf_fraction(self.num(x))

    def is_positive(self, x: Any) -> bool:
        return bool(x > 0)

    def is_zero(self, x: Any) -> bool:
        return bool(x == 0)

    def _zero_for_rank(self, x: Any, M: list[list[Any]]) -> bool:
        scale = max((abs(v) for row in M for v in row), default=self._mpf(0))
        return bool(abs(x) <= self._rank_tol * scale)

    def matrix(self, rows: Any) -> Any:
        r = as_rows(rows)
        if not r:
            return self.ctx.zeros(0, 0)
        return self.ctx.matrix([[self.num(x) for x in row] for row in r])

    def from_floats(self, rows: list[list[float]]) -> Any:
        return self.ctx.matrix(rows)  # a float converts exactly at >= 53 bits

    def eye(self, n: int) -> Any:
        return self.ctx.eye(n)

    def zeros(self, r: int, c: int) -> Any:
        return self.ctx.zeros(r, c) if r and c else self.ctx.matrix(r, c)

    def shape(self, A: Any) -> tuple[int, int]:
        return (A.rows, A.cols)

    def entry(self, A: Any, i: int, j: int) -> Any:
        return A[i, j]

    def T(self, A: Any) -> Any:
        return A.T

    def solve(self, A: Any, B: Any) -> Any:
        try:
            return self.ctx.lu_solve(A, B)
        except ZeroDivisionError as exc:
            raise SingularError(str(exc)) from None

    def inv(self, A: Any) -> Any:
        try:
            return self.ctx.inverse(A)
        except ZeroDivisionError as exc:
            raise SingularError(str(exc)) from None

    def lambda_max(self, A: Any) -> Any:
        return max(self.ctx.eigsy(A, eigvals_only=True))

    def decimal(self, x: Any, digits: int = 40) -> str:
        return self.ctx.nstr(x, digits, min_fixed=-1, max_fixed=0)

    def __repr__(self) -> str:
        return f"MpmathBackend(digits={self.digits})"


class ExactBackend(FlintBackend):
    """Exact rational arithmetic (flint ``fmpq``).  ``sqrt`` is available only for perfect squares."""

    name = "exact"
    rigorous = True
    exact = True
    mat_type = flint.fmpq_mat

    def __init__(self, digits: int | None = None):
        self.digits = None

    def num(self, x: Any) -> Any:
        return to_fmpq(x)

    def sqrt(self, x: Any) -> Any:
        p, q = int(x.p), int(x.q)
        rp, rq = math.isqrt(p) if p >= 0 else -1, math.isqrt(q)
        if p < 0 or rp * rp != p or rq * rq != q:
            raise ArithmeticError(f"sqrt({x}) is irrational; use the arb or mpmath backend")
        return flint.fmpq(rp, rq)

    def pow(self, x: Any, a: Any) -> Any:
        q = parse_exact(a)
        if q.denominator == 1 and q.numerator >= 0:
            return x ** int(q.numerator)
        if q.denominator == 2 and q.numerator >= 0:
            return self.sqrt(x) ** int(q.numerator)
        raise ArithmeticError(f"{x} ** {a} is not rational in general; use the arb or mpmath backend")

    def to_float(self, x: Any) -> float:
        return float(parse_exact(x))

    def to_fraction(self, x: Any) -> Fraction:
        return parse_exact(x)

    def is_positive(self, x: Any) -> bool:
        return bool(x > 0)

    def is_zero(self, x: Any) -> bool:
        return bool(x == 0)

    def lambda_max(self, A: Any) -> Any:
        """Largest eigenvalue of a symmetric positive-semidefinite matrix of rank <= 1 (its trace).

        Of higher rank it is algebraic, not rational in general: :class:`ArithmeticError`.
        """
        if A.rank() <= 1:
            return max(sum((A[i, i] for i in range(A.nrows())), flint.fmpq(0)), flint.fmpq(0))
        raise ArithmeticError("lambda_max of a rank >= 2 matrix is irrational in general; use arb or mpmath")

    def decimal(self, x: Any, digits: int = 40) -> str:
        return str(parse_exact(x))

    def __repr__(self) -> str:
        return "ExactBackend()"


def backend(name: str = "arb", digits: int | None = 50) -> Backend:
    """Backend by name: ``"mpmath"``, ``"arb"`` or ``"exact"`` (``digits`` ignored for exact)."""
    if name == "mpmath":
        return MpmathBackend(digits or 50)
    if name == "arb":
        return ArbBackend(digits or 50)
    if name == "exact":
        return ExactBackend()
    raise ValueError(f'backend: expected "mpmath", "arb" or "exact", found {name!r}')


def resolve(b: str | Backend, digits: int | None = 50) -> Backend:
    """A :class:`Backend` from a name (with ``digits``) or an instance (returned as is)."""
    if isinstance(b, Backend):
        return b
    if isinstance(b, str):
        return backend(b, digits)
    raise ValueError(f'backend: expected "mpmath", "arb", "exact" or a Backend, found {b!r}')

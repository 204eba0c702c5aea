"""Number backends: one small interface, three number systems (after mpmath's contexts).

A reference algorithm is written once against a :class:`Backend` object passed as an argument
(never a global) and runs unchanged in

* :class:`MpmathBackend` -- mpmath floating point with ``digits`` decimal digits (a private
  ``MPContext``, so the global ``mpmath.mp`` is never touched);
* :class:`ArbBackend` -- Arb midpoint-radius balls via python-flint: every number is an
  enclosure of the exact result, so the output radius certifies the result;
* :class:`ExactBackend` -- exact rationals (flint ``fmpq``): no rounding at all.

Conversions
-----------
``num(x)`` accepts ints, floats, :class:`fractions.Fraction`, flint ``fmpq``/``fmpz``, mpmath
``mpf``, exact Arb balls, decimal strings (``"0.1"``, ``"1e-3"``) and rational strings
(``"1/3"``); strings are parsed by a regular grammar, never ``eval``-ed.  A float converts
*exactly* (its binary value) in every backend; a decimal string or a non-dyadic rational is exact
in :class:`ExactBackend`, an enclosing ball in :class:`ArbBackend` and rounded to the working
precision in :class:`MpmathBackend`.  NaN and infinities are rejected with :class:`ValueError`.

Matrices
--------
Matrices are backend-native (``mpmath`` matrix, ``arb_mat``, ``fmpq_mat``); algorithms combine
them only through the backend's methods (:meth:`Backend.mul`, :meth:`Backend.add`, ...), and
scalars through Python operators, which all three scalar types support.

Decisions
---------
A comparison of balls that overlap cannot be decided: :meth:`Backend.is_positive`,
:meth:`Backend.is_zero` and everything built on them (:meth:`Backend.is_positive_definite`,
:meth:`Backend.pinv`) raise :class:`UndecidableError` rather than guess, so :func:`certify` can
retry at a higher precision.  Continuous functions of balls (``min``, ``max``, ``abs``) are
enclosed without deciding anything.

Precision
---------
:class:`ArbBackend` sets the flint working precision only inside ``with backend.scope():``, and
:func:`certify` reruns a computation at increasing precision until every requested output has a
relative radius below a target, or reports (:class:`PrecisionNotReached`) that it could not be
reached.
"""

from __future__ import annotations

import contextlib
import math
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

import flint
import mpmath
import numpy as np

from oracles.numerics.exact import RATIONAL, UndecidableError, eigenvalue_balls, mpf_fraction, parse_exact, to_fmpq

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


def is_native(x: Any) -> bool:
    """Whether ``x`` is a backend-native matrix (an ``arb_mat``, ``fmpq_mat`` or mpmath matrix)."""
    return isinstance(x, flint.arb_mat | flint.fmpq_mat | mpmath.matrices.matrices._matrix)


class SingularError(ArithmeticError):
    """A matrix to be inverted is singular (or, for balls, not certifiably nonsingular)."""


class PrecisionNotReached(ArithmeticError):
    """:func:`certify` could not reach the target relative radius within the precision cap.

    Attributes
    ----------
    target, achieved : float
        Requested and best achieved relative radius (``inf`` if every attempt failed).
    prec : int
        The precision cap (bits) of the last attempt.
    reason : str
        Why the last attempt failed: the worst output, or the undecidable comparison / the matrix
        that could not be certified nonsingular.
    attempts : list of (int, float)
        Every precision tried with the relative radius it achieved.
    """

    def __init__(
        self, target: float, achieved: float, prec: int, reason: str = "", attempts: list | None = None
    ) -> None:
        self.target, self.achieved, self.prec, self.reason = target, achieved, prec, reason
        self.attempts = list(attempts or [])
        msg = f"relative radius {achieved:.3g} > target {target:.3g} at the cap of {prec} bits"
        if reason:
            msg += f" ({reason})"
        super().__init__(msg)


_MPF = mpmath.ctx_mp_python._mpf  # base class of every context's mpf


def _is_float(x: Any) -> bool:
    return isinstance(x, float | np.floating) and not isinstance(x, bool)


class Backend:
    """The interface a reference algorithm uses.  Subclasses fill in the number system.

    Scalars are combined with Python operators (``+ - * /`` and comparisons with plain numbers
    that are exact in the backend); everything else goes through the methods below.
    """

    name: str = "abstract"
    #: Whether results carry a rigorous enclosure (Arb) or are exact (rationals).
    rigorous: bool = False
    exact: bool = False
    #: Working precision in bits (``None`` for exact arithmetic).
    prec: int | None = None

    # scalars -------------------------------------------------------------------------
    def num(self, x: Any) -> Any:
        """A backend number from an int, float, rational, decimal/rational string or number."""
        raise NotImplementedError

    def sqrt(self, x: Any) -> Any:
        raise NotImplementedError

    def to_float(self, x: Any) -> float:
        """Nearest float64 (ball midpoint)."""
        raise NotImplementedError

    def to_fraction(self, x: Any) -> Fraction:
        """Exact rational value (the midpoint for balls)."""
        raise NotImplementedError

    def is_positive(self, x: Any) -> bool:
        """``x > 0`` decided rigorously; :class:`UndecidableError` for a ball straddling 0."""
        raise NotImplementedError

    def is_zero(self, x: Any) -> bool:
        """``x == 0`` decided; a ball that contains 0 but is not exactly 0 is undecidable."""
        raise NotImplementedError

    def less(self, x: Any, y: Any) -> bool:
        """``x < y`` (decided, or :class:`UndecidableError`)."""
        return self.is_positive(y - x)

    def less_equal(self, x: Any, y: Any) -> bool:
        """``x <= y`` (decided, or :class:`UndecidableError`)."""
        return not self.is_positive(x - y)

    def div(self, x: Any, y: Any) -> Any:
        """``x / y``; :class:`SingularError` when ``y`` is (not certifiably non-) zero."""
        if self.is_zero_or_undecided(y):
            raise SingularError(f"division by {self.show(y)} (not certifiably nonzero{self._at()})")
        return x / y

    def show(self, x: Any) -> str:
        """Short human-readable form of a scalar (with its radius for balls)."""
        return self.decimal(x, 10)

    def _at(self) -> str:
        return "" if self.prec is None else f" at {self.prec} bits"

    def is_zero_or_undecided(self, x: Any) -> bool:
        try:
            return self.is_zero(x)
        except UndecidableError:
            return True

    def abs(self, x: Any) -> Any:
        return abs(x)

    def min(self, x: Any, y: Any) -> Any:
        """``min(x, y)`` (an enclosure for balls, without deciding the comparison)."""
        return x if self.less_equal(x, y) else y

    def max(self, x: Any, y: Any) -> Any:
        return y if self.less_equal(x, y) else x

    def pow(self, x: Any, a: Any) -> Any:
        """``x ** a`` for ``x >= 0``."""
        raise NotImplementedError

    def rad(self, x: Any) -> float:
        """Absolute radius of a scalar as a float (0 for exact and mpmath numbers)."""
        return 0.0

    def rel_radius(self, x: Any) -> float:
        """Relative radius of a scalar or of the worst matrix entry (0 for exact/mpmath numbers).

        ``inf`` for a ball that contains zero without being exactly zero, or that is not finite.
        """
        return 0.0

    def decimal(self, x: Any, digits: int = 40) -> str:
        """A decimal string for a scalar (midpoint for balls)."""
        raise NotImplementedError

    # matrices ------------------------------------------------------------------------
    def matrix(self, rows: Any) -> Any:
        """Matrix from a 2-D array-like of numbers (each converted by :meth:`num`)."""
        raise NotImplementedError

    def from_floats(self, rows: list[list[float]]) -> Any:
        """Matrix from finite Python floats (exact); a fast path for data already checked finite."""
        return self.matrix(rows)

    def column(self, v: Any) -> Any:
        """``(n, 1)`` column from a 1-D array-like."""
        return self.matrix([[x] for x in _flat(v)])

    def row(self, v: Any) -> Any:
        """``(1, n)`` row from a 1-D array-like."""
        return self.matrix([list(_flat(v))])

    def eye(self, n: int) -> Any:
        raise NotImplementedError

    def zeros(self, r: int, c: int) -> Any:
        raise NotImplementedError

    def shape(self, A: Any) -> tuple[int, int]:
        raise NotImplementedError

    def entry(self, A: Any, i: int, j: int) -> Any:
        raise NotImplementedError

    def mul(self, A: Any, B: Any) -> Any:
        """Matrix product."""
        return A * B

    def add(self, A: Any, B: Any) -> Any:
        return A + B

    def sub(self, A: Any, B: Any) -> Any:
        return A - B

    def scale(self, c: Any, A: Any) -> Any:
        """Scalar times matrix (``c`` converted by :meth:`num`)."""
        return self.num(c) * A

    def smul(self, c: Any, A: Any) -> Any:
        """Backend scalar times matrix, no conversion (the hot path of the algorithms)."""
        return c * A

    def T(self, A: Any) -> Any:
        raise NotImplementedError

    def sym(self, A: Any) -> Any:
        """``(A + A^T) / 2``: exact for rationals, and for balls an enclosure of every symmetric
        matrix that ``A`` encloses (the symmetric part of a symmetric matrix is itself)."""
        return self.scale(Fraction(1, 2), self.add(A, self.T(A)))

    def solve(self, A: Any, B: Any) -> Any:
        """``A^{-1} B``; :class:`SingularError` if ``A`` is (not certifiably) nonsingular."""
        raise NotImplementedError

    def inv(self, A: Any) -> Any:
        return self.solve(A, self.eye(self.shape(A)[0]))

    def rows(self, A: Any) -> list[list[Any]]:
        r, c = self.shape(A)
        return [[self.entry(A, i, j) for j in range(c)] for i in range(r)]

    def vector(self, A: Any) -> tuple[Any, ...]:
        """Entries of a column (or row) matrix as a tuple of backend numbers."""
        r, c = self.shape(A)
        if c == 1:
            return tuple(self.entry(A, i, 0) for i in range(r))
        if r == 1:
            return tuple(self.entry(A, 0, j) for j in range(c))
        raise ValueError(f"not a vector: shape {(r, c)}")

    def to_numpy(self, A: Any) -> np.ndarray:
        """Float64 array of a matrix (ball midpoints, rationals rounded to nearest)."""
        return np.array([[self.to_float(x) for x in row] for row in self.rows(A)], dtype=float)

    def rad_numpy(self, A: Any) -> np.ndarray:
        """Absolute radii of a matrix's entries (zeros outside Arb)."""
        r, c = self.shape(A)
        return np.zeros((r, c))

    def is_positive_definite(self, A: Any) -> bool:
        """Whether a symmetric matrix is positive definite, decided by an LDL^T factorisation.

        Every pivot is decided by :meth:`is_positive` (so :class:`UndecidableError` for a ball
        matrix too close to the boundary of the cone).
        """
        M = self.rows(A)
        n = len(M)
        for j in range(n):
            d = M[j][j]
            if not self.is_positive(d):
                return False
            for i in range(j + 1, n):
                f = M[i][j] / d
                for c in range(j + 1, n):
                    M[i][c] = M[i][c] - f * M[j][c]
        return True

    def is_positive_semidefinite(self, A: Any) -> bool:
        """Whether a symmetric matrix is positive semidefinite (LDL^T with exact zero pivots).

        A zero pivot must be decided exactly (:meth:`is_zero`); with its row then zero the
        factorisation continues, otherwise the matrix is indefinite.
        """
        M = self.rows(A)
        n = len(M)
        for j in range(n):
            d = M[j][j]
            if self.is_zero(d):
                if any(not self.is_zero(M[i][j]) for i in range(j + 1, n)):
                    return False
                continue
            if not self.is_positive(d):
                return False
            for i in range(j + 1, n):
                f = M[i][j] / d
                for c in range(j + 1, n):
                    M[i][c] = M[i][c] - f * M[j][c]
        return True

    def rank_factor(self, A: Any) -> tuple[list[int], Any]:
        """Pivot columns and ``G`` with ``A = A[:, pivots] G`` (Gauss-Jordan, rank decided).

        ``G`` is the nonzero part of the reduced row-echelon form, ``(rank, c)``.  Every zero test
        is :meth:`is_zero`; a pivot is chosen among the entries certifiably nonzero (largest
        magnitude), so balls that merely contain zero make the rank undecidable.
        """
        M = self.rows(A)
        r, c = len(M), (len(M[0]) if M else 0)
        pivots: list[int] = []
        top = 0
        for j in range(c):
            if top == r:
                break
            cand = []
            for i in range(top, r):
                if not self._zero_for_rank(M[i][j], M):
                    cand.append(i)
            if not cand:
                continue
            i = max(cand, key=lambda t: abs(self.to_float(M[t][j])))
            M[top], M[i] = M[i], M[top]
            piv = M[top][j]
            M[top] = [x / piv for x in M[top]]
            for t in range(r):
                if t != top:
                    f = M[t][j]
                    M[t] = [a - f * b for a, b in zip(M[t], M[top])]
            pivots.append(j)
            top += 1
        G = self.matrix(M[: len(pivots)]) if pivots else self.zeros(0, c)
        return pivots, G

    def _zero_for_rank(self, x: Any, M: list[list[Any]]) -> bool:
        return self.is_zero(x)

    def pinv(self, A: Any, pivots: Sequence[int] | None = None) -> tuple[Any, int]:
        """Moore-Penrose pseudo-inverse ``A^+`` and the rank of ``A``.

        ``A^{-1}`` when ``A`` is square and (certifiably) nonsingular; otherwise the full-rank
        factorisation ``A = F G`` (``F = A[:, pivots]``) gives
        ``A^+ = G^T (G G^T)^{-1} (F^T F)^{-1} F^T``, exact in rationals.  The pivot columns come from
        :meth:`rank_factor` unless given: a caller that knows the rank exactly (e.g. from exact
        input data) passes them, and only nonsingular ``r x r`` systems are then solved, which Arb
        certifies.
        """
        r, c = self.shape(A)
        if r == c and (pivots is None or len(pivots) == r):
            try:
                return self.inv(A), r
            except SingularError:
                if pivots is not None:
                    raise
        if pivots is None:
            pivots, G = self.rank_factor(A)
        else:
            G = None
        rank = len(pivots)
        if rank == 0:
            return self.zeros(c, r), 0
        F = self.matrix([[self.entry(A, i, j) for j in pivots] for i in range(r)])
        FtF = self.mul(self.T(F), F)
        if G is None:
            G = self.solve(FtF, self.mul(self.T(F), A))
        GGt = self.mul(G, self.T(G))
        Ap = self.mul(self.T(G), self.solve(GGt, self.solve(FtF, self.T(F))))
        return Ap, rank

    def is_nonsingular(self, A: Any) -> bool:
        """Whether a square matrix is nonsingular, decided.

        An exactly known matrix (rationals, or balls of radius 0) is decided by its exact
        determinant; a ball matrix that is not certifiably nonsingular but not exact raises
        :class:`UndecidableError`.
        """
        try:
            self.inv(A)
            return True
        except SingularError:
            pass
        try:
            Q = flint.fmpq_mat([[to_fmpq(x) for x in row] for row in self.rows(A)])
        except ValueError:
            raise UndecidableError(f"whether a ball matrix is singular is undecidable{self._at()}") from None
        if Q.det() == 0:
            return False
        if self.rigorous:
            raise UndecidableError(f"a nonsingular matrix is not certifiably nonsingular{self._at()}")
        return True

    def lambda_max(self, A: Any) -> Any:
        """Largest eigenvalue of a symmetric matrix."""
        raise NotImplementedError

    def eigh_mp(self, A: Any, extra_digits: int = 20) -> tuple[list[Any], Any, Any]:
        """Symmetric eigen-decomposition of ``A`` (midpoints) with mpmath, *not* rigorous.

        Returns ``(eigenvalues ascending, U, ctx)`` as mpmath numbers of a private context at this
        backend's precision plus ``extra_digits``.  Used for rules (VDF, VRDF) defined by an
        eigenbasis; callers convert what they build from it back with :meth:`num`.
        """
        ctx = mpmath.MPContext()
        ctx.dps = self.mp_digits() + extra_digits
        M = ctx.matrix(
            [
                [ctx.mpf(self.to_fraction(x).numerator) / self.to_fraction(x).denominator for x in row]
                for row in self.rows(A)
            ]
        )
        E, Q = ctx.eigsy(M)
        order = sorted(range(len(E)), key=lambda i: E[i])
        Es = [E[i] for i in order]
        U = ctx.matrix(M.rows, M.cols)
        for jj, i in enumerate(order):
            for r in range(M.rows):
                U[r, jj] = Q[r, i]
        return Es, U, ctx

    def mp_digits(self) -> int:
        """Decimal digits of this backend's working precision (60 for exact arithmetic)."""
        return 60 if self.prec is None else int(self.prec * math.log10(2)) + 1

    @contextlib.contextmanager
    def scope(self) -> Iterator[Backend]:
        """Block inside which this backend's working precision is in force."""
        yield self

    def __repr__(self) -> str:
        p = "" if self.prec is None else f"prec={self.prec}"
        return f"{type(self).__name__}({p})"


def _flat(v: Any) -> list[Any]:
    if isinstance(v, np.ndarray):
        return [x for x in v.reshape(-1).tolist()]
    if isinstance(v, str) or not hasattr(v, "__iter__"):
        return [v]
    out: list[Any] = []
    for x in v:
        if isinstance(x, list | tuple | np.ndarray):
            out.extend(_flat(x))
        else:
            out.append(x)
    return out


def _rows_of(rows: Any) -> list[list[Any]]:
    if isinstance(rows, np.ndarray):
        if rows.ndim != 2:
            raise ValueError(f"matrix needs a 2-D array, got shape {rows.shape}")
        return rows.tolist()
    out = [list(r) for r in rows]
    if out and any(len(r) != len(out[0]) for r in out):
        raise ValueError("matrix rows have different lengths")
    return out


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
        if _is_float(x) or (isinstance(x, int) and not isinstance(x, bool)):
            parse_exact(x)  # rejects inf/nan and bools
            return self._mpf(float(x) if _is_float(x) else x)  # a float converts exactly at >= 53 bits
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
        r = _rows_of(rows)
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


_ARB_ZERO = flint.arb(0)


class ArbBackend(Backend):
    """Arb balls at ``prec`` bits (or ``digits`` decimal digits) via python-flint.

    Every arithmetic result encloses the exact result of the same operations on the exact inputs.
    Use inside ``with backend.scope():`` -- flint's precision is a process-wide setting, and the
    scope sets and restores it.  ``digits`` decimal digits give
    ``ceil(digits * log2(10)) + 10`` bits (10 guard bits).
    """

    name = "arb"
    rigorous = True

    def __init__(self, digits: int | None = 50, *, prec: int | None = None):
        if prec is None:
            prec = int(math.ceil((digits or 50) * math.log2(10))) + 10  # 10 guard bits
        self.prec = int(prec)
        self.digits = int(self.prec * math.log10(2))

    @contextlib.contextmanager
    def scope(self) -> Iterator[ArbBackend]:
        with flint.ctx.workprec(self.prec):
            yield self

    def num(self, x: Any) -> Any:
        if isinstance(x, flint.arb):
            if not x.is_finite():
                raise ValueError(f"not a finite number: {x!r}")
            return x
        if _is_float(x):
            parse_exact(x)  # rejects inf/nan
            return flint.arb(float(x))  # exact: a double fits any precision
        if isinstance(x, int) and not isinstance(x, bool):
            return flint.arb(flint.fmpz(x))  # exact up to prec bits, else an enclosing ball
        if isinstance(x, str) and not RATIONAL.match(x):
            parse_exact(x)  # validates the syntax
            return flint.arb(x.strip())
        if isinstance(x, _MPF):
            q = parse_exact(x)
            return flint.arb(flint.fmpz(q.numerator)) / flint.fmpz(q.denominator)
        q = parse_exact(x)
        if q.denominator == 1:
            return flint.arb(flint.fmpz(q.numerator))
        return flint.arb(flint.fmpq(q.numerator, q.denominator))

    def sqrt(self, x: Any) -> Any:
        if x < 0:
            raise ArithmeticError(f"sqrt of the negative number {x.str(5)}")
        return x.sqrt() if x > 0 else x.nonnegative_part().sqrt()

    def pow(self, x: Any, a: Any) -> Any:
        return x.nonnegative_part() ** self.num(a)

    def to_float(self, x: Any) -> float:
        return float(x.mid())

    def to_fraction(self, x: Any) -> Fraction:
        return mpf_fraction(x.mid())

    def is_positive(self, x: Any) -> bool:
        if x > 0:
            return True
        if x <= 0:
            return False
        raise UndecidableError(f"sign of {x.str(5)} undecidable at {self.prec} bits")

    def is_zero(self, x: Any) -> bool:
        if x.is_zero():
            return True
        if not x.contains(0):
            return False
        raise UndecidableError(f"whether {x.str(5)} is zero is undecidable at {self.prec} bits")

    def abs(self, x: Any) -> Any:
        return abs(x)

    def min(self, x: Any, y: Any) -> Any:
        if x <= y:
            return x
        if y <= x:
            return y
        return x.min(y)  # enclosure of min over the two balls

    def max(self, x: Any, y: Any) -> Any:
        if x >= y:
            return x
        if y >= x:
            return y
        return x.max(y)

    def rad(self, x: Any) -> float:
        return float(x.rad())

    def show(self, x: Any) -> str:
        return x.str(8)

    def div(self, x: Any, y: Any) -> Any:
        if y > _ARB_ZERO or y < _ARB_ZERO:
            return x / y
        raise SingularError(f"division by {self.show(y)} (not certifiably nonzero{self._at()})")

    def encloses(self, x: Any, q: Any) -> bool:
        """Whether the ball ``x`` contains the exact number ``q`` (decided in exact rationals).

        (``arb.contains(fmpq)`` first rounds ``q`` to a ball at the working precision, which can
        fail for a ball narrower than that rounding.)
        """
        mid, rad = mpf_fraction(x.mid().mid()), mpf_fraction(x.rad().mid())
        return abs(parse_exact(q) - mid) <= rad

    def rel_radius(self, x: Any) -> float:
        if hasattr(x, "nrows"):
            worst = 0.0
            for i in range(x.nrows()):
                for j in range(x.ncols()):
                    worst = max(worst, self.rel_radius(x[i, j]))
            return worst
        if not x.is_finite():
            return math.inf
        rad = float(x.rad())
        if rad == 0.0:
            return 0.0
        mag = abs(float(x.mid()))
        if mag == 0.0 or x.contains(0):
            return math.inf
        r = rad / mag
        return r if math.isfinite(r) else math.inf

    def decimal(self, x: Any, digits: int = 40) -> str:
        return x.mid().str(digits, radius=False)

    def matrix(self, rows: Any) -> Any:
        r = _rows_of(rows)
        if not r:
            return flint.arb_mat(0, 0)
        return flint.arb_mat([[self.num(x) for x in row] for row in r])

    def from_floats(self, rows: list[list[float]]) -> Any:
        return flint.arb_mat(rows)  # each float converts exactly

    def eye(self, n: int) -> Any:
        M = flint.arb_mat(n, n)
        for i in range(n):
            M[i, i] = 1
        return M

    def zeros(self, r: int, c: int) -> Any:
        return flint.arb_mat(r, c)

    def shape(self, A: Any) -> tuple[int, int]:
        return (A.nrows(), A.ncols())

    def entry(self, A: Any, i: int, j: int) -> Any:
        return A[i, j]

    def scale(self, c: Any, A: Any) -> Any:
        return self.num(c) * A

    def T(self, A: Any) -> Any:
        return A.transpose()

    def solve(self, A: Any, B: Any) -> Any:
        try:
            X = A.solve(B)
        except ZeroDivisionError as exc:
            raise SingularError(f"{exc} (not certifiably nonsingular at {self.prec} bits)") from None
        return X

    def inv(self, A: Any) -> Any:
        try:
            return A.inv()
        except ZeroDivisionError as exc:
            raise SingularError(f"{exc} (not certifiably nonsingular at {self.prec} bits)") from None

    def lambda_max(self, A: Any) -> Any:
        """Largest eigenvalue of a symmetric matrix, enclosed (:func:`~oracles.numerics.exact.eigenvalue_balls`)."""
        E = eigenvalue_balls(A)
        top = E[0]
        for z in E[1:]:
            top = self.max(top, z)
        if not top.is_finite():
            raise UndecidableError(f"eigenvalues not isolated at {self.prec} bits")
        return top

    def to_numpy(self, A: Any) -> np.ndarray:
        return np.array([[float(x.mid()) for x in row] for row in A.tolist()], dtype=float)

    def rad_numpy(self, A: Any) -> np.ndarray:
        return np.array([[float(x.rad()) for x in row] for row in A.tolist()], dtype=float)

    def rows(self, A: Any) -> list[list[Any]]:
        return [list(r) for r in A.tolist()]

    def __repr__(self) -> str:
        return f"ArbBackend(prec={self.prec})"


class ExactBackend(Backend):
    """Exact rational arithmetic (flint ``fmpq``).  ``sqrt`` is available only for perfect squares."""

    name = "exact"
    rigorous = True
    exact = True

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

    def matrix(self, rows: Any) -> Any:
        r = _rows_of(rows)
        if not r:
            return flint.fmpq_mat(0, 0)
        return flint.fmpq_mat([[self.num(x) for x in row] for row in r])

    def eye(self, n: int) -> Any:
        M = flint.fmpq_mat(n, n)
        for i in range(n):
            M[i, i] = 1
        return M

    def zeros(self, r: int, c: int) -> Any:
        return flint.fmpq_mat(r, c)

    def shape(self, A: Any) -> tuple[int, int]:
        return (A.nrows(), A.ncols())

    def entry(self, A: Any, i: int, j: int) -> Any:
        return A[i, j]

    def scale(self, c: Any, A: Any) -> Any:
        return self.num(c) * A

    def T(self, A: Any) -> Any:
        return A.transpose()

    def solve(self, A: Any, B: Any) -> Any:
        try:
            return A.solve(B)
        except ZeroDivisionError as exc:
            raise SingularError(str(exc)) from None

    def inv(self, A: Any) -> Any:
        try:
            return A.inv()
        except ZeroDivisionError as exc:
            raise SingularError(str(exc)) from None

    def rows(self, A: Any) -> list[list[Any]]:
        return [list(r) for r in A.tolist()]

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


@dataclass(frozen=True)
class Certified:
    """Result of :func:`certify`: the value, the precision (bits) that certified it, the radius.

    ``attempts`` lists every ``(precision, achieved relative radius)`` tried.
    """

    value: Any
    prec: int
    rel_radius: float
    attempts: list = field(default_factory=list)


def _next_prec(prec: int, achieved: float, target: float, max_prec: int) -> int:
    """Next precision: enough bits to gain ``log2(achieved / target)`` (+ a margin), else double."""
    if math.isfinite(achieved) and achieved > 0:
        need = prec + int(math.ceil(math.log2(achieved / target))) + 32
        nxt = max(need, prec + prec // 4)
    else:
        nxt = 2 * prec
    return min(nxt, max_prec)


def certify(
    fn: Callable[[ArbBackend], Any],
    *,
    outputs: Callable[[Any], Sequence[Any]] | None = None,
    target: float = 1e-30,
    start_prec: int = 128,
    max_prec: int = 8192,
) -> Certified:
    """Run ``fn(arb_backend)`` at increasing precision until all outputs are certified to ``target``.

    Parameters
    ----------
    fn : callable
        Computation written against a :class:`Backend`; called inside the backend's scope.
    outputs : callable, optional
        Maps ``fn``'s result to the scalars/matrices whose relative radius must be below
        ``target`` (default: the result itself).
    target : float
        Required relative radius of every requested output.
    start_prec, max_prec : int
        First and largest working precision in bits.  After an attempt that reached a finite
        relative radius ``r``, the next precision adds ``log2(r / target) + 32`` bits (at least
        25 %); after an undecidable comparison or a singular ball matrix, it doubles.

    Raises
    ------
    PrecisionNotReached
        When ``max_prec`` bits do not suffice (also when a comparison stayed undecidable or a
        matrix stayed not certifiably nonsingular); its ``reason`` says which.
    """
    if not (target > 0):
        raise ValueError(f"target: expected a positive relative radius, found {target!r}")
    prec = int(start_prec)
    attempts: list[tuple[int, float]] = []
    while True:
        b = ArbBackend(prec=prec)
        reason = ""
        try:
            with b.scope():
                value = fn(b)
                outs = outputs(value) if outputs is not None else [value]
                achieved = max((b.rel_radius(o) for o in outs), default=0.0)
        except (UndecidableError, SingularError) as exc:
            achieved, value, reason = math.inf, None, f"{type(exc).__name__}: {exc}"
        attempts.append((prec, achieved))
        if achieved <= target:
            return Certified(value, prec, achieved, attempts)
        if prec >= max_prec:
            raise PrecisionNotReached(target, achieved, prec, reason or "outputs too wide", attempts)
        prec = _next_prec(prec, achieved, target, max_prec)

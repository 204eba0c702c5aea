"""The interface a reference algorithm is written against (:class:`Backend`), and its helpers.

A reference algorithm is written once against a :class:`Backend` object passed as an argument
(never a global); the three number systems implement it (:mod:`oracles.numerics.backends`).

Conversions
-----------
``num(x)`` accepts ints, floats, :class:`fractions.Fraction`, flint ``fmpq``/``fmpz``, mpmath
``mpf``, exact Arb balls, decimal strings (``"0.1"``, ``"1e-3"``) and rational strings
(``"1/3"``); strings are parsed by a regular grammar, never ``eval``-ed
(:func:`oracles.numerics.exact.parse_exact`).  A float converts *exactly* (its binary value) in
every backend; a decimal string or a non-dyadic rational is exact in the exact backend, an
enclosing ball in the Arb backend and rounded to the working precision in the mpmath backend.  NaN
and infinities are rejected with :class:`ValueError`.

Matrices
--------
Matrices are backend-native (``mpmath`` matrix, ``arb_mat``, ``fmpq_mat``); algorithms combine
them only through the backend's methods (:meth:`Backend.mul`, :meth:`Backend.add`, ...), and
scalars through Python operators, which all three scalar types support.

Decisions
---------
A comparison of balls that overlap cannot be decided: :meth:`Backend.is_positive`,
:meth:`Backend.is_zero` and everything built on them (:meth:`Backend.is_positive_definite`,
:meth:`Backend.pinv`) raise :class:`UndecidableError` rather than guess, so
:func:`oracles.numerics.arb.certify` can retry at a higher precision.  Continuous functions of balls
(``min``, ``max``, ``abs``) are enclosed without deciding anything.
"""

from __future__ import annotations

import contextlib
import math
from collections.abc import Iterator, Sequence
from fractions import Fraction
from typing import Any

import flint
import mpmath
import numpy as np

from oracles.numerics.exact import UndecidableError, to_fmpq

__all__ = ["Backend", "FlintBackend", "SingularError", "UndecidableError", "is_native", "is_float", "flat", "as_rows"]


def is_native(x: Any) -> bool:
    """Whether ``x`` is a backend-native matrix (an ``arb_mat``, ``fmpq_mat`` or mpmath matrix)."""
    return isinstance(x, flint.arb_mat | flint.fmpq_mat | mpmath.matrices.matrices._matrix)


class SingularError(ArithmeticError):
    """A matrix to be inverted is singular (or, for balls, not certifiably nonsingular)."""


def is_float(x: Any) -> bool:
    """Whether ``x`` is a float (Python or numpy), not a bool."""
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
        return self.matrix([[x] for x in flat(v)])

    def row(self, v: Any) -> Any:
        """``(1, n)`` row from a 1-D array-like."""
        return self.matrix([list(flat(v))])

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


class FlintBackend(Backend):
    """The matrix methods of the backends whose matrices are flint's (``arb_mat``, ``fmpq_mat``)."""

    #: flint's matrix type of the backend
    mat_type: Any = None

    def singular(self, exc: ZeroDivisionError) -> str:
        """The message of the :class:`SingularError` for flint's failure ``exc`` to solve or invert."""
        return str(exc)

    def matrix(self, rows: Any) -> Any:
        r = as_rows(rows)
        if not r:
            return self.mat_type(0, 0)
        return self.mat_type([[self.num(x) for x in row] for row in r])

    def eye(self, n: int) -> Any:
        M = self.mat_type(n, n)
        for i in range(n):
            M[i, i] = 1
        return M

    def zeros(self, r: int, c: int) -> Any:
        return self.mat_type(r, c)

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
            raise SingularError(self.singular(exc)) from None

    def inv(self, A: Any) -> Any:
        try:
            return A.inv()
        except ZeroDivisionError as exc:
            raise SingularError(self.singular(exc)) from None

    def rows(self, A: Any) -> list[list[Any]]:
        return [list(r) for r in A.tolist()]


def flat(v: Any) -> list[Any]:
    """The entries of a nested sequence or an array, in order."""
    if isinstance(v, np.ndarray):
        return [x for x in v.reshape(-1).tolist()]
    if isinstance(v, str) or not hasattr(v, "__iter__"):
        return [v]
    out: list[Any] = []
    for x in v:
        if isinstance(x, list | tuple | np.ndarray):
            out.extend(flat(x))
        else:
            out.append(x)
    return out


def as_rows(rows: Any) -> list[list[Any]]:
    """Rows (lists) of a 2-D array-like; :class:`ValueError` for ragged rows or an array not 2-D."""
    if isinstance(rows, np.ndarray):
        if rows.ndim != 2:
            raise ValueError(f"matrix needs a 2-D array, got shape {rows.shape}")
        return rows.tolist()
    out = [list(r) for r in rows]
    if out and any(len(r) != len(out[0]) for r in out):
        raise ValueError("matrix rows have different lengths")
    return out

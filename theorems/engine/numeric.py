"""Deciding a relation rigorously on exact inputs: Arb balls, exact rationals, doubling precision.

:func:`decide` evaluates a :class:`~theorems.engine.claims.Relation` on exact inputs and returns a
:class:`Decision`: ``holds``, ``fails``, ``undecided`` (a ball that straddles the boundary at the
precision cap, or an equality that balls cannot prove) or ``outside`` (the input breaks the
relation's hypotheses).  The order is: Arb at ``start_prec`` bits; exact rationals when the
relation allows them (no irrational square root, no eigenvalue); Arb at doubling precision up to
``max_prec`` bits.  Tolerances do not appear anywhere: a float-level disagreement is never a
refutation, only a certified sign is.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

import flint

from oracles.numerics.backends import ArbBackend, Backend, ExactBackend, SingularError, UndecidableError, parse_exact

__all__ = [
    "hypothesis_status",
    "Decision",
    "decide",
    "exact_inputs",
    "input_strings",
    "to_str",
    "to_float",
    "min_eig",
    "is_psd_exact",
    "NotSymmetricError",
    "symmetric_rows",
    "arb_of",
]


@dataclass(frozen=True)
class Decision:
    """Result of :func:`decide` (margins and quantities as decimal strings)."""

    status: str  # "holds" | "fails" | "consistent" (an equality balls cannot exclude) | "undecided" | "outside"
    test: str = ">0"
    margin: str = ""
    radius: str = "0"
    slack: float = math.inf
    quantities: Mapping[str, str] = field(default_factory=dict)
    backend: str = ""
    precision_bits: int | None = None
    outside: str | None = None


def to_float(x: Any) -> float:
    """Float value of a backend scalar (ball midpoint, rational rounded)."""
    try:
        if isinstance(x, flint.arb):
            return float(x.mid())
        if isinstance(x, flint.fmpq):
            return float(Fraction(int(x.p), int(x.q)))
        return float(x)
    except OverflowError:  # a huge exact value: its sign, at infinite size
        return -math.inf if x < 0 else math.inf


#: Exact rationals whose numerator or denominator exceeds this many bits (about 3000 digits; Python
#: refuses int -> str beyond 4300 digits) are reported as a correctly rounded decimal instead.
EXACT_STR_BITS = 10_000


def _rational_str(p: int, q: int, digits: int) -> str:
    if max(abs(p).bit_length(), q.bit_length()) <= EXACT_STR_BITS:
        return f"{p}/{q}" if q != 1 else str(p)
    with flint.ctx.workprec(int(digits * 3.33) + 64):
        return (flint.arb(flint.fmpq(p, q))).mid().str(digits, radius=False)


def to_str(x: Any, digits: int = 30) -> str:
    """Decimal (or exact rational) string of a backend scalar, matrix or list for reports."""
    if isinstance(x, flint.arb):
        return x.mid().str(digits, radius=False)
    if isinstance(x, flint.fmpq):
        return _rational_str(int(x.p), int(x.q), digits)
    if isinstance(x, flint.fmpz):
        return _rational_str(int(x), 1, digits)
    if isinstance(x, Fraction):
        return _rational_str(x.numerator, x.denominator, digits)
    if isinstance(x, bool):
        return str(x)
    if isinstance(x, int):
        return str(x)
    if isinstance(x, float):
        return repr(x)
    if hasattr(x, "nrows"):
        return str([[to_str(x[i, j], digits) for j in range(x.ncols())] for i in range(x.nrows())])
    if isinstance(x, list | tuple):
        return str([to_str(v, digits) for v in x])
    return str(x)


def exact_inputs(raw: Any) -> Any:
    """Exact rationals from decimal/rational strings, numbers, or nested lists of them (no eval)."""
    if isinstance(raw, list | tuple):
        return [exact_inputs(v) for v in raw]
    return parse_exact(raw)


def input_strings(inputs: Mapping[str, Any]) -> dict[str, Any]:
    """Inputs as exact strings (rationals ``p/q``), nested lists kept, for witness files."""

    def conv(v: Any) -> Any:
        if isinstance(v, list | tuple):
            return [conv(x) for x in v]
        if isinstance(v, bool):
            raise ValueError("booleans are not numeric inputs")
        if isinstance(v, int):
            return str(v)
        return to_str(parse_exact(v))

    return {str(k): conv(v) for k, v in inputs.items()}


def arb_of(b: Backend, x: Any) -> flint.arb:
    """An Arb ball enclosing a backend scalar (exact rationals convert with an enclosure)."""
    if isinstance(x, flint.arb):
        return x
    if isinstance(x, flint.fmpq):
        return flint.arb(x)
    return flint.arb(parse_exact(x).numerator) / parse_exact(x).denominator


class NotSymmetricError(ValueError):
    """The smallest eigenvalue (or definiteness) of a matrix that is not symmetric was asked: the
    thesis's ``P^n``/``N^n`` hypotheses are about symmetric matrices, so such an input is outside them."""


def symmetric_rows(rows: Any) -> bool:
    """Whether exact input rows (nested lists of rationals) form a square symmetric matrix, decided
    exactly -- the check a hypothesis on an input matrix makes before its definiteness."""
    try:
        n = len(rows)
        if any(len(r) != n for r in rows):
            return False
        q = [[parse_exact(x) for x in r] for r in rows]
    except (TypeError, ValueError, ArithmeticError):
        return False
    return all(q[i][j] == q[j][i] for i in range(n) for j in range(i + 1, n))


def _arb_matrix(b: Backend | None, A: Any) -> tuple[flint.arb_mat, int]:
    """``A`` as an Arb matrix, after checking it square and not certainly asymmetric (exact
    matrices: exactly symmetric); raises :class:`NotSymmetricError`."""
    if isinstance(A, flint.fmpq_mat):
        n = A.nrows()
        if A.ncols() != n or A != A.transpose():
            raise NotSymmetricError("the matrix is not symmetric")
        return flint.arb_mat(A), n
    if isinstance(A, flint.arb_mat):
        M = A
    else:
        rows, cols = b.shape(A)
        if rows != cols:
            raise NotSymmetricError(f"a {rows} x {cols} matrix is not symmetric")
        M = flint.arb_mat([[arb_of(b, b.entry(A, i, j)) for j in range(cols)] for i in range(rows)])
    n = M.nrows()
    if M.ncols() != n:
        raise NotSymmetricError(f"a {n} x {M.ncols()} matrix is not symmetric")
    for i in range(n):
        for j in range(i + 1, n):
            if not (M[i, j] - M[j, i]).contains(0):
                raise NotSymmetricError(
                    f"the matrix is not symmetric (entries ({i + 1}, {j + 1}) and ({j + 1}, {i + 1}))"
                )
    return M, n


def min_eig(b: Backend | None, A: Any) -> Any:
    """A ball enclosing the smallest eigenvalue of a symmetric backend matrix (rigorous).

    The matrix is checked symmetric first (:class:`NotSymmetricError` when it certainly is not: an
    exact matrix must be exactly symmetric, balls must overlap their transposes); the eigenvalues are
    those of its symmetric part ``(A + A^T) / 2``, which encloses every symmetric matrix ``A``
    encloses, and each must be real (a ball whose imaginary part excludes 0 is never read through its
    real part: :class:`UndecidableError`, so the precision goes up).
    """
    if isinstance(A, flint.fmpq_mat | flint.arb_mat):
        n = A.nrows()
    else:
        n = b.shape(A)[0]
    if n == 1:
        M, _ = _arb_matrix(b, A)
        return b.entry(A, 0, 0) if b is not None else M[0, 0]
    M, n = _arb_matrix(b, A)
    M = (M + M.transpose()) * flint.arb(0.5)
    try:
        ev = flint.acb_mat(M).eig(multiple=True)
    except ValueError as exc:
        raise UndecidableError(f"eigenvalues not isolated: {exc}") from None
    for e in ev:
        if not e.imag.contains(0):
            raise UndecidableError(f"eigenvalue ball {e} is not real")
    lo = ev[0].real
    for e in ev[1:]:
        lo = lo.min(e.real)
    return lo


def is_psd_exact(A: flint.fmpq_mat) -> bool:
    """Exact positive semidefiniteness of a rational symmetric matrix: every principal minor >= 0
    (:class:`NotSymmetricError` for a matrix that is not symmetric: the minors do not decide it)."""
    n = A.nrows()
    if A.ncols() != n or A != A.transpose():
        raise NotSymmetricError("the matrix is not symmetric")
    from itertools import combinations

    for r in range(1, n + 1):
        for idx in combinations(range(n), r):
            sub = flint.fmpq_mat([[A[i, j] for j in idx] for i in idx])
            if sub.det() < 0:
                return False
    return True


def _sign_test(m: Any, test: str, exact: bool) -> str:
    """``holds`` / ``fails`` / ``undecided`` for margin ``m`` under ``test``."""
    if exact:
        if test == ">0":
            return "holds" if m > 0 else "fails"
        if test == ">=0":
            return "holds" if m >= 0 else "fails"
        return "holds" if m == 0 else "fails"
    if test == ">0":
        if m > 0:
            return "holds"
        if m <= 0:
            return "fails"
        return "undecided"
    if test == ">=0":
        if m >= 0:
            return "holds"
        if m < 0:
            return "fails"
        return "undecided"
    if m != 0:
        return "fails"
    return "consistent"  # a ball containing 0 does not prove an equality, it fails to refute it


def hypothesis_status(m: Any, test: str) -> bool:
    """Whether a hypothesis with margin ``m`` holds: True / False when certain; raises
    :class:`~oracles.numerics.backends.UndecidableError` when a ball cannot decide (so that :func:`decide`
    raises the precision instead of discarding the case)."""
    exact = isinstance(m, flint.fmpq | Fraction | int | float)
    st = _sign_test(m, test, exact)
    if st == "holds":
        return True
    if st == "fails":
        return False
    raise UndecidableError(f"hypothesis margin {m} undecided")


def _quantities(q: Mapping[str, Any]) -> dict[str, str]:
    return {str(k): to_str(v) for k, v in q.items()}


def _evaluate(rel: Any, b: Backend, inputs: Mapping[str, Any]) -> Decision:
    with b.scope():
        m = rel(b, inputs)
        if m.outside:
            return Decision("outside", test=m.test, outside=m.outside, backend=b.name)
        margin = m.margin
        is_float = isinstance(margin, float)
        exact = is_float or isinstance(margin, flint.fmpq | Fraction | int)
        status = _sign_test(margin, m.test, exact)
        mf = to_float(margin)
        slack = abs(mf) / m.scale if m.scale and math.isfinite(m.scale) and m.scale > 0 else abs(mf)
        rad = "float64" if is_float else "0" if exact else to_str(margin.rad(), 6)
        return Decision(
            status,
            test=m.test,
            margin=to_str(margin, 40),
            radius=rad,
            slack=slack if status != "fails" else -slack,
            quantities=_quantities(m.quantities),
            backend="float64" if is_float else b.name,
            precision_bits=None if is_float else getattr(b, "prec", None),
        )


def decide(
    rel: Any,
    inputs: Mapping[str, Any],
    *,
    start_prec: int = 128,
    max_prec: int = 2048,
    try_exact: bool = True,
    refine_equalities: bool = False,
) -> Decision:
    """Decide ``rel`` on exact ``inputs`` rigorously (see the module docstring).

    An equality (test ``==0``) that balls cannot exclude is ``consistent``: the ball of the
    margin contains 0 (radius in the decision).  With ``refine_equalities`` the precision is
    raised to ``max_prec`` first, so a tiny nonzero margin is found (replay does this).
    """
    prec = start_prec
    last: Decision | None = None
    tried_exact = False
    while True:
        try:
            d = _evaluate(rel, ArbBackend(prec=prec), inputs)
        except (UndecidableError, SingularError, ZeroDivisionError) as exc:
            d = Decision("undecided", margin=f"({type(exc).__name__}: {exc})", backend="arb", precision_bits=prec)
        if d.status in ("holds", "fails", "outside"):
            return d
        last = d
        if try_exact and not tried_exact:
            tried_exact = True
            try:
                e = _evaluate(rel, ExactBackend(), inputs)
                if e.status in ("holds", "fails", "outside"):
                    return e
            except (ArithmeticError, TypeError, ValueError, NotImplementedError):
                pass
        if d.status == "consistent" and not refine_equalities:
            return d
        if prec >= max_prec:
            return last
        prec = min(2 * prec, max_prec)

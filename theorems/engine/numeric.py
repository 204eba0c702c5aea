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

from oracles.numerics.backends import ArbBackend, Backend, ExactBackend, SingularError, UndecidableError
from oracles.numerics.exact import parse_exact, to_float

__all__ = [
    "hypothesis_status",
    "Decision",
    "decide",
    "exact_inputs",
    "input_strings",
    "to_str",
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
    if isinstance(x, flint.fmpq | flint.fmpz | Fraction):
        q = parse_exact(x)
        return _rational_str(q.numerator, q.denominator, digits)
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

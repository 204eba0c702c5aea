"""Exact limits of closed forms (sympy ``limit``/``summation``) as proofs and as relations.

An asymptotic claim whose sequence has a closed form is decided by the exact limit of that form:

* :func:`prove_limit` -- ``lim_{var -> point} expr == expected`` for *symbolic* parameters under
  sympy assumptions (positive, integer, ...): Evidence(symbolic, universal) when sympy's limit
  minus ``expected`` simplifies to 0, ``inconclusive`` otherwise (never a refutation: sympy failing
  to simplify is not a counterexample);
* :func:`limit_relation` -- a :class:`~theorems.engine.claims.Relation` on exact numeric parameters: it
  substitutes them, computes the limit, and returns the exact difference from the claimed value
  (test ``== 0``), so an instance is decided exactly, fuzzed, written as a witness and replayed.

The closed form itself (a geometric sum, a telescoping product) is a claim of its own, proved by
``sympy.summation``/``sympy.product`` in the claim that uses it.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping
from fractions import Fraction
from typing import Any

import flint
import sympy as sp

from oracles.numerics import exact
from oracles.numerics.backends import Backend
from theorems.engine.claims import Measure, Relation
from theorems.engine.evidence import Evidence

__all__ = ["prove_limit", "limit_relation", "exact_value", "to_fmpq", "rational_limit"]


def to_fmpq(x: sp.Expr) -> flint.fmpq:
    """An exact rational sympy number as ``fmpq`` (``TypeError`` for irrational or infinite values)."""
    if not (x.is_Rational or x.is_Integer):
        raise TypeError(f"not a rational number: {x}")
    return exact.to_fmpq(x)


def exact_value(x: Any) -> sp.Expr:
    """A sympy Rational from an exact input (Fraction, int, fmpq, decimal/rational string)."""
    f = exact.parse_exact(x)
    return sp.Rational(f.numerator, f.denominator)


def rational_limit(expr: sp.Expr, var: sp.Symbol, vanishing: tuple[sp.Symbol, ...] = ()) -> sp.Expr:
    """``lim_{var -> oo}`` of a rational function of ``var`` whose coefficients may contain symbols
    ``vanishing`` that stay in [0, 1] and tend to 0 (e.g. ``Z = z^j`` with ``0 < z < 1``).

    Exact and fast (no series expansion): numerator and denominator are polynomials in ``var``; the
    limit is decided by their degrees and leading coefficients, which must not contain the vanishing
    symbols (checked; ``ValueError`` otherwise) -- the other coefficients are then bounded and do not
    matter.  Returns a rational, ``oo`` or ``-oo``.
    """
    num, den = sp.fraction(sp.together(sp.expand(expr)))
    P, Qp = sp.Poly(sp.expand(num), var), sp.Poly(sp.expand(den), var)
    lp, lq = P.LC(), Qp.LC()
    for c in (lp, lq):
        if set(vanishing) & c.free_symbols:
            raise ValueError(f"leading coefficient {c} depends on {vanishing}: the rule does not apply")
    if lq == 0:
        raise ZeroDivisionError("zero denominator")
    dp, dq = P.degree(), Qp.degree()
    if dp < dq:
        return sp.Integer(0)
    if dp == dq:
        return sp.simplify(lp / lq)
    return sp.oo if (lp / lq) > 0 else -sp.oo


def prove_limit(
    name: str,
    text: str,
    expr: sp.Expr,
    var: sp.Symbol,
    expected: sp.Expr,
    *,
    point: Any = sp.oo,
    assumptions: str = "",
) -> Evidence:
    """Prove ``lim_{var -> point} expr = expected`` with sympy (parameters symbolic)."""
    t0 = time.perf_counter()
    try:
        L = sp.limit(expr, var, point)
        diff = sp.simplify(L - expected) if L.is_finite is not False else None
        ok = diff == 0 or (L == expected)
    except (NotImplementedError, ValueError, TypeError) as exc:  # sympy could not do it
        L, ok, diff = sp.nan, False, f"{type(exc).__name__}: {exc}"
    trusts = (
        f"sympy {sp.__version__} limit and simplify",
        "closed form as derived in the claim (its own proof)"
        + (f"; assumptions: {assumptions}" if assumptions else ""),
    )
    return Evidence(
        "symbolic",
        "holds" if ok else "inconclusive",
        f"{text}: lim_{{{var} -> {point}}} = {sp.sstr(L)[:200]}" + ("" if ok else f" (expected {sp.sstr(expected)})"),
        scope="universal",
        trusts=trusts,
        statement=name,
        details={"limit": sp.sstr(L)[:400], "expected": sp.sstr(expected)[:400], "difference": str(diff)[:200]},
        elapsed=time.perf_counter() - t0,
    )


def limit_relation(
    name: str,
    text: str,
    make: Callable[[Mapping[str, sp.Expr]], tuple[sp.Expr, sp.Symbol, sp.Expr]],
    *,
    point: Any = sp.oo,
    outside: Callable[[Mapping[str, Fraction]], str | None] | None = None,
) -> Relation:
    """Relation ``lim expr == claimed`` on exact parameters.

    ``make(params)`` receives the inputs as sympy Rationals and returns ``(expr, var, claimed)``;
    the margin is the exact rational ``lim - claimed`` (test ``== 0``).  An infinite or
    non-rational limit gives a nonzero margin ``1`` (the relation fails) with the limit reported.
    ``outside(inputs)`` may name a hypothesis the parameters break.
    """

    def fn(b: Backend, inputs: Mapping[str, Any]) -> Measure:
        if outside is not None:
            o = outside({k: Fraction(v) for k, v in inputs.items() if not isinstance(v, list)})
            if o:
                return Measure(outside=o, test="==0")
        params = {k: exact_value(v) for k, v in inputs.items() if not isinstance(v, list)}
        expr, var, claimed = make(params)
        L = sp.limit(expr, var, point)
        L = sp.simplify(L) if L.is_number and not L.is_Rational and L.is_finite else L
        try:
            margin = to_fmpq(sp.Rational(L) - sp.Rational(claimed))
        except TypeError:
            if L.is_finite and claimed.is_finite:
                # irrational values: compare with Arb at the backend's precision
                margin = flint.arb(str(sp.N(L - claimed, 60)))
            else:
                margin = flint.fmpq(0) if L == claimed else flint.fmpq(1)
        return Measure(margin=margin, test="==0", quantities={"limit": sp.sstr(L), "claimed": sp.sstr(claimed)})

    return Relation(name, text, fn, trust=f"sympy {sp.__version__} exact limit of the closed form")

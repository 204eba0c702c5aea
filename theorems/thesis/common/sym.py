"""Symbolic evidence for the claims of chapters 5 and 6: an expression that sympy reduces to zero
(an identity of the printed formulas), an integral sympy evaluates in closed form, and a certified
1-D quadrature with Arb (``flint.acb.integral``) with a rigorous tail bound.

Each helper returns :class:`~theorems.engine.evidence.Evidence` naming what it trusts; a symbolic
proof of a special case (fixed dimensions) is recorded as a *reduction* (scope ``lemma``), which
never makes the claim proved.
"""

from __future__ import annotations

import time
from collections.abc import Callable

import flint
import sympy as sp

from theorems.engine.evidence import Evidence
from theorems.engine.sources import reduction

__all__ = ["sympy_zero", "quad_real_line", "gauss_tail"]


def sympy_zero(
    statement: str,
    text: str,
    expr: sp.Expr,
    *,
    special_case: str = "",
    simplifier: Callable[[sp.Expr], sp.Expr] | None = None,
) -> Evidence:
    """Evidence that ``expr`` (a printed difference ``lhs - rhs``) is identically zero (sympy).

    ``special_case`` (e.g. ``"n = 2, p = 1"``) makes it a reduction: a proof of a special case only.
    An expression sympy does not reduce to 0 gives ``inconclusive`` (the fuzzer searches instead).
    """
    t0 = time.perf_counter()
    simp = simplifier or (lambda e: sp.simplify(sp.expand(e)))
    r = simp(expr)
    ok = r.is_zero_matrix if isinstance(r, sp.MatrixBase) else r == 0
    ev = Evidence(
        "symbolic",
        "holds" if ok else "inconclusive",
        f"{text}: " + ("lhs - rhs simplifies to 0" if ok else f"sympy leaves {sp.sstr(r)[:160]}"),
        scope="universal",
        trusts=(f"sympy {sp.__version__} simplify",),
        statement=statement,
        details={"remainder": sp.sstr(r)[:200]},
        elapsed=time.perf_counter() - t0,
    )
    return reduction(ev, special_case) if special_case else ev


def gauss_tail(a: flint.arb, b: flint.arb, T: flint.arb) -> flint.arb:
    """An upper bound of ``int_T^oo exp(-a x^2 / 2 + |b| x) dx`` for ``a T > |b|``: the integrand is
    below ``exp(-a T^2/2 + |b| T) exp(-(a T - |b|)(x - T))`` there."""
    s = a * T - abs(b)
    return (-(a * T * T) / 2 + abs(b) * T).exp() / s


def quad_real_line(
    f: Callable[[flint.acb], flint.acb], a: flint.arb, b: flint.arb, *, T: int | None = None
) -> flint.acb:
    """``int_R f(x) dx`` for an integrand with ``|f(x)| <= exp(-a x^2/2 + |b| x)``: Arb's certified
    quadrature (``acb.integral``, at the working precision) over ``[-T, T]`` plus a ball of radius
    twice :func:`gauss_tail` in both parts.  ``T`` defaults to a cut where the tail is below
    ``2^-prec`` relative to ``exp(b^2 / 2a)``."""
    if T is None:
        af, bf = float(a.mid()), abs(float(b.mid()))
        need = flint.ctx.prec * 0.7 + 10  # nats
        T = int((bf + (bf * bf + 2 * af * need) ** 0.5) / af) + 2
    Ta = flint.arb(T)
    core = flint.acb.integral(lambda x, _: f(x), -T, T)
    tail = (2 * gauss_tail(a, b, Ta)).upper()
    r = flint.arb(0, tail.mid())
    return core + flint.acb(r, r)

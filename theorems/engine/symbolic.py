"""Statements written as sympy expressions: evaluation in a number backend and identity proofs.

A :class:`Statement` is one relation ``lhs OP rhs`` over named real variables under ordered
hypotheses, written with sympy from the printed text (by Python operators on sympy symbols --
never by sympifying text).  The same object serves three checks, so that a proof and its
quick-check concern literally the same statement:

* :meth:`Statement.relation` evaluates it in a backend (Arb, exact) for fuzzing and replay;
* :func:`prove_identity` proves an equality as an identity of rational functions, with every
  square root ``sqrt(E)`` replaced by a symbol ``r`` subject to ``r**2 = E``;
* :func:`theorems.engine.decision.z3_prove` proves an inequality with z3 (real arithmetic).
"""

from __future__ import annotations

import time
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import sympy as sp

from oracles.numerics.backends import Backend
from oracles.numerics.exact import parse_exact, to_float
from theorems.engine.claims import Measure, Relation, Test
from theorems.engine.evidence import Evidence

__all__ = ["Statement", "compile_expr", "prove_identity", "sqrt_atoms", "margin_of"]

_REL = {sp.StrictLessThan: "<", sp.LessThan: "<=", sp.StrictGreaterThan: ">", sp.GreaterThan: ">=", sp.Equality: "=="}
_REL_TEXT = {"<": "<", "<=": "<=", ">": ">", ">=": ">=", "==": "="}


def sqrt_atoms(expr: sp.Basic) -> list[sp.Pow]:
    """Square roots ``E**(1/2)`` (and ``E**(-1/2)`` bases) in ``expr``, innermost first."""
    # sorted: a set's order depends on the process's hash seed, and the names _r0, _r1 ... follow it
    found = sorted((a for a in expr.atoms(sp.Pow) if a.exp.is_Rational and a.exp.q == 2), key=sp.default_sort_key)
    roots = []
    for a in found:
        r = sp.sqrt(a.base)
        if r not in roots:
            roots.append(r)
    roots.sort(key=lambda r: sp.count_ops(r))
    return roots


def compile_expr(expr: sp.Basic) -> Callable[[Any, Mapping[str, Any]], Any]:
    """Compile a sympy expression into ``fn(backend, env)`` over backend numbers (env by name).

    Supported: symbols, integers, rationals, ``+``, ``*``, powers with integer or half-integer
    exponents, ``Abs``, ``Min``, ``Max``.  Anything else raises ``TypeError`` at compile time.
    """
    if isinstance(expr, sp.Symbol):
        name = expr.name
        return lambda b, env: env[name]
    if isinstance(expr, sp.Integer | sp.Rational):
        value = parse_exact(expr)
        return lambda b, env: b.num(value)
    if isinstance(expr, sp.Add):
        parts = [compile_expr(a) for a in expr.args]

        def add(b: Backend, env: Mapping[str, Any]) -> Any:
            s = parts[0](b, env)
            for p in parts[1:]:
                s = s + p(b, env)
            return s

        return add
    if isinstance(expr, sp.Mul):
        parts = [compile_expr(a) for a in expr.args]

        def mul(b: Backend, env: Mapping[str, Any]) -> Any:
            s = parts[0](b, env)
            for p in parts[1:]:
                s = s * p(b, env)
            return s

        return mul
    if isinstance(expr, sp.Pow):
        base = compile_expr(expr.base)
        e = expr.exp
        if not e.is_Rational or e.q not in (1, 2):
            raise TypeError(f"unsupported exponent {e} in {expr}")
        p, q = int(e.p), int(e.q)

        def power(b: Backend, env: Mapping[str, Any]) -> Any:
            x = base(b, env)
            if q == 2:
                x = b.sqrt(x)
            k = abs(p)
            r = x
            for _ in range(k - 1):
                r = r * x
            return b.num(1) / r if p < 0 else r

        return power
    if isinstance(expr, sp.Abs):
        inner = compile_expr(expr.args[0])
        return lambda b, env: abs(inner(b, env))
    if isinstance(expr, sp.Min | sp.Max):
        parts = [compile_expr(a) for a in expr.args]
        is_min = isinstance(expr, sp.Min)

        def minmax(b: Backend, env: Mapping[str, Any]) -> Any:
            vals = [p(b, env) for p in parts]
            r = vals[0]
            for v in vals[1:]:
                if hasattr(r, "min"):
                    r = r.min(v) if is_min else r.max(v)
                else:
                    r = min(r, v) if is_min else max(r, v)
            return r

        return minmax
    raise TypeError(f"cannot compile {type(expr).__name__}: {expr}")


def margin_of(rel: sp.Basic) -> tuple[sp.Expr, Test, sp.Expr, sp.Expr]:
    """``(margin, test, lhs, rhs)`` of a relational: the relation holds iff margin passes test."""
    op = _REL.get(type(rel))
    if op is None:
        raise TypeError(f"not a relation: {rel}")
    lhs, rhs = rel.lhs, rel.rhs
    if op == "<":
        return rhs - lhs, ">0", lhs, rhs
    if op == "<=":
        return rhs - lhs, ">=0", lhs, rhs
    if op == ">":
        return lhs - rhs, ">0", lhs, rhs
    if op == ">=":
        return lhs - rhs, ">=0", lhs, rhs
    return lhs - rhs, "==0", lhs, rhs


@dataclass(frozen=True)
class Statement:
    """``hypotheses => goal`` over real ``variables``, each hypothesis named by its equation.

    Parameters
    ----------
    name : str
        Key of the statement (also the name of its relation in witness files).
    text : str
        The relation as printed, e.g. ``"f(sigma(0)) = sigma(0)"``.
    variables : sequence of sympy.Symbol
        The free variables (inputs of the relation, keyed by ``Symbol.name``).
    hypotheses : sequence of (str, sympy relational)
        Ordered, named hypotheses: ``("(3.12)", gamma + 2*beta*delta < Rational(3, 2))``.
    goal : sympy relational
        The relation claimed.
    quantities : mapping str -> sympy expression
        Extra values reported with each evaluation (and in witness files).
    """

    name: str
    text: str
    variables: tuple[sp.Symbol, ...]
    hypotheses: tuple[tuple[str, sp.Basic], ...]
    goal: sp.Basic
    quantities: Mapping[str, sp.Expr] = field(default_factory=dict)

    def __post_init__(self) -> None:
        object.__setattr__(self, "variables", tuple(self.variables))
        object.__setattr__(self, "hypotheses", tuple(self.hypotheses))
        free = set(self.goal.free_symbols)
        for _, h in self.hypotheses:
            free |= h.free_symbols
        missing = free - set(self.variables)
        if missing:
            raise ValueError(f"statement {self.name}: undeclared variables {sorted(map(str, missing))}")

    def relation(self) -> Relation:
        margin, test, lhs, rhs = margin_of(self.goal)
        f_margin = compile_expr(margin)
        f_lhs, f_rhs = compile_expr(lhs), compile_expr(rhs)
        hyps = []
        for hname, h in self.hypotheses:
            hm, ht, _, _ = margin_of(h)
            hyps.append((hname, compile_expr(hm), ht))
        quants = {k: compile_expr(v) for k, v in self.quantities.items()}
        names = [v.name for v in self.variables]

        def fn(b: Backend, inputs: Mapping[str, Any]) -> Measure:
            env = {k: b.num(inputs[k]) for k in names}
            from theorems.engine.numeric import hypothesis_status

            for hname, hf, ht in hyps:
                if not hypothesis_status(hf(b, env), ht):
                    return Measure(outside=hname, test=test)
            lv, rv = f_lhs(b, env), f_rhs(b, env)
            q = {"lhs": lv, "rhs": rv}
            for k, qf in quants.items():
                q[k] = qf(b, env)
            scale = abs(_flt(lv)) + abs(_flt(rv))
            return Measure(margin=f_margin(b, env), test=test, quantities=q, scale=scale if scale > 0 else 1.0)

        return Relation(self.name, self.text, fn)

    def hypothesis_text(self) -> str:
        return "; ".join(f"{n}: {sp.sstr(h)}" for n, h in self.hypotheses) or "none"


def _flt(x: Any) -> float:
    try:
        return to_float(x)
    except (TypeError, ValueError, OverflowError):
        return 0.0


def _reduce_radicals(expr: sp.Expr, radicals: Sequence[tuple[sp.Symbol, sp.Expr]]) -> sp.Expr:
    """Reduce a polynomial in radical symbols modulo ``r**2 = E`` for each ``(r, E)``."""
    e = sp.expand(expr)
    for r, E in reversed(radicals):
        e = sp.expand(sp.rem(sp.Poly(e, r), sp.Poly(r**2 - E, r)).as_expr())
    return e


def prove_identity(
    stmt: Statement,
    *,
    extra_relations: Iterable[tuple[sp.Symbol, sp.Expr]] = (),
) -> Evidence:
    """Prove an equality ``lhs = rhs`` symbolically: Evidence(symbolic, holds|inconclusive).

    Square roots ``sqrt(E)`` become symbols ``r`` with ``r**2 = E``; the numerator of
    ``lhs - rhs`` over a common denominator is reduced modulo those relations; it must vanish
    identically (as a polynomial in the remaining variables and radical symbols, which is sound:
    it shows the identity for every admissible value of every root).  A nonzero remainder is not
    a refutation (the fuzzer searches for one); the evidence is then ``inconclusive``.
    """
    t0 = time.perf_counter()
    if not isinstance(stmt.goal, sp.Equality):
        raise TypeError(f"{stmt.name}: prove_identity needs an equality")
    d = stmt.goal.lhs - stmt.goal.rhs
    radicals: list[tuple[sp.Symbol, sp.Expr]] = []
    by_radicand: dict[sp.Expr, sp.Symbol] = {}
    for root in sqrt_atoms(d):
        radicand = root.base
        for rr, EE in radicals:
            radicand = radicand.subs(sp.sqrt(EE), rr)
        key = sp.expand(radicand)
        r = by_radicand.get(key)
        if r is None:  # equal radicands written differently ((1-g)^2 vs (g-1)^2) share one symbol
            r = sp.Symbol(f"_r{len(radicals)}", real=True)
            by_radicand[key] = r
            radicals.append((r, key))
        d = d.subs(root, r).subs(1 / root, 1 / r)
    radicals.extend(extra_relations)
    num, den = sp.fraction(sp.together(d))
    rest = _reduce_radicals(num, radicals)
    ok = rest == 0
    rad_text = ", ".join(f"{r}^2 = {sp.sstr(E)}" for r, E in radicals) or "none"
    trusts = (
        f"sympy {sp.__version__}: numerator of lhs - rhs reduced to 0 modulo radical relations",
        "identity of rational functions: holds wherever the denominator is nonzero",
    )
    summary = (
        f"{stmt.text}: lhs - rhs = 0 identically (radicals: {rad_text})"
        if ok
        else f"{stmt.text}: numerator does not reduce to 0 (remainder {sp.sstr(sp.factor(rest))[:200]})"
    )
    return Evidence(
        method="symbolic",
        outcome="holds" if ok else "inconclusive",
        summary=summary,
        scope="universal",
        trusts=trusts,
        statement=stmt.name,
        details={"denominator": sp.sstr(den)[:200], "remainder": sp.sstr(rest)[:200]},
        elapsed=time.perf_counter() - t0,
    )

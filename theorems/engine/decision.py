"""Decision procedure: z3 real arithmetic (nlsat) on a :class:`~theorems.engine.symbolic.Statement`.

Translation rules (every one stated in the evidence's trust base):

* variables are z3 ``Real``; rationals are exact;
* ``x**(-k)`` is a division, *guarded*: ``x != 0`` must be proved from the hypotheses that precede
  the formula in which it occurs (the goal may use all hypotheses); an unproved guard makes the
  evidence ``inconclusive`` -- z3's total division by zero never decides a claim;
* ``sqrt(E)`` becomes a fresh real ``r`` with ``r >= 0`` and ``r*r == E``, guarded by ``E >= 0``
  proved from the preceding hypotheses (so the definition can never make the premises vacuous);
* ``Abs``, ``Min``, ``Max`` become ``If`` terms.

The query is ``hypotheses and definitions and not goal``: ``unsat`` proves the statement; a model
is a counterexample *candidate* that is re-decided with Arb balls before it becomes a witness;
``unknown`` (including a spent resource limit) is inconclusive, never a proof.  Each check has a
resource limit (``rlimit``, a count of z3's own steps, so the outcome does not depend on the
machine's load) and a far larger wall-clock limit as a safety net against a hang.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

import sympy as sp
import z3

from theorems.engine.evidence import Evidence
from theorems.engine.symbolic import Statement

__all__ = ["Z3Result", "z3_prove", "to_z3"]


@dataclass
class _Tr:
    vars: dict[str, Any]
    index: int = 0
    guards: list[tuple[int, Any, str, int]] = field(default_factory=list)  # (index, formula, text, defs so far)
    roots: dict[sp.Basic, Any] = field(default_factory=dict)
    defs: list[tuple[int, Any]] = field(default_factory=list)  # (index, definition)
    n_roots: int = 0


def _tr(e: sp.Basic, t: _Tr) -> Any:
    if isinstance(e, sp.Symbol):
        return t.vars[e.name]
    if isinstance(e, sp.Integer | sp.Rational):
        return z3.RealVal(f"{int(e.p)}/{int(e.q)}")
    if isinstance(e, sp.Add):
        return z3.Sum([_tr(a, t) for a in e.args])
    if isinstance(e, sp.Mul):
        return z3.Product([_tr(a, t) for a in e.args])
    if isinstance(e, sp.Pow):
        ex = e.exp
        if not ex.is_Rational or ex.q not in (1, 2):
            raise TypeError(f"unsupported exponent in {e}")
        base = _tr(e.base, t)
        if ex.q == 2:
            key = e.base
            if key not in t.roots:
                r = z3.Real(f"_sqrt{t.n_roots}")
                t.n_roots += 1
                t.guards.append((t.index, base >= 0, f"{sp.sstr(e.base)} >= 0", len(t.defs)))
                t.defs.append((t.index, z3.And(r >= 0, r * r == base)))
                t.roots[key] = r
            base = t.roots[key]
        k = abs(int(ex.p))
        pw = base if k == 1 else z3.Product([base] * k)
        if ex.p < 0:
            t.guards.append((t.index, pw != 0, f"{sp.sstr(e.base)} != 0", len(t.defs)))
            return 1 / pw
        return pw
    if isinstance(e, sp.Abs):
        x = _tr(e.args[0], t)
        return z3.If(x >= 0, x, -x)
    if isinstance(e, sp.Min | sp.Max):
        xs = [_tr(a, t) for a in e.args]
        r = xs[0]
        for x in xs[1:]:
            r = z3.If(x < r, x, r) if isinstance(e, sp.Min) else z3.If(x > r, x, r)
        return r
    if isinstance(e, sp.StrictLessThan):
        return _tr(e.lhs, t) < _tr(e.rhs, t)
    if isinstance(e, sp.LessThan):
        return _tr(e.lhs, t) <= _tr(e.rhs, t)
    if isinstance(e, sp.StrictGreaterThan):
        return _tr(e.lhs, t) > _tr(e.rhs, t)
    if isinstance(e, sp.GreaterThan):
        return _tr(e.lhs, t) >= _tr(e.rhs, t)
    if isinstance(e, sp.Equality):
        return _tr(e.lhs, t) == _tr(e.rhs, t)
    if isinstance(e, sp.Unequality):
        return _tr(e.lhs, t) != _tr(e.rhs, t)
    if isinstance(e, sp.And):
        return z3.And([_tr(a, t) for a in e.args])
    if isinstance(e, sp.Or):
        return z3.Or([_tr(a, t) for a in e.args])
    if isinstance(e, sp.Not):
        return z3.Not(_tr(e.args[0], t))
    if isinstance(e, sp.Implies):
        return z3.Implies(_tr(e.args[0], t), _tr(e.args[1], t))
    raise TypeError(f"cannot translate {type(e).__name__}: {e}")


def to_z3(stmt: Statement) -> tuple[list[Any], Any, _Tr]:
    """Translate a statement: (z3 hypotheses, z3 goal, translation record with guards/defs)."""
    t = _Tr(vars={v.name: z3.Real(v.name) for v in stmt.variables})
    hyps = []
    for i, (_, h) in enumerate(stmt.hypotheses):
        t.index = i
        hyps.append(_tr(h, t))
    t.index = len(stmt.hypotheses)
    goal = _tr(stmt.goal, t)
    return hyps, goal, t


@dataclass(frozen=True)
class Z3Result:
    status: str  # "proved" | "counterexample" | "unknown" | "guard"
    model: dict[str, Fraction] | None
    detail: str
    elapsed: float


#: default resource limit of one z3 check (deterministic, unlike a time limit); the largest check of
#: the thesis's claims used under 10^6 units when this was set
DEFAULT_RLIMIT = 20_000_000


def _solver(timeout_ms: int, rlimit: int | None) -> Any:
    s = z3.SolverFor("QF_NRA")
    s.set("rlimit", int(DEFAULT_RLIMIT if rlimit is None else rlimit))
    s.set("timeout", int(timeout_ms))  # a safety net against a hang, far beyond the resource limit
    return s


def _value(v: Any) -> Fraction:
    if z3.is_rational_value(v):
        return Fraction(v.as_fraction())
    if z3.is_algebraic_value(v):
        return Fraction(v.approx(60).as_fraction())
    return Fraction(str(v))


def _check(premises: list[Any], negated: Any, timeout_ms: int, rlimit: int | None = None) -> tuple[Any, Any]:
    s = _solver(timeout_ms, rlimit)
    s.add(*premises)
    s.add(negated)
    r = s.check()
    return r, (s.model() if r == z3.sat else None)


def z3_run(stmt: Statement, *, timeout_ms: int, rlimit: int | None = None) -> Z3Result:
    """Prove ``stmt`` with z3 (see the module docstring); return the raw result."""
    t0 = time.perf_counter()
    hyps, goal, t = to_z3(stmt)
    # guards, in order of creation: each from the hypotheses before its formula and earlier defs
    for idx, g, text, ndefs in t.guards:
        prem = hyps[:idx] + [d for (j, d) in t.defs[:ndefs] if j <= idx]
        r, _ = _check(prem, z3.Not(g), timeout_ms, rlimit)
        if r != z3.unsat:
            return Z3Result(
                "guard", None, f"guard {text} not proved from the preceding hypotheses ({r})", time.perf_counter() - t0
            )
    premises = hyps + [d for _, d in t.defs]
    r, m = _check(premises, z3.Not(goal), timeout_ms, rlimit)
    el = time.perf_counter() - t0
    if r == z3.unsat:
        return Z3Result("proved", None, "unsat", el)
    if r == z3.sat:
        model = {v.name: _value(m.eval(t.vars[v.name], model_completion=True)) for v in stmt.variables}
        return Z3Result("counterexample", model, "sat", el)
    return Z3Result("unknown", None, f"unknown ({r})", el)


def z3_prove(
    stmt: Statement, *, timeout_ms: int, rlimit: int | None = None
) -> tuple[Evidence, dict[str, Fraction] | None]:
    """Evidence from z3 on ``stmt``, and a counterexample candidate (exact inputs) if z3 found one.

    The candidate is *not* a refutation: the caller re-decides it with
    :func:`theorems.engine.numeric.decide` and only a certified failure becomes a witness.
    """
    res = z3_run(stmt, timeout_ms=timeout_ms, rlimit=rlimit)
    rl = DEFAULT_RLIMIT if rlimit is None else rlimit
    trusts = (
        f"z3 {z3.get_version_string()} QF_NRA (nlsat), resource limit {rl} (wall-clock safety net {timeout_ms} ms)",
        "every division and square root guarded by a proved side condition",
    )
    hyp = stmt.hypothesis_text()
    if res.status == "proved":
        ev = Evidence(
            "decision",
            "holds",
            f"z3: hypotheses => {stmt.text} (negation unsat); hypotheses {hyp}",
            scope="universal",
            trusts=trusts,
            statement=stmt.name,
            details={"rlimit": rl},
            elapsed=res.elapsed,
        )
        return ev, None
    summary = {
        "counterexample": f"z3 found a model of the negation of {stmt.text} (re-checked with Arb before use)",
        "unknown": f"z3 returned {res.detail} on {stmt.text}: not a proof",
        "guard": f"z3: {res.detail}: not a proof",
    }[res.status]
    ev = Evidence(
        "decision",
        "inconclusive",
        summary,
        scope="universal",
        trusts=trusts,
        statement=stmt.name,
        details={"rlimit": rl, "status": res.status},
        elapsed=res.elapsed,
    )
    return ev, res.model

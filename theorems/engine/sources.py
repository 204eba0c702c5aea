"""The evidence sources of a claim (the ``checks=`` of :func:`theorems.engine.claim`) and the helpers
they compose: prove-and-quick-check, given and printed numbers, chains.

Every helper returns or yields :class:`~theorems.engine.evidence.Evidence`; none decides a verdict.
Every source registers its relations with the claim and says what it computes and trusts
(``describe()``), from which the claim's documentation is generated.

Evidence sources:

* :class:`Given` -- a relation decided on given numbers (certified / exact; ``instance=True``: one
  instance of a universal claim, which supports it and never certifies it);
* :class:`Fuzzed` -- a relation searched for a refutation over a hypothesis strategy;
* :class:`Proved` -- a :class:`~theorems.engine.symbolic.Statement` quick-checked by fuzzing and
  proved (sympy for an identity, z3 otherwise);
* :class:`Computed` -- a check written as a function of the context (its docstring says what it
  computes);
* :class:`~theorems.engine.simulation.ScenarioRuns` -- behaviours measured on seeded simulations.

Helpers:

* :func:`prove_and_fuzz` -- the knuckledragger discipline: a statement is fuzzed (the quick-check)
  and proved (sympy identity for an equality, z3 for an inequality) -- both on the *same*
  :class:`~theorems.engine.symbolic.Statement`.  A z3 model of the negation is re-decided with Arb and
  becomes a witness only if the failure is certified.
* :func:`given` -- decide a relation on the numbers the thesis prints (certified / exact).
* :class:`Printed` and :func:`printed_relation` -- a number stated in the text, compared at the
  precision printed: ``1.011e4`` claims four significant digits, i.e. the value lies within half a
  unit of the last printed digit, ``[1.0105e4, 1.0115e4]``.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Iterable, Iterator, Mapping
from dataclasses import dataclass, field, replace
from fractions import Fraction
from typing import Any

import sympy as sp

from oracles.numerics.backends import Backend
from theorems.engine.budget import Context
from theorems.engine.claims import Measure, Relation
from theorems.engine.decision import z3_prove
from theorems.engine.evidence import Evidence
from theorems.engine.fuzz import check_given, fuzz, witness_from
from theorems.engine.symbolic import Statement, prove_identity

__all__ = [
    "Given",
    "Fuzzed",
    "Proved",
    "Computed",
    "instance",
    "reduction",
    "prove_and_fuzz",
    "search",
    "given",
    "hypotheses_on",
    "Printed",
    "printed_relation",
    "statement_relations",
    "chain",
    "rel",
]

_OPS = {"<": sp.StrictLessThan, "<=": sp.LessThan, ">": sp.StrictGreaterThan, ">=": sp.GreaterThan, "=": sp.Equality}


def rel(lhs: Any, op: str, rhs: Any) -> sp.Basic:
    """An unevaluated sympy relation ``lhs op rhs`` (``op`` one of < <= > >= =)."""
    # strict: numbers and expressions only -- a string is refused, never parsed
    return _OPS[op](sp.sympify(lhs, strict=True), sp.sympify(rhs, strict=True), evaluate=False)


def chain(
    name: str,
    text: str,
    variables: Any,
    hypotheses: Any,
    terms: list[Any],
    ops: list[str],
    *,
    labels: list[str] | None = None,
) -> list[Statement]:
    """The links ``terms[i] ops[i] terms[i+1]`` of a displayed chain, one statement each.

    A displayed chain ``a = b < c = d`` is a claim that every link holds; its statements are named
    ``<name>.link<i>`` and their texts quote the link (``labels[i]`` if given).
    """
    if len(terms) != len(ops) + 1:
        raise ValueError("a chain needs one more term than operators")
    out = []
    for i, op in enumerate(ops):
        a, b = terms[i], terms[i + 1]
        lab = labels[i] if labels else f"{sp.sstr(a)} {op} {sp.sstr(b)}"
        out.append(
            Statement(f"{name}.link{i + 1}", f"{text}, link {i + 1}: {lab}", variables, hypotheses, rel(a, op, b))
        )
    return out


def hypotheses_on(
    ctx: Context, hypotheses: Any, variables: Any, values: Mapping[str, Any], *, what: str
) -> Iterator[Evidence]:
    """Each named hypothesis decided on given numbers: certified when it holds, ``inapplicable``
    (naming it, with its margin) when the numbers break it."""
    from theorems.engine.numeric import decide

    for hname, h in hypotheses:
        s = Statement(f"hypothesis {hname}", hname, variables, (), h)
        r = s.relation()
        d = decide(r, values, start_prec=256, max_prec=4096)
        method = "exact" if d.backend == "exact" else "certified"
        trusts = ("exact rational arithmetic",) if method == "exact" else (f"Arb balls at {d.precision_bits} bits",)
        if d.status == "holds":
            yield Evidence(
                method,
                "holds",
                f"{what}: {hname} holds, margin {d.margin}",
                scope="given",
                trusts=trusts,
                statement=s.name,
                details={"quantities": dict(d.quantities)},
            )
        elif d.status == "fails":
            yield Evidence(
                method,
                "inapplicable",
                f"{what}: breaks {hname}, margin {d.margin} "
                f"(lhs {d.quantities.get('lhs')}, rhs {d.quantities.get('rhs')})",
                scope="given",
                trusts=trusts,
                statement=s.name,
                hypothesis=hname,
                details={"quantities": dict(d.quantities)},
            )
        else:
            yield Evidence(
                method, "inconclusive", f"{what}: {hname} {d.status}", scope="given", trusts=trusts, statement=s.name
            )


def statement_relations(*stmts: Statement) -> dict[str, Relation]:
    """Relations of statements keyed by name (for ``@claim(relations=...)``)."""
    return {s.name: s.relation() for s in stmts}


def prove_and_fuzz(
    ctx: Context,
    stmt: Statement,
    strategy: Any,
    *,
    prove: bool = True,
    try_exact: bool = False,
    examples: int | None = None,
    lemma: bool = False,
) -> Iterator[Evidence]:
    """Fuzz ``stmt`` over ``strategy`` and (if ``prove``) prove it: sympy for ``=``, z3 otherwise.

    With ``lemma=True`` the proof is recorded as a proof of a reduction of the claim (scope
    ``lemma``): it does not make the claim proved.
    """
    from dataclasses import replace

    rel = ctx.guarded(stmt.relation())
    yield fuzz(ctx, rel, strategy, statement=stmt.name, try_exact=try_exact, examples=examples)
    if not prove:
        return
    if isinstance(stmt.goal, sp.Equality):
        ev = prove_identity(stmt)
        yield replace(ev, scope="lemma") if lemma else ev
        if ev.outcome == "holds":
            return
    ev, model = z3_prove(stmt, timeout_ms=ctx.budget.z3_timeout_ms, rlimit=ctx.budget.z3_rlimit)
    yield replace(ev, scope="lemma") if lemma else ev
    if model is not None:
        w = witness_from(ctx.claim_id, rel, model, found_by="z3 model of the negation, re-decided with Arb")
        if w is not None:
            yield Evidence(
                "decision",
                "fails",
                f"z3 model of the negation of {stmt.text}, certified with Arb: margin {w.margin}",
                scope="instances",
                trusts=ev.trusts + ("the model re-decided with Arb balls from exact inputs",),
                statement=stmt.name,
                witness=w,
            )


def search(ctx: Context, stmt: Statement, strategy: Any, **kw: Any) -> Iterator[Evidence]:
    """Only search (fuzz) a statement -- for relations that involve recursions or matrices."""
    yield fuzz(ctx, stmt.relation(), strategy, statement=stmt.name, **kw)


def given(
    ctx: Context, rel: Relation | Statement, inputs: Mapping[str, Any], *, what: str = "", statement: str | None = None
) -> Evidence:
    """Decide a relation on given numbers (the thesis's): certified, exact, or inapplicable."""
    r = rel.relation() if isinstance(rel, Statement) else rel
    return check_given(ctx, r, inputs, what=what, statement=statement or r.name)


_PRINTED = re.compile(
    r"^\s*(?P<sign>[+-]?)(?P<int>\d+)(?:\.(?P<frac>\d*))?"
    r"(?:\s*(?:[eE](?P<e1>[+-]?\d+)|(?:x|\*|×)\s*10\s*\^\s*\{?(?P<e2>[+-]?\d+)\}?))?\s*$"
)


@dataclass(frozen=True)
class Printed:
    """A number as printed: its value, significant digits and half a unit of the last digit."""

    text: str
    value: Fraction
    half_ulp: Fraction
    digits: int

    @classmethod
    def parse(cls, text: str) -> Printed:
        """Parse ``"1.011e4"``, ``"1.011 x 10^4"``, ``"0.0321"``, ``"0.001"`` (no eval)."""
        m = _PRINTED.match(text)
        if not m:
            raise ValueError(f"not a printed decimal number: {text!r}")
        ip, fp = m.group("int"), m.group("frac") or ""
        exp = int(m.group("e1") or m.group("e2") or 0)
        mant = Fraction(int(ip + fp), 10 ** len(fp))
        if m.group("sign") == "-":
            mant = -mant
        value = mant * Fraction(10) ** exp
        half_ulp = Fraction(1, 2) * Fraction(10) ** (exp - len(fp))
        digits_str = (ip + fp).lstrip("0")
        return cls(text, value, half_ulp, max(len(digits_str), 1))

    def interval(self) -> tuple[Fraction, Fraction]:
        return self.value - self.half_ulp, self.value + self.half_ulp


def printed_relation(
    name: str, printed: str, compute: Callable[[Any, Mapping[str, Any]], Any], *, what: str
) -> Relation:
    """Relation: the computed value lies within half a unit of the last printed digit.

    ``margin = half_ulp - |computed - printed|`` must be ``>= 0``.
    """
    p = Printed.parse(printed)

    def fn(b: Backend, inputs: Mapping[str, Any]) -> Measure:
        v = compute(b, inputs)
        if isinstance(v, Measure):  # the computation found the inputs outside its hypotheses
            return v
        pv, h = b.num(p.value), b.num(p.half_ulp)
        return Measure(
            margin=h - abs(v - pv),
            test=">=0",
            quantities={what: v, "printed": pv, "half_unit_last_digit": h},
            scale=float(p.half_ulp) or 1.0,
        )

    return Relation(name, f"{what} = {printed} (to the {p.digits} significant digits printed)", fn)


# ---- evidence sources -----------------------------------------------------------------------------
def instance(ev: Evidence) -> Evidence:
    """A rigorous decision on given data used as *one instance* of a universal claim: scope
    ``instances`` (so it supports the claim, never certifies it)."""
    if ev.scope == "given" and ev.outcome == "holds":
        return replace(ev, scope="instances", summary=ev.summary + " (one instance of a universal claim)")
    return ev


def reduction(ev: Evidence, what: str = "") -> Evidence:
    """A proof of a *reduction* of the claim (its scalar core, a limit its bound relies on): it must
    not make the claim proved (scope ``lemma``)."""
    note = f" [proof of a reduction{': ' + what if what else ''}; does not prove the claim]"
    return replace(ev, scope="lemma", summary=ev.summary + note)


@dataclass(frozen=True)
class Given:
    """Decide ``relation`` on the given numbers ``inputs`` (described by ``what``).

    With ``instance=True`` (the default) the numbers are one instance of a universal claim: a holding
    decision supports the claim (scope ``instances``); with ``instance=False`` the claim is about these
    numbers (an example's parameters, a printed value) and a holding decision certifies it.  A failing
    decision is a witness either way.
    """

    relation: Relation
    inputs: Mapping[str, Any]
    what: str = ""
    instance: bool = True
    role: str = "statement"

    @staticmethod
    def each(items: Iterable[tuple[Any, ...]], *, instance: bool = True) -> list[Given]:
        """One :class:`Given` per ``(relation, inputs)`` or ``(relation, inputs, what)``."""
        return [Given(item[0], item[1], item[2] if len(item) > 2 else "", instance=instance) for item in items]

    @property
    def relations(self) -> tuple[Relation, ...]:
        return (self.relation,)

    def describe(self) -> tuple[str, str]:
        on = f" ({self.what})" if self.what else ""
        kind = "one instance of the universal claim" if self.instance else "the claim's own numbers"
        return (f"{self.relation.text}: decided on given numbers{on}, {kind}", self.relation.trust)

    def evidence(self, ctx: Context) -> Iterator[Evidence]:
        ev = given(ctx, self.relation, self.inputs, what=self.what)
        ev = instance(ev) if self.instance else ev
        yield replace(ev, role=self.role) if self.role != ev.role else ev


_STRATEGIES: dict[tuple[int, int], Any] = {}


def strategy_for(strategy: Any, ctx: Context) -> Any:
    """``strategy`` itself, or the strategy ``strategy(ctx)`` builds for the budget's tier (built once)."""
    if not callable(strategy):
        return strategy
    key = (id(strategy), int(ctx.budget.tier))
    if key not in _STRATEGIES:
        _STRATEGIES[key] = (strategy, strategy(ctx))  # the factory is kept alive, so its id stays its own
    return _STRATEGIES[key][1]


@dataclass(frozen=True)
class Fuzzed:
    """Search ``relation`` for a refutation over ``strategy`` (:func:`theorems.engine.fuzz.fuzz`).

    ``strategy`` is a hypothesis strategy, or a function of the context that returns one (sizes and
    horizons that follow the budget: ``lambda ctx: cases(length=(1, ctx.budget.scaled(10, 60, 120)))``,
    built once per budget tier); ``note`` states the regime it reaches.
    ``examples`` (an int, or a function of the context) overrides the budget's case count;
    ``role="justification"`` marks a relation that decides the argument given for the display rather
    than the display (its failure makes a true display ``unjustified``); the other options are those
    of :func:`~theorems.engine.fuzz.fuzz`.  The candidates evaluated shrinking a
    counterexample is the budget's ``shrink_steps`` unless given.
    """

    relation: Relation
    strategy: Any
    options: Mapping[str, Any] = field(default_factory=dict)
    role: str = "statement"

    @staticmethod
    def each(items: Iterable[tuple[Any, ...]]) -> list[Fuzzed]:
        """One :class:`Fuzzed` per ``(relation, strategy)`` or ``(relation, strategy, options)``."""
        return [Fuzzed(item[0], item[1], **(dict(item[2]) if len(item) > 2 else {})) for item in items]

    def __init__(self, relation: Relation, strategy: Any, *, role: str = "statement", **options: Any):
        object.__setattr__(self, "relation", relation)
        object.__setattr__(self, "strategy", strategy)
        object.__setattr__(self, "options", dict(options))
        object.__setattr__(self, "role", role)

    @property
    def relations(self) -> tuple[Relation, ...]:
        return (self.relation,)

    def describe(self) -> tuple[str, str]:
        role = " (the argument given for it)" if self.role == "justification" else ""
        return (
            f"{self.relation.text}{role}: searched for a counterexample over generated cases",
            f"hypothesis cases (seeded, steered to small slack); {self.relation.trust}",
        )

    def evidence(self, ctx: Context) -> Iterator[Evidence]:
        opts = dict(self.options)
        if callable(opts.get("examples")):
            opts["examples"] = opts["examples"](ctx)
        opts.setdefault("shrink_steps", ctx.budget.shrink_steps)
        ev = fuzz(ctx, self.relation, strategy_for(self.strategy, ctx), statement=self.relation.name, **opts)
        yield replace(ev, role=self.role) if self.role != ev.role else ev


@dataclass(frozen=True)
class Proved:
    """Quick-check ``statement`` by fuzzing it over ``strategy`` and prove it (:func:`prove_and_fuzz`:
    sympy for an identity, z3 for an inequality; a z3 model of the negation certified with Arb is a
    witness).  ``prove=False`` only fuzzes; ``try_exact`` decides cases in exact rationals first."""

    statement: Statement
    strategy: Any
    prove: bool = True
    try_exact: bool = False

    @property
    def relations(self) -> tuple[Relation, ...]:
        return (self.statement.relation(),)

    def describe(self) -> tuple[str, str]:
        how = "proved (sympy for an identity, z3 otherwise) and quick-checked" if self.prove else "quick-checked"
        return (
            f"{self.statement.text}: {how} over generated cases",
            ("sympy or z3 (QF_NRA); " if self.prove else "") + "hypothesis cases decided with Arb balls",
        )

    def evidence(self, ctx: Context) -> Iterator[Evidence]:
        yield from prove_and_fuzz(ctx, self.statement, self.strategy, prove=self.prove, try_exact=self.try_exact)


@dataclass(frozen=True)
class Computed:
    """A check written as a function ``fn(ctx)`` that yields evidence (a trajectory run exactly, a
    symbolic limit, a construction); its docstring says what it computes and ``trust`` what that
    rests on.  ``relations`` are those its witnesses name."""

    fn: Callable[[Any], Iterable[Evidence] | None]
    trust: str = ""
    relations: tuple[Relation, ...] = ()

    def describe(self) -> tuple[str, str]:
        import inspect

        doc = inspect.cleandoc(self.fn.__doc__ or "").split("\n\n", 1)[0]
        return (" ".join(doc.split()) or self.fn.__name__, self.trust)

    def evidence(self, ctx: Context) -> Iterator[Evidence]:
        out = self.fn(ctx)
        if out is not None:
            yield from out

"""Declaring a claim checked by relations: fuzzed, decided on given numbers, plus extra evidence.

:func:`declare` is :func:`theorems.engine.claims.claim` with the common check body of chapters 2 and 4:
every ``(relation, strategy[, options])`` in ``fuzzed`` is searched with :func:`theorems.engine.fuzz.fuzz`
(each case decided rigorously, ``target`` steering to the smallest slack); every
``(relation, inputs, what)`` in ``given`` is decided on those numbers; ``extra(ctx)`` yields any
further evidence (proofs, exact limits, Monte Carlo, simulations).  Every relation used is
registered with the claim, so a witness names it and ``ltf replay`` finds it.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from dataclasses import replace
from typing import Any

from theorems.engine.claims import Relation, claim
from theorems.engine.evidence import Evidence
from theorems.engine.fuzz import fuzz
from theorems.thesis.common.checks import given as given_check

__all__ = ["declare", "instance", "reduction"]


def instance(ev: Evidence) -> Evidence:
    """A rigorous decision on given data used as *one instance* of a universal claim: scope
    ``instances`` (so it supports the claim, never certifies it)."""
    if ev.scope == "given" and ev.outcome == "holds":
        return replace(ev, scope="instances", summary=ev.summary + " (one instance of a universal claim)")
    return ev


def shrink_seconds(ctx: Any) -> float:
    """Time allowed to shrink a counterexample: 0.75 s quick, 10 s standard, 60 s deep (a shrunk
    witness is nicer, not more valid: any certified failing input refutes)."""
    return {"quick": 0.75, "standard": 10.0}.get(ctx.budget.name, 60.0)


def reduction(ev: Evidence, what: str = "") -> Evidence:
    """A proof of a *reduction* of the claim (its scalar core, a limit its bound relies on): it must
    not make the claim proved.  Scope ``lemma`` where the engine knows it, else ``instances``."""
    from theorems.engine.evidence import SCOPES

    scope = "lemma" if "lemma" in SCOPES else "instances"
    note = f" [proof of a reduction{': ' + what if what else ''}; does not prove the claim]"
    return replace(ev, scope=scope, summary=ev.summary + note)


def declare(
    cid: str,
    *,
    doc: str,
    fuzzed: Sequence[tuple[Any, ...]] = (),
    given: Sequence[tuple[Relation, Mapping[str, Any], str]] = (),
    given_is_instance: bool = True,
    extra: Callable[[Any], Iterable[Evidence]] | None = None,
    relations: Iterable[Relation] = (),
    **declaration: Any,
) -> Callable[[Any], Iterator[Evidence]]:
    """Declare claim ``cid`` (keywords of :func:`theorems.engine.claims.claim`) with the check described above."""
    rels: dict[str, Relation] = {}
    for item in fuzzed:
        rels[item[0].name] = item[0]
    for r, _, _ in given:
        rels[r.name] = r
    for r in relations:
        rels[r.name] = r

    def check(ctx: Any) -> Iterator[Evidence]:
        for rel, inputs, what in given:  # given numbers first: their witnesses are the simplest
            ev = given_check(ctx, rel, inputs, what=what)
            yield instance(ev) if given_is_instance else ev
        for item in fuzzed:
            rel, strat = item[0], item[1]
            opts = dict(item[2]) if len(item) > 2 else {}
            if "examples" in opts and callable(opts["examples"]):
                opts["examples"] = opts["examples"](ctx)
            opts.setdefault("shrink_seconds", shrink_seconds(ctx))
            yield fuzz(ctx, rel, strat, statement=rel.name, **opts)
        if extra is not None:
            yield from extra(ctx)

    check.__doc__ = doc
    check.__name__ = check.__qualname__ = "check_" + cid.replace(".", "_").replace("-", "_")
    claim(cid, relations=rels, **declaration)(check)
    return check

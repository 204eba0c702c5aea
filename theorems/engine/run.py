"""The verdict engine: run the checks of the selected claims under a budget and decide verdicts.

Budgets and the :class:`~theorems.engine.budget.Context` every check receives are in
:mod:`theorems.engine.budget`.  :func:`run_claims` runs the checks of the selected claims
(:meth:`~theorems.engine.claims.Claim.evidence`: the declared sources, then the body), decides each
verdict from its evidence (:mod:`theorems.engine.evidence`), writes the witnesses of refutations
and finds the proof gaps.
"""

from __future__ import annotations

import time
import traceback
from collections.abc import Callable, Iterable
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from theorems.engine.budget import Budget, Context, budget_named
from theorems.engine.claims import Claim, Registry
from theorems.engine.evidence import FINDINGS, Evidence, claim_verdict, proof_gaps, roll_up
from theorems.engine.witness import write_witness

__all__ = ["ClaimResult", "Report", "run_claims", "run_registry"]


@dataclass(frozen=True)
class ClaimResult:
    claim: Claim
    verdict: str
    evidence: tuple[Evidence, ...]
    errors: tuple[str, ...] = ()
    proof_gap: tuple[str, ...] = ()
    elapsed: float = 0.0
    requested: bool = True
    #: the verdict of the claim's own evidence, before the claims it uses are taken into account
    own_verdict: str = ""
    #: for an ``ill-formed`` headline: the ill-formed claims it rests on
    rests_on: tuple[str, ...] = ()

    @property
    def finding(self) -> bool:
        """Whether this is a finding about the thesis: refuted, unjustified or ill-formed as printed
        (a labelled variant's failure never is)."""
        return self.verdict == self.own_verdict and self.verdict in FINDINGS and not self.claim.variant

    @property
    def witnesses(self) -> list[str]:
        return [e.witness.path for e in self.evidence if e.witness is not None and e.witness.path]


@dataclass(frozen=True)
class Report:
    results: tuple[ClaimResult, ...]
    budget: str
    seed: int
    elapsed: float
    started: str

    def by_verdict(self, *, variants: bool = False) -> dict[str, int]:
        """Headline verdict counts of the thesis's claims (``variants=True``: of the labelled variants)."""
        out: dict[str, int] = {}
        for r in self.results:
            if bool(r.claim.variant) == variants:
                out[r.verdict] = out.get(r.verdict, 0) + 1
        return out

    def findings(self) -> list[ClaimResult]:
        """The findings about the thesis: claims refuted, unjustified or ill-formed as printed."""
        return [r for r in self.results if r.finding]

    def get(self, claim_id: str) -> ClaimResult:
        for r in self.results:
            if r.claim.id == claim_id:
                return r
        raise KeyError(claim_id)


def _run_one(claim: Claim, ctx: Context, witness_dir: Path | None) -> ClaimResult:
    t0 = time.perf_counter()
    errors: list[str] = []
    evs: list[Evidence] = []
    try:
        for ev in claim.evidence(ctx):
            if not isinstance(ev, Evidence):
                raise TypeError(f"check yielded {type(ev).__name__}, not Evidence")
            if ev.witness is not None and ev.witness.relation not in claim.relations:
                raise TypeError(f"a witness names relation {ev.witness.relation!r}, not declared by the claim")
            evs.append(ev)
    except Exception as exc:  # a check that raises is an engine error, reported, never a verdict
        tb = traceback.format_exception_only(type(exc), exc)[-1].strip()
        errors.append(f"check raised {tb}")
        errors.append("".join(traceback.format_tb(exc.__traceback__)[-3:]).strip())
    if not errors:
        verdict, why = claim_verdict(evs, form=claim.form)
        errors.extend(why)
    else:
        verdict = "error"
    if witness_dir is not None:
        seen: dict[str, int] = {}
        for i, ev in enumerate(evs):
            if ev.witness is not None:
                n = seen.get(ev.witness.relation, 0)
                seen[ev.witness.relation] = n + 1
                path = write_witness(ev.witness, witness_dir, index=n)
                evs[i] = ev.with_witness_path(str(path))
    return ClaimResult(claim, verdict, tuple(evs), tuple(errors), (), time.perf_counter() - t0, own_verdict=verdict)


def run_claims(
    claims: Iterable[Claim],
    *,
    budget: Budget | str = "standard",
    seed: int = 0,
    witness_dir: str | Path | None = "witnesses",
    requested: Iterable[str] | None = None,
    progress: Callable[[Claim, ClaimResult | None], None] | None = None,
) -> Report:
    """Run every claim's check, decide verdicts and proof gaps; return a :class:`Report`."""
    b = budget_named(budget) if isinstance(budget, str) else budget
    started = time.strftime("%Y-%m-%dT%H:%M:%S%z")
    t0 = time.perf_counter()
    claims = list(claims)
    req = set(requested) if requested is not None else {c.id for c in claims}
    wd = Path(witness_dir) if witness_dir is not None else None
    results: list[ClaimResult] = []
    for c in claims:
        if progress is not None:
            progress(c, None)
        ctx = Context(budget=b, seed=int(seed), claim_id=c.id, relations=c.relations)
        r = _run_one(c, ctx, wd)
        r = replace(r, requested=c.id in req)
        results.append(r)
        if progress is not None:
            progress(c, r)
    uses = {r.claim.id: r.claim.uses for r in results}
    heads = roll_up({r.claim.id: r.own_verdict for r in results}, uses)
    results = [replace(r, verdict=heads[r.claim.id][0], rests_on=heads[r.claim.id][1]) for r in results]
    gaps = proof_gaps({r.claim.id: r.verdict for r in results}, uses)
    results = [replace(r, proof_gap=tuple(gaps.get(r.claim.id, ()))) for r in results]
    return Report(tuple(results), b.name, int(seed), time.perf_counter() - t0, started)


def run_registry(registry: Registry, **kw: Any) -> Report:
    """Run every claim of a registry (tests use this with their own registry)."""
    return run_claims(list(registry), **kw)

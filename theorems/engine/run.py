"""The verdict engine: run the checks of the selected claims under a budget and decide verdicts.

Budgets
-------
=========  ========  ===========  ================  ====================================
budget     fuzz      z3 timeout   simulations       use
=========  ========  ===========  ================  ====================================
quick      40 cases  10 s         8 seeds (1)       ``ltf verify --budget quick`` (CI, <= 60 s/chapter)
standard   400       60 s         32 seeds          default
deep       4000      300 s        64 seeds (2)      long fuzzing (hours)
=========  ========  ===========  ================  ====================================

Simulations (:mod:`theorems.thesis.common.behaviour`) run the scenarios' horizons; (1) a claim may shorten a
horizon in the quick budget and says so in its evidence; (2) plus high-precision cross-checks.

A :class:`Context` is passed to every check: it carries the budget, the seed (every random choice
derives from ``seed`` and the claim id, so a run is reproducible claim by claim), and helpers.
"""

from __future__ import annotations

import hashlib
import time
import traceback
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

from theorems.engine.claims import Claim, Registry
from theorems.engine.evidence import Evidence, claim_verdict, proof_gaps
from theorems.engine.witness import write_witness

__all__ = ["Budget", "BUDGETS", "Context", "ClaimResult", "Report", "run_claims"]


@dataclass(frozen=True)
class Budget:
    """How hard the checks work (see the table in the module docstring)."""

    name: str
    examples: int
    z3_timeout_ms: int
    mc_factor: int = 1
    long: bool = False

    def scaled(self, quick: int, standard: int | None = None, deep: int | None = None) -> int:
        """A size chosen per budget: ``quick`` / ``standard`` / ``deep`` values (defaults x10, x100)."""
        if self.name == "quick":
            return quick
        if self.name == "standard":
            return standard if standard is not None else 10 * quick
        return deep if deep is not None else 100 * quick


BUDGETS: dict[str, Budget] = {
    "quick": Budget("quick", examples=40, z3_timeout_ms=10_000),
    "standard": Budget("standard", examples=400, z3_timeout_ms=60_000, mc_factor=1),
    "deep": Budget("deep", examples=4000, z3_timeout_ms=300_000, mc_factor=10, long=True),
}


@dataclass
class Context:
    """What a check receives: budget, seed, the claim being checked, seeded randomness."""

    budget: Budget
    seed: int = 0
    claim_id: str = ""
    notes: list[str] = field(default_factory=list)

    def seed_for(self, key: str) -> int:
        """A 32-bit seed derived from the run's seed and ``key`` (stable across runs and machines)."""
        h = hashlib.sha256(f"{self.seed}:{key}".encode()).digest()
        return int.from_bytes(h[:4], "little")

    def rng(self, key: str = "") -> np.random.Generator:
        return np.random.default_rng(self.seed_for(f"{self.claim_id}:{key}"))

    def note(self, text: str) -> None:
        self.notes.append(text)


@dataclass(frozen=True)
class ClaimResult:
    claim: Claim
    verdict: str
    evidence: tuple[Evidence, ...]
    errors: tuple[str, ...] = ()
    proof_gap: tuple[str, ...] = ()
    elapsed: float = 0.0
    requested: bool = True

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

    def by_verdict(self) -> dict[str, int]:
        out: dict[str, int] = {}
        for r in self.results:
            out[r.verdict] = out.get(r.verdict, 0) + 1
        return out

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
        for ev in claim.check(ctx):
            if not isinstance(ev, Evidence):
                raise TypeError(f"check yielded {type(ev).__name__}, not Evidence")
            evs.append(ev)
    except Exception as exc:  # a check that raises is an engine error, reported, never a verdict
        tb = traceback.format_exception_only(type(exc), exc)[-1].strip()
        errors.append(f"check raised {tb}")
        errors.append("".join(traceback.format_tb(exc.__traceback__)[-3:]).strip())
    if not errors:
        verdict, why = claim_verdict(evs)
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
    return ClaimResult(claim, verdict, tuple(evs), tuple(errors), (), time.perf_counter() - t0)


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
    b = BUDGETS[budget] if isinstance(budget, str) else budget
    started = time.strftime("%Y-%m-%dT%H:%M:%S%z")
    t0 = time.perf_counter()
    claims = list(claims)
    req = set(requested) if requested is not None else {c.id for c in claims}
    wd = Path(witness_dir) if witness_dir is not None else None
    results: list[ClaimResult] = []
    for c in claims:
        if progress is not None:
            progress(c, None)
        ctx = Context(budget=b, seed=int(seed), claim_id=c.id)
        r = _run_one(c, ctx, wd)
        r = replace(r, requested=c.id in req)
        results.append(r)
        if progress is not None:
            progress(c, r)
    verdicts = {r.claim.id: r.verdict for r in results}
    gaps = proof_gaps(verdicts, {r.claim.id: r.claim.uses for r in results})
    results = [replace(r, proof_gap=tuple(gaps.get(r.claim.id, ()))) for r in results]
    return Report(tuple(results), b.name, int(seed), time.perf_counter() - t0, started)


def run_registry(registry: Registry, **kw: Any) -> Report:
    """Run every claim of a registry (tests use this with their own registry)."""
    return run_claims(list(registry), **kw)

"""Budgets: how hard the checks work, as typed fields; and the :class:`Context` a check receives.

=========  ========  ===========  =============  ============  =========================================
budget     fuzz      z3 rlimit    simulations    shrinking     use
=========  ========  ===========  =============  ============  =========================================
quick      40 cases  2e7          8 seeds (1)    100 steps     ``ltf verify --budget quick`` (CI)
standard   400       1e8          32 seeds       1000 steps    default
deep       4000      5e8          64 seeds (2)   5000 steps    long fuzzing (hours)
=========  ========  ===========  =============  ============  =========================================

(1) ``short_horizons``: a claim may shorten a scenario's horizon and says so in its evidence;
(2) ``cross_checks``: plus high-precision cross-checks of simulations.  Every limit is a count
(cases, z3 resource units, seeds, shrink candidates), never a time, so a verdict and its witness
depend on the seed and the claim only; z3 also has a wall-clock safety net far beyond its resource
limit.  Every size a check picks
per budget goes through :meth:`Budget.scaled`, which reads the budget's ``tier`` -- a field, never its
name -- so a custom budget states which tier's sizes it uses.
"""

from __future__ import annotations

import hashlib
from collections.abc import Mapping
from dataclasses import dataclass, field
from enum import IntEnum
from typing import Any

import numpy as np

__all__ = ["Tier", "Budget", "BUDGETS", "budget_named", "Context"]


class Tier(IntEnum):
    """The size class of a budget: which of a check's per-budget sizes it uses."""

    QUICK = 0
    STANDARD = 1
    DEEP = 2


@dataclass(frozen=True)
class Budget:
    """How hard the checks work (see the table in the module docstring).

    Attributes
    ----------
    name : str
        A label for reports; it decides nothing.
    tier : Tier
        Which of a check's per-budget sizes to use (:meth:`scaled`).
    examples : int
        Fuzzed cases per relation (a check may scale its own count with :meth:`scaled`).
    z3_timeout_ms : int
        Wall-clock safety net of one z3 check (far beyond ``z3_rlimit``; it should never be reached).
    z3_rlimit : int
        Resource limit of one z3 check (z3's deterministic step count: the outcome of a proof does
        not depend on the machine's load).
    seeds : int
        Noise realisations of a simulated behaviour.
    shrink_steps : int
        Candidates evaluated while shrinking a counterexample found by fuzzing (a count, so that a
        witness depends on the seed and the claim only, never on the machine's load).
    short_horizons : bool
        Claims may shorten long scenario horizons (and say so).
    cross_checks : bool
        Run the high-precision cross-checks of simulations.
    """

    name: str
    tier: Tier
    examples: int
    z3_timeout_ms: int
    z3_rlimit: int = 20_000_000
    seeds: int = 8
    shrink_steps: int = 100
    short_horizons: bool = False
    cross_checks: bool = False

    def __post_init__(self) -> None:
        if not isinstance(self.tier, Tier):
            raise TypeError(f"Budget.tier: expected a Tier, found {self.tier!r}")
        for f in ("examples", "z3_timeout_ms", "z3_rlimit", "seeds", "shrink_steps"):
            v = getattr(self, f)
            if not isinstance(v, int) or isinstance(v, bool) or v < 1:
                raise ValueError(f"Budget.{f}: expected a positive integer, found {v!r}")

    def scaled(self, quick: int, standard: int | None = None, deep: int | None = None) -> int:
        """A size chosen by the budget's tier: ``quick`` / ``standard`` / ``deep`` (defaults x10, x100)."""
        sizes = (quick, 10 * quick if standard is None else standard, 100 * quick if deep is None else deep)
        return sizes[self.tier]


BUDGETS: dict[str, Budget] = {
    "quick": Budget(
        "quick", Tier.QUICK, examples=40, z3_timeout_ms=120_000, z3_rlimit=20_000_000, seeds=8, short_horizons=True
    ),
    "standard": Budget(
        "standard",
        Tier.STANDARD,
        examples=400,
        z3_timeout_ms=600_000,
        z3_rlimit=100_000_000,
        seeds=32,
        shrink_steps=1000,
    ),
    "deep": Budget(
        "deep",
        Tier.DEEP,
        examples=4000,
        z3_timeout_ms=3_000_000,
        z3_rlimit=500_000_000,
        seeds=64,
        shrink_steps=5000,
        cross_checks=True,
    ),
}


def budget_named(name: str) -> Budget:
    """The budget called ``name``; an unknown name is an error (no fallback to another budget)."""
    try:
        return BUDGETS[name]
    except KeyError:
        raise ValueError(f"unknown budget {name!r} (choose from {', '.join(BUDGETS)})") from None


@dataclass
class Context:
    """What a check receives: budget, seed, the claim being checked, seeded randomness."""

    budget: Budget
    seed: int = 0
    claim_id: str = ""
    notes: list[str] = field(default_factory=list)
    #: the claim's relations, guarded by its hypotheses (see :meth:`guarded`)
    relations: Mapping[str, Any] = field(default_factory=dict)

    def guarded(self, rel: Any) -> Any:
        """The claim's own version of ``rel``: preceded by the claim's hypotheses (an input outside them
        is outside, never a counterexample).  A relation the claim did not declare is returned as is."""
        name = getattr(rel, "name", None)
        return self.relations.get(name, rel) if isinstance(name, str) else rel

    def seed_for(self, key: str) -> int:
        """A 32-bit seed derived from the run's seed and ``key`` (stable across runs and machines)."""
        h = hashlib.sha256(f"{self.seed}:{key}".encode()).digest()
        return int.from_bytes(h[:4], "little")

    def rng(self, key: str = "") -> np.random.Generator:
        return np.random.default_rng(self.seed_for(f"{self.claim_id}:{key}"))

    def note(self, text: str) -> None:
        self.notes.append(text)

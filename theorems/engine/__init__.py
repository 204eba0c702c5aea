"""The verdict engine: claims and their registry, evidence and verdicts, budgets, runs, witnesses,
reports -- the verdict core.  The command line, the site and the figures are the application,
:mod:`theorems.app`.

Modules: :mod:`~theorems.engine.claims` (declaring a claim with :func:`claim`, relations, the
registry, :func:`load_all`), :mod:`~theorems.engine.evidence` (evidence and the verdict rules),
:mod:`~theorems.engine.budget` (typed budgets, the check's :class:`Context`),
:mod:`~theorems.engine.run` (running checks), :mod:`~theorems.engine.numeric` (deciding a relation
rigorously), :mod:`~theorems.engine.fuzz` (searching for refutations),
:mod:`~theorems.engine.witness` (witness files and replay), :mod:`~theorems.engine.report`
(JSON, table, Markdown, JUnit), :mod:`~theorems.engine.sources` (the evidence sources of a claim),
:mod:`~theorems.engine.symbolic` and :mod:`~theorems.engine.decision` (sympy and z3 proofs),
:mod:`~theorems.engine.simulation` (behaviours measured by seeded simulation) and
:mod:`~theorems.engine.stochastic` (confidence intervals).
"""

from theorems.engine.budget import BUDGETS, Budget, Context, Tier
from theorems.engine.claims import (
    REGISTRY,
    TEMPLATE_SECTIONS,
    Claim,
    ClaimError,
    EvidenceSource,
    Measure,
    Ref,
    Registry,
    Relation,
    claim,
    claim_modules,
    load_all,
    module_of,
    relation,
    table,
)
from theorems.engine.evidence import VERDICTS, Evidence, Witness
from theorems.engine.run import ClaimResult, Report, run_claims, run_registry

__all__ = [
    "claim",
    "table",
    "module_of",
    "relation",
    "Measure",
    "Relation",
    "Ref",
    "Claim",
    "ClaimError",
    "EvidenceSource",
    "Registry",
    "REGISTRY",
    "load_all",
    "claim_modules",
    "TEMPLATE_SECTIONS",
    "Evidence",
    "Witness",
    "VERDICTS",
    "Budget",
    "BUDGETS",
    "Tier",
    "Context",
    "run_claims",
    "run_registry",
    "Report",
    "ClaimResult",
]

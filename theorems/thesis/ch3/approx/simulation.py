"""Section 3.6: (3.38)-(3.39) against (3.3)-(3.4) on the examples' data, measured by simulation
(readings as in :mod:`theorems.thesis.common.reconvergence`).
"""

from __future__ import annotations

from typing import Any

from theorems.engine.claims import claim
from theorems.engine import simulation as bh
from theorems.thesis.common.reconvergence import (
    RHO,
    SEEDS_TEXT,
    ScenarioRuns,
    ex2_inputs,
    similar_to_rls,
    std_inputs,
)

# ---- Section 3.6: (3.38)-(3.39) against (3.3)-(3.4) on the examples' data --------------------
APPROX_1 = bh.seed_relation(
    "approx-example1",
    "example1: (3.38)-(3.39) and (3.3)-(3.4) (lambda = 0.999) estimates similar: rho < 1",
    "example1",
    ("rls", "rec-3.38"),
    similar_to_rls("rec-3.38"),
)

APPROX_2 = bh.seed_relation(
    "approx-example2",
    "example2: (3.38)-(3.39) and (3.3)-(3.4) (lambda = 0.999) estimates similar: rho < 1",
    "example2",
    ("rls", "rec-3.38"),
    similar_to_rls("rec-3.38"),
)


@claim(
    "ch3.approx.examples-3-38",
    chapter=3,
    kind="example",
    form="behaviour",
    section="3.6",
    label="Section 3.6 (approximation of RLS by MRLS)",
    equations=("(3.3)", "(3.4)", "(3.38)", "(3.39)"),
    statement="For lambda ~ 1, this difference is small, and the examples in Section VIII show that (3.38), (3.39) numerically approximate (3.3), (3.4).",
    reading=f"(3.38)-(3.39) with lambda = 0.999 (run as MRLS with alpha = 1, gamma = 1/lambda, beta = delta = 0, eps_k = lambda, eta_k = 1, which is (3.38)-(3.39) term by term) and RLS (3.3)-(3.4) with lambda = 0.999, both from P_0 = 100 I, on the data of Example 1 (section 3.8, the example of MRLS approximating RLS) and of Example 2 (section 3.9: 'Section VIII' in the paper's numbering, where Sections VII-IX are the three examples): {RHO} with A = (3.38)-(3.39) is below 1 on each. Example 2 is noise free with a deterministic input (one run); on Example 1: "
    + SEEDS_TEXT,
    uses=("ch3.approx.eps-eta-choice.corrected",),
    checks=[ScenarioRuns(((APPROX_1, std_inputs("example1")), (APPROX_2, ex2_inputs())))],
)
def check_examples_3_38(ctx: Any) -> Any:
    """(3.38)-(3.39) against (3.3)-(3.4) on the examples' data.

    Statement
    ---------
    As printed (the claim's ``statement`` quotes it).

    Checks
    ------
    Simulation on Examples 1 and 2.

    Trust
    -----
    float64 simulation of the scenario (estimators.run, fused kernels), seeded and re-run by replay;
    over noise realisations a 95% Wilson interval in Arb balls; supported at best, never proved.

    Notes
    -----
    No example of the thesis runs (3.38)-(3.39): the examples run MRLS (3.45), (3.46), (3.50), (3.54); 'Section VIII' is Example 2 in the paper's numbering while the conclusions cite 'Section VII' for the approximation.
    """

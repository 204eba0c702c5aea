"""Sections 3.6 and 3.8-3.10: the behaviours Examples 1-3 describe, measured by simulation.

Each sentence of the examples that describes a run ("Figure 3.1 shows the similarity ...",
"RLS and MRLS quickly converge ... reconverge after approximately 20,000 steps", "the RLS
covariance diverges", ...) is a claim whose vague words are read as explicit relations on the
runs of the scenarios of :mod:`estimators.scenarios` (see :mod:`theorems.thesis.common.behaviour` for how runs
are made, shared, decided over seeds and replayed).  The readings, stated in each claim:

* **converged** -- the thesis prints no criterion: a printed statement is decided over the family
  :data:`theorems.thesis.common.examples3.CRITERIA` of :class:`estimators.systems.ReconvergenceCriterion`
  (relative error ``r_j = ||theta_j - theta_j^true|| / ||theta_j^true||`` at most 1 %, 2 %, 5 % or
  10 % for 1, 10 or 100 consecutive estimates before the next change; steps counted from the
  segment's start) and holds if it holds under one of them; the scenarios' default (5 %, hold 10)
  alone is used by labelled variants only;
* **quickly** -- within the memory length ``1 / (1 - lambda) = 1000`` steps of RLS with the
  examples' ``lambda = 0.999``;
* **approximately N** -- within N at the precision printed (one significant digit for
  "20,000": ``[15,000, 25,000]``, the engine's rule for printed numbers);
* **similar / different responses** -- ``rho = RMS_j ||theta^A_j - theta^RLS_j|| / RMS_j
  ||theta^RLS_j - theta_j^true||`` (both over the whole run) below / above 1: the two estimates
  differ by less / more than RLS differs from the true parameters;
* **diverges** -- after the loss of persistency the covariance grows beyond the initial
  covariance (``lambda_max(P_j) > lambda_max(P_0) = 100``, the prior uncertainty), and the
  estimate gets farther from the truth than the initial guess ``theta_0 = 0`` (``r_j > r_0 = 1``),
  within the horizon;
* **close to zero** -- at least two orders of magnitude below the printed initial covariance:
  ``lambda_max(P_j) <= 10^-2 lambda_max(P_0)``;
* **close to the converged values** -- ``||theta_j - theta_loss|| / ||theta^true|| <= 5 %`` (the
  criterion's threshold) for every estimate after the loss, ``theta_loss`` the estimate when
  persistency is lost;
* **covariance bounds observed** -- every eigenvalue of every simulated ``P_k`` inside the bounds
  ((3.14) for MRLS, (3.6)-(3.7) for EFRA) up to float64 rounding
  (:func:`theorems.thesis.common.behaviour.rounding_allowance`).

The printed ``P_0 = 100 I`` breaks (3.8) for EFRA (3.49)=(3.53) and (3.16) for MRLS (3.46) and
(3.54)-(3.55): their first update already makes ``P_1`` indefinite (certified by the claims
``ch3.ex*.{efra,mrls}-covariance``).  A sentence about such a run is declared twice: as printed
(``inapplicable``: the hypothesis it breaks, and the divergence at the first update) and for the
scenarios' labelled variant that starts at the largest ``P_0`` its theorem allows (``efra@nu``:
``P_0 = nu I``; ``mrls-3.46@sigma0``, ``mrls@sigma0``: ``P_0 = sigma(0) I``), the variant stated in
the claim's reading.

``uses`` links a claim only to what it rests on: the printed EFRA runs to the ill-formed (3.10)
(``ch3.efra.update-well-formed``: the run is defined by it), ``ch3.approx.examples-3-38`` to the
identity that MRLS with those coefficients is (3.38)-(3.39); the certificates of the first update and
the parameter checks are referred to (``about=``), not rested on.  Runs from a ``P_0``, a criterion,
a band or a horizon we chose are labelled variants (``variant=``), never findings.  An observation of a run does not rest
on a theorem's proof, so a refuted proof step of Theorem 3.1 (MRLS) is no gap in it; the readings
name the related claims instead.
"""

from __future__ import annotations

from typing import Any

from theorems.engine.claims import claim
from theorems.thesis.common import behaviour as bh
from theorems.thesis.common.examples3 import (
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

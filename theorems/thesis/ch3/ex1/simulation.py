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
    rho_ratio,
    similar_to_rls,
    std_inputs,
    within_bounds,
)


def _different(a: str):
    def per_seed(runs, inputs):
        rho = rho_ratio(runs, a)
        return rho - 1.0, {f"rho ({a} vs rls), per seed": [round(float(v), 4) for v in rho]}

    return per_seed


# ---- Example 1 (section 3.8) -----------------------------------------------------------------
EX1 = {"chapter": 3, "section": "3.8", "label": "Example 1"}

SIM_345 = bh.seed_relation(
    "similar-3-45",
    "example1: MRLS (3.45) and RLS (lambda = 0.999) estimates similar: rho < 1",
    "example1",
    ("rls", "mrls-3.45"),
    similar_to_rls("mrls-3.45"),
)


@claim(
    "ch3.ex1.sim.similarity-3-45",
    kind="example",
    form="behaviour",
    **EX1,
    equations=("(3.43)", "(3.44)", "(3.45)"),
    statement="Figure 3.1 shows the similarity between the responses for RLS and MRLS (3.45) (lambda = 0.999, P_0 = 100, theta_0 = 0).",
    reading=f"Printed configuration (RLS lambda = 0.999 and MRLS (3.45), both from P_0 = 100 I; (3.45) satisfies Theorem 3.1 (MRLS) with it). 'Similarity of the responses' (the parameter estimates of Figure 3.1(a)): {RHO} with A = MRLS (3.45) is below 1, i.e. MRLS differs from RLS by less than RLS differs from the true parameters. "
    + SEEDS_TEXT,
    checks=[ScenarioRuns(((SIM_345, std_inputs("example1")),))],
)
def check_sim_similarity_3_45(ctx: Any) -> Any:
    """Example 1, (3.45): RLS and MRLS estimates compared.

    Statement
    ---------
    As printed (the claim's ``statement`` quotes it).

    Checks
    ------
    Simulation over seeds (theorems.thesis.common.behaviour).

    Trust
    -----
    float64 simulation of the scenario (estimators.run, fused kernels), seeded and re-run by replay;
    over noise realisations a 95% Wilson interval in Arb balls; supported at best, never proved.
    """


SIM_346 = bh.seed_relation(
    "different-3-46",
    "example1: MRLS (3.46) and RLS estimates differ: rho > 1",
    "example1",
    ("rls", "mrls-3.46"),
    _different("mrls-3.46"),
)


@claim(
    "ch3.ex1.sim.difference-3-46",
    kind="example",
    form="behaviour",
    **EX1,
    equations=("(3.46)",),
    statement="Now consider the MRLS parameters (3.46). With these parameters, Figure 3.1 shows the difference between the responses for RLS and MRLS.",
    reading=f"Printed configuration (MRLS (3.46) from P_0 = 100 I). 'The difference': {RHO} with A = MRLS (3.46) is above 1. The text names Figure 3.1; by the captions the (3.46) run is Figure 3.2.",
    about=("ch3.ex1.params-3-46", "ch3.ex1.mrls-3-46-covariance"),
    checks=[
        ScenarioRuns(
            ((SIM_346, std_inputs("example1")),),
            printed=("example1", ("mrls-3.46",), ("ch3.ex1.mrls-3-46-covariance",)),
        )
    ],
)
def check_sim_difference_3_46(ctx: Any) -> Any:
    """Example 1, (3.46) as printed.

    Statement
    ---------
    As printed (the claim's ``statement`` quotes it).

    Checks
    ------
    The hypotheses of the printed run; simulation if they hold.

    Trust
    -----
    float64 simulation of the scenario (estimators.run, fused kernels), seeded and re-run by replay;
    over noise realisations a 95% Wilson interval in Arb balls; supported at best, never proved.
    """


SIM_346S = bh.seed_relation(
    "different-3-46-at-sigma0",
    "example1: MRLS (3.46) started at P_0 = sigma(0) I and RLS estimates differ: rho > 1",
    "example1",
    ("rls", "mrls-3.46@sigma0"),
    _different("mrls-3.46@sigma0"),
)


@claim(
    "ch3.ex1.sim.difference-3-46-at-sigma0",
    variant="P_0 = sigma(0) I = 0.0321 I (ours: the printed P_0 = 100 I makes P_1 indefinite)",
    kind="example",
    form="behaviour",
    **EX1,
    equations=("(3.46)", "(3.14)"),
    statement="With the parameters (3.46), Figure 3.1 [3.2] shows the difference between the responses for RLS and MRLS -- for the variant started at P_0 = sigma(0) I.",
    reading=f"Variant mrls-3.46@sigma0 (ours): MRLS (3.46) started at P_0 = sigma(0) I = 0.0321 I, the largest P_0 that (3.16) allows, since the printed P_0 = 100 I makes P_1 indefinite (ch3.ex1.sim.difference-3-46); RLS from the printed P_0 = 100 I. 'The difference': {RHO} with A = this MRLS run is above 1. "
    + SEEDS_TEXT,
    checks=[ScenarioRuns(((SIM_346S, std_inputs("example1")),))],
)
def check_sim_difference_3_46_at_sigma0(ctx: Any) -> Any:
    """Example 1, (3.46) from P_0 = sigma(0) I.

    Statement
    ---------
    As printed (the claim's ``statement`` quotes it).

    Checks
    ------
    Simulation over seeds.

    Trust
    -----
    float64 simulation of the scenario (estimators.run, fused kernels), seeded and re-run by replay;
    over noise realisations a 95% Wilson interval in Arb balls; supported at best, never proved.
    """


B_345 = bh.seed_relation(
    "bounds-3-45",
    "example1: sigma(alpha) I <= P_k <= sigma(0) I (3.14) along the MRLS (3.45) runs, k >= 1",
    "example1",
    ("mrls-3.45",),
    within_bounds("mrls-3.45", "sigma(alpha) (3.14)", "sigma(0) (3.14)", 1),
    test=">=0",
)


@claim(
    "ch3.ex1.sim.bounds-3-45",
    kind="example",
    form="behaviour",
    **EX1,
    equations=("(3.45)", "(3.14)", "(3.19)"),
    statement="The covariance bounds corresponding to (3.45) are sigma(alpha) = 0.001 and sigma(0) = 1.011 x 10^4 [Figure 3.1(b): the eigenvalues of the covariance with the MRLS covariance bounds] -- observed along the run.",
    reading="Printed configuration (P_0 = 100 I). Measured fact about the run: every eigenvalue of every P_k, k >= 1, lies in [sigma(alpha), sigma(0)] with the bounds computed by (3.14) (0.001001 and 1.0001e4; the printed 1.011e4 is refuted in ch3.ex1.sigma0-3-45), up to a relative float64 rounding allowance of 64 n u. "
    + SEEDS_TEXT,
    checks=[ScenarioRuns(((B_345, std_inputs("example1")),))],
)
def check_sim_bounds_3_45(ctx: Any) -> Any:
    """Example 1, (3.45): the MRLS covariance bounds observed along the runs.

    Statement
    ---------
    As printed (the claim's ``statement`` quotes it).

    Checks
    ------
    Eigenvalues of the simulated P_k.

    Trust
    -----
    float64 simulation of the scenario (estimators.run, fused kernels), seeded and re-run by replay;
    over noise realisations a 95% Wilson interval in Arb balls; supported at best, never proved.
    """


B_346 = bh.seed_relation(
    "bounds-3-46-at-sigma0",
    "example1: sigma(alpha) I <= P_k <= sigma(0) I (3.14) along the MRLS (3.46) runs from P_0 = sigma(0) I, k >= 1",
    "example1",
    ("mrls-3.46@sigma0",),
    within_bounds("mrls-3.46@sigma0", "sigma(alpha) (3.14)", "sigma(0) (3.14)", 1),
    test=">=0",
)


@claim(
    "ch3.ex1.sim.bounds-3-46-at-sigma0",
    variant="P_0 = sigma(0) I = 0.0321 I (ours: the printed P_0 = 100 I makes P_1 indefinite)",
    kind="example",
    form="behaviour",
    **EX1,
    equations=("(3.46)", "(3.14)"),
    statement="The covariance bounds corresponding to (3.46) are sigma(alpha) = 0.001 and sigma(0) = 0.0321 [Figure 3.2(b)] -- observed along the run of the variant started at P_0 = sigma(0) I.",
    reading="Variant mrls-3.46@sigma0 (ours, P_0 = sigma(0) I: the printed P_0 = 100 I makes P_1 indefinite, ch3.ex1.mrls-3-46-covariance). Measured fact: every eigenvalue of every P_k, k >= 1, lies in [sigma(alpha), sigma(0)] by (3.14), up to a relative rounding allowance of 64 n u. (3.46) breaks alpha < alpha_bar, so Theorem 3.1 (MRLS) does not guarantee this: it is an observation only. "
    + SEEDS_TEXT,
    checks=[ScenarioRuns(((B_346, std_inputs("example1")),))],
)
def check_sim_bounds_3_46_at_sigma0(ctx: Any) -> Any:
    """Example 1, (3.46) from P_0 = sigma(0) I: the bounds observed.

    Statement
    ---------
    As printed (the claim's ``statement`` quotes it).

    Checks
    ------
    Eigenvalues of the simulated P_k.

    Trust
    -----
    float64 simulation of the scenario (estimators.run, fused kernels), seeded and re-run by replay;
    over noise realisations a 95% Wilson interval in Arb balls; supported at best, never proved.
    """

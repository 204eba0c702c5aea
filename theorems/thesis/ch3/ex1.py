"""Example 1 (section 3.8): the parameter sets (3.45)-(3.46) against the hypotheses of Theorem 3.1
(MRLS), the covariance bounds the text states, the first update from the printed P_0 = 100 I, and
the behaviours it describes, measured by simulation (the readings of the vague words, the variants
and the uses are those of :mod:`theorems.thesis.common.reconvergence`).
"""

from __future__ import annotations

from typing import Any

import sympy as sp

from theorems.engine import simulation as bh
from theorems.engine.claims import claim
from theorems.engine.sources import Computed, Given, printed_relation
from theorems.thesis.ch3._bounded import SIGMA_0, SIGMA_A, value
from theorems.thesis.ch3._examples import P0_VALUE, R_FIRST_M, SETS, printed_hypotheses
from theorems.thesis.common.reconvergence import (
    RHO,
    SEEDS_TEXT,
    ScenarioRuns,
    rho_ratio,
    similar_to_rls,
    std_inputs,
    within_bounds,
)


# ---- from parameters.py -----------------------------------------------------------------------------------
def check_params_3_45(ctx: Any) -> Any:
    """Each hypothesis decided on the printed numbers (exact rationals or Arb)."""
    yield from printed_hypotheses(ctx, "MRLS", "3.45", "Example 1")


claim(
    "ch3.ex1.params-3-45", chapter=3, section="3.8", label="Example 1", equations=("(3.45)",), kind="example",
    form="parameters",
    statement="Let lambda = 0.999, P_0 = 100, theta_0 = 0. MRLS parameters alpha = 0.99998, gamma = 1.001, delta = 1e-7, beta = 0.001, eta = 1, eps = 0.999 (3.45).",
    about=("ch3.mrls.covariance-bounds",),
    checks=[Computed(check_params_3_45, trust="Exact rational arithmetic, or Arb balls where a square root enters, on the printed numbers.")],
    title="The MRLS parameters (3.45) of Example 1 against the hypotheses of Theorem 3.1 (MRLS).",
)


def check_params_3_46(ctx: Any) -> Any:
    """Each hypothesis decided on the printed numbers (exact rationals or Arb)."""
    yield from printed_hypotheses(ctx, "MRLS", "3.46", "Example 1")


claim(
    "ch3.ex1.params-3-46", chapter=3, section="3.8", label="Example 1", equations=("(3.46)",), kind="example",
    form="parameters",
    statement="MRLS parameters alpha = 0.999998, gamma = 1.001, delta = 1, beta = 0.001, eta = 1, eps = 0.999 (3.46), P_0 = 100.",
    about=("ch3.mrls.covariance-bounds",),
    checks=[Computed(check_params_3_46, trust="Exact rational arithmetic, or Arb balls where a square root enters, on the printed numbers.")],
    title="The MRLS parameters (3.46) of Example 1 against the hypotheses of Theorem 3.1 (MRLS).",
)


def _sigma_fn(expr: sp.Expr):
    names = ("gamma", "beta", "delta", "alpha")

    def compute(b: Any, inp: Any) -> Any:
        return value(b, expr, {k: b.num(inp[k]) for k in names})

    return compute


R_SIGMA_ALPHA_3_45 = printed_relation(
    "sigma(alpha)-printed", "0.001", _sigma_fn(SIGMA_A), what="sigma(alpha) for (3.45)"
)


claim(
    "ch3.ex1.sigma-alpha-3-45", chapter=3, section="3.8", label="Example 1", equations=("(3.45)", "(3.14)"),
    kind="example", form="number",
    statement="The covariance bounds corresponding to (3.45) are sigma(alpha) = 0.001 and sigma(0) = 1.011 x 10^4: sigma(alpha) = 0.001.",
    checks=[Given(R_SIGMA_ALPHA_3_45, SETS["3.45"], "(3.45)", instance=False)],
    title="sigma(alpha) computed from (3.14) for (3.45), compared at the 1 significant digits printed (0.001).",
)


R_SIGMA0_3_45 = printed_relation("sigma(0)-printed", "1.011e4", _sigma_fn(SIGMA_0), what="sigma(0) for (3.45)")


claim(
    "ch3.ex1.sigma0-3-45", chapter=3, section="3.8", label="Example 1", equations=("(3.45)", "(3.14)"),
    kind="example", form="number",
    statement="The covariance bounds corresponding to (3.45) are sigma(alpha) = 0.001 and sigma(0) = 1.011 x 10^4: sigma(0) = 1.011 x 10^4.",
    checks=[Given(R_SIGMA0_3_45, SETS["3.45"], "(3.45)", instance=False)],
    title="sigma(0) computed from (3.14) for (3.45), compared at the 4 significant digits printed (1.011e4).",
)


R_SIGMA0_3_45_CORRECTED = printed_relation(
    "sigma(0)-printed", "1.000e4", _sigma_fn(SIGMA_0), what="sigma(0) for (3.45)"
)


claim(
    "ch3.ex1.sigma0-3-45.corrected", chapter=3, section="3.8", label="Example 1", equations=("(3.45)", "(3.14)"),
    kind="example", form="number",
    statement="Corrected: for (3.45), sigma(0) = 1.000 x 10^4 (10000.99..., to four significant digits).",
    corrects="ch3.ex1.sigma0-3-45", checks=[Given(R_SIGMA0_3_45_CORRECTED, SETS["3.45"], "(3.45)", instance=False)],
    title="sigma(0) computed from (3.14) for (3.45), compared at the 4 significant digits printed (1.000e4).",
)


R_SIGMA_ALPHA_3_46 = printed_relation(
    "sigma(alpha)-printed", "0.001", _sigma_fn(SIGMA_A), what="sigma(alpha) for (3.46)"
)


claim(
    "ch3.ex1.sigma-alpha-3-46", chapter=3, section="3.8", label="Example 1", equations=("(3.46)", "(3.14)"),
    kind="example", form="number",
    statement="The covariance bounds corresponding to (3.46) are sigma(alpha) = 0.001 and sigma(0) = 0.0321: sigma(alpha) = 0.001.",
    checks=[Given(R_SIGMA_ALPHA_3_46, SETS["3.46"], "(3.46)", instance=False)],
    title="sigma(alpha) computed from (3.14) for (3.46), compared at the 1 significant digits printed (0.001).",
)


R_SIGMA0_3_46 = printed_relation("sigma(0)-printed", "0.0321", _sigma_fn(SIGMA_0), what="sigma(0) for (3.46)")


claim(
    "ch3.ex1.sigma0-3-46", chapter=3, section="3.8", label="Example 1", equations=("(3.46)", "(3.14)"),
    kind="example", form="number",
    statement="The covariance bounds corresponding to (3.46) are sigma(alpha) = 0.001 and sigma(0) = 0.0321: sigma(0) = 0.0321.",
    checks=[Given(R_SIGMA0_3_46, SETS["3.46"], "(3.46)", instance=False)],
    title="sigma(0) computed from (3.14) for (3.46), compared at the 3 significant digits printed (0.0321).",
)


claim(
    "ch3.ex1.mrls-3-46-covariance", chapter=3, section="3.8", label="Example 1", equations=("(3.18)", "(3.46)"),
    kind="example", form="behaviour",
    statement="Let lambda = 0.999, P_0 = 100, and theta_0 = 0. ... Now consider the MRLS parameters (3.46). ... Figure 3.2: "
    "(b) shows the eigenvalues of the covariance matrix with the MRLS covariance bounds.",
    reading="The MRLS (3.46) run of the figure starts from the one initial covariance the example prints, P_0 = 100 I, "
    "and its P_k is a covariance matrix: positive semidefinite. Decided at k = 1 on a unit v orthogonal to phi(0) "
    "(n = 4), where v^T P_1 v = gamma P_0 + beta - delta P_0^2 whatever the data -- an upper bound of lambda_min(P_1).",
    about=("ch3.ex1.params-3-46",),
    checks=[Given(R_FIRST_M, {**SETS["3.46"], "P0": P0_VALUE}, "(3.46), P_0 = 100 I, n = 4", instance=False)],
    title="The first covariance update of Example 1 from the printed P_0 = 100 I with (3.46).",
    notes="""On a unit vector v orthogonal to phi(0) (the regressor has n = 4 entries), v^T P_1 v is exactly
    gamma P_0 + beta - delta P_0^2 whatever the data; a negative value means P_1 is not positive semidefinite.

    v^T P_1 v = 100.1 + 0.001 - 10^4 = -9899.9: the printed configuration cannot produce a covariance run, so the
    figure's run must start elsewhere (the variants start at P_0 = sigma(0) I).  Theorem 3.1 (MRLS) does not apply to
    it either ((3.46) breaks alpha < alpha_bar and P_0 = 100 I breaks (3.16), ch3.ex1.params-3-46); this claim is
    about what the printed configuration does, not about the theorem.""",
)


# ---- from simulation.py -----------------------------------------------------------------------------------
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


claim(
    "ch3.ex1.sim.similarity-3-45", kind="example", form="behaviour", **EX1,
    equations=("(3.43)", "(3.44)", "(3.45)"),
    statement="Figure 3.1 shows the similarity between the responses for RLS and MRLS (3.45) (lambda = 0.999, P_0 = 100, theta_0 = 0).",
    reading=f"Printed configuration (RLS lambda = 0.999 and MRLS (3.45), both from P_0 = 100 I; (3.45) satisfies Theorem 3.1 (MRLS) with it). 'Similarity of the responses' (the parameter estimates of Figure 3.1(a)): {RHO} with A = MRLS (3.45) is below 1, i.e. MRLS differs from RLS by less than RLS differs from the true parameters. "
    + SEEDS_TEXT,
    checks=[ScenarioRuns(((SIM_345, std_inputs("example1")),))],
    title="Example 1, (3.45): RLS and MRLS estimates compared.",
    notes="Simulation over seeds (theorems.engine.simulation).",
)


SIM_346 = bh.seed_relation(
    "different-3-46",
    "example1: MRLS (3.46) and RLS estimates differ: rho > 1",
    "example1",
    ("rls", "mrls-3.46"),
    _different("mrls-3.46"),
)


claim(
    "ch3.ex1.sim.difference-3-46", kind="example", form="behaviour", **EX1, equations=("(3.46)",),
    statement="Now consider the MRLS parameters (3.46). With these parameters, Figure 3.1 shows the difference between the responses for RLS and MRLS.",
    reading=f"Printed configuration (MRLS (3.46) from P_0 = 100 I). 'The difference': {RHO} with A = MRLS (3.46) is above 1. The text names Figure 3.1; by the captions the (3.46) run is Figure 3.2.",
    about=("ch3.ex1.params-3-46", "ch3.ex1.mrls-3-46-covariance"),
    checks=[
        ScenarioRuns(
            ((SIM_346, std_inputs("example1")),),
            printed=("example1", ("mrls-3.46",), ("ch3.ex1.mrls-3-46-covariance",)),
        )
    ],
    title="Example 1, (3.46) as printed.",
)


SIM_346S = bh.seed_relation(
    "different-3-46-at-sigma0",
    "example1: MRLS (3.46) started at P_0 = sigma(0) I and RLS estimates differ: rho > 1",
    "example1",
    ("rls", "mrls-3.46@sigma0"),
    _different("mrls-3.46@sigma0"),
)


claim(
    "ch3.ex1.sim.difference-3-46-at-sigma0",
    variant="P_0 = sigma(0) I = 0.0321 I (ours: the printed P_0 = 100 I makes P_1 indefinite)", kind="example",
    form="behaviour", **EX1, equations=("(3.46)", "(3.14)"),
    statement="With the parameters (3.46), Figure 3.1 [3.2] shows the difference between the responses for RLS and MRLS -- for the variant started at P_0 = sigma(0) I.",
    reading=f"Variant mrls-3.46@sigma0 (ours): MRLS (3.46) started at P_0 = sigma(0) I = 0.0321 I, the largest P_0 that (3.16) allows, since the printed P_0 = 100 I makes P_1 indefinite (ch3.ex1.sim.difference-3-46); RLS from the printed P_0 = 100 I. 'The difference': {RHO} with A = this MRLS run is above 1. "
    + SEEDS_TEXT,
    checks=[ScenarioRuns(((SIM_346S, std_inputs("example1")),))], title="Example 1, (3.46) from P_0 = sigma(0) I.",
)


B_345 = bh.seed_relation(
    "bounds-3-45",
    "example1: sigma(alpha) I <= P_k <= sigma(0) I (3.14) along the MRLS (3.45) runs, k >= 1",
    "example1",
    ("mrls-3.45",),
    within_bounds("mrls-3.45", "sigma(alpha) (3.14)", "sigma(0) (3.14)", 1),
    test=">=0",
)


claim(
    "ch3.ex1.sim.bounds-3-45", kind="example", form="behaviour", **EX1, equations=("(3.45)", "(3.14)", "(3.19)"),
    statement="The covariance bounds corresponding to (3.45) are sigma(alpha) = 0.001 and sigma(0) = 1.011 x 10^4 [Figure 3.1(b): the eigenvalues of the covariance with the MRLS covariance bounds] -- observed along the run.",
    reading="Printed configuration (P_0 = 100 I). Measured fact about the run: every eigenvalue of every P_k, k >= 1, lies in [sigma(alpha), sigma(0)] with the bounds computed by (3.14) (0.001001 and 1.0001e4; the printed 1.011e4 is refuted in ch3.ex1.sigma0-3-45), up to a relative float64 rounding allowance of 64 n u. "
    + SEEDS_TEXT,
    checks=[ScenarioRuns(((B_345, std_inputs("example1")),))],
    title="Example 1, (3.45): the MRLS covariance bounds observed along the runs.",
)


B_346 = bh.seed_relation(
    "bounds-3-46-at-sigma0",
    "example1: sigma(alpha) I <= P_k <= sigma(0) I (3.14) along the MRLS (3.46) runs from P_0 = sigma(0) I, k >= 1",
    "example1",
    ("mrls-3.46@sigma0",),
    within_bounds("mrls-3.46@sigma0", "sigma(alpha) (3.14)", "sigma(0) (3.14)", 1),
    test=">=0",
)


claim(
    "ch3.ex1.sim.bounds-3-46-at-sigma0",
    variant="P_0 = sigma(0) I = 0.0321 I (ours: the printed P_0 = 100 I makes P_1 indefinite)", kind="example",
    form="behaviour", **EX1, equations=("(3.46)", "(3.14)"),
    statement="The covariance bounds corresponding to (3.46) are sigma(alpha) = 0.001 and sigma(0) = 0.0321 [Figure 3.2(b)] -- observed along the run of the variant started at P_0 = sigma(0) I.",
    reading="Variant mrls-3.46@sigma0 (ours, P_0 = sigma(0) I: the printed P_0 = 100 I makes P_1 indefinite, ch3.ex1.mrls-3-46-covariance). Measured fact: every eigenvalue of every P_k, k >= 1, lies in [sigma(alpha), sigma(0)] by (3.14), up to a relative rounding allowance of 64 n u. (3.46) breaks alpha < alpha_bar, so Theorem 3.1 (MRLS) does not guarantee this: it is an observation only. "
    + SEEDS_TEXT,
    checks=[ScenarioRuns(((B_346, std_inputs("example1")),))],
    title="Example 1, (3.46) from P_0 = sigma(0) I: the bounds observed.",
)

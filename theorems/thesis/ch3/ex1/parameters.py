"""Example 1 (section 3.8): the parameter sets (3.45)-(3.46) against the hypotheses of Theorem 3.1
(MRLS), the covariance bounds the text states, and the first update from the printed P_0 = 100 I.
"""

from __future__ import annotations

from typing import Any

import sympy as sp

from theorems.engine.claims import claim
from theorems.thesis.ch3._bounded import SIGMA_0, SIGMA_A, value
from theorems.engine.sources import Given, printed_relation
from theorems.thesis.common.reconvergence import (
    P0_VALUE,
    R_FIRST_M,
    SETS,
    printed_hypotheses,
)


@claim(
    "ch3.ex1.params-3-45",
    chapter=3,
    section="3.8",
    label="Example 1",
    equations=("(3.45)",),
    kind="example",
    form="parameters",
    statement="Let lambda = 0.999, P_0 = 100, theta_0 = 0. MRLS parameters alpha = 0.99998, gamma = 1.001, delta = 1e-7, beta = 0.001, eta = 1, eps = 0.999 (3.45).",
    about=("ch3.mrls.covariance-bounds",),
)
def check_params_3_45(ctx: Any) -> Any:
    """The MRLS parameters (3.45) of Example 1 against the hypotheses of Theorem 3.1 (MRLS).

    Statement
    ---------
    As printed (the claim's ``statement`` quotes it).

    Checks
    ------
    Each hypothesis decided on the printed numbers (exact rationals or Arb).

    Trust
    -----
    Exact rational arithmetic, or Arb balls where a square root enters, on the printed numbers.
    """
    yield from printed_hypotheses(ctx, "MRLS", "3.45", "Example 1")


@claim(
    "ch3.ex1.params-3-46",
    chapter=3,
    section="3.8",
    label="Example 1",
    equations=("(3.46)",),
    kind="example",
    form="parameters",
    statement="MRLS parameters alpha = 0.999998, gamma = 1.001, delta = 1, beta = 0.001, eta = 1, eps = 0.999 (3.46), P_0 = 100.",
    about=("ch3.mrls.covariance-bounds",),
)
def check_params_3_46(ctx: Any) -> Any:
    """The MRLS parameters (3.46) of Example 1 against the hypotheses of Theorem 3.1 (MRLS).

    Statement
    ---------
    As printed (the claim's ``statement`` quotes it).

    Checks
    ------
    Each hypothesis decided on the printed numbers (exact rationals or Arb).

    Trust
    -----
    Exact rational arithmetic, or Arb balls where a square root enters, on the printed numbers.
    """
    yield from printed_hypotheses(ctx, "MRLS", "3.46", "Example 1")


def _sigma_fn(expr: sp.Expr):
    names = ("gamma", "beta", "delta", "alpha")

    def compute(b: Any, inp: Any) -> Any:
        return value(b, expr, {k: b.num(inp[k]) for k in names})

    return compute


R_SIGMA_ALPHA_3_45 = printed_relation(
    "sigma(alpha)-printed", "0.001", _sigma_fn(SIGMA_A), what="sigma(alpha) for (3.45)"
)


@claim(
    "ch3.ex1.sigma-alpha-3-45",
    chapter=3,
    section="3.8",
    label="Example 1",
    equations=("(3.45)", "(3.14)"),
    kind="example",
    form="number",
    statement="The covariance bounds corresponding to (3.45) are sigma(alpha) = 0.001 and sigma(0) = 1.011 x 10^4: sigma(alpha) = 0.001.",
    checks=[Given(R_SIGMA_ALPHA_3_45, SETS["3.45"], "(3.45)", instance=False)],
)
def check_sigma_alpha_3_45(ctx: Any) -> Any:
    """sigma(alpha) computed from (3.14) for (3.45), compared at the 1 significant digits printed (0.001).

    Statement
    ---------
    As printed (the claim's ``statement`` quotes it).

    Checks
    ------
    Arb enclosure of (3.14) from the exact printed parameters.

    Trust
    -----
    Exact rational arithmetic, or Arb balls where a square root enters, on the printed numbers.
    """


R_SIGMA0_3_45 = printed_relation("sigma(0)-printed", "1.011e4", _sigma_fn(SIGMA_0), what="sigma(0) for (3.45)")


@claim(
    "ch3.ex1.sigma0-3-45",
    chapter=3,
    section="3.8",
    label="Example 1",
    equations=("(3.45)", "(3.14)"),
    kind="example",
    form="number",
    statement="The covariance bounds corresponding to (3.45) are sigma(alpha) = 0.001 and sigma(0) = 1.011 x 10^4: sigma(0) = 1.011 x 10^4.",
    checks=[Given(R_SIGMA0_3_45, SETS["3.45"], "(3.45)", instance=False)],
)
def check_sigma0_3_45(ctx: Any) -> Any:
    """sigma(0) computed from (3.14) for (3.45), compared at the 4 significant digits printed (1.011e4).

    Statement
    ---------
    As printed (the claim's ``statement`` quotes it).

    Checks
    ------
    Arb enclosure of (3.14) from the exact printed parameters.

    Trust
    -----
    Exact rational arithmetic, or Arb balls where a square root enters, on the printed numbers.
    """


R_SIGMA0_3_45_CORRECTED = printed_relation(
    "sigma(0)-printed", "1.000e4", _sigma_fn(SIGMA_0), what="sigma(0) for (3.45)"
)


@claim(
    "ch3.ex1.sigma0-3-45.corrected",
    chapter=3,
    section="3.8",
    label="Example 1",
    equations=("(3.45)", "(3.14)"),
    kind="example",
    form="number",
    statement="Corrected: for (3.45), sigma(0) = 1.000 x 10^4 (10000.99..., to four significant digits).",
    corrects="ch3.ex1.sigma0-3-45",
    checks=[Given(R_SIGMA0_3_45_CORRECTED, SETS["3.45"], "(3.45)", instance=False)],
)
def check_sigma0_3_45_corrected(ctx: Any) -> Any:
    """sigma(0) computed from (3.14) for (3.45), compared at the 4 significant digits printed (1.000e4).

    Statement
    ---------
    As printed (the claim's ``statement`` quotes it).

    Checks
    ------
    Arb enclosure of (3.14) from the exact printed parameters.

    Trust
    -----
    Exact rational arithmetic, or Arb balls where a square root enters, on the printed numbers.
    """


R_SIGMA_ALPHA_3_46 = printed_relation(
    "sigma(alpha)-printed", "0.001", _sigma_fn(SIGMA_A), what="sigma(alpha) for (3.46)"
)


@claim(
    "ch3.ex1.sigma-alpha-3-46",
    chapter=3,
    section="3.8",
    label="Example 1",
    equations=("(3.46)", "(3.14)"),
    kind="example",
    form="number",
    statement="The covariance bounds corresponding to (3.46) are sigma(alpha) = 0.001 and sigma(0) = 0.0321: sigma(alpha) = 0.001.",
    checks=[Given(R_SIGMA_ALPHA_3_46, SETS["3.46"], "(3.46)", instance=False)],
)
def check_sigma_alpha_3_46(ctx: Any) -> Any:
    """sigma(alpha) computed from (3.14) for (3.46), compared at the 1 significant digits printed (0.001).

    Statement
    ---------
    As printed (the claim's ``statement`` quotes it).

    Checks
    ------
    Arb enclosure of (3.14) from the exact printed parameters.

    Trust
    -----
    Exact rational arithmetic, or Arb balls where a square root enters, on the printed numbers.
    """


R_SIGMA0_3_46 = printed_relation("sigma(0)-printed", "0.0321", _sigma_fn(SIGMA_0), what="sigma(0) for (3.46)")


@claim(
    "ch3.ex1.sigma0-3-46",
    chapter=3,
    section="3.8",
    label="Example 1",
    equations=("(3.46)", "(3.14)"),
    kind="example",
    form="number",
    statement="The covariance bounds corresponding to (3.46) are sigma(alpha) = 0.001 and sigma(0) = 0.0321: sigma(0) = 0.0321.",
    checks=[Given(R_SIGMA0_3_46, SETS["3.46"], "(3.46)", instance=False)],
)
def check_sigma0_3_46(ctx: Any) -> Any:
    """sigma(0) computed from (3.14) for (3.46), compared at the 3 significant digits printed (0.0321).

    Statement
    ---------
    As printed (the claim's ``statement`` quotes it).

    Checks
    ------
    Arb enclosure of (3.14) from the exact printed parameters.

    Trust
    -----
    Exact rational arithmetic, or Arb balls where a square root enters, on the printed numbers.
    """


@claim(
    "ch3.ex1.mrls-3-46-covariance",
    chapter=3,
    section="3.8",
    label="Example 1",
    equations=("(3.18)", "(3.46)"),
    kind="example",
    form="behaviour",
    statement="Let lambda = 0.999, P_0 = 100, and theta_0 = 0. ... Now consider the MRLS parameters (3.46). ... Figure 3.2: "
    "(b) shows the eigenvalues of the covariance matrix with the MRLS covariance bounds.",
    reading="The MRLS (3.46) run of the figure starts from the one initial covariance the example prints, P_0 = 100 I, "
    "and its P_k is a covariance matrix: positive semidefinite. Decided at k = 1 on a unit v orthogonal to phi(0) "
    "(n = 4), where v^T P_1 v = gamma P_0 + beta - delta P_0^2 whatever the data -- an upper bound of lambda_min(P_1).",
    about=("ch3.ex1.params-3-46",),
    checks=[Given(R_FIRST_M, {**SETS["3.46"], "P0": P0_VALUE}, "(3.46), P_0 = 100 I, n = 4", instance=False)],
)
def check_mrls_3_46_covariance(ctx: Any) -> Any:
    """The first covariance update of Example 1 from the printed P_0 = 100 I with (3.46).

    Statement
    ---------
    As printed (the claim's ``statement`` quotes it).

    Checks
    ------
    On a unit vector v orthogonal to phi(0) (the regressor has n = 4 entries), v^T P_1 v is exactly
    gamma P_0 + beta - delta P_0^2 whatever the data; a negative value means P_1 is not positive semidefinite.

    Trust
    -----
    Exact rational arithmetic on the printed numbers.

    Notes
    -----
    v^T P_1 v = 100.1 + 0.001 - 10^4 = -9899.9: the printed configuration cannot produce a covariance run, so the
    figure's run must start elsewhere (the variants start at P_0 = sigma(0) I).  Theorem 3.1 (MRLS) does not apply to
    it either ((3.46) breaks alpha < alpha_bar and P_0 = 100 I breaks (3.16), ch3.ex1.params-3-46); this claim is
    about what the printed configuration does, not about the theorem.
    """

"""Section 3.7, coefficient selection for MRLS: does each step of (3.40)-(3.42) do what it says?"""

from __future__ import annotations

from fractions import Fraction
from typing import Any

import sympy as sp
from hypothesis import strategies as st

from oracles import exact_strategies as S
from theorems.engine.claims import claim
from theorems.maths.symbolic import Statement
from theorems.thesis.common.bounded import F, R, alpha, lam, sigma, x, y
from theorems.thesis.common.bounded import beta as B_
from theorems.thesis.common.bounded import delta as D_
from theorems.thesis.common.bounded import gamma as G_
from theorems.thesis.common.checks import Proved, rel

SEC = {"chapter": 3, "section": "3.7", "label": "Section 3.7 (coefficient selection for MRLS)"}
gam = 1 / lam  # step i)
DELTA = ((gam - 1) * (x - y) + alpha * y) / (x**2 - y**2)  # (3.41)
BETA = x * y * (alpha * x - (gam - 1) * (x - y)) / (x**2 - y**2)  # (3.42)
ABAR = (2 * (F * (2 - G_ - F) + G_ - 1) / (1 - (2 - G_ - F) ** 2)).subs(
    {G_: gam, B_: BETA, D_: DELTA}, simultaneous=True
)
SIG0 = sigma(0).subs({G_: gam, B_: BETA, D_: DELTA}, simultaneous=True)
SIGA = sigma(alpha).subs({G_: gam, B_: BETA, D_: DELTA}, simultaneous=True)
V = (lam, x, y, alpha)
H = (
    ("y > 0", y > 0),
    ("x > y", x > y),
    ("lam > 0", lam > 0),
    ("lam <= 1", lam <= 1),
    ("alpha > 0", alpha > 0),
    ("alpha < 1", alpha < 1),
)
H_BD = (*H, ("beta > 0 (3.42)", BETA > 0), ("delta > 0 (3.41)", DELTA > 0))


@st.composite
def cases(draw: Any, lam_lo: Fraction = Fraction(1, 2)) -> dict[str, Fraction]:
    la = draw(S.interval(lam_lo, 1, hi_closed=True))
    yv = draw(S.positive(-4, 4))
    xv = yv * (1 + draw(S.positive(-4, 4)))
    g = 1 / la
    lo = (g - 1) * (xv - yv) / xv  # beta > 0 iff alpha > lo
    lo = min(max(lo, Fraction(0)), Fraction(1))
    a = lo + draw(S.unit()) * (1 - lo) if draw(st.integers(0, 4)) else draw(S.unit())
    return {"lam": la, "x": xv, "y": yv, "alpha": a}


STEP_II = Statement(
    "3.40-necessary",
    "beta > 0 (3.42) implies x/y < (gamma - 1)/(gamma - alpha - 1) (3.40)",
    V,
    (*H, ("beta > 0 (3.42)", BETA > 0), ("gamma - alpha - 1 != 0", (gam - alpha - 1) ** 2 > 0)),
    rel(x / y, "<", (gam - 1) / (gam - alpha - 1)),
)
STEP_II_SUFF = Statement(
    "3.40-sufficient",
    "(3.40) implies beta > 0",
    V,
    (*H, ("gamma - alpha - 1 > 0", gam - alpha - 1 > 0), ("(3.40)", x / y < (gam - 1) / (gam - alpha - 1))),
    rel(BETA, ">", 0),
)


@claim(
    "ch3.coef.step-ii",
    **SEC,
    equations=("(3.40)", "(3.42)"),
    kind="remark",
    form="inequality",
    statement="ii) Choose alpha in (0, 1) such that x/y < (gamma - 1)/(gamma - alpha - 1) (3.40).",
    reading="The step's purpose is a positive beta in (3.42) (and delta in (3.41)); checked: (3.40) is necessary and sufficient for beta > 0.",
    checks=[Proved(STEP_II_SUFF, cases()), Proved(STEP_II, cases())],
)
def check_step_ii(ctx: Any) -> Any:
    """Step ii) and the sign of beta.

    Statement
    ---------
    As printed (the claim's ``statement`` quotes it).

    Checks
    ------
    z3 and fuzz, both directions.

    Trust
    -----
    Per statement: z3 QF_NRA (inequalities) or sympy (identities); hypothesis cases decided with Arb balls
    (or exact rationals where stated).

    Notes
    -----
    (3.40) with x > y forces alpha < gamma - 1 = 1/lambda - 1 (tiny for lambda near 1), but every alpha >= gamma - 1 gives beta > 0 too; the examples' alpha = 0.99998, 0.999998, 0.991 with gamma = 1.001 all violate (3.40).
    """


STEP_II_C = Statement(
    "beta-sign",
    "beta (x^2 - y^2)/(x y) = alpha x - (gamma - 1)(x - y), so beta > 0 iff alpha x > (gamma - 1)(x - y)",
    V,
    H,
    rel(BETA * (x**2 - y**2) / (x * y), "=", alpha * x - (gam - 1) * (x - y)),
)


@claim(
    "ch3.coef.step-ii.corrected",
    **SEC,
    equations=("(3.40)", "(3.42)"),
    kind="remark",
    form="identity",
    statement="Corrected: choose alpha in (0, 1) with alpha x > (gamma - 1)(x - y) (equivalently beta > 0); (3.40) is this condition only when alpha < gamma - 1.",
    corrects="ch3.coef.step-ii",
    checks=[Proved(STEP_II_C, cases())],
)
def check_step_ii_corrected(ctx: Any) -> Any:
    """The sign of beta in (3.42).

    Statement
    ---------
    As printed (the claim's ``statement`` quotes it).

    Checks
    ------
    sympy identity (x^2 - y^2 > 0 and x y > 0 under the hypotheses), fuzz.

    Trust
    -----
    Per statement: z3 QF_NRA (inequalities) or sympy (identities); hypothesis cases decided with Arb balls
    (or exact rationals where stated).
    """


STEP_III = [
    Statement("sigma0=x", "sigma(0) = x with (3.41)-(3.42)", V, H_BD, rel(SIG0, "=", x)),
    Statement("sigma-alpha=y", "sigma(alpha) = y with (3.41)-(3.42)", V, H_BD, rel(SIGA, "=", y)),
]


@claim(
    "ch3.coef.step-iii",
    **SEC,
    equations=("(3.14)", "(3.41)", "(3.42)"),
    kind="remark",
    form="equality",
    statement="iii) Compute delta (3.41) and beta (3.42); v) ... the coefficients yield an MRLS filter with sigma(0) = x and sigma(alpha) = y.",
    checks=[Proved(s, cases(), try_exact=True) for s in STEP_III],
)
def check_step_iii(ctx: Any) -> Any:
    """(3.41)-(3.42) solve sigma(0) = x, sigma(alpha) = y.

    Statement
    ---------
    As printed (the claim's ``statement`` quotes it).

    Checks
    ------
    z3 (equalities with the root as a variable); fuzz decided in exact rationals (the radicands are perfect squares).

    Trust
    -----
    Per statement: z3 QF_NRA (inequalities) or sympy (identities); hypothesis cases decided with Arb balls
    (or exact rationals where stated).
    """


STEP_V = Statement(
    "step-v-hypotheses",
    "alpha < alpha_bar (3.13) implies the hypotheses gamma < 3/2 and (3.12) of Theorem 3.1 (MRLS)",
    V,
    (*H_BD, ("alpha < alpha_bar", alpha < ABAR)),
    rel(gam + 2 * BETA * DELTA, "<", R(3, 2)),
)


@claim(
    "ch3.coef.step-v",
    **SEC,
    equations=("(3.12)", "(3.13)"),
    kind="remark",
    form="inequality",
    statement="v) If alpha < alpha_bar, then the coefficients gamma, alpha, delta, beta yield an MRLS filter with sigma(0) = x and "
    "sigma(alpha) = y, where sigma(alpha) is defined by (3.14).",
    reading="'yield an MRLS filter' = satisfy the hypotheses of Theorem 3.1 (MRLS), which also require gamma in [1, 3/2) and (3.12).",
    uses=("ch3.coef.step-iii",),
    checks=[Proved(STEP_V, cases(lam_lo=Fraction(1, 4)))],
)
def check_step_v(ctx: Any) -> Any:
    """Step v) against the theorem's hypotheses.

    Statement
    ---------
    As printed (the claim's ``statement`` quotes it).

    Checks
    ------
    Search (hypothesis, z3 models).

    Trust
    -----
    Per statement: z3 QF_NRA (inequalities) or sympy (identities); hypothesis cases decided with Arb balls
    (or exact rationals where stated).

    Notes
    -----
    alpha < alpha_bar does not imply (3.12): lambda <= 2/3 gives gamma >= 3/2, and (3.12) can fail with alpha_bar still above alpha.
    """


STEP_V_C = [
    Statement(
        s.name + "-checked",
        s.text + " (with gamma < 3/2 and (3.12) checked)",
        V,
        (
            *H_BD,
            ("gamma < 3/2", gam < R(3, 2)),
            ("(3.12)", gam + 2 * BETA * DELTA < R(3, 2)),
            ("alpha < alpha_bar", alpha < ABAR),
        ),
        s.goal,
    )
    for s in STEP_III
]


@claim(
    "ch3.coef.step-v.corrected",
    **SEC,
    equations=("(3.12)", "(3.13)", "(3.14)"),
    kind="remark",
    form="equality",
    statement="Corrected: if lambda > 2/3, (3.12) holds and alpha < alpha_bar, the coefficients satisfy the hypotheses of Theorem 3.1 "
    "(MRLS) and sigma(0) = x, sigma(alpha) = y.",
    corrects="ch3.coef.step-v",
    checks=[Proved(s, cases(lam_lo=Fraction(2, 3)), try_exact=True) for s in STEP_V_C],
)
def check_step_v_corrected(ctx: Any) -> Any:
    """Step v) with the missing checks.

    Statement
    ---------
    As printed (the claim's ``statement`` quotes it).

    Checks
    ------
    z3 and exact fuzz.

    Trust
    -----
    Per statement: z3 QF_NRA (inequalities) or sympy (identities); hypothesis cases decided with Arb balls
    (or exact rationals where stated).
    """


NOT_ALWAYS = Statement(
    "lambda-1-fails",
    "at lambda = 1, (3.40) fails for every alpha in (0, 1): x/y >= (gamma - 1)/(gamma - alpha - 1) = 0",
    (x, y, alpha),
    (("y > 0", y > 0), ("x > y", x > y), ("alpha > 0", alpha > 0), ("alpha < 1", alpha < 1)),
    rel(x / y, ">=", sp.Integer(0) / (-alpha)),
)


@claim(
    "ch3.coef.not-always-successful",
    **SEC,
    equations=("(3.40)",),
    kind="remark",
    form="existence",
    statement="The procedure is easy to apply but is not guaranteed to be successful in every case.",
    reading="An instance where no alpha in (0, 1) passes step ii): lambda = 1 (any x > y > 0).",
    checks=[
        Proved(
            NOT_ALWAYS,
            st.tuples(S.positive(-4, 4), S.positive(-4, 4), S.unit()).map(
                lambda t: {"x": t[0] * (1 + t[1]), "y": t[0], "alpha": t[2]}
            ),
        )
    ],
)
def check_not_always_successful(ctx: Any) -> Any:
    """The text's own caveat, by an instance.

    Statement
    ---------
    As printed (the claim's ``statement`` quotes it).

    Checks
    ------
    z3 over all alpha, fuzz.

    Trust
    -----
    Per statement: z3 QF_NRA (inequalities) or sympy (identities); hypothesis cases decided with Arb balls
    (or exact rationals where stated).
    """

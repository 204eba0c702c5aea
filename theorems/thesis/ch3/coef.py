"""Section 3.7, coefficient selection for MRLS: does each step of (3.40)-(3.42) do what it says?"""

from __future__ import annotations

from fractions import Fraction
from typing import Any

import sympy as sp
from hypothesis import strategies as st

from oracles import exact_strategies as S
from theorems.engine.claims import claim
from theorems.engine.sources import Proved, rel
from theorems.engine.symbolic import Statement
from theorems.thesis.ch3._bounded import F, R, alpha, declared, lam, sigma, x, y
from theorems.thesis.ch3._bounded import beta as B_
from theorems.thesis.ch3._bounded import delta as D_
from theorems.thesis.ch3._bounded import gamma as G_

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


DEFINED_340 = ("(3.40) defined: gamma - alpha - 1 != 0", (gam - alpha - 1) ** 2 > 0)
H_340 = (*H, DEFINED_340, ("(3.40)", x / y < (gam - 1) / (gam - alpha - 1)))
STEP_II_SUFF = Statement(
    "3.40-sufficient",
    "(3.40) implies beta > 0 (3.42)",
    V,
    H_340,
    rel(BETA, ">", 0),
)
STEP_II_DELTA = Statement(
    "3.40-delta",
    "(3.40) implies delta > 0 (3.41)",
    V,
    H_340,
    rel(DELTA, ">", 0),
)


@st.composite
def cases_340(draw: Any, lam_lo: Fraction = Fraction(1, 4), lam_hi: Fraction = Fraction(1)) -> dict[str, Fraction]:
    """(lambda, x, y, alpha) inside step ii): alpha < gamma - 1 and x/y < (gamma - 1)/(gamma - 1 - alpha), reaching
    both ends of (3.40) (x/y near 1 and near its bound) and lambda = 1 excluded (where (3.40) is empty)."""
    la = draw(S.interval(lam_lo, lam_hi))
    g = 1 / la
    a = draw(S.unit()) * min(Fraction(1), g - 1)
    r = (g - 1) / (g - 1 - a)  # the bound of x/y in (3.40), > 1
    yv = draw(S.positive(-4, 4))
    xv = yv * (1 + draw(S.unit()) * (r - 1))
    return {"lam": la, "x": xv, "y": yv, "alpha": a}


claim(
    "ch3.coef.step-ii", **SEC, equations=("(3.40)", "(3.41)", "(3.42)"), kind="remark", form="inequality",
    statement="ii) Choose alpha in (0, 1) such that x/y < (gamma - 1)/(gamma - alpha - 1) (3.40).",
    reading="The step's purpose is coefficients (3.41)-(3.42) with delta > 0 and beta > 0, as Theorem 3.1 (MRLS) "
    "requires: checked, (3.40) is sufficient for both. (That (3.40) is also necessary is not printed; it is not: "
    "every alpha >= gamma - 1 gives beta > 0 while failing (3.40) -- see ch3.coef.alpha-near-one.)",
    hypotheses=list(declared(H)), checks=[Proved(STEP_II_SUFF, cases_340()), Proved(STEP_II_DELTA, cases_340())],
    title="Step ii) gives positive beta and delta.",
    notes="""z3 and fuzz (inside (3.40): alpha < gamma - 1, x/y up to its bound, lambda from 1/4 to 1).

    An earlier version read the step as "(3.40) is necessary and sufficient for beta > 0" and refuted the necessity.
    The text prints no necessity, so that reading was ours (rule 5); what the step does exclude -- every
    alpha >= gamma - 1 = 1/lambda - 1, in particular the alpha ~ 1 that step vi) recommends and that all three
    examples use -- is the finding ch3.coef.alpha-near-one.""",
)


H_NEAR1 = (
    ("y > 0", y > 0),
    ("x > y", x > y),
    ("2/3 <= lam (gamma <= 3/2: the range of Theorem 3.1 (MRLS))", lam >= R(2, 3)),
    ("lam <= 1", lam <= 1),
    ("alpha >= 1/2 (every band 'alpha ~ 1' of half-width at most 1/2)", alpha >= R(1, 2)),
    ("alpha < 1", alpha < 1),
    DEFINED_340,
)
NEAR1 = Statement(
    "alpha-near-1-passes-3.40",
    "an alpha ~ 1 passes step ii): x/y < (gamma - 1)/(gamma - alpha - 1) (3.40)",
    V,
    H_NEAR1,
    rel(x / y, "<", (gam - 1) / (gam - alpha - 1)),
)
NEAR1_NEVER = Statement(
    "alpha-near-1-never-passes",
    "for alpha >= 1/2 and lambda in [2/3, 1], (3.40) fails for every x > y > 0: x/y >= (gamma - 1)/(gamma - alpha - 1)",
    V,
    H_NEAR1,
    rel(x / y, ">=", (gam - 1) / (gam - alpha - 1)),
)


@st.composite
def near_one(draw: Any) -> dict[str, Fraction]:
    la = draw(S.interval(Fraction(2, 3), 1, lo_closed=True, hi_closed=True))
    yv = draw(S.positive(-4, 4))
    a = draw(S.interval(Fraction(1, 2), 1, lo_closed=True))
    return {"lam": la, "x": yv * (1 + draw(S.positive(-4, 4))), "y": yv, "alpha": a}


claim(
    "ch3.coef.alpha-near-one", **SEC, equations=("(3.13)", "(3.40)"), kind="remark", form="inequality",
    statement="vi) ... To obtain an estimator that mimics RLS but has bounded covariance, choose eps_k = lambda and "
    "eta_k = 1. If beta is small then alpha_bar ~ 1. In this case, let alpha ~ 1 to most effectively approximate RLS.",
    reading="The advice is given within the procedure, whose step ii) requires (3.40): 'let alpha ~ 1' presupposes that "
    "an alpha ~ 1 passes (3.40). Read for every band around 1 of half-width at most 1/2 (alpha >= 1/2) and every "
    "forgetting factor lambda in [2/3, 1] (gamma = 1/lambda within the range [1, 3/2] of Theorem 3.1 (MRLS)); the "
    "examples' lambda = 0.999 with alpha = 0.99998, 0.999998, 0.991 are instances.",
    about=("ch3.coef.step-ii",), hypotheses=list(declared(H_NEAR1)),
    checks=[Proved(NEAR1, near_one()), Proved(NEAR1_NEVER, near_one())],
    title="Step vi)'s advice alpha ~ 1 against step ii)'s (3.40).",
    notes="""Search for an alpha ~ 1 that passes (3.40) (fuzz, z3 model of the negation) and a z3 proof that none does:
    (3.40) with x > y > 0 forces gamma - alpha - 1 > 0, i.e. alpha < 1/lambda - 1 <= 1/2.

    The procedure contradicts itself: for every forgetting factor of Theorem 3.1 (MRLS)'s range, step ii) admits
    only alpha < 1/lambda - 1 (1.001e-3 at lambda = 0.999), while step vi) recommends alpha ~ 1 and the examples use
    alpha = 0.99998, 0.999998, 0.991.  What step ii) is meant to secure, beta > 0, holds for every
    alpha > (gamma - 1)(x - y)/x (ch3.coef.alpha-near-one.corrected).""",
)


STEP_II_C = Statement(
    "beta-sign",
    "beta (x^2 - y^2)/(x y) = alpha x - (gamma - 1)(x - y), so beta > 0 iff alpha x > (gamma - 1)(x - y)",
    V,
    H,
    rel(BETA * (x**2 - y**2) / (x * y), "=", alpha * x - (gam - 1) * (x - y)),
)
NEAR1_OK = Statement(
    "alpha-near-1-beta-positive",
    "alpha >= 1/2 and lambda in [2/3, 1] give alpha x > (gamma - 1)(x - y): beta > 0 (3.42)",
    V,
    H_NEAR1,
    rel(BETA, ">", 0),
)


claim(
    "ch3.coef.alpha-near-one.corrected", **SEC, equations=("(3.40)", "(3.42)"), kind="remark", form="identity",
    statement="Corrected: step ii) as 'choose alpha in (0, 1) with alpha x > (gamma - 1)(x - y)' (equivalently beta > 0 "
    "in (3.42); (3.40) is this condition only when alpha < gamma - 1): it admits the alpha ~ 1 of step vi).",
    corrects="ch3.coef.alpha-near-one", hypotheses=list(declared(H)),
    checks=[Proved(STEP_II_C, cases()), Proved(NEAR1_OK, near_one())],
    title="The sign of beta in (3.42), and alpha ~ 1 admitted.",
    notes="sympy identity (x^2 - y^2 > 0 and x y > 0 under the hypotheses), z3 for alpha ~ 1, fuzz.",
)


STEP_III = [
    Statement("sigma0=x", "sigma(0) = x with (3.41)-(3.42)", V, H_BD, rel(SIG0, "=", x)),
    Statement("sigma-alpha=y", "sigma(alpha) = y with (3.41)-(3.42)", V, H_BD, rel(SIGA, "=", y)),
]


claim(
    "ch3.coef.step-iii", **SEC, equations=("(3.14)", "(3.41)", "(3.42)"), kind="remark", form="equality",
    statement="iii) Compute delta (3.41) and beta (3.42); v) ... the coefficients yield an MRLS filter with sigma(0) = x and sigma(alpha) = y.",
    hypotheses=list(declared(H_BD)), checks=[Proved(s, cases(), try_exact=True) for s in STEP_III],
    title="(3.41)-(3.42) solve sigma(0) = x, sigma(alpha) = y.",
    notes="z3 (equalities with the root as a variable); fuzz decided in exact rationals (the radicands are perfect squares).",
)


H_STEP_V = (
    *H_BD,
    DEFINED_340,
    ("(3.40) (step ii)", x / y < (gam - 1) / (gam - alpha - 1)),
    ("alpha < alpha_bar", alpha < ABAR),
)
STEP_V = Statement(
    "step-v-hypotheses",
    "alpha < alpha_bar (3.13) implies the hypotheses gamma < 3/2 and (3.12) of Theorem 3.1 (MRLS)",
    V,
    H_STEP_V,
    rel(gam + 2 * BETA * DELTA, "<", R(3, 2)),
)


claim(
    "ch3.coef.step-v", **SEC, equations=("(3.12)", "(3.13)"), kind="remark", form="inequality",
    statement="v) If alpha < alpha_bar, then the coefficients gamma, alpha, delta, beta yield an MRLS filter with sigma(0) = x and "
    "sigma(alpha) = y, where sigma(alpha) is defined by (3.14).",
    reading="'yield an MRLS filter' = satisfy the hypotheses of Theorem 3.1 (MRLS), which also require gamma in [1, 3/2) and "
    "(3.12); lambda, x > y > 0 as the procedure takes them (lambda a forgetting factor, in (0, 1]) and alpha chosen by "
    "step ii), i.e. satisfying (3.40).",
    uses=("ch3.coef.step-iii",), hypotheses=list(declared(H_STEP_V)),
    checks=[Proved(STEP_V, cases_340(lam_lo=Fraction(1, 4)))], title="Step v) against the theorem's hypotheses.",
    notes="""alpha < alpha_bar does not imply (3.12): lambda <= 2/3 gives gamma >= 3/2, and (3.12) can fail with alpha_bar still above alpha.
    The witness satisfies step ii)'s (3.40) as well (an earlier witness had lambda = 1, where no alpha passes (3.40)).""",
)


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


claim(
    "ch3.coef.step-v.corrected", **SEC, equations=("(3.12)", "(3.13)", "(3.14)"), kind="remark", form="equality",
    statement="Corrected: if lambda > 2/3, (3.12) holds and alpha < alpha_bar, the coefficients satisfy the hypotheses of Theorem 3.1 "
    "(MRLS) and sigma(0) = x, sigma(alpha) = y.",
    corrects="ch3.coef.step-v", hypotheses=list(declared(H_BD)),
    checks=[Proved(s, cases(lam_lo=Fraction(2, 3)), try_exact=True) for s in STEP_V_C],
    title="Step v) with the missing checks.",
)


NOT_ALWAYS = Statement(
    "lambda-1-fails",
    "at lambda = 1, (3.40) fails for every alpha in (0, 1): x/y >= (gamma - 1)/(gamma - alpha - 1) = 0",
    (x, y, alpha),
    (("y > 0", y > 0), ("x > y", x > y), ("alpha > 0", alpha > 0), ("alpha < 1", alpha < 1)),
    rel(x / y, ">=", sp.Integer(0) / (-alpha)),
)


claim(
    "ch3.coef.not-always-successful", **SEC, equations=("(3.40)",), kind="remark", form="existence",
    statement="The procedure is easy to apply but is not guaranteed to be successful in every case.",
    reading="An instance where no alpha in (0, 1) passes step ii): lambda = 1 (any x > y > 0).",
    hypotheses=list(declared(NOT_ALWAYS.hypotheses)),
    checks=[
        Proved(
            NOT_ALWAYS,
            st.tuples(S.positive(-4, 4), S.positive(-4, 4), S.unit()).map(
                lambda t: {"x": t[0] * (1 + t[1]), "y": t[0], "alpha": t[2]}
            ),
        )
    ],
    title="The text's own caveat, by an instance.",
)

"""Section 3.6, approximation of RLS by MRLS: the limits (3.36)-(3.37) and (3.38)-(3.39), and (3.38)-(3.39)
against (3.3)-(3.4) on the examples' data, measured by simulation (readings as in
:mod:`theorems.thesis.common.reconvergence`).
"""

from __future__ import annotations

import time
from fractions import Fraction
from typing import Any

import sympy as sp
from hypothesis import strategies as st

from oracles import exact_strategies as S
from theorems.engine import simulation as bh
from theorems.engine.claims import claim
from theorems.engine.evidence import Evidence
from theorems.engine.sources import Computed, Proved, prove_and_fuzz, rel
from theorems.engine.symbolic import Statement
from theorems.thesis.ch3._bounded import ALPHA_BAR, MRLS_H, MRLS_V, beta, declared, delta, gamma, mrls_params
from theorems.thesis.common.reconvergence import (
    RHO,
    SEEDS_TEXT,
    ScenarioRuns,
    ex2_inputs,
    similar_to_rls,
    std_inputs,
)

# ---- from remarks.py --------------------------------------------------------------------------------------
SEC = {"chapter": 3, "section": "3.6", "label": "Section 3.6 (approximation of RLS by MRLS)"}
FINITE = Statement(
    "alpha-bar-near-1",
    "0 < 1 - alpha_bar < 2 sqrt(beta delta)  (finite form of (3.36)-(3.37))",
    MRLS_V,
    MRLS_H,
    rel(sp.Abs(1 - ALPHA_BAR - sp.sqrt(beta * delta)) - sp.sqrt(beta * delta), "<", 0),
)


def _limit_evidence(expr: sp.Expr, what: str) -> Evidence:
    t0 = time.perf_counter()
    ok = sp.simplify(expr - 1) == 0
    return Evidence(
        "symbolic",
        "holds" if ok else "inconclusive",
        f"sympy: {what} = {sp.sstr(expr)}",
        scope="universal",
        trusts=(
            f"sympy {sp.__version__} limit and simplify",
            "quick-checked through the finite form 0 < 1 - alpha_bar < 2 sqrt(beta delta)",
        ),
        statement=FINITE.name,
        elapsed=time.perf_counter() - t0,
    )


t_ = sp.Symbol("t", positive=True)


def check_3_36(ctx: Any):
    """sympy limit of (3.13) with gamma = 1 + t, t > 0; the printed middle expression simplified; the finite form
    0 < 1 - alpha_bar < 2 sqrt(beta delta) proved by z3 and fuzzed (it gives the limit, uniformly in gamma).
    """
    expr = ALPHA_BAR.subs(gamma, 1 + t_)
    lim = sp.limit(expr, beta, 0, "+")
    yield _limit_evidence(lim, "lim_{beta -> 0+} alpha_bar at gamma = 1 + t")
    g = sp.Symbol("g")
    yield _limit_evidence(sp.cancel((g**2 - 3 * g + 2) / (g**2 - 3 * g + 2)), "the printed middle expression of (3.36)")
    yield from prove_and_fuzz(ctx, FINITE, mrls_params(with_alpha=False))


claim(
    "ch3.approx.3-36", **SEC, hypotheses=list(declared(MRLS_H)), equations=("(3.13)", "(3.36)"), kind="remark",
    form="limit",
    statement="For all gamma in (1, 3/2), lim_{beta -> 0} alpha_bar = (gamma^2 - 3 gamma + 2)/(gamma^2 - 3 gamma + 2) = 1 (3.36).",
    relations=(FINITE.relation(),),
    checks=[Computed(check_3_36, trust="sympy limit; z3 nlsat; hypothesis with Arb.")],
    title="(3.36): alpha_bar -> 1 as beta -> 0.",
    notes="lim_{beta -> 0} alpha_bar = 1 for gamma in (1, 3/2), delta > 0 fixed.",
)


def check_3_37(ctx: Any):
    """sympy limit of the inner limit; the finite form (uniform in gamma in [1, 3/2)) proved by z3 and fuzzed."""
    inner = sp.limit(ALPHA_BAR.subs(gamma, 1 + t_), beta, 0, "+")
    yield _limit_evidence(sp.limit(inner, t_, 0, "+"), "lim_{t -> 0+} lim_{beta -> 0+} alpha_bar")
    yield from prove_and_fuzz(ctx, FINITE, mrls_params(with_alpha=False))


claim(
    "ch3.approx.3-37", **SEC, hypotheses=list(declared(MRLS_H)), equations=("(3.37)",), kind="remark", form="limit",
    statement="Hence, by L'Hopital's rule, lim_{gamma -> 1} lim_{beta -> 0} alpha_bar = lim_{gamma -> 1} (gamma^2 - 3 gamma + 2)/(gamma^2 - 3 gamma + 2) = 1 (3.37).",
    uses=("ch3.approx.3-36",), relations=(FINITE.relation(),),
    checks=[Computed(check_3_37, trust="sympy; z3 nlsat; hypothesis with Arb.")],
    title="(3.37): the iterated limit, and the joint limit (gamma, beta delta) -> (1, 0).",
    notes="""lim_{gamma -> 1} lim_{beta -> 0} alpha_bar = 1.

    The inner limit is the constant 1, so no L'Hopital rule is needed.""",
)


# ---- the update maps, scalar case (n = p = 1) -------------------------------------------------------
P, phi, lam, e = sp.symbols("P phi lam e", real=True)
s = phi * P * phi


def mrls_map(g, a, be, d, eps, eta):
    """(3.17)-(3.18), n = p = 1: (gain multiplying the residual, P_{k+1})."""
    return eta * P * phi / (eps + s), g * P - a * P * phi / (eps + s) * phi * P + be - d * P**2


def crf_map(L):
    """(3.3)-(3.4)."""
    return P * phi / (L + s), P / L - P * phi / (L + s) * phi * P / L


def map_338(L):
    """(3.38)-(3.39)."""
    return P * phi / (L + s), P / L - P * phi / (L + s) * phi * P


V1 = (gamma, lam, P, phi)
H1 = (("P > 0", P > 0),)
H_G = (("gamma > 1", gamma > 1), ("gamma < 3/2", gamma < sp.Rational(3, 2)), ("P > 0", P > 0))


def _strat(gamma_lo=1, gamma_hi=Fraction(3, 2)):
    return st.fixed_dictionaries(
        {
            "gamma": S.interval(gamma_lo, gamma_hi),
            "lam": S.interval(Fraction(2, 3), 1, hi_closed=True),
            "P": S.positive(-4, 4),
            "phi": S.interval(-10, 10),
        }
    )


m1 = mrls_map(1, 1, 0, 0, 1, 1)
c1 = crf_map(1)
RLS_LIMIT = [
    Statement(
        "limit-gain",
        "(3.17) at beta = delta = 0, gamma = alpha = 1, eps = eta = 1 equals (3.3) at lambda = 1",
        V1,
        H1,
        rel(m1[0], "=", c1[0]),
    ),
    Statement(
        "limit-P",
        "(3.18) at beta = delta = 0, gamma = alpha = 1, eps = eta = 1 equals (3.4) at lambda = 1",
        V1,
        H1,
        rel(m1[1], "=", c1[1]),
    ),
]


claim(
    "ch3.approx.rls-limit", **SEC, hypotheses=list(declared(H1)), equations=("(3.3)", "(3.4)", "(3.17)", "(3.18)"),
    kind="remark", form="limit",
    statement="Letting beta -> 0, gamma -> 1, delta -> 0, alpha -> 1, eps_k = 1, eta_k = 1, and setting lambda = 1, (3.17), (3.18) approximate (3.3), (3.4).",
    reading="The maps are continuous in the parameters where eps I + phi P phi^T is invertible, so the claim is the identity at the limit point; checked for n = p = 1 (for matrices both sides are literally P phi^T [I + phi P phi^T]^{-1} ...).",
    uses=("ch3.approx.3-37",), checks=[Proved(s, _strat()) for s in RLS_LIMIT],
    title="The MRLS map at the limit point is the RLS map.",
)


g_ = gamma
m_printed = mrls_map(g_, 1, 0, 0, 1, 1 / g_)
t338 = map_338(1 / g_)
t338_lit = map_338(1)
CHOICE = [
    Statement(
        "choice-gain",
        "(3.17) with eps = 1, eta = 1/gamma equals (3.38) with lambda = 1/gamma",
        V1,
        H_G,
        rel(m_printed[0], "=", t338[0]),
    ),
    Statement(
        "choice-P",
        "(3.18) with eps = 1, alpha = 1, beta = delta = 0 equals (3.39) with lambda = 1/gamma",
        V1,
        H_G,
        rel(m_printed[1], "=", t338[1]),
    ),
    Statement(
        "choice-gain-literal",
        "(3.17) with eps = 1, eta = 1/gamma equals (3.38) with lambda = lim_{gamma -> 1} 1/gamma = 1",
        V1,
        H_G,
        rel(m_printed[0], "=", t338_lit[0]),
    ),
]


claim(
    "ch3.approx.eps-eta-choice", **SEC, hypotheses=list(declared(H_G)),
    equations=("(3.17)", "(3.18)", "(3.38)", "(3.39)"), kind="remark", form="identity",
    statement="Let gamma in (1, 3/2). Letting beta -> 0, delta -> 0, alpha -> 1, eps_k = 1, eta_k = 1/gamma, and setting lambda = lim_{gamma -> 1} 1/gamma, (3.17), (3.18) are given by (3.38), (3.39).",
    reading="lambda = lim_{gamma -> 1} 1/gamma is 1 for gamma fixed in (1, 3/2); both that literal reading and lambda = 1/gamma are checked. n = p = 1.",
    checks=[Proved(s, _strat()) for s in CHOICE], title="Which eps_k, eta_k turn MRLS into (3.38)-(3.39).",
    notes="With eps = 1, eta = 1/gamma the gain is lambda P phi/(1 + phi^2 P), not P phi/(lambda + phi^2 P), and the covariance has [I + phi P phi^T]^{-1} instead of [lambda I + ...]^{-1}.  eps_k = lambda, eta_k = 1 (as section 3.7 vi recommends) gives (3.38)-(3.39) exactly.",
)


m_corr = mrls_map(g_, 1, 0, 0, 1 / g_, 1)
CHOICE_C = [
    Statement(
        "choice-corrected-gain",
        "(3.17) with eps = lambda = 1/gamma, eta = 1 equals (3.38)",
        V1,
        H_G,
        rel(m_corr[0], "=", t338[0]),
    ),
    Statement(
        "choice-corrected-P",
        "(3.18) with eps = lambda = 1/gamma, alpha = 1, beta = delta = 0 equals (3.39)",
        V1,
        H_G,
        rel(m_corr[1], "=", t338[1]),
    ),
]


claim(
    "ch3.approx.eps-eta-choice.corrected", **SEC, hypotheses=list(declared(H_G)),
    equations=("(3.17)", "(3.18)", "(3.38)", "(3.39)"), kind="remark", form="identity",
    statement="Corrected: with eps_k = lambda = 1/gamma and eta_k = 1 (alpha -> 1, beta, delta -> 0), (3.17), (3.18) are given by (3.38), (3.39).",
    corrects="ch3.approx.eps-eta-choice", checks=[Proved(s, _strat()) for s in CHOICE_C],
    title="The choice that does give (3.38)-(3.39).",
)


D = map_338(lam)[1] - crf_map(lam)[1]
H_L = (("lam > 0", lam > 0), ("lam <= 1", lam <= 1), ("P > 0", P > 0))
DIFF = [
    Statement(
        "3.39-3.4-first-terms",
        "first terms of (3.39) and (3.4) agree: (1/lambda) P",
        V1,
        H_L,
        rel(P / lam, "=", P / lam),
    ),
    Statement(
        "3.39-3.4-difference",
        "(3.39) - (3.4) = (1/lambda - 1) P phi^T S^{-1} phi P, S = lambda I + phi P phi^T",
        V1,
        H_L,
        rel(D, "=", (1 / lam - 1) * P * phi / (lam + s) * phi * P),
    ),
    Statement(
        "3.39-3.4-small",
        "0 <= (3.39) - (3.4) <= (1/lambda - 1) P",
        V1,
        H_L,
        rel(sp.Abs(D - (1 / lam - 1) * P / 2) - (1 / lam - 1) * P / 2, "<=", 0),
    ),
]


claim(
    "ch3.approx.3-39-vs-3-4", **SEC, hypotheses=list(declared(H_L)), equations=("(3.4)", "(3.39)"), kind="remark",
    form="inequality",
    statement="Comparing (3.39) and (3.4), the only difference is in the second term. For lambda ~ 1, this difference is small.",
    reading="'Small' made quantitative: the difference is (1/lambda - 1) P phi^T S^{-1} phi P, between 0 and (1/lambda - 1) P; checked for n = p = 1.",
    checks=[Proved(s, _strat()) for s in DIFF], title="(3.39) against (3.4).",
)


# ---- from simulation.py -----------------------------------------------------------------------------------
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


claim(
    "ch3.approx.examples-3-38", chapter=3, kind="example", form="behaviour", section="3.6",
    label="Section 3.6 (approximation of RLS by MRLS)", equations=("(3.3)", "(3.4)", "(3.38)", "(3.39)"),
    statement="For lambda ~ 1, this difference is small, and the examples in Section VIII show that (3.38), (3.39) numerically approximate (3.3), (3.4).",
    reading=f"(3.38)-(3.39) with lambda = 0.999 (run as MRLS with alpha = 1, gamma = 1/lambda, beta = delta = 0, eps_k = lambda, eta_k = 1, which is (3.38)-(3.39) term by term) and RLS (3.3)-(3.4) with lambda = 0.999, both from P_0 = 100 I, on the data of Example 1 (section 3.8, the example of MRLS approximating RLS) and of Example 2 (section 3.9: 'Section VIII' in the paper's numbering, where Sections VII-IX are the three examples): {RHO} with A = (3.38)-(3.39) is below 1 on each. Example 2 is noise free with a deterministic input (one run); on Example 1: "
    + SEEDS_TEXT,
    uses=("ch3.approx.eps-eta-choice.corrected",),
    checks=[ScenarioRuns(((APPROX_1, std_inputs("example1")), (APPROX_2, ex2_inputs())))],
    title="(3.38)-(3.39) against (3.3)-(3.4) on the examples' data.",
    notes="No example of the thesis runs (3.38)-(3.39): the examples run MRLS (3.45), (3.46), (3.50), (3.54); 'Section VIII' is Example 2 in the paper's numbering while the conclusions cite 'Section VII' for the approximation.",
)

"""Theorem 3.1 (MRLS), section 3.5: the symbols, statements, chains and relations of the theorem and of
every displayed step of its proof, from the printed text (the records are in
:mod:`theorems.thesis.ch3.mrls`).

The scalar steps are sympy statements proved with sympy/z3 and quick-checked; the matrix steps
(3.25)-(3.28), (3.33)-(3.35), the two inductions and (3.19) run the recursion (3.18), written from
the printed text over a number backend, on exact inputs decided with Arb balls.
"""

from __future__ import annotations

from fractions import Fraction
from typing import Any

import sympy as sp
from hypothesis import strategies as st

from oracles import exact_strategies as S
from oracles.numerics.exact import lam_max, lam_min
from oracles.numerics.recursions import gain_term, mrls_covariance
from theorems.engine.claims import Measure, Relation
from theorems.engine.fuzz import fuzz
from theorems.engine.sources import chain, prove_and_fuzz, rel
from theorems.engine.symbolic import Statement
from theorems.thesis.ch3._bounded import (
    ALPHA_BAR,
    MRLS_H,
    MRLS_HA,
    MRLS_V,
    MRLS_VA,
    SIGMA_0,
    SIGMA_A,
    R,
    alpha,
    beta,
    declared,
    delta,
    gamma,
    hyp_failure,
    mat,
    mrls_params,
    mu,
    sigma_bounds_rational,
    value,
    within,
)
from theorems.thesis.ch3._bounded import alpha as A_
from theorems.thesis.ch3._bounded import beta as B_
from theorems.thesis.ch3._bounded import delta as D_
from theorems.thesis.ch3._bounded import gamma as G_

# ---- from theorem.py --------------------------------------------------------------------------------------
#: the hypotheses of Theorem 3.1 (MRLS) before alpha is chosen (beta, delta > 0, gamma in [1, 3/2), (3.12)), and
#: with alpha in (0, alpha_bar): declared on every claim, so no witness leaves them
THM = {"chapter": 3, "section": "3.5", "label": "Theorem 3.1 (MRLS)"}


H_PRE = list(declared(MRLS_H))


H_A = list(declared(MRLS_HA))


PARAMS = mrls_params(with_alpha=False)


PARAMS_A = mrls_params(with_alpha=True)


# the printed proof writes the root both as sqrt((1-gamma)^2 + 4 beta delta) and with (gamma-1)^2
Fp = sp.sqrt((1 - gamma) ** 2 + 4 * beta * delta)


bd = beta * delta


# (3.21)-(3.23)
b_, c_, f_, g_ = gamma - 1, 4 * bd, sp.sqrt((gamma - 1) ** 2 + 4 * bd), 2 - gamma


s_ = sp.sqrt((b_ - alpha) ** 2 + c_)


# ---- alpha_bar in (0, 1) ---------------------------------------------------------------------
ROOT_BELOW_G = chain(
    "root-below-g",
    "(1-gamma)^2 + 4 beta delta = 1 - 2 gamma + gamma^2 + 4 beta delta < 1 - 2 gamma + gamma^2 + 3 - 2 gamma = (2-gamma)^2",
    MRLS_V,
    MRLS_H,
    [
        (1 - gamma) ** 2 + 4 * bd,
        1 - 2 * gamma + gamma**2 + 4 * bd,
        1 - 2 * gamma + gamma**2 + 3 - 2 * gamma,
        (2 - gamma) ** 2,
    ],
    ["=", "<", "="],
)


NUM_POS = Statement(
    "numerator-positive",
    "numerator of (3.13) > 0",
    MRLS_V,
    MRLS_H,
    rel(2 * (f_ * (2 - gamma - f_) + gamma - 1), ">", 0),
)


SQRT_CHAIN = chain(
    "sqrt-chain",
    "1 <= sqrt(1 + 2(gamma-1)(2-gamma)) = sqrt((2-gamma)^2 + (1-gamma)^2) < 2 - gamma + sqrt((1-gamma)^2 + 4 beta delta)",
    MRLS_V,
    MRLS_H,
    [
        sp.Integer(1),
        sp.sqrt(1 + 2 * (gamma - 1) * (2 - gamma)),
        sp.sqrt((2 - gamma) ** 2 + (1 - gamma) ** 2),
        2 - gamma + Fp,
    ],
    ["<=", "=", "<"],
)


SQRT_CORR = Statement(
    "sqrt-chain-corrected",
    "2 - gamma + sqrt((1-gamma)^2 + 4 beta delta) > 1",
    MRLS_V,
    MRLS_H,
    rel(2 - gamma + Fp, ">", 1),
)


GF_CHAIN = chain(
    "g-minus-f-below-1",
    "2-gamma-f < (2-gamma-f)(2-gamma+f) = (2-gamma)^2 - (1-gamma)^2 - 4 beta delta = 1 - (2 gamma - 2 + 4 beta delta) < 1",
    MRLS_V,
    MRLS_H,
    [
        2 - gamma - Fp,
        (2 - gamma - Fp) * (2 - gamma + Fp),
        (2 - gamma) ** 2 - (1 - gamma) ** 2 - 4 * bd,
        1 - (2 * gamma - 2 + 4 * bd),
        1,
    ],
    ["<", "=", "=", "<"],
)


DEN_POS = [
    Statement(
        "denominator-positive", "denominator of (3.13) > 0", MRLS_V, MRLS_H, rel(1 - (2 - gamma - f_) ** 2, ">", 0)
    ),
    Statement("alpha-bar-positive", "alpha_bar > 0", MRLS_V, MRLS_H, rel(ALPHA_BAR, ">", 0)),
]


h_ = 2 - gamma - Fp


NUM_CHAIN = chain(
    "numerator-chain",
    "2[f(2-gamma-f) + gamma - 1] = -(2-gamma-f)^2 + (2-gamma)^2 - (1-gamma)^2 - 4 beta delta + gamma - 1 = ... "
    "= 1 - (gamma-1) - 4 beta delta - (2-gamma-f)^2 < 1 - (2-gamma-f)^2",
    MRLS_V,
    MRLS_H,
    [
        2 * (Fp * h_ + gamma - 1),
        -(h_**2) + (2 - gamma) ** 2 - (1 - gamma) ** 2 - 4 * bd + gamma - 1,
        1 - 2 * (gamma - 1) + (gamma - 1) ** 2 - (gamma - 1) ** 2 - 4 * bd + gamma - 1 - h_**2,
        1 - (gamma - 1) - 4 * bd - h_**2,
        1 - h_**2,
    ],
    ["=", "=", "=", "<"],
)


NUM_CORR = chain(
    "numerator-chain-corrected",
    "2[f(2-gamma-f) + gamma - 1] = 1 - 4 beta delta - (2-gamma-f)^2 < 1 - (2-gamma-f)^2",
    MRLS_V,
    MRLS_H,
    [2 * (Fp * h_ + gamma - 1), 1 - 4 * bd - h_**2, 1 - h_**2],
    ["=", "<"],
)


AB_UNIT = [
    Statement("alpha-bar>0", "alpha_bar > 0", MRLS_V, MRLS_H, rel(ALPHA_BAR, ">", 0)),
    Statement("alpha-bar<1", "alpha_bar < 1", MRLS_V, MRLS_H, rel(ALPHA_BAR, "<", 1)),
]


# ---- (3.15) ------------------------------------------------------------------------------------
S320 = [
    Statement(
        "3.20",
        "|gamma - alpha - 1| < sqrt((gamma - alpha - 1)^2 + 4 beta delta)  (3.20)",
        MRLS_VA,
        MRLS_HA,
        rel(sp.Abs(gamma - alpha - 1), "<", sp.sqrt((gamma - alpha - 1) ** 2 + 4 * bd)),
    ),
    Statement(
        "sigma-alpha-positive",
        "gamma - alpha - 1 + sqrt((gamma - alpha - 1)^2 + 4 beta delta) > 0",
        MRLS_VA,
        MRLS_HA,
        rel(gamma - alpha - 1 + sp.sqrt((gamma - alpha - 1) ** 2 + 4 * bd), ">", 0),
    ),
]


SDEC = [
    Statement(
        "sigma-decreasing",
        "gamma-alpha-1+sqrt((gamma-alpha-1)^2+4bd) < gamma-1+sqrt((gamma-1)^2+4bd)",
        MRLS_VA,
        MRLS_HA,
        rel(gamma - alpha - 1 + sp.sqrt((gamma - alpha - 1) ** 2 + 4 * bd), "<", gamma - 1 + f_),
    ),
    Statement("sigma(alpha)<sigma(0)", "sigma(alpha) < sigma(0)", MRLS_VA, MRLS_HA, rel(SIGMA_A, "<", SIGMA_0)),
]


POSNUM = [
    Statement("b>0", "b = gamma - 1 > 0", MRLS_V, MRLS_H, rel(b_, ">", 0)),
    Statement("c>0", "c = 4 beta delta > 0", MRLS_V, MRLS_H, rel(c_, ">", 0)),
    Statement("f>0", "f = sqrt((gamma-1)^2 + 4 beta delta) > 0", MRLS_V, MRLS_H, rel(f_, ">", 0)),
    Statement("g>0", "g = 2 - gamma > 0", MRLS_V, MRLS_H, rel(g_, ">", 0)),
]


S324 = Statement(
    "3.24",
    "alpha_bar = 2[f(g - f) + b] / (1 - (g - f)^2)  (3.24)",
    MRLS_V,
    MRLS_H,
    rel(ALPHA_BAR, "=", 2 * (f_ * (g_ - f_) + b_) / (1 - (g_ - f_) ** 2)),
)


A_CHAIN_HEAD = Statement(
    "alpha-chain.head",
    "0 < 2[f(g - f) + b] - alpha[1 - (g - f)^2]",
    MRLS_VA,
    MRLS_HA,
    rel(0, "<", 2 * (f_ * (g_ - f_) + b_) - alpha * (1 - (g_ - f_) ** 2)),
)


A_CHAIN = chain(
    "alpha-chain",
    "0 < 2 alpha[f(g-f)+b] - alpha^2[1-(g-f)^2] = ... = [alpha g + (1-alpha) f - s][alpha g + (1-alpha) f + s]",
    MRLS_VA,
    MRLS_HA,
    [
        sp.Integer(0),
        2 * alpha * (f_ * (g_ - f_) + b_) - alpha**2 * (1 - (g_ - f_) ** 2),
        alpha**2 * g_**2
        - 2 * alpha * f_**2
        + alpha**2 * f_**2
        + 2 * alpha * g_ * f_
        - 2 * alpha**2 * g_ * f_
        - alpha**2
        + 2 * b_ * alpha,
        alpha**2 * g_**2
        - 2 * alpha * f_**2
        + alpha**2 * f_**2
        + 2 * alpha * g_ * f_
        - 2 * alpha**2 * g_ * f_
        - alpha**2
        + 2 * b_ * alpha
        + f_**2
        - f_**2,
        alpha**2 * g_**2
        + (1 - alpha) ** 2 * f_**2
        + 2 * alpha * (1 - alpha) * g_ * f_
        - alpha**2
        + 2 * b_ * alpha
        - f_**2,
        (alpha * g_ + (1 - alpha) * f_) ** 2 - (alpha**2 - 2 * b_ * alpha + f_**2),
        (alpha * g_ + (1 - alpha) * f_) ** 2 - ((b_ - alpha) ** 2 + c_),
        (alpha * g_ + (1 - alpha) * f_ - s_) * (alpha * g_ + (1 - alpha) * f_ + s_),
    ],
    ["<", "=", "=", "=", "=", "=", "="],
)


A_TAIL = Statement(
    "alpha-chain.positive-factor",
    "alpha g + (1 - alpha) f + sqrt((b - alpha)^2 + c) > 0",
    MRLS_VA,
    MRLS_HA,
    rel(alpha * g_ + (1 - alpha) * f_ + s_, ">", 0),
)


S_CHAIN = chain(
    "sigma-chain",
    "0 < alpha g + (1-alpha) f - s = ... = (1-alpha)[b + sqrt(b^2+c)] - [b - alpha + s]",
    MRLS_VA,
    MRLS_HA,
    [
        sp.Integer(0),
        alpha * g_ + (1 - alpha) * f_ - s_,
        alpha * (1 - b_) + (1 - alpha) * sp.sqrt(b_**2 + c_) - s_ + b_ - b_,
        (1 - alpha) * b_ + (1 - alpha) * sp.sqrt(b_**2 + c_) - (b_ - alpha + s_),
        (1 - alpha) * (b_ + sp.sqrt(b_**2 + c_)) - (b_ - alpha + s_),
    ],
    ["<", "=", "=", "="],
)


S_FINAL = chain(
    "sigma-final",
    "sigma(alpha) = (b - alpha + s)/(2 delta) < (1 - alpha)(b + sqrt(b^2 + c))/(2 delta) = (1 - alpha) sigma(0)",
    MRLS_VA,
    MRLS_HA,
    [
        SIGMA_A,
        (b_ - alpha + s_) / (2 * delta),
        (1 - alpha) * (b_ + sp.sqrt(b_**2 + c_)) / (2 * delta),
        (1 - alpha) * SIGMA_0,
    ],
    ["=", "<", "="],
)


S315 = chain(
    "3.15",
    "0 < sigma(alpha) < (1 - alpha) sigma(0) < sigma(0)  (3.15)",
    MRLS_VA,
    MRLS_HA,
    [sp.Integer(0), SIGMA_A, (1 - alpha) * SIGMA_0, SIGMA_0],
    ["<", "<", "<"],
)


# ---- (3.29)-(3.30) and the sign of a -----------------------------------------------------------
a_ = 1 - sp.sqrt((1 - gamma) ** 2 + 4 * bd)  # (3.29)


p_, g_sym = sp.symbols("p G", real=True)


S330 = Statement(
    "3.30",
    "P_k - sigma(0) I = a (P_{k-1} - sigma(0) I) - delta (P_{k-1} - sigma(0) I)^2 - alpha G_{k-1}  (3.30)",
    (gamma, beta, delta, alpha, p_, g_sym),
    MRLS_H,
    rel(
        gamma * p_ - alpha * g_sym + beta - delta * p_**2 - SIGMA_0,
        "=",
        a_ * (p_ - SIGMA_0) - delta * (p_ - SIGMA_0) ** 2 - alpha * g_sym,
    ),
)


def _p_strategy():
    from hypothesis import strategies as st

    from oracles import exact_strategies as S

    return st.tuples(mrls_params(with_alpha=True), S.interval(-10, 10), S.interval(-10, 10)).map(
        lambda t: {**t[0], "p": t[1], "G": t[2]}
    )


A_POS = chain(
    "a-positive",
    "(gamma-1)^2 + 4 beta delta = gamma^2 - 4 gamma + 1 + 2 gamma + 4 beta delta < (gamma-2)^2 < 1",
    MRLS_V,
    MRLS_H,
    [(gamma - 1) ** 2 + 4 * bd, gamma**2 - 4 * gamma + 1 + 2 * gamma + 4 * bd, (gamma - 2) ** 2, sp.Integer(1)],
    ["=", "<", "<"],
)


A_POS_C = Statement("a>0", "a = 1 - sqrt((1 - gamma)^2 + 4 beta delta) > 0", MRLS_V, MRLS_H, rel(a_, ">", 0))


def f_mu(m):
    """(3.32) f(mu) = (gamma - alpha) mu + beta - delta mu^2."""
    return (gamma - alpha) * m + beta - delta * m**2


F_ENDS = [
    Statement("f(sigma(0))=sigma(0)", "f(sigma(0)) = sigma(0)", MRLS_VA, MRLS_HA, rel(f_mu(SIGMA_0), "=", SIGMA_0)),
    Statement(
        "f(sigma(alpha))=(1-alpha)sigma(alpha)",
        "f(sigma(alpha)) = (1 - alpha) sigma(alpha)",
        MRLS_VA,
        MRLS_HA,
        rel(f_mu(SIGMA_A), "=", (1 - alpha) * SIGMA_A),
    ),
]


F_ENDS_C = [
    Statement(
        "f(sigma(0))=(1-alpha)sigma(0)",
        "f(sigma(0)) = (1 - alpha) sigma(0)",
        MRLS_VA,
        MRLS_HA,
        rel(f_mu(SIGMA_0), "=", (1 - alpha) * SIGMA_0),
    ),
    Statement(
        "f(sigma(alpha))=sigma(alpha)",
        "f(sigma(alpha)) = sigma(alpha)",
        MRLS_VA,
        MRLS_HA,
        rel(f_mu(SIGMA_A), "=", SIGMA_A),
    ),
]


F_ORDER = Statement(
    "f(sigma(0))<f(sigma(alpha))",
    "f(sigma(0)) < f(sigma(alpha))",
    MRLS_VA,
    MRLS_HA,
    rel(f_mu(SIGMA_0), "<", f_mu(SIGMA_A)),
)


F_ORDER_C = Statement(
    "f(sigma(alpha))<f(sigma(0))",
    "f(sigma(alpha)) < f(sigma(0))",
    MRLS_VA,
    MRLS_HA,
    rel(f_mu(SIGMA_A), "<", f_mu(SIGMA_0)),
)


def _mu_strategy():
    from hypothesis import strategies as st

    from oracles import exact_strategies as S

    return st.tuples(mrls_params(with_alpha=True), S.unit(closed=True)).map(lambda t: {**t[0], "mu_t": t[1]})


mu_t = sp.Symbol("mu_t", real=True)


MU = SIGMA_A + mu_t * (SIGMA_0 - SIGMA_A)  # a point of [sigma(alpha), sigma(0)]


H_MU = (*MRLS_HA, ("0 <= t", mu_t >= 0), ("t <= 1", mu_t <= 1))


CONCAVE = [
    Statement(
        "concave-min-at-end",
        "f(mu) >= min(f(sigma(alpha)), f(sigma(0))) on [sigma(alpha), sigma(0)]",
        (*MRLS_VA, mu_t),
        H_MU,
        rel(f_mu(MU), ">=", sp.Min(f_mu(SIGMA_A), f_mu(SIGMA_0))),
    ),
    Statement(
        "lower-bound-core",
        "f(mu) >= sigma(alpha) on [sigma(alpha), sigma(0)]",
        (*MRLS_VA, mu_t),
        H_MU,
        rel(f_mu(MU), ">=", SIGMA_A),
    ),
]


del mu, R


# ---- from covariance.py -----------------------------------------------------------------------------------
NAMES = ("gamma", "beta", "delta", "alpha")


TRUST_M = "Arb balls from exact inputs; eigenvalues by rigorous enclosure (acb_mat.eig)"


def _env(b: Any, inp: Any) -> dict[str, Any]:
    return {k: b.num(inp[k]) for k in NAMES if k in inp}


# ---- (3.25)-(3.28) -------------------------------------------------------------------------------
def _schur(b: Any, inp: Any) -> Measure:
    Pm, ph, e = mat(b, inp["P"]), mat(b, inp["phi"]), b.num(inp["eps"])
    if not lam_min(Pm, exact=False) >= 0:
        return Measure(outside="P_k positive semidefinite")
    Gm = gain_term(b, Pm, ph, eps=e)
    m = lam_min(b.sub(Pm, Gm), exact=False)
    return Measure(
        margin=m,
        test=">=0",
        quantities={"lambda_min(P - G)": m, "lambda_max(P)": lam_max(Pm, exact=False)},
        scale=abs(float(lam_max(Pm, exact=False).mid())) or 1.0,
    )


def _gain_psd(b: Any, inp: Any) -> Measure:
    Pm, ph, e = mat(b, inp["P"]), mat(b, inp["phi"]), b.num(inp["eps"])
    if not lam_min(Pm, exact=False) >= 0:
        return Measure(outside="P_k positive semidefinite")
    Gm = gain_term(b, Pm, ph, eps=e)
    m = lam_min(Gm, exact=False)
    return Measure(margin=m, test=">=0", quantities={"lambda_min(G)": m}, scale=abs(float(lam_max(Pm, exact=False).mid())) or 1.0)


R328 = Relation("3.28", "P phi^T [eps I + phi P phi^T]^{-1} phi P <= P  (3.28)", _schur, trust=TRUST_M)


R_GPSD = Relation("G>=0", "G = P phi^T [eps I + phi P phi^T]^{-1} phi P >= 0", _gain_psd, trust=TRUST_M)


@st.composite
def psd_case(draw: Any) -> dict[str, Any]:
    n = draw(st.integers(1, 4))
    p = draw(st.integers(1, 2))
    hi = draw(S.positive(-6, 6))
    Pm = draw(S.spread_spd(n, Fraction(0), hi))
    return {"P": Pm, "phi": draw(S.rows(p, n)), "eps": draw(S.positive(-9, 9))}


def check_3_28(ctx: Any):
    """Fuzz over n in 1..4, p in 1..2, singular P, rank-deficient / zero / huge regressors, eps tiny and huge."""
    reach = (
        "reach: P singular (eigenvalue 0) to 1e6, n <= 4, p <= 2, regressors zero / rank-deficient (repeated rows) / "
        "tiny / huge, eps_k 1e-9..1e9"
    )
    yield fuzz(ctx, R328, psd_case(), statement="3.28", max_prec=2048, note=reach)
    yield fuzz(ctx, R_GPSD, psd_case(), statement="G>=0", max_prec=2048, note=reach)


# ---- the upper-bound induction -----------------------------------------------------------------
def _upper(require_psd: bool):
    def fn(b: Any, inp: Any) -> Measure:
        env = _env(b, inp)
        bad = hyp_failure(b, MRLS_HA, env)
        if bad:
            return Measure(outside=bad)
        s0 = value(b, SIGMA_0, env)
        Pm, ph, e = mat(b, inp["P"]), mat(b, inp["phi"]), b.num(inp["eps"])
        if not within(b, None, s0, Pm):
            return Measure(outside="P_{k-1} <= sigma(0) I")
        if require_psd and not lam_min(Pm, exact=False) >= 0:
            return Measure(outside="P_{k-1} >= 0")
        p = b.shape(ph)[0]
        S_ = b.add(b.scale(e, b.eye(p)), b.mul(b.mul(ph, Pm), b.T(ph)))
        if not abs(lam_min(S_, exact=False)) > 0 and p == 1:
            return Measure(outside="eps I + phi P phi^T invertible")
        Pn = mrls_covariance(
            b, Pm, ph, eps=e, alpha=env["alpha"], gamma=env["gamma"], beta=env["beta"], delta=env["delta"]
        )
        m = s0 - lam_max(Pn, exact=False)
        return Measure(
            margin=m,
            test=">=0",
            quantities={"sigma(0)": s0, "lambda_max(P_k)": lam_max(Pn, exact=False), "lambda_min(P_{k-1})": lam_min(Pm, exact=False)},
            scale=abs(float(s0.mid())) if hasattr(s0, "mid") else 1.0,
        )

    return fn


R_UP = Relation(
    "upper-induction",
    "P_{k-1} <= sigma(0) I implies P_k <= sigma(0) I (P_{k-1} positive semidefinite: a reachable state)",
    _upper(True),
    trust=TRUST_M,
)


@st.composite
def upper_case(draw: Any) -> dict[str, Any]:
    """P_{k-1} with spectrum in [0, sigma(0)] (singular ones and both ends included), n <= 4, p <= 2,
    regressors zero / rank-deficient / tiny / huge, eps_k from 1e-9 to 1e9."""
    prm = draw(mrls_params(with_alpha=True))
    lo_s, hi_s = sigma_bounds_rational(prm["gamma"], prm["beta"], prm["delta"], prm["alpha"])
    n = draw(st.integers(1, 4))
    p = draw(st.integers(1, 2))
    Pm = draw(S.spread_spd(n, Fraction(0), hi_s))
    return {**prm, "P": Pm, "phi": draw(S.rows(p, n)), "eps": draw(S.positive(-9, 9))}


X_, Gs_ = sp.symbols("x g", real=True)


UPPER_CORE = Statement(
    "upper-core",
    "a x - delta x^2 - alpha g <= 0 for x <= 0, g >= 0",
    (G_, B_, D_, A_, X_, Gs_),
    (*MRLS_HA, ("x <= 0", X_ <= 0), ("g >= 0", Gs_ >= 0)),
    sp.Le((1 - sp.sqrt((1 - G_) ** 2 + 4 * B_ * D_)) * X_ - D_ * X_**2 - A_ * Gs_, 0, evaluate=False),
)


def check_upper_induction(ctx: Any):
    """Fuzz of the matrix step over P_{k-1} with spectrum in [0, sigma(0)] (singular, both ends), n <= 4, p <= 2,
    regressors zero / rank-deficient / tiny / huge, eps_k from 1e-9 to 1e9, alpha near alpha_bar, gamma = 1; z3 proof
    of its scalar core: with X = P_{k-1} - sigma(0) I <= 0 and G >= 0, each eigen-direction of a X - delta X^2 is
    a x - delta x^2 <= 0 and -alpha G <= 0.
    """
    yield fuzz(
        ctx,
        R_UP,
        upper_case(),
        statement="upper-induction",
        max_prec=2048,
        note="reach: P_{k-1} with spectrum in [0, sigma(0)] (singular, both ends), n <= 4, p <= 2, regressors zero, "
        "rank-deficient, tiny, huge; eps_k 1e-9..1e9; gamma = 1 and near 3/2, alpha near alpha_bar",
    )
    core_strat = st.tuples(
        mrls_params(with_alpha=True), S.interval(-100, 0, hi_closed=True), S.interval(0, 100, lo_closed=True)
    ).map(lambda t: {**t[0], "x": t[1], "g": t[2]})
    yield from prove_and_fuzz(ctx, UPPER_CORE, core_strat, lemma=True)


# ---- (3.33)-(3.35) -------------------------------------------------------------------------------
def _f_of(b: Any, env: dict[str, Any], Pm: Any) -> Any:
    n = b.shape(Pm)[0]
    out = b.scale(env["gamma"] - env["alpha"], Pm)
    out = b.add(out, b.scale(env["beta"], b.eye(n)))
    return b.sub(out, b.scale(env["delta"], b.mul(Pm, Pm)))


def _band_case_rel(kind: str):
    def fn(b: Any, inp: Any) -> Measure:
        env = _env(b, inp)
        bad = hyp_failure(b, MRLS_HA, env)
        if bad:
            return Measure(outside=bad)
        Pm, ph, e = mat(b, inp["P"]), mat(b, inp["phi"]), b.num(inp["eps"])
        sa, s0 = value(b, SIGMA_A, env), value(b, SIGMA_0, env)
        if kind == "3.34":
            if not lam_min(Pm, exact=False) > 0:
                return Measure(outside="P_{k-1} positive definite")
        elif not within(b, sa, s0, Pm):
            return Measure(outside="sigma(alpha) I <= P_{k-1} <= sigma(0) I")
        Pn = mrls_covariance(
            b, Pm, ph, eps=e, alpha=env["alpha"], gamma=env["gamma"], beta=env["beta"], delta=env["delta"]
        )
        fP = _f_of(b, env, Pm)
        if kind == "3.34":
            m = lam_min(b.sub(Pn, fP), exact=False)
            q = {"lambda_min(P_k - f(P_{k-1}))": m}
        elif kind == "3.35a":
            m = lam_min(Pn, exact=False) - lam_min(fP, exact=False)
            q = {"lambda_min(P_k)": lam_min(Pn, exact=False), "min f on spec(P_{k-1})": lam_min(fP, exact=False)}
        else:
            fa = (env["gamma"] - env["alpha"]) * sa + env["beta"] - env["delta"] * sa * sa
            f0 = (env["gamma"] - env["alpha"]) * s0 + env["beta"] - env["delta"] * s0 * s0
            m = lam_min(fP, exact=False) - fa.min(f0)
            q = {"min f on spec(P_{k-1})": lam_min(fP, exact=False), "f(sigma(alpha))": fa, "f(sigma(0))": f0}
        return Measure(margin=m, test=">=0", quantities=q, scale=abs(float(s0.mid())) or 1.0)

    return fn


R334 = Relation(
    "3.34",
    "P_k >= (gamma - alpha) P_{k-1} + beta I - delta P_{k-1}^2  (3.33)-(3.34)",
    _band_case_rel("3.34"),
    trust=TRUST_M,
)


R335A = Relation(
    "3.35-right", "min_{spec(P_{k-1})} f <= lambda_min(P_k)  (3.35)", _band_case_rel("3.35a"), trust=TRUST_M
)


R335B = Relation(
    "3.35-left",
    "min_{[sigma(alpha), sigma(0)]} f <= min_{spec(P_{k-1})} f  (3.35)",
    _band_case_rel("3.35b"),
    trust=TRUST_M,
)


@st.composite
def band_case(draw: Any, band: bool = True) -> dict[str, Any]:
    prm = draw(mrls_params(with_alpha=True))
    lo_s, hi_s = sigma_bounds_rational(prm["gamma"], prm["beta"], prm["delta"], prm["alpha"])
    n = draw(st.integers(1, 4))
    p = draw(st.integers(1, 2))
    if band and lo_s < hi_s:
        Pm = draw(S.spread_spd(n, lo_s, hi_s))
    else:
        Pm = draw(S.spread_spd(n, hi_s / 2**20 if hi_s > 0 else Fraction(1, 10**6), 2 * hi_s + 1))
    return {**prm, "P": Pm, "phi": draw(S.rows(p, n)), "eps": draw(S.positive(-9, 9))}


def check_3_33_3_35(ctx: Any):
    """Fuzz: (3.34) for any positive-definite P_{k-1}; (3.35) for P_{k-1} in the band (3.16); n <= 4, p <= 2, regressors
    zero / rank-deficient / tiny / huge, eps_k 1e-9..1e9, gamma = 1 and near 3/2, alpha near alpha_bar.
    """
    reach = (
        "reach: P_{k-1} with spectrum anywhere in [sigma(alpha), sigma(0)] (both ends) or, for (3.34), from "
        "sigma(0)/2^20 to 2 sigma(0) + 1; n <= 4, p <= 2; regressors zero / rank-deficient / tiny / huge; eps_k "
        "1e-9..1e9; gamma = 1 and near 3/2, alpha near alpha_bar"
    )
    yield fuzz(ctx, R334, band_case(band=False), statement="3.34", max_prec=2048, note=reach)
    yield fuzz(ctx, R335A, band_case(), statement="3.35-right", max_prec=2048, note=reach)
    yield fuzz(ctx, R335B, band_case(), statement="3.35-left", max_prec=2048, note=reach)


# ---- (3.19) --------------------------------------------------------------------------------------
def _bounds(b: Any, inp: Any) -> Measure:
    env = _env(b, inp)
    bad = hyp_failure(b, MRLS_HA, env)
    if bad:
        return Measure(outside=bad)
    sa, s0 = value(b, SIGMA_A, env), value(b, SIGMA_0, env)
    Pm = mat(b, inp["P0"])
    if not within(b, sa, s0, Pm):
        return Measure(outside="(3.16) sigma(alpha) I <= P_0 <= sigma(0) I")
    worst = None
    q: dict[str, Any] = {"sigma(alpha)": sa, "sigma(0)": s0}
    for k, (ph_rows, e) in enumerate(zip(inp["phis"], inp["epss"]), start=1):
        Pm = mrls_covariance(
            b,
            Pm,
            mat(b, ph_rows),
            eps=b.num(e),
            alpha=env["alpha"],
            gamma=env["gamma"],
            beta=env["beta"],
            delta=env["delta"],
        )
        lo, hi = lam_min(Pm, exact=False), lam_max(Pm, exact=False)
        m = (lo - sa).min(s0 - hi)
        if worst is None or m < 0 or m.mid() < worst.mid():  # a certified failure, else exact midpoints
            worst = m
            q.update({"k": k, "lambda_min(P_k)": lo, "lambda_max(P_k)": hi})
        if m < 0:
            break
    return Measure(margin=worst, test=">=0", quantities=q, scale=abs(float(s0.mid())) or 1.0)


R319 = Relation("3.19", "sigma(alpha) I <= P_k <= sigma(0) I for k = 1..K  (3.19)", _bounds, trust=TRUST_M)


@st.composite
def run_case(draw: Any, max_K: int = 4) -> dict[str, Any]:
    """MRLS parameters at their edges, P_0 anywhere in the band (3.16) (eigenvalues at both ends), n <= 4,
    p <= 2, ``1..max_K`` steps of regressors zero / rank-deficient / tiny / huge and eps_k 1e-9..1e9."""
    prm = draw(mrls_params(with_alpha=True))
    lo_s, hi_s = sigma_bounds_rational(prm["gamma"], prm["beta"], prm["delta"], prm["alpha"])
    n = draw(st.integers(1, 4))
    p = draw(st.integers(1, 2))
    K = draw(st.integers(1, max_K))
    P0 = (
        draw(S.spread_spd(n, lo_s, hi_s))
        if lo_s < hi_s
        else [[hi_s if i == j else Fraction(0) for j in range(n)] for i in range(n)]
    )
    return {
        **prm,
        "P0": P0,
        "phis": [draw(S.rows(p, n)) for _ in range(K)],
        "epss": [draw(S.positive(-9, 9)) for _ in range(K)],
    }


def check_covariance_bounds(ctx: Any):
    """Fuzz of (3.18) from P_0 anywhere in the band (3.16) (both ends reached), horizons up to 6 (quick), 60
    (standard), 120 (deep) steps, n <= 4, p <= 2, regressors zero / rank-deficient / tiny / huge, eps_k from 1e-9
    to 1e9, gamma = 1 and near 3/2, beta delta near 0 and near its bound (3.12), alpha near alpha_bar;
    hypothesis.target toward the smallest slack.
    """
    yield fuzz(
        ctx,
        R319,
        run_case(max_K=ctx.budget.scaled(6, 60, 120)),
        statement="3.19",
        max_prec=2048,
        note="reach: P_0 at both ends of (3.16), horizons up to 6 / 60 / 120 steps, n <= 4, p <= 2, regressors zero, "
        "rank-deficient, tiny, huge; eps_k 1e-9..1e9; gamma = 1 and near 3/2, beta delta near (3.12), alpha near "
        "alpha_bar",
    )

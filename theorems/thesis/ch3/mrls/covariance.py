"""Theorem 3.1 (MRLS): the matrix steps (3.25)-(3.28), (3.33)-(3.35), the two inductions, and (3.19).

The recursion (3.18) is written here from the printed text over a number backend; each fuzzed
case is an exact input (rational P_0, regressors, eps_k) decided with Arb balls, eigenvalue
enclosures included.  Strategies reach P_0 at both ends of (3.16), regressors that are zero,
rank-deficient, tiny or huge, eps_k tiny and huge, alpha near alpha_bar and gamma = 1.
"""

from __future__ import annotations

from fractions import Fraction
from typing import Any

import sympy as sp
from hypothesis import strategies as st

from oracles import exact_strategies as S
from oracles.numerics.recursions import gain_term, mrls_covariance
from theorems.engine.claims import Measure, Relation, claim
from theorems.engine.fuzz import fuzz
from theorems.engine.symbolic import Statement
from theorems.thesis.ch3._bounded import (
    MRLS_HA,
    SIGMA_0,
    SIGMA_A,
    band_hypothesis,
    declared,
    hyp_failure,
    lam_max,
    lam_min,
    mat,
    mrls_params,
    pd_hypothesis,
    positive_entries,
    sigma_bounds_rational,
    value,
    within,
)
from theorems.thesis.ch3._bounded import alpha as A_
from theorems.thesis.ch3._bounded import beta as B_
from theorems.thesis.ch3._bounded import delta as D_
from theorems.thesis.ch3._bounded import gamma as G_
from theorems.engine.sources import prove_and_fuzz

THM = {"chapter": 3, "section": "3.5", "label": "Theorem 3.1 (MRLS)"}
NAMES = ("gamma", "beta", "delta", "alpha")
TRUST_M = "Arb balls from exact inputs; eigenvalues by rigorous enclosure (acb_mat.eig)"


#: alpha in (0, alpha_bar) and the hypotheses before it (beta, delta > 0, gamma in [1, 3/2), (3.12))
H_A = list(declared(MRLS_HA))


def _env(b: Any, inp: Any) -> dict[str, Any]:
    return {k: b.num(inp[k]) for k in NAMES if k in inp}


# ---- (3.25)-(3.28) -------------------------------------------------------------------------------
def _schur(b: Any, inp: Any) -> Measure:
    Pm, ph, e = mat(b, inp["P"]), mat(b, inp["phi"]), b.num(inp["eps"])
    if not lam_min(b, Pm) >= 0:
        return Measure(outside="P_k positive semidefinite")
    Gm = gain_term(b, Pm, ph, eps=e)
    m = lam_min(b, b.sub(Pm, Gm))
    return Measure(
        margin=m,
        test=">=0",
        quantities={"lambda_min(P - G)": m, "lambda_max(P)": lam_max(b, Pm)},
        scale=abs(float(lam_max(b, Pm).mid())) or 1.0,
    )


def _gain_psd(b: Any, inp: Any) -> Measure:
    Pm, ph, e = mat(b, inp["P"]), mat(b, inp["phi"]), b.num(inp["eps"])
    if not lam_min(b, Pm) >= 0:
        return Measure(outside="P_k positive semidefinite")
    Gm = gain_term(b, Pm, ph, eps=e)
    m = lam_min(b, Gm)
    return Measure(margin=m, test=">=0", quantities={"lambda_min(G)": m}, scale=abs(float(lam_max(b, Pm).mid())) or 1.0)


R328 = Relation("3.28", "P phi^T [eps I + phi P phi^T]^{-1} phi P <= P  (3.28)", _schur, trust=TRUST_M)
R_GPSD = Relation("G>=0", "G = P phi^T [eps I + phi P phi^T]^{-1} phi P >= 0", _gain_psd, trust=TRUST_M)


@st.composite
def psd_case(draw: Any) -> dict[str, Any]:
    n = draw(st.integers(1, 4))
    p = draw(st.integers(1, 2))
    hi = draw(S.positive(-6, 6))
    Pm = draw(S.spread_spd(n, Fraction(0), hi))
    return {"P": Pm, "phi": draw(S.rows(p, n)), "eps": draw(S.positive(-9, 9))}


@claim(
    "ch3.mrls.proof.3-28",
    **THM,
    equations=("(3.25)", "(3.26)", "(3.27)", "(3.28)"),
    kind="proof step",
    form="inequality",
    statement="For P_k positive semidefinite and eps_k > 0, M_k (3.25) = (3.26) is positive semidefinite, so is N_k "
    "(3.27), and the Schur complement gives P_k phi(k)^T [eps_k + phi(k) P_k phi(k)^T]^{-1} phi(k) P_k <= P_k (3.28).",
    reading="(3.28) prints [eps_k + phi P phi^T]; with p >= 2 outputs the scalar eps_k stands for eps_k I as in (3.17).",
    hypotheses=[
        band_hypothesis("P_k positive semidefinite", "P_k >= 0", "P", None, None),
        positive_entries("eps_k > 0", "eps"),
    ],
    relations=(R328, R_GPSD),
)
def check_3_28(ctx: Any):
    """(3.28): the gain term G_k lies between 0 and P_k.

    Statement
    ---------
    P_k >= 0, eps_k > 0 imply G_k = P_k phi^T [eps_k I + phi P_k phi^T]^{-1} phi P_k <= P_k; also G_k >= 0.

    Checks
    ------
    Fuzz over n in 1..4, p in 1..2, singular P, rank-deficient / zero / huge regressors, eps tiny and huge.

    Trust
    -----
    Arb balls from exact inputs with rigorous eigenvalue enclosures.
    """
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
        if require_psd and not lam_min(b, Pm) >= 0:
            return Measure(outside="P_{k-1} >= 0")
        p = b.shape(ph)[0]
        S_ = b.add(b.scale(e, b.eye(p)), b.mul(b.mul(ph, Pm), b.T(ph)))
        if not abs(lam_min(b, S_)) > 0 and p == 1:
            return Measure(outside="eps I + phi P phi^T invertible")
        Pn = mrls_covariance(
            b, Pm, ph, eps=e, alpha=env["alpha"], gamma=env["gamma"], beta=env["beta"], delta=env["delta"]
        )
        m = s0 - lam_max(b, Pn)
        return Measure(
            margin=m,
            test=">=0",
            quantities={"sigma(0)": s0, "lambda_max(P_k)": lam_max(b, Pn), "lambda_min(P_{k-1})": lam_min(b, Pm)},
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


@claim(
    "ch3.mrls.proof.upper-induction",
    **THM,
    equations=("(3.16)", "(3.29)", "(3.30)"),
    kind="proof step",
    form="inequality",
    statement="Let k >= 1. By (3.16), P_0 <= sigma(0) I. Suppose that P_{k-1} <= sigma(0) I. Since a is positive, it "
    "follows from P_{k-1} <= sigma(0) I and (3.30) that P_k - sigma(0) I <= 0.",
    reading="P_{k-1} is a state of the MRLS recursion from a positive-definite P_0 (3.16): positive semidefinite (the "
    "proof's (3.28) supposes it, and the lower-bound induction gives P_{k-1} >= sigma(alpha) I > 0). The step uses "
    "G_{k-1} >= 0, which (3.28) gives for such P_{k-1}.",
    uses=("ch3.mrls.proof.3-30", "ch3.mrls.proof.a-positive", "ch3.mrls.proof.3-28"),
    hypotheses=[
        *H_A,
        band_hypothesis(
            "induction hypothesis P_{k-1} <= sigma(0) I",
            "P_{k-1} <= sigma(0) I",
            "P",
            None,
            SIGMA_0,
            params=NAMES,
            relations=("upper-induction",),
        ),
        band_hypothesis(
            "P_{k-1} positive semidefinite (reachable: P_0 > 0 by (3.16), P_{k-1} >= sigma(alpha) I by the lower induction)",
            "P_{k-1} >= 0",
            "P",
            None,
            None,
            relations=("upper-induction",),
        ),
        positive_entries("eps_k > 0", "eps", relations=("upper-induction",)),
    ],
    relations=(R_UP, UPPER_CORE.relation()),
)
def check_upper_induction(ctx: Any):
    """The upper-bound induction step, on the states the recursion reaches.

    Statement
    ---------
    P_{k-1} <= sigma(0) I and (3.30) with a > 0 give P_k <= sigma(0) I.

    Checks
    ------
    Fuzz of the matrix step over P_{k-1} with spectrum in [0, sigma(0)] (singular, both ends), n <= 4, p <= 2,
    regressors zero / rank-deficient / tiny / huge, eps_k from 1e-9 to 1e9, alpha near alpha_bar, gamma = 1; z3 proof
    of its scalar core: with X = P_{k-1} - sigma(0) I <= 0 and G >= 0, each eigen-direction of a X - delta X^2 is
    a x - delta x^2 <= 0 and -alpha G <= 0.

    Trust
    -----
    Arb balls and eigenvalue enclosures (matrix fuzz); z3 nlsat (scalar core, a lemma); the spectral mapping of a
    polynomial in one symmetric matrix (stated, not machine-checked).

    Notes
    -----
    An earlier version refuted the step on an indefinite P_{k-1} (where -alpha G_{k-1} can be positive and
    unbounded).  No state of the recursion is indefinite: P_0 > 0 by (3.16) and the lower-bound induction keeps
    P_{k-1} >= sigma(alpha) I, so the witness was outside what the thesis allows (rule 1).  The argument is terse --
    it needs G_{k-1} >= 0, i.e. the two inductions run jointly -- but it holds on every reachable state.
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
            if not lam_min(b, Pm) > 0:
                return Measure(outside="P_{k-1} positive definite")
        elif not within(b, sa, s0, Pm):
            return Measure(outside="sigma(alpha) I <= P_{k-1} <= sigma(0) I")
        Pn = mrls_covariance(
            b, Pm, ph, eps=e, alpha=env["alpha"], gamma=env["gamma"], beta=env["beta"], delta=env["delta"]
        )
        fP = _f_of(b, env, Pm)
        if kind == "3.34":
            m = lam_min(b, b.sub(Pn, fP))
            q = {"lambda_min(P_k - f(P_{k-1}))": m}
        elif kind == "3.35a":
            m = lam_min(b, Pn) - lam_min(b, fP)
            q = {"lambda_min(P_k)": lam_min(b, Pn), "min f on spec(P_{k-1})": lam_min(b, fP)}
        else:
            fa = (env["gamma"] - env["alpha"]) * sa + env["beta"] - env["delta"] * sa * sa
            f0 = (env["gamma"] - env["alpha"]) * s0 + env["beta"] - env["delta"] * s0 * s0
            m = lam_min(b, fP) - fa.min(f0)
            q = {"min f on spec(P_{k-1})": lam_min(b, fP), "f(sigma(alpha))": fa, "f(sigma(0))": f0}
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


@claim(
    "ch3.mrls.proof.3-33-3-35",
    **THM,
    equations=("(3.31)", "(3.32)", "(3.33)", "(3.34)", "(3.35)"),
    kind="proof step",
    form="inequality",
    statement="Since P_{k-1} is positive definite, P_{k-1} >= G_{k-1}, and thus P_k = gamma P_{k-1} - alpha G_{k-1} + "
    "beta I - delta P_{k-1}^2 (3.33) >= (gamma - alpha) P_{k-1} + beta I - delta P_{k-1}^2 (3.34); since spec(P_{k-1}) "
    "is in [sigma(alpha), sigma(0)], min_{[sigma(alpha), sigma(0)]} f <= min_{spec(P_{k-1})} f <= lambda_min(P_k) (3.35).",
    uses=("ch3.mrls.proof.3-28",),
    hypotheses=[
        *H_A,
        pd_hypothesis("P_{k-1} positive definite", "P", relations=("3.34",)),
        band_hypothesis(
            "sigma(alpha) I <= P_{k-1} <= sigma(0) I (the induction hypotheses)",
            "sigma(alpha) I <= P_{k-1} <= sigma(0) I",
            "P",
            SIGMA_A,
            SIGMA_0,
            params=NAMES,
            relations=("3.35-right", "3.35-left"),
        ),
        positive_entries("eps_k > 0", "eps"),
    ],
    relations=(R334, R335A, R335B),
)
def check_3_33_3_35(ctx: Any):
    """(3.33)-(3.35): the lower-bound step reduced to the scalar function f (3.32).

    Statement
    ---------
    (3.33), (3.34) and both inequalities of (3.35), as printed.

    Checks
    ------
    Fuzz: (3.34) for any positive-definite P_{k-1}; (3.35) for P_{k-1} in the band (3.16); n <= 4, p <= 2, regressors
    zero / rank-deficient / tiny / huge, eps_k 1e-9..1e9, gamma = 1 and near 3/2, alpha near alpha_bar.

    Trust
    -----
    Arb balls and rigorous eigenvalue enclosures.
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
        lo, hi = lam_min(b, Pm), lam_max(b, Pm)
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


@claim(
    "ch3.mrls.covariance-bounds",
    **THM,
    equations=("(3.16)", "(3.17)", "(3.18)", "(3.19)"),
    kind="theorem",
    form="inequality",
    statement="Let theta_0, P_0 with P_0 positive definite satisfying sigma(alpha) I <= P_0 <= sigma(0) I (3.16); for "
    "all k >= 0 let eps_k, eta_k > 0, y(k) in R^p, phi(k) in R^{p x n}, and consider (3.17), (3.18). Then for all "
    "k >= 1, sigma(alpha) I <= P_k <= sigma(0) I (3.19).",
    reading="eta_k and y(k) do not enter (3.18), so the covariance recursion is fuzzed alone.",
    uses=(
        "ch3.mrls.sigma-bounds",
        "ch3.mrls.proof.3-28",
        "ch3.mrls.proof.upper-induction",
        "ch3.mrls.proof.3-33-3-35",
        "ch3.mrls.proof.concavity",
        "ch3.mrls.proof.f-endpoints",
        "ch3.mrls.proof.f-order",
    ),
    hypotheses=[
        *H_A,
        band_hypothesis(
            "(3.16) P_0 positive definite, sigma(alpha) I <= P_0 <= sigma(0) I",
            "sigma(alpha) I <= P_0 <= sigma(0) I  (3.16)",
            "P0",
            SIGMA_A,
            SIGMA_0,
            params=NAMES,
        ),
        positive_entries("eps_k > 0", "epss"),
    ],
    relations=(R319,),
)
def check_covariance_bounds(ctx: Any):
    """(3.19): the MRLS covariance stays in [sigma(alpha), sigma(0)].

    Statement
    ---------
    Under (3.12), alpha in (0, alpha_bar) and (3.16), sigma(alpha) I <= P_k <= sigma(0) I for all k >= 1.

    Checks
    ------
    Fuzz of (3.18) from P_0 anywhere in the band (3.16) (both ends reached), horizons up to 6 (quick), 60
    (standard), 120 (deep) steps, n <= 4, p <= 2, regressors zero / rank-deficient / tiny / huge, eps_k from 1e-9
    to 1e9, gamma = 1 and near 3/2, beta delta near 0 and near its bound (3.12), alpha near alpha_bar;
    hypothesis.target toward the smallest slack.

    Trust
    -----
    Arb balls from exact inputs, rigorous eigenvalue enclosures.  Supported, never proved: the scalar core of
    each induction step is proved by z3 (see the corrected proof steps it rests on).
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

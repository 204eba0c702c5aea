"""Theorem 3.1 (EFRA), section 3.4: (3.5)-(3.10), statements (i)-(iii), the RLS comparison, (3.11).

(3.10) prints ``P_k phi(k) phi(k)^T P_k`` with ``phi(k)`` in R^{1 x n}: for n >= 2 the product
``P_k phi(k)`` is not defined (``ch3.efra.update-well-formed`` is ``ill-formed``).  The printed
statements (i)-(iii) rest on it: for n >= 2 they are ``ill-formed (rests on
ch3.efra.update-well-formed)``, and their own evidence is computed where the print typechecks,
n = 1.  Their meaningful reading for every n, ``P_k phi(k)^T phi(k) P_k`` (Goodwin's EFRA with the
regressor a row), is the ``.corrected`` claims.  No printed claim is refuted under the scalar
reading ``phi(k) phi(k)^T = ||phi(k)||^2`` (a reading the author cannot have meant, since it makes
(3.10) ignore the direction of the regressor); what that reading does is the labelled variant
``ch3.efra.bounds-scalar-reading``.
"""

from __future__ import annotations

from fractions import Fraction
from typing import Any

import sympy as sp
from hypothesis import strategies as st

from oracles import exact_strategies as S
from oracles.numerics.exact import lam_max, lam_min, to_fmpq
from theorems.engine.claims import Hypothesis, Measure, Relation, claim
from theorems.engine.fuzz import fuzz
from theorems.engine.sources import Computed, Proved, prove_and_fuzz, rel
from theorems.engine.symbolic import Statement
from theorems.thesis.ch3._bounded import (
    EFRA_H,
    EFRA_V,
    NU,
    SIGMA_E,
    R,
    alpha,
    arb_lower,
    arb_upper,
    band_hypothesis,
    beta,
    declared,
    delta,
    efra_params,
    gamma,
    hyp_failure,
    lam,
    mat,
    value,
    within,
)

THM = {"chapter": 3, "section": "3.4", "label": "Theorem 3.1 (EFRA)"}
TRUST_M = "Arb balls from exact inputs; eigenvalues by rigorous enclosure (acb_mat.eig)"
NAMES = ("alpha", "gamma", "beta", "delta")


# ---- (3.10) as printed ---------------------------------------------------------------------------
def _conformable(b: Any, inp: Any) -> Measure:
    n = int(inp["n"])
    if n < 1:
        return Measure(outside="n >= 1")
    # P_k is n x n, phi(k) is 1 x n: P_k phi(k) needs cols(P_k) = rows(phi(k))
    return Measure(margin=b.num(1 - n), test="==0", quantities={"cols(P_k)": b.num(n), "rows(phi(k))": b.num(1)})


R_WF = Relation(
    "conformable",
    "P_k phi(k) is defined: cols(P_k) = n equals rows(phi(k)) = 1",
    _conformable,
    trust="integer arithmetic on the shapes",
)


def check_update_well_formed(ctx: Any):
    """The shapes of the product P_k phi(k) phi(k)^T P_k, for every n searched."""
    yield fuzz(
        ctx,
        R_WF,
        st.fixed_dictionaries({"n": st.integers(1, 8).map(Fraction)}),
        statement="conformable",
        try_exact=True,
    )


claim(
    "ch3.efra.update-well-formed", **THM, equations=("(3.10)",), kind="definition", form="well-formed",
    statement="P_{k+1} = (1 + gamma) P_k - alpha/(1 + phi(k) P_k phi(k)^T) P_k phi(k) phi(k)^T P_k + beta I - delta P_k^2 "
    "(3.10), with phi(k) in R^{1 x n}.",
    relations=(R_WF,), checks=[Computed(check_update_well_formed, trust="Integer arithmetic on the shapes.")],
    title="(3.10) as printed is a well-formed n x n matrix expression.",
    notes="""(3.10) with phi(k) in R^{1 x n}.

    P_k (n x n) times phi(k) (1 x n) is defined only for n = 1.  The intended term is P_k phi(k)^T phi(k) P_k.""",
)


def efra_P(b: Any, Pm: Any, ph: Any, env: dict[str, Any], scalar: bool) -> Any:
    """(3.10) with the outer product ``P phi^T phi P`` (``scalar=False``; for n = 1 this is (3.10) as
    printed) or the scalar reading ``||phi||^2 P^2`` of the labelled variant (``scalar=True``)."""
    n = b.shape(Pm)[0]
    s = b.entry(b.mul(b.mul(ph, Pm), b.T(ph)), 0, 0)  # phi P phi^T, 1 x 1
    coef = env["alpha"] / (1 + s)
    if scalar:
        nrm2 = b.entry(b.mul(ph, b.T(ph)), 0, 0)
        term = b.scale(nrm2, b.mul(Pm, Pm))
    else:
        PphT = b.mul(Pm, b.T(ph))
        term = b.mul(PphT, b.T(PphT))
    out = b.sub(b.scale(1 + env["gamma"], Pm), b.scale(coef, term))
    out = b.add(out, b.scale(env["beta"], b.eye(n)))
    return b.sub(out, b.scale(env["delta"], b.mul(Pm, Pm)))


def _env(b: Any, inp: Any) -> dict[str, Any]:
    return {k: b.num(inp[k]) for k in NAMES}


def _bounds_rel(scalar: bool, which: str):
    def fn(b: Any, inp: Any) -> Measure:
        env = _env(b, inp)
        bad = hyp_failure(b, EFRA_H, env)
        if bad:
            return Measure(outside=bad)
        sg, nu = value(b, SIGMA_E, env), value(b, NU, env)
        Pm = mat(b, inp["P0"])
        if not within(b, sg, nu, Pm):
            return Measure(outside="(3.8) sigma I <= P_0 <= nu I")
        worst, q = None, {"sigma": sg, "nu": nu, "K": len(inp["phis"])}
        for k, ph in enumerate(inp["phis"], start=1):
            Pm = efra_P(b, Pm, mat(b, ph), env, scalar)
            lo, hi = lam_min(Pm, exact=False), lam_max(Pm, exact=False)
            if which == "i":
                m = (lo - sg).min(nu - hi)
            else:  # (ii): beta I + gamma P_k - delta P_k^2 >= 0
                n = b.shape(Pm)[0]
                Q = b.sub(
                    b.add(b.scale(env["beta"], b.eye(n)), b.scale(env["gamma"], Pm)),
                    b.scale(env["delta"], b.mul(Pm, Pm)),
                )
                m = lam_min(Q, exact=False)
            if worst is None or m < 0 or m.mid() < worst.mid():  # a certified failure, else exact midpoints
                worst = m
                q.update({"k": k, "lambda_min(P_k)": lo, "lambda_max(P_k)": hi})
            if m < 0:
                break
        return Measure(margin=worst, test=">=0", quantities=q, scale=abs(float(nu.mid())) or 1.0)

    return fn


@st.composite
def efra_run(draw: Any, max_n: int = 4, max_K: int = 4, min_n: int = 1) -> dict[str, Any]:
    """EFRA parameters at the edges of (3.5), P_0 anywhere in the band (3.8) (both ends reached),
    n in ``min_n..max_n``, ``1..max_K`` regressors: zero, sparse, tiny, huge, or along one eigendirection
    of P_0 (the smallest, or any) scaled over twelve decades."""
    prm = draw(efra_params())
    import flint

    with flint.ctx.workprec(256):
        q = {k: flint.arb(to_fmpq(v)) for k, v in prm.items()}
        a, g, be, d = q["alpha"], q["gamma"], q["beta"], q["delta"]
        sg = ((a - g) ** 2 + 4 * be * d).sqrt() - (a - g)
        sg = sg / (2 * d)
        nu = (g + (g * g + 4 * be * d).sqrt()) / (2 * d)
        lo, hi = arb_upper(sg), arb_lower(nu)
    n = draw(st.integers(min_n, max_n))
    K = draw(st.integers(1, max_K))
    if not lo < hi:
        P0 = [[hi if i == j else Fraction(0) for j in range(n)] for i in range(n)]
        return {**prm, "P0": P0, "phis": [[draw(S.row(n))] for _ in range(K)]}
    P0, d, Q = draw(S.eigen_spd(n, lo, hi))
    if n >= 2 and draw(st.booleans()):
        # excitation along one eigendirection of P_0 (the smallest or any), scaled over many decades:
        # the regressor meets a covariance that may be large in every other direction
        j = min(range(n), key=d.__getitem__) if draw(st.booleans()) else draw(st.integers(0, n - 1))
        phis = [[[c * x for x in Q[j]]] for c in draw(st.lists(S.positive(-6, 6), min_size=K, max_size=K))]
    else:
        phis = [[draw(S.row(n))] for _ in range(K)]
    return {**prm, "P0": P0, "phis": phis}


#: the hypotheses of Theorem 3.1 (EFRA), as predicates on the parameters and P_0
EFRA_HYPS = declared(EFRA_H)


def p0_band(*relations: str) -> Hypothesis:
    """(3.8) on the input P0 of the named relations (P_0 positive semidefinite within [sigma, nu])."""
    return band_hypothesis(
        "(3.8) sigma I <= P_0 <= nu I (P_0 positive semidefinite)",
        "sigma I <= P_0 <= nu I  (3.8)",
        "P0",
        SIGMA_E,
        NU,
        relations=relations,
    )


def n_is_1(*relations: str) -> Hypothesis:
    """Where (3.10) as printed typechecks: n = 1."""
    return Hypothesis(
        "(3.10) typechecks: n = 1 (ch3.efra.update-well-formed)",
        "phi(k) in R^{1 x 1}: the only n for which P_k phi(k) phi(k)^T P_k is defined",
        lambda b, inp: len(inp["P0"]) == 1 and all(len(r) == 1 and len(r[0]) == 1 for r in inp["phis"]),
        relations,
    )


def _horizon(ctx: Any) -> int:
    """Longest regressor sequence drawn: 6 (quick), 60 (standard), 120 (deep)."""
    return ctx.budget.scaled(6, 60, 120)


R_I = Relation(
    "i", "sigma I <= P_k <= nu I for k = 1..K  (i), (3.10) as printed (n = 1)", _bounds_rel(False, "i"), trust=TRUST_M
)
R_I_C = Relation(
    "i-corrected",
    "sigma I <= P_k <= nu I for k = 1..K  (i), (3.10) with P phi^T phi P",
    _bounds_rel(False, "i"),
    trust=TRUST_M,
)
R_I_SCALAR = Relation(
    "i-scalar-reading",
    "sigma I <= P_k <= nu I for k = 1..K  (i), (3.10) read as ||phi||^2 P_k^2",
    _bounds_rel(True, "i"),
    trust=TRUST_M,
)
R_II = Relation(
    "ii",
    "beta I + gamma P_k - delta P_k^2 >= 0  (ii), (3.10) as printed (n = 1)",
    _bounds_rel(False, "ii"),
    trust=TRUST_M,
)
R_II_C = Relation(
    "ii-corrected",
    "beta I + gamma P_k - delta P_k^2 >= 0  (ii), (3.10) with P phi^T phi P",
    _bounds_rel(False, "ii"),
    trust=TRUST_M,
)

p_ = sp.Symbol("p", real=True)
NU_GE = Statement(
    "lower-core", "(3.5) implies (1 - alpha) nu >= sigma", EFRA_V, EFRA_H, rel((1 - alpha) * NU, ">=", SIGMA_E)
)
MONO = Statement(
    "upper-core",
    "(3.5) implies gamma^2 + 4 beta delta < 1 (so (1+gamma)p + beta - delta p^2 increases on [0, nu])",
    EFRA_V,
    EFRA_H,
    rel(gamma**2 + 4 * beta * delta, "<", 1),
)
II_CORE = Statement(
    "ii-core",
    "sigma <= p <= nu implies beta + gamma p - delta p^2 >= 0",
    (*EFRA_V, p_),
    (*EFRA_H, ("p >= sigma", p_ >= SIGMA_E), ("p <= nu", p_ <= NU)),
    rel(beta + gamma * p_ - delta * p_**2, ">=", 0),
)

I_STATEMENT = (
    "Let alpha in (0, 1), gamma in (0, alpha), beta, delta > 0 with (3.5), sigma (3.6), nu (3.7), P_0 with "
    "sigma I <= P_0 <= nu I (3.8), phi(k) in R^{1 x n}, and (3.9), (3.10). Then i) for all k >= 0, sigma I <= P_k <= nu I."
)
REACH = (
    "parameters at the edges of (3.5) (beta delta up to its bound, delta from 1e-6 to 1e6, gamma near 0, alpha, "
    "2 alpha - 1), P_0 anywhere in [sigma, nu] with eigenvalues at both ends, n = 1..4, regressors zero, sparse, "
    "tiny, huge or along one eigendirection of P_0 scaled over twelve decades, horizons up to 6 (quick), 60 "
    "(standard), 120 (deep) steps; hypothesis.target toward the smallest slack"
)


def _core_strategy():
    return st.tuples(efra_params(), S.unit(closed=True)).map(lambda t: {**t[0], "t": t[1]})


def check_bounds_i(ctx: Any):
    """Fuzz of the printed recursion with n = 1 (where phi P phi^T phi P = phi^2 P^2 and the printed term is defined),
    parameters at the edges of (3.5), P_0 at both ends of (3.8), regressors zero, tiny or huge, horizons up to 6 / 60 /
    120 steps.
    """
    yield fuzz(
        ctx, R_I, efra_run(max_n=1, max_K=_horizon(ctx)), statement="i", max_prec=2048, note="n = 1; reach: " + REACH
    )


claim(
    "ch3.efra.bounds-i", **THM, equations=("(3.5)", "(3.6)", "(3.7)", "(3.8)", "(3.10)"), kind="theorem",
    form="inequality", statement=I_STATEMENT,
    reading="(3.10) as printed typechecks only for n = 1 (ch3.efra.update-well-formed): there it is checked; for n >= 2 "
    "the statement rests on the ill-formed formula, and its meaningful reading is ch3.efra.bounds-i.corrected.",
    uses=("ch3.efra.update-well-formed",), hypotheses=[*EFRA_HYPS, p0_band("i"), n_is_1("i")], relations=(R_I,),
    checks=[Computed(check_bounds_i, trust="Arb balls and eigenvalue enclosures.")],
    title="EFRA (i) with (3.10) as printed, where it typechecks (n = 1).",
    notes="""sigma I <= P_k <= nu I for all k.

    For n >= 2 the printed (3.10) does not typecheck, so the claim is ill-formed (rests on
    ch3.efra.update-well-formed).  An earlier version refuted it under the scalar reading phi(k) phi(k)^T =
    ||phi(k)||^2; that reading is now the labelled variant ch3.efra.bounds-scalar-reading.""",
)


def check_bounds_i_corrected(ctx: Any):
    """Fuzz of the recursion (reach: parameters at the edges of (3.5), P_0 anywhere in [sigma, nu] with eigenvalues at both
    ends, n = 1..4, regressors zero, sparse, tiny, huge or along one eigendirection of P_0, horizons up to 6 / 60 / 120
    steps); z3 proofs of the scalar cores: (3.5) gives (1 - alpha) nu >= sigma (lower bound: the concave map
    (1 + gamma - alpha) p + beta - delta p^2 has its minimum on [sigma, nu] at an end) and gamma^2 + 4 beta delta < 1
    (upper bound: (1 + gamma) p + beta - delta p^2 increases up to nu).
    """
    yield fuzz(
        ctx, R_I_C, efra_run(max_K=_horizon(ctx)), statement="i-corrected", max_prec=2048, note="reach: " + REACH
    )
    yield from prove_and_fuzz(ctx, NU_GE, efra_params(), lemma=True)
    yield from prove_and_fuzz(ctx, MONO, efra_params(), lemma=True)


claim(
    "ch3.efra.bounds-i.corrected", **THM, equations=("(3.5)", "(3.6)", "(3.7)", "(3.8)", "(3.10)"), kind="theorem",
    form="inequality",
    statement="Corrected: (i) with (3.10) read as P_{k+1} = (1 + gamma) P_k - alpha/(1 + phi P_k phi^T) P_k phi^T phi P_k + beta I - delta P_k^2.",
    corrects="ch3.efra.bounds-i", hypotheses=[*EFRA_HYPS, p0_band("i-corrected")],
    relations=(R_I_C, NU_GE.relation(), MONO.relation()),
    checks=[Computed(check_bounds_i_corrected, trust="Arb balls; z3 nlsat for the scalar cores (lemmas: they do not make the matrix claim proved).")],
    title="EFRA (i) with the well-formed update.",
    notes="sigma I <= P_k <= nu I for all k, (3.10) with P phi^T phi P.",
)


def check_bounds_scalar_reading(ctx: Any):
    """Fuzz of the scalar-reading recursion, n = 2..4, with the strategies of the corrected claim."""
    yield fuzz(
        ctx,
        R_I_SCALAR,
        efra_run(min_n=2, max_K=_horizon(ctx)),
        statement="i-scalar-reading",
        max_prec=2048,
        examples=ctx.budget.scaled(60, 600, 6000),
    )


claim(
    "ch3.efra.bounds-scalar-reading", **THM, equations=("(3.8)", "(3.10)"), kind="theorem", form="inequality",
    statement="(i) sigma I <= P_k <= nu I for all k, with (3.10) evaluated under the scalar reading "
    "phi(k) phi(k)^T = ||phi(k)||^2 (the term alpha ||phi(k)||^2 P_k^2 / (1 + phi(k) P_k phi(k)^T)).",
    reading="Not the thesis: the only way to give the printed symbols a value for n >= 2, but a reading the author "
    "cannot have meant (the update would ignore the direction of the regressor; Goodwin's EFRA has P phi^T phi P).",
    variant="(3.10) read as ||phi(k)||^2 P_k^2 (a reading the author cannot have meant; the printed formula is "
    "ill-formed, ch3.efra.update-well-formed)",
    about=("ch3.efra.bounds-i", "ch3.efra.update-well-formed"),
    hypotheses=[*EFRA_HYPS, p0_band("i-scalar-reading")], relations=(R_I_SCALAR,),
    checks=[Computed(check_bounds_scalar_reading, trust="Arb balls and eigenvalue enclosures.")],
    title="What the scalar reading of (3.10) does to the bounds (i): a labelled variant.",
    notes="""(i) under the scalar reading of (3.10).

    With P_0 = diag(sigma, nu) and phi along the sigma direction, the nu direction loses alpha ||phi||^2 nu^2 /
    (1 + sigma ||phi||^2), about alpha nu^2 / sigma: P_1 leaves the band (and can lose definiteness).  An implementer
    who reads the print this way loses the theorem's bounds; the failure is never a finding about the thesis.""",
)


def check_bounds_ii(ctx: Any):
    """Fuzz of the printed recursion, n = 1, horizons up to 6 / 60 / 120 steps."""
    yield fuzz(
        ctx, R_II, efra_run(max_n=1, max_K=_horizon(ctx)), statement="ii", max_prec=2048, note="n = 1; reach: " + REACH
    )


claim(
    "ch3.efra.bounds-ii", **THM, equations=("(3.10)",), kind="theorem", form="inequality",
    statement="ii) For all k >= 0, beta I + gamma P_k - delta P_k^2 >= 0.",
    reading="(3.10) as printed, checked where it typechecks (n = 1); for n >= 2 it rests on the ill-formed (3.10) "
    "(ch3.efra.update-well-formed), corrected in ch3.efra.bounds-ii.corrected.",
    uses=("ch3.efra.bounds-i", "ch3.efra.update-well-formed"), hypotheses=[*EFRA_HYPS, p0_band("ii"), n_is_1("ii")],
    relations=(R_II,), checks=[Computed(check_bounds_ii, trust="Arb balls and eigenvalue enclosures.")],
    title="EFRA (ii) with (3.10) as printed, where it typechecks (n = 1).",
    notes="beta I + gamma P_k - delta P_k^2 >= 0 for all k.",
)


def check_bounds_ii_corrected(ctx: Any):
    """Fuzz (the reach of ch3.efra.bounds-i.corrected); z3 proof of the scalar core: sigma <= p <= nu gives
    beta + gamma p - delta p^2 >= 0.
    """
    yield fuzz(
        ctx, R_II_C, efra_run(max_K=_horizon(ctx)), statement="ii-corrected", max_prec=2048, note="reach: " + REACH
    )
    strat = _core_strategy().map(lambda d: {**{k: d[k] for k in NAMES}, "p": _between(d)})
    yield from prove_and_fuzz(ctx, II_CORE, strat, lemma=True)


claim(
    "ch3.efra.bounds-ii.corrected", **THM, equations=("(3.10)",), kind="theorem", form="inequality",
    statement="Corrected: (ii) with (3.10) read with P phi^T phi P.", corrects="ch3.efra.bounds-ii",
    uses=("ch3.efra.bounds-i.corrected",), hypotheses=[*EFRA_HYPS, p0_band("ii-corrected")],
    relations=(R_II_C, II_CORE.relation()),
    checks=[Computed(check_bounds_ii_corrected, trust="Arb balls; z3 nlsat (lemma).")],
    title="EFRA (ii) with the well-formed update.", notes="beta I + gamma P_k - delta P_k^2 >= 0.",
)


def _between(d: dict[str, Fraction]) -> Fraction:
    import flint

    with flint.ctx.workprec(256):
        q = {k: flint.arb(to_fmpq(d[k])) for k in NAMES}
        a, g, be, de = q["alpha"], q["gamma"], q["beta"], q["delta"]
        sg = (((a - g) ** 2 + 4 * be * de).sqrt() - (a - g)) / (2 * de)
        nu = (g + (g * g + 4 * be * de).sqrt()) / (2 * de)
        lo, hi = arb_upper(sg), arb_lower(nu)
    return lo + d["t"] * (hi - lo) if lo < hi else hi


# ---- (iii) -------------------------------------------------------------------------------------
P_MINUS = (
    gamma / (2 * delta) * (1 - sp.sqrt(1 + 4 * beta * delta / gamma**2))
)  # negative root of beta + gamma p - delta p^2


def _iii_rel(b: Any, inp: Any) -> Measure:
    env = _env(b, inp)
    bad = hyp_failure(b, EFRA_H, env)
    if bad:
        return Measure(outside=bad)
    sg, nu, pm = value(b, SIGMA_E, env), value(b, NU, env), value(b, P_MINUS, env)
    Pm = mat(b, inp["P0"])
    if not within(b, sg, nu, Pm):
        return Measure(outside="(3.8) sigma I <= P_0 <= nu I")
    for ph in inp["phis"]:  # k < k0: the regressors; from k0 on phi(k) = 0
        Pm = efra_P(b, Pm, mat(b, ph), env, False)
    lo = lam_min(Pm, exact=False)
    # necessary for P_k -> nu I under P <- (1+gamma)P + beta I - delta P^2: every eigenvalue above the
    # negative fixed point p_- (below it the scalar map decreases for ever: lemma iii-escape)
    m = lo - pm
    return Measure(
        margin=m,
        test=">0",
        quantities={"lambda_min(P_k0)": lo, "p_minus": pm, "nu": nu},
        scale=abs(float(nu.mid())) or 1.0,
    )


R_III = Relation(
    "iii",
    "P_k -> nu I once phi(k) = 0 (necessary condition lambda_min(P_k0) > p_-), (3.10) as printed (n = 1)",
    _iii_rel,
    trust=TRUST_M,
)
ESCAPE = Statement(
    "iii-escape",
    "p <= p_- implies (1+gamma) p + beta - delta p^2 <= p",
    (*EFRA_V, p_),
    (*EFRA_H, ("p <= p_-", p_ <= P_MINUS)),
    rel((1 + gamma) * p_ + beta - delta * p_**2, "<=", p_),
)
r_ = 1 - delta * (SIGMA_E - P_MINUS)
U_ = (1 + gamma) * p_ + beta - delta * p_**2
H_P = (*EFRA_H, ("p >= sigma", p_ >= SIGMA_E), ("p <= nu", p_ <= NU))
CONTRACT = Statement(
    "iii-contraction-identity",
    "nu - u(p) = (nu - p)(1 - delta (p - p_-)), u(p) = (1+gamma)p + beta - delta p^2",
    (*EFRA_V, p_),
    H_P,
    rel(NU - U_, "=", (NU - p_) * (1 - delta * (p_ - P_MINUS))),
)
FACTOR = Statement(
    "iii-contraction-factor",
    "sigma <= p <= nu implies 0 <= 1 - delta (p - p_-) <= r = 1 - delta (sigma - p_-)",
    (*EFRA_V, p_),
    H_P,
    rel(sp.Abs(1 - delta * (p_ - P_MINUS) - r_ / 2) - r_ / 2, "<=", 0),
)
RATE = Statement("iii-rate", "r = 1 - delta (sigma - p_-) < 1", EFRA_V, EFRA_H, rel(r_, "<", 1))


def check_bounds_iii(ctx: Any):
    """Fuzz of the printed recursion (n = 1) up to k_0 <= 6 / 60 / 120; z3 proof of the escape lemma (an eigenvalue at or
    below p_- never rises again, so the limit cannot be nu > 0).
    """
    yield fuzz(
        ctx,
        R_III,
        efra_run(max_n=1, max_K=_horizon(ctx)),
        statement="iii",
        max_prec=2048,
        note="n = 1; reach: " + REACH,
    )
    strat = st.tuples(efra_params(), S.positive(-3, 6)).map(lambda t: {**t[0], "p": -t[1] * 10**6})
    yield from prove_and_fuzz(ctx, ESCAPE, strat, lemma=True)


claim(
    "ch3.efra.bounds-iii", **THM, equations=("(3.7)", "(3.10)"), kind="theorem", form="limit",
    statement="iii) If there exists k_0 >= 0 such that, for all k >= k_0, phi(k) = 0, then lim_{k -> oo} P_k = nu I.",
    reading="(3.10) as printed, checked where it typechecks (n = 1), in finite form: the limit is nu I only if every "
    "eigenvalue of P_{k_0} exceeds the negative fixed point p_- of p -> (1 + gamma) p + beta - delta p^2 (lemma "
    "iii-escape). For n >= 2 it rests on the ill-formed (3.10) (ch3.efra.update-well-formed).",
    uses=("ch3.efra.bounds-i", "ch3.efra.update-well-formed"),
    hypotheses=[*EFRA_HYPS, p0_band("iii"), n_is_1("iii")], relations=(R_III, ESCAPE.relation()),
    checks=[Computed(check_bounds_iii, trust="Arb balls; z3 nlsat (lemma).")],
    title="EFRA (iii) with (3.10) as printed (n = 1), in a finite form.",
    notes="phi(k) = 0 for k >= k_0 implies P_k -> nu I.",
)


def check_bounds_iii_corrected(ctx: Any):
    """z3 proofs of the contraction and of r < 1, each fuzzed (parameters at the edges of (3.5), p at both ends of
    [sigma, nu]).
    """
    strat = _core_strategy().map(lambda d: {**{k: d[k] for k in NAMES}, "p": _between(d)})
    yield from prove_and_fuzz(ctx, CONTRACT, strat)
    yield from prove_and_fuzz(ctx, FACTOR, strat)
    yield from prove_and_fuzz(ctx, RATE, efra_params())


claim(
    "ch3.efra.bounds-iii.corrected", **THM, equations=("(3.7)", "(3.10)"), kind="theorem", form="limit",
    statement="Corrected: (iii) with (3.10) read with P phi^T phi P; finite form: for k >= k_0, "
    "max_i |nu - lambda_i(P_k)| <= r^(k - k_0) max_i |nu - lambda_i(P_k0)| with r = 1 - delta (sigma - p_-) < 1.",
    corrects="ch3.efra.bounds-iii", uses=("ch3.efra.bounds-i.corrected",), hypotheses=list(EFRA_HYPS),
    relations=(CONTRACT.relation(), FACTOR.relation(), RATE.relation()),
    checks=[Computed(check_bounds_iii_corrected, trust="z3 nlsat; the spectral mapping for a polynomial of a symmetric matrix; (i) (corrected) for P_{k_0} in the band: the claim rests on ch3.efra.bounds-i.corrected, which is supported, so it is at most supported.")],
    title="EFRA (iii) with the well-formed update: geometric convergence to nu I.",
    notes="""With phi(k) = 0 the eigenvalues of P_k follow u(p) = (1 + gamma) p + beta - delta p^2 (P_{k+1} is a polynomial in
    P_k); on [sigma, nu], 0 <= nu - u(p) <= r (nu - p), r < 1, so P_k -> nu I geometrically.""",
)


# ---- RLS is not a special or limiting case ---------------------------------------------------------
P1, ph1 = sp.symbols("P phi", real=True)
V_CO = (alpha, gamma, beta, delta, lam, P1, ph1)
H_CO = (("lam > 0", lam > 0), ("lam <= 1", lam <= 1), ("P > 0", P1 > 0))
s1 = ph1 * P1 * ph1


def _efra_scalar(a, g, be, d):
    th = a / (1 + s1) * P1 * ph1  # gain of (3.9)
    Pn = (1 + g) * P1 - a / (1 + s1) * P1 * ph1 * ph1 * P1 + be - d * P1**2
    return th, Pn


def _rls_scalar(L):
    th = P1 * ph1 / (L + s1)
    Pn = P1 / L - P1 * ph1 / (L + s1) * ph1 * P1 / L
    return th, Pn


th_e, P_e = _efra_scalar(1 / lam, 1 / lam - 1, 0, 0)
th_r, P_r = _rls_scalar(lam)
COINC = [
    Statement(
        "coincide-gain",
        "gain of (3.9) = gain of (3.3) with beta = delta = 0, 1/lam = 1 + gamma = alpha",
        V_CO,
        H_CO,
        rel(th_e, "=", th_r),
    ),
    Statement(
        "coincide-P", "(3.10) = (3.4) with beta = delta = 0, 1/lam = 1 + gamma = alpha", V_CO, H_CO, rel(P_e, "=", P_r)
    ),
]


def _co_strategy():
    return st.fixed_dictionaries(
        {
            "alpha": st.just(Fraction(0)),
            "gamma": st.just(Fraction(0)),
            "beta": st.just(Fraction(0)),
            "delta": st.just(Fraction(0)),
            "lam": S.interval(0, 1, hi_closed=True),
            "P": S.positive(-3, 3),
            "phi": S.interval(-10, 10),
        }
    )


claim(
    "ch3.efra.rls-coincidence", **THM, equations=("(3.3)", "(3.4)", "(3.9)", "(3.10)"), kind="remark",
    form="identity",
    statement="Comparing (3.9), (3.10) with (3.3), (3.4), these coincide in the case where beta = delta = 0 and "
    "1/lambda = 1 + gamma = alpha.",
    reading="n = p = 1 (a coincidence for all n includes n = 1, where (3.10) typechecks); lambda in (0, 1] and P > 0 "
    "as Theorem 3.1 (RLS) requires.",
    hypotheses=list(declared(H_CO)), checks=[Proved(s, _co_strategy()) for s in COINC],
    title="When (3.9)-(3.10) coincide with (3.3)-(3.4).",
    notes="With alpha = 1/lambda the gains are P phi/(lambda(1 + phi^2 P)) and P phi/(lambda + phi^2 P): equal only at lambda = 1.  The updates coincide exactly when alpha = lambda = 1, gamma = beta = delta = 0.",
)


SOLVE_VARS = sp.symbols("a g be d L", real=True)


def check_coincidence_corrected(ctx: Any):
    """sympy: the numerators of the differences of gains and of covariance updates, as polynomials in P and phi, have
    coefficients whose common zeros with lambda > 0 are exactly that point; plus the identity at that point, fuzzed.
    """
    import time

    from theorems.engine.evidence import Evidence

    t0 = time.perf_counter()
    a, g, be, d, L = SOLVE_VARS
    th1, Pe = _efra_scalar(a, g, be, d)
    th2, Pr = _rls_scalar(L)
    eqs = []
    for u, v in ((th1, th2), (Pe, Pr)):
        num = sp.fraction(sp.together(u - v))[0]
        eqs.extend(sp.Poly(sp.expand(num), P1, ph1).coeffs())
    sols = sp.solve(eqs, [a, g, be, d, L], dict=True)
    good = [s for s in sols if s.get(L, L) != 0]
    ok = good == [{a: 1, g: 0, be: 0, d: 0, L: 1}]
    yield Evidence(
        "symbolic",
        "holds" if ok else "inconclusive",
        f"sympy solve of the coefficient equations: {good}",
        scope="universal",
        trusts=(f"sympy {sp.__version__} Poly coefficients and solve",),
        statement="coincide-at-1",
        elapsed=time.perf_counter() - t0,
    )
    strat = _co_strategy()
    yield fuzz(
        ctx,
        Statement("coincide-at-1", "", V_CO, H_CO, rel(_efra_scalar(1, 0, 0, 0)[1], "=", _rls_scalar(1)[1])).relation(),
        strat.map(lambda dd: dd),
        statement="coincide-at-1",
        try_exact=True,
    )


claim(
    "ch3.efra.rls-coincidence.corrected", **THM, equations=("(3.3)", "(3.4)", "(3.9)", "(3.10)"), kind="remark",
    form="identity",
    statement="Corrected: (3.9)-(3.10) coincide with (3.3)-(3.4) for all P > 0 and phi if and only if alpha = 1, lambda = 1, "
    "gamma = 0 and beta = delta = 0.",
    corrects="ch3.efra.rls-coincidence", hypotheses=list(declared(H_CO)),
    relations=(
        Statement(
            "coincide-at-1",
            "(3.10) = (3.4) at alpha = lambda = 1, gamma = beta = delta = 0",
            V_CO,
            H_CO,
            rel(_efra_scalar(1, 0, 0, 0)[1], "=", _rls_scalar(1)[1]),
        ).relation(),
    ),
    checks=[Computed(check_coincidence_corrected, trust="sympy polynomial coefficients and solve.")],
    title="The parameters at which EFRA's update equals RLS's, solved symbolically.",
    notes="Coincidence for all P, phi iff alpha = lambda = 1, gamma = beta = delta = 0.",
)


CLOSURE_H = (
    ("0 <= alpha", alpha >= 0),
    ("alpha <= 1", alpha <= 1),
    ("0 <= gamma", gamma >= 0),
    ("gamma <= alpha", gamma <= alpha),
    ("beta >= 0", beta >= 0),
    ("delta >= 0", delta >= 0),
    ("closure of (3.5)", (alpha - gamma) ** 2 + 4 * beta * delta <= (1 - alpha) ** 2),
)
NOT_RLS = Statement(
    "not-rls-point",
    "(alpha - 1)^2 + gamma^2 + beta^2 + delta^2 > 0 on the closure of the feasible set",
    EFRA_V,
    CLOSURE_H,
    rel((alpha - 1) ** 2 + gamma**2 + beta**2 + delta**2, ">", 0),
)


claim(
    "ch3.efra.no-rls-limit", **THM, equations=("(3.5)",), kind="remark", form="statement",
    statement="Therefore, there is no choice of parameters alpha, gamma, beta, and delta for which RLS is a special or limiting "
    "case of EFRA (EFRA does not match the RLS update anywhere in the closure of the feasible set of its parameters).",
    reading="The printed argument needs only that a coincidence forces 1/lambda = 1 + gamma = alpha (true: the only "
    "coinciding point, alpha = lambda = 1, gamma = beta = delta = 0, satisfies it, ch3.efra.rls-coincidence.corrected), "
    "not the sufficiency that ch3.efra.rls-coincidence refutes; 'limiting case' is the closure of the feasible set.",
    uses=("ch3.efra.rls-coincidence.corrected", "ch3.efra.gamma-contradiction"),
    hypotheses=list(declared(CLOSURE_H)),
    checks=[
        Proved(
            NOT_RLS,
            st.fixed_dictionaries(
                {
                    "alpha": S.unit(closed=True),
                    "gamma": S.unit(closed=True),
                    "beta": S.unit(closed=True),
                    "delta": S.unit(closed=True),
                }
            ),
        )
    ],
    title="RLS is not in the closure of EFRA's parameter set.",
    notes="""As printed (section 3.1 and after (3.10)).

    z3: the only coinciding point alpha = 1, gamma = beta = delta = 0 (ch3.efra.rls-coincidence.corrected) violates the closure of (3.5) ((1 - 0)^2 > 0).

    The claim rests on the corrected coincidence (which point coincides), not on the printed sufficiency "these
    coincide in the case ..." (refuted in ch3.efra.rls-coincidence): the argument uses only the necessary condition
    alpha = 1 + gamma, which holds at the one coinciding point.""",
)


GC = Statement(
    "gamma-contradiction",
    "alpha = 1 + gamma and 0 < alpha < 1 imply -1 < gamma < 0",
    (alpha, gamma),
    (
        ("alpha = 1 + gamma", sp.Eq(alpha, 1 + gamma, evaluate=False)),
        ("alpha > 0", alpha > 0),
        ("alpha < 1", alpha < 1),
    ),
    rel(sp.Max(gamma + 1, -gamma) - 1, "<", 0),
)


claim(
    "ch3.efra.gamma-contradiction", **THM, equations=("(3.9)", "(3.10)"), kind="proof step", form="inequality",
    statement="Since 0 < alpha < 1, it follows that -1 < gamma < 0, which contradicts the assumption that 0 < gamma < alpha.",
    hypotheses=list(declared(GC.hypotheses)),
    checks=[Proved(GC, S.interval(0, 1).map(lambda a_: {"alpha": a_, "gamma": a_ - 1}), try_exact=True)],
    title="-1 < gamma < 0 from alpha = 1 + gamma.",
)


# ---- example (3.11) ------------------------------------------------------------------------------
EX = {alpha: R(1, 2), gamma: R(1, 4)}
bd_ = sp.Symbol("bd", positive=True)
H_EX = (("beta > 0", beta > 0), ("delta > 0", delta > 0))
E311 = [
    Statement(
        "3.5-at-example",
        "(3.5) at alpha = 1/2, gamma = 1/4 implies beta delta < 0.046875",
        (beta, delta),
        (*H_EX, ("(3.5)", (R(1, 2) - R(1, 4)) ** 2 + 4 * beta * delta < (1 - R(1, 2)) ** 2)),
        rel(beta * delta, "<", R(46875, 10**6)),
    ),
    Statement(
        "3.5-at-example-converse",
        "beta delta < 0.046875 implies (3.5) at alpha = 1/2, gamma = 1/4",
        (beta, delta),
        (*H_EX, ("beta delta < 0.046875", beta * delta < R(46875, 10**6))),
        rel((R(1, 4)) ** 2 + 4 * beta * delta, "<", R(1, 4)),
    ),
    Statement(
        "3.11",
        "nu/sigma = (1/4 + sqrt(1/16 + 4 beta delta)) / (sqrt(1/16 + 4 beta delta) - 1/4)  (3.11)",
        (beta, delta),
        (*H_EX, ("beta delta < 0.046875", beta * delta < R(46875, 10**6))),
        rel(
            NU.subs(EX) / SIGMA_E.subs(EX),
            "=",
            (R(1, 4) + sp.sqrt(R(1, 16) + 4 * beta * delta)) / (sp.sqrt(R(1, 16) + 4 * beta * delta) - R(1, 4)),
        ),
    ),
    Statement(
        "ratio>3",
        "nu/sigma > 3 for beta > 0, delta < 0.046875/beta",
        (beta, delta),
        (*H_EX, ("delta < 0.046875/beta", delta < R(46875, 10**6) / beta)),
        rel(NU.subs(EX) / SIGMA_E.subs(EX), ">", 3),
    ),
]


claim(
    "ch3.efra.example-3-11", **THM, equations=("(3.5)", "(3.6)", "(3.7)", "(3.11)"), kind="example",
    form="inequality",
    statement="Let alpha = 1/2 and gamma = 1/4. From (3.5), beta delta < 0.046875. Furthermore, (3.6) and (3.7) imply (3.11). "
    "Thus, for all beta > 0 and delta < 0.046875/beta, nu/sigma > 3; for each alpha and gamma the ratio nu/sigma cannot be "
    "set arbitrarily.",
    hypotheses=list(declared(H_EX)),
    checks=[
        Proved(
            s,
            st.tuples(S.positive(-6, 6), S.unit()).map(
                lambda t: {"beta": t[0], "delta": t[1] * Fraction(46875, 10**6) / t[0]}
            ),
        )
        for s in E311
    ],
    title="The example (3.11) of the EFRA ratio nu/sigma.",
    notes="z3 for the inequalities, sympy for (3.11), fuzz near beta delta = 0.046875.",
)

"""``ch4.rate``, section 4.5.2: Definition 4, Corollary 4.1 (4.20) for gamma = 1 and gamma > 1 with its
proof, and the remarks on faster rates that follow (Lemma 2 in :mod:`.lemma2`, Theorem 5 in :mod:`.thm5`).

``O(.)`` statements are decided in the finite-k form with the explicit constants the proofs give
(M = ||P_0^{-1} theta~_0|| / alpha, K = N + 1), in exact rational arithmetic; the rates of
Corollary 4.1 are also fitted over a long run with a confidence interval; the sums and products
the proofs evaluate are proved with sympy and z3.
"""

from __future__ import annotations

from collections.abc import Mapping
from fractions import Fraction
from typing import Any

import flint
import numpy as np
import sympy as sp
from hypothesis import strategies as st

from oracles import exact_strategies as S
from oracles.numerics.exact import lam_max
from theorems.engine.claims import Measure, Relation, claim, hypothesis
from theorems.engine.sources import Computed, Fuzzed, prove_and_fuzz, reduction, rel
from theorems.engine.symbolic import Statement
from theorems.maths.limits import limit_relation
from theorems.maths.rates import fit_geometric, fit_power, rate_evidence
from theorems.thesis.common.problems import (
    Q,
    fq,
    guarded,
    outer,
    problem,
    problems,
    rho_seq,
    s_l,
    scaled_problems,
    sqn,
    vrf_errors,
    worst,
    xi,
)
from theorems.thesis.common.rls_hypotheses import (
    BETA_GE_1,
    PERSISTENT_DEF3,
    SQUARE_REGRESSOR,
    THEOREM4,
    WINDOW_DEF3,
    on,
)

SEC = {"chapter": 4, "section": "4.5.2"}


# ---- Corollary 4.1 (rates) --------------------------------------------------------------------------------------------------
def _cor41(case: str):
    @guarded
    def fn(b: Any, inputs: Mapping[str, Any]) -> Measure:
        pr = problem(inputs, noise_free=True, persistent=True, beta_ge_1=True)
        g = pr.betas[0] if pr.betas else Q(1)
        if any(x != g for x in pr.betas):
            return Measure(outside="beta_k = gamma constant")
        if case == "gamma=1" and g != 1:
            return Measure(outside="gamma = 1")
        if case == "gamma>1" and not g > 1:
            return Measure(outside="gamma > 1")
        errs, _ = vrf_errors(pr)
        M2 = sqn(pr.P0inv * errs[0]) / (pr.alpha * pr.alpha)  # M_0 of Theorem 5, squared
        N = pr.N
        items = []
        for k, e in enumerate(errs):
            x = xi(k, N)
            if k < N + 1:
                continue
            if case == "gamma=1":
                rhs = M2 / (x * x)
            else:
                rhs = M2 * g ** (2 * N) / g ** (2 * (N + 1) * x)  # (M_0 gamma^N / gamma^{(N+1) xi})^2
            lhs = sqn(e)
            items.append((rhs - lhs, lhs, rhs, {"k": k}))
        return worst(items)

    return fn


R_C1 = Relation(
    "4.20-gamma=1", "gamma = 1: ||theta~_k|| <= M / xi(k, N) for k >= N + 1", _cor41("gamma=1"), trust="exact"
)

R_C2 = Relation(
    "4.20-gamma>1",
    "gamma > 1: ||theta~_k|| <= M_0 gamma^N / gamma^{(N+1) xi(k,N)} for k >= K = N + 1 (M_0 = M of Theorem 5)",
    _cor41("gamma>1"),
    trust="exact",
)

#: Theorem 4's data with beta_k = gamma constant: gamma = 1, gamma in [1, 10] (1 + 2^-60 included), 100 and 1000
PE1 = scaled_problems(n=(1, 3), p=(1, 2), ys=False, theta=True, betas="one")
PEG = scaled_problems(n=(1, 3), p=(1, 2), ys=False, theta=True, betas="constant")
PEG2 = scaled_problems(n=(1, 2), p=(1, 2), ys=False, theta=True, betas="huge")
PEG_NEAR = scaled_problems(n=(1, 2), p=(1, 2), ys=False, theta=True, betas="near-one")
PE1_SQ = scaled_problems(n=(1, 2), ys=False, theta=True, betas="one", square=True)
PEG_SQ = scaled_problems(n=(1, 2), ys=False, theta=True, betas="constant", square=True)
REACH = (
    "reach: persistent sequences (Definition 3) with windows N = 1 up to 3/12/24 and horizons up to 8/50/100 steps "
    "(quick/standard/deep), rank-one regressors (p < n), gamma = 1, 1 + 2^-60, in (1, 10], 100, 1000"
)


def _float_run(gamma: float, K: int) -> tuple[np.ndarray, np.ndarray]:
    """||theta~_k|| of (4.11)-(4.13) in float64 on the given cyclic sequence, beta_k = gamma."""
    cyc = np.array([[1.0, 0.0], [0.0, 1.0], [1.0, 1.0]])
    th, P = np.zeros(2), np.eye(2)
    theta = np.array([1.0, -1.0])
    out = []
    for k in range(K):
        ph = cyc[k % 3][None, :]
        L = gamma * P
        LpT = L @ ph.T
        P = L - LpT @ LpT.T / (1.0 + (ph @ LpT).item())
        th = th + (P @ ph.T)[:, 0] * (ph @ theta - ph @ th).item()
        out.append(np.linalg.norm(th - theta))
    return np.arange(1, K + 1), np.array(out)


COR41 = {**SEC, "label": "Corollary 4.1 (rate)", "equations": ("(4.20)",), "kind": "corollary", "form": "asymptotic"}


claim(
    "ch4.rate.cor41", **COR41,
    statement="Under the assumptions and notation of Theorem 4, assume that there exists gamma in [1, oo) such that "
    "beta_k = gamma for all k. Then ||theta~_k|| ~ O(1/xi(k, N)) for gamma = 1 and O(gamma^{-(N+1) xi(k,N)}) for "
    "gamma > 1 (4.20).",
    reading="O(.) with the constants of the proof: M for gamma = 1, M_0 gamma^N with K = N + 1 for gamma > 1.  It "
    "rests on Theorem 5 (its proof starts from it) and so on Theorem 4's printed assumptions (square regressors only, "
    "ch4.convergence.regressor-shape); its own evidence is on p = n, the meaningful reading is ch4.rate.cor41.corrected.",
    uses=("ch4.rate.thm5", "ch4.rate.cor41.proof"), hypotheses=[*THEOREM4, SQUARE_REGRESSOR],
    checks=[Fuzzed(R_C1, PE1_SQ), Fuzzed(R_C2, PEG_SQ)],
    title="Corollary 4.1 (4.20) as printed: the rates of RLS and CRF.",
    notes="""The finite-k bounds with the proof's constants, exactly, on persistent square regressors (p = n = 1, 2), gamma = 1 and gamma rational up to 10; horizons up to 8/50/100 steps, windows N = 1 up to 3/12/24.

    The chapter prints two results labelled 'Corollary 4.1'; this one is the rate corollary of section 4.5.2.  The proof writes 'for all k >= K' before K is defined (K_0 is meant).  Headline ill-formed: it rests on Theorem 5 and so on ch4.convergence.regressor-shape.""",
)


def check_cor41_corrected(ctx: Any) -> Any:
    """(a) the finite-k bounds with the proof's constants, exactly (gamma = 1, 1 + 2^-60, rational up to 10, 100, 1000); reach: windows N = 1 up to 3/12/24, horizons up to 8/50/100 steps, rank-one regressors; (b) the rates fitted over long float64 runs on the given cyclic sequence with 95% t intervals: slope -1 in log xi (gamma = 1) and -(N+1) log gamma per unit xi (gamma = 1.05)."""
    K = ctx.budget.scaled(3000, 10000, 100000)
    ks, e = _float_run(1.0, K)
    tail = ks >= K // 10
    xis = ks[tail] // 3
    f = fit_power(xis, e[tail])
    yield rate_evidence(
        f,
        claimed=-1.0,
        tolerance=0.02,
        summary=f"gamma = 1 (RLS) on the given cyclic sequence, ||theta~_k|| against xi(k, 2) over k = {K // 10}..{K}",
        statement="4.20-gamma=1-rate",
        horizon=f"tolerance 0.02 = the O(1/xi) correction to the log-slope over xi >= {K // 30}",
        trusts=("float64 run of the printed recursion (4.11)-(4.13)",),
    )
    g = 1.05
    Kg = int(10 * np.log(10) / np.log(g))  # gamma^{-K} ~ 1e-10: above the float64 roundoff floor of ||theta~_k||
    ks, e = _float_run(g, Kg)
    tail = ks >= Kg // 2
    f = fit_geometric(ks[tail] // 3, e[tail])
    claimed = -3 * np.log(g)  # log of gamma^{-(N+1)} per unit of xi, N = 2
    yield rate_evidence(
        f,
        claimed=float(claimed),
        tolerance=0.02 * abs(float(claimed)),
        summary=f"gamma = {g}: log ||theta~_k|| against xi(k, 2) over k = {Kg // 2}..{Kg}",
        statement="4.20-gamma>1-rate",
        horizon="tolerance 2% of the claimed rate",
        trusts=("float64 run of the printed recursion (4.11)-(4.13)",),
    )


claim(
    "ch4.rate.cor41.corrected", **COR41,
    statement="Corrected: with (phi_k) in R^{p x n} (ch4.rate.thm5.corrected), beta_k = gamma in [1, oo): "
    "||theta~_k|| ~ O(1/xi(k, N)) for gamma = 1 and O(gamma^{-(N+1) xi(k,N)}) for gamma > 1 (4.20).",
    reading="O(.) with the constants of the proof: M for gamma = 1, M_0 gamma^N with K = N + 1 for gamma > 1.",
    corrects="ch4.rate.cor41", uses=("ch4.rate.thm5.corrected", "ch4.rate.cor41.proof"),
    hypotheses=on(THEOREM4, R_C1, R_C2),
    checks=[
        Fuzzed(R_C1, PE1, note=REACH),
        Fuzzed(R_C2, PEG, note=REACH, examples=lambda ctx: ctx.budget.scaled(40, 150, 1500)),
        Fuzzed(R_C2, PEG2, note=REACH),
        Fuzzed(R_C2, PEG_NEAR, note=REACH), Computed(check_cor41_corrected, trust="hypothesis cases, each decided in exact rational arithmetic (flint fmpq_mat); least-squares rate fits")],
    title="Corollary 4.1 (4.20) with p x n regressors: the rates of RLS and CRF.",
)


def _rho_const(b: Any, inputs: Mapping[str, Any]) -> Measure:
    g = fq(inputs["gamma"])
    N = int(Fraction(inputs["N"]))
    kk = int(Fraction(inputs["k"]))
    rho = rho_seq([g] * (kk * (N + 1) + 1))
    return Measure(margin=rho[kk * (N + 1)] - g ** (kk * (N + 1) + 1), test="==0")


def _geo_sum(b: Any, inputs: Mapping[str, Any]) -> Measure:
    g = fq(inputs["gamma"])
    N = int(Fraction(inputs["N"]))
    x = int(Fraction(inputs["xi"]))
    lhs = sum((g ** (i * (N + 1) + 1) for i in range(x)), Q(0))
    rhs = g * (g ** ((N + 1) * x) - 1) / (g ** (N + 1) - 1)
    return Measure(margin=lhs - rhs, test="==0", quantities={"sum": lhs, "closed form": rhs})


def _last_step(b: Any, inputs: Mapping[str, Any]) -> Measure:
    g = fq(inputs["gamma"])
    N = int(Fraction(inputs["N"]))
    x = int(Fraction(inputs["xi"]))
    if x < 1:
        return Measure(outside="k >= K = N + 1 (xi >= 1)")
    Y = g ** ((N + 1) * x)
    lhs = (g ** (N + 1) - 1) / g / (Y - 1)  # (M_0/gamma)(gamma^{N+1} - 1)/(gamma^{(N+1) xi} - 1), M_0 = 1
    rhs = g**N / Y  # M / gamma^{(N+1) xi}, M = M_0 gamma^N
    return Measure(margin=rhs - lhs, test=">=0", quantities={"lhs": lhs, "rhs": rhs})


G_IN = st.fixed_dictionaries(
    {
        "gamma": st.one_of(
            S.interval(1, 10), st.sampled_from([Fraction(2), Fraction(1000)]), st.just(1 + Fraction(1, 2**40))
        ),
        "N": st.integers(1, 6),
        "k": st.integers(0, 8),
        "xi": st.integers(0, 8),
    }
)

R_RHO = Relation(
    "rho_{k(N+1)}=gamma^{k(N+1)+1}", "rho_{k(N+1)} = gamma^{k(N+1)+1} for beta_k = gamma", _rho_const, trust="exact"
)

R_GEO = Relation(
    "geometric-sum",
    "sum_{i=0}^{xi-1} gamma^{i(N+1)+1} = gamma (gamma^{(N+1) xi} - 1)/(gamma^{N+1} - 1)",
    _geo_sum,
    trust="exact",
)

R_LAST = Relation(
    "last-step",
    "(M_0/gamma)(gamma^{N+1} - 1)/(gamma^{(N+1) xi} - 1) <= M_0 gamma^N / gamma^{(N+1) xi} for xi >= 1",
    _last_step,
    trust="exact",
)


@hypothesis("gamma > 1", "the case gamma > 1 of the proof of Corollary 4.1 (beta_k = gamma)")
def _GAMMA_GT_1(b: Any, inputs: Mapping[str, Any]) -> bool:
    return Fraction(inputs["gamma"]) > 1


# z3: with X = gamma^{N+1} = gamma G (G = gamma^N >= 1) and Y = gamma^{(N+1) xi} >= X (xi >= 1)
g_, G_, Y_ = sp.symbols("g G Y", real=True)

LAST_CORE = Statement(
    "last-step-core",
    "g > 1, G >= 1, Y >= g G: (g G - 1)/(g (Y - 1)) <= G / Y",
    (g_, G_, Y_),
    (
        ("gamma > 1", g_ > 1),
        ("G = gamma^N >= 1", G_ >= 1),
        ("Y = gamma^{(N+1) xi} >= gamma^{N+1} (xi >= 1)", Y_ >= g_ * G_),
    ),
    rel((g_ * G_ - 1) / (g_ * (Y_ - 1)), "<=", G_ / Y_),
)

CORE_IN = st.tuples(S.interval(1, 10), S.interval(1, 100, lo_closed=True), S.interval(1, 50, lo_closed=True)).map(
    lambda t: {"g": t[0], "G": t[1], "Y": t[0] * t[1] * t[2]}
)


def check_cor41_proof(ctx: Any) -> Any:
    """Exact on fuzzed gamma (1 + 2^-40 to 1000), N, xi; sympy for the product and the geometric sum; z3 for the last inequality with gamma^N and gamma^{(N+1) xi} as variables (the step needs xi >= 1, i.e. k >= N + 1)."""
    from theorems.engine.evidence import Evidence

    m = sp.Symbol("m", integer=True, nonnegative=True)
    i = sp.Symbol("i", integer=True, nonnegative=True)
    g = sp.Symbol("gamma", positive=True)
    N = sp.Symbol("N", integer=True, nonnegative=True)
    x = sp.Symbol("xi", integer=True, positive=True)
    prod = sp.simplify(sp.product(g, (i, 0, m)) - g ** (m + 1))
    yield reduction(
        Evidence(
            "symbolic",
            "holds" if prod == 0 else "inconclusive",
            f"sympy: prod_{{i=0}}^m gamma - gamma^(m+1) = {prod}",
            scope="universal",
            trusts=(f"sympy {sp.__version__} product",),
            statement=R_RHO.name,
        ),
        "rho_m for constant beta_k",
    )
    X = sp.Symbol("X", positive=True)
    ssum = sp.summation((X**i) * g, (i, 0, x - 1))
    diff = sp.simplify(ssum - g * (X**x - 1) / (X - 1))
    if isinstance(diff, sp.Piecewise):  # the X != 1 branch (X = gamma^{N+1} > 1)
        diff = diff.args[-1][0]
    yield reduction(
        Evidence(
            "symbolic",
            "holds" if diff == 0 else "inconclusive",
            f"sympy: sum_{{i<xi}} gamma X^i - gamma (X^xi - 1)/(X - 1) = {diff} (X = gamma^(N+1) != 1)",
            scope="universal",
            trusts=(f"sympy {sp.__version__} summation",),
            statement=R_GEO.name,
        ),
        "the geometric sum",
    )
    _ = N
    yield from (
        reduction(e, "the last inequality with gamma^N, gamma^{(N+1) xi} as variables") if e.method == "decision" else e
        for e in prove_and_fuzz(ctx, LAST_CORE, CORE_IN)
    )


claim(
    "ch4.rate.cor41.proof", **SEC, label="Corollary 4.1 (rate, proof)", equations=("(4.20)",), kind="proof step",
    form="inequality",
    statement="Since rho_{k(N+1)} = gamma^{k(N+1)+1}, for all k >= K: ||theta~_k|| <= M_0 / sum_{i=0}^{xi-1} "
    "gamma^{i(N+1)+1} = (M_0/gamma)(gamma^{N+1} - 1)/(gamma^{(N+1) xi} - 1) = ... <= M / gamma^{(N+1) xi}, with "
    "M = M_0 gamma^N and K = max(K_0, N + 1).",
    hypotheses=on([_GAMMA_GT_1, WINDOW_DEF3], R_RHO, R_GEO, R_LAST),
    checks=[Fuzzed(R_RHO, G_IN), Fuzzed(R_GEO, G_IN), Fuzzed(R_LAST, G_IN), Computed(check_cor41_proof, trust="exact rationals; sympy; z3")],
    title="The proof of Corollary 4.1 for gamma > 1.",
)


# ---- the remarks after Corollary 4.1 ---------------------------------------------------------------------------------------
@guarded
def _inv_le_xi(b: Any, inputs: Mapping[str, Any]) -> Measure:
    pr = problem(inputs, need_pd=False, beta_ge_1=True)
    rho = rho_seq(pr.betas)
    items = []
    for k in range(pr.K):
        x = xi(k, pr.N)
        if x < 1 or (x - 1) * (pr.N + 1) >= len(rho):
            continue
        sl = s_l(x, rho, pr.N)
        items.append((1 / Q(x) - 1 / sl, 1 / sl, 1 / Q(x), {"k": k}))
    return worst(items)


R_XI = Relation(
    "1/sum<=1/xi",
    "beta_k >= 1: 1 / sum_{i=0}^{xi(k,N)-1} rho_{i(N+1)} <= 1 / xi(k, N)",
    _inv_le_xi,
    trust="exact",
)


claim(
    "ch4.rate.remark-faster", **SEC, label="remark after Corollary 4.1", equations=("(4.19)",), kind="remark",
    form="inequality",
    statement="Since generally, for all k >= 0, beta_k >= 1, it follows that 1/sum_{i=0}^{xi(k,N)-1} rho_{i(N+1)} <= "
    "1/xi(k, N).",
    hypotheses=[BETA_GE_1, WINDOW_DEF3],
    checks=[Fuzzed(R_XI, problems(n=(1, 1), p=(1, 1), length=(2, 16), window=(1, 4), betas="any"))],
    title="The bound of (4.19) is below RLS's.", notes="As printed (xi >= 1).",
)


# "in the case beta_k > 1 for an infinite set of indices, the asymptotic rate of VRF is faster than RLS's"
R_, Nk, jv = (
    sp.Symbol("R", positive=True),
    sp.Symbol("N", integer=True, nonnegative=True),
    sp.Symbol("j", positive=True),
)


def _ratio_expr(q: Mapping[str, sp.Expr], family: str) -> tuple[sp.Expr, sp.Symbol, sp.Expr]:
    N = int(q["N"])
    i = sp.Symbol("i", integer=True, nonnegative=True)
    if family == "convergent":  # rho_k = R - (R - 1) 2^{-(k+1)}: beta_k = rho_k / rho_{k-1} > 1 for every k
        R = q["R"]
        s = sp.summation(R - (R - 1) * sp.Rational(1, 2) ** (i * (N + 1) + 1), (i, 0, jv - 1))
    elif family == "harmonic":  # rho_k = k + 1 (beta_k = 1 + 1/k)
        s = sp.summation(i * (N + 1) + 1, (i, 0, jv - 1))
    else:  # constant gamma > 1: rho_k = gamma^{k+1}
        g = q["gamma"]
        s = sp.summation(g ** (i * (N + 1) + 1), (i, 0, jv - 1))
    return jv / s, jv, sp.Integer(0)


R_FAST = limit_relation(
    "faster-than-1/xi(convergent-product)",
    "beta_k > 1 for every k with convergent product (rho_k = R - (R-1) 2^{-(k+1)}): xi / sum_{i<xi} rho_{i(N+1)} -> 0, "
    "i.e. the bound of (4.19) is o(1/xi)",
    lambda q: _ratio_expr(q, "convergent"),
    outside=lambda q: "R > 1" if not q.get("R", 2) > 1 else None,
)

R_FAST_C = {
    fam: limit_relation(
        f"faster-than-1/xi({fam})",
        f"divergent product ({fam}): xi / sum_{{i<xi}} rho_{{i(N+1)}} -> 0",
        (lambda f: lambda q: _ratio_expr(q, f))(fam),
        outside=(lambda q: "gamma > 1" if not q.get("gamma", 2) > 1 else None) if fam == "constant" else None,
    )
    for fam in ("harmonic", "constant")
}

FAM_IN = st.fixed_dictionaries(
    {"R": st.one_of(st.just(Fraction(2)), S.interval(1, 20)), "N": st.integers(1, 3), "gamma": S.interval(1, 5)}
)


claim(
    "ch4.rate.remark-faster-rate", **SEC, label="remark after Corollary 4.1", equations=("(4.19)", "(4.20)"),
    kind="remark", form="asymptotic",
    statement="Thus, this analysis suggests that, in the case where beta_k > 1 for an infinite set of indices, the "
    "asymptotic convergence rate of VRF is faster than the asymptotic convergence rate of RLS without forgetting.",
    reading="'Faster asymptotic rate' read as: the bound of (4.19) is o(1/xi(k, N)), i.e. xi / sum_{i<xi} "
    "rho_{i(N+1)} -> 0 (a constant factor is not a faster rate).",
    hypotheses=[WINDOW_DEF3], checks=[Fuzzed(R_FAST, FAM_IN, examples=6)],
    title="Does beta_k > 1 infinitely often give a faster rate?",
    notes="""As read above.

    The exact limit of xi / sum rho (sympy summation and limit) on a family with beta_k > 1 for every k and a convergent product.

    With a convergent product (rho_k -> R) the ratio tends to 1/R > 0: the bound is R times smaller than RLS's but decays at the same rate 1/xi.  A faster rate needs rho_k -> oo (divergent product).""",
)


claim(
    "ch4.rate.remark-faster-rate.corrected", **SEC, label="remark after Corollary 4.1",
    equations=("(4.19)", "(4.20)"), kind="remark", form="asymptotic",
    statement="Corrected: if prod beta_k = oo (rho_k -> oo), the bound of (4.19) is o(1/xi(k, N)); with a convergent "
    "product it is only smaller by the factor 1/prod beta_k.",
    corrects="ch4.rate.remark-faster-rate", hypotheses=[WINDOW_DEF3],
    checks=[Fuzzed(R_FAST_C[f], FAM_IN, examples=4) for f in ("harmonic", "constant")],
    title="The rate gain needs a divergent product.",
    notes="Exact limits for beta_k = 1 + 1/k and constant gamma > 1.",
)


# ---- Definition 4 ---------------------------------------------------------------------------------------------------------
@guarded
def _def4(b: Any, inputs: Mapping[str, Any]) -> Measure:
    pr = problem(inputs, need_pd=False, persistent=True)
    items = []
    for j in range(pr.K - pr.N):
        W = flint.fmpq_mat(pr.n, pr.n)
        for i in range(pr.N + 1):
            W = W + outer(pr.phis[i + j])
        lm = lam_max(W)
        items.append((lm - pr.alpha, pr.alpha, lm, {"j": j}))
    return worst(items)


R_D4 = Relation(
    "4.17-beta>=alpha>0",
    "for a persistent sequence, every window has lambda_max(sum_{i=0}^N S_{i+j}) >= alpha > 0, so the upper bound "
    "(4.17) lies in (0, oo) or is oo",
    _def4,
)


claim(
    "ch4.rate.definition4", **SEC, label="Definition 4", equations=("(4.16)", "(4.17)"), kind="definition",
    form="well-formed",
    statement="Let (S_i) in N^n be persistent with lower bound alpha and window N. Then the upper bound beta in "
    "(0, oo) or beta = oo of (S_i) is beta = sup_j lambda_max(sum_{i=0}^N S_{i+j}) (4.17).",
    hypotheses=[WINDOW_DEF3, PERSISTENT_DEF3],
    checks=[Fuzzed(R_D4, problems(n=(1, 3), p=(1, 2), length=(2, 12), window=(1, 4), ys=False))],
    title="Definition 4: the upper bound is positive.",
    notes="On fuzzed persistent data, every window's lambda_max is at least alpha (Arb eigenvalues of exact matrices).",
)

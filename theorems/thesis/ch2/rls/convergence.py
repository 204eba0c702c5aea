"""Chapter 2, section 2.2.1: Theorem 1 (convergence under persistency, no noise) with the steps of
its proof, Theorem 2 (consistency) and the remark that Gaussian estimates are consistent iff
``P_k -> 0``.

The limit statements are checked in forms a machine decides: the finite-k inequality the proof
establishes (fuzzed in exact/Arb arithmetic, and decided on a given persistent sequence over a long
horizon), the exact limit of its bound (sympy), and, for consistency, exact covariance propagation
and a seeded Monte Carlo with Wilson intervals.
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
from theorems.engine.claims import Measure, Relation, claim
from theorems.engine.fuzz import fuzz
from theorems.maths.limits import limit_relation, prove_limit
from theorems.maths.spectra import is_psd, lam_max, lam_min, qmat
from theorems.engine.sources import Fuzzed, Given, reduction
from theorems.thesis.common.consistency import error_moments, float_problem, mc_errors, tail_evidence
from theorems.thesis.common.gaussian import lemma4_evidence
from theorems.thesis.common.rls_hypotheses import NOISE_V, P0_PD, THEOREM1, noise_variances, on
from theorems.thesis.common.problems import (
    FuzzedScaled,
    Q,
    eye,
    guarded,
    outer,
    problem,
    problems,
    rls_step,
    scaled_problems,
    sqn,
    worst,
    xi,
)

SEC = {"chapter": 2, "section": "2.2.1"}
#: persistent data as (1.3) allows: windows N >= 1 up to the longest the horizon allows, horizons up to 10 (quick),
#: 60 (standard), 100 (deep) steps; rank-deficient single regressors (p < n), spread and tiny window eigenvalues
PE = scaled_problems(n=(1, 3), p=(1, 2), ys=False, theta=True)
REACH = (
    "reach: persistent sequences (1.3) with windows N = 1 up to 3/12/24 (quick/standard/deep), horizons up to "
    "8/50/100 steps, p < n (rank-one regressors), window eigenvalues over six decades and lower bounds alpha up to the "
    "tight one; hypothesis.target toward the smallest slack"
)
GIVEN = {  # a persistent sequence: phi cycles through [1, 0], [0, 1], [1, 1]; window N = 2, alpha = 1
    "P0": [[1, 0], [0, 1]],
    "theta0": [0, 0],
    "theta": [1, -1],
    "N": 2,
    "alpha": 1,
}


def _given(K: int) -> dict[str, Any]:
    cyc = [[[1, 0]], [[0, 1]], [[1, 1]]]
    return {**GIVEN, "phis": [cyc[k % 3] for k in range(K)]}


def _rls_errors(pr: Any) -> tuple[list[Any], list[Any]]:
    """theta~_k = theta_k - theta, k = 0..K, of (2.17)-(2.18) on y_k = phi_k theta, and P_0..P_K."""
    th, P = pr.theta0, pr.P0
    errs, Ps = [th - pr.theta], [P]
    for k in range(pr.K):
        P = rls_step(P, pr.phis[k])
        th = th + P * pr.phis[k].transpose() * (pr.ys[k] - pr.phis[k] * th)
        errs.append(th - pr.theta)
        Ps.append(P)
    return errs, Ps


# ---- Theorem 1: the finite-k inequality ------------------------------------------------------------------------------
@guarded
def _thm1_bound(b: Any, inputs: Mapping[str, Any]) -> Measure:
    pr = problem(inputs, noise_free=True, persistent=True)
    errs, _ = _rls_errors(pr)
    c = sqn(pr.P0inv * errs[0])
    lmin = lam_min(pr.P0inv)
    items = []
    for k, e in enumerate(errs):
        den = lmin + xi(k, pr.N) * pr.alpha
        rhs = c / (den * den)
        lhs = sqn(e)
        items.append((rhs - lhs, lhs, rhs, {"k": k}))
    return worst(items)


R_T1 = Relation(
    "thm1-finite-k",
    "||theta~_k||^2 <= ||P_0^{-1} theta~_0||^2 / (lambda_min(P_0^{-1}) + xi(k, N) alpha)^2 for k = 0..K "
    "(y_k = phi_k theta, (phi_k) persistent with window N and lower bound alpha)",
    _thm1_bound,
)
a_, al_, c_, x_ = sp.symbols("a alpha c xi", positive=True)
T1_LIMIT_EXPR = c_ / (a_ + x_ * al_) ** 2
R_T1_LIM = limit_relation(
    "thm1-bound-limit",
    "lim_{xi -> oo} c / (a + xi alpha)^2 = 0 (the bound of the finite-k inequality, xi = xi(k, N) -> oo)",
    lambda q: (T1_LIMIT_EXPR.subs({a_: q["a"], al_: q["alpha"], c_: q["c"]}), x_, sp.Integer(0)),
)
LIM_PARAMS = st.fixed_dictionaries({"a": S.positive(-6, 6), "alpha": S.positive(-6, 6), "c": S.positive(-6, 6)})


@claim(
    "ch2.rls.thm1",
    **SEC,
    label="Theorem 1",
    equations=("(1.3)", "(2.17)", "(2.18)"),
    kind="theorem",
    form="limit",
    statement="If the regressor sequence is persistent and nu_k = 0 for all k, then the sequence of RLS estimates is "
    "convergent to the true parameters theta.",
    reading="Persistent as in (1.3) (window N, lower bound alpha).  Convergence is decided in the finite-k form "
    "the (corrected) proof establishes, ||theta~_k|| <= ||P_0^{-1} theta~_0|| / (lambda_min(P_0^{-1}) + xi(k, N) "
    "alpha), together with the exact limit 0 of that bound.",
    uses=(
        "ch2.rls.2-16",
        "ch2.rls.thm1.proof.error-recursion",
        "ch2.rls.thm1.proof.divergent-sum",
    ),
    hypotheses=on(THEOREM1, R_T1),
    checks=[
        Given(R_T1, _given(60), "phi cycling [1 0], [0 1], [1 1], N = 2, alpha = 1, 60 steps"),
        FuzzedScaled(R_T1, PE, note=REACH),
        Fuzzed(R_T1_LIM, LIM_PARAMS, examples=10),
    ],
)
def check_thm1(ctx: Any) -> Any:
    """Theorem 1: RLS converges under persistency without noise.

    Statement
    ---------
    As printed (section 2.2.1).

    Checks
    ------
    (a) the finite-k inequality, fuzzed (persistency decided exactly on each drawn sequence); (b) the same on a given persistent sequence over 60 steps, exactly; (c) sympy: the bound tends to 0 as xi(k, N) -> oo, quick-checked on numeric instances.  Reach: windows N = 1 up to 3/12/24 and horizons up to 8/50/100 steps (quick/standard/deep), rank-one regressors (p < n), window eigenvalues over six decades, alpha up to the tight lower bound.

    Trust
    -----
    hypothesis cases, each decided exactly or with Arb balls (eigenvalues from the exact characteristic polynomial); sympy limit

    Notes
    -----
    Definition 1 writes (theta_k) in R^p for a parameter theta in R^p; section 2.2 has theta in R^n.
    """
    yield reduction(
        prove_limit(
            R_T1_LIM.name,
            R_T1_LIM.text,
            T1_LIMIT_EXPR,
            x_,
            sp.Integer(0),
            assumptions="a = lambda_min(P_0^{-1}) > 0, alpha > 0, c >= 0",
        ),
        "the limit of the finite-k bound",
    )


# ---- proof: the error recursion -------------------------------------------------------------------------------------
def _err_links(which: str):
    @guarded
    def fn(b: Any, inputs: Mapping[str, Any]) -> Measure:
        pr = problem(inputs, noise_free=True)
        errs, Ps = _rls_errors(pr)
        tot = Q(0)
        for k in range(pr.K):
            lhs = errs[k + 1]
            link1 = Ps[k + 1] * Ps[k].inv() * errs[k]
            if which == "link1":
                d = lhs - link1
            elif which == "link2":
                d = link1 - Ps[k + 1] * pr.P0inv * pr.theta0  # printed: P_{k+1} P_0^{-1} theta_0
            else:
                d = lhs - Ps[k + 1] * pr.P0inv * errs[0]  # (7.11): P_{k+1} P_0^{-1} theta~_0
            tot += sqn(d)
        return Measure(margin=tot, test="==0", quantities={"K": pr.K})

    return fn


#: the proof belongs to Theorem 1: persistent data ((1.3), windows N >= 1), nu_k = 0
ANY = scaled_problems(n=(1, 3), p=(1, 2), ys=False, theta=True, length=(6, 50, 80))
R_E1 = Relation(
    "error-recursion.link1",
    "theta~_{k+1} = P_{k+1} P_k^{-1} theta~_k",
    _err_links("link1"),
    trust="exact rational arithmetic",
)
R_E2 = Relation(
    "error-recursion.link2",
    "P_{k+1} P_k^{-1} theta~_k = P_{k+1} P_0^{-1} theta_0",
    _err_links("link2"),
    trust="exact rational arithmetic",
)
R_E3 = Relation(
    "error-recursion.corrected",
    "theta~_{k+1} = P_{k+1} P_0^{-1} theta~_0  (7.11)",
    _err_links("corrected"),
    trust="exact rational arithmetic",
)


@claim(
    "ch2.rls.thm1.proof.error-recursion",
    **SEC,
    label="Theorem 1 (proof)",
    equations=("(2.17)", "(2.14)"),
    kind="proof step",
    form="identity",
    statement="From (2.17) and the recursion P_{k+1}^{-1} = P_k^{-1} + phi_k^T phi_k, it follows that "
    "theta~_{k+1} = P_{k+1} P_k^{-1} theta~_k = P_{k+1} P_0^{-1} theta_0.",
    hypotheses=THEOREM1,
    checks=[FuzzedScaled(R_E1, ANY), FuzzedScaled(R_E2, ANY)],
)
def check_thm1_proof_error_recursion(ctx: Any) -> Any:
    """The error recursion in the proof of Theorem 1, link by link.

    Statement
    ---------
    As printed: the last member has theta_0, not theta~_0.

    Checks
    ------
    Both links exactly along fuzzed noise-free persistent sequences (Theorem 1's hypotheses: (1.3) with N >= 1; theta, theta_0 drawn independently), horizons up to 6/50/80 steps.

    Trust
    -----
    hypothesis cases, each decided in exact rational arithmetic (flint fmpq_mat)

    Notes
    -----
    Unrolling the first link gives P_{k+1} P_0^{-1} theta~_0 ((7.11) of chapter 7); the printed theta_0 equals it only when theta = 0.
    """


@claim(
    "ch2.rls.thm1.proof.error-recursion.corrected",
    **SEC,
    label="Theorem 1 (proof)",
    equations=("(2.17)", "(2.14)", "(7.11)"),
    kind="proof step",
    form="identity",
    statement="Corrected: theta~_{k+1} = P_{k+1} P_k^{-1} theta~_k = P_{k+1} P_0^{-1} theta~_0 (as (7.11)).",
    corrects="ch2.rls.thm1.proof.error-recursion",
    hypotheses=THEOREM1,
    checks=[FuzzedScaled(R_E1, ANY), FuzzedScaled(R_E3, ANY)],
)
def check_thm1_proof_error_recursion_corrected(ctx: Any) -> Any:
    """The error recursion unrolled correctly.

    Statement
    ---------
    As stated.

    Checks
    ------
    Exact, fuzzed.

    Trust
    -----
    hypothesis cases, each decided in exact rational arithmetic (flint fmpq_mat)
    """


# ---- proof: the divergent sum ---------------------------------------------------------------------------------------
@guarded
def _termwise(b: Any, inputs: Mapping[str, Any]) -> Measure:
    pr = problem(inputs, persistent=True)
    # the largest alpha with sum_{i=0}^k phi_i^T phi_i >= (k+1) alpha I for all k on the data
    items = []
    Ssum = flint.fmpq_mat(pr.n, pr.n)
    for k in range(pr.K):
        Ssum = Ssum + outer(pr.phis[k])
        v = lam_min(Ssum) / (k + 1)
        items.append((v, v, flint.fmpq(0), {"k": k}))
    m = worst(items, test=">0")
    return m


R_DIV = Relation(
    "termwise-comparison",
    "there is alpha > 0 with sum_{i=0}^k phi_i^T phi_i >= sum_{i=0}^k alpha I = (k+1) alpha I for every k "
    "(margin: the largest such alpha on the data, min_k lambda_min(sum_{i<=k} phi_i^T phi_i)/(k+1))",
    _termwise,
)


@guarded
def _prop5(b: Any, inputs: Mapping[str, Any]) -> Measure:
    pr = problem(inputs, persistent=True)
    items = []
    Ssum = flint.fmpq_mat(pr.n, pr.n)
    P = pr.P0
    lmin0 = lam_min(pr.P0inv)
    for k in range(pr.K):
        Ssum = Ssum + outer(pr.phis[k])
        m = (k + 1) // (pr.N + 1)
        ok = is_psd(Ssum - pr.alpha * m * eye(pr.n))
        items.append((flint.fmpq(1 if ok else -1), flint.fmpq(1 if ok else 0), flint.fmpq(0), {"k": k, "windows": m}))
        P = rls_step(P, pr.phis[k])
        rhs = 1 / (lmin0 + m * pr.alpha)
        lhs = lam_max(P)
        items.append((rhs - lhs, lhs, rhs, {"k+1": k + 1}))
    return worst(items)


R_P5 = Relation(
    "divergent-sum.corrected",
    "sum_{i=0}^k phi_i^T phi_i >= floor((k+1)/(N+1)) alpha I (Proposition 5) and hence lambda_max(P_{k+1}) <= "
    "1 / (lambda_min(P_0^{-1}) + floor((k+1)/(N+1)) alpha)",
    _prop5,
)


@claim(
    "ch2.rls.thm1.proof.divergent-sum",
    **SEC,
    label="Theorem 1 (proof)",
    equations=("(1.3)",),
    kind="proof step",
    form="inequality",
    statement="Since (phi_k) is persistent, there exists alpha > 0 such that sum_{k=0}^oo phi_k^T phi_k >= "
    "sum_{k=0}^oo alpha = oo and thus P_k -> 0.",
    reading="The display compares two series: as printed it says that sum_k phi_k^T phi_k diverges in every "
    "direction (lambda_min of its partial sums -> oo) and that P_k -> 0, which is decided through the finite-k bound "
    "persistency gives, sum_{i=0}^k phi_i^T phi_i >= floor((k+1)/(N+1)) alpha I and lambda_max(P_{k+1}) <= "
    "1/(lambda_min(P_0^{-1}) + floor((k+1)/(N+1)) alpha) -> 0.  The justification offered, the comparison with "
    "sum alpha term by term (sum_{i=0}^k phi_i^T phi_i >= (k+1) alpha I for every k), is decided separately "
    "(role justification).",
    hypotheses=on(THEOREM1, R_P5, R_DIV),
    relations=[R_T1_LIM],
    checks=[FuzzedScaled(R_P5, PE, note=REACH), FuzzedScaled(R_DIV, PE, role="justification")],
)
def check_thm1_proof_divergent_sum(ctx: Any) -> Any:
    """The divergence step of the proof of Theorem 1.

    Statement
    ---------
    As printed.

    Reading
    -------
    The series comparison as a statement about the series (they diverge, P_k -> 0); its termwise justification separately.

    Checks
    ------
    Statement: the window count persistency gives, sum_{i<=k} phi_i^T phi_i >= floor((k+1)/(N+1)) alpha I (exact Loewner order) and the bound on lambda_max(P_{k+1}) (Arb eigenvalues), fuzzed, with the sympy limit 0 of the bound.  Justification: the largest alpha the termwise comparison allows on the data, decided with Arb eigenvalues of the exact partial sums; persistency of each drawn sequence decided exactly.  Reach: windows N = 1 up to 3/12/24, horizons up to 8/50/100 steps, rank-one regressors.

    Trust
    -----
    hypothesis cases, each decided exactly or with Arb balls (eigenvalues from the exact characteristic polynomial); sympy limit

    Notes
    -----
    With a persistency window N >= 1 (which (1.3) requires) single terms need not be positive definite, so no alpha > 0 works termwise: the display is true but its justification is not (unjustified).  What persistency gives is floor((k+1)/(N+1)) alpha I (Proposition 5 of chapter 7), which still diverges and gives P_k -> 0.
    """
    yield reduction(
        prove_limit(
            R_T1_LIM.name,
            R_T1_LIM.text,
            T1_LIMIT_EXPR,
            x_,
            sp.Integer(0),
            assumptions="a = lambda_min(P_0^{-1}) > 0, alpha > 0, c >= 0",
        ),
        "the limit of the bound on lambda_max(P_{k+1})",
    )
    yield fuzz(ctx, R_T1_LIM, LIM_PARAMS, statement=R_T1_LIM.name, examples=6)


@claim(
    "ch2.rls.thm1.proof.divergent-sum.corrected",
    **SEC,
    label="Theorem 1 (proof)",
    equations=("(1.3)", "(7.12)"),
    kind="proof step",
    form="inequality",
    statement="Corrected: sum_{i=0}^k phi_i^T phi_i >= floor((k+1)/(N+1)) alpha I, hence lambda_max(P_{k+1}) <= "
    "1/(lambda_min(P_0^{-1}) + floor((k+1)/(N+1)) alpha) -> 0.",
    corrects="ch2.rls.thm1.proof.divergent-sum",
    hypotheses=THEOREM1,
    checks=[FuzzedScaled(R_P5, PE, note=REACH)],
)
def check_thm1_proof_divergent_sum_corrected(ctx: Any) -> Any:
    """The window count that persistency gives.

    Statement
    ---------
    As stated.

    Checks
    ------
    Exact Loewner order for the sums; Arb eigenvalues for lambda_max(P_{k+1}).

    Trust
    -----
    hypothesis cases, each decided exactly or with Arb balls (eigenvalues from the exact characteristic polynomial)
    """


# ---- Theorem 2: consistency -----------------------------------------------------------------------------------------
def _mse_bound(random_theta0: bool):
    @guarded
    def fn(b: Any, inputs: Mapping[str, Any]) -> Measure:
        pr = problem(inputs, noise_free=True, persistent=True)
        V = qmat(inputs["V"])
        if not is_psd(V):
            raise_outside = "V positive semidefinite (a variance)"
            return Measure(outside=raise_outside)
        mom = error_moments(pr, V, random_theta0=random_theta0)
        lmin0, lmaxV = lam_min(pr.P0inv), lam_max(V)
        c = lam_max(pr.P0inv) * pr.n if random_theta0 else sqn(pr.P0inv * (pr.theta0 - pr.theta))
        items = []
        for k in range(len(mom)):
            S, m = mom.covariances[k], mom.means[k]
            mse = sqn(m) + sum((S[i, i] for i in range(pr.n)), Q(0))
            lam_ = lmin0 + xi(k, pr.N) * pr.alpha
            rhs = c / (lam_ * lam_) + pr.n * lmaxV / lam_
            items.append((rhs - mse, mse, rhs, {"k": k}))
        return worst(items)

    return fn


def _with_v(base: Any) -> Any:
    @st.composite
    def build(draw: Any) -> dict[str, Any]:
        d = draw(base)
        p = len(d["phis"][0]) if d["phis"] else 1
        d["V"] = draw(noise_variances(p))
        return d

    return build()


def _pe_v(budget: Any) -> Any:
    """Theorem 2's data: persistent (1.3) with the noise variance V of :func:`noise_variances` (ill-conditioned,
    tiny and huge, singular but nonzero for p = 2); horizons 8/50/80."""
    return _with_v(scaled_problems(n=(1, 3), p=(1, 2), ys=False, theta=True, length=(8, 50, 80))(budget))


REACH_V = (
    REACH.replace("8/50/100", "8/50/80")
    + "; noise variances V positive definite over twelve decades (condition up to 1e12), tiny and huge multiples of I, "
    "and singular but nonzero (rank one, diagonal with zeros) for p = 2"
)
R_T2_DET = Relation(
    "thm2-mse-bound",
    "theta_0 deterministic: E||theta~_k||^2 <= ||P_0^{-1} theta~_0||^2 / l_k^2 + n lambda_max(V) / l_k, "
    "l_k = lambda_min(P_0^{-1}) + xi(k, N) alpha (exact moments by covariance propagation)",
    _mse_bound(False),
)
R_T2_RND = Relation(
    "thm2-mse-bound-random-theta0",
    "theta_0 ~ N(theta, P_0): E||theta~_k||^2 <= n lambda_max(P_0^{-1}) / l_k^2 + n lambda_max(V) / l_k",
    _mse_bound(True),
)

MC_CONF = 0.95


def _mc_setup(K: int) -> dict[str, Any]:
    g = _given(K)
    pr = problem(g, noise_free=True)
    return {"pr": pr, **float_problem(pr)}


@claim(
    "ch2.rls.thm2",
    **SEC,
    label="Theorem 2",
    equations=("(2.19)",),
    kind="theorem",
    form="asymptotic",
    statement="If the regressor sequence is persistent and (nu_k) is a zero-mean Gaussian white noise process, then "
    "the sequence of RLS estimates (theta_k) is consistent with respect to the true parameters theta.",
    reading="Stationary noise variance V in N^p, V != 0 (singular allowed).  theta_0 is read both as deterministic (the "
    "regularisation's theta_0) and as theta_0 ~ N(theta, P_0) (Theorem 6, of which Theorem 2 is said to be a "
    "corollary).  Consistency (2.19) follows by Chebyshev from E||theta_k - theta||^2 -> 0; the finite-k bound on "
    "E||theta_k - theta||^2 is what is checked, with exact moments.",
    uses=("ch4.consistency.thm6", "ch4.lemmas.lemma4"),
    hypotheses=[*on(THEOREM1, R_T2_DET, R_T2_RND), *on([NOISE_V], R_T2_DET, R_T2_RND)],
    checks=[FuzzedScaled(R_T2_DET, _pe_v, note=REACH_V), FuzzedScaled(R_T2_RND, _pe_v, note=REACH_V)],
)
def check_thm2(ctx: Any) -> Any:
    """Theorem 2: consistency of RLS.

    Statement
    ---------
    As printed (section 2.2.1).

    Checks
    ------
    (a) the finite-k mean-square-error bound, with the exact moments of theta_k from covariance propagation of theta~_{k+1} = (I - P_{k+1} phi_k^T phi_k) theta~_k + P_{k+1} phi_k^T nu_k, fuzzed; reach: persistent data (1.3) with windows N = 1 up to 3/12/24 and horizons up to 8/50/80 steps, V positive definite over twelve decades, tiny and huge, and singular but nonzero (p = 2); (b) Monte Carlo: tail probabilities P(||theta_k - theta|| >= 0.1) at two horizons of a long run, with Wilson intervals at 95%, and the sampled mean-square error against the exact one.

    Trust
    -----
    hypothesis cases, each decided exactly or with Arb balls (eigenvalues from the exact characteristic polynomial); Monte Carlo (seeded) with stated confidence

    Notes
    -----
    The printed proof is deferred to Theorem 6 of chapter 4 (with beta_k = 1).
    """
    K = ctx.budget.scaled(600, 1500, 6000)
    B = ctx.budget.scaled(400, 2000, 20000)
    setup = _mc_setup(K)
    Vf = np.array([[0.05]])
    early, late = K // 32, K
    rng = ctx.rng("thm2-mc")
    errs = mc_errors(
        setup["phis"],
        np.ones(K),
        setup["theta"],
        setup["theta0"],
        setup["P0"],
        Vf,
        (early, late),
        B,
        rng,
        random_theta0=False,
    )
    with flint.ctx.workprec(128):
        from theorems.maths.covariance import to_arb

        pr = setup["pr"]
        mom = error_moments(pr, flint.fmpq_mat([[flint.fmpq(1, 20)]]), random_theta0=False, K=late)
        exact = {}
        for k in (early, late):
            S = to_arb(mom.covariances[k])
            m = to_arb(mom.means[k])
            v = sum((S[i, i] for i in range(pr.n)), flint.arb(0)) + sum(
                (m[i, 0] ** 2 for i in range(pr.n)), flint.arb(0)
            )
            exact[k] = float(v.mid())
    yield tail_evidence(
        errs,
        0.1,
        expect="vanishing",
        early=early,
        late=late,
        confidence=MC_CONF,
        statement="thm2-montecarlo",
        what=f"RLS on the given persistent sequence, nu_k ~ N(0, 0.05), theta_0 = 0, theta = [1, -1], {B} runs",
        exact_mse=exact,
        trusts=("exact mean-square error by covariance propagation (Arb, 128 bits) for the agreement test",),
    )


# ---- the remark: Gaussian estimates are consistent iff P_k -> 0 --------------------------------------------------------
@guarded
def _var_is_P(b: Any, inputs: Mapping[str, Any]) -> Measure:
    pr = problem(inputs, noise_free=True)
    mom = error_moments(pr, eye(pr.p), random_theta0=True)
    _, Ps = _rls_errors(pr)
    tot = Q(0)
    for k in range(len(mom)):
        D = mom.covariances[k] - Ps[k]
        tot += sum((D[i, j] ** 2 for i in range(pr.n) for j in range(pr.n)), Q(0))
    return Measure(margin=tot, test="==0", quantities={"K": pr.K})


R_VP = Relation(
    "var-theta-equals-P",
    "with theta_0 ~ N(theta, P_0) and nu_k ~ N(0, I_p), var(theta_k) = P_k for every k (so theta_k ~ N(theta, P_k))",
    _var_is_P,
    trust="exact rational arithmetic",
)


@claim(
    "ch2.rls.gaussian-consistency",
    **SEC,
    label="remark after Definition 2",
    equations=("(2.19)",),
    kind="remark",
    form="statement",
    statement="If theta_k ~ N(theta, P_k) for all k >= 0, it is straightforward to show that (theta_k) is consistent "
    "if and only if P_k -> 0 as k -> oo.",
    uses=("ch4.lemmas.lemma4",),
    hypotheses=on([P0_PD], R_VP),
    checks=[Fuzzed(R_VP, problems(n=(1, 3), p=(1, 2), length=(1, 6), ys=False, theta=True))],
)
def check_gaussian_consistency(ctx: Any) -> Any:
    """Gaussian estimates N(theta, P_k) are consistent iff P_k -> 0 (Lemma 4 of chapter 4 with Sigma_k = P_k).

    Statement
    ---------
    As printed.

    Checks
    ------
    (a) the premise is met by RLS itself when theta_0 ~ N(theta, P_0) and nu_k ~ N(0, I): var(theta_k) = P_k exactly (covariance propagation vs (2.18)); (b) the two finite forms behind the equivalence, as in Lemma 4.

    Trust
    -----
    hypothesis cases, each decided in exact rational arithmetic (flint fmpq_mat); Arb erf; Monte Carlo
    """
    yield from lemma4_evidence(ctx)


_ = (Fraction, fuzz)

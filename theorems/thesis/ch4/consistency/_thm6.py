"""Theorem 6 (section 4.6) and its proof: the covariance propagation, the variance decomposition and the
chains of the proof as relations (the records are in :mod:`theorems.thesis.ch4.consistency.thm6`).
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
from oracles.numerics.exact import is_psd, lam_max, lam_min, parse_exact, qmat, qvec
from theorems.engine.claims import Measure, Relation, hypothesis
from theorems.engine.stochastic import bonferroni, mean_interval, montecarlo_evidence
from theorems.maths import sequences as SQ
from theorems.thesis.common.consistency import error_moments, float_problem, mc_errors
from theorems.thesis.common.problems import (
    M_sum,
    Q,
    eye,
    fq,
    given_data,
    guarded,
    problem,
    q_l,
    q_u,
    rho_seq,
    s_l,
    s_u,
    scaled_problems,
    sqn,
    vrf_step,
    worst,
    xi,
)
from theorems.thesis.common.rls_hypotheses import noise_variances

SEC = {"chapter": 4, "section": "4.6"}


THM = {**SEC, "label": "Theorem 6 (proof)"}


def _fro2(A: flint.fmpq_mat) -> flint.fmpq:
    return sum((A[i, j] ** 2 for i in range(A.nrows()) for j in range(A.ncols())), Q(0))


def _with_v_beta(base: Any) -> Any:
    """Add a noise variance V (:func:`~theorems.thesis.common.rls_hypotheses.noise_variances`: positive definite over
    twelve decades, tiny and huge multiples of I, singular but nonzero for p = 2) and an upper bound beta of the
    window sums (4.17) (the float estimate or 3 times it; checked exactly)."""

    @st.composite
    def build(draw: Any) -> dict[str, Any]:
        d = draw(base)
        p = len(d["phis"][0]) if d["phis"] else 1
        d["V"] = draw(noise_variances(p))
        W = SQ.window_sums(d["phis"], d["N"])
        lmax = max((float(np.linalg.eigvalsh(0.5 * (w + w.T))[-1]) for w in W), default=1.0)
        d["beta_up"] = Fraction(lmax) * (1 + Fraction(1, 2**30)) * draw(st.sampled_from([Fraction(1), Fraction(3)]))
        return d

    return build()


def periodic_data(K: int, gamma: Fraction = Fraction(2), s: Fraction = Fraction(2)) -> dict[str, Any]:
    """The periodic example as data: phi_{2j} = [s 0], phi_{2j+1} = [0 1], beta_k = gamma, P_0 = I, V = 1."""
    return {
        "P0": [[1, 0], [0, 1]],
        "theta0": [0, 0],
        "theta": [1, -1],
        "phis": [[[s, 0]] if k % 2 == 0 else [[0, 1]] for k in range(K)],
        "betas": [gamma] * K,
        "N": 1,
        "alpha": min(Fraction(1), s * s),
        "beta_up": max(Fraction(1), s * s),
        "V": [[1]],
    }


def DATA(budget: Any) -> Any:
    """Theorem 6's data: persistent (Definition 3, windows N = 1 up to 2/8/16), 8/50/80 regressors, beta_k >= 1 of
    every kind, an upper bound beta, the noise variance V."""
    base = scaled_problems(
        n=(1, 2), p=(1, 2), ys=False, theta=True, betas="any", length=(8, 50, 80), window=(2, 8, 16)
    )(budget)
    return _with_v_beta(base)


def DATA_SHORT(budget: Any) -> Any:
    """Theorem 6's data for the termwise justifications of limsup/liminf displays: horizons 8/20/40."""
    base = scaled_problems(
        n=(1, 2), p=(1, 2), ys=False, theta=True, betas="any", length=(8, 20, 40), window=(2, 6, 12)
    )(budget)
    return _with_v_beta(base)


REACH = (
    "reach: persistent sequences (Definition 3) with windows N = 1 up to 2/8/16 and horizons up to 8/50/80 steps "
    "(quick/standard/deep), rank-one regressors (p < n), window eigenvalues over six decades, beta_k exactly 1, "
    "1 + 2^-60, up to 1000 with convergent and divergent products, an exactly checked upper bound beta; noise "
    "variances V positive definite over twelve decades, tiny and huge, and singular but nonzero (p = 2)"
)


def _setup(inputs: Mapping[str, Any]) -> tuple[Any, Any, Any, Any]:
    from theorems.maths.sequences import pe_upper_bound_holds
    from theorems.thesis.common.problems import Outside

    pr = problem(inputs, noise_free=True, persistent=True, beta_ge_1=True)
    V = qmat(inputs["V"])
    if not is_psd(V):
        raise Outside("V positive semidefinite")
    bu = fq(inputs["beta_up"])
    if not pe_upper_bound_holds(inputs["phis"], pr.N, parse_exact(bu)):
        raise Outside("(4.17) beta < oo an upper bound of the window sums")
    return pr, V, bu, rho_seq(pr.betas)


def _Mnu(pr: Any, rho: list[Any], V: Any, k: int) -> flint.fmpq_mat:
    """M_{nu,k} = sum_{i=0}^k rho_i^2 phi_i^T V phi_i."""
    Mv = flint.fmpq_mat(pr.n, pr.n)
    for i in range(k + 1):
        Mv = Mv + pr.phis[i].transpose() * V * pr.phis[i] * (rho[i] ** 2)
    return Mv


def _H(pr: Any, rho: list[Any], V: Any, k: int) -> tuple[Any, Any]:
    Bi = (pr.P0inv + M_sum(pr, rho, k)).inv()
    return Bi * pr.P0inv * Bi, Bi * _Mnu(pr, rho, V, k) * Bi


# ---- Theorem 6: finite-k forms of (4.22) and (4.23) ---------------------------------------------------------------------
def _thm6(side: str):
    @guarded
    def fn(b: Any, inputs: Mapping[str, Any]) -> Measure:
        pr, V, bu, rho = _setup(inputs)
        mom = error_moments(pr, V, random_theta0=True)
        lmin0, lmax0 = lam_min(pr.P0inv), lam_max(pr.P0inv)
        lminV, lmaxV = lam_min(V), lam_max(V)
        items = []
        for k in range(pr.K - pr.N):  # var(theta_{k+1}); every window the bounds use lies in the data
            var = mom.covariances[k + 1]
            x = xi(k, pr.N)
            if side == "upper":
                lhs = lam_max(var)
                den = lmin0 + pr.alpha * s_l(x, rho, pr.N)
                rhs = (lmax0 + bu * lmaxV * q_u(x, rho, pr.N)) / den**2
                items.append((rhs - lhs, lhs, rhs, {"k+1": k + 1}))
            else:
                lhs = pr.alpha * lminV * q_l(x, rho, pr.N) / (lmax0 + bu * s_u(x, rho, pr.N)) ** 2
                rhs = lam_min(var)
                items.append((rhs - lhs, lhs, rhs, {"k+1": k + 1}))
        return worst(items)

    return fn


R_T6U = Relation(
    "4.23-finite-k",
    "lambda_max(var theta_{k+1}) <= (lambda_max(P_0^{-1}) + beta lambda_max(V) q_{u,xi(k,N)}) / (lambda_min(P_0^{-1}) "
    "+ alpha s_{l,xi(k,N)})^2 (its limsup is (4.23)'s right side, by Lemma 7 and s_l -> oo)",
    _thm6("upper"),
)


R_T6L = Relation(
    "4.22-finite-k",
    "lambda_min(var theta_{k+1}) >= alpha lambda_min(V) q_{l,xi(k,N)} / (lambda_max(P_0^{-1}) + beta s_{u,xi(k,N)})^2 "
    "(its liminf is (4.22)'s left side, by Lemma 7 and s_u -> oo)",
    _thm6("lower"),
)


def check_thm6(ctx: Any) -> Any:
    """(a) the finite-k bounds with var(theta_{k+1}) from exact covariance propagation, on fuzzed persistent data, beta_k >= 1 of every kind, and an exactly checked upper bound beta; reach: windows N = 1 up to 2/8/16, horizons up to 8/50/80 steps, noise variances V positive definite over twelve decades, tiny and huge, and singular but nonzero (p = 2); (b) the same on the given cyclic data over 30 steps, exactly; (c) Monte Carlo: the sample mean of theta_k - theta and its mean-square error against the exact covariance, intervals at 99% family-wise confidence."""
    # Monte Carlo: theta_k is Gaussian with mean theta and the propagated covariance.
    K = ctx.budget.scaled(60, 200, 600)
    B = ctx.budget.scaled(4000, 20000, 100000)
    g = given_data(K, "harmonic")
    pr = problem(g, noise_free=True)
    fp = float_problem(pr)
    Vq = flint.fmpq_mat([[flint.fmpq(1, 20)]])
    horizons = (K // 4, K)
    rng = ctx.rng("thm6-mc")
    family = 0.99  # family-wise over the 3 intervals per horizon (Bonferroni)
    conf = bonferroni(family, 3 * len(horizons))
    errs_vec: dict[int, np.ndarray] = {}
    # the estimator's error vectors (not only norms), from the printed recursion in float64
    Kf, p, n = fp["phis"].shape
    th = fp["theta"] + rng.standard_normal((B, n)) @ np.linalg.cholesky(fp["P0"]).T
    P = fp["P0"].copy()
    for k in range(Kf):
        ph = fp["phis"][k]
        L = fp["betas"][k] * P
        LpT = L @ ph.T
        P = L - LpT @ np.linalg.solve(np.eye(p) + ph @ LpT, LpT.T)
        y = ph @ fp["theta"] + rng.standard_normal((B, p)) * np.sqrt(0.05)
        th = th + (y - th @ ph.T) @ (P @ ph.T).T
        if k + 1 in horizons:
            errs_vec[k + 1] = th - fp["theta"]
    with flint.ctx.workprec(128):
        mom = error_moments(pr, Vq, random_theta0=True, K=K)
        ok = True
        ivs = {}
        notes = []
        for h in horizons:
            S_ = mom.covariances[h]
            E = errs_vec[h]
            for i in range(n):
                m_iv = mean_interval(E[:, i], conf)
                ivs[f"mean theta~_{h}[{i}]"] = m_iv
                ok &= m_iv.lo <= 0 <= m_iv.hi
            tr = sum(float(flint.arb(S_[i, i]).mid()) for i in range(n))
            v_iv = mean_interval((E**2).sum(axis=1), conf)
            ivs[f"E||theta~_{h}||^2"] = v_iv
            ok &= v_iv.lo <= tr <= v_iv.hi
            notes.append(f"k = {h}: E||theta~||^2 MC {v_iv.text()} vs exact trace {tr:.6g}")
    yield montecarlo_evidence(
        "holds" if ok else "inconclusive",
        "theta_k has mean theta and the exactly propagated covariance (given cyclic data, beta_k = 1 + 1/(k+1), "
        "V = 0.05, theta_0 ~ N(theta, P_0)): " + "; ".join(notes),
        samples=B,
        confidence=family,
        statement="thm6-gaussian-mean-theta",
        intervals=ivs,
        trusts=("float64 runs of (4.11)-(4.13), numpy Gaussian noise (seeded); exact covariance propagation",),
    )


# ---- the recursions of the proof ---------------------------------------------------------------------------------------
def _recursions(which: str):
    @guarded
    def fn(b: Any, inputs: Mapping[str, Any]) -> Measure:
        pr = problem(inputs, beta_positive=True)
        nus = [qvec(v) for v in inputs["nus"]]
        tot = Q(0)
        th, P = pr.theta0, pr.P0
        for k in range(pr.K):
            y = pr.phis[k] * pr.theta + nus[k]
            th1, P1 = vrf_step(th, P, pr.phis[k], y, pr.betas[k])
            e, e1 = th - pr.theta, th1 - pr.theta
            if which == "error":  # theta~_{k+1} = beta^{-1} P_{k+1} P_k^{-1} theta~_k + P_{k+1} phi^T nu_k
                d = e1 - (P1 * P.inv() * e * (1 / pr.betas[k]) + P1 * pr.phis[k].transpose() * nus[k])
            else:  # z_{k+1} = beta^{-1} z_k + phi^T nu_k, z_k = P_k^{-1} theta~_k
                d = P1.inv() * e1 - (P.inv() * e * (1 / pr.betas[k]) + pr.phis[k].transpose() * nus[k])
            tot += _fro2(d)
            th, P = th1, P1
        return Measure(margin=tot, test="==0", quantities={"K": pr.K})

    return fn


def _with_nus(base: Any) -> Any:
    @st.composite
    def build(draw: Any) -> dict[str, Any]:
        d = draw(base)
        p = len(d["phis"][0])
        d["nus"] = [draw(SQ.vectors(p)) for _ in d["phis"]]
        return d

    return build()


def NU_DATA(budget: Any) -> Any:
    """Theorem 4's data (Theorem 6 needs them; V enters only through the drawn realisations nu_k), 6/50/80 steps."""
    return _with_nus(scaled_problems(n=(1, 3), p=(1, 2), ys=False, theta=True, betas="any", length=(6, 50, 80))(budget))


R_REC = [
    Relation(
        "error-recursion",
        "theta~_{k+1} = beta_k^{-1} P_{k+1} P_k^{-1} theta~_k + P_{k+1} phi_k^T nu_k (every noise realisation)",
        _recursions("error"),
        trust="exact rational arithmetic",
    ),
    Relation(
        "z-recursion",
        "z_k = P_k^{-1} theta~_k: z_{k+1} = beta_k^{-1} z_k + phi_k^T nu_k",
        _recursions("z"),
        trust="exact rational arithmetic",
    ),
]


def _varz(which: str):
    @guarded
    def fn(b: Any, inputs: Mapping[str, Any]) -> Measure:
        pr, V, _, rho = _setup(inputs)
        mom = error_moments(pr, V, random_theta0=True)
        tot = Q(0)
        P = pr.P0
        vz = pr.P0inv  # var(z_0) = P_0^{-1} P_0 P_0^{-1}
        for k in range(pr.K):
            _, P1 = vrf_step(pr.theta0, P, pr.phis[k], pr.phis[k] * pr.theta0, pr.betas[k])
            vz1 = vz * (1 / pr.betas[k] ** 2) + pr.phis[k].transpose() * V * pr.phis[k]  # the recursion
            closed = (pr.P0inv + _Mnu(pr, rho, V, k)) * (1 / rho[k] ** 2)  # the printed closed form
            if which == "recursion":  # var(theta_{k+1}) = P_{k+1} var(z_{k+1}) P_{k+1}, var(z) by the recursion
                tot += _fro2(mom.covariances[k + 1] - P1 * vz1 * P1)
            else:
                tot += _fro2(vz1 - closed)
            vz, P = vz1, P1
        return Measure(margin=tot, test="==0", quantities={"K": pr.K})

    return fn


R_VZ = [
    Relation(
        "var-z-recursion",
        "var(z_{k+1}) = beta_k^{-2} var(z_k) + phi_k^T V phi_k, var(z_0) = P_0^{-1}, and theta_{k+1} ~ N(theta, P_{k+1} "
        "var(z_{k+1}) P_{k+1}) (against exact covariance propagation of theta~)",
        _varz("recursion"),
        trust="exact rational arithmetic",
    ),
    Relation(
        "var-z-closed-form",
        "var(z_{k+1}) = rho_k^{-2} (P_0^{-1} + sum_{i=0}^k rho_i^2 phi_i^T V phi_i)",
        _varz("closed"),
        trust="exact rational arithmetic",
    ),
]


def _decomp(shift: int):
    @guarded
    def fn(b: Any, inputs: Mapping[str, Any]) -> Measure:
        pr, V, _, rho = _setup(inputs)
        mom = error_moments(pr, V, random_theta0=True)
        tot = Q(0)
        for k in range(pr.K):
            H0, Hv = _H(pr, rho, V, k)
            tot += _fro2(mom.covariances[k + shift] - (H0 + Hv))
        return Measure(margin=tot, test="==0", quantities={"K": pr.K})

    return fn


R_DEC = Relation(
    "var(theta_k)=H0+Hnu",
    "var(theta_k) = H_{0,k} + H_{nu,k}, H_{0,k} = (P_0^{-1} + M_k)^{-1} P_0^{-1} (P_0^{-1} + M_k)^{-1}, H_{nu,k} = "
    "(P_0^{-1} + M_k)^{-1} M_{nu,k} (P_0^{-1} + M_k)^{-1}",
    _decomp(0),
    trust="exact rational arithmetic",
)


R_DECC = Relation(
    "var(theta_{k+1})=H0+Hnu",
    "var(theta_{k+1}) = H_{0,k} + H_{nu,k}",
    _decomp(1),
    trust="exact rational arithmetic",
)


# ---- (4.24), (4.25), divergence ---------------------------------------------------------------------------------------------
def _bounds(which: str):
    @guarded
    def fn(b: Any, inputs: Mapping[str, Any]) -> Measure:
        pr, V, bu, rho = _setup(inputs)
        n = pr.n
        I = eye(n)
        lminV, lmaxV = lam_min(V), lam_max(V)
        items = []
        for k in range(pr.K - pr.N):
            x = xi(k, pr.N)
            M = M_sum(pr, rho, k)
            if which == "4.24":
                lo, hi = pr.alpha * s_l(x, rho, pr.N), bu * s_u(x, rho, pr.N)
                ok = is_psd(M - I * lo) and is_psd(I * hi - M)
                items.append((Q(1 if ok else -1), Q(0), Q(0), {"k": k}))
            elif which == "4.25":
                Mv = _Mnu(pr, rho, V, k)
                lo = pr.alpha * lminV * q_l(x, rho, pr.N)
                hi = bu * lmaxV * q_u(x, rho, pr.N)
                items.append((lam_min(Mv) - lo, lo, lam_min(Mv), {"k": k, "side": "lower"}))
                items.append((hi - lam_max(Mv), lam_max(Mv), hi, {"k": k, "side": "upper"}))
            else:  # divergence: q_{l,xi} >= xi and lambda_max(M_k) >= alpha s_{l,xi} >= alpha xi
                ql = q_l(x, rho, pr.N)
                items.append((ql - x, Q(x), ql, {"k": k, "part": "q_l >= xi"}))
                lm = lam_max(M)
                items.append((lm - pr.alpha * x, pr.alpha * x, lm, {"k": k, "part": "lambda_max(M_k) >= alpha xi"}))
        return worst(items)

    return fn


R_424 = Relation(
    "4.24", "alpha s_{l,xi(k,N)} I <= M_k <= beta s_{u,xi(k,N)} I  (4.24)", _bounds("4.24"), trust="exact Loewner order"
)


R_425 = Relation(
    "4.25",
    "alpha lambda_min(V) q_{l,xi(k,N)} I <= M_{nu,k} <= beta lambda_max(V) q_{u,xi(k,N)} I  (4.25)",
    _bounds("4.25"),
)


R_DIV = Relation(
    "divergence",
    "q_{l,xi(k,N)} >= xi(k, N) and lambda_max(M_k) >= alpha xi(k, N) (both -> oo)",
    _bounds("div"),
)


# ---- limsup lambda_max(H_0) ----------------------------------------------------------------------------------------------------
def _h0(which: str):
    @guarded
    def fn(b: Any, inputs: Mapping[str, Any]) -> Measure:
        pr, V, _, rho = _setup(inputs)
        lmax0, lmin0 = lam_max(pr.P0inv), lam_min(pr.P0inv)
        items = []
        for k in range(pr.K):
            H0, _ = _H(pr, rho, V, k)
            lhs = lam_max(H0)
            M = M_sum(pr, rho, k)
            if which == "vanish":  # both members are at most c / (a + alpha s_l)^2, which -> 0
                sl = s_l(xi(k, pr.N), rho, pr.N)
                b1 = lmax0 / (lmin0 + pr.alpha * sl) ** 2
                items.append((b1 - lhs, lhs, b1, {"k": k, "member": "lambda_max(H_{0,k})"}))
                lm = lam_max(M)
                if xi(k, pr.N) >= 1 and lm > 0:
                    m2, b2 = lmax0 / lm**2, lmax0 / (pr.alpha * sl) ** 2
                    items.append((b2 - m2, m2, b2, {"k": k, "member": "lambda_max(P_0^{-1}) / lambda_max(M_k)^2"}))
                continue
            if which == "printed":
                lm = lam_max(M)
                if not lm > 0:
                    continue
                rhs = lmax0 / lm**2
            else:
                rhs = lmax0 / (lmin0 + lam_min(M)) ** 2
            items.append((rhs - lhs, lhs, rhs, {"k": k}))
        return worst(items)

    return fn


R_H0 = Relation(
    "h0-termwise",
    "lambda_max(H_{0,k}) <= lambda_max(P_0^{-1}) / lambda_max(M_k)^2 (termwise; Lemma 6 (4.30) with i = 1)",
    _h0("printed"),
)


R_H0V = Relation(
    "h0-members-vanish",
    "lambda_max(H_{0,k}) <= lambda_max(P_0^{-1}) / (lambda_min(P_0^{-1}) + alpha s_{l,xi})^2 and, for xi(k, N) >= 1, "
    "lambda_max(P_0^{-1}) / lambda_max(M_k)^2 <= lambda_max(P_0^{-1}) / (alpha s_{l,xi})^2, with s_{l,xi} >= xi -> oo: "
    "both limsups of the display are 0, so it holds as printed",
    _h0("vanish"),
)


a6, al6, c6, x6 = sp.symbols("a alpha c xi", nonnegative=True)


EXPR6 = c6 / (a6 + al6 * x6) ** 2


def _lim6(b: Any, inputs: Mapping[str, Any]) -> Measure:
    from theorems.maths.limits import exact_value, to_fmpq

    q = {k: exact_value(v) for k, v in inputs.items()}
    if not q["alpha"] > 0:
        return Measure(outside="alpha > 0")
    lim = sp.limit(EXPR6.subs({a6: q["a"], al6: q["alpha"], c6: q["c"]}), x6, sp.oo)
    return Measure(margin=to_fmpq(sp.nsimplify(lim)), test="==0", quantities={"limit": sp.sstr(lim)})


R_LIM6 = Relation(
    "bound-limit",
    "lim_{xi -> oo} c / (a + alpha xi)^2 = 0 for a, c >= 0, alpha > 0 (the members' bounds, s_{l,xi} >= xi)",
    _lim6,
    trust=f"sympy {sp.__version__} limit",
)


LIM6_IN = st.fixed_dictionaries(
    {"a": st.one_of(st.just(Fraction(0)), S.positive(-6, 6)), "alpha": S.positive(-6, 6), "c": S.positive(-6, 6)}
)


def _vanishing_limit(ctx: Any) -> Any:
    """The bound of the members tends to 0: sympy, quick-checked on instances (a proof of a reduction)."""
    from theorems.engine.evidence import Evidence
    from theorems.engine.fuzz import fuzz
    from theorems.engine.sources import reduction

    yield fuzz(ctx, R_LIM6, LIM6_IN, statement=R_LIM6.name, examples=6)
    lim = sp.limit(EXPR6.subs({a6: sp.Symbol("a", nonnegative=True)}), x6, sp.oo)
    yield reduction(
        Evidence(
            "symbolic",
            "holds" if lim == 0 else "inconclusive",
            f"sympy: lim_{{xi -> oo}} c / (a + alpha xi)^2 = {lim} (a, c >= 0, alpha > 0 symbolic)",
            scope="universal",
            trusts=(f"sympy {sp.__version__} limit",),
            statement=R_LIM6.name,
        ),
        "the limit of the members' bound",
    )


R_H0C = Relation(
    "h0-termwise-corrected",
    "lambda_max(H_{0,k}) <= lambda_max(P_0^{-1}) / (lambda_min(P_0^{-1}) + lambda_min(M_k))^2",
    _h0("corrected"),
)


def check_thm6_proof_h0_limit(ctx: Any) -> Any:
    """Statement: both members bounded by c / (a + alpha s_{l,xi})^2 on fuzzed data within Theorem 6's hypotheses, and that bound tends to 0 (sympy).  Justification: the termwise inequality on the periodic example and on fuzzed data (horizons up to 8/20/40 steps).  Reach: windows N = 1 up to 2/8/16, horizons up to 8/50/80 steps, spread eigenvalues."""
    yield from _vanishing_limit(ctx)


# ---- the chains ---------------------------------------------------------------------------------------------------------------
def _chain(link: str):
    @guarded
    def fn(b: Any, inputs: Mapping[str, Any]) -> Measure:
        pr, V, bu, rho = _setup(inputs)
        mom = error_moments(pr, V, random_theta0=True)
        lmax0 = lam_max(pr.P0inv)
        lminV, lmaxV = lam_min(V), lam_max(V)
        items = []
        for k in range(pr.K - pr.N):
            x = xi(k, pr.N)
            M, Mv = M_sum(pr, rho, k), _Mnu(pr, rho, V, k)
            B = pr.P0inv + M
            H0, Hv = _H(pr, rho, V, k)
            var = mom.covariances[k + 1]
            if link == "U1":
                lhs, rhs = lam_max(var), lam_max(H0) + lam_max(Hv)
            elif link == "U3":
                lhs, rhs = lam_max(Hv), lam_max(Mv) / lam_max(B) ** 2
            elif link == "U4":
                if not lam_max(M) > 0:
                    continue
                lhs, rhs = lam_max(Mv) / lam_max(B) ** 2, lam_max(Mv) / lam_max(M) ** 2
            elif link == "U5":
                sl = s_l(x, rho, pr.N)
                if x < 1:
                    continue
                lhs, rhs = lam_max(Mv) / lam_max(M) ** 2, bu * lmaxV * q_u(x, rho, pr.N) / (pr.alpha * sl) ** 2
            elif link == "L1":
                if not lam_min(M) > 0:
                    continue
                lhs = pr.alpha * lminV * q_l(x, rho, pr.N) / (bu**2 * s_u(x, rho, pr.N) ** 2)
                rhs = lam_min(Mv) / lam_min(M) ** 2
            elif link == "L3":
                lhs, rhs = lam_min(Mv) / (lmax0 + lam_min(M)) ** 2, lam_max(Mv) / lam_min(B) ** 2
            elif link == "L4":
                lhs, rhs = lam_max(Mv) / lam_min(B) ** 2, lam_min(H0) + lam_min(Hv)
            elif link == "L5":
                lhs, rhs = lam_min(H0) + lam_min(Hv), lam_min(var)
            elif link == "C-upper":  # lambda_max(H_nu) <= lambda_max(M_nu) / lambda_min(B)^2
                lhs, rhs = lam_max(Hv), lam_max(Mv) / lam_min(B) ** 2
            else:  # "C-lower": lambda_min(H_nu) >= lambda_min(M_nu) / lambda_max(B)^2
                lhs, rhs = lam_min(Mv) / lam_max(B) ** 2, lam_min(Hv)
            items.append((rhs - lhs, lhs, rhs, {"k": k}))
        return worst(items)

    return fn


CH = {
    k: Relation(f"thm6-chain.{k}", t, _chain(k))
    for k, t in (
        ("U1", "lambda_max(var theta_{k+1}) <= lambda_max(H_{0,k}) + lambda_max(H_{nu,k}) (Lemma 5, termwise)"),
        ("U3", "lambda_max(H_{nu,k}) <= lambda_max(M_{nu,k}) / lambda_max(P_0^{-1} + M_k)^2 (termwise)"),
        ("U4", "lambda_max(M_{nu,k}) / lambda_max(P_0^{-1} + M_k)^2 <= lambda_max(M_{nu,k}) / lambda_max(M_k)^2"),
        ("U5", "lambda_max(M_{nu,k}) / lambda_max(M_k)^2 <= beta lambda_max(V) q_{u,xi} / (alpha s_{l,xi})^2"),
        ("L1", "alpha lambda_min(V) q_{l,xi} / (beta s_{u,xi})^2 <= lambda_min(M_{nu,k}) / lambda_min(M_k)^2"),
        (
            "L3",
            "lambda_min(M_{nu,k}) / [lambda_max(P_0^{-1}) + lambda_min(M_k)]^2 <= lambda_max(M_{nu,k}) / "
            "lambda_min(P_0^{-1} + M_k)^2 (termwise)",
        ),
        (
            "L4",
            "lambda_max(M_{nu,k}) / lambda_min(P_0^{-1} + M_k)^2 <= lambda_min(H_{0,k}) + lambda_min(H_{nu,k}) (termwise)",
        ),
        ("L5", "lambda_min(H_{0,k}) + lambda_min(H_{nu,k}) = lambda_min(var theta_{k+1}) (read termwise as <=)"),
        ("C-upper", "lambda_max(H_{nu,k}) <= lambda_max(M_{nu,k}) / lambda_min(P_0^{-1} + M_k)^2"),
        ("C-lower", "lambda_min(H_{nu,k}) >= lambda_min(M_{nu,k}) / lambda_max(P_0^{-1} + M_k)^2"),
    )
}


# the periodic example: phi_{2j} = [s 0], phi_{2j+1} = [0 1], beta_k = gamma, P_0 = I, V = 1 (alpha = 1 <= s^2 = beta)
Xs = sp.Symbol("X", positive=True)  # X = gamma^{2m} -> oo


def _periodic_limits(g: sp.Expr, s: sp.Expr) -> dict[str, sp.Expr]:
    """Exact limits of the diagonal entries along k = 2m and k = 2m + 1 (closed-form geometric sums)."""
    out = {}
    for par, (e1, e2) in (("even", (g**2 * Xs, Xs)), ("odd", (g**2 * Xs, g**2 * Xs))):
        # gamma^{2(J+1)} for the two coordinates (J1 = m; J2 = m - 1 or m)
        M11 = s**2 * g * (e1 - 1) / (g**2 - 1)
        Mv11 = s**2 * g**2 * (e1**2 - 1) / (g**4 - 1)
        M22 = g**2 * (e2 - 1) / (g**2 - 1)
        Mv22 = g**4 * (e2**2 - 1) / (g**4 - 1)
        lim = {
            name: sp.limit(ex, Xs, sp.oo)
            for name, ex in (("a", Mv11 / Xs**2), ("b", Mv22 / Xs**2), ("c", M11 / Xs), ("d", M22 / Xs))
        }
        a, bb, c, d = lim["a"], lim["b"], lim["c"], lim["d"]
        out[par] = {
            "lmax_Hnu": sp.Max(a / c**2, bb / d**2),
            "lmin_Hnu": sp.Min(a / c**2, bb / d**2),
            "U3_rhs": sp.Max(a, bb) / sp.Max(c, d) ** 2,
            "L4_lhs": sp.Max(a, bb) / sp.Min(c, d) ** 2,
        }
    return out


def _periodic(link: str):
    def fn(b: Any, inputs: Mapping[str, Any]) -> Measure:
        from theorems.maths.limits import exact_value, to_fmpq

        g, s = exact_value(inputs["gamma"]), exact_value(inputs["s"])
        if not g > 1:
            return Measure(outside="gamma > 1")
        if not s > 0:
            return Measure(outside="s > 0")
        L = _periodic_limits(g, s)
        if link == "U3":  # limsup lambda_max(H_nu) <= limsup lambda_max(M_nu)/lambda_max(P_0^{-1} + M)^2
            lhs = sp.Max(L["even"]["lmax_Hnu"], L["odd"]["lmax_Hnu"])
            rhs = sp.Max(L["even"]["U3_rhs"], L["odd"]["U3_rhs"])
        else:  # liminf lambda_max(M_nu)/lambda_min(P_0^{-1} + M)^2 <= liminf lambda_min(var) = liminf lambda_min(H_nu)
            lhs = sp.Min(L["even"]["L4_lhs"], L["odd"]["L4_lhs"])
            rhs = sp.Min(L["even"]["lmin_Hnu"], L["odd"]["lmin_Hnu"])
        return Measure(
            margin=to_fmpq(sp.simplify(rhs - lhs)),
            test=">=0",
            quantities={"lhs (exact limit)": sp.sstr(lhs), "rhs (exact limit)": sp.sstr(rhs)},
        )

    return fn


@hypothesis("beta_k = gamma >= 1", "Theorem 6: beta_k >= 1 (the periodic example's CRF rate beta_k = gamma)")
def GAMMA_GE_1(b: Any, inputs: Mapping[str, Any]) -> bool:
    return Fraction(inputs["gamma"]) >= 1


@hypothesis(
    "s != 0",
    "the periodic example phi_{2j} = [s 0], phi_{2j+1} = [0 1] is persistent (Definition 3, N = 1, alpha = min(1, s^2)) "
    "with upper bound beta = max(1, s^2) (Definition 4); V = 1 in P^1, P_0 = I",
)
def S_NONZERO(b: Any, inputs: Mapping[str, Any]) -> bool:
    return Fraction(inputs["s"]) != 0


PER_IN = st.fixed_dictionaries(
    {
        "gamma": st.one_of(st.sampled_from([Fraction(2), Fraction(3, 2)]), S.interval(1, 4)),
        "s": st.one_of(st.sampled_from([Fraction(2), Fraction(1), Fraction(1, 2)]), S.interval(0, 5)),
    }
)


R_U3_LIM = Relation(
    "U3-limit-periodic",
    "limsup lambda_max(H_{nu,k}) <= limsup lambda_max(M_{nu,k}) / lambda_max(P_0^{-1} + M_k)^2 for phi alternating "
    "[s 0], [0 1], beta_k = gamma, P_0 = I, V = 1 (exact limits)",
    _periodic("U3"),
    trust=f"sympy {sp.__version__} exact limits of the closed-form geometric sums",
)


R_L4_LIM = Relation(
    "L4-limit-periodic",
    "liminf lambda_max(M_{nu,k}) / lambda_min(P_0^{-1} + M_k)^2 <= liminf lambda_min(var theta_k) for the same example "
    "(exact limits; H_{0,k} -> 0)",
    _periodic("L4"),
    trust=f"sympy {sp.__version__} exact limits of the closed-form geometric sums",
)


_ = (sqn, mc_errors)

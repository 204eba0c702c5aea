"""Chapter 4, section 4.5.2: Definition 4, Lemma 2 (4.18) with its proof, Theorem 5 (4.19) with its
constant M and proof chain, Corollary 4.1 (4.20) for gamma = 1 and gamma > 1 with its proof, and the
remarks that follow.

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
from theorems.engine.claims import Measure, Relation
from theorems.engine.fuzz import fuzz
from theorems.maths import sequences as SQ
from theorems.maths.limits import limit_relation, prove_limit
from theorems.maths.rates import fit_geometric, fit_power, rate_evidence
from theorems.maths.spectra import is_psd, lam_max, lam_min, qmat
from theorems.maths.symbolic import Statement
from theorems.thesis.common.checks import prove_and_fuzz, rel
from theorems.thesis.common.declare import declare, instance, reduction
from theorems.thesis.common.problems import (
    ARB_FUZZ,
    EXACT_FUZZ,
    Q,
    doc,
    eye,
    fl,
    fq,
    guarded,
    outer,
    problem,
    problems,
    rho_at,
    rho_seq,
    s_l,
    sqn,
    worst,
    xi,
)
from theorems.thesis.vrf_convergence import M_sum, given_data, vrf_errors

SEC = {"chapter": 4, "section": "4.5.2"}


# ---- Lemma 2 ----------------------------------------------------------------------------------------------------------
def _ell(a: list[Any], j: int, N: int) -> Any:
    """l_j = sum_{i=0}^j a_{i(N+1)} (0 for j = -1)."""
    return sum((a[i * (N + 1)] for i in range(j + 1)), Q(0))


def _r(a: list[Any], j: int, N: int) -> Any:
    """r_j = sum_{i=0}^j a_{i(N+1)+N}."""
    return sum((a[i * (N + 1) + N] for i in range(j + 1)), Q(0))


def _lemma2_inputs(pr: Any, inputs: Mapping[str, Any]) -> tuple[list[Any], list[Any], Any, int]:
    from theorems.maths.sequences import pe_upper_bound_holds

    a = [fq(v) for v in inputs["a"]]
    if any(x < 0 for x in a) or any(a[i + 1] < a[i] for i in range(len(a) - 1)):
        raise _Out("(a_i) nondecreasing and nonnegative")
    bu = fq(inputs["beta_up"])
    if not pe_upper_bound_holds(inputs["phis"], pr.N, Fraction(int(bu.p), int(bu.q))):
        raise _Out("(4.17) beta is an upper bound of the window sums")
    Ss = [outer(ph) for ph in pr.phis]
    kmax = pr.K - 1 - pr.N  # every window the bound touches lies inside the data
    if kmax < 0:
        raise _Out("data longer than one window")
    return a, Ss, bu, kmax


class _Out(Exception):
    pass


def _lemma2(which: str):
    @guarded
    def fn(b: Any, inputs: Mapping[str, Any]) -> Measure:
        pr = problem(inputs, need_pd=False, persistent=True)
        try:
            a, Ss, bu, kmax = _lemma2_inputs(pr, inputs)
        except _Out as exc:
            return Measure(outside=str(exc))
        n, N = pr.n, pr.N
        I = eye(n)
        Sum = flint.fmpq_mat(n, n)
        worst_k, ok_all = None, True
        slack = float("inf")
        for k in range(kmax + 1):
            Sum = Sum + Ss[k] * a[k]
            x = xi(k, N)
            if which == "lower":
                B = Sum - I * (pr.alpha * _ell(a, x - 1, N))
            elif which == "upper":
                B = I * (bu * _r(a, x, N)) - Sum
            elif which == "lower-one-more-window":
                B = Sum - I * (pr.alpha * _ell(a, x, N))
            else:  # "upper-one-less"
                B = I * (bu * _r(a, x - 1, N)) - Sum
            ok = is_psd(B)
            ev = float(np.linalg.eigvalsh(_fl(B))[0])
            if not ok:
                ok_all, worst_k = False, k
                break
            slack = min(slack, max(ev, 0.0))
        if not ok_all:
            return Measure(margin=Q(-1), test=">=0", quantities={"failing k": worst_k})
        return Measure(
            margin=flint.fmpq(Fraction(slack).numerator, Fraction(slack).denominator),
            test=">=0",
            quantities={"k range": f"0..{kmax}"},
        )

    return fn


def _fl(B: flint.fmpq_mat) -> np.ndarray:
    return np.array([[fl(B[i, j]) for j in range(B.ncols())] for i in range(B.nrows())])


def _l2_inputs() -> Any:
    @st.composite
    def build(draw: Any) -> dict[str, Any]:
        reg = draw(SQ.regressor_sequences((1, 3), (1, 2), length=(2, 14), window=(0, 3)))
        K, N = len(reg["phis"]), reg["N"]
        W = SQ.window_sums(reg["phis"], N)
        lmax = max((float(np.linalg.eigvalsh(0.5 * (w + w.T))[-1]) for w in W), default=1.0)
        up = Fraction(lmax) * (1 + Fraction(1, 2**30)) * draw(st.sampled_from([Fraction(1), Fraction(2), Fraction(10)]))
        kind = draw(st.sampled_from(["rho", "increments"]))
        if kind == "rho":
            rates = draw(SQ.forgetting_rates(K + N + 1))
            a = [float(x) for x in rho_seq(rates)]
            a = [Fraction(x) for x in a]
        else:
            inc = draw(
                st.lists(st.one_of(st.just(Fraction(0)), S.positive(-3, 3)), min_size=K + N + 1, max_size=K + N + 1)
            )
            a, t = [], Fraction(0)
            for v in inc:
                t += v
                a.append(t)
        return {"phis": reg["phis"], "N": N, "alpha": reg["alpha"], "beta_up": up, "a": a, "theta0": [0] * reg["n"]}

    return build()


L2_IN = _l2_inputs()
R_L2 = {
    w: Relation(f"4.18-{w}", t, _lemma2(w), trust="exact Loewner order (rational arithmetic)")
    for w, t in (
        ("lower", "alpha l_{xi(k,N)-1} I <= sum_{i=0}^k a_i S_i  (4.18)"),
        ("upper", "sum_{i=0}^k a_i S_i <= beta r_{xi(k,N)} I  (4.18)"),
        ("lower-one-more-window", "alpha l_{xi(k,N)} I <= sum_{i=0}^k a_i S_i (one window more than printed)"),
        ("upper-one-less", "sum_{i=0}^k a_i S_i <= beta r_{xi(k,N)-1} I (one window less than printed)"),
    )
}


def _negate(r: Relation, name: str, text: str) -> Relation:
    def fn(b: Any, inputs: Mapping[str, Any]) -> Measure:
        m = r(b, inputs)
        if m.outside:
            return m
        return Measure(margin=-m.margin if not m.margin >= 0 else Q(-1), test=">0", quantities=m.quantities)

    return Relation(name, text, fn, trust=r.trust)


R_L2_ALT = [
    _negate(
        R_L2["lower-one-more-window"],
        "4.18-lower-index-is-tight",
        "alpha l_{xi(k,N)} I <= sum a_i S_i fails for some k",
    ),
    _negate(
        R_L2["upper-one-less"], "4.18-upper-index-is-tight", "sum a_i S_i <= beta r_{xi(k,N)-1} I fails for some k"
    ),
]
# phi cycles e_1, e_2 (n = 2, N = 1, alpha = 1, beta = 1), a_i = 1: at k = N + 1 = 2 there is one full window
# plus one term, so l_{xi} (two windows) is too much and r_{xi-1} (one window) too little.
ALT_GIVEN = {
    "phis": [[[1, 0]], [[0, 1]], [[1, 0]], [[0, 1]], [[1, 0]], [[0, 1]]],
    "N": 1,
    "alpha": 1,
    "beta_up": 1,
    "a": [1] * 8,
    "theta0": [0, 0],
}


def _l2_extra(ctx: Any):
    from theorems.thesis.common.checks import given

    for r in R_L2_ALT:
        yield instance(given(ctx, r, ALT_GIVEN, what="phi cycling e_1, e_2, N = 1, alpha = beta = 1, a_i = 1"))


declare(
    "ch4.rate.lemma2",
    **SEC,
    label="Lemma 2",
    equations=("(4.16)", "(4.17)", "(4.18)"),
    kind="lemma",
    form="inequality",
    statement="Let (S_i) in N^n be persistent with window N, lower bound alpha and upper bound beta, and (a_i) a "
    "nondecreasing sequence of nonnegative numbers. Then for all k >= 0, alpha l_{xi(k,N)-1} I_n <= sum_{i=0}^k a_i "
    "S_i <= beta r_{xi(k,N)} I_n (4.18), l_j = sum_{i=0}^j a_{i(N+1)}, r_j = sum_{i=0}^j a_{i(N+1)+N}.",
    reading="S_i = phi_i^T phi_i of finite data; k runs up to K - 1 - N so that every window the bounds involve "
    "lies in the data (beta is the upper bound (4.17) over those windows).",
    uses=("ch4.rate.lemma2.proof", "ch4.rate.definition4"),
    fuzzed=[(R_L2["lower"], L2_IN), (R_L2["upper"], L2_IN)],
    relations=R_L2_ALT,
    extra=_l2_extra,
    doc=doc(
        "Lemma 2 (4.18) and its indices.",
        "As printed.",
        "Both bounds in the exact Loewner order on fuzzed persistent data with a_i = rho_i of every forgetting "
        "kind or nondecreasing sums of increments (zeros included); one exact instance each showing that the "
        "printed indices are the tight ones (l_{xi} and r_{xi-1} fail).",
        EXACT_FUZZ,
        notes="l_{xi(k,N)-1} counts xi(k, N) windows; k + 1 terms hold floor((k+1)/(N+1)) full windows, so the "
        "lower bound could use floor((k+1)/(N+1)) windows; the printed count is valid and tight at k = "
        "xi (N + 1).",
    ),
)


def _l2_proof(which: str):
    @guarded
    def fn(b: Any, inputs: Mapping[str, Any]) -> Measure:
        pr = problem(inputs, need_pd=False, persistent=True)
        try:
            a, Ss, bu, kmax = _lemma2_inputs(pr, inputs)
        except _Out as exc:
            return Measure(outside=str(exc))
        n, N = pr.n, pr.N
        I = eye(n)
        bad = []
        for j in range(pr.K - N):
            W = flint.fmpq_mat(n, n)
            aW = flint.fmpq_mat(n, n)
            for i in range(N + 1):
                W = W + Ss[i + j]
                aW = aW + Ss[i + j] * a[i + j]
            if which == "monotone":
                ok = all(a[i + j] <= a[N + j] and a[j] <= a[i + j] for i in range(N + 1))
            elif which == "lower-window":  # alpha a_j I <= a_j sum S <= sum a_{i+j} S_{i+j}
                ok = is_psd(W * a[j] - I * (pr.alpha * a[j])) and is_psd(aW - W * a[j])
            else:  # "upper-window": sum a_{i+j} S_{i+j} <= a_{N+j} sum S <= a_{N+j} beta I
                ok = is_psd(W * a[N + j] - aW) and is_psd(I * (a[N + j] * bu) - W * a[N + j])
            if not ok:
                bad.append(j)
        for k in range(kmax + 1):
            x = xi(k, N)
            Sum = flint.fmpq_mat(n, n)
            for i in range(k + 1):
                Sum = Sum + Ss[i] * a[i]
            blocks = flint.fmpq_mat(n, n)
            for q in range(x):
                for i in range(N + 1):
                    blocks = blocks + Ss[i + q * (N + 1)] * a[i + q * (N + 1)]
            if which == "lower-window":  # alpha l_{xi-1} I <= sum_q sum_i a S <= sum_{i<=k} a_i S_i
                ok = is_psd(blocks - I * (pr.alpha * _ell(a, x - 1, N))) and is_psd(Sum - blocks)
            elif which == "upper-window":  # sum_{i<=k} a_i S_i <= sum_q a_{q(N+1)+N} beta I + a_k beta I <= beta r_xi I
                mid = sum((a[q * (N + 1) + N] for q in range(x)), Q(0)) * bu + a[k] * bu
                ok = is_psd(I * mid - Sum) and mid <= bu * _r(a, x, N)
            else:
                ok = True
            if not ok:
                bad.append(("k", k))
        return Measure(margin=Q(-1 if bad else 1), test=">=0", quantities={"failing": str(bad[:3])})

    return fn


R_L2P = [
    Relation(
        "lemma2-proof.monotone",
        "for all j >= 0 and i in {0..N}: a_{i+j} <= a_{N+j} and a_j <= a_{i+j}",
        _l2_proof("monotone"),
        trust="exact rational arithmetic",
    ),
    Relation(
        "lemma2-proof.lower",
        "alpha a_j I <= a_j sum_{i=0}^N S_{i+j} <= sum_{i=0}^N a_{i+j} S_{i+j}, thus alpha l_{xi-1} I <= "
        "sum_{q=0}^{xi-1} sum_{i=0}^N a_{i+q(N+1)} S_{i+q(N+1)} <= sum_{i=0}^k a_i S_i",
        _l2_proof("lower-window"),
        trust="exact Loewner order",
    ),
    Relation(
        "lemma2-proof.upper",
        "sum_{i=0}^N a_{i+j} S_{i+j} <= a_{N+j} sum S_{i+j} <= a_{N+j} beta I, and sum_{i=0}^k a_i S_i <= "
        "sum_{q=0}^{xi-1} a_{q(N+1)+N} beta I + a_k beta I <= beta r_{xi} I",
        _l2_proof("upper-window"),
        trust="exact Loewner order",
    ),
]
declare(
    "ch4.rate.lemma2.proof",
    **SEC,
    label="Lemma 2 (proof)",
    equations=("(4.16)", "(4.17)", "(4.18)"),
    kind="proof step",
    form="inequality",
    statement="Since (a_i) is nondecreasing, a_{i+j} <= a_{N+j} and a_j <= a_{i+j}. From (4.16) and (4.17), alpha a_j "
    "I <= a_j sum S_{i+j} <= sum a_{i+j} S_{i+j}, thus alpha l_{xi-1} I <= sum_{q=0}^{xi-1} sum_{i=0}^N a_{i+q(N+1)} "
    "S_{i+q(N+1)} <= sum_{i=0}^k a_i S_i. Similarly sum a_{i+j} S_{i+j} <= a_{N+j} sum S_{i+j} <= a_{N+j} beta I, and "
    "thus sum_{i=0}^k a_i S_i <= sum_{q=0}^{xi-1} a_{q(N+1)+N} beta I + a_k beta I <= beta r_{xi} I.",
    fuzzed=[(r, L2_IN) for r in R_L2P],
    doc=doc("The displays of the proof of Lemma 2.", "As printed.", "Each display, exactly.", EXACT_FUZZ),
)


# ---- Theorem 5 -------------------------------------------------------------------------------------------------------
PE = problems(n=(1, 3), p=(1, 2), length=(2, 10), window=(0, 3), ys=False, theta=True, betas="any")


@guarded
def _thm5(b: Any, inputs: Mapping[str, Any]) -> Measure:
    pr = problem(inputs, noise_free=True, persistent=True, beta_ge_1=True)
    rho = rho_seq(pr.betas)
    errs, _ = vrf_errors(pr)
    M2 = sqn(pr.P0inv * errs[0]) / (pr.alpha * pr.alpha)  # M = ||P_0^{-1} theta~_0|| / alpha, squared
    items = []
    for k, e in enumerate(errs):
        x = xi(k, pr.N)
        if x < 1:
            continue  # the bound is M / 0 = oo for k < N + 1 (K = N + 1 in the O-statement)
        sl = s_l(x, rho, pr.N)
        rhs = M2 / (sl * sl)
        lhs = sqn(e)
        items.append((rhs - lhs, lhs, rhs, {"k": k}))
    return worst(items)


R_T5 = Relation(
    "4.19-with-M",
    "for k >= N + 1: ||theta~_k||^2 <= M^2 / (sum_{i=0}^{xi(k,N)-1} rho_{i(N+1)})^2, M = ||P_0^{-1} theta~_0|| / alpha",
    _thm5,
    trust="exact rational arithmetic",
)
declare(
    "ch4.rate.thm5",
    **SEC,
    label="Theorem 5",
    equations=("(4.19)",),
    kind="theorem",
    form="asymptotic",
    statement="Under the assumptions and notation of Theorem 4, ||theta~_k|| ~ O(1 / sum_{i=0}^{xi(k,N)-1} "
    "rho_{i(N+1)}) (4.19) [proof: with M = ||P_0^{-1} theta~_0|| / alpha].",
    reading="O(.) as defined in section 4.2 (exists M, K with a_k <= M b_k for k >= K), checked with the printed "
    "M and K = N + 1 (the bound is infinite before).",
    uses=("ch4.convergence.thm4", "ch4.rate.lemma2", "ch4.rate.thm5.proof.lemma2-bound", "ch4.rate.thm5.proof.chain"),
    fuzzed=[(R_T5, PE)],
    given=[
        (R_T5, given_data(60, "crf"), "the given cyclic sequence, beta_k = 2, 60 steps"),
        (R_T5, given_data(60, "rls"), "the given cyclic sequence, beta_k = 1, 60 steps"),
    ],
    doc=doc(
        "Theorem 5 (4.19) with its constant M.",
        "As printed.",
        "The finite-k inequality with the printed M for every k >= N + 1, exactly, on fuzzed persistent data "
        "(beta_k >= 1 of every kind) and on the given cyclic sequence over 60 steps.",
        EXACT_FUZZ,
        notes="The printed M works although the printed chain has a false link (ch4.rate.thm5.proof.chain): the "
        "corrected chain gives ||theta~_k|| <= ||P_0^{-1} theta~_0|| / (lambda_min(P_0^{-1}) + alpha s_l) <= M / s_l.",
    ),
)


def _lemma2_bound(printed: bool):
    @guarded
    def fn(b: Any, inputs: Mapping[str, Any]) -> Measure:
        pr = problem(inputs, noise_free=True, persistent=True, beta_ge_1=True)
        rho = rho_seq(pr.betas)
        lmin0 = lam_min(pr.P0inv)
        items = []
        for k in range(pr.K):
            if printed:  # sum_{i=0}^k rho_i phi_k^T phi_k, as printed
                Mk = outer(pr.phis[k]) * sum((rho[i] for i in range(k + 1)), Q(0))
            else:
                Mk = M_sum(pr, rho, k)
            lhs = lmin0 + pr.alpha * s_l(xi(k, pr.N), rho, pr.N)
            rhs = lam_min(pr.P0inv + Mk)
            items.append((rhs - lhs, lhs, rhs, {"k": k}))
        return worst(items)

    return fn


R_LB = Relation(
    "lemma2-bound-as-printed",
    "lambda_min(P_0^{-1}) + alpha sum_{i<xi(k,N)} rho_{i(N+1)} <= lambda_min(P_0^{-1} + sum_{i=0}^k rho_i phi_k^T phi_k)",
    _lemma2_bound(True),
)
R_LBC = Relation(
    "lemma2-bound-phi_i",
    "lambda_min(P_0^{-1}) + alpha sum_{i<xi(k,N)} rho_{i(N+1)} <= lambda_min(P_0^{-1} + sum_{i=0}^k rho_i phi_i^T phi_i)",
    _lemma2_bound(False),
)
declare(
    "ch4.rate.thm5.proof.lemma2-bound",
    **SEC,
    label="Theorem 5 (proof)",
    equations=("(4.18)",),
    kind="proof step",
    form="inequality",
    statement="From Lemma 2, for all k >= 0, lambda_min(P_0^{-1}) + alpha sum_{i=0}^{xi(k,N)-1} rho_{i(N+1)} <= "
    "lambda_min(P_0^{-1} + sum_{i=0}^k rho_i phi_k^T phi_k).",
    uses=("ch4.rate.lemma2",),
    fuzzed=[(R_LB, PE)],
    doc=doc(
        "The Lemma-2 bound in the proof of Theorem 5.",
        "As printed: phi_k inside the sum over i.",
        "Arb eigenvalues of exact matrices on fuzzed persistent data.",
        ARB_FUZZ,
        notes="With phi_k the sum is (sum_i rho_i) phi_k^T phi_k, of rank p: for p < n its lambda_min does not grow. "
        "The index must be phi_i (then it is Lemma 2 with a_i = rho_i and Weyl's inequality).",
    ),
)
declare(
    "ch4.rate.thm5.proof.lemma2-bound.corrected",
    **SEC,
    label="Theorem 5 (proof)",
    equations=("(4.18)",),
    kind="proof step",
    form="inequality",
    statement="Corrected: lambda_min(P_0^{-1}) + alpha sum_{i=0}^{xi(k,N)-1} rho_{i(N+1)} <= lambda_min(P_0^{-1} + "
    "sum_{i=0}^k rho_i phi_i^T phi_i).",
    corrects="ch4.rate.thm5.proof.lemma2-bound",
    fuzzed=[(R_LBC, PE)],
    doc=doc("The bound with phi_i.", "As stated.", "Fuzzed.", ARB_FUZZ),
)


def _t5chain(link: str):
    @guarded
    def fn(b: Any, inputs: Mapping[str, Any]) -> Measure:
        pr = problem(inputs, noise_free=True, persistent=True, beta_ge_1=True)
        rho = rho_seq(pr.betas)
        errs, Ps = vrf_errors(pr)
        c = sqn(pr.P0inv * errs[0])  # ||P_0^{-1} theta~_0||^2
        lmin0 = lam_min(pr.P0inv)
        items = []
        for k in range(1, pr.K + 1):
            sl = s_l(xi(k, pr.N), rho, pr.N)
            den = lmin0 + pr.alpha * sl  # lambda_min(P_0^{-1}) (1 + alpha/lambda_min(P_0^{-1}) sum) = ...
            lminPk = lam_min(Ps[k].inv())
            if link == "link1":  # ||theta~_k|| <= ||P_k|| ||P_0^{-1} theta~_0||   (squares)
                lhs, rhs = sqn(errs[k]), lam_max(Ps[k]) ** 2 * c
            elif link == "link2":  # ||P_k|| ||.|| <= ||.|| / lambda_min(P_k^{-1})
                lhs, rhs = lam_max(Ps[k]) ** 2 * c, c / lminPk**2
            elif link == "link3-le":  # ||.|| / lambda_min(P_k^{-1}) <= ||.|| / (lambda_min(P_0^{-1}) + alpha s_l)
                lhs, rhs = c / lminPk**2, c / den**2
            elif link == "link3-eq":
                lhs, rhs = c / lminPk**2, c / den**2
                items.append((-abs(lhs - rhs) if not lhs == rhs else Q(0), lhs, rhs, {"k": k}))
                continue
            elif link == "link4":  # ||.|| / (lambda_min(P_0^{-1}) + alpha s_l) <= M / s_l
                if xi(k, pr.N) < 1:
                    continue
                lhs, rhs = c / den**2, c / (pr.alpha * sl) ** 2
            elif link == "c1":  # ||theta~_k|| <= ||P_0^{-1} theta~_0|| / lambda_min(P_0^{-1} + M_{k-1})
                lhs, rhs = sqn(errs[k]), c / lam_min(pr.P0inv + M_sum(pr, rho, k - 1)) ** 2
            else:  # "c2": lambda_min(P_0^{-1} + M_{k-1}) >= lambda_min(P_0^{-1}) + alpha s_{l,xi(k,N)}
                lhs, rhs = den, lam_min(pr.P0inv + M_sum(pr, rho, k - 1))
            items.append((rhs - lhs, lhs, rhs, {"k": k}))
        return worst(items)

    return fn


R_T5C = {
    k: Relation(f"thm5-chain.{k}", t, _t5chain(k))
    for k, t in (
        ("link1", "||theta~_k|| <= ||P_k|| ||P_0^{-1} theta~_0||"),
        ("link2", "||P_k|| ||P_0^{-1} theta~_0|| <= ||P_0^{-1} theta~_0|| / lambda_min(P_k^{-1})"),
        (
            "link3-eq",
            "||P_0^{-1} theta~_0|| / lambda_min(P_k^{-1}) = ||P_0^{-1} theta~_0|| / lambda_min(P_0^{-1}) (1 + alpha / "
            "lambda_min(P_0^{-1}) sum_{i<xi(k,N)} rho_{i(N+1)})^{-1} (as printed, '=')",
        ),
        ("link3-le", "the same read as '<='"),
        ("link4", "... <= M (sum_{i<xi(k,N)} rho_{i(N+1)})^{-1}, M = ||P_0^{-1} theta~_0|| / alpha (xi >= 1)"),
        ("c1", "||theta~_k|| <= ||P_0^{-1} theta~_0|| / lambda_min(P_0^{-1} + sum_{i<k} rho_i phi_i^T phi_i)"),
        ("c2", "lambda_min(P_0^{-1} + sum_{i<k} rho_i phi_i^T phi_i) >= lambda_min(P_0^{-1}) + alpha s_{l,xi(k,N)}"),
    )
}
declare(
    "ch4.rate.thm5.proof.chain",
    **SEC,
    label="Theorem 5 (proof)",
    equations=("(4.19)",),
    kind="proof step",
    form="inequality",
    statement="||theta~_k|| <= ||P_k|| ||P_0^{-1} theta~_0|| <= ||P_0^{-1} theta~_0|| / lambda_min ||P_k^{-1}|| = "
    "(||P_0^{-1} theta~_0|| / lambda_min(P_0^{-1})) (1 + (alpha / lambda_min(P_0^{-1})) sum_{i=0}^{xi(k,N)-1} "
    "rho_{i(N+1)})^{-1} <= M (sum_{i=0}^{xi(k,N)-1} rho_{i(N+1)})^{-1}.",
    reading="'lambda_min ||P_k^{-1}||' is read as lambda_min(P_k^{-1}).",
    uses=("ch4.rate.thm5.proof.lemma2-bound",),
    fuzzed=[(R_T5C[k], PE) for k in ("link1", "link2", "link3-eq", "link3-le", "link4")],
    given=[
        (
            R_T5C["link3-le"],
            {"P0": [[1]], "theta0": [0], "theta": [1], "phis": [[[1]], [[1]]], "N": 0, "alpha": 1, "betas": [10, 10]},
            "n = p = 1, phi_k = 1, beta_k = 10, N = 0, alpha = 1, theta~_0 = -1",
        )
    ],
    given_is_instance=False,
    doc=doc(
        "The chain of the proof of Theorem 5, link by link.",
        "As printed (the third link as the equality printed and, weaker, as '<=').",
        "Each link on fuzzed persistent data, beta_k >= 1 of every kind; Arb eigenvalues of exact matrices.",
        ARB_FUZZ,
        notes="lambda_min(P_k^{-1}) = lambda_min(P_0^{-1} + M_{k-1}) / rho_{k-1}: with forgetting P_k does not "
        "shrink, so the third link fails even as '<='.  The first link silently drops 1/rho_{k-1} "
        "(theta~_k = rho_{k-1}^{-1} P_k P_0^{-1} theta~_0); keeping it, the chain closes: see the corrected form.",
    ),
)
declare(
    "ch4.rate.thm5.proof.chain.corrected",
    **SEC,
    label="Theorem 5 (proof)",
    equations=("(4.19)",),
    kind="proof step",
    form="inequality",
    statement="Corrected: ||theta~_k|| <= ||(P_0^{-1} + sum_{i<k} rho_i phi_i^T phi_i)^{-1}|| ||P_0^{-1} theta~_0|| "
    "= ||P_0^{-1} theta~_0|| / lambda_min(P_0^{-1} + sum_{i<k} rho_i phi_i^T phi_i) <= ||P_0^{-1} theta~_0|| / "
    "(lambda_min(P_0^{-1}) + alpha s_{l,xi(k,N)}) <= M / s_{l,xi(k,N)}.",
    corrects="ch4.rate.thm5.proof.chain",
    fuzzed=[(R_T5C[k], PE) for k in ("c1", "c2", "link4")],
    doc=doc("The chain with 1/rho_{k-1} kept.", "As stated.", "Each link, fuzzed.", ARB_FUZZ),
)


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
PE1 = problems(n=(1, 3), p=(1, 2), length=(2, 10), window=(0, 3), ys=False, theta=True, betas="one")
PEG = problems(n=(1, 3), p=(1, 2), length=(2, 10), window=(0, 3), ys=False, theta=True, betas="constant")
PEG2 = problems(n=(1, 2), p=(1, 2), length=(2, 10), window=(0, 3), ys=False, theta=True, betas="huge")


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


def _cor41_extra(ctx: Any):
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


declare(
    "ch4.rate.cor41",
    **SEC,
    label="Corollary 4.1 (rate)",
    equations=("(4.20)",),
    kind="corollary",
    form="asymptotic",
    statement="Under the assumptions of Theorem 4, assume beta_k = gamma in [1, oo). Then ||theta~_k|| ~ O(1/xi(k, N)) "
    "for gamma = 1 and O(gamma^{-(N+1) xi(k,N)}) for gamma > 1 (4.20).",
    reading="O(.) with the constants of the proof: M for gamma = 1, M_0 gamma^N with K = N + 1 for gamma > 1.",
    uses=("ch4.rate.thm5", "ch4.rate.cor41.proof"),
    fuzzed=[(R_C1, PE1), (R_C2, PEG), (R_C2, PEG2)],
    extra=_cor41_extra,
    doc=doc(
        "Corollary 4.1 (4.20): the rates of RLS and CRF.",
        "As printed.",
        "(a) the finite-k bounds with the proof's constants, exactly (gamma rational up to 10, and 100, 1000); "
        "(b) the rates fitted over long float64 runs on the given cyclic sequence with 95% t intervals: slope -1 in "
        "log xi (gamma = 1) and -(N+1) log gamma per unit xi (gamma = 1.05).",
        EXACT_FUZZ + "; least-squares rate fits",
        notes="The chapter prints two results labelled 'Corollary 4.1'; this one is the rate corollary of section "
        "4.5.2.  The proof writes 'for all k >= K' before K is defined (K_0 is meant).",
    ),
)

# proof of Corollary 4.1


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
        "N": st.integers(0, 6),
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


def _cor_proof_extra(ctx: Any):
    # sympy: rho_m = prod_{i=0}^m gamma = gamma^{m+1}; the geometric sum in closed form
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


declare(
    "ch4.rate.cor41.proof",
    **SEC,
    label="Corollary 4.1 (rate, proof)",
    equations=("(4.20)",),
    kind="proof step",
    form="inequality",
    statement="Since rho_{k(N+1)} = gamma^{k(N+1)+1}, for all k >= K: ||theta~_k|| <= M_0 / sum_{i=0}^{xi-1} "
    "gamma^{i(N+1)+1} = (M_0/gamma)(gamma^{N+1} - 1)/(gamma^{(N+1) xi} - 1) = ... <= M / gamma^{(N+1) xi}, with "
    "M = M_0 gamma^N and K = max(K_0, N + 1).",
    fuzzed=[(R_RHO, G_IN), (R_GEO, G_IN), (R_LAST, G_IN)],
    extra=_cor_proof_extra,
    doc=doc(
        "The proof of Corollary 4.1 for gamma > 1.",
        "As printed.",
        "Exact on fuzzed gamma (1 + 2^-40 to 1000), N, xi; sympy for the product and the geometric sum; z3 for the "
        "last inequality with gamma^N and gamma^{(N+1) xi} as variables (the step needs xi >= 1, i.e. k >= N + 1).",
        "exact rationals; sympy; z3",
    ),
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
declare(
    "ch4.rate.remark-faster",
    **SEC,
    label="remark after Corollary 4.1",
    equations=("(4.19)",),
    kind="remark",
    form="inequality",
    statement="Since generally, for all k >= 0, beta_k >= 1, it follows that 1/sum_{i=0}^{xi(k,N)-1} rho_{i(N+1)} <= "
    "1/xi(k, N).",
    fuzzed=[(R_XI, problems(n=(1, 1), p=(1, 1), length=(2, 16), window=(0, 4), betas="any"))],
    doc=doc("The bound of (4.19) is below RLS's.", "As printed (xi >= 1).", "Exact, fuzzed.", EXACT_FUZZ),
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
    {"R": st.one_of(st.just(Fraction(2)), S.interval(1, 20)), "N": st.integers(0, 3), "gamma": S.interval(1, 5)}
)
declare(
    "ch4.rate.remark-faster-rate",
    **SEC,
    label="remark after Corollary 4.1",
    equations=("(4.19)", "(4.20)"),
    kind="remark",
    form="asymptotic",
    statement="Thus, this analysis suggests that, in the case where beta_k > 1 for an infinite set of indices, the "
    "asymptotic convergence rate of VRF is faster than the asymptotic convergence rate of RLS without forgetting.",
    reading="'Faster asymptotic rate' read as: the bound of (4.19) is o(1/xi(k, N)), i.e. xi / sum_{i<xi} "
    "rho_{i(N+1)} -> 0 (a constant factor is not a faster rate).",
    fuzzed=[(R_FAST, FAM_IN, {"examples": 6})],
    doc=doc(
        "Does beta_k > 1 infinitely often give a faster rate?",
        "As read above.",
        "The exact limit of xi / sum rho (sympy summation and limit) on a family with beta_k > 1 for every k and a "
        "convergent product.",
        "sympy exact limits",
        notes="With a convergent product (rho_k -> R) the ratio tends to 1/R > 0: the bound is R times smaller "
        "than RLS's but decays at the same rate 1/xi.  A faster rate needs rho_k -> oo (divergent product).",
    ),
)
declare(
    "ch4.rate.remark-faster-rate.corrected",
    **SEC,
    label="remark after Corollary 4.1",
    equations=("(4.19)", "(4.20)"),
    kind="remark",
    form="asymptotic",
    statement="Corrected: if prod beta_k = oo (rho_k -> oo), the bound of (4.19) is o(1/xi(k, N)); with a convergent "
    "product it is only smaller by the factor 1/prod beta_k.",
    corrects="ch4.rate.remark-faster-rate",
    fuzzed=[(R_FAST_C[f], FAM_IN, {"examples": 4}) for f in ("harmonic", "constant")],
    doc=doc(
        "The rate gain needs a divergent product.",
        "As stated.",
        "Exact limits for beta_k = 1 + 1/k and constant gamma > 1.",
        "sympy exact limits",
    ),
)

_ = (prove_limit, qmat, fl, rho_at, fuzz)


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
declare(
    "ch4.rate.definition4",
    **SEC,
    label="Definition 4",
    equations=("(4.16)", "(4.17)"),
    kind="definition",
    form="well-formed",
    statement="Let (S_i) in N^n be persistent with lower bound alpha and window N. Then the upper bound beta in "
    "(0, oo) or beta = oo of (S_i) is beta = sup_j lambda_max(sum_{i=0}^N S_{i+j}) (4.17).",
    fuzzed=[(R_D4, problems(n=(1, 3), p=(1, 2), length=(1, 12), window=(0, 4), ys=False))],
    doc=doc(
        "Definition 4: the upper bound is positive.",
        "As printed.",
        "On fuzzed persistent data, every window's lambda_max is at least alpha (Arb eigenvalues of exact matrices).",
        ARB_FUZZ,
    ),
)

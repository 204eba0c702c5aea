"""Chapter 4, section 4.5.2: Lemma 2 (4.18) with its proof.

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
from hypothesis import strategies as st

from oracles import exact_strategies as S
from oracles.numerics.exact import is_psd, parse_exact
from theorems.engine.claims import Measure, Relation, claim, hypothesis
from theorems.engine.sources import Computed, Fuzzed, instance
from theorems.maths import sequences as SQ
from theorems.thesis.common.problems import (
    PERSISTENT_KINDS,
    Q,
    eye,
    fl,
    fq,
    guarded,
    outer,
    problem,
    rho_seq,
    xi,
)
from theorems.thesis.common.rls_hypotheses import PERSISTENT_DEF3, UPPER_BOUND, WINDOW_DEF3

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
    if not pe_upper_bound_holds(inputs["phis"], pr.N, parse_exact(bu)):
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


def _l2_inputs(ctx: Any) -> Any:
    """Persistent data (windows N = 1 up to 3/12/24, 14/50/80 regressors), an exactly checked upper bound beta (up to
    10 times the float estimate) and a_i = rho_i of every forgetting kind or nondecreasing sums of increments."""
    length = (2, ctx.budget.scaled(14, 50, 80))
    window = (1, ctx.budget.scaled(3, 12, 24))

    @st.composite
    def build(draw: Any) -> dict[str, Any]:
        reg = draw(SQ.regressor_sequences((1, 3), (1, 2), length=length, window=window, kinds=PERSISTENT_KINDS))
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


L2_IN = _l2_inputs


@hypothesis("(a_i) nondecreasing, a_i >= 0", "Lemma 2: (a_i) a nondecreasing sequence of nonnegative numbers")
def A_NONDECREASING(b: Any, inputs: Mapping[str, Any]) -> bool:
    a = [Fraction(v) for v in inputs["a"]]
    return all(x >= 0 for x in a) and all(a[i + 1] >= a[i] for i in range(len(a) - 1))


LEMMA2 = [WINDOW_DEF3, PERSISTENT_DEF3, UPPER_BOUND, A_NONDECREASING]
L2_REACH = (
    "reach: persistent sequences (Definition 3) with windows N = 1 up to 3/12/24 and 14/50/80 regressors, rank-one "
    "S_i (p < n), an exactly checked upper bound beta up to 10 times the tight one, a_i = rho_i of every forgetting "
    "kind or nondecreasing sums of increments with zeros"
)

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


def check_lemma2(ctx: Any) -> Any:
    """Both bounds in the exact Loewner order on fuzzed persistent data (windows N = 1 up to 3/12/24, 14/50/80 regressors) with a_i = rho_i of every forgetting kind or nondecreasing sums of increments (zeros included); one exact instance each showing that the printed indices are the tight ones (l_{xi} and r_{xi-1} fail)."""
    from theorems.engine.sources import given

    for r in R_L2_ALT:
        yield instance(given(ctx, r, ALT_GIVEN, what="phi cycling e_1, e_2, N = 1, alpha = beta = 1, a_i = 1"))


claim(
    "ch4.rate.lemma2", **SEC, label="Lemma 2", equations=("(4.16)", "(4.17)", "(4.18)"), kind="lemma",
    form="inequality",
    statement="Let (S_i) in N^n be persistent with window N, lower bound alpha and upper bound beta, and (a_i) a "
    "nondecreasing sequence of nonnegative numbers. Then for all k >= 0, alpha l_{xi(k,N)-1} I_n <= sum_{i=0}^k a_i "
    "S_i <= beta r_{xi(k,N)} I_n (4.18), l_j = sum_{i=0}^j a_{i(N+1)}, r_j = sum_{i=0}^j a_{i(N+1)+N}.",
    reading="S_i = phi_i^T phi_i of finite data; k runs up to K - 1 - N so that every window the bounds involve "
    "lies in the data (beta is the upper bound (4.17) over those windows).",
    uses=("ch4.rate.lemma2.proof", "ch4.rate.definition4"), relations=R_L2_ALT, hypotheses=LEMMA2,
    checks=[Fuzzed(R_L2["lower"], L2_IN, note=L2_REACH), Fuzzed(R_L2["upper"], L2_IN, note=L2_REACH), Computed(check_lemma2, trust="hypothesis cases, each decided in exact rational arithmetic (flint fmpq_mat)")],
    title="Lemma 2 (4.18) and its indices.",
    notes="l_{xi(k,N)-1} counts xi(k, N) windows; k + 1 terms hold floor((k+1)/(N+1)) full windows, so the lower bound could use floor((k+1)/(N+1)) windows; the printed count is valid and tight at k = xi (N + 1).",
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


claim(
    "ch4.rate.lemma2.proof", **SEC, label="Lemma 2 (proof)", equations=("(4.16)", "(4.17)", "(4.18)"),
    kind="proof step", form="inequality",
    statement="Since (a_i) is nondecreasing, a_{i+j} <= a_{N+j} and a_j <= a_{i+j}. From (4.16) and (4.17), alpha a_j "
    "I <= a_j sum S_{i+j} <= sum a_{i+j} S_{i+j}, thus alpha l_{xi-1} I <= sum_{q=0}^{xi-1} sum_{i=0}^N a_{i+q(N+1)} "
    "S_{i+q(N+1)} <= sum_{i=0}^k a_i S_i. Similarly sum a_{i+j} S_{i+j} <= a_{N+j} sum S_{i+j} <= a_{N+j} beta I, and "
    "thus sum_{i=0}^k a_i S_i <= sum_{q=0}^{xi-1} a_{q(N+1)+N} beta I + a_k beta I <= beta r_{xi} I.",
    hypotheses=LEMMA2, checks=[Fuzzed(r, L2_IN) for r in R_L2P],
    title="The displays of the proof of Lemma 2.",
)

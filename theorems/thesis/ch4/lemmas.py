"""Chapter 4, section 4.8: Lemmas 3-7 ((4.30)-(4.34)).

Lemma 3 (affine images of Gaussians) and the multivariate part of Lemma 4 are sampled (seeded Monte
Carlo, family-wise confidence stated); the scalar part of Lemma 4 is decided with Arb's erf; Lemma 5
is decided termwise and, exactly, for periodic sequences (whose limsup/liminf are a max/min over the
period); Lemma 6 with exact Loewner order and Arb eigenvalues; Lemma 7 with sympy limits.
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
from oracles.numerics.exact import is_psd, lam, lam_max, lam_min, qmat, rmax, rmin
from oracles.numerics.exact import to_float as fl
from theorems.engine.claims import Measure, Relation, claim, hypothesis
from theorems.engine.fuzz import fuzz
from theorems.engine.sources import Computed, Fuzzed, reduction
from theorems.engine.stochastic import bonferroni, wilson, z_value
from theorems.maths import sequences as SQ
from theorems.maths.limits import limit_relation, prove_limit
from theorems.thesis.common.gaussian import MC_CONF, R_L4L, R_L4M, R_L4S, fl_matrix, lemma4_evidence, psd_matrices
from theorems.thesis.common.problems import eye, guarded, worst
from theorems.thesis.common.rls_hypotheses import on

SEC = {"chapter": 4, "section": "4.8"}


def _psd(M: Any, definite: bool = False) -> bool:
    A = qmat(M)
    return A == A.transpose() and is_psd(A) and (not definite or A.det() != 0)


@hypothesis("P in N^n", "Lemma 3: X ~ N(mu, P), P a covariance (positive semidefinite)")
def H_P_COV(b: Any, inputs: Mapping[str, Any]) -> bool:
    return _psd(inputs["P"])


@hypothesis("eps > 0", "Lemma 4 / (4.21): for all eps > 0")
def H_EPS(b: Any, inputs: Mapping[str, Any]) -> bool:
    return Fraction(inputs["eps"]) > 0


@hypothesis("Sigma_k in N^n", "Lemma 4: X_k ~ N(theta, Sigma_k), Sigma_k a covariance (s2 > 0 for n = 1)")
def H_SIGMA(b: Any, inputs: Mapping[str, Any]) -> bool:
    return _psd(inputs["Sigma"]) if "Sigma" in inputs else Fraction(inputs["s2"]) > 0


@hypothesis("A_k, B_k in N^n", "Lemma 5: (A_k), (B_k) in N^n")
def H_L5(b: Any, inputs: Mapping[str, Any]) -> bool:
    return all(_psd(M) for M in (*inputs["As"], *inputs["Bs"]))


@hypothesis("A in N^n", "Lemma 6: A in N^n (positive semidefinite)")
def H_A_N(b: Any, inputs: Mapping[str, Any]) -> bool:
    return _psd(inputs["A"])


@hypothesis("A in P^n", "Lemma 6, second part: now assume A in P^n")
def H_A_P(b: Any, inputs: Mapping[str, Any]) -> bool:
    return _psd(inputs["A"], definite=True)


@hypothesis("B in P^n", "Lemma 6: B in P^n (positive definite)")
def H_B_P(b: Any, inputs: Mapping[str, Any]) -> bool:
    return _psd(inputs["B"], definite=True) and qmat(inputs["B"]).nrows() == qmat(inputs["A"]).nrows()


@hypothesis("i in {1, ..., n}", "Lemma 6: for all i = 1, ..., n")
def H_INDEX(b: Any, inputs: Mapping[str, Any]) -> bool:
    i = Fraction(inputs["i"])
    return i.denominator == 1 and 1 <= i <= qmat(inputs["A"]).nrows()


@hypothesis("a >= 0, p >= 0", "Lemma 7: a in [0, oo), p >= 0")
def H_L7_AP(b: Any, inputs: Mapping[str, Any]) -> bool:
    return Fraction(inputs["a"]) >= 0 and Fraction(inputs["p"]) >= 0


@hypothesis(
    "b_k -> oo, c_k >= 0",
    "Lemma 7: (b_k), (c_k) in [0, oo) and lim b_k = oo (the family b_k = B k^s with B, s > 0; c_k = C_{k mod 2} k^r, "
    "C_0, C_1 >= 0)",
)
def H_L7_SEQ(b: Any, inputs: Mapping[str, Any]) -> bool:
    q = {k: Fraction(inputs[k]) for k in ("B", "s", "C0", "C1")}
    return q["B"] > 0 and q["s"] > 0 and q["C0"] >= 0 and q["C1"] >= 0


# ---- Lemma 3 -------------------------------------------------------------------------------------------------------
def _lemma3(b: Any, inputs: Mapping[str, Any]) -> Measure:
    A, bb, mu, P = (fl_matrix(inputs[k]) for k in ("A", "b", "mu", "P"))
    bb, mu = bb[:, 0] if bb.ndim == 2 else bb, mu[:, 0] if mu.ndim == 2 else mu
    n = A.shape[0]
    B = int(Fraction(inputs["samples"]))
    rng = np.random.default_rng(int(Fraction(inputs["seed"])))
    w, U = np.linalg.eigh(0.5 * (P + P.T))
    X = mu + (rng.standard_normal((B, n)) * np.sqrt(np.clip(w, 0, None))) @ U.T
    Y = X @ A.T + bb
    m_claim, C_claim = A @ mu + bb, A @ P @ A.T
    dirs = [np.eye(n)[i] for i in range(n)] + [np.ones(n) / np.sqrt(n)]
    conf = bonferroni(MC_CONF, 3 * len(dirs))
    z = z_value(conf)
    worst_ = np.inf
    q: dict[str, Any] = {}
    for j, u in enumerate(dirs):
        s2 = float(u @ C_claim @ u)
        proj = Y @ u
        if s2 <= 1e-300:  # degenerate direction: every sample must equal the claimed mean
            dev = float(np.max(np.abs(proj - u @ m_claim)))
            marg = 1e-9 * (1 + abs(float(u @ m_claim))) - dev
            worst_ = min(worst_, marg)
            continue
        s = np.sqrt(s2)
        mean_dev = abs(float(proj.mean() - u @ m_claim)) / (s / np.sqrt(B))  # standardised
        var_ratio = float(proj.var(ddof=1)) / s2
        var_dev = abs(var_ratio - 1) / np.sqrt(2 / (B - 1))
        cover = wilson(int(np.sum(np.abs(proj - u @ m_claim) <= s)), B, conf)
        p1 = 0.6826894921370859  # P(|Z| <= 1) for a Gaussian
        cov_dev = min(p1 - cover.lo, cover.hi - p1)
        marg = min(z - mean_dev, z - var_dev, cov_dev * 10)
        if marg < worst_:
            worst_ = marg
            q = {"direction": j, "mean_z": mean_dev, "var_z": var_dev, "one_sigma_coverage": cover.estimate}
    return Measure(margin=float(worst_), test=">=0", quantities={**q, "z": z, "samples": B}, scale=z)


R_L3 = Relation(
    "lemma3-sampled",
    "Y = A X + b with X ~ N(mu, P): along each test direction u, the sample mean and variance of u^T Y agree with "
    "u^T (A mu + b) and u^T A P A^T u, and the one-sigma coverage with a Gaussian's 0.6827 (family-wise 99.9%)",
    _lemma3,
    trust="float64 Monte Carlo (numpy, seeded); CLT and Wilson intervals, Bonferroni over the comparisons",
    numeric="float",
)


def _l3_inputs(samples: int) -> Any:
    @st.composite
    def build(draw: Any) -> dict[str, Any]:
        n = draw(st.integers(1, 3))
        A = [draw(SQ.vectors(n, scale_exp=1)) for _ in range(n)]
        return {
            "A": A,
            "b": draw(SQ.vectors(n, scale_exp=1)),
            "mu": draw(SQ.vectors(n, scale_exp=1)),
            "P": draw(psd_matrices(n, decades=2)),
            "seed": draw(st.integers(0, 2**31 - 1)),
            "samples": samples,
        }

    return build()


def check_lemma3(ctx: Any) -> Any:
    """Seeded Monte Carlo on fuzzed (A, b, mu, P): mean, variance and one-sigma coverage along test directions, each compared with the claimed Gaussian at family-wise 99.9% confidence; a failure would be a replayable float witness (seed and sample size in the inputs)."""
    B = ctx.budget.scaled(4000, 20000, 100000)
    yield fuzz(ctx, R_L3, _l3_inputs(B), statement=R_L3.name, examples=ctx.budget.scaled(8, 40, 200))


claim(
    "ch4.lemmas.lemma3", **SEC, label="Lemma 3", kind="lemma", form="statement",
    statement="Let A in R^{n x n} and b in R^n. Let X ~ N(mu, P) and define Y = AX + b. Then Y ~ N(A mu + b, A P A^T).",
    relations=[R_L3], hypotheses=[H_P_COV],
    checks=[Computed(check_lemma3, trust="float64 Monte Carlo with stated confidence")],
    title="Lemma 3: affine images of Gaussian vectors.",
    notes="As printed (A may be singular, P semidefinite: degenerate Gaussians).",
)


def check_lemma4(ctx: Any) -> Any:
    """n = 1: the exact tail erfc against Chebyshev, with Arb; n = 2..4: sampled probabilities against both bounds (Wilson, 99.9%); sympy: erf(eps/sqrt(2s)) -> 1 as s -> 0+."""
    yield from lemma4_evidence(ctx)


claim(
    "ch4.lemmas.lemma4", **SEC, label="Lemma 4", equations=("(4.21)",), kind="lemma", form="statement",
    statement="Let (Omega, Sigma, P) be a probability space, theta in R^n, and (X_k) a sequence of random variables "
    "with X_k ~ N(theta, Sigma_k). Then (X_k) is a consistent estimator for theta iff lim Sigma_k = 0.",
    reading="Decided through the two finite forms that give the equivalence: P(||X - theta|| >= eps) <= "
    "tr(Sigma)/eps^2 (so Sigma_k -> 0 implies consistency), and P(||X - theta|| < eps) <= erf(eps / sqrt(2 "
    "lambda_max(Sigma))), which stays below erf(eps/sqrt(2c)) < 1 along a subsequence with lambda_max >= c > 0.",
    relations=[R_L4S, R_L4M, R_L4L], hypotheses=[*on([H_EPS], R_L4S, R_L4M, R_L4L), *on([H_SIGMA], R_L4S, R_L4M)],
    checks=[Computed(check_lemma4, trust="Arb erf/erfc; float64 Monte Carlo with stated confidence; sympy limit")],
    title="Lemma 4: Gaussian estimators are consistent iff their covariance vanishes.",
)


# ---- Lemma 5 -------------------------------------------------------------------------------------------------------
@guarded
def _lemma5(b: Any, inputs: Mapping[str, Any]) -> Measure:
    As = [qmat(A) for A in inputs["As"]]
    Bs = [qmat(B) for B in inputs["Bs"]]
    T = min(len(As), len(Bs))
    As, Bs = As[:T], Bs[:T]
    for A in As + Bs:
        if not is_psd(A):
            return Measure(outside="A_k, B_k in N^n (positive semidefinite)")
    # periodic sequences of period T: limsup = max over the period, liminf = min
    lmax_ab = rmax(lam_max(A + B) for A, B in zip(As, Bs))
    up = rmax(lam_max(A) for A in As) + rmax(lam_max(B) for B in Bs)
    lmin_ab = rmin(lam_min(A + B) for A, B in zip(As, Bs))
    lo = rmin(lam_min(A) for A in As) + rmin(lam_min(B) for B in Bs)
    items = [(up - lmax_ab, lmax_ab, up, {"part": "limsup"}), (lmin_ab - lo, lmin_ab, lo, {"part": "liminf"})]
    for k, (A, B) in enumerate(zip(As, Bs)):  # termwise (Weyl)
        items.append((lam_max(A) + lam_max(B) - lam_max(A + B), lam_max(A + B), lam_max(A) + lam_max(B), {"k": k}))
        items.append((lam_min(A + B) - lam_min(A) - lam_min(B), lam_min(A + B), lam_min(A) + lam_min(B), {"k": k}))
    return worst(items)


def _l5_inputs() -> Any:
    @st.composite
    def build(draw: Any) -> dict[str, Any]:
        n, T = draw(st.integers(1, 3)), draw(st.integers(1, 4))
        return {
            "As": [draw(psd_matrices(n)) for _ in range(T)],
            "Bs": [draw(psd_matrices(n)) for _ in range(T)],
        }

    return build()


R_L5 = Relation(
    "lemma5-periodic",
    "for periodic (A_k), (B_k) in N^n: limsup lambda_max(A_k + B_k) <= limsup lambda_max(A_k) + limsup "
    "lambda_max(B_k) and liminf lambda_min(A_k + B_k) >= liminf lambda_min(A_k) + liminf lambda_min(B_k), and "
    "the termwise (Weyl) inequalities",
    _lemma5,
)


claim(
    "ch4.lemmas.lemma5", **SEC, label="Lemma 5", kind="lemma", form="inequality",
    statement="Let (A_k), (B_k) in N^n. Then limsup lambda_max(A_k + B_k) <= limsup lambda_max(A_k) + limsup "
    "lambda_max(B_k) and liminf lambda_min(A_k + B_k) >= liminf lambda_min(A_k) + liminf lambda_min(B_k).",
    reading="Decided exactly on periodic sequences (limsup and liminf are the max and min over one period) and "
    "termwise (Weyl's inequalities, from which the lemma follows by sub-/superadditivity of limsup/liminf).",
    hypotheses=[H_L5], checks=[Fuzzed(R_L5, _l5_inputs())],
    title="Lemma 5: limsup/liminf of extreme eigenvalues of sums.",
    notes="Periodic sequences with spread and singular matrices; Arb eigenvalues of exact matrices.",
)


# ---- Lemma 6 -------------------------------------------------------------------------------------------------------
def _lemma6(side: str, corrected: bool):
    @guarded
    def fn(b: Any, inputs: Mapping[str, Any]) -> Measure:
        A, B = qmat(inputs["A"]), qmat(inputs["B"])
        n = A.nrows()
        if not is_psd(A):
            return Measure(outside="A in N^n")
        if not is_psd(B) or B.det() == 0:
            return Measure(outside="B in P^n")
        i = int(Fraction(inputs["i"]))
        if not 1 <= i <= n:
            return Measure(outside="i in {1, ..., n}")
        Bi = B.inv()
        C = Bi * A * Bi
        mid = lam(C, i)
        j = n + 1 - i if corrected else i
        lb = lam(B, j)
        if side == "upper":
            rhs = lam_max(A) / (lb * lb)
            return Measure(
                margin=rhs - mid, test=">=0", quantities={"lambda_i(B^-1 A B^-1)": mid, "bound": rhs, "i": i}
            )
        rhs = lam_min(A) / (lb * lb)
        return Measure(margin=mid - rhs, test=">=0", quantities={"lambda_i(B^-1 A B^-1)": mid, "bound": rhs, "i": i})

    return fn


def _l6_inputs(which: str) -> Any:
    @st.composite
    def build(draw: Any) -> dict[str, Any]:
        n = draw(st.integers(2, 4)) if which != "middle" else draw(st.sampled_from([3, 5]))
        i = {"first": 1, "last": n, "middle": (n + 1) // 2}.get(which) or draw(st.integers(1, n))
        return {"A": draw(psd_matrices(n)), "B": draw(SQ.spd_matrices(n, decades=3)), "i": i}

    return build()


L6 = {}
for _side in ("lower", "upper"):
    for _corr in (False, True):
        L6[(_side, _corr)] = Relation(
            f"4.30-{_side}" + ("-corrected" if _corr else ""),
            (
                "lambda_min(A)/lambda_{n+1-i}(B)^2 <= lambda_i(B^{-1} A B^{-1})"
                if _side == "lower"
                else "lambda_i(B^{-1} A B^{-1}) <= lambda_max(A)/lambda_{n+1-i}(B)^2"
            )
            if _corr
            else (
                "lambda_min(A)/lambda_i(B)^2 <= lambda_i(B^{-1} A B^{-1})  (4.30)"
                if _side == "lower"
                else "lambda_i(B^{-1} A B^{-1}) <= lambda_max(A)/lambda_i(B)^2  (4.30)"
            ),
            _lemma6(_side, _corr),
        )


def _l6_check(corrected: bool):
    def check(ctx: Any):
        for side in ("lower", "upper"):
            for which in ("first", "middle", "last", "any"):
                yield fuzz(
                    ctx,
                    L6[(side, corrected)],
                    _l6_inputs(which),
                    statement=f"{L6[(side, corrected)].name} [i = {which}]",
                    note=f"i = {'1' if which == 'first' else 'n' if which == 'last' else '(n+1)/2, n odd' if which == 'middle' else 'any'}",
                    examples=ctx.budget.scaled(20, 200, 2000),
                    shrink_steps=ctx.budget.shrink_steps,
                )

    return check


def check_lemma6(ctx: Any) -> Any:
    """Each side for i = 1, i = n, the middle index (n odd) and any i, on A semidefinite (singular included) and B with eigenvalues over six decades; Arb eigenvalues from exact characteristic polynomials."""
    yield from (_l6_check(False))(ctx)


claim(
    "ch4.lemmas.lemma6", **SEC, label="Lemma 6", equations=("(4.30)",), kind="lemma", form="inequality",
    statement="Let A in N^n and B in P^n. Then, for all i = 1, ..., n, lambda_min(A)/lambda_i(B)^2 <= "
    "lambda_i(B^{-1} A B^{-1}) <= lambda_max(A)/lambda_i(B)^2 (4.30).",
    reading="lambda_i is the i-th largest eigenvalue (section 4.2).",
    relations=[L6[("lower", False)], L6[("upper", False)]], hypotheses=[H_A_N, H_B_P, H_INDEX],
    checks=[Computed(check_lemma6, trust="hypothesis cases, each decided exactly or with Arb balls (eigenvalues from the exact characteristic polynomial)")],
    title="Lemma 6 (4.30): eigenvalues of B^{-1} A B^{-1}, index by index.",
    notes="The eigenvalues of B^{-2} are 1/lambda_{n+1-i}(B)^2 in decreasing order: dividing by lambda_i(B)^2 pairs the i-th largest eigenvalue of B^{-1} A B^{-1} with the i-th largest of B instead of the i-th smallest.  The upper bound fails at i = 1 and the lower at i = n whenever B is not a multiple of I; the middle index of an odd n, where n + 1 - i = i, is the only one where the printed form holds in general.",
)


def check_lemma6_corrected(ctx: Any) -> Any:
    """As for the printed form."""
    yield from (_l6_check(True))(ctx)


claim(
    "ch4.lemmas.lemma6.corrected", **SEC, label="Lemma 6", equations=("(4.30)",), kind="lemma", form="inequality",
    statement="Corrected: lambda_min(A)/lambda_{n+1-i}(B)^2 <= lambda_i(B^{-1} A B^{-1}) <= lambda_max(A)/"
    "lambda_{n+1-i}(B)^2 for i = 1..n (from lambda_min(A) B^{-2} <= B^{-1} A B^{-1} <= lambda_max(A) B^{-2} and "
    "Weyl's monotonicity); in particular lambda_max(B^{-1} A B^{-1}) <= lambda_max(A)/lambda_min(B)^2 and "
    "lambda_min(B^{-1} A B^{-1}) >= lambda_min(A)/lambda_max(B)^2.",
    corrects="ch4.lemmas.lemma6", relations=[L6[("lower", True)], L6[("upper", True)]],
    hypotheses=[H_A_N, H_B_P, H_INDEX],
    checks=[Computed(check_lemma6_corrected, trust="hypothesis cases, each decided exactly or with Arb balls (eigenvalues from the exact characteristic polynomial)")],
    title="(4.30) with the reversed index of B.",
)


@guarded
def _lemma6_bounds(b: Any, inputs: Mapping[str, Any]) -> Measure:
    A, B = qmat(inputs["A"]), qmat(inputs["B"])
    n = A.nrows()
    if not is_psd(A) or A.det() == 0:
        return Measure(outside="A in P^n (second part of Lemma 6)")
    if not is_psd(B) or B.det() == 0:
        return Measure(outside="B in P^n")
    a1, a2, b1, b2 = (qmat([[inputs[k]]])[0, 0] for k in ("a1", "a2", "b1", "b2"))
    I = eye(n)
    hyps = [
        ("(4.31) a_1 I <= A", is_psd(A - a1 * I) and a1 > 0),
        ("(4.31) A <= a_2 I", is_psd(a2 * I - A)),
        ("(4.32) b_1 I <= B", is_psd(B - b1 * I) and b1 > 0),
        ("(4.32) B <= b_2 I", is_psd(b2 * I - B)),
    ]
    for name, ok in hyps:
        if not ok:
            return Measure(outside=name)
    Bi = B.inv()
    C = Bi * A * Bi
    lo, hi = a1 / (b2 * b2), a2 / (b1 * b1)
    lo_ok = is_psd(C - lo * I)
    hi_ok = is_psd(hi * I - C)
    if not (lo_ok and hi_ok):
        return Measure(
            margin=flint.fmpq(-1), test=">=0", quantities={"failing side": "lower" if not lo_ok else "upper"}
        )
    # decided exactly above; the margin's size (float64 eigenvalues, clipped at 0) only steers the search
    ev = np.linalg.eigvalsh(fl_matrix(C))
    slack = max(0.0, min(float(ev[0]) - fl(lo), fl(hi) - float(ev[-1])))
    return Measure(
        margin=flint.fmpq(Fraction(slack).numerator, Fraction(slack).denominator),
        test=">=0",
        quantities={
            "a_1/b_2^2": lo,
            "a_2/b_1^2": hi,
            "lambda_min(C) (float)": float(ev[0]),
            "lambda_max(C) (float)": float(ev[-1]),
        },
        scale=abs(fl(lo)) + abs(fl(hi)) or 1.0,
    )


@st.composite
def _l6b_inputs(draw: Any) -> dict[str, Any]:
    n = draw(st.integers(1, 4))
    A = draw(SQ.spd_matrices(n, decades=3))
    B = draw(SQ.spd_matrices(n, decades=3))
    ev = {k: list(np.linalg.eigvalsh(fl_matrix(M)))[::-1] for k, M in (("A", A), ("B", B))}
    t = [draw(S.unit(closed=True)) for _ in range(4)]

    import math

    if not all(math.isfinite(v) and v > 0 for vs in ev.values() for v in vs):
        return {"A": A, "B": B, "a1": 0, "a2": 0, "b1": 0, "b2": 0}

    def below(x: float, u: Fraction) -> Fraction:
        return Fraction(x) * (1 - Fraction(1, 2**30)) * (u if u > 0 else Fraction(1, 2))

    def above(x: float, u: Fraction) -> Fraction:
        return Fraction(x) * (1 + Fraction(1, 2**30)) / (u if u > 0 else Fraction(1, 2))

    return {
        "A": A,
        "B": B,
        "a1": below(ev["A"][-1], t[0]),
        "a2": above(ev["A"][0], t[1]),
        "b1": below(ev["B"][-1], t[2]),
        "b2": above(ev["B"][0], t[3]),
    }


R_L6B = Relation(
    "4.33",
    "for all a_1, a_2, b_1, b_2 satisfying (4.31)-(4.32): (a_1/b_2^2) I <= B^{-1} A B^{-1} <= (a_2/b_1^2) I  (4.33)",
    _lemma6_bounds,
)


claim(
    "ch4.lemmas.lemma6-bounds", **SEC, label="Lemma 6", equations=("(4.31)", "(4.32)", "(4.33)"), kind="lemma",
    form="inequality",
    statement="Now assume that A in P^n. Then there exist 0 < b_1 <= b_2 and 0 < a_1 <= a_2 such that (4.31) "
    "a_1 I <= A <= a_2 I and (4.32) b_1 I <= B <= b_2 I; for all such numbers, (4.33) (a_1/b_2^2) I <= B^{-1} A "
    "B^{-1} <= (a_2/b_1^2) I.",
    hypotheses=[H_A_P, H_B_P], checks=[Fuzzed(R_L6B, _l6b_inputs())],
    title="(4.31)-(4.33): scalar bounds of B^{-1} A B^{-1} in the Loewner order.",
    notes="Exact Loewner order of (4.31), (4.32) (the hypotheses, on rational bounds drawn up to the extreme eigenvalues) and (4.33).",
)


# ---- Lemma 7 -------------------------------------------------------------------------------------------------------
kk = sp.Symbol("k", positive=True)
bb_, a7, p7 = sp.symbols("b a p", positive=True)
CORE = (bb_ / (a7 + bb_)) ** p7
R_L7C = limit_relation(
    "lemma7-core",
    "lim_{b -> oo} (b / (a + b))^p = 1 for a >= 0, p >= 0",
    lambda q: (CORE.subs({a7: q["a"], p7: q["p"]}), bb_, sp.Integer(1)),
)


def _liminf_two(expr0: sp.Expr, expr1: sp.Expr) -> sp.Expr:
    """liminf of a sequence whose even terms follow expr0(k) and odd terms expr1(k)."""
    return sp.Min(sp.limit(expr0, kk, sp.oo), sp.limit(expr1, kk, sp.oo))


def _lemma7(b: Any, inputs: Mapping[str, Any]) -> Measure:
    from theorems.maths.limits import exact_value, to_fmpq

    q = {k: exact_value(v) for k, v in inputs.items()}
    if q["s"] <= 0 or q["B"] <= 0:
        return Measure(outside="lim b_k = oo (s > 0, B > 0)")
    bk = q["B"] * kk ** q["s"]
    c0, c1 = q["C0"] * kk ** q["r"], q["C1"] * kk ** q["r"]
    lhs = _liminf_two(c0 / (q["a"] + bk) ** q["p"], c1 / (q["a"] + bk) ** q["p"])
    rhs = _liminf_two(c0 / bk ** q["p"], c1 / bk ** q["p"])
    if lhs == rhs:
        m = flint.fmpq(0)
    elif lhs.is_finite and rhs.is_finite and lhs.is_Rational and rhs.is_Rational:
        m = to_fmpq(sp.Rational(lhs - rhs))
    else:
        m = flint.fmpq(1)
    return Measure(margin=m, test="==0", quantities={"liminf_lhs": sp.sstr(lhs), "liminf_rhs": sp.sstr(rhs)})


R_L7 = Relation(
    "4.34-two-phase",
    "liminf c_k/(a + b_k)^p = liminf c_k/b_k^p for b_k = B k^s (s > 0) and c_k = C_{k mod 2} k^r (exact limits)",
    _lemma7,
    trust=f"sympy {sp.__version__} exact limits of the even and odd subsequences",
)
L7_IN = st.fixed_dictionaries(
    {
        "a": st.one_of(st.just(Fraction(0)), S.positive(-3, 3)),
        "p": st.sampled_from([Fraction(0), Fraction(1, 2), Fraction(1), Fraction(2), Fraction(3)]),
        "C0": st.sampled_from([Fraction(0), Fraction(1), Fraction(3, 2), Fraction(5)]),
        "C1": st.sampled_from([Fraction(1), Fraction(2), Fraction(1, 3)]),
        "r": st.sampled_from([Fraction(0), Fraction(1), Fraction(2), Fraction(1, 2)]),
        "B": st.sampled_from([Fraction(1), Fraction(1, 10), Fraction(7)]),
        "s": st.sampled_from([Fraction(1), Fraction(1, 2), Fraction(2)]),
    }
)


def check_lemma7(ctx: Any) -> Any:
    """(a) sympy: (b/(a+b))^p -> 1, the factor relating the two sides; (b) exact liminfs on a family with oscillating c_k (two phases), polynomial growth, a = 0 and p = 0 included."""
    yield fuzz(
        ctx,
        R_L7C,
        st.fixed_dictionaries({"a": st.one_of(st.just(Fraction(0)), S.positive(-3, 3)), "p": S.positive(-2, 1)}),
        statement=R_L7C.name,
        examples=6,
    )
    yield reduction(
        prove_limit(
            R_L7C.name, R_L7C.text, CORE, bb_, sp.Integer(1), assumptions="a > 0, p > 0 (a = 0 or p = 0: trivially 1)"
        ),
        "the factor relating the two sides of (4.34)",
    )


claim(
    "ch4.lemmas.lemma7", **SEC, label="Lemma 7", equations=("(4.34)",), kind="lemma", form="limit",
    statement="Let a in [0, oo), (b_k), (c_k) in [0, oo), and assume lim b_k = oo. Then, for all p >= 0, "
    "liminf c_k/(a + b_k)^p = liminf c_k/b_k^p (4.34).",
    relations=[R_L7C], hypotheses=[H_L7_AP, *on([H_L7_SEQ], R_L7)],
    checks=[Fuzzed(R_L7, L7_IN, examples=lambda ctx: ctx.budget.scaled(10, 40, 200)), Computed(check_lemma7, trust="sympy exact limits")],
    title="Lemma 7 (4.34).",
)

"""Chapter 7, section 7.5: Theorem 10, the global asymptotic stability of RLS iff (7.15), with its proof.

Sufficiency is checked in the finite form its argument gives, |theta~_k| <= |P_0^{-1} theta~_0| /
(lambda_min(P_0^{-1}) + lambda_min(sum_{i<k} S_i)), on fuzzed prefixes; necessity in the form the
converse needs -- if (7.15) fails along x, the error from theta~_0 = P_0 x stays above |x|^3 / (x^T
P_0^{-1} x + sum_k x^T S_k x) (Cauchy-Schwarz on (7.11)-(7.12)) -- fuzzed on prefixes and on certified
families whose (7.15) fails (the sum bounded by the kernel), against the exact trajectory.
"""

from __future__ import annotations

from collections.abc import Mapping
from fractions import Fraction
from typing import Any

import flint

from oracles.excitation import linalg as XL
from oracles.excitation.rls_consequence import direction_witness, error_trajectory
from oracles.numerics.exact import lam_max, lam_min, rmin
from theorems.engine.claims import Measure, Relation, claim
from theorems.engine.sources import Fuzzed
from theorems.thesis.ch7._excitation import (
    FUZZ_TRUST,
    GENERATED_MORE,
    GENERATED_QUICK,
    H_P0,
    H_PSD,
    SEQ_REACH,
    Instances,
    as_mats,
    col,
    fl,
    horizon,
    mat,
    partial,
    rls_cases,
    rls_path,
    scalar_spec,
    sqn,
    verified,
)

SEC = {"chapter": 7, "section": "7.5", "label": "Theorem 10"}
CASES = rls_cases(n=(1, 3), length=(1, 10), start=False)
REACH = (
    "n = 1..3; rank-one, zero, full-rank, tiny and huge terms, rank-deficient and barely persistent sums; P_0 of condition "
    "up to 2^24; horizons of 10 (quick), 60 (standard), 120 (deep) steps"
)


def _suff(b: Any, inputs: Mapping[str, Any]) -> Measure:
    S = as_mats(inputs)
    P0inv = mat(inputs["P0"]).inv()
    th0 = col(inputs["theta"])
    ths, _ = rls_path(P0inv, S, th0, 0)
    P = partial(S)
    l0 = lam_min(P0inv)
    base = sqn(P0inv * th0)
    items = []
    for k in range(1, len(S) + 1):
        den = l0 + lam_min(P[k - 1])
        items.append(base / (den * den) - sqn(ths[k]))
    return Measure(margin=rmin(items), test=">=0", quantities={"K": len(S)}, scale=fl(base / (l0 * l0)))


R_SUFF = Relation(
    "sufficiency",
    "|theta~_k| <= |P_0^{-1} theta~_0| / (lambda_min(P_0^{-1}) + lambda_min(sum_{i<k} S_i)) (theta~_k = P_k P_0^{-1} "
    "theta~_0, ||P_k|| = 1/lambda_min(P_k^{-1}), Weyl): (7.15) makes every error vanish",
    _suff,
    trust=FUZZ_TRUST,
)


def _nec(b: Any, inputs: Mapping[str, Any]) -> Measure:
    S = as_mats(inputs)
    P0 = mat(inputs["P0"])
    P0inv = P0.inv()
    x = col(inputs["theta"])
    ths, Ps = rls_path(P0inv, S, P0 * x, 0)
    x2 = sqn(x)
    items = []
    for t, Pinv in zip(ths, Ps):
        q = (x.transpose() * Pinv * x)[0, 0]
        items.append(sqn(t) * q * q - x2**3)  # |theta~_k| x^T P_k^{-1} x >= |x|^3
    return Measure(margin=rmin(items), test=">=0", quantities={"|x|^2": x2}, scale=fl(x2**3))


R_NEC = Relation(
    "necessity-core",
    "from theta~_0 = P_0 x: |theta~_k| >= |x|^3 / (x^T P_k^{-1} x) with x^T P_k^{-1} x = x^T P_0^{-1} x + sum_{i<k} "
    "x^T S_i x (7.11)-(7.12): if that sum stays bounded the error never vanishes",
    _nec,
    trust=FUZZ_TRUST,
)


def _not_ga(fam: Any, d: Any, kern: Any) -> tuple[bool | None, str, frozenset[str]]:
    got = verified(kern, d, "7.15")
    if got is None:
        return None, "(7.15) undecided", frozenset()
    cert, tr = got
    n = fam.n
    if cert.holds:  # the sufficiency bound along the exact trajectory from theta~_0 = (1, ..., 1), P_0 = I
        K = 48
        traj, _ = error_trajectory(fam, tuple(Fraction(1) for _ in range(n)), K)
        pre = fam.prefix(K)
        if not pre.exact:
            return True, "(7.15) holds (kernel)", tr
        W = XL.zeros(n)
        for M in pre.mats:
            W = XL.add(W, M)
        lo = XL.lambda_min_bounds(W)[0]
        ok = traj[K] <= Fraction(n) / (1 + lo) ** 2
        return (
            ok,
            f"(7.15) holds by {cert.method}; |theta~_{K}|^2 = {float(traj[K]):.3g} <= n/(1 + {float(lo):.3g})^2",
            tr,
        )
    wit = direction_witness(kern, {c.cls: c for c in d.certificates.values()})
    if wit is None:
        return None, "(7.15) fails, but not along a summable direction", frozenset()
    _, xv, B = wit
    x2 = sum((v * v for v in xv), Fraction(0))
    delta2 = x2**3 / (x2 + B) ** 2  # P_0 = I
    traj, _ = error_trajectory(fam, tuple(xv), 48)
    ok = all((v >= delta2) if isinstance(v, Fraction) else bool(v >= flint.arb(str(delta2))) for v in traj)
    return (
        ok,
        f"(7.15) fails ({cert.method}: sum_k x^T S_k x <= {float(B):.4g}, x = {[str(v) for v in xv]}); from theta~_0 = x, "
        f"|theta~_k|^2 >= {float(delta2):.4g} for all k (bound), the exact trajectory to k = 48 above it: not GA",
        tr,
    )


THESIS = (
    scalar_spec("inv-square", "S_k = 1/(k+1)^2", p=2),
    scalar_spec("gpe2-example", "1, 1, 1/2^2, 1/2^2, ...", p=2, repeat=2),
    scalar_spec("harmonic", "S_k = 1/(k+1)", p=1),
)


claim(
    "ch7.gas.theorem10", **SEC, equations=("(7.15)", "(7.9)", "(7.10)"), kind="theorem", form="statement",
    statement="The zero equilibrium of (7.9)-(7.10) is GAS if and only if lim_{n -> inf} lambda_min(sum_{k=0}^n S_k) = "
    "inf (7.15).",
    reading="GAS = Lyapunov stable and globally attractive (Definition 5 iv)); both directions in the finite forms "
    "their arguments give.",
    uses=("ch7.gas.theorem10.proof.weyl", "ch7.gas.theorem10.proof.limits", "ch7.rls.proposition4"),
    hypotheses=[H_PSD, H_P0],
    checks=[
        Fuzzed(R_SUFF, lambda ctx: rls_cases(n=(1, 3), length=(1, horizon(ctx)), start=False), note=REACH),
        Fuzzed(R_NEC, lambda ctx: rls_cases(n=(1, 3), length=(1, horizon(ctx)), start=False), note=REACH),
        Instances(
            THESIS + GENERATED_QUICK,
            _not_ga,
            "certified-families",
            "GAS iff (7.15) on certified families: where (7.15) fails, an error bounded away from 0; where it holds, the "
            "error below the sufficiency bound",
            more=GENERATED_MORE,
        ),
    ],
    title="Theorem 10: RLS is GAS iff lambda_min of the partial sums diverges (7.15).",
    notes="""Finite forms.

    Sufficiency: the bound |theta~_k| <= |P_0^{-1} theta~_0| / (lambda_min(P_0^{-1}) + lambda_min(sum_{i<k} S_i)),
    fuzzed (n = 1..3, rank-deficient, tiny and huge terms, ill-conditioned P_0).  Necessity: |theta~_k| x^T P_k^{-1} x
    >= |x|^3 from theta~_0 = P_0 x, fuzzed; and on certified families lacking (7.15) (the thesis's 1/(k+1)^2 and
    1, 1, 1/4, 1/4, ..., the generator's GPE-2-not-WPE, GPE-1-not-GPE-2 and finite families in N^2) the kernel's
    summable direction x with sum x^T S_k x <= B gives |theta~_k|^2 >= |x|^6/(|x|^2 + B)^2 for all k, checked against
    the exact trajectory; families with (7.15) (1/(k+1), the PE and WPE families) against the sufficiency bound.""",
)


def _weyl(b: Any, inputs: Mapping[str, Any]) -> Measure:
    S = as_mats(inputs)
    P0inv = mat(inputs["P0"]).inv()
    P = partial(S)
    lm0 = lam_max(P0inv)
    items = []
    Pn = P0inv
    for n_ in range(len(S)):
        items.append(lm0 + lam_min(P[n_]) - lam_min(Pn))  # lambda_min(P_n^{-1}) <= lambda_max(P_0^{-1}) + ...
        Pn = Pn + S[n_]
    return Measure(margin=rmin(items), test=">=0", quantities={"K": len(S)})


R_WEYL = Relation(
    "weyl",
    "for all n: lambda_min(P_n^{-1}) <= lambda_max(P_0^{-1}) + lambda_min(sum_{k=0}^n S_k)",
    _weyl,
    trust=FUZZ_TRUST,
)


claim(
    "ch7.gas.theorem10.proof.weyl", **SEC, equations=("(7.12)", "(7.15)"), kind="proof step", form="inequality",
    statement="To prove the converse direction, note that, for all n in N_0, lambda_min(P_n^{-1}) <= "
    "lambda_max(P_0^{-1}) + lambda_min(sum_{k=0}^n S_k).",
    hypotheses=[H_PSD, H_P0], checks=[Fuzzed(R_WEYL, CASES, note=SEQ_REACH)],
    title="Theorem 10's proof: Weyl's inequality on P_n^{-1} = P_0^{-1} + sum_{k<n} S_k.",
    notes="Fuzzed prefixes, every n (eigenvalues exact or Arb from the exact characteristic polynomial).",
)


def _limits(b: Any, inputs: Mapping[str, Any]) -> Measure:
    S = as_mats(inputs)
    P0 = mat(inputs["P0"])
    P0inv = P0.inv()
    n = P0.nrows()
    lm0 = lam_max(P0)
    lmx0inv = lam_max(P0inv)
    P = partial(S)
    items = []
    paths = [rls_path(P0inv, S, col([int(i == j) for i in range(n)]), 0)[0] for j in range(n)]
    Pinv = P0inv
    for k in range(len(S) + 1):
        Pk = Pinv.inv()
        # GA from every theta~_0 gives P_k -> 0: ||P_k||_F^2 <= lambda_max(P_0)^2 sum_j |P_k P_0^{-1} e_j|^2
        fro = sum((Pk[i, j] ** 2 for i in range(n) for j in range(n)), flint.fmpq(0))
        items.append(lm0 * lm0 * sum((sqn(p[k]) for p in paths), flint.fmpq(0)) - fro)
        if k < len(S):  # lambda_min(sum_{i<=k} S_i) >= lambda_min(P_k^{-1}) - lambda_max(P_0^{-1})
            items.append(lam_min(P[k]) - lam_min(Pinv) + lmx0inv)
            Pinv = Pinv + S[k]
    return Measure(margin=rmin(items), test=">=0", quantities={"K": len(S)})


R_LIMITS = Relation(
    "limits",
    "||P_k||_F^2 <= lambda_max(P_0)^2 sum_j |P_k P_0^{-1} e_j|^2 (the errors from theta~_0 "
    "= e_j: their vanishing gives P_k -> 0); lambda_min(sum_{i<=k} S_i) >= lambda_min(P_k^{-1}) - lambda_max(P_0^{-1})",
    _limits,
    trust=FUZZ_TRUST,
)


claim(
    "ch7.gas.theorem10.proof.limits", **SEC, equations=("(7.9)", "(7.15)"), kind="proof step", form="limit",
    statement="From (7.9), it follows that lim ||theta~_k|| = lim ||P_k P_0^{-1} theta~_0|| = 0, hence lim ||P_k|| = "
    "lim lambda_min^{-1}(P_k^{-1}) = 0, and therefore lim lambda_min(sum_{i=0}^k S_i) >= lim lambda_min(P_k^{-1}) - "
    "lambda_max(P_0^{-1}) = inf.",
    reading="'From (7.9)' read as from (7.11) (its solution); 'hence' uses the vanishing for every theta~_0 (global "
    "attractivity); each step in the finite form its limit rests on.",
    hypotheses=[H_PSD, H_P0], checks=[Fuzzed(R_LIMITS, CASES, note=SEQ_REACH)],
    title="Theorem 10's proof: from global attractivity to (7.15).",
    notes="""(7.9) is (7.11); finite forms.

    The finite relations under the limits, fuzzed over prefixes (n = 1..3) at every k (||P_k|| = 1/lambda_min(P_k^{-1})
    is the spectral theorem, not re-checked).""",
)

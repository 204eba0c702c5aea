"""Chapter 4, sections 4.3-4.4: the costs (4.1) and (4.5) as printed, Proposition 1, the quadratic
form (4.6)-(4.9), Lemma 1 ((4.14), (4.15)) and Theorem 3 (VRF, (4.11)-(4.13)) with its proof.

"theta_{k+1} is the minimiser of J_k" is decided as: the symmetric differences of J_k (evaluated as
printed) vanish at theta_{k+1}, which for a strictly convex quadratic is exactly stationarity, i.e.
minimality.  All in exact rational arithmetic on fuzzed data, with beta_k over (0, oo) (Theorem 3
allows any positive rates) and lambda in (0, 1] (exactly 1 and tiny included).
"""

from __future__ import annotations

from collections.abc import Mapping
from fractions import Fraction
from typing import Any

import flint
from hypothesis import strategies as st

from oracles import exact_strategies as S
from theorems.engine.claims import Measure, Relation
from theorems.maths.spectra import qvec
from theorems.thesis.common.declare import declare
from theorems.thesis.common.problems import (
    EXACT_FUZZ,
    Q,
    crf_step,
    doc,
    eye,
    fq,
    guarded,
    outer,
    problem,
    problems,
    quad,
    rho_at,
    rho_seq,
    stationarity,
    vrf_step,
)

SEC3 = {"chapter": 4, "section": "4.3"}
SEC4 = {"chapter": 4, "section": "4.4"}


def _fro2(A: flint.fmpq_mat) -> flint.fmpq:
    return sum((A[i, j] ** 2 for i in range(A.nrows()) for j in range(A.ncols())), Q(0))


def _r2(pr: Any, i: int, th: flint.fmpq_mat) -> flint.fmpq:
    r = pr.ys[i] - pr.phis[i] * th
    return (r.transpose() * r)[0, 0]


# ---- the costs as printed and as read ----------------------------------------------------------------------------
def J41(pr: Any, k: int, lam: flint.fmpq, *, printed: bool, reg_power: int | None = None):
    """(4.1): sum_{i=0}^k lam^{k-i} ||e_k||^2 + lam^{k+1} (theta - theta_0)^T P_0^{-1} (theta - theta_0).

    ``printed``: ``||e_k||`` inside the sum as printed; else ``||e_i||``.  ``reg_power``: the power of
    lam on the regularisation (default ``k + 1`` as printed; ``k`` is (3.1)'s weight)."""
    P0i = pr.P0inv
    rp = k + 1 if reg_power is None else reg_power

    def J(th: flint.fmpq_mat) -> flint.fmpq:
        s = Q(0)
        for i in range(k + 1):
            s += lam ** (k - i) * _r2(pr, k if printed else i, th)
        return s + lam**rp * quad(th - pr.theta0, P0i)

    return J


def J45(pr: Any, k: int, *, printed: bool):
    """(4.5): sum_{i=0}^k (rho_i/rho_k) ||e_k||^2 + (1/rho_k)(theta - theta_0)^T P_0^{-1} (theta - theta_0)."""
    rho = rho_seq(pr.betas)
    P0i = pr.P0inv

    def J(th: flint.fmpq_mat) -> flint.fmpq:
        s = Q(0)
        for i in range(k + 1):
            s += rho[i] / rho[k] * _r2(pr, k if printed else i, th)
        return s + quad(th - pr.theta0, P0i) / rho[k]

    return J


def _crf_run(pr: Any, lam: flint.fmpq) -> list[flint.fmpq_mat]:
    th, P = pr.theta0, pr.P0
    out = [th]
    for k in range(pr.K):
        th, P = crf_step(th, P, pr.phis[k], pr.ys[k], lam)
        out.append(th)
    return out


def _vrf_run(pr: Any) -> tuple[list[Any], list[Any]]:
    th, P = pr.theta0, pr.P0
    ths, Ps = [th], [P]
    for k in range(pr.K):
        th, P = vrf_step(th, P, pr.phis[k], pr.ys[k], pr.betas[k])
        ths.append(th)
        Ps.append(P)
    return ths, Ps


def _lam_in(inputs: Mapping[str, Any]) -> flint.fmpq:
    lam = fq(inputs["lam"])
    if not (0 < lam <= 1):
        raise ValueError
    return lam


LAM = st.one_of(st.just(Fraction(1)), S.interval(0, 1, hi_closed=True), st.just(Fraction(1, 10**6)))
CRF_DATA = problems(n=(1, 3), p=(1, 2), length=(1, 6), extra={"lam": LAM})
VRF_DATA = problems(n=(1, 3), p=(1, 2), length=(1, 6), betas="any", allow_below_one=True)


def _prop1(printed: bool, reg_power_shift: int = 1):
    @guarded
    def fn(b: Any, inputs: Mapping[str, Any]) -> Measure:
        pr = problem(inputs)
        lam = fq(inputs["lam"])
        if not (0 < lam <= 1):
            return Measure(outside="lambda in (0, 1]", test="==0")
        ths = _crf_run(pr, lam)
        tot = Q(0)
        for k in range(pr.K):
            tot += stationarity(J41(pr, k, lam, printed=printed, reg_power=k + reg_power_shift), ths[k + 1])
        return Measure(margin=tot, test="==0", quantities={"K": pr.K, "lambda": lam})

    return fn


R_P1 = Relation(
    "prop1-minimises-4.1",
    "theta_{k+1} of (4.2)-(4.3) from theta_0, P_0 is the minimiser of (4.1) as printed (||e_k|| in the sum over i)",
    _prop1(True),
    trust="exact rational arithmetic",
)
R_P1C = Relation(
    "prop1-minimises-4.1-with-e_i",
    "theta_{k+1} of (4.2)-(4.3) is the minimiser of (4.1) with ||e_i||^2 in the sum (weight lambda^{k+1} on the "
    "regularisation)",
    _prop1(False),
    trust="exact rational arithmetic",
)
_P1K = _prop1(False, 0)


def _p1k_not(b: Any, inputs: Mapping[str, Any]) -> Measure:
    m = _P1K(b, inputs)
    return m if m.outside else Measure(margin=m.margin, test=">0", quantities=m.quantities)


R_P1K = Relation(
    "weight-lambda^k-not-minimised",
    "with (3.1)'s regularisation weight lambda^k in (4.1) (and ||e_i||^2), the theta_{k+1} of (4.2)-(4.3) is NOT "
    "its minimiser (the sum of squared symmetric differences is > 0)",
    _p1k_not,
    trust="exact rational arithmetic",
)
declare(
    "ch4.crf.prop1",
    **SEC3,
    label="Proposition 1",
    equations=("(4.1)", "(4.2)", "(4.3)"),
    kind="proposition",
    form="identity",
    statement="For all k >= 0, define J_k by (4.1), J_k(theta) = sum_{i=0}^k lambda^{k-i} ||e_k||^2 + lambda^{k+1} "
    "(theta - theta_0)^T P_0^{-1} (theta - theta_0) with e_k = y_k - phi_k theta. Then its minimiser theta_{k+1} is "
    "given by theta_{k+1} = theta_k + P_{k+1} phi_k^T (y_k - phi_k theta_k) (4.2), P_{k+1} = P_k/lambda - P_k "
    "phi_k^T (lambda I_p + phi_k P_k phi_k^T)^{-1} phi_k P_k / lambda (4.3).",
    fuzzed=[(R_P1, CRF_DATA)],
    doc=doc(
        "Proposition 1: CRF minimises (4.1).",
        "As printed: the summand is ||e_k||^2 although the sum runs over i.",
        "Stationarity of (4.1) as printed at the theta_{k+1} of (4.2)-(4.3), exactly, for every k of fuzzed data.",
        EXACT_FUZZ,
        notes="As printed, the sum is (sum_i lambda^{k-i}) ||y_k - phi_k theta||^2: only the last measurement "
        "enters the cost, which (4.2)-(4.3) do not minimise.  The summand must be ||e_i||^2.",
    ),
)
declare(
    "ch4.crf.prop1.corrected",
    **SEC3,
    label="Proposition 1",
    equations=("(4.1)", "(4.2)", "(4.3)"),
    kind="proposition",
    form="identity",
    statement="Corrected: with J_k(theta) = sum_{i=0}^k lambda^{k-i} ||y_i - phi_i theta||^2 + lambda^{k+1} (theta - "
    "theta_0)^T P_0^{-1} (theta - theta_0), the minimiser theta_{k+1} is given by (4.2)-(4.3).",
    corrects="ch4.crf.prop1",
    fuzzed=[(R_P1C, CRF_DATA)],
    doc=doc("Proposition 1 with e_i.", "As stated.", "Exact, fuzzed (lambda = 1 and tiny included).", EXACT_FUZZ),
)


def _reindex(b: Any, inputs: Mapping[str, Any]) -> Measure:
    """(4.1) read with e_i, at k, equals (3.1) at k + 1 with phi(i) = phi_{i-1}, y(i) = y_{i-1}."""
    try:
        pr = problem(inputs)
    except Exception:
        return Measure(outside="P_0 in P^n", test="==0")
    lam = fq(inputs["lam"])
    if not (0 < lam <= 1):
        return Measure(outside="lambda in (0, 1]", test="==0")
    th = qvec(inputs["theta"]) if "theta" in inputs else pr.theta0 + qvec([1] * pr.n)
    tot = Q(0)
    for k in range(pr.K):
        j41 = J41(pr, k, lam, printed=False)(th)
        kk = k + 1  # (3.1) with data i = 1..kk
        j31 = sum((lam ** (kk - i) * _r2(pr, i - 1, th) for i in range(1, kk + 1)), Q(0)) + lam**kk * quad(
            th - pr.theta0, pr.P0inv
        )
        tot += (j41 - j31) ** 2
    return Measure(margin=tot, test="==0", quantities={"K": pr.K})


R_RE = Relation(
    "4.1-is-3.1-reindexed",
    "(4.1) with e_i at k equals (3.1) at k + 1 with the data shifted, phi(i) = phi_{i-1}",
    _reindex,
    trust="exact rational arithmetic",
)


def _weight_extra(ctx: Any):
    from theorems.thesis.common.checks import given
    from theorems.thesis.common.declare import instance

    inst = {"P0": [[1]], "theta0": [0], "phis": [[[1]]], "ys": [[1]], "lam": Fraction(1, 2)}
    yield instance(given(ctx, R_P1K, inst, what="lambda = 1/2, one datum phi_0 = y_0 = 1, P_0 = 1, theta_0 = 0"))


declare(
    "ch4.crf.cost-weight",
    **SEC3,
    label="(4.1)",
    equations=("(3.1)", "(4.1)"),
    kind="remark",
    form="identity",
    statement="(4.1) is the cost function for CRF: its regularisation weight lambda^{k+1} (where (3.1) has lambda^k) "
    "is the index shift of (3.1) to data numbered from 0 (theta_{k+1} minimises J_k over y_0..y_k), and is the "
    "weight for which (4.2)-(4.3) started at P_0 give the minimiser.",
    reading="The summand read as ||e_i||^2 (see ch4.crf.prop1).",
    uses=("ch4.crf.prop1.corrected",),
    fuzzed=[(R_RE, CRF_DATA), (R_P1C, CRF_DATA)],
    relations=[R_P1K],
    extra=_weight_extra,
    doc=doc(
        "(4.1)'s lambda^{k+1} against (3.1)'s lambda^k.",
        "As stated (our finding, examined as a claim).",
        "(a) (4.1) at k equals (3.1) at k + 1 with the data re-indexed, exactly; (b) with lambda^{k+1}, (4.2)-(4.3) "
        "minimise it; (c) one exact instance where the weight lambda^k would not be minimised by (4.2)-(4.3).",
        EXACT_FUZZ,
        notes="lambda^{k+1} is right: (3.1) has k data i = 1..k and weight lambda^k; (4.1) has k + 1 data "
        "i = 0..k, so the same cost carries lambda^{k+1}.  With lambda^k, (4.2)-(4.3) would have to start from "
        "lambda P_0.",
    ),
)


# ---- (4.5) and (4.6)-(4.9) ------------------------------------------------------------------------------------------
def _quadform(printed: bool):
    @guarded
    def fn(b: Any, inputs: Mapping[str, Any]) -> Measure:
        pr = problem(inputs, beta_positive=True)
        rho = rho_seq(pr.betas)
        th = qvec(inputs["theta"])
        tot = Q(0)
        for k in range(pr.K):
            A = pr.P0inv * (1 / rho[k])
            bb = pr.P0inv * pr.theta0 * (1 / rho[k])
            c = quad(pr.theta0, pr.P0inv) / rho[k]
            for i in range(k + 1):
                w = rho[i] / rho[k]
                A = A + outer(pr.phis[i]) * w  # (4.7)
                bb = bb + pr.phis[i].transpose() * pr.ys[i] * w  # (4.8)
                c += w * (pr.ys[i].transpose() * pr.ys[i])[0, 0]  # (4.9)
            q46 = quad(th, A) - 2 * (bb.transpose() * th)[0, 0] + c  # (4.6)
            tot += (J45(pr, k, printed=printed)(th) - q46) ** 2
        return Measure(margin=tot, test="==0", quantities={"K": pr.K})

    return fn


VRF_TH = problems(n=(1, 3), p=(1, 2), length=(1, 6), betas="any", allow_below_one=True, theta=True)
R_QF = Relation(
    "4.5-equals-4.6",
    "(4.5) as printed (||e_k|| in the sum) equals theta^T A_k theta - 2 b_k^T theta + c_k (4.6) with (4.7)-(4.9)",
    _quadform(True),
    trust="exact rational arithmetic",
)
R_QFC = Relation(
    "4.5-with-e_i-equals-4.6",
    "(4.5) with ||e_i||^2 equals (4.6) with (4.7)-(4.9)",
    _quadform(False),
    trust="exact rational arithmetic",
)
declare(
    "ch4.vrf.quadratic-form",
    **SEC4,
    label="(4.6)-(4.9)",
    equations=("(4.4)", "(4.5)", "(4.6)", "(4.7)", "(4.8)", "(4.9)"),
    kind="proof step",
    form="identity",
    statement="Note that (4.5), J_k(theta) = sum_{i=0}^k (rho_i/rho_k) ||e_k||^2 + (1/rho_k)(theta - theta_0)^T "
    "P_0^{-1} (theta - theta_0), can be written as J_k(theta) = theta^T A_k theta - 2 b_k^T theta + c_k (4.6), with "
    "A_k, b_k, c_k given by (4.7)-(4.9).",
    fuzzed=[(R_QF, VRF_TH)],
    doc=doc(
        "(4.5) as the quadratic form (4.6)-(4.9).",
        "As printed.",
        "Both sides at fuzzed theta, exactly, for every k; beta_k > 0 of every kind (below 1 included).",
        EXACT_FUZZ,
        notes="(4.7)-(4.9) sum phi_i, y_i over i, which is (4.5) with ||e_i||^2: the printed summand ||e_k||^2 is "
        "the same index typo as in (4.1).",
    ),
)
declare(
    "ch4.vrf.quadratic-form.corrected",
    **SEC4,
    label="(4.6)-(4.9)",
    equations=("(4.4)", "(4.5)", "(4.6)", "(4.7)", "(4.8)", "(4.9)"),
    kind="proof step",
    form="identity",
    statement="Corrected: (4.5) with ||y_i - phi_i theta||^2 in the sum equals (4.6) with (4.7)-(4.9).",
    corrects="ch4.vrf.quadratic-form",
    fuzzed=[(R_QFC, VRF_TH)],
    doc=doc("(4.5) with e_i is (4.6)-(4.9).", "As stated.", "Exact, fuzzed.", EXACT_FUZZ),
)


# ---- Lemma 1 --------------------------------------------------------------------------------------------------------
def _A(pr: Any, k: int, rho: list[Any]) -> flint.fmpq_mat:
    """(4.7), with A_{-1} = P_0^{-1}."""
    if k == -1:
        return pr.P0inv
    A = pr.P0inv * (1 / rho[k])
    for i in range(k + 1):
        A = A + outer(pr.phis[i]) * (rho[i] / rho[k])
    return A


def _lemma1(part: str):
    @guarded
    def fn(b: Any, inputs: Mapping[str, Any]) -> Measure:
        pr = problem(inputs, beta_positive=True)
        rho = rho_seq(pr.betas)
        tot = Q(0)
        for k in range(pr.K):
            Pk_inv = _A(pr, k - 1, rho)  # P_k = A_{k-1}^{-1} (4.10)
            Pk1_inv = _A(pr, k, rho)
            if part == "4.14":
                d = Pk1_inv - (Pk_inv * (1 / pr.betas[k]) + outer(pr.phis[k]))
            elif part == "4.15":
                S_ = pr.P0inv
                for i in range(k + 1):
                    S_ = S_ + outer(pr.phis[i]) * rho[i]
                d = Pk1_inv - S_ * (1 / rho[k])
            elif part == "A-recursion":
                d = _A(pr, k, rho) - (_A(pr, k - 1, rho) * (1 / pr.betas[k]) + outer(pr.phis[k]))
            elif part == "base":
                if k > 0:
                    continue
                d = Pk1_inv - (pr.P0inv + outer(pr.phis[0]) * rho[0]) * (1 / rho[0])
            else:  # the induction display, its two links
                lhs = Pk_inv * (1 / pr.betas[k]) + outer(pr.phis[k])
                S1 = pr.P0inv
                for i in range(k):
                    S1 = S1 + outer(pr.phis[i]) * rho[i]
                mid = S1 * (1 / rho[k]) + outer(pr.phis[k]) * (rho[k] / rho[k])
                S2 = S1 + outer(pr.phis[k]) * rho[k]
                d = (lhs - mid) if part == "induction.link1" else (mid - S2 * (1 / rho[k]))
            tot += _fro2(d)
        return Measure(margin=tot, test="==0", quantities={"K": pr.K})

    return fn


R_L1 = {
    p: Relation(f"lemma1.{p}", t, _lemma1(p), trust="exact rational arithmetic")
    for p, t in (
        ("4.14", "P_{k+1}^{-1} = (1/beta_k) P_k^{-1} + phi_k^T phi_k (4.14), P_k = A_{k-1}^{-1} (4.10)"),
        ("4.15", "P_{k+1}^{-1} = (1/rho_k)(P_0^{-1} + sum_{i=0}^k rho_i phi_i^T phi_i) (4.15)"),
        ("A-recursion", "A_k = (1/beta_k) A_{k-1} + phi_k^T phi_k, A_{-1} = P_0^{-1}"),
        ("base", "(4.14) at k = 0: P_1^{-1} = (1/rho_0)(P_0^{-1} + rho_0 phi_0^T phi_0)"),
        (
            "induction.link1",
            "(1/beta_k) P_k^{-1} + phi_k^T phi_k = (1/rho_k)(P_0^{-1} + sum_{i=0}^{k-1} rho_i phi_i^T phi_i) "
            "+ (rho_k/rho_k) phi_k^T phi_k (with (4.15) at k - 1)",
        ),
        ("induction.link2", "... = (1/rho_k)(P_0^{-1} + sum_{i=0}^k rho_i phi_i^T phi_i)"),
    )
}
declare(
    "ch4.vrf.lemma1",
    **SEC4,
    label="Lemma 1",
    equations=("(4.4)", "(4.10)", "(4.14)", "(4.15)"),
    kind="lemma",
    form="identity",
    statement="Let P_0 in P^n, beta_k > 0, rho_k by (4.4), P_k by (4.10). Then for all k >= 0, P_{k+1}^{-1} = "
    "(1/beta_k) P_k^{-1} + phi_k^T phi_k (4.14) = (1/rho_k)(P_0^{-1} + sum_{i=0}^k rho_i phi_i^T phi_i) (4.15).",
    uses=("ch4.vrf.lemma1.proof",),
    fuzzed=[(R_L1["4.14"], VRF_DATA), (R_L1["4.15"], VRF_DATA)],
    doc=doc("Lemma 1.", "As printed.", "Both equalities exactly, beta_k > 0 of every kind.", EXACT_FUZZ),
)
declare(
    "ch4.vrf.lemma1.proof",
    **SEC4,
    label="Lemma 1 (proof)",
    equations=("(4.7)", "(4.10)", "(4.14)", "(4.15)"),
    kind="proof step",
    form="identity",
    statement="It follows from (4.7) that A_k = (1/beta_k) A_{k-1} + phi_k^T phi_k, which, using (4.10), implies "
    "(4.14). (4.14) implies P_1^{-1} = (1/rho_0)(P_0^{-1} + rho_0 phi_0^T phi_0). Induction: P_{k+1}^{-1} = "
    "(1/beta_k) P_k^{-1} + phi_k^T phi_k = (1/rho_k)(P_0^{-1} + sum_{i=0}^{k-1} rho_i phi_i^T phi_i) + (rho_k/rho_k) "
    "phi_k^T phi_k = (1/rho_k)(P_0^{-1} + sum_{i=0}^k rho_i phi_i^T phi_i).",
    fuzzed=[(R_L1[p], VRF_DATA) for p in ("A-recursion", "base", "induction.link1", "induction.link2")],
    doc=doc(
        "The displays of the proof of Lemma 1.",
        "As printed.",
        "Each display exactly, the induction with (4.15) at k - 1 taken from (4.7).",
        EXACT_FUZZ,
    ),
)


# ---- Theorem 3 -------------------------------------------------------------------------------------------------------
def _thm3(printed: bool):
    @guarded
    def fn(b: Any, inputs: Mapping[str, Any]) -> Measure:
        pr = problem(inputs, beta_positive=True)
        ths, _ = _vrf_run(pr)
        tot = Q(0)
        for k in range(pr.K):
            tot += stationarity(J45(pr, k, printed=printed), ths[k + 1])
        return Measure(margin=tot, test="==0", quantities={"K": pr.K})

    return fn


R_T3 = Relation(
    "thm3-minimises-4.5",
    "theta_{k+1} of (4.11)-(4.13) from theta_0, P_0 is the minimiser of (4.5) as printed (||e_k|| in the sum)",
    _thm3(True),
    trust="exact rational arithmetic",
)
R_T3C = Relation(
    "thm3-minimises-4.5-with-e_i",
    "theta_{k+1} of (4.11)-(4.13) is the minimiser of (4.5) with ||e_i||^2",
    _thm3(False),
    trust="exact rational arithmetic",
)
declare(
    "ch4.vrf.thm3",
    **SEC4,
    label="Theorem 3",
    equations=("(4.5)", "(4.11)", "(4.12)", "(4.13)"),
    kind="theorem",
    form="identity",
    statement="Let theta_0 in R^n, P_0 in P^n, phi_k in R^{p x n}, y_k in R^p, beta_k in (0, oo). Then the minimiser "
    "theta_{k+1} of (4.5) is given by theta_{k+1} = theta_k + P_{k+1} phi_k^T (y_k - phi_k theta_k) (4.11), "
    "P_{k+1} = L_k - L_k phi_k^T (I_p + phi_k L_k phi_k^T)^{-1} phi_k L_k (4.12), L_k = beta_k P_k (4.13).",
    uses=("ch4.vrf.quadratic-form", "ch4.vrf.lemma1", "ch4.vrf.thm3.proof.4-12", "ch4.vrf.thm3.proof.4-11"),
    fuzzed=[(R_T3, VRF_DATA)],
    doc=doc(
        "Theorem 3: VRF minimises (4.5).",
        "As printed.",
        "Stationarity of (4.5) as printed at theta_{k+1} of (4.11)-(4.13), exactly, for every k; beta_k > 0 of every "
        "kind, below 1 included.",
        EXACT_FUZZ,
        notes="The summand ||e_k||^2 of (4.5) makes the printed cost depend on the last measurement only (as in "
        "(4.1)); with ||e_i||^2 the theorem holds (ch4.vrf.thm3.corrected).",
    ),
)
declare(
    "ch4.vrf.thm3.corrected",
    **SEC4,
    label="Theorem 3",
    equations=("(4.5)", "(4.11)", "(4.12)", "(4.13)"),
    kind="theorem",
    form="identity",
    statement="Corrected: with (4.5) summing ||y_i - phi_i theta||^2, its minimiser theta_{k+1} is given by "
    "(4.11)-(4.13).",
    corrects="ch4.vrf.thm3",
    uses=(
        "ch4.vrf.quadratic-form.corrected",
        "ch4.vrf.lemma1",
        "ch4.vrf.thm3.proof.4-12",
        "ch4.vrf.thm3.proof.4-11",
    ),
    fuzzed=[(R_T3C, VRF_DATA)],
    doc=doc("Theorem 3 with e_i.", "As stated.", "Exact, fuzzed.", EXACT_FUZZ),
)


@guarded
def _proof412(b: Any, inputs: Mapping[str, Any]) -> Measure:
    pr = problem(inputs, beta_positive=True)
    tot = Q(0)
    P = pr.P0
    for k in range(pr.K):
        _, P1 = vrf_step(pr.theta0, P, pr.phis[k], pr.ys[k], pr.betas[k])
        inv = (P.inv() * (1 / pr.betas[k]) + outer(pr.phis[k])).inv()
        tot += _fro2(inv - P1)
        P = P1
    return Measure(margin=tot, test="==0", quantities={"K": pr.K})


R_412 = Relation(
    "4.12-inversion-lemma",
    "((1/beta_k) P_k^{-1} + phi_k^T phi_k)^{-1} = L_k - L_k phi_k^T (I_p + phi_k L_k phi_k^T)^{-1} phi_k L_k",
    _proof412,
    trust="exact rational arithmetic",
)
declare(
    "ch4.vrf.thm3.proof.4-12",
    **SEC4,
    label="Theorem 3 (proof)",
    equations=("(4.12)", "(4.13)", "(4.14)"),
    kind="proof step",
    form="identity",
    statement="It follows from (4.13), (4.14), and the matrix inversion lemma that P_{k+1} = ((1/beta_k) P_k^{-1} + "
    "phi_k^T phi_k)^{-1} = L_k - L_k phi_k^T (I_p + phi_k L_k phi_k^T)^{-1} phi_k L_k.",
    uses=("ch4.vrf.lemma1",),
    fuzzed=[(R_412, VRF_DATA)],
    doc=doc("The covariance update (4.12).", "As printed.", "Exact, fuzzed.", EXACT_FUZZ),
)


def _proof411(link: int):
    @guarded
    def fn(b: Any, inputs: Mapping[str, Any]) -> Measure:
        pr = problem(inputs, beta_positive=True)
        rho = rho_seq(pr.betas)
        tot = Q(0)
        P = pr.P0
        for k in range(pr.K):
            Ak = _A(pr, k, rho)
            P1 = Ak.inv()  # P_{k+1} (4.10)
            bk = pr.P0inv * pr.theta0 * (1 / rho[k])
            for i in range(k + 1):
                bk = bk + pr.phis[i].transpose() * pr.ys[i] * (rho[i] / rho[k])
            # theta_k: the minimiser at k - 1 (theta_0 at k = 0), theta_k = A_{k-1}^{-1} b_{k-1}
            bkm = pr.P0inv * pr.theta0 * (1 / rho_at(rho, k - 1))
            for i in range(k):
                bkm = bkm + pr.phis[i].transpose() * pr.ys[i] * (rho[i] / rho[k - 1])
            th_k = _A(pr, k - 1, rho).inv() * bkm
            r1 = P1 * bk  # theta_{k+1} = P_{k+1} b_k
            r2 = P1 * (pr.phis[k].transpose() * pr.ys[k] + bkm * (rho_at(rho, k - 1) / rho[k]))
            r3 = P1 * (outer(pr.phis[k]) + P.inv() * (1 / pr.betas[k])) * th_k + P1 * pr.phis[k].transpose() * (
                pr.ys[k] - pr.phis[k] * th_k
            )
            r4 = th_k + P1 * pr.phis[k].transpose() * (pr.ys[k] - pr.phis[k] * th_k)
            pairs = {1: (r1, r2), 2: (r2, r3), 3: (r3, r4)}
            a, c = pairs[link]
            tot += _fro2(a - c)
            P = P1
        return Measure(margin=tot, test="==0", quantities={"K": pr.K})

    return fn


R_411 = [
    Relation(
        f"4.11-chain.link{i}",
        t,
        _proof411(i),
        trust="exact rational arithmetic",
    )
    for i, t in (
        (
            1,
            "P_{k+1}(sum_{i=0}^k (rho_i/rho_k) phi_i^T y_i + (1/rho_k) P_0^{-1} theta_0) = P_{k+1}(phi_k^T y_k + "
            "(rho_{k-1}/rho_k)[sum_{i=0}^{k-1} (rho_i/rho_{k-1}) phi_i^T y_i + (1/rho_{k-1}) P_0^{-1} theta_0])",
        ),
        (2, "... = P_{k+1}(phi_k^T phi_k + (1/beta_k) P_k^{-1}) theta_k + P_{k+1} phi_k^T (y_k - phi_k theta_k)"),
        (3, "... = theta_k + P_{k+1} phi_k^T (y_k - phi_k theta_k)"),
    )
]
declare(
    "ch4.vrf.thm3.proof.4-11",
    **SEC4,
    label="Theorem 3 (proof)",
    equations=("(4.8)", "(4.10)", "(4.11)", "(4.14)"),
    kind="proof step",
    form="identity",
    statement="(4.8), (4.10), and (4.14) imply theta_{k+1} = P_{k+1}(sum_{i=0}^k (rho_i/rho_k) phi_i^T y_i + "
    "(1/rho_k) P_0^{-1} theta_0) = P_{k+1}(phi_k^T y_k + (rho_{k-1}/rho_k)[...]) = P_{k+1}(phi_k^T phi_k + "
    "(1/beta_k) P_k^{-1}) theta_k + P_{k+1} phi_k^T (y_k - phi_k theta_k) = theta_k + P_{k+1} phi_k^T (y_k - phi_k "
    "theta_k).",
    reading="theta_k is the minimiser of J_{k-1} (theta_0 at k = 0), theta_{k+1} = A_k^{-1} b_k.",
    uses=("ch4.vrf.lemma1", "ch4.vrf.quadratic-form.corrected"),
    fuzzed=[(r, VRF_DATA) for r in R_411],
    doc=doc("The chain proving (4.11), link by link.", "As printed.", "Exact, fuzzed.", EXACT_FUZZ),
)


# ---- beta_k = 1/lambda: Theorem 3 includes Proposition 1 ----------------------------------------------------------
@guarded
def _special(b: Any, inputs: Mapping[str, Any]) -> Measure:
    pr = problem(inputs)
    lam = fq(inputs["lam"])
    if not (0 < lam <= 1):
        return Measure(outside="lambda in (0, 1]", test="==0")
    pr.betas = [1 / lam] * pr.K
    th = qvec(inputs["theta"])
    tot = Q(0)
    for k in range(pr.K):
        tot += (J45(pr, k, printed=True)(th) - J41(pr, k, lam, printed=True)(th)) ** 2  # both as printed
        tot += (J45(pr, k, printed=False)(th) - J41(pr, k, lam, printed=False)(th)) ** 2
    tc, Pc, tv, Pv = pr.theta0, pr.P0, pr.theta0, pr.P0
    for k in range(pr.K):
        tc, Pc = crf_step(tc, Pc, pr.phis[k], pr.ys[k], lam)
        tv, Pv = vrf_step(tv, Pv, pr.phis[k], pr.ys[k], 1 / lam)
        tot += _fro2(tc - tv) + _fro2(Pc - Pv)
    return Measure(margin=tot, test="==0", quantities={"K": pr.K, "lambda": lam})


R_SP = Relation(
    "beta=1/lambda",
    "with beta_k = 1/lambda, (4.5) = (4.1) (as printed, and with e_i) and (4.11)-(4.13) = (4.2)-(4.3)",
    _special,
    trust="exact rational arithmetic",
)
declare(
    "ch4.vrf.specialisation",
    **SEC4,
    label="Theorem 3 (remark)",
    equations=("(4.1)", "(4.2)", "(4.3)", "(4.5)", "(4.11)", "(4.12)", "(4.13)"),
    kind="remark",
    form="identity",
    statement="For all k >= 0, let beta_k = 1/lambda. Then (4.5) specializes to (4.1), and (4.11)-(4.13) specialize "
    "to (4.3) and (4.2). Theorem 3 thus includes Proposition 1 as a special case.",
    uses=("ch4.vrf.thm3", "ch4.crf.prop1"),
    fuzzed=[(R_SP, problems(n=(1, 3), p=(1, 2), length=(1, 6), theta=True, extra={"lam": LAM}))],
    doc=doc(
        "VRF with beta_k = 1/lambda is CRF.",
        "As printed.",
        "The costs (printed and read with e_i) and the recursions, exactly.",
        EXACT_FUZZ,
    ),
)

_ = (eye, _lam_in)

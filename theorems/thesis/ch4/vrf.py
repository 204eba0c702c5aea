"""Chapter 4, sections 4.3-4.4 (``ch4.vrf``): the VRF cost (4.5) as printed, the quadratic form
(4.6)-(4.9), Lemma 1 ((4.14), (4.15)) and Theorem 3 (VRF, (4.11)-(4.13)) with its proof.

"theta_{k+1} is the minimiser of J_k" is decided as: the symmetric differences of J_k (evaluated as
printed) vanish at theta_{k+1}, which for a strictly convex quadratic is exactly stationarity, i.e.
minimality.  All in exact rational arithmetic on fuzzed data, with beta_k over (0, oo) (Theorem 3
allows any positive rates) and lambda in (0, 1] (exactly 1 and tiny included).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import flint

from oracles.numerics.exact import qvec
from theorems.engine.claims import Measure, Relation, claim
from theorems.engine.sources import Fuzzed
from theorems.thesis.common.costs import J41, LAM, residual_sq
from theorems.thesis.common.problems import (
    Q,
    crf_step,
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
from theorems.thesis.common.rls_hypotheses import LAMBDA, P0_PD, THEOREM3

SEC4 = {"chapter": 4, "section": "4.4"}


def _fro2(A: flint.fmpq_mat) -> flint.fmpq:
    return sum((A[i, j] ** 2 for i in range(A.nrows()) for j in range(A.ncols())), Q(0))


def J45(pr: Any, k: int, *, printed: bool):
    """(4.5): sum_{i=0}^k (rho_i/rho_k) ||e_k||^2 + (1/rho_k)(theta - theta_0)^T P_0^{-1} (theta - theta_0)."""
    rho = rho_seq(pr.betas)
    P0i = pr.P0inv

    def J(th: flint.fmpq_mat) -> flint.fmpq:
        s = Q(0)
        for i in range(k + 1):
            s += rho[i] / rho[k] * residual_sq(pr, k if printed else i, th)
        return s + quad(th - pr.theta0, P0i) / rho[k]

    return J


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


VRF_DATA = problems(n=(1, 3), p=(1, 2), length=(1, 6), betas="any", allow_below_one=True)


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


claim(
    "ch4.vrf.quadratic-form", **SEC4, label="(4.6)-(4.9)",
    equations=("(4.4)", "(4.5)", "(4.6)", "(4.7)", "(4.8)", "(4.9)"), kind="proof step", form="identity",
    statement="Note that (4.5), J_k(theta) = sum_{i=0}^k (rho_i/rho_k) ||e_k||^2 + (1/rho_k)(theta - theta_0)^T "
    "P_0^{-1} (theta - theta_0), can be written as J_k(theta) = theta^T A_k theta - 2 b_k^T theta + c_k (4.6), with "
    "A_k, b_k, c_k given by (4.7)-(4.9).",
    hypotheses=THEOREM3, checks=[Fuzzed(R_QF, VRF_TH)], title="(4.5) as the quadratic form (4.6)-(4.9).",
    notes="""Both sides at fuzzed theta, exactly, for every k; beta_k > 0 of every kind (below 1 included).

    (4.7)-(4.9) sum phi_i, y_i over i, which is (4.5) with ||e_i||^2: the printed summand ||e_k||^2 is the same index typo as in (4.1).""",
)


claim(
    "ch4.vrf.quadratic-form.corrected", **SEC4, label="(4.6)-(4.9)",
    equations=("(4.4)", "(4.5)", "(4.6)", "(4.7)", "(4.8)", "(4.9)"), kind="proof step", form="identity",
    statement="Corrected: (4.5) with ||y_i - phi_i theta||^2 in the sum equals (4.6) with (4.7)-(4.9).",
    corrects="ch4.vrf.quadratic-form", hypotheses=THEOREM3, checks=[Fuzzed(R_QFC, VRF_TH)],
    title="(4.5) with e_i is (4.6)-(4.9).",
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


claim(
    "ch4.vrf.lemma1", **SEC4, label="Lemma 1", equations=("(4.4)", "(4.10)", "(4.14)", "(4.15)"), kind="lemma",
    form="identity",
    statement="Let P_0 in P^n, beta_k > 0, rho_k by (4.4), P_k by (4.10). Then for all k >= 0, P_{k+1}^{-1} = "
    "(1/beta_k) P_k^{-1} + phi_k^T phi_k (4.14) = (1/rho_k)(P_0^{-1} + sum_{i=0}^k rho_i phi_i^T phi_i) (4.15).",
    uses=("ch4.vrf.lemma1.proof",), hypotheses=THEOREM3,
    checks=[Fuzzed(R_L1["4.14"], VRF_DATA), Fuzzed(R_L1["4.15"], VRF_DATA)], title="Lemma 1.",
    notes="Both equalities exactly, beta_k > 0 of every kind.",
)


claim(
    "ch4.vrf.lemma1.proof", **SEC4, label="Lemma 1 (proof)", equations=("(4.7)", "(4.10)", "(4.14)", "(4.15)"),
    kind="proof step", form="identity",
    statement="It follows from (4.7) that A_k = (1/beta_k) A_{k-1} + phi_k^T phi_k, which, using (4.10), implies "
    "(4.14). (4.14) implies P_1^{-1} = (1/rho_0)(P_0^{-1} + rho_0 phi_0^T phi_0). Induction: P_{k+1}^{-1} = "
    "(1/beta_k) P_k^{-1} + phi_k^T phi_k = (1/rho_k)(P_0^{-1} + sum_{i=0}^{k-1} rho_i phi_i^T phi_i) + (rho_k/rho_k) "
    "phi_k^T phi_k = (1/rho_k)(P_0^{-1} + sum_{i=0}^k rho_i phi_i^T phi_i).",
    hypotheses=THEOREM3,
    checks=[Fuzzed(R_L1[p], VRF_DATA) for p in ("A-recursion", "base", "induction.link1", "induction.link2")],
    title="The displays of the proof of Lemma 1.",
    notes="Each display exactly, the induction with (4.15) at k - 1 taken from (4.7).",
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


claim(
    "ch4.vrf.thm3", **SEC4, label="Theorem 3", equations=("(4.5)", "(4.11)", "(4.12)", "(4.13)"), kind="theorem",
    form="identity",
    statement="Let theta_0 in R^n, P_0 in P^n, phi_k in R^{p x n}, y_k in R^p, beta_k in (0, oo). Then the minimiser "
    "theta_{k+1} of (4.5) is given by theta_{k+1} = theta_k + P_{k+1} phi_k^T (y_k - phi_k theta_k) (4.11), "
    "P_{k+1} = L_k - L_k phi_k^T (I_p + phi_k L_k phi_k^T)^{-1} phi_k L_k (4.12), L_k = beta_k P_k (4.13).",
    uses=("ch4.vrf.quadratic-form", "ch4.vrf.lemma1", "ch4.vrf.thm3.proof.4-12", "ch4.vrf.thm3.proof.4-11"),
    hypotheses=THEOREM3, checks=[Fuzzed(R_T3, VRF_DATA)], title="Theorem 3: VRF minimises (4.5).",
    notes="""Stationarity of (4.5) as printed at theta_{k+1} of (4.11)-(4.13), exactly, for every k; beta_k > 0 of every kind, below 1 included.

    The summand ||e_k||^2 of (4.5) makes the printed cost depend on the last measurement only (as in (4.1)); with ||e_i||^2 the theorem holds (ch4.vrf.thm3.corrected).""",
)


claim(
    "ch4.vrf.thm3.corrected", **SEC4, label="Theorem 3", equations=("(4.5)", "(4.11)", "(4.12)", "(4.13)"),
    kind="theorem", form="identity",
    statement="Corrected: with (4.5) summing ||y_i - phi_i theta||^2, its minimiser theta_{k+1} is given by "
    "(4.11)-(4.13).",
    corrects="ch4.vrf.thm3",
    uses=(
        "ch4.vrf.quadratic-form.corrected",
        "ch4.vrf.lemma1",
        "ch4.vrf.thm3.proof.4-12",
        "ch4.vrf.thm3.proof.4-11",
    ),
    hypotheses=THEOREM3, checks=[Fuzzed(R_T3C, VRF_DATA)], title="Theorem 3 with e_i.",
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


claim(
    "ch4.vrf.thm3.proof.4-12", **SEC4, label="Theorem 3 (proof)", equations=("(4.12)", "(4.13)", "(4.14)"),
    kind="proof step", form="identity",
    statement="It follows from (4.13), (4.14), and the matrix inversion lemma that P_{k+1} = ((1/beta_k) P_k^{-1} + "
    "phi_k^T phi_k)^{-1} = L_k - L_k phi_k^T (I_p + phi_k L_k phi_k^T)^{-1} phi_k L_k.",
    uses=("ch4.vrf.lemma1",), hypotheses=THEOREM3, checks=[Fuzzed(R_412, VRF_DATA)],
    title="The covariance update (4.12).",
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


claim(
    "ch4.vrf.thm3.proof.4-11", **SEC4, label="Theorem 3 (proof)", equations=("(4.8)", "(4.10)", "(4.11)", "(4.14)"),
    kind="proof step", form="identity",
    statement="(4.8), (4.10), and (4.14) imply theta_{k+1} = P_{k+1}(sum_{i=0}^k (rho_i/rho_k) phi_i^T y_i + "
    "(1/rho_k) P_0^{-1} theta_0) = P_{k+1}(phi_k^T y_k + (rho_{k-1}/rho_k)[...]) = P_{k+1}(phi_k^T phi_k + "
    "(1/beta_k) P_k^{-1}) theta_k + P_{k+1} phi_k^T (y_k - phi_k theta_k) = theta_k + P_{k+1} phi_k^T (y_k - phi_k "
    "theta_k).",
    reading="theta_k is the minimiser of J_{k-1} (theta_0 at k = 0), theta_{k+1} = A_k^{-1} b_k.",
    uses=("ch4.vrf.lemma1", "ch4.vrf.quadratic-form.corrected"), hypotheses=THEOREM3,
    checks=[Fuzzed(r, VRF_DATA) for r in R_411], title="The chain proving (4.11), link by link.",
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


claim(
    "ch4.vrf.specialisation", **SEC4, label="Theorem 3 (remark)",
    equations=("(4.1)", "(4.2)", "(4.3)", "(4.5)", "(4.11)", "(4.12)", "(4.13)"), kind="remark", form="identity",
    statement="For all k >= 0, let beta_k = 1/lambda. Then (4.5) specializes to (4.1), and (4.11)-(4.13) specialize "
    "to (4.3) and (4.2). Theorem 3 thus includes Proposition 1 as a special case.",
    about=("ch4.vrf.thm3", "ch4.crf.prop1"), hypotheses=[P0_PD, LAMBDA],
    checks=[Fuzzed(R_SP, problems(n=(1, 3), p=(1, 2), length=(1, 6), theta=True, extra={"lam": LAM}))],
    title="VRF with beta_k = 1/lambda is CRF.",
    notes="The costs (printed and read with e_i) and the recursions, exactly.",
)


_ = (eye, _lam_in)

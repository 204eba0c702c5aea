"""Chapter 6, section 6.3: Corollary 1 ((6.10)-(6.13)), the classical least-squares result, and the
remark of section 6.4 on the constant regularisation of its cost.

"theta_{k+1} = argmin (6.10) is given by (6.12)-(6.13)" is decided as stationarity of (6.10),
evaluated as printed, at the recursion's theta_{k+1}, exactly, for every k; lambda over (0, 1]
(1, tiny and near 1 included).
"""

from __future__ import annotations

from collections.abc import Mapping
from fractions import Fraction
from typing import Any

import flint

from oracles.numerics.exact import qvec
from theorems.engine.claims import Measure, Relation, claim, hypothesis
from theorems.engine.sources import Fuzzed, Given
from theorems.thesis.common.costs import LAM, residual_sq
from theorems.thesis.common.problems import Q, crf_step, fq, guarded, outer, problem, problems, quad, stationarity

SEC = {"chapter": 6, "section": "6.3", "label": "Corollary 1"}
DATA = problems(n=(1, 3), p=(1, 2), length=(1, 6), theta=True, extra={"lam": LAM})


@hypothesis("lambda in (0, 1]", "Corollary 1: lambda in (0, 1]")
def h_lam(b: Any, inputs: Mapping[str, Any]) -> bool:
    lam = fq(inputs["lam"])
    return 0 < lam <= 1


@hypothesis("P_0 positive definite", "Corollary 1: P_0 in R^{n x n} is positive definite")
def h_p0(b: Any, inputs: Mapping[str, Any]) -> bool:
    from oracles.numerics.exact import is_pd

    return is_pd(flint.fmpq_mat([[fq(x) for x in r] for r in inputs["P0"]]))


H = (h_lam, h_p0)


def J610(pr: Any, k: int, lam: flint.fmpq, reg_power: int | None = None):
    """(6.10): sum_{i=0}^k lam^{k-i} (y_i - phi_i theta)^T (y_i - phi_i theta) + lam^k (theta - theta_0)^T P_0^{-1}
    (theta - theta_0); ``reg_power`` replaces the printed exponent ``k`` of the regulariser."""
    P0i = pr.P0inv
    rp = k if reg_power is None else reg_power

    def J(th: flint.fmpq_mat) -> flint.fmpq:
        s = Q(0)
        for i in range(k + 1):
            s += lam ** (k - i) * residual_sq(pr, i, th)
        return s + lam**rp * quad(th - pr.theta0, P0i)

    return J


def _rel(mode: str):
    @guarded
    def fn(b: Any, inputs: Mapping[str, Any]) -> Measure:
        pr = problem(inputs)
        lam = fq(inputs["lam"])
        th, P = pr.theta0, pr.P0 * (lam if mode == "start-lam-P0" else 1)
        tot = Q(0)
        for k in range(pr.K):
            th, P = crf_step(th, P, pr.phis[k], pr.ys[k], lam)  # (6.12)-(6.13) = (4.2)-(4.3) as printed
            J = J610(pr, k, lam, reg_power=k + 1 if mode == "lam^(k+1)" else None)
            tot += stationarity(J, th)
        return Measure(margin=tot, test="==0", quantities={"K": pr.K, "lambda": lam})

    return fn


R_C1 = Relation(
    "6.12-6.13-minimise-6.10",
    "theta_{k+1} of (6.12)-(6.13) from theta_0, P_0 is the minimiser of (6.10) as printed (lam^k on the regulariser), "
    "for every k",
    _rel("printed"),
    trust="exact rational arithmetic",
)
R_C1A = Relation(
    "6.12-6.13-minimise-6.10-with-lam^(k+1)",
    "theta_{k+1} of (6.12)-(6.13) from theta_0, P_0 is the minimiser of (6.10) with lam^(k+1) on the regulariser ((4.1))",
    _rel("lam^(k+1)"),
    trust="exact rational arithmetic",
)
R_C1B = Relation(
    "6.12-6.13-from-lam-P0-minimise-6.10",
    "theta_{k+1} of (6.12)-(6.13) started from lambda P_0 is the minimiser of (6.10) as printed",
    _rel("start-lam-P0"),
    trust="exact rational arithmetic",
)
WITNESS = {"P0": [[1]], "theta0": [0], "phis": [[[1]]], "ys": [[1]], "lam": Fraction(1, 2), "theta": [0]}


claim(
    "ch6.cor1.theorem", **SEC, equations=("(6.10)", "(6.11)", "(6.12)", "(6.13)"), kind="corollary",
    form="identity",
    statement="Let lambda in (0, 1], theta_0 in R^n, P_0 positive definite, y_k in R^p, phi_k in R^{p x n}, and define "
    "J_k by Jbar_k(theta) = sum_{i=0}^k lambda^{k-i} (y_i - phi_i theta)^T (y_i - phi_i theta) + lambda^k (theta - "
    "theta_0)^T P_0^{-1} (theta - theta_0) (6.10). Then J_k is quadratic and strictly convex ..., theta_{k+1} = argmin "
    "Jbar_k (6.11), and theta_{k+1} = theta_k + P_{k+1} phi_k^T (y_k - phi_k theta_k) (6.12), P_{k+1} = (1/lambda) P_k - "
    "(1/lambda) P_k phi_k^T (lambda I_p + phi_k P_k phi_k^T)^{-1} phi_k P_k (6.13).",
    reading="J_k and Jbar_k name the same cost; the recursion starts from the theta_0, P_0 of (6.10).",
    hypotheses=H,
    checks=[
        Fuzzed(R_C1, DATA, shrink_steps=3),
        Given(R_C1, WITNESS, "n = p = 1, P_0 = 1, theta_0 = 0, phi_0 = y_0 = 1, lambda = 1/2"),
    ],
    title="Corollary 1 as printed.",
    notes="""Stationarity of (6.10) at the recursion's theta_{k+1}, exactly, every k; and one given instance.

    (6.13) gives P_{k+1}^{-1} = lambda^{k+1} P_0^{-1} + sum_i lambda^{k-i} phi_i^T phi_i, the Hessian of (4.1), whose regulariser is lambda^{k+1}; (6.10) prints lambda^k. For lambda < 1 the printed recursion does not minimise the printed cost: at k = 0 the minimiser of (6.10) is (P_0^{-1} + phi_0^T phi_0)^{-1}(P_0^{-1} theta_0 + phi_0^T y_0) (1/2 in the instance), (6.12)-(6.13) give 2/3. At lambda = 1 the two agree.""",
)


claim(
    "ch6.cor1.theorem.corrected", **SEC, equations=("(6.10)", "(6.12)", "(6.13)"), kind="corollary",
    form="identity",
    statement="Corrected: with lambda^{k+1} on the regulariser of (6.10) (the cost (4.1) of Proposition 1), (6.12)-(6.13) "
    "from theta_0, P_0 give its minimiser; equivalently, (6.10) as printed is minimised by (6.12)-(6.13) started from "
    "lambda P_0.",
    corrects="ch6.cor1.theorem", hypotheses=H, checks=[Fuzzed(R_C1A, DATA), Fuzzed(R_C1B, DATA)],
    title="Corollary 1 with the regulariser of (4.1), or the recursion started from lambda P_0.",
)


@guarded
def _rel_convex(b: Any, inputs: Mapping[str, Any]) -> Measure:
    pr = problem(inputs)
    lam = fq(inputs["lam"])
    th = qvec(inputs["theta"])
    worst = None
    for k in range(pr.K):
        H_ = pr.P0inv * lam**k
        for i in range(k + 1):
            H_ = H_ + outer(pr.phis[i]) * lam ** (k - i)
        rhs = pr.P0inv * pr.theta0 * lam**k
        for i in range(k + 1):
            rhs = rhs + pr.phis[i].transpose() * pr.ys[i] * lam ** (k - i)
        x = H_.solve(rhs)
        if th == x:
            continue
        J = J610(pr, k, lam)
        d = J(th) - J(x)
        worst = d if worst is None or d < worst else worst
    if worst is None:
        return Measure(outside="theta is the minimiser at every k", test=">0")
    return Measure(margin=worst, test=">0", quantities={"smallest Jbar_k(theta) - min Jbar_k": worst})


R_CVX = Relation(
    "6.10-strictly-convex",
    "Jbar_k(theta) > Jbar_k(theta*) for theta != theta* = the solution of the normal equations of (6.10)",
    _rel_convex,
    trust="exact rational arithmetic",
)


claim(
    "ch6.cor1.convex", **SEC, equations=("(6.10)", "(6.11)"), kind="corollary", form="inequality",
    statement="Then, for all k >= 0, J_k is quadratic and strictly convex, and thus has a unique global minimizer, which "
    "is also the only local minimizer.",
    hypotheses=H, checks=[Fuzzed(R_CVX, DATA)], title="Corollary 1: (6.10) is strictly convex.",
    notes="Exact, fuzzed: every other point has a larger cost than the normal equations' solution.",
)


@guarded
def _rel_constant_r(b: Any, inputs: Mapping[str, Any]) -> Measure:
    from theorems.thesis.common.matrix_forgetting import cost61

    pr = problem(inputs)
    lam = fq(inputs["lam"])
    th = qvec(inputs["theta"])
    tot = Q(0)
    P0i = pr.P0inv
    for k in range(pr.K):
        Qs = [[[lam ** (-i) if r == c else 0 for c in range(pr.p)] for r in range(pr.p)] for i in range(k + 1)]
        J6 = cost61(inputs["phis"][: k + 1], inputs["ys"][: k + 1], Qs, P0i, pr.theta0, th)  # (6.1): R_k = P_0^{-1}
        tot += (J610(pr, k, lam)(th) / lam**k - J6) ** 2
    return Measure(margin=tot, test="==0", quantities={"K": pr.K})


R_CR = Relation(
    "6.10-as-6.1-with-constant-R",
    "lambda^{-k} Jbar_k(theta) = J_k(theta) of (6.1) with Q_i = lambda^{-i} I_p, R_k = P_0^{-1}, alpha_k = theta_0 for "
    "every k (so R_k - R_{k-1} = 0)",
    _rel_constant_r,
    trust="exact rational arithmetic",
)


claim(
    "ch6.cor1.constant-r", chapter=6, section="6.4", label="Corollary 1 (remark)",
    equations=("(6.1)", "(6.9)", "(6.10)"), kind="remark", form="identity",
    statement="In Corollary 1, the matrix inversion lemma was used to replace the n x n inverse with a p x p inverse. As "
    "can be seen in the proof of Corollary 1, this reduction in complexity was because R_k is equal to a constant, "
    "namely P_0^{-1}, for all k >= 0, and thus the term R_k - R_{k-1} vanishes.",
    reading="No proof of Corollary 1 is printed; read as: (6.10), scaled by lambda^{-k}, is the cost (6.1) with Q_i = "
    "lambda^{-i} I_p, R_k = P_0^{-1} and alpha_k = theta_0 (a positive scaling keeps the minimiser).",
    hypotheses=H, checks=[Fuzzed(R_CR, DATA)],
    title="Section 6.4: (6.10) is (6.1) with the constant R_k = P_0^{-1}.",
    notes="""As printed (the text refers to a proof it does not print).

    The scaled cost equals (6.1) with those weights, exactly, at drawn theta, every k.

    With these weights Proposition 3 gives P_1^{-1} = P_0^{-1} + phi_0^T phi_0, not lambda P_0^{-1} + phi_0^T phi_0 of (6.13): the remark holds, Corollary 1 as printed does not (ch6.cor1.theorem).""",
)

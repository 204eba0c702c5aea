"""Chapter 4, section 4.5.2: Definition 4 and Theorem 5 (4.19) with its constant M and proof chain.

``O(.)`` statements are decided in the finite-k form with the explicit constants the proofs give
(M = ||P_0^{-1} theta~_0|| / alpha, K = N + 1), in exact rational arithmetic; the rates of
Corollary 4.1 are also fitted over a long run with a confidence interval; the sums and products
the proofs evaluate are proved with sympy and z3.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from oracles.numerics.exact import lam_max, lam_min
from theorems.engine.claims import Measure, Relation, claim
from theorems.engine.sources import Fuzzed, Given
from theorems.thesis.common.problems import (
    M_sum,
    Q,
    given_data,
    guarded,
    outer,
    problem,
    rho_seq,
    s_l,
    scaled_problems,
    sqn,
    vrf_errors,
    worst,
    xi,
)
from theorems.thesis.common.rls_hypotheses import SQUARE_REGRESSOR, THEOREM4

SEC = {"chapter": 4, "section": "4.5.2"}

# ---- Theorem 5 -------------------------------------------------------------------------------------------------------
#: Theorem 4's data (Theorem 5 and its proof are "under the assumptions of Theorem 4"): persistent, N >= 1 up to the
#: longest window the horizon allows, beta_k >= 1 of every kind, horizons 8/50/100
PE = scaled_problems(n=(1, 3), p=(1, 2), ys=False, theta=True, betas="any")
PE_SQUARE = scaled_problems(n=(1, 2), ys=False, theta=True, betas="any", square=True)
REACH = (
    "reach: persistent sequences (Definition 3) with windows N = 1 up to 3/12/24 and horizons up to 8/50/100 steps "
    "(quick/standard/deep), rank-one regressors (p < n), window eigenvalues over six decades, alpha up to the tight "
    "lower bound, beta_k exactly 1, 1 + 2^-60, up to 1000, with convergent and divergent products; "
    "hypothesis.target toward the smallest slack"
)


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


THM5 = {
    **SEC,
    "label": "Theorem 5",
    "equations": ("(4.19)",),
    "kind": "theorem",
    "form": "asymptotic",
}


claim(
    "ch4.rate.thm5", **THM5,
    statement="Under the assumptions and notation of Theorem 4, ||theta~_k|| ~ O(1 / sum_{i=0}^{xi(k,N)-1} "
    "rho_{i(N+1)}) (4.19) [proof: with M = ||P_0^{-1} theta~_0|| / alpha].",
    reading="O(.) as defined in section 4.2 (exists M, K with a_k <= M b_k for k >= K), checked with the printed "
    "M and K = N + 1 (the bound is infinite before).  Theorem 4's assumptions as printed, (phi_k) in R^{n x m} with "
    "y_k = phi_k theta, typecheck only for square regressors (ch4.convergence.regressor-shape): the theorem rests on "
    "that formula and its own evidence is on p = n; the meaningful reading is ch4.rate.thm5.corrected.",
    uses=(
        "ch4.convergence.regressor-shape",
        "ch4.convergence.thm4.proof.error-recursion",
        "ch4.rate.lemma2",
        "ch4.rate.thm5.proof.lemma2-bound",
        "ch4.rate.thm5.proof.chain",
    ),
    hypotheses=[*THEOREM4, SQUARE_REGRESSOR],
    checks=[Fuzzed(R_T5, PE_SQUARE, note=REACH.replace("rank-one regressors (p < n)", "square regressors"))],
    title="Theorem 5 (4.19) as printed, with its constant M.",
    notes="""The finite-k inequality with the printed M for every k >= N + 1, exactly, on fuzzed persistent square regressors (p = n = 1, 2), beta_k >= 1 of every kind; horizons up to 8/50/100 steps, windows N = 1 up to 3/12/24.

    Headline ill-formed: it rests on ch4.convergence.regressor-shape through Theorem 4's assumptions.""",
)


claim(
    "ch4.rate.thm5.corrected", **THM5,
    statement="Corrected: under the assumptions of Theorem 4 with (phi_k) in R^{p x n} (ch4.convergence.thm4.corrected), "
    "||theta~_k|| ~ O(1 / sum_{i=0}^{xi(k,N)-1} rho_{i(N+1)}) (4.19), with M = ||P_0^{-1} theta~_0|| / alpha.",
    reading="O(.) as defined in section 4.2, checked with the printed M and K = N + 1 (the bound is infinite before).",
    corrects="ch4.rate.thm5",
    uses=(
        "ch4.convergence.regressor-shape.corrected",
        "ch4.convergence.thm4.proof.error-recursion",
        "ch4.rate.lemma2",
        "ch4.rate.thm5.proof.lemma2-bound",
        "ch4.rate.thm5.proof.chain",
    ),
    hypotheses=THEOREM4,
    checks=[
        Given(R_T5, given_data(60, "crf"), "the given cyclic sequence, beta_k = 2, 60 steps"),
        Given(R_T5, given_data(60, "rls"), "the given cyclic sequence, beta_k = 1, 60 steps"),
        Fuzzed(R_T5, PE, note=REACH),
    ],
    title="Theorem 5 (4.19) with p x n regressors and its constant M.",
    notes="""The finite-k inequality with the printed M for every k >= N + 1, exactly, on fuzzed persistent data (beta_k >= 1 of every kind) and on the given cyclic sequence over 60 steps.  Reach: windows N = 1 up to 3/12/24, horizons up to 8/50/100 steps, rank-one regressors (p < n), window eigenvalues over six decades, beta_k from exactly 1 to 1000 with convergent and divergent products.

    The printed M works although the printed chain has a false link (ch4.rate.thm5.proof.chain): the corrected chain gives ||theta~_k|| <= ||P_0^{-1} theta~_0|| / (lambda_min(P_0^{-1}) + alpha s_l) <= M / s_l.""",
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


claim(
    "ch4.rate.thm5.proof.lemma2-bound", **SEC, label="Theorem 5 (proof)", equations=("(4.18)",), kind="proof step",
    form="inequality",
    statement="From Lemma 2, for all k >= 0, lambda_min(P_0^{-1}) + alpha sum_{i=0}^{xi(k,N)-1} rho_{i(N+1)} <= "
    "lambda_min(P_0^{-1} + sum_{i=0}^k rho_i phi_k^T phi_k).",
    uses=("ch4.rate.lemma2",), hypotheses=THEOREM4, checks=[Fuzzed(R_LB, PE, note=REACH)],
    title="The Lemma-2 bound in the proof of Theorem 5.",
    notes="""As printed: phi_k inside the sum over i.

    Arb eigenvalues of exact matrices on fuzzed persistent data.

    With phi_k the sum is (sum_i rho_i) phi_k^T phi_k, of rank p: for p < n its lambda_min does not grow. The index must be phi_i (then it is Lemma 2 with a_i = rho_i and Weyl's inequality).""",
)


claim(
    "ch4.rate.thm5.proof.lemma2-bound.corrected", **SEC, label="Theorem 5 (proof)", equations=("(4.18)",),
    kind="proof step", form="inequality",
    statement="Corrected: lambda_min(P_0^{-1}) + alpha sum_{i=0}^{xi(k,N)-1} rho_{i(N+1)} <= lambda_min(P_0^{-1} + "
    "sum_{i=0}^k rho_i phi_i^T phi_i).",
    corrects="ch4.rate.thm5.proof.lemma2-bound", hypotheses=THEOREM4, checks=[Fuzzed(R_LBC, PE, note=REACH)],
    title="The bound with phi_i.",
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


claim(
    "ch4.rate.thm5.proof.chain", **SEC, label="Theorem 5 (proof)", equations=("(4.19)",), kind="proof step",
    form="inequality",
    statement="||theta~_k|| <= ||P_k|| ||P_0^{-1} theta~_0|| <= ||P_0^{-1} theta~_0|| / lambda_min ||P_k^{-1}|| = "
    "(||P_0^{-1} theta~_0|| / lambda_min(P_0^{-1})) (1 + (alpha / lambda_min(P_0^{-1})) sum_{i=0}^{xi(k,N)-1} "
    "rho_{i(N+1)})^{-1} <= M (sum_{i=0}^{xi(k,N)-1} rho_{i(N+1)})^{-1}.",
    reading="'lambda_min ||P_k^{-1}||' is read as lambda_min(P_k^{-1}).",
    uses=("ch4.rate.thm5.proof.lemma2-bound",), hypotheses=THEOREM4,
    checks=[
        Given(
            R_T5C["link3-le"],
            {
                "P0": [[1]],
                "theta0": [0],
                "theta": [1],
                "phis": [[[1]], [[1]], [[1]]],
                "N": 1,
                "alpha": 2,
                "betas": [10, 10, 10],
            },
            "n = p = 1, phi_k = 1, beta_k = 10, N = 1, alpha = 2, theta~_0 = -1",
            instance=False,
        ),
        *[Fuzzed(R_T5C[k], PE, note=REACH) for k in ("link1", "link2", "link3-eq", "link3-le", "link4")],
    ],
    title="The chain of the proof of Theorem 5, link by link.",
    notes="""As printed (the third link as the equality printed and, weaker, as '<=').

    Each link on fuzzed persistent data, beta_k >= 1 of every kind; Arb eigenvalues of exact matrices.

    lambda_min(P_k^{-1}) = lambda_min(P_0^{-1} + M_{k-1}) / rho_{k-1}: with forgetting P_k does not shrink, so the third link fails even as '<='.  The first link silently drops 1/rho_{k-1} (theta~_k = rho_{k-1}^{-1} P_k P_0^{-1} theta~_0); keeping it, the chain closes: see the corrected form.""",
)


claim(
    "ch4.rate.thm5.proof.chain.corrected", **SEC, label="Theorem 5 (proof)", equations=("(4.19)",),
    kind="proof step", form="inequality",
    statement="Corrected: ||theta~_k|| <= ||(P_0^{-1} + sum_{i<k} rho_i phi_i^T phi_i)^{-1}|| ||P_0^{-1} theta~_0|| "
    "= ||P_0^{-1} theta~_0|| / lambda_min(P_0^{-1} + sum_{i<k} rho_i phi_i^T phi_i) <= ||P_0^{-1} theta~_0|| / "
    "(lambda_min(P_0^{-1}) + alpha s_{l,xi(k,N)}) <= M / s_{l,xi(k,N)}.",
    corrects="ch4.rate.thm5.proof.chain", hypotheses=THEOREM4,
    checks=[Fuzzed(R_T5C[k], PE, note=REACH) for k in ("c1", "c2", "link4")],
    title="The chain with 1/rho_{k-1} kept.",
)

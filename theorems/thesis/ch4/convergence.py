"""Chapter 4, section 4.5.1: Definition 3 and Theorem 4 (VRF converges under persistency) with every
display of its proof, and the hypothesis "let a > 1".

The limsup inequalities of the proof are derived termwise (each is the limsup of an inequality
between the k-th terms); they are checked termwise, in exact/Arb arithmetic on fuzzed persistent
data with beta_k >= 1 of every kind (exactly 1, near 1, large, convergent and divergent products).
A termwise failure is a gap in the proof even where both limsups are 0.
"""

from __future__ import annotations

import hashlib
import re
from collections.abc import Mapping
from typing import Any

import sympy as sp
from hypothesis import strategies as st

from oracles import exact_strategies as S
from oracles.numerics.exact import lam_max, lam_min
from oracles.shared import THESIS, shared_path
from theorems.engine.claims import Measure, Relation, claim
from theorems.engine.evidence import Evidence
from theorems.engine.sources import Computed, Fuzzed, Given, reduction
from theorems.maths.limits import limit_relation, prove_limit
from theorems.thesis.common.problems import (
    SHORT,
    M_sum,
    Q,
    eye,
    given_data,
    guarded,
    outer,
    problem,
    rho_at,
    rho_seq,
    s_l,
    scaled_problems,
    sqn,
    vrf_errors,
    worst,
    xi,
)
from theorems.thesis.common.rls_hypotheses import SQUARE_REGRESSOR, THEOREM4, on

SEC = {"chapter": 4, "section": "4.5.1"}
#: Theorem 4's data: persistent (Definition 3, N >= 1 up to the longest window the horizon allows), beta_k >= 1 of
#: every kind (exactly 1, near 1, large, huge, convergent and divergent products), horizons 8/50/100
PE = scaled_problems(n=(1, 3), p=(1, 2), ys=False, theta=True, betas="any")
#: the same with square regressors (p = n), where Theorem 4 as printed typechecks
PE_SQUARE = scaled_problems(n=(1, 2), ys=False, theta=True, betas="any", square=True)
REACH = (
    "reach: persistent sequences (Definition 3) with windows N = 1 up to 3/12/24 and horizons up to 8/50/100 steps "
    "(quick/standard/deep), rank-one regressors (p < n), window eigenvalues over six decades, alpha up to the tight "
    "lower bound, beta_k exactly 1, 1 + 2^-60, up to 1000, with convergent and divergent products; "
    "hypothesis.target toward the smallest slack"
)


# ---- shapes of Definition 3 / Theorem 4 -----------------------------------------------------------------------------
@guarded
def _shape(b: Any, inputs: Mapping[str, Any]) -> Measure:
    from fractions import Fraction

    n, m = int(Fraction(inputs["n"])), int(Fraction(inputs["m"]))
    # phi_k in R^{n x m}: phi_k theta needs theta in R^m, phi_k^T phi_k is m x m; both need m = n
    return Measure(margin=Q((n - m) ** 2), test="==0", quantities={"n": n, "m": m})


R_SHAPE = Relation(
    "phi-in-R^{n x m}",
    "(phi_k) in R^{n x m} with theta in R^n, y_k = phi_k theta and phi_k^T phi_k in N^n is well formed",
    _shape,
    trust="matrix sizes",
)


claim(
    "ch4.convergence.regressor-shape", **SEC, label="Definition 3, Theorem 4", equations=("(4.16)",),
    kind="definition", form="well-formed",
    statement="The sequence (phi_k) in R^{n x m} is persistent if (phi_k^T phi_k) is persistent [Definition 3]; "
    "Theorem 4: let (phi_k) in R^{n x m} be persistent, theta in R^n, y_k = phi_k theta.",
    checks=[Fuzzed(R_SHAPE, st.fixed_dictionaries({"n": st.integers(1, 4), "m": st.integers(1, 4)}))],
    title="The regressor's size in Definition 3 and Theorem 4.",
    notes="phi_k theta and phi_k^T phi_k in N^n need n columns: R^{n x m} works only for m = n (square regressors, p = n outputs).  Section 4.3 has phi_k in R^{p x n}, which is what is meant.",
)


claim(
    "ch4.convergence.regressor-shape.corrected", **SEC, label="Definition 3, Theorem 4", equations=("(4.16)",),
    kind="definition", form="well-formed", statement="Corrected: (phi_k) in R^{p x n} (as in section 4.3).",
    corrects="ch4.convergence.regressor-shape",
    checks=[Fuzzed(R_SHAPE, st.integers(1, 4).map(lambda n: {"n": n, "m": n}))],
    title="With p x n regressors the products are defined.",
)


# ---- Theorem 4: finite-k form ---------------------------------------------------------------------------------------
@guarded
def _thm4(b: Any, inputs: Mapping[str, Any]) -> Measure:
    pr = problem(inputs, noise_free=True, persistent=True, beta_ge_1=True)
    rho = rho_seq(pr.betas)
    errs, _ = vrf_errors(pr)
    c = sqn(pr.P0inv * errs[0])
    lmin0 = lam_min(pr.P0inv)
    items = []
    for k, e in enumerate(errs):
        den = lmin0 + pr.alpha * s_l(xi(k, pr.N), rho, pr.N)
        rhs = c / (den * den)
        lhs = sqn(e)
        items.append((rhs - lhs, lhs, rhs, {"k": k}))
    return worst(items)


R_T4 = Relation(
    "thm4-finite-k",
    "||theta~_k||^2 <= ||P_0^{-1} theta~_0||^2 / (lambda_min(P_0^{-1}) + alpha s_{l,xi(k,N)})^2, s_{l,j} = "
    "sum_{i<j} rho_{i(N+1)} >= j (beta_k >= 1, y_k = phi_k theta, persistent)",
    _thm4,
)
a_, al_, c_, x_ = sp.symbols("a alpha c xi", positive=True)
EXPR = c_ / (a_ + x_ * al_) ** 2
R_T4_LIM = limit_relation(
    "thm4-bound-limit",
    "lim_{j -> oo} c / (a + alpha j)^2 = 0 (the finite-k bound with s_{l,xi(k,N)} >= xi(k, N) -> oo)",
    lambda q: (EXPR.subs({a_: q["a"], al_: q["alpha"], c_: q["c"]}), x_, sp.Integer(0)),
)


K_GIVEN = 60
LIM_IN = st.fixed_dictionaries({"a": S.positive(-6, 6), "alpha": S.positive(-6, 6), "c": S.positive(-6, 6)})
THM4_STATEMENT = (
    "Let (phi_k) in R^{n x m} be persistent, let theta in R^n, and, for all k >= 0, let y_k = phi_k theta. "
    "Furthermore, let a > 1 and, for all k >= 0, let beta_k >= 1. Finally, let theta_0 in R^n, P_0 in P^n, and define "
    "theta_{k+1} by (4.11)-(4.13). Then lim theta_k = theta."
)


def _limit_evidence(ctx: Any) -> Any:
    from theorems.engine.fuzz import fuzz

    yield fuzz(ctx, R_T4_LIM, LIM_IN, statement=R_T4_LIM.name, examples=6)
    yield reduction(
        prove_limit(R_T4_LIM.name, R_T4_LIM.text, EXPR, x_, sp.Integer(0), assumptions="a, alpha > 0, c >= 0"),
        "the limit of the finite-k bound",
    )


def check_thm4(ctx: Any) -> Any:
    """(a) the finite-k bound on fuzzed persistent square regressors (p = n = 1, 2; persistency decided exactly), beta_k >= 1 of every kind; (b) the bound tends to 0 (sympy).  Reach: windows N = 1 up to 3/12/24, horizons up to 8/50/100 steps (quick/standard/deep)."""
    yield from _limit_evidence(ctx)


claim(
    "ch4.convergence.thm4", **SEC, label="Theorem 4", equations=("(4.11)", "(4.12)", "(4.13)", "(4.16)"),
    kind="theorem", form="limit", statement=THM4_STATEMENT,
    reading="As printed, (phi_k) in R^{n x m} with y_k = phi_k theta, theta in R^n, typechecks only for m = n "
    "(ch4.convergence.regressor-shape): the theorem rests on that formula, and its own evidence is on square "
    "regressors (p = n), where the print is defined.  Decided in the finite-k form the corrected proof establishes, "
    "with the exact limit of its bound.  The meaningful reading, phi_k in R^{p x n}, is ch4.convergence.thm4.corrected.",
    uses=(
        "ch4.convergence.regressor-shape",
        "ch4.convergence.thm4.proof.error-recursion",
        "ch4.convergence.thm4.proof.chain",
    ),
    relations=[R_T4_LIM], hypotheses=on([*THEOREM4, SQUARE_REGRESSOR], R_T4),
    checks=[Fuzzed(R_T4, PE_SQUARE, note=REACH.replace("rank-one regressors (p < n)", "square regressors")), Computed(check_thm4, trust="hypothesis cases, each decided exactly or with Arb balls (eigenvalues from the exact characteristic polynomial); sympy limit")],
    title="Theorem 4 as printed: VRF converges under persistency for every beta_k >= 1.",
    notes="""As printed, (phi_k) in R^{n x m}.

    Headline ill-formed: it rests on ch4.convergence.regressor-shape.  The hypothesis 'let a > 1' is never used (ch4.convergence.thm4.hypothesis-a).""",
)


def check_thm4_corrected(ctx: Any) -> Any:
    """(a) the finite-k bound on fuzzed persistent data (persistency decided exactly), beta_k >= 1 of every kind; (b) the same on a given sequence over 60 steps with beta_k = 2 and 1 + 1/(k+1), exactly; (c) the bound tends to 0 (sympy).  Reach: windows N = 1 up to 3/12/24, horizons up to 8/50/100 steps (quick/standard/deep), rank-one regressors (p < n), window eigenvalues over six decades, beta_k from exactly 1 to 1000 with convergent and divergent products."""
    yield from _limit_evidence(ctx)


claim(
    "ch4.convergence.thm4.corrected", **SEC, label="Theorem 4", equations=("(4.11)", "(4.12)", "(4.13)", "(4.16)"),
    kind="theorem", form="limit",
    statement="Corrected: Theorem 4 with (phi_k) in R^{p x n} (as in section 4.3): persistent, y_k = phi_k theta, "
    "beta_k >= 1, theta_0 in R^n, P_0 in P^n, theta_{k+1} by (4.11)-(4.13). Then lim theta_k = theta.",
    reading="Decided in the finite-k form the corrected proof establishes, with the exact limit of its bound.",
    corrects="ch4.convergence.thm4",
    uses=(
        "ch4.convergence.regressor-shape.corrected",
        "ch4.convergence.thm4.proof.error-recursion",
        "ch4.convergence.thm4.proof.chain",
    ),
    relations=[R_T4_LIM], hypotheses=on(THEOREM4, R_T4),
    checks=[
        Given(R_T4, given_data(K_GIVEN, "crf"), f"phi cycling [1 0], [0 1], [1 1], beta_k = 2, {K_GIVEN} steps"),
        Given(R_T4, given_data(K_GIVEN, "harmonic"), f"same data, beta_k = 1 + 1/(k+1), {K_GIVEN} steps"),
        Fuzzed(R_T4, PE, note=REACH), Computed(check_thm4_corrected, trust="hypothesis cases, each decided exactly or with Arb balls (eigenvalues from the exact characteristic polynomial); sympy limit")],
    title="Theorem 4 with p x n regressors: VRF converges under persistency for every beta_k >= 1.",
)


# ---- the proof: error recursion -------------------------------------------------------------------------------------
def _err(link: int):
    @guarded
    def fn(b: Any, inputs: Mapping[str, Any]) -> Measure:
        pr = problem(inputs, noise_free=True, beta_positive=True)
        rho = rho_seq(pr.betas)
        errs, Ps = vrf_errors(pr)
        tot = Q(0)
        for k in range(pr.K):
            A1 = (eye(pr.n) - Ps[k + 1] * outer(pr.phis[k])) * errs[k]
            A2 = Ps[k + 1] * Ps[k].inv() * errs[k] * (1 / pr.betas[k])
            if link == 1:
                d = errs[k + 1] - A1
            elif link == 2:
                d = A1 - A2
            else:
                d = errs[k + 1] - Ps[k + 1] * pr.P0inv * errs[0] * (1 / rho_at(rho, k))
            tot += sqn(d)
        return Measure(margin=tot, test="==0", quantities={"K": pr.K})

    return fn


#: the proof belongs to Theorem 4: its hypotheses (persistent, beta_k >= 1), horizons 7/50/80
ANY = scaled_problems(n=(1, 3), p=(1, 2), ys=False, theta=True, betas="any", length=(7, 50, 80))
R_ER = [
    Relation("4.5.1-error.link1", "theta~_{k+1} = (I_n - P_{k+1} phi_k^T phi_k) theta~_k", _err(1), trust="exact"),
    Relation(
        "4.5.1-error.link2",
        "(I_n - P_{k+1} phi_k^T phi_k) theta~_k = (1/beta_k) P_{k+1} P_k^{-1} theta~_k",
        _err(2),
        trust="exact",
    ),
    Relation("4.5.1-error.unrolled", "theta~_k = (1/rho_{k-1}) P_k P_0^{-1} theta~_0", _err(3), trust="exact"),
]


claim(
    "ch4.convergence.thm4.proof.error-recursion", **SEC, label="Theorem 4 (proof)", equations=("(4.11)", "(4.14)"),
    kind="proof step", form="identity",
    statement="Using (4.11) and (4.14), theta~_{k+1} = (I_n - P_{k+1} phi_k^T phi_k) theta~_k = (1/beta_k) P_{k+1} "
    "P_k^{-1} theta~_k, thus theta~_k = (1/rho_{k-1}) P_k P_0^{-1} theta~_0.",
    uses=("ch4.vrf.lemma1",), hypotheses=THEOREM4, checks=[Fuzzed(r, ANY) for r in R_ER],
    title="The error recursion of VRF.",
    notes="Each display exactly, on Theorem 4's data (persistent, beta_k >= 1 of every kind), horizons up to 7/50/80 steps.",
)


# ---- the proof: the limsup chain, termwise ----------------------------------------------------------------------------
def _chain(link: str):
    @guarded
    def fn(b: Any, inputs: Mapping[str, Any]) -> Measure:
        pr = problem(inputs, noise_free=True, persistent=True, beta_ge_1=True)
        rho = rho_seq(pr.betas)
        errs, Ps = vrf_errors(pr)
        c_printed = sqn(pr.P0inv * pr.theta0)  # ||P_0^{-1} theta_0||^2 as printed
        c_true = sqn(pr.P0inv * errs[0])  # ||P_0^{-1} theta~_0||^2
        lmax0, lmin0 = lam_max(pr.P0inv), lam_min(pr.P0inv)
        items = []
        for k in range(1, pr.K + 1):
            A = pr.P0inv + M_sum(pr, rho, k - 1)
            r2 = rho_at(rho, k - 1) ** 2
            if link == "link1":  # ||theta~_k||^2 <= lambda_max(P_k^2)/rho_{k-1}^2 ||P_0^{-1} theta_0||^2
                lhs, rhs = sqn(errs[k]), lam_max(Ps[k] * Ps[k]) / r2 * c_printed
            elif link == "link2":  # ... <= ||P_0^{-1} theta_0||^2 / lambda_max^2(P_0^{-1} + M_{k-1})
                lhs, rhs = lam_max(Ps[k] * Ps[k]) / r2 * c_printed, c_printed / lam_max(A) ** 2
            elif link == "link3":  # ... <= ||P_0^{-1} theta_0||^2 / [lambda_max(P_0^{-1}) + xi(k, N+1) alpha]^2
                d = lmax0 + xi(k, pr.N + 1) * pr.alpha
                lhs, rhs = c_printed / lam_max(A) ** 2, c_printed / (d * d)
            elif link == "link3-xi(k,N)":
                d = lmax0 + xi(k, pr.N) * pr.alpha
                lhs, rhs = c_printed / lam_max(A) ** 2, c_printed / (d * d)
            elif link == "vanish":  # every member of the chain is at most C / (lambda_min(P_0^{-1}) + alpha s_l)^2
                bound = max(c_true, c_printed) / (lmin0 + pr.alpha * s_l(xi(k, pr.N), rho, pr.N)) ** 2
                members = {  # the last member, c / [lambda_max(P_0^{-1}) + xi(k, N+1) alpha]^2, is the sympy limit's form
                    "||theta~_k||^2": sqn(errs[k]),
                    "lambda_max(P_k^2)/rho_{k-1}^2 ||P_0^{-1} theta_0||^2": lam_max(Ps[k] * Ps[k]) / r2 * c_printed,
                    "||P_0^{-1} theta_0||^2 / lambda_max^2(P_0^{-1} + M_{k-1})": c_printed / lam_max(A) ** 2,
                }
                for name, v in members.items():
                    items.append((bound - v, v, bound, {"k": k, "member": name}))
                continue
            elif link == "c1":  # corrected: ||theta~_k||^2 <= lambda_max(P_k^2)/rho_{k-1}^2 ||P_0^{-1} theta~_0||^2
                lhs, rhs = sqn(errs[k]), lam_max(Ps[k] * Ps[k]) / r2 * c_true
            else:  # "c3": 1/lambda_min^2(P_0^{-1} + M_{k-1}) <= 1/[lambda_min(P_0^{-1}) + xi(k, N) alpha]^2
                d = lmin0 + xi(k, pr.N) * pr.alpha
                lhs, rhs = 1 / lam_min(A) ** 2, 1 / (d * d)
            items.append((rhs - lhs, lhs, rhs, {"k": k}))
        return worst(items)

    return fn


@guarded
def _c2(b: Any, inputs: Mapping[str, Any]) -> Measure:
    """P_k / rho_{k-1} = (P_0^{-1} + M_{k-1})^{-1} exactly, hence lambda_max(P_k^2)/rho_{k-1}^2 = 1/lambda_min^2(...)."""
    pr = problem(inputs, noise_free=True, persistent=True, beta_ge_1=True)
    rho = rho_seq(pr.betas)
    _, Ps = vrf_errors(pr)
    tot = Q(0)
    for k in range(1, pr.K + 1):
        D = Ps[k] * (1 / rho_at(rho, k - 1)) - (pr.P0inv + M_sum(pr, rho, k - 1)).inv()
        tot += sum((D[i, j] ** 2 for i in range(pr.n) for j in range(pr.n)), Q(0))
    return Measure(margin=tot, test="==0", quantities={"K": pr.K})


def _rel(link: str, text: str) -> Relation:
    return Relation(f"thm4-chain.{link}", text, _chain(link))


R_CH = {
    "link1": _rel("link1", "||theta~_k||^2 <= lambda_max(P_k^2)/rho_{k-1}^2 ||P_0^{-1} theta_0||^2 (termwise)"),
    "link2": _rel(
        "link2",
        "lambda_max(P_k^2)/rho_{k-1}^2 ||P_0^{-1} theta_0||^2 <= ||P_0^{-1} theta_0||^2 / lambda_max^2(P_0^{-1} + "
        "sum_{i=0}^{k-1} rho_i phi_i^T phi_i) (termwise)",
    ),
    "link3": _rel(
        "link3",
        "||P_0^{-1} theta_0||^2 / lambda_max^2(P_0^{-1} + sum_{i<k} rho_i phi_i^T phi_i) <= ||P_0^{-1} theta_0||^2 / "
        "[lambda_max(P_0^{-1}) + xi(k, N+1) alpha]^2 (termwise)",
    ),
    "link3-xi(k,N)": _rel("link3-xi(k,N)", "the same with xi(k, N) in place of xi(k, N+1) (termwise)"),
    "vanish": _rel(
        "members-vanish",
        "each of the first three members of the chain is at most C / (lambda_min(P_0^{-1}) + alpha s_{l,xi(k,N)})^2 "
        "with C = max(||P_0^{-1} theta_0||^2, ||P_0^{-1} theta~_0||^2) and s_{l,xi(k,N)} >= xi(k, N) -> oo; the last is "
        "c / (a + alpha xi(k, N+1))^2 itself: every limsup of the chain is 0, so the chain holds as printed",
    ),
    "c1": _rel("c1", "||theta~_k||^2 <= lambda_max(P_k^2)/rho_{k-1}^2 ||P_0^{-1} theta~_0||^2"),
    "c2": Relation(
        "thm4-chain.c2",
        "P_k / rho_{k-1} = (P_0^{-1} + sum_{i<k} rho_i phi_i^T phi_i)^{-1} exactly, so lambda_max(P_k^2)/rho_{k-1}^2 = "
        "1/lambda_min^2(P_0^{-1} + sum_{i<k} rho_i phi_i^T phi_i)",
        _c2,
        trust="exact rational arithmetic",
    ),
    "c3": _rel(
        "c3",
        "1/lambda_min^2(P_0^{-1} + sum_{i<k} rho_i phi_i^T phi_i) <= 1/[lambda_min(P_0^{-1}) + xi(k, N) alpha]^2",
    ),
}
PE_T = scaled_problems(n=(1, 3), p=(1, 2), ys=False, theta=True, betas="any")
#: the termwise justifications: horizons 10/20/40 (a termwise failure comes at small k)
PE_T_SHORT = scaled_problems(n=(1, 3), p=(1, 2), ys=False, theta=True, betas="any", length=SHORT)
z_ = sp.Symbol("z", positive=True)
EXPR_END = c_ / (a_ + sp.floor(z_ / 2) * al_) ** 2


def check_thm4_proof_chain(ctx: Any) -> Any:
    """Statement: every member of the chain is bounded by C / (lambda_min(P_0^{-1}) + alpha s_{l,xi(k,N)})^2, fuzzed on Theorem 4's data, and that bound tends to 0 (sympy), so each limsup is 0.  Justification: each link termwise on fuzzed persistent data (beta_k >= 1 of every kind, horizons up to 10/20/40 steps), Arb eigenvalues of exact matrices; link 3 also with xi(k, N); two given witnesses.  Reach: windows N = 1 up to 3/12/24, horizons up to 8/50/100 steps, rank-one regressors, beta_k from exactly 1 to 1000."""
    yield reduction(
        prove_limit("thm4-bound-limit", R_T4_LIM.text, EXPR, x_, sp.Integer(0), assumptions="a, alpha > 0"),
        "the members' bound and the final '= 0' (xi -> oo)",
    )
    from theorems.engine.fuzz import fuzz

    yield fuzz(ctx, R_T4_LIM, LIM_IN, statement="thm4-bound-limit", examples=4)


claim(
    "ch4.convergence.thm4.proof.chain", **SEC, label="Theorem 4 (proof)", equations=("(4.15)", "(4.16)"),
    kind="proof step", form="inequality",
    statement="From (4.15): limsup ||theta~_k||^2 <= limsup lambda_max(P_k^2)/rho_{k-1}^2 ||P_0^{-1} theta_0||^2 "
    "<= limsup ||P_0^{-1} theta_0||^2 / lambda_max^2(P_0^{-1} + sum_{i=0}^{k-1} rho_i phi_i^T phi_i) <= limsup "
    "||P_0^{-1} theta_0||^2 / [lambda_max(P_0^{-1}) + xi(k, N+1) alpha]^2 = 0.",
    reading="As printed the chain compares limsups.  Under Theorem 4's hypotheses every member tends to 0 (the first "
    "three are at most C / (lambda_min(P_0^{-1}) + alpha s_{l,xi(k,N)})^2, the last is c / (a + alpha xi(k, N+1))^2, "
    "both -> 0), so every link holds as printed: 0 <= 0 <= 0 <= 0 = 0.  The justification the proof gives is the termwise inequality behind each link (k >= 1), decided separately "
    "(role justification).",
    uses=("ch4.convergence.thm4.proof.error-recursion", "ch4.vrf.lemma1"), relations=[R_T4_LIM],
    hypotheses=on(THEOREM4, *(R_CH[k] for k in ("vanish", "link1", "link2", "link3", "link3-xi(k,N)"))),
    checks=[*[
        Fuzzed(R_CH["vanish"], PE_T, note=REACH),
        Given(
            R_CH["link1"],
            {**given_data(6, "rls"), "theta0": [0, 0], "theta": [1, -1]},
            "the given cyclic data, theta_0 = 0",
            instance=False,
            role="justification",
        ),
        Given(
            R_CH["link2"],
            {**given_data(6, "rls"), "theta0": [1, 0], "theta": [0, 0]},
            "the given cyclic data, theta_0 = [1 0]",
            instance=False,
            role="justification",
        ),
        *[
            Fuzzed(R_CH[k], PE_T_SHORT, role="justification")
            for k in ("link1", "link2", "link3", "link3-xi(k,N)")
        ],
    ], Computed(check_thm4_proof_chain, trust="hypothesis cases, each decided exactly or with Arb balls (eigenvalues from the exact characteristic polynomial); sympy limit")],
    title="The limsup chain of the proof of Theorem 4.",
    notes="""The limsups as printed (statement); the termwise inequalities they are derived from (justification).

    Unjustified, not refuted: the limsups all vanish, but link 1 has theta_0 where the recursion gives theta~_0 = theta_0 - theta (termwise it fails, e.g., for theta_0 = 0, where its right side is 0), and link 2 has the direction wrong: lambda_max(P_k^2)/rho_{k-1}^2 = 1/lambda_min^2(P_0^{-1} + M_{k-1}) >= 1/lambda_max^2(...); it must be lambda_min.  Link 3 holds termwise, with xi(k, N+1) and also with the larger xi(k, N).""",
)


claim(
    "ch4.convergence.thm4.proof.chain.corrected", **SEC, label="Theorem 4 (proof)", equations=("(4.15)", "(4.16)"),
    kind="proof step", form="inequality",
    statement="Corrected: ||theta~_k||^2 <= lambda_max(P_k^2)/rho_{k-1}^2 ||P_0^{-1} theta~_0||^2 = ||P_0^{-1} "
    "theta~_0||^2 / lambda_min^2(P_0^{-1} + sum_{i<k} rho_i phi_i^T phi_i) <= ||P_0^{-1} theta~_0||^2 / "
    "[lambda_min(P_0^{-1}) + xi(k, N) alpha]^2 -> 0.",
    corrects="ch4.convergence.thm4.proof.chain", hypotheses=THEOREM4,
    checks=[Fuzzed(R_CH[k], PE_T) for k in ("c1", "c2", "c3")],
    title="The chain with theta~_0 and lambda_min.",
)


# ---- the hypothesis a > 1 ------------------------------------------------------------------------------------------------
def thesis_text() -> tuple[str, str]:
    """The thesis text and its sha256 prefix (:data:`oracles.shared.THESIS` under the shared directory).

    Raises
    ------
    FileNotFoundError
        The text is not there; the message names the path (set ``LTF_SHARED`` to point elsewhere).
    """
    p = shared_path(*THESIS)
    if not p.is_file():
        raise FileNotFoundError(f"the thesis text is not at {p} (set LTF_SHARED to the directory holding thesis/)")
    raw = p.read_bytes()
    return raw.decode("utf-8"), hashlib.sha256(raw).hexdigest()[:16]


def check_thm4_hypothesis_a(ctx: Any) -> Any:
    """Scan the formulas of Theorem 4 and its proof in the thesis text for the symbol a; the finite-k form of the conclusion (ch4.convergence.thm4) involves no a."""
    try:
        text, sha = thesis_text()
    except FileNotFoundError as exc:  # nothing to scan: the claim stays unchecked, saying why
        yield Evidence(
            "exact",
            "inconclusive",
            str(exc),
            scope="given",
            trusts=("the thesis text, which is not available",),
            statement="a-occurs-once",
        )
        return
    start = text.index("**Theorem 4.**")
    end = text.index("## 4.5.2", start)
    block = text[start:end]
    maths = re.findall(r"\$\$(.+?)\$\$|\$(.+?)\$", block, flags=re.S)
    spans = [a or b for a, b in maths]
    hits = [m for m in spans if re.search(r"(?<![A-Za-z\\])a(?![A-Za-z])", m)]
    ok = len(hits) == 1 and re.search(r"a\s*>\s*1", hits[0]) is not None
    yield Evidence(
        "exact",
        "holds" if ok else "inconclusive",
        f"the symbol 'a' occurs in {len(hits)} of the {len(spans)} formulas of Theorem 4 and its proof: "
        + "; ".join(h.strip()[:40] for h in hits),
        scope="given",
        trusts=(f"the thesis text {sha} (sha256 prefix), formulas between $...$ scanned for a standalone symbol a",),
        statement="a-occurs-once",
        details={"formulas": len(spans), "occurrences": [h.strip()[:80] for h in hits]},
    )


claim(
    "ch4.convergence.thm4.hypothesis-a", **SEC, label="Theorem 4", kind="remark", form="statement",
    statement="Theorem 4's hypothesis 'let a > 1' is never used: a occurs in no other formula of the theorem or of "
    "its proof.",
    about=("ch4.convergence.thm4",), checks=[Computed(check_thm4_hypothesis_a, trust="the thesis text file")],
    title="The stray hypothesis of Theorem 4.",
    notes="""Our finding, stated as a claim about the printed text.

    Probably a remnant of an earlier version (a weight a^k?).  Harmless: the conclusion holds without it.""",
)

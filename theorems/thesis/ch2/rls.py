"""Chapter 2, section 2.2 : the RLS cost (2.11)-(2.12), the normal equations (2.13) and
the recursion (2.14)-(2.18).

Each claim evaluates the printed formula in exact rational arithmetic on fuzzed data (rank-deficient
and persistent regressors, p >= 2 outputs, P_0 with eigenvalues over six decades); a printed form
that fails is refuted by a witness and its corrected form is a separate claim.

Chapter 2, section 2.2.1: Theorem 1 (convergence under persistency, no noise) with the steps of
its proof, Theorem 2 (consistency) and the remark that Gaussian estimates are consistent iff
``P_k -> 0``.

The limit statements are checked in forms a machine decides: the finite-k inequality the proof
establishes (fuzzed in exact/Arb arithmetic, and decided on a given persistent sequence over a long
horizon), the exact limit of its bound (sympy), and, for consistency, exact covariance propagation
and a seeded Monte Carlo with Wilson intervals.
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
from oracles.numerics.exact import is_psd, lam_max, lam_min, qmat
from theorems.engine.claims import Measure, Relation, claim
from theorems.engine.fuzz import fuzz
from theorems.engine.sources import Computed, Fuzzed, Given, reduction
from theorems.maths.limits import limit_relation, prove_limit
from theorems.thesis.common.consistency import error_moments, float_problem, mc_errors, tail_evidence
from theorems.thesis.common.costs import fro2
from theorems.thesis.common.gaussian import lemma4_evidence
from theorems.thesis.common.problems import (
    Q,
    eye,
    guarded,
    outer,
    problem,
    problems,
    quad,
    rls_step,
    scaled_problems,
    sqn,
    stationarity,
    worst,
    xi,
)
from theorems.thesis.common.rls_hypotheses import NOISE_V, P0_PD, P_EQUALS_N, THEOREM1, noise_variances, on

# ---- from background.py -----------------------------------------------------------------------------------
SEC = {"chapter": 2, "section": "2.2"}

DATA = problems(n=(1, 3), p=(1, 3), length=(1, 7))
#: square regressors (p = n): where (2.18) as printed, with I_n, typechecks
SQUARE = st.one_of(*(problems(n=(m, m), p=(m, m), length=(1, 7)) for m in (1, 2, 3)))


def _J211(pr: Any, k: int):
    """(2.11) with (2.12): 1/2 sum_{i=0}^k ||y_i - phi_i theta||^2 + 1/2 (theta - theta_0)^T P_0^{-1} (theta - theta_0)."""
    P0i = pr.P0inv

    def J(th: flint.fmpq_mat) -> flint.fmpq:
        s = Q(0)
        for i in range(k + 1):
            r = pr.ys[i] - pr.phis[i] * th
            s += (r.transpose() * r)[0, 0]
        return s / 2 + quad(th - pr.theta0, P0i) / 2

    return J


def _theta_213(pr: Any, k: int) -> flint.fmpq_mat:
    """(2.13): (P_0^{-1} + sum_{i=0}^k phi_i^T phi_i)^{-1} (sum_{i=0}^k phi_i^T y_i + P_0^{-1} theta_0)."""
    A = pr.P0inv
    b = pr.P0inv * pr.theta0
    for i in range(k + 1):
        A = A + outer(pr.phis[i])
        b = b + pr.phis[i].transpose() * pr.ys[i]
    return A.inv() * b


# ---- (2.13) ------------------------------------------------------------------------------------------
@guarded
def _normal_equations(b: Any, inputs: Mapping[str, Any]) -> Measure:
    pr = problem(inputs)
    tot, worst_k = Q(0), 0
    for k in range(pr.K):
        m = stationarity(_J211(pr, k), _theta_213(pr, k))
        if m > 0 and tot == 0:
            worst_k = k
        tot += m
    return Measure(margin=tot, test="==0", quantities={"first_failing_k": worst_k, "K": pr.K}, scale=1.0)


R213 = Relation(
    "2.13-minimises-2.11",
    "theta_{k+1} of (2.13) is a stationary point (hence the minimiser) of the strictly convex (2.11)-(2.12), "
    "for k = 0..K-1",
    _normal_equations,
    trust="exact rational arithmetic",
)


claim(
    "ch2.rls.normal-equations", **SEC, label="(2.13)", equations=("(2.11)", "(2.12)", "(2.13)"), kind="proposition",
    form="identity",
    statement="With (2.12) and P_0 positive definite, (2.11) is a strictly convex quadratic form whose unique "
    "global minimiser is given by the normal equations (2.13): theta_{k+1} = (P_0^{-1} + sum_{i=0}^k "
    "phi_i^T phi_i)^{-1} (sum_{i=0}^k phi_i^T y_i + P_0^{-1} theta_0).",
    hypotheses=[P0_PD], checks=[Fuzzed(R213, DATA)],
    title="The normal equations (2.13) minimise the regularised cost (2.11)-(2.12).",
    notes="""As printed (section 2.2).

    For each k, the symmetric differences J(theta + e_j) - J(theta - e_j) of (2.11)-(2.12), evaluated as printed at theta = (2.13), vanish (for a quadratic they are twice the gradient); fuzzed over rank-deficient and persistent regressors, p up to 3.""",
)


# ---- P_k^{-1} as set in the text, and (2.14) ----------------------------------------------------------------
@guarded
def _defn_at_0(b: Any, inputs: Mapping[str, Any]) -> Measure:
    pr = problem(inputs)
    D0 = pr.P0inv + outer(pr.phis[0])  # the text's P_0^{-1} := P_0^{-1} + sum_{i=0}^0 phi_i^T phi_i
    return Measure(margin=fro2(D0 - pr.P0inv), test="==0", quantities={"phi_0^T phi_0": outer(pr.phis[0])})


@guarded
def _defn_recursion(b: Any, inputs: Mapping[str, Any]) -> Measure:
    pr = problem(inputs)
    if pr.K < 2:
        return Measure(outside="K >= 2 (two consecutive P_k)", test="==0")
    tot = Q(0)
    for k in range(pr.K - 1):
        # printed: P_k^{-1} = P_0^{-1} + sum_{i=0}^k phi_i^T phi_i, so P_{k+1}^{-1} - P_k^{-1} = phi_{k+1}^T phi_{k+1}
        Dk = pr.P0inv + sum((outer(pr.phis[i]) for i in range(1, k + 1)), outer(pr.phis[0]))
        Dk1 = Dk + outer(pr.phis[k + 1])
        tot += fro2(Dk1 - Dk - outer(pr.phis[k]))  # (2.14) claims the difference is phi_k^T phi_k
    return Measure(margin=tot, test="==0", quantities={"K": pr.K})


R_DEF0 = Relation(
    "definition-at-k=0",
    "the text's definition P_k^{-1} = P_0^{-1} + sum_{i=0}^k phi_i^T phi_i at k = 0 agrees with the given P_0",
    _defn_at_0,
    trust="exact rational arithmetic",
)

R_DEF = Relation(
    "2.14-from-definition",
    "with P_k^{-1} = P_0^{-1} + sum_{i=0}^k phi_i^T phi_i, P_{k+1}^{-1} = P_k^{-1} + phi_k^T phi_k (2.14)",
    _defn_recursion,
    trust="exact rational arithmetic",
)


claim(
    "ch2.rls.2-14", **SEC, label="(2.14)", equations=("(2.13)", "(2.14)"), kind="proof step", form="identity",
    statement="To do so, set P_k^{-1} = P_0^{-1} + sum_{i=0}^k phi_i^T phi_i. We obtain the recursion equation for "
    "the inverse P_{k+1}^{-1} = P_k^{-1} + phi_k^T phi_k (2.14).",
    hypotheses=[P0_PD], checks=[Fuzzed(R_DEF0, DATA), Fuzzed(R_DEF, DATA)],
    title="The definition of P_k that precedes (2.14), against (2.14) and the given P_0.",
    notes="""(a) at k = 0 the definition reads P_0^{-1} = P_0^{-1} + phi_0^T phi_0; (b) the difference of consecutive defined P_k^{-1} is phi_{k+1}^T phi_{k+1}, not phi_k^T phi_k as (2.14) says.  Both exact.

    The definition is off by one: the matrix of (2.13) is P_{k+1}^{-1} = P_0^{-1} + sum_{i=0}^k, i.e. P_k^{-1} = P_0^{-1} + sum_{i=0}^{k-1} phi_i^T phi_i, which is (7.12) of chapter 7.""",
)


@guarded
def _defn_corrected(b: Any, inputs: Mapping[str, Any]) -> Measure:
    pr = problem(inputs)
    tot = Q(0)
    D = pr.P0inv  # P_0^{-1} + empty sum
    for k in range(pr.K):
        D1 = pr.P0inv + sum((outer(pr.phis[i]) for i in range(1, k + 1)), outer(pr.phis[0]))  # P_{k+1}^{-1}
        tot += fro2(D1 - D - outer(pr.phis[k]))
        D = D1
    return Measure(margin=tot, test="==0", quantities={"K": pr.K})


R_DEFC = Relation(
    "2.14-corrected",
    "with P_k^{-1} = P_0^{-1} + sum_{i=0}^{k-1} phi_i^T phi_i, (2.14) holds for k = 0..K-1 and P_0 is the given one",
    _defn_corrected,
    trust="exact rational arithmetic",
)


claim(
    "ch2.rls.2-14.corrected", **SEC, label="(2.14)", equations=("(2.13)", "(2.14)", "(7.12)"), kind="proof step",
    form="identity",
    statement="Corrected: set P_k^{-1} = P_0^{-1} + sum_{i=0}^{k-1} phi_i^T phi_i (as (7.12)); then (2.14) "
    "P_{k+1}^{-1} = P_k^{-1} + phi_k^T phi_k, and the matrix inverted in (2.13) is P_{k+1}^{-1}.",
    corrects="ch2.rls.2-14", hypotheses=[P0_PD], checks=[Fuzzed(R_DEFC, DATA)],
    title="The definition of P_k with the sum to k - 1.",
)


# ---- (2.15) / (2.18): I_n versus I_p -----------------------------------------------------------------------------
@guarded
def _shapes_215(b: Any, inputs: Mapping[str, Any]) -> Measure:
    pr = problem(inputs, need_pd=False)
    # I_n + phi_k P_k phi_k^T: phi P phi^T is p x p, I_n is n x n; the sum exists iff n = p
    return Measure(
        margin=Q((pr.n - pr.p) ** 2),
        test="==0",
        quantities={"n (size of I_n)": pr.n, "p (size of phi_k P_k phi_k^T)": pr.p},
    )


R215S = Relation(
    "2.15-well-formed",
    "I_n + phi_k P_k phi_k^T in (2.15) and (2.18) is defined (n x n plus p x p)",
    _shapes_215,
    trust="matrix sizes",
)


claim(
    "ch2.rls.2-15", **SEC, label="(2.15)", equations=("(2.15)", "(2.18)"), kind="proof step", form="well-formed",
    statement="By the matrix inversion lemma, P_{k+1} = P_k - P_k phi_k^T (I_n + phi_k P_k phi_k^T)^{-1} phi_k P_k "
    "(2.15); the same formula is (2.18).",
    checks=[Fuzzed(R215S, DATA)], title="The identity matrix inside the inverse of (2.15) and (2.18).",
    notes="""As printed, with phi_k in R^{p x n} (section 2.2).

    The sizes of the two summands; fuzzed over n = 1..3, p = 1..3.

    phi_k P_k phi_k^T is p x p: the identity must be I_p (as in (4.12) and (7.8)); I_n is defined only when p = n.  A claim about the formula's well-formedness uses nothing (the derivation from (2.14) is ch2.rls.2-15.corrected); the printed algorithm (2.17)-(2.18) rests on it (ch2.rls.algorithm).""",
)


@guarded
def _inversion_lemma(b: Any, inputs: Mapping[str, Any]) -> Measure:
    pr = problem(inputs)
    tot = Q(0)
    P = pr.P0
    for k in range(pr.K):
        P1 = rls_step(P, pr.phis[k])
        tot += fro2(P1 * (P.inv() + outer(pr.phis[k])) - eye(pr.n))
        P = P1
    return Measure(margin=tot, test="==0", quantities={"K": pr.K})


R215 = Relation(
    "2.15-inverts-2.14",
    "P_{k+1} = P_k - P_k phi_k^T (I_p + phi_k P_k phi_k^T)^{-1} phi_k P_k is the inverse of P_k^{-1} + phi_k^T phi_k",
    _inversion_lemma,
    trust="exact rational arithmetic",
)


claim(
    "ch2.rls.2-15.corrected", **SEC, label="(2.15)", equations=("(2.14)", "(2.15)", "(2.18)"), kind="proof step",
    form="identity",
    statement="Corrected: P_{k+1} = P_k - P_k phi_k^T (I_p + phi_k P_k phi_k^T)^{-1} phi_k P_k, the inverse of "
    "P_k^{-1} + phi_k^T phi_k (matrix inversion lemma).",
    corrects="ch2.rls.2-15", uses=("ch2.rls.2-14.corrected",), hypotheses=[P0_PD], checks=[Fuzzed(R215, DATA)],
    title="(2.15) with I_p inverts (2.14).",
    notes="P_{k+1} (P_k^{-1} + phi_k^T phi_k) = I exactly along fuzzed sequences.",
)


# ---- (2.16) and the algorithm (2.17)-(2.18) --------------------------------------------------------------------------
@guarded
def _recursion_216(b: Any, inputs: Mapping[str, Any]) -> Measure:
    pr = problem(inputs)
    tot = Q(0)
    for k in range(pr.K):
        th_k = _theta_213(pr, k - 1) if k > 0 else pr.theta0
        A = pr.P0inv
        for i in range(k + 1):
            A = A + outer(pr.phis[i])
        P1 = A.inv()  # P_{k+1} with P_{k+1}^{-1} = P_0^{-1} + sum_{i=0}^k (the corrected definition)
        rhs = th_k + P1 * pr.phis[k].transpose() * (pr.ys[k] - pr.phis[k] * th_k)
        tot += fro2(_theta_213(pr, k) - rhs)
    return Measure(margin=tot, test="==0", quantities={"K": pr.K})


R216 = Relation(
    "2.16-from-2.13",
    "theta_{k+1} of (2.13) = theta_k + P_{k+1} phi_k^T (y_k - phi_k theta_k) (2.16), theta_k of (2.13) at k - 1",
    _recursion_216,
    trust="exact rational arithmetic",
)


claim(
    "ch2.rls.2-16", **SEC, label="(2.16)", equations=("(2.13)", "(2.16)"), kind="proof step", form="identity",
    statement="A straightforward application of the matrix inversion lemma to (2.13) and some calculation yields "
    "theta_{k+1} = theta_k + P_{k+1} phi_k^T (y_k - phi_k theta_k) (2.16).",
    reading="P_{k+1} is the matrix inverted in (2.13), P_{k+1}^{-1} = P_0^{-1} + sum_{i=0}^k phi_i^T phi_i (the "
    "corrected definition, see ch2.rls.2-14); theta_0 is the regularisation's theta_0.",
    uses=("ch2.rls.normal-equations", "ch2.rls.2-14.corrected"), hypotheses=[P0_PD], checks=[Fuzzed(R216, DATA)],
    title="(2.16) from the normal equations.",
)


@guarded
def _algorithm(b: Any, inputs: Mapping[str, Any]) -> Measure:
    pr = problem(inputs)
    tot = Q(0)
    th, P = pr.theta0, pr.P0
    for k in range(pr.K):
        P = rls_step(P, pr.phis[k])  # (2.18) with I_p
        th = th + P * pr.phis[k].transpose() * (pr.ys[k] - pr.phis[k] * th)  # (2.17)
        tot += fro2(th - _theta_213(pr, k))
    return Measure(margin=tot, test="==0", quantities={"K": pr.K})


R217 = Relation(
    "2.17-2.18-equal-2.13",
    "the recursion (2.17)-(2.18) from theta_0, P_0 gives the theta_{k+1} of (2.13) for k = 0..K-1 (I_n = I_p: p = n)",
    _algorithm,
    trust="exact rational arithmetic",
)
R217C = Relation(
    "2.17-2.18-with-I_p-equal-2.13",
    "the recursion (2.17)-(2.18) with I_p from theta_0, P_0 gives the theta_{k+1} of (2.13) for k = 0..K-1",
    _algorithm,
    trust="exact rational arithmetic",
)


claim(
    "ch2.rls.algorithm", **SEC, label="(2.17)-(2.18)", equations=("(2.13)", "(2.17)", "(2.18)"), kind="proposition",
    form="identity",
    statement="Thus we have derived the ordinary RLS algorithm theta_{k+1} = theta_k + P_{k+1} phi_k^T (y_k - phi_k "
    "theta_k) (2.17), P_{k+1} = P_k - P_k phi_k^T (I_n + phi_k P_k phi_k^T)^{-1} phi_k P_k (2.18), where theta_0 and "
    "P_0 are specified by the regularisation term.",
    reading="As printed (2.18) has I_n, which typechecks only for p = n (ch2.rls.2-15): the claim rests on that "
    "formula, and its own evidence is the recursion on square regressors, where the print is defined.  The meaningful "
    "reading, I_p, is ch2.rls.algorithm.corrected.",
    uses=("ch2.rls.2-15", "ch2.rls.2-16"), hypotheses=[P0_PD, P_EQUALS_N], checks=[Fuzzed(R217, SQUARE)],
    title="The RLS recursion (2.17)-(2.18) as printed computes the minimisers (2.13).",
    notes="""As printed, with I_n.

    Run (2.17)-(2.18) exactly and compare with (2.13) at every step, on square regressors (p = n = 1..3), the only ones for which I_n + phi_k P_k phi_k^T is defined.

    Headline ill-formed: it rests on ch2.rls.2-15 (I_n + phi_k P_k phi_k^T is not defined for p != n).""",
)


claim(
    "ch2.rls.algorithm.corrected", **SEC, label="(2.17)-(2.18)", equations=("(2.13)", "(2.17)", "(2.18)"),
    kind="proposition", form="identity",
    statement="Corrected: the RLS algorithm (2.17) with P_{k+1} = P_k - P_k phi_k^T (I_p + phi_k P_k phi_k^T)^{-1} "
    "phi_k P_k computes the minimisers theta_{k+1} (2.13) of (2.11)-(2.12).",
    corrects="ch2.rls.algorithm", uses=("ch2.rls.2-15.corrected", "ch2.rls.2-16"), hypotheses=[P0_PD],
    checks=[Fuzzed(R217C, DATA)], title="The RLS recursion with I_p computes the minimisers (2.13).",
    notes="Run (2.17)-(2.18) with I_p exactly and compare with (2.13) at every step; n, p = 1..3.",
)


# ---- from convergence.py ----------------------------------------------------------------------------------
SEC221 = {"chapter": 2, "section": "2.2.1"}
#: persistent data as (1.3) allows: windows N >= 1 up to the longest the horizon allows, horizons up to 10 (quick),
#: 60 (standard), 100 (deep) steps; rank-deficient single regressors (p < n), spread and tiny window eigenvalues
PE = scaled_problems(n=(1, 3), p=(1, 2), ys=False, theta=True)
REACH = (
    "reach: persistent sequences (1.3) with windows N = 1 up to 3/12/24 (quick/standard/deep), horizons up to "
    "8/50/100 steps, p < n (rank-one regressors), window eigenvalues over six decades and lower bounds alpha up to the "
    "tight one; hypothesis.target toward the smallest slack"
)
GIVEN = {  # a persistent sequence: phi cycles through [1, 0], [0, 1], [1, 1]; window N = 2, alpha = 1
    "P0": [[1, 0], [0, 1]],
    "theta0": [0, 0],
    "theta": [1, -1],
    "N": 2,
    "alpha": 1,
}


def _given(K: int) -> dict[str, Any]:
    cyc = [[[1, 0]], [[0, 1]], [[1, 1]]]
    return {**GIVEN, "phis": [cyc[k % 3] for k in range(K)]}


def _rls_errors(pr: Any) -> tuple[list[Any], list[Any]]:
    """theta~_k = theta_k - theta, k = 0..K, of (2.17)-(2.18) on y_k = phi_k theta, and P_0..P_K."""
    th, P = pr.theta0, pr.P0
    errs, Ps = [th - pr.theta], [P]
    for k in range(pr.K):
        P = rls_step(P, pr.phis[k])
        th = th + P * pr.phis[k].transpose() * (pr.ys[k] - pr.phis[k] * th)
        errs.append(th - pr.theta)
        Ps.append(P)
    return errs, Ps


# ---- Theorem 1: the finite-k inequality ------------------------------------------------------------------------------
@guarded
def _thm1_bound(b: Any, inputs: Mapping[str, Any]) -> Measure:
    pr = problem(inputs, noise_free=True, persistent=True)
    errs, _ = _rls_errors(pr)
    c = sqn(pr.P0inv * errs[0])
    lmin = lam_min(pr.P0inv)
    items = []
    for k, e in enumerate(errs):
        den = lmin + xi(k, pr.N) * pr.alpha
        rhs = c / (den * den)
        lhs = sqn(e)
        items.append((rhs - lhs, lhs, rhs, {"k": k}))
    return worst(items)


R_T1 = Relation(
    "thm1-finite-k",
    "||theta~_k||^2 <= ||P_0^{-1} theta~_0||^2 / (lambda_min(P_0^{-1}) + xi(k, N) alpha)^2 for k = 0..K "
    "(y_k = phi_k theta, (phi_k) persistent with window N and lower bound alpha)",
    _thm1_bound,
)
a_, al_, c_, x_ = sp.symbols("a alpha c xi", positive=True)
T1_LIMIT_EXPR = c_ / (a_ + x_ * al_) ** 2
R_T1_LIM = limit_relation(
    "thm1-bound-limit",
    "lim_{xi -> oo} c / (a + xi alpha)^2 = 0 (the bound of the finite-k inequality, xi = xi(k, N) -> oo)",
    lambda q: (T1_LIMIT_EXPR.subs({a_: q["a"], al_: q["alpha"], c_: q["c"]}), x_, sp.Integer(0)),
)
LIM_PARAMS = st.fixed_dictionaries({"a": S.positive(-6, 6), "alpha": S.positive(-6, 6), "c": S.positive(-6, 6)})


def check_thm1(ctx: Any) -> Any:
    """(a) the finite-k inequality, fuzzed (persistency decided exactly on each drawn sequence); (b) the same on a given persistent sequence over 60 steps, exactly; (c) sympy: the bound tends to 0 as xi(k, N) -> oo, quick-checked on numeric instances.  Reach: windows N = 1 up to 3/12/24 and horizons up to 8/50/100 steps (quick/standard/deep), rank-one regressors (p < n), window eigenvalues over six decades, alpha up to the tight lower bound."""
    yield reduction(
        prove_limit(
            R_T1_LIM.name,
            R_T1_LIM.text,
            T1_LIMIT_EXPR,
            x_,
            sp.Integer(0),
            assumptions="a = lambda_min(P_0^{-1}) > 0, alpha > 0, c >= 0",
        ),
        "the limit of the finite-k bound",
    )


claim(
    "ch2.rls.thm1", **SEC221, label="Theorem 1", equations=("(1.3)", "(2.17)", "(2.18)"), kind="theorem", form="limit",
    statement="If the regressor sequence is persistent and nu_k = 0 for all k, then the sequence of RLS estimates is "
    "convergent to the true parameters theta.",
    reading="Persistent as in (1.3) (window N, lower bound alpha).  Convergence is decided in the finite-k form "
    "the (corrected) proof establishes, ||theta~_k|| <= ||P_0^{-1} theta~_0|| / (lambda_min(P_0^{-1}) + xi(k, N) "
    "alpha), together with the exact limit 0 of that bound.",
    uses=(
        "ch2.rls.2-16",
        "ch2.rls.thm1.proof.error-recursion",
        "ch2.rls.thm1.proof.divergent-sum",
    ),
    hypotheses=on(THEOREM1, R_T1),
    checks=[
        Given(R_T1, _given(60), "phi cycling [1 0], [0 1], [1 1], N = 2, alpha = 1, 60 steps"),
        Fuzzed(R_T1, PE, note=REACH),
        Fuzzed(R_T1_LIM, LIM_PARAMS, examples=10), Computed(check_thm1, trust="hypothesis cases, each decided exactly or with Arb balls (eigenvalues from the exact characteristic polynomial); sympy limit")],
    title="Theorem 1: RLS converges under persistency without noise.",
    notes="""As printed (section 2.2.1).

    Definition 1 writes (theta_k) in R^p for a parameter theta in R^p; section 2.2 has theta in R^n.""",
)


# ---- proof: the error recursion -------------------------------------------------------------------------------------
def _err_links(which: str):
    @guarded
    def fn(b: Any, inputs: Mapping[str, Any]) -> Measure:
        pr = problem(inputs, noise_free=True)
        errs, Ps = _rls_errors(pr)
        tot = Q(0)
        for k in range(pr.K):
            lhs = errs[k + 1]
            link1 = Ps[k + 1] * Ps[k].inv() * errs[k]
            if which == "link1":
                d = lhs - link1
            elif which == "link2":
                d = link1 - Ps[k + 1] * pr.P0inv * pr.theta0  # printed: P_{k+1} P_0^{-1} theta_0
            else:
                d = lhs - Ps[k + 1] * pr.P0inv * errs[0]  # (7.11): P_{k+1} P_0^{-1} theta~_0
            tot += sqn(d)
        return Measure(margin=tot, test="==0", quantities={"K": pr.K})

    return fn


#: the proof belongs to Theorem 1: persistent data ((1.3), windows N >= 1), nu_k = 0
ANY = scaled_problems(n=(1, 3), p=(1, 2), ys=False, theta=True, length=(6, 50, 80))
R_E1 = Relation(
    "error-recursion.link1",
    "theta~_{k+1} = P_{k+1} P_k^{-1} theta~_k",
    _err_links("link1"),
    trust="exact rational arithmetic",
)
R_E2 = Relation(
    "error-recursion.link2",
    "P_{k+1} P_k^{-1} theta~_k = P_{k+1} P_0^{-1} theta_0",
    _err_links("link2"),
    trust="exact rational arithmetic",
)
R_E3 = Relation(
    "error-recursion.corrected",
    "theta~_{k+1} = P_{k+1} P_0^{-1} theta~_0  (7.11)",
    _err_links("corrected"),
    trust="exact rational arithmetic",
)


claim(
    "ch2.rls.thm1.proof.error-recursion", **SEC221, label="Theorem 1 (proof)", equations=("(2.17)", "(2.14)"),
    kind="proof step", form="identity",
    statement="From (2.17) and the recursion P_{k+1}^{-1} = P_k^{-1} + phi_k^T phi_k, it follows that "
    "theta~_{k+1} = P_{k+1} P_k^{-1} theta~_k = P_{k+1} P_0^{-1} theta_0.",
    hypotheses=THEOREM1, checks=[Fuzzed(R_E1, ANY), Fuzzed(R_E2, ANY)],
    title="The error recursion in the proof of Theorem 1, link by link.",
    notes="""As printed: the last member has theta_0, not theta~_0.

    Both links exactly along fuzzed noise-free persistent sequences (Theorem 1's hypotheses: (1.3) with N >= 1; theta, theta_0 drawn independently), horizons up to 6/50/80 steps.

    Unrolling the first link gives P_{k+1} P_0^{-1} theta~_0 ((7.11) of chapter 7); the printed theta_0 equals it only when theta = 0.""",
)


claim(
    "ch2.rls.thm1.proof.error-recursion.corrected", **SEC221, label="Theorem 1 (proof)",
    equations=("(2.17)", "(2.14)", "(7.11)"), kind="proof step", form="identity",
    statement="Corrected: theta~_{k+1} = P_{k+1} P_k^{-1} theta~_k = P_{k+1} P_0^{-1} theta~_0 (as (7.11)).",
    corrects="ch2.rls.thm1.proof.error-recursion", hypotheses=THEOREM1,
    checks=[Fuzzed(R_E1, ANY), Fuzzed(R_E3, ANY)], title="The error recursion unrolled correctly.",
)


# ---- proof: the divergent sum ---------------------------------------------------------------------------------------
@guarded
def _termwise(b: Any, inputs: Mapping[str, Any]) -> Measure:
    pr = problem(inputs, persistent=True)
    # the largest alpha with sum_{i=0}^k phi_i^T phi_i >= (k+1) alpha I for all k on the data
    items = []
    Ssum = flint.fmpq_mat(pr.n, pr.n)
    for k in range(pr.K):
        Ssum = Ssum + outer(pr.phis[k])
        v = lam_min(Ssum) / (k + 1)
        items.append((v, v, flint.fmpq(0), {"k": k}))
    m = worst(items, test=">0")
    return m


R_DIV = Relation(
    "termwise-comparison",
    "there is alpha > 0 with sum_{i=0}^k phi_i^T phi_i >= sum_{i=0}^k alpha I = (k+1) alpha I for every k "
    "(margin: the largest such alpha on the data, min_k lambda_min(sum_{i<=k} phi_i^T phi_i)/(k+1))",
    _termwise,
)


@guarded
def _prop5(b: Any, inputs: Mapping[str, Any]) -> Measure:
    pr = problem(inputs, persistent=True)
    items = []
    Ssum = flint.fmpq_mat(pr.n, pr.n)
    P = pr.P0
    lmin0 = lam_min(pr.P0inv)
    for k in range(pr.K):
        Ssum = Ssum + outer(pr.phis[k])
        m = (k + 1) // (pr.N + 1)
        ok = is_psd(Ssum - pr.alpha * m * eye(pr.n))
        items.append((flint.fmpq(1 if ok else -1), flint.fmpq(1 if ok else 0), flint.fmpq(0), {"k": k, "windows": m}))
        P = rls_step(P, pr.phis[k])
        rhs = 1 / (lmin0 + m * pr.alpha)
        lhs = lam_max(P)
        items.append((rhs - lhs, lhs, rhs, {"k+1": k + 1}))
    return worst(items)


R_P5 = Relation(
    "divergent-sum.corrected",
    "sum_{i=0}^k phi_i^T phi_i >= floor((k+1)/(N+1)) alpha I (Proposition 5) and hence lambda_max(P_{k+1}) <= "
    "1 / (lambda_min(P_0^{-1}) + floor((k+1)/(N+1)) alpha)",
    _prop5,
)


def check_thm1_proof_divergent_sum(ctx: Any) -> Any:
    """Statement: the window count persistency gives, sum_{i<=k} phi_i^T phi_i >= floor((k+1)/(N+1)) alpha I (exact Loewner order) and the bound on lambda_max(P_{k+1}) (Arb eigenvalues), fuzzed, with the sympy limit 0 of the bound.  Justification: the largest alpha the termwise comparison allows on the data, decided with Arb eigenvalues of the exact partial sums; persistency of each drawn sequence decided exactly.  Reach: windows N = 1 up to 3/12/24, horizons up to 8/50/100 steps, rank-one regressors."""
    yield reduction(
        prove_limit(
            R_T1_LIM.name,
            R_T1_LIM.text,
            T1_LIMIT_EXPR,
            x_,
            sp.Integer(0),
            assumptions="a = lambda_min(P_0^{-1}) > 0, alpha > 0, c >= 0",
        ),
        "the limit of the bound on lambda_max(P_{k+1})",
    )
    yield fuzz(ctx, R_T1_LIM, LIM_PARAMS, statement=R_T1_LIM.name, examples=6)


claim(
    "ch2.rls.thm1.proof.divergent-sum", **SEC221, label="Theorem 1 (proof)", equations=("(1.3)",), kind="proof step",
    form="inequality",
    statement="Since (phi_k) is persistent, there exists alpha > 0 such that sum_{k=0}^oo phi_k^T phi_k >= "
    "sum_{k=0}^oo alpha = oo and thus P_k -> 0.",
    reading="The display compares two series: as printed it says that sum_k phi_k^T phi_k diverges in every "
    "direction (lambda_min of its partial sums -> oo) and that P_k -> 0, which is decided through the finite-k bound "
    "persistency gives, sum_{i=0}^k phi_i^T phi_i >= floor((k+1)/(N+1)) alpha I and lambda_max(P_{k+1}) <= "
    "1/(lambda_min(P_0^{-1}) + floor((k+1)/(N+1)) alpha) -> 0.  The justification offered, the comparison with "
    "sum alpha term by term (sum_{i=0}^k phi_i^T phi_i >= (k+1) alpha I for every k), is decided separately "
    "(role justification).",
    hypotheses=on(THEOREM1, R_P5, R_DIV), relations=[R_T1_LIM],
    checks=[Fuzzed(R_P5, PE, note=REACH), Fuzzed(R_DIV, PE, role="justification"), Computed(check_thm1_proof_divergent_sum, trust="hypothesis cases, each decided exactly or with Arb balls (eigenvalues from the exact characteristic polynomial); sympy limit")],
    title="The divergence step of the proof of Theorem 1.",
    notes="""The series comparison as a statement about the series (they diverge, P_k -> 0); its termwise justification separately.

    With a persistency window N >= 1 (which (1.3) requires) single terms need not be positive definite, so no alpha > 0 works termwise: the display is true but its justification is not (unjustified).  What persistency gives is floor((k+1)/(N+1)) alpha I (Proposition 5 of chapter 7), which still diverges and gives P_k -> 0.""",
)


claim(
    "ch2.rls.thm1.proof.divergent-sum.corrected", **SEC221, label="Theorem 1 (proof)", equations=("(1.3)", "(7.12)"),
    kind="proof step", form="inequality",
    statement="Corrected: sum_{i=0}^k phi_i^T phi_i >= floor((k+1)/(N+1)) alpha I, hence lambda_max(P_{k+1}) <= "
    "1/(lambda_min(P_0^{-1}) + floor((k+1)/(N+1)) alpha) -> 0.",
    corrects="ch2.rls.thm1.proof.divergent-sum", hypotheses=THEOREM1, checks=[Fuzzed(R_P5, PE, note=REACH)],
    title="The window count that persistency gives.",
    notes="Exact Loewner order for the sums; Arb eigenvalues for lambda_max(P_{k+1}).",
)


# ---- Theorem 2: consistency -----------------------------------------------------------------------------------------
def _mse_bound(random_theta0: bool):
    @guarded
    def fn(b: Any, inputs: Mapping[str, Any]) -> Measure:
        pr = problem(inputs, noise_free=True, persistent=True)
        V = qmat(inputs["V"])
        if not is_psd(V):
            raise_outside = "V positive semidefinite (a variance)"
            return Measure(outside=raise_outside)
        mom = error_moments(pr, V, random_theta0=random_theta0)
        lmin0, lmaxV = lam_min(pr.P0inv), lam_max(V)
        c = lam_max(pr.P0inv) * pr.n if random_theta0 else sqn(pr.P0inv * (pr.theta0 - pr.theta))
        items = []
        for k in range(len(mom)):
            S, m = mom.covariances[k], mom.means[k]
            mse = sqn(m) + sum((S[i, i] for i in range(pr.n)), Q(0))
            lam_ = lmin0 + xi(k, pr.N) * pr.alpha
            rhs = c / (lam_ * lam_) + pr.n * lmaxV / lam_
            items.append((rhs - mse, mse, rhs, {"k": k}))
        return worst(items)

    return fn


def _with_v(base: Any) -> Any:
    @st.composite
    def build(draw: Any) -> dict[str, Any]:
        d = draw(base)
        p = len(d["phis"][0]) if d["phis"] else 1
        d["V"] = draw(noise_variances(p))
        return d

    return build()


def _pe_v(budget: Any) -> Any:
    """Theorem 2's data: persistent (1.3) with the noise variance V of :func:`noise_variances` (ill-conditioned,
    tiny and huge, singular but nonzero for p = 2); horizons 8/50/80."""
    return _with_v(scaled_problems(n=(1, 3), p=(1, 2), ys=False, theta=True, length=(8, 50, 80))(budget))


REACH_V = (
    REACH.replace("8/50/100", "8/50/80")
    + "; noise variances V positive definite over twelve decades (condition up to 1e12), tiny and huge multiples of I, "
    "and singular but nonzero (rank one, diagonal with zeros) for p = 2"
)
R_T2_DET = Relation(
    "thm2-mse-bound",
    "theta_0 deterministic: E||theta~_k||^2 <= ||P_0^{-1} theta~_0||^2 / l_k^2 + n lambda_max(V) / l_k, "
    "l_k = lambda_min(P_0^{-1}) + xi(k, N) alpha (exact moments by covariance propagation)",
    _mse_bound(False),
)
R_T2_RND = Relation(
    "thm2-mse-bound-random-theta0",
    "theta_0 ~ N(theta, P_0): E||theta~_k||^2 <= n lambda_max(P_0^{-1}) / l_k^2 + n lambda_max(V) / l_k",
    _mse_bound(True),
)

MC_CONF = 0.95


def _mc_setup(K: int) -> dict[str, Any]:
    g = _given(K)
    pr = problem(g, noise_free=True)
    return {"pr": pr, **float_problem(pr)}


def check_thm2(ctx: Any) -> Any:
    """(a) the finite-k mean-square-error bound, with the exact moments of theta_k from covariance propagation of theta~_{k+1} = (I - P_{k+1} phi_k^T phi_k) theta~_k + P_{k+1} phi_k^T nu_k, fuzzed; reach: persistent data (1.3) with windows N = 1 up to 3/12/24 and horizons up to 8/50/80 steps, V positive definite over twelve decades, tiny and huge, and singular but nonzero (p = 2); (b) Monte Carlo: tail probabilities P(||theta_k - theta|| >= 0.1) at two horizons of a long run, with Wilson intervals at 95%, and the sampled mean-square error against the exact one."""
    K = ctx.budget.scaled(600, 1500, 6000)
    B = ctx.budget.scaled(400, 2000, 20000)
    setup = _mc_setup(K)
    Vf = np.array([[0.05]])
    early, late = K // 32, K
    rng = ctx.rng("thm2-mc")
    errs = mc_errors(
        setup["phis"],
        np.ones(K),
        setup["theta"],
        setup["theta0"],
        setup["P0"],
        Vf,
        (early, late),
        B,
        rng,
        random_theta0=False,
    )
    with flint.ctx.workprec(128):
        from theorems.maths.covariance import to_arb

        pr = setup["pr"]
        mom = error_moments(pr, flint.fmpq_mat([[flint.fmpq(1, 20)]]), random_theta0=False, K=late)
        exact = {}
        for k in (early, late):
            S = to_arb(mom.covariances[k])
            m = to_arb(mom.means[k])
            v = sum((S[i, i] for i in range(pr.n)), flint.arb(0)) + sum(
                (m[i, 0] ** 2 for i in range(pr.n)), flint.arb(0)
            )
            exact[k] = float(v.mid())
    yield tail_evidence(
        errs,
        0.1,
        expect="vanishing",
        early=early,
        late=late,
        confidence=MC_CONF,
        statement="thm2-montecarlo",
        what=f"RLS on the given persistent sequence, nu_k ~ N(0, 0.05), theta_0 = 0, theta = [1, -1], {B} runs",
        exact_mse=exact,
        trusts=("exact mean-square error by covariance propagation (Arb, 128 bits) for the agreement test",),
    )


claim(
    "ch2.rls.thm2", **SEC221, label="Theorem 2", equations=("(2.19)",), kind="theorem", form="asymptotic",
    statement="If the regressor sequence is persistent and (nu_k) is a zero-mean Gaussian white noise process, then "
    "the sequence of RLS estimates (theta_k) is consistent with respect to the true parameters theta.",
    reading="Stationary noise variance V in N^p, V != 0 (singular allowed).  theta_0 is read both as deterministic (the "
    "regularisation's theta_0) and as theta_0 ~ N(theta, P_0) (Theorem 6, of which Theorem 2 is said to be a "
    "corollary).  Consistency (2.19) follows by Chebyshev from E||theta_k - theta||^2 -> 0; the finite-k bound on "
    "E||theta_k - theta||^2 is what is checked, with exact moments.",
    uses=("ch4.consistency.thm6", "ch4.lemmas.lemma4"),
    hypotheses=[*on(THEOREM1, R_T2_DET, R_T2_RND), *on([NOISE_V], R_T2_DET, R_T2_RND)],
    checks=[Fuzzed(R_T2_DET, _pe_v, note=REACH_V), Fuzzed(R_T2_RND, _pe_v, note=REACH_V), Computed(check_thm2, trust="hypothesis cases, each decided exactly or with Arb balls (eigenvalues from the exact characteristic polynomial); Monte Carlo (seeded) with stated confidence")],
    title="Theorem 2: consistency of RLS.",
    notes="""As printed (section 2.2.1).

    The printed proof is deferred to Theorem 6 of chapter 4 (with beta_k = 1).""",
)


# ---- the remark: Gaussian estimates are consistent iff P_k -> 0 --------------------------------------------------------
@guarded
def _var_is_P(b: Any, inputs: Mapping[str, Any]) -> Measure:
    pr = problem(inputs, noise_free=True)
    mom = error_moments(pr, eye(pr.p), random_theta0=True)
    _, Ps = _rls_errors(pr)
    tot = Q(0)
    for k in range(len(mom)):
        D = mom.covariances[k] - Ps[k]
        tot += sum((D[i, j] ** 2 for i in range(pr.n) for j in range(pr.n)), Q(0))
    return Measure(margin=tot, test="==0", quantities={"K": pr.K})


R_VP = Relation(
    "var-theta-equals-P",
    "with theta_0 ~ N(theta, P_0) and nu_k ~ N(0, I_p), var(theta_k) = P_k for every k (so theta_k ~ N(theta, P_k))",
    _var_is_P,
    trust="exact rational arithmetic",
)


def check_gaussian_consistency(ctx: Any) -> Any:
    """(a) the premise is met by RLS itself when theta_0 ~ N(theta, P_0) and nu_k ~ N(0, I): var(theta_k) = P_k exactly (covariance propagation vs (2.18)); (b) the two finite forms behind the equivalence, as in Lemma 4."""
    yield from lemma4_evidence(ctx)


claim(
    "ch2.rls.gaussian-consistency", **SEC221, label="remark after Definition 2", equations=("(2.19)",), kind="remark",
    form="statement",
    statement="If theta_k ~ N(theta, P_k) for all k >= 0, it is straightforward to show that (theta_k) is consistent "
    "if and only if P_k -> 0 as k -> oo.",
    uses=("ch4.lemmas.lemma4",), hypotheses=on([P0_PD], R_VP),
    checks=[Fuzzed(R_VP, problems(n=(1, 3), p=(1, 2), length=(1, 6), ys=False, theta=True)), Computed(check_gaussian_consistency, trust="hypothesis cases, each decided in exact rational arithmetic (flint fmpq_mat); Arb erf; Monte Carlo")],
    title="Gaussian estimates N(theta, P_k) are consistent iff P_k -> 0 (Lemma 4 of chapter 4 with Sigma_k = P_k).",
)


_ = (Fraction, fuzz)

"""Chapter 2, section 2.2 (``ch2.rls``): the RLS cost (2.11)-(2.12), the normal equations (2.13) and
the recursion (2.14)-(2.18).

Each claim evaluates the printed formula in exact rational arithmetic on fuzzed data (rank-deficient
and persistent regressors, p >= 2 outputs, P_0 with eigenvalues over six decades); a printed form
that fails is refuted by a witness and its corrected form is a separate claim.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import flint
from hypothesis import strategies as st

from theorems.engine.claims import Measure, Relation, claim
from theorems.engine.sources import Fuzzed
from theorems.thesis.common.costs import fro2
from theorems.thesis.common.rls_hypotheses import P0_PD, P_EQUALS_N
from theorems.thesis.common.problems import (
    Q,
    eye,
    guarded,
    outer,
    problem,
    problems,
    quad,
    rls_step,
    stationarity,
)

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


@claim(
    "ch2.rls.normal-equations",
    **SEC,
    label="(2.13)",
    equations=("(2.11)", "(2.12)", "(2.13)"),
    kind="proposition",
    form="identity",
    statement="With (2.12) and P_0 positive definite, (2.11) is a strictly convex quadratic form whose unique "
    "global minimiser is given by the normal equations (2.13): theta_{k+1} = (P_0^{-1} + sum_{i=0}^k "
    "phi_i^T phi_i)^{-1} (sum_{i=0}^k phi_i^T y_i + P_0^{-1} theta_0).",
    hypotheses=[P0_PD],
    checks=[Fuzzed(R213, DATA)],
)
def check_normal_equations(ctx: Any) -> Any:
    """The normal equations (2.13) minimise the regularised cost (2.11)-(2.12).

    Statement
    ---------
    As printed (section 2.2).

    Checks
    ------
    For each k, the symmetric differences J(theta + e_j) - J(theta - e_j) of (2.11)-(2.12), evaluated as printed at theta = (2.13), vanish (for a quadratic they are twice the gradient); fuzzed over rank-deficient and persistent regressors, p up to 3.

    Trust
    -----
    hypothesis cases, each decided in exact rational arithmetic (flint fmpq_mat)
    """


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


@claim(
    "ch2.rls.2-14",
    **SEC,
    label="(2.14)",
    equations=("(2.13)", "(2.14)"),
    kind="proof step",
    form="identity",
    statement="To do so, set P_k^{-1} = P_0^{-1} + sum_{i=0}^k phi_i^T phi_i. We obtain the recursion equation for "
    "the inverse P_{k+1}^{-1} = P_k^{-1} + phi_k^T phi_k (2.14).",
    hypotheses=[P0_PD],
    checks=[Fuzzed(R_DEF0, DATA), Fuzzed(R_DEF, DATA)],
)
def check_2_14(ctx: Any) -> Any:
    """The definition of P_k that precedes (2.14), against (2.14) and the given P_0.

    Statement
    ---------
    As printed.

    Checks
    ------
    (a) at k = 0 the definition reads P_0^{-1} = P_0^{-1} + phi_0^T phi_0; (b) the difference of consecutive defined P_k^{-1} is phi_{k+1}^T phi_{k+1}, not phi_k^T phi_k as (2.14) says.  Both exact.

    Trust
    -----
    hypothesis cases, each decided in exact rational arithmetic (flint fmpq_mat)

    Notes
    -----
    The definition is off by one: the matrix of (2.13) is P_{k+1}^{-1} = P_0^{-1} + sum_{i=0}^k, i.e. P_k^{-1} = P_0^{-1} + sum_{i=0}^{k-1} phi_i^T phi_i, which is (7.12) of chapter 7.
    """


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


@claim(
    "ch2.rls.2-14.corrected",
    **SEC,
    label="(2.14)",
    equations=("(2.13)", "(2.14)", "(7.12)"),
    kind="proof step",
    form="identity",
    statement="Corrected: set P_k^{-1} = P_0^{-1} + sum_{i=0}^{k-1} phi_i^T phi_i (as (7.12)); then (2.14) "
    "P_{k+1}^{-1} = P_k^{-1} + phi_k^T phi_k, and the matrix inverted in (2.13) is P_{k+1}^{-1}.",
    corrects="ch2.rls.2-14",
    hypotheses=[P0_PD],
    checks=[Fuzzed(R_DEFC, DATA)],
)
def check_2_14_corrected(ctx: Any) -> Any:
    """The definition of P_k with the sum to k - 1.

    Statement
    ---------
    As stated.

    Checks
    ------
    Exact, fuzzed.

    Trust
    -----
    hypothesis cases, each decided in exact rational arithmetic (flint fmpq_mat)
    """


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


@claim(
    "ch2.rls.2-15",
    **SEC,
    label="(2.15)",
    equations=("(2.15)", "(2.18)"),
    kind="proof step",
    form="well-formed",
    statement="By the matrix inversion lemma, P_{k+1} = P_k - P_k phi_k^T (I_n + phi_k P_k phi_k^T)^{-1} phi_k P_k "
    "(2.15); the same formula is (2.18).",
    checks=[Fuzzed(R215S, DATA)],
)
def check_2_15(ctx: Any) -> Any:
    """The identity matrix inside the inverse of (2.15) and (2.18).

    Statement
    ---------
    As printed, with phi_k in R^{p x n} (section 2.2).

    Checks
    ------
    The sizes of the two summands; fuzzed over n = 1..3, p = 1..3.

    Trust
    -----
    matrix sizes (integers)

    Notes
    -----
    phi_k P_k phi_k^T is p x p: the identity must be I_p (as in (4.12) and (7.8)); I_n is defined only when p = n.  A claim about the formula's well-formedness uses nothing (the derivation from (2.14) is ch2.rls.2-15.corrected); the printed algorithm (2.17)-(2.18) rests on it (ch2.rls.algorithm).
    """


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


@claim(
    "ch2.rls.2-15.corrected",
    **SEC,
    label="(2.15)",
    equations=("(2.14)", "(2.15)", "(2.18)"),
    kind="proof step",
    form="identity",
    statement="Corrected: P_{k+1} = P_k - P_k phi_k^T (I_p + phi_k P_k phi_k^T)^{-1} phi_k P_k, the inverse of "
    "P_k^{-1} + phi_k^T phi_k (matrix inversion lemma).",
    corrects="ch2.rls.2-15",
    uses=("ch2.rls.2-14.corrected",),
    hypotheses=[P0_PD],
    checks=[Fuzzed(R215, DATA)],
)
def check_2_15_corrected(ctx: Any) -> Any:
    """(2.15) with I_p inverts (2.14).

    Statement
    ---------
    As stated.

    Checks
    ------
    P_{k+1} (P_k^{-1} + phi_k^T phi_k) = I exactly along fuzzed sequences.

    Trust
    -----
    hypothesis cases, each decided in exact rational arithmetic (flint fmpq_mat)
    """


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


@claim(
    "ch2.rls.2-16",
    **SEC,
    label="(2.16)",
    equations=("(2.13)", "(2.16)"),
    kind="proof step",
    form="identity",
    statement="A straightforward application of the matrix inversion lemma to (2.13) and some calculation yields "
    "theta_{k+1} = theta_k + P_{k+1} phi_k^T (y_k - phi_k theta_k) (2.16).",
    reading="P_{k+1} is the matrix inverted in (2.13), P_{k+1}^{-1} = P_0^{-1} + sum_{i=0}^k phi_i^T phi_i (the "
    "corrected definition, see ch2.rls.2-14); theta_0 is the regularisation's theta_0.",
    uses=("ch2.rls.normal-equations", "ch2.rls.2-14.corrected"),
    hypotheses=[P0_PD],
    checks=[Fuzzed(R216, DATA)],
)
def check_2_16(ctx: Any) -> Any:
    """(2.16) from the normal equations.

    Statement
    ---------
    As printed.

    Checks
    ------
    Exact, fuzzed.

    Trust
    -----
    hypothesis cases, each decided in exact rational arithmetic (flint fmpq_mat)
    """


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


@claim(
    "ch2.rls.algorithm",
    **SEC,
    label="(2.17)-(2.18)",
    equations=("(2.13)", "(2.17)", "(2.18)"),
    kind="proposition",
    form="identity",
    statement="Thus we have derived the ordinary RLS algorithm theta_{k+1} = theta_k + P_{k+1} phi_k^T (y_k - phi_k "
    "theta_k) (2.17), P_{k+1} = P_k - P_k phi_k^T (I_n + phi_k P_k phi_k^T)^{-1} phi_k P_k (2.18), where theta_0 and "
    "P_0 are specified by the regularisation term.",
    reading="As printed (2.18) has I_n, which typechecks only for p = n (ch2.rls.2-15): the claim rests on that "
    "formula, and its own evidence is the recursion on square regressors, where the print is defined.  The meaningful "
    "reading, I_p, is ch2.rls.algorithm.corrected.",
    uses=("ch2.rls.2-15", "ch2.rls.2-16"),
    hypotheses=[P0_PD, P_EQUALS_N],
    checks=[Fuzzed(R217, SQUARE)],
)
def check_algorithm(ctx: Any) -> Any:
    """The RLS recursion (2.17)-(2.18) as printed computes the minimisers (2.13).

    Statement
    ---------
    As printed, with I_n.

    Checks
    ------
    Run (2.17)-(2.18) exactly and compare with (2.13) at every step, on square regressors (p = n = 1..3), the only ones for which I_n + phi_k P_k phi_k^T is defined.

    Trust
    -----
    hypothesis cases, each decided in exact rational arithmetic (flint fmpq_mat)

    Notes
    -----
    Headline ill-formed: it rests on ch2.rls.2-15 (I_n + phi_k P_k phi_k^T is not defined for p != n).
    """


@claim(
    "ch2.rls.algorithm.corrected",
    **SEC,
    label="(2.17)-(2.18)",
    equations=("(2.13)", "(2.17)", "(2.18)"),
    kind="proposition",
    form="identity",
    statement="Corrected: the RLS algorithm (2.17) with P_{k+1} = P_k - P_k phi_k^T (I_p + phi_k P_k phi_k^T)^{-1} "
    "phi_k P_k computes the minimisers theta_{k+1} (2.13) of (2.11)-(2.12).",
    corrects="ch2.rls.algorithm",
    uses=("ch2.rls.2-15.corrected", "ch2.rls.2-16"),
    hypotheses=[P0_PD],
    checks=[Fuzzed(R217C, DATA)],
)
def check_algorithm_corrected(ctx: Any) -> Any:
    """The RLS recursion with I_p computes the minimisers (2.13).

    Statement
    ---------
    As stated.

    Checks
    ------
    Run (2.17)-(2.18) with I_p exactly and compare with (2.13) at every step; n, p = 1..3.

    Trust
    -----
    hypothesis cases, each decided in exact rational arithmetic (flint fmpq_mat)
    """

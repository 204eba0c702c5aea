"""Chapter 7, section 7.4.1: RLS (7.6)-(7.8), the error recursion (7.9)-(7.12), its nonzero
equilibria, and Proposition 4 with its Lyapunov function (7.13)-(7.14).

The state of (7.9)-(7.10) is the error ``theta~_k``; ``P_k`` is fixed by ``P_0`` and ``(S_k)``
through (7.12), so from a start ``k_0`` the system is linear, ``theta~_k = P_k P_{k_0}^{-1}
theta~_{k_0}``.  Uniform Lyapunov stability (Definition 5 ii)) means ``sup_{k >= k_0 >= 0}
||P_k P_{k_0}^{-1}|| < inf`` for the given ``(S_k)``.  For ``n = 1`` that norm is ``P_k / P_{k_0} <=
1``; for ``n >= 2`` it is not bounded: a fixed sequence of ``N^2`` (``X`` below, itself PE) reaches
growth ``~ 4^j / 2`` in one step at its ``j``-th stage, so Proposition 4 fails as printed, while
Lyapunov stability (Definition 5 i)) holds with ``delta(k_0, eps) = eps / (lambda_max(P_0)
lambda_max(P_{k_0}^{-1}))``.  Its proof fails at two displayed steps (the lower bound of ``V`` and
``Delta V <= 0``), each with a witness.
"""

from __future__ import annotations

import functools
from collections.abc import Mapping
from fractions import Fraction
from typing import Any

import flint
from hypothesis import strategies as st

from oracles.excitation import findings as XF
from oracles.numerics import recursions as RR
from oracles.numerics.backends import ExactBackend
from oracles.numerics.exact import lam_max, lam_min, rmin
from theorems.engine.claims import Hypothesis, Measure, Relation, claim
from theorems.engine.sources import Fuzzed, Given
from theorems.thesis.ch7._excitation import (
    FUZZ_TRUST,
    H_P0,
    H_PSD,
    Pinv_at,
    as_mats,
    col,
    eye,
    fl,
    horizon,
    mat,
    rls_cases,
    rls_path,
    sqn,
    uniform_relation,
)
from theorems.thesis.common.problems import guarded, problem, problems, stationarity

SEC = {"chapter": 7, "section": "7.4.1"}
PROP4 = {**SEC, "label": "Proposition 4"}
EX = ExactBackend()
RLS_DATA = problems(n=(1, 3), p=(1, 2), length=(1, 6), ys=False, theta=True)
CASES = rls_cases(n=(1, 3), length=(1, 8))
TRAJ = lambda ctx: ctx.budget.scaled(120, 800, 8000)  # noqa: E731 - trajectory searches get more cases
REACH = (
    "n = 1..3; rank-one, zero and full-rank terms (weights 2^-40..2^40), one fixed direction (rank-deficient sums), "
    "directions turning toward each other (barely persistent); P_0 of condition up to 2^24; every start k_0; horizons of 10 "
    "(quick), 60 (standard), 120 (deep) steps; target: the largest growth relative to the bound"
)


def _rls_run(pr: Any) -> tuple[list[Any], list[Any]]:
    """(7.7)-(7.8) as printed, exactly: P_{k+1} = P_k - P_k phi^T (I_p + phi P_k phi^T)^{-1} phi P_k and
    theta_{k+1} = theta_k + P_{k+1} phi^T (y_k - phi theta_k)."""
    th, P = pr.theta0, pr.P0
    ths, Ps = [th], [P]
    for k in range(pr.K):
        phi = pr.phis[k]
        P = RR.rls_covariance(EX, P, phi)  # (7.8)
        th = th + P * phi.transpose() * (pr.ys[k] - phi * th)  # (7.7)
        ths.append(th)
        Ps.append(P)
    return ths, Ps


def _J(pr: Any, k: int):  # (7.6)
    P0inv = pr.P0.inv()

    def J(t: Any) -> Any:
        tot = flint.fmpq(0)
        for i in range(k + 1):
            e = pr.ys[i] - pr.phis[i] * t
            tot += (e.transpose() * e)[0, 0]
        d = t - pr.theta0
        return tot + (d.transpose() * P0inv * d)[0, 0]

    return J


@guarded
def _min76(b: Any, inputs: Mapping[str, Any]) -> Measure:
    pr = problem(inputs, noise_free=True)
    ths, _ = _rls_run(pr)
    tot = sum((stationarity(_J(pr, k), ths[k + 1]) for k in range(pr.K)), flint.fmpq(0))
    return Measure(margin=tot, test="==0", quantities={"K": pr.K, "n": pr.n, "p": pr.p})


R_MIN = Relation(
    "7.6-minimiser",
    "theta_{k+1} of (7.7)-(7.8) minimises J_k (7.6): the symmetric differences of J_k vanish at it, every k",
    _min76,
    trust=FUZZ_TRUST,
)


claim(
    "ch7.rls.recursion", **SEC, label="Section 7.4.1", equations=("(7.6)", "(7.7)", "(7.8)"), kind="remark",
    form="equality",
    statement="For all k, J_k (7.6) is strictly convex with a unique global minimiser theta_{k+1} = min J_k; the "
    "RLS algorithm (7.7)-(7.8) computes theta_{k+1} recursively.",
    reading="'theta_{k+1} = min_{theta~} J_k(theta~)' read as the minimiser (argmin), as the sentence says.",
    checks=[Fuzzed(R_MIN, RLS_DATA)], title="(7.7)-(7.8) compute the minimiser of (7.6).",
    notes="""As printed, (7.6)-(7.8).

    min read as argmin.

    Fuzzed RLS problems (n = 1..3, p = 1..2, rank-deficient and spread-spectrum regressors, y_k = phi_k theta): the
    recursion (7.7)-(7.8) run exactly; J_k evaluated as printed is stationary at theta_{k+1} for every k (for a strictly
    convex quadratic: the minimiser).""",
)


@guarded
def _err79(b: Any, inputs: Mapping[str, Any]) -> Measure:
    pr = problem(inputs, noise_free=True)
    ths, Ps = _rls_run(pr)
    tot = flint.fmpq(0)
    for k in range(pr.K):
        S = pr.phis[k].transpose() * pr.phis[k]
        d1 = (ths[k + 1] - pr.theta) - Ps[k + 1] * Ps[k].inv() * (ths[k] - pr.theta)  # (7.9)
        d2 = Ps[k + 1].inv() - Ps[k].inv() - S  # (7.10)
        tot += sqn(d1) + sum((d2[i, j] ** 2 for i in range(pr.n) for j in range(pr.n)), flint.fmpq(0))
    return Measure(margin=tot, test="==0", quantities={"K": pr.K})


R_ERR = Relation(
    "7.9-7.10-from-7.7-7.8",
    "with theta~_k = theta_k - theta and S_k = phi_k^T phi_k, (7.7)-(7.8) give theta~_{k+1} = P_{k+1} P_k^{-1} theta~_k "
    "(7.9) and P_{k+1}^{-1} = P_k^{-1} + S_k (7.10)",
    _err79,
    trust=FUZZ_TRUST,
)


claim(
    "ch7.rls.error-recursion", **SEC, label="Section 7.4.1", equations=("(7.9)", "(7.10)"), kind="remark",
    form="equality",
    statement="Defining theta~_k = theta_k - theta and S_k = phi_k^T phi_k, the update equations (7.9) theta~_{k+1} = "
    "P_{k+1} P_k^{-1} theta~_k and (7.10) P_{k+1}^{-1} = P_k^{-1} + S_k follow from (7.7) and (7.8).",
    uses=("ch7.rls.recursion",), checks=[Fuzzed(R_ERR, RLS_DATA)], title="(7.9)-(7.10) from (7.7)-(7.8).",
    notes="Fuzzed noise-free problems: (7.7)-(7.8) run exactly and both identities decided exactly at every step.",
)


def _sol(b: Any, inputs: Mapping[str, Any]) -> Measure:
    S = as_mats(inputs)
    P0inv = mat(inputs["P0"]).inv()
    th0 = col(inputs["theta"])
    ths, Ps = rls_path(P0inv, S, th0, 0)
    tot = flint.fmpq(0)
    n = P0inv.nrows()
    for k in range(len(S) + 1):
        Pk = Pinv_at(P0inv, S, k)  # (7.12)
        D = Ps[k] - Pk
        tot += sum((D[i, j] ** 2 for i in range(n) for j in range(n)), flint.fmpq(0))
        tot += sqn(ths[k] - Pk.inv() * P0inv * th0)  # (7.11)
    return Measure(margin=tot, test="==0", quantities={"K": len(S)})


R_SOL = Relation(
    "7.11-7.12",
    "(7.9)-(7.10) solved: theta~_k = P_k P_0^{-1} theta~_0 (7.11) and P_k^{-1} = P_0^{-1} + sum_{i=0}^{k-1} S_i (7.12)",
    _sol,
    trust=FUZZ_TRUST,
)


claim(
    "ch7.rls.solution", **SEC, label="Section 7.4.1", equations=("(7.11)", "(7.12)"), kind="remark",
    form="equality",
    statement="Equations (7.9) and (7.10) can be solved to yield theta~_k = P_k P_0^{-1} theta~_0 (7.11) and P_k^{-1} "
    "= P_0^{-1} + sum_{i=0}^{k-1} S_i (7.12).",
    hypotheses=[H_PSD, H_P0], checks=[Fuzzed(R_SOL, rls_cases(n=(1, 3), length=(1, 10), start=False))],
    title="(7.11)-(7.12) solve (7.9)-(7.10).",
    notes="""Fuzzed prefixes (n = 1..3; rank-one, zero, tiny and huge terms; P_0 with condition up to 2^24): (7.9)-(7.10)
    iterated exactly against the closed forms at every k.""",
)


# ---- nonzero equilibria (section 7.4.1) ---------------------------------------------------------------------
def _h_common_null(b: Any, inputs: Mapping[str, Any]) -> bool:
    p = col(inputs["p"])
    return sqn(p) != 0 and all(sqn(M * p) == 0 for M in as_mats(inputs))


H_NULL = Hypothesis("p in N(S_k) minus {0} for all k", "p != 0 and S_k p = 0 for every k", _h_common_null)


def _equilibrium(b: Any, inputs: Mapping[str, Any]) -> Measure:
    S = as_mats(inputs)
    P0inv = mat(inputs["P0"]).inv()
    p = col(inputs["p"])
    k0 = int(Fraction(inputs["k0"]))
    ths, _ = rls_path(P0inv, S, p, k0)
    moved = sum((sqn(t - p) for t in ths), flint.fmpq(0))
    return Measure(margin=moved, test="==0", quantities={"steps": len(S) - k0})


R_EQ = Relation(
    "nonzero-equilibrium",
    "if p in N(S_k) minus {0} for all k, then theta~_k = p for every k >= k_0 from theta~_{k_0} = p: a nonzero "
    "equilibrium of (7.9)-(7.10)",
    _equilibrium,
    trust=FUZZ_TRUST,
)


@st.composite
def _null_cases(draw: Any) -> dict[str, Any]:
    n = draw(st.integers(2, 3))
    p = [Fraction(draw(st.integers(-3, 3))) for _ in range(n)]
    if not any(p):
        p[0] = Fraction(1)
    pp = sum(v * v for v in p)
    K = draw(st.integers(1, 8))
    S = []
    for _ in range(K):
        v = [Fraction(draw(st.integers(-3, 3))) for _ in range(n)]
        dot = sum(a * b for a, b in zip(v, p))
        w = [a - dot / pp * b for a, b in zip(v, p)]  # projected onto p-perp
        c = Fraction(2) ** draw(st.integers(-12, 12))
        S.append([[c * w[i] * w[j] for j in range(n)] for i in range(n)])
    base = draw(rls_cases(n=(n, n), length=(1, 1)))
    return {"P0": base["P0"], "S": S, "p": p, "k0": draw(st.integers(0, K - 1))}


claim(
    "ch7.rls.nonzero-equilibria", **SEC, label="Section 7.4.1", equations=("(7.9)", "(7.10)"), kind="remark",
    form="statement",
    statement="If there exists p in N(S_k) minus {0} for all k in N_0, then p is a nonzero equilibrium of "
    "(7.9)-(7.10). Thus we restrict our attention to the case where the intersection over k of N(S_k) is the empty "
    "set, which corresponds to the case where RLS converges to the true parameters regardless of the initial "
    "conditions.",
    reading="'the intersection of N(S_k) = emptyset' read '= {0}' (every null space contains 0, so as printed the case "
    "would be empty: a typo); 'corresponds to' read as necessary: a common null vector p != 0 is an equilibrium, so "
    "convergence from every initial condition needs the intersection to be {0} (it is not sufficient: S_k = "
    "1/(k+1)^2 has it and RLS does not converge, section 7.5).",
    hypotheses=[H_PSD, H_P0, H_NULL], checks=[Fuzzed(R_EQ, _null_cases())],
    title="A common null vector of (S_k) is a nonzero equilibrium of (7.9)-(7.10).",
    notes="""As printed (section 7.4.1).

    The intersection of the null spaces is read {0}, not the empty set.

    Fuzzed sequences in N^2, N^3 whose terms all annihilate a drawn p != 0 (projections of drawn directions, weights
    from 2^-12 to 2^12), any P_0 and start k_0: theta~_k = p for every k >= k_0, exactly.

    Finding (typo, section 7.4.1): the intersection of the N(S_k) is written = emptyset where {0} is meant.""",
)


# ---- Proposition 4 -------------------------------------------------------------------------------------------
def _h_C(b: Any, inputs: Mapping[str, Any]) -> bool:
    return Fraction(inputs["C"]) > 0


H_C = Hypothesis("C > 0", "a candidate bound C = eps / delta(eps) of Definition 5 ii) (eps = 1)", _h_C)
R_UNIFORM = uniform_relation(
    "uniform-bound-on-X",
    "uniform Lyapunov stability for the fixed sequence X (P_0 = I, n = 2): a delta(eps) for every k_0 means some C "
    "with |theta~_k| <= C |theta~_k0| for all k >= k_0 >= 0; the relation searches the stages of X for a growth "
    "above the given C",
)


claim(
    "ch7.rls.proposition4", **PROP4, equations=("(7.9)", "(7.10)"), kind="proposition", form="statement",
    statement="Let (S_k) subset N^n and P_0 in P^n. Then the zero equilibrium of (7.9)-(7.10) is uniformly Lyapunov "
    "stable.",
    reading="Definition 5 ii) for the linear system theta~_{k+1} = P_{k+1} P_k^{-1} theta~_k with P_k from (7.12): "
    "there is C (= eps / delta(eps)) with |theta~_k| <= C |theta~_{k_0}| for every k >= k_0 >= 0.",
    uses=(
        "ch7.rls.proposition4.proof.upper-bound",
        "ch7.rls.proposition4.proof.lower-bound",
        "ch7.rls.proposition4.proof.7-14",
        "ch7.rls.proposition4.proof.monotone",
        "ch7.rls.proposition4.proof.decrease",
        "ch7.rls.proposition4.proof.conclusion",
    ),
    hypotheses=[H_C], checks=[Given(R_UNIFORM, {"C": 10**6}, "C = 10^6", instance=False)],
    title="Proposition 4: the RLS error is uniformly Lyapunov stable -- false for n >= 2.",
    notes="""Definition 5 ii) for the error recursion with P_k fixed by (7.12).

    The fixed sequence X in N^2 (theorems.thesis.ch7._excitation.x_stages; P_0 = I; X is PE with N = 1, alpha = 1): at its j-th
    stage a single step from theta~_{2j-1} = e_2 multiplies the error norm by about 4^j / 2 (exactly 2.1 x 10^6 at
    j = 11).  For any C the relation finds a stage whose growth exceeds C, so no delta(eps) serves every k_0; the
    witness is C = 10^6 (replay it with any C).  For n = 1 the growth is P_k / P_k0 <= 1 and the proposition holds
    (ch7.rls.proposition4.corrected).

    Finding: uniform Lyapunov stability fails for n >= 2 (the proof's Lyapunov function does not decrease and its lower
    bound fails, see the proof steps); Lyapunov stability (Definition 5 i)), which GAS needs, holds.""",
)


def _stable(b: Any, inputs: Mapping[str, Any]) -> Measure:
    S = as_mats(inputs)
    P0 = mat(inputs["P0"])
    P0inv = P0.inv()
    n = P0.nrows()
    k0 = int(Fraction(inputs["k0"]))
    th = col(inputs["theta"])
    ths, Ps = rls_path(P0inv, S, th, k0)
    lmax_p0 = lam_max(P0)
    base = sqn(Ps[0] * th)  # |P_k0^{-1} theta~_k0|^2
    items = []
    for t in ths[1:]:
        items.append(lmax_p0 * lmax_p0 * base - sqn(t))  # |theta~_k| <= lambda_max(P_0) |P_k0^{-1} theta~_k0|
        if n == 1:
            items.append(sqn(th) - sqn(t))  # n = 1: |theta~_k| <= |theta~_k0|
    if not items:
        return Measure(outside="no step after k_0")
    m = rmin(items)
    worst_growth = max((fl(sqn(t)) / fl(sqn(th)) for t in ths[1:]), default=0.0) ** 0.5
    return Measure(
        margin=m,
        test=">=0",
        quantities={"n": n, "k_0": k0, "max |theta~_k| / |theta~_k0|": worst_growth},
        scale=max(fl(lmax_p0) ** 2 * fl(base), fl(sqn(th)), 1e-300),
    )


R_STABLE = Relation(
    "lyapunov-stable",
    "for k >= k_0: |theta~_k| <= lambda_max(P_0) |P_{k_0}^{-1} theta~_{k_0}| (so delta(k_0, eps) = eps / "
    "(lambda_max(P_0) lambda_max(P_{k_0}^{-1})) works), and |theta~_k| <= |theta~_{k_0}| when n = 1",
    _stable,
    trust=FUZZ_TRUST,
)


claim(
    "ch7.rls.proposition4.corrected", **PROP4, equations=("(7.9)", "(7.10)", "(7.11)", "(7.12)"),
    kind="proposition", form="statement",
    statement="Corrected: the zero equilibrium of (7.9)-(7.10) is Lyapunov stable for every (S_k) subset N^n and P_0 "
    "in P^n, with delta(k_0, eps) = eps / (lambda_max(P_0) lambda_max(P_{k_0}^{-1})) (|theta~_k| = |P_k P_{k_0}^{-1} "
    "theta~_{k_0}| and P_k <= P_0); for n = 1 it is uniformly Lyapunov stable with delta = eps (P_k / P_{k_0} <= 1).",
    corrects="ch7.rls.proposition4", hypotheses=[H_PSD, H_P0],
    checks=[Fuzzed(R_STABLE, lambda ctx: rls_cases(n=(1, 3), length=(1, horizon(ctx))), examples=TRAJ, note=REACH)],
    title="Proposition 4 corrected: Lyapunov stable for every n, uniformly for n = 1.",
    notes="""Trajectories of (7.9)-(7.10) from every start k_0, fuzzed over n = 1..3 (rank-one, zero, tiny and huge terms,
    directions turning toward each other, P_0 with condition up to 2^24, theta~_{k_0} anywhere), the search steered
    toward the largest growth |theta~_k| relative to the bound; both bounds decided exactly (lambda_max(P_0) an Arb
    ball from the exact characteristic polynomial).""",
)


# ---- the proof ---------------------------------------------------------------------------------------------
def _state(inputs: Mapping[str, Any]) -> tuple[flint.fmpq_mat, flint.fmpq_mat, flint.fmpq_mat, flint.fmpq_mat]:
    """(P_0^{-1}, X = P_k^{-1} at k = k_0 (reached by (7.12)), Y = P_{k+1}^{-1}, theta)."""
    S = as_mats(inputs)
    P0inv = mat(inputs["P0"]).inv()
    k0 = int(Fraction(inputs["k0"]))
    X = Pinv_at(P0inv, S, k0)
    Y = X + S[k0] if k0 < len(S) else X
    return P0inv, X, Y, col(inputs["theta"])


def _W(X: flint.fmpq_mat) -> flint.fmpq_mat:
    """P_k^{-1} (I + P_k^{-2})^{-1} P_k^{-1} with X = P_k^{-1}: the matrix of V(k, .) (7.13)."""
    n = X.nrows()
    return X * (eye(n) + X * X).inv() * X


def _V(X: flint.fmpq_mat, th: flint.fmpq_mat) -> flint.fmpq:
    return (th.transpose() * _W(X) * th)[0, 0]


def _frob(D: flint.fmpq_mat) -> flint.fmpq:
    return sum((D[i, j] ** 2 for i in range(D.nrows()) for j in range(D.ncols())), flint.fmpq(0))


def _upper(b: Any, inputs: Mapping[str, Any]) -> Measure:
    _, X, _, th = _state(inputs)
    n = X.nrows()
    Bm = (eye(n) + X * X).inv()
    ident = _frob(eye(n) - X * Bm * X - Bm)
    v = _V(X, th)
    return Measure(
        margin=sqn(th) - v - ident,
        test=">=0",
        quantities={"V": v, "|theta|^2": sqn(th), "identity residual": ident},
        scale=fl(sqn(th)) or 1.0,
    )


R_UPPER = Relation(
    "V<=|theta|^2",
    "I - P_k^{-1} (I + P_k^{-2})^{-1} P_k^{-1} = (I + P_k^{-2})^{-1} in P^n, hence V(k, theta) <= |theta|^2",
    _upper,
    trust=FUZZ_TRUST,
)



claim(
    "ch7.rls.proposition4.proof.upper-bound", **PROP4, equations=("(7.13)",), kind="proof step", form="inequality",
    statement="V(k, theta~) = theta~^T P_k^{-1} (I_n + P_k^{-2})^{-1} P_k^{-1} theta~ (7.13) is continuous with V(k, 0) "
    "= 0; since (I + P_k^{-2})^{-1} in P^n satisfies I - P_k^{-1}(I + P_k^{-2})^{-1} P_k^{-1} = (I + P_k^{-2})^{-1}, "
    "V(k, theta~) <= ||theta~||^2.",
    hypotheses=[H_PSD, H_P0], checks=[Fuzzed(R_UPPER, CASES)],
    title="Proposition 4's proof: the upper bound h(r) = r^2 of V (7.13).",
    notes="At states P_k^{-1} reached by (7.12) from fuzzed data, the identity (exactly, entrywise) and the bound.",
)


def _lower_links(b: Any, inputs: Mapping[str, Any], link: int) -> Measure:
    P0inv, X, _, th = _state(inputs)
    n = X.nrows()
    Bm = (eye(n) + X * X).inv()
    Xt = X * th
    t2 = sqn(th)
    nX = lam_max(X)  # ||P_k^{-1}|| (spectral norm of a positive-definite matrix)
    n0 = lam_max(P0inv)
    v = _V(X, th)
    lmB = lam_min(Bm)
    terms = [
        v,
        lmB * sqn(Xt),
        sqn(Xt) / lam_max(eye(n) + X * X),
        nX * nX / (1 + nX * nX) * t2,
        n0 * n0 / (1 + n0 * n0) * t2,
    ]
    if link == 4 and X == P0inv:  # k = 0: the two sides coincide
        return Measure(margin=flint.fmpq(0), test=">=0", quantities={"k": 0})
    if link == 2:  # an equality: lambda_min((I + X^2)^{-1}) = ||I + X^2||^{-1}
        m = lmB * lam_max(eye(n) + X * X) - 1
        return Measure(margin=m, test="==0", quantities={"lambda_min(B) ||I + X^2||": m + 1})
    lhs, rhs = terms[link - 1], terms[link]
    return Measure(margin=lhs - rhs, test=">=0", quantities={"lhs": lhs, "rhs": rhs}, scale=fl(lhs) + fl(rhs) or 1.0)


_LINK_TEXT = {
    1: "theta^T P_k^{-1} (I + P_k^{-2})^{-1} P_k^{-1} theta >= lambda_min((I + P_k^{-2})^{-1}) ||P_k^{-1} theta||^2",
    2: "lambda_min((I + P_k^{-2})^{-1}) = ||I + P_k^{-2}||^{-1}",
    3: "||I + P_k^{-2}||^{-1} ||P_k^{-1} theta||^2 >= (1 + ||P_k^{-1}||^2)^{-1} ||P_k^{-1}||^2 ||theta||^2",
    4: "(1 + ||P_k^{-1}||^2)^{-1} ||P_k^{-1}||^2 ||theta||^2 >= (1 + ||P_0^{-1}||^2)^{-1} ||P_0^{-1}||^2 ||theta||^2",
}
R_LINKS = [
    Relation(
        f"lower-link{i}",
        f"Proposition 4's lower bound, link {i}: {_LINK_TEXT[i]}",
        functools.partial(_lower_links, link=i),
        trust=FUZZ_TRUST,
    )
    for i in range(1, 5)
]
_P4_WITNESS = {"P0": [[1, 0], [0, Fraction(1, 2)]], "S": [[[0, 0], [0, 0]]], "theta": [1, 0], "k0": 0}


claim(
    "ch7.rls.proposition4.proof.lower-bound", **PROP4, equations=("(7.13)",), kind="proof step", form="inequality",
    statement="Since S_k >= 0, P_k^{-1} is nondecreasing, and thus theta~^T P_k^{-1}(I_n + P_k^{-2})^{-1} P_k^{-1} "
    "theta~ >= lambda_min((I_n + P_k^{-2})^{-1}) ||P_k^{-1} theta~||^2 = ||I_n + P_k^{-2}||^{-1} ||P_k^{-1} theta~||^2 "
    ">= (1 + ||P_k^{-1}||^2)^{-1} ||P_k^{-1}||^2 ||theta~||^2 >= (1 + ||P_0^{-1}||^2)^{-1} ||P_0^{-1}||^2 "
    "||theta~||^2, the final step because x/(1 + x) is nondecreasing.",
    reading="||.|| the spectral norm (lambda_max of a positive-definite matrix); each link a separate relation, at "
    "states P_k^{-1} reached by (7.12).",
    hypotheses=[H_PSD, H_P0],
    checks=[
        *[Fuzzed(r, CASES) for r in R_LINKS],
        Given(R_LINKS[2], _P4_WITNESS, "P_0^{-1} = diag(1, 2), theta = e_1, k = 0", instance=False),
    ],
    title="Proposition 4's proof: the lower bound g of V -- its third link fails for n >= 2.",
    notes="""Spectral norms; every link separately.

    Each link fuzzed at reachable states (n = 1..3); link 3, which uses ||P_k^{-1} theta|| >= ||P_k^{-1}|| ||theta||,
    decided at P_0^{-1} = diag(1, 2), theta = e_1, k = 0: ||P_0^{-1} theta||^2 / ||I + P_0^{-2}|| = 1/5 against
    ||P_0^{-1}||^2 / (1 + ||P_0^{-1}||^2) = 4/5 (and V = 1/2 < 4/5: the chain's two ends).

    Finding: the lower bound needs lambda_min(P_0^{-1}) in place of the norm (ch7.rls.proposition4.proof.lower-bound.corrected).""",
)


def _lower_corr(b: Any, inputs: Mapping[str, Any]) -> Measure:
    P0inv, X, _, th = _state(inputs)
    l0 = lam_min(P0inv)
    v = _V(X, th)
    rhs = l0 * l0 / (1 + l0 * l0) * sqn(th)
    return Measure(margin=v - rhs, test=">=0", quantities={"V": v, "bound": rhs}, scale=fl(v) + fl(rhs) or 1.0)


R_LOWER_C = Relation(
    "V>=f(lambda_min(P0^-1))|theta|^2",
    "V(k, theta) >= lambda_min(P_0^{-1})^2 / (1 + lambda_min(P_0^{-1})^2) ||theta||^2 (x^2/(1+x^2) increases and every "
    "eigenvalue of P_k^{-1} is >= lambda_min(P_0^{-1}))",
    _lower_corr,
    trust=FUZZ_TRUST,
)


claim(
    "ch7.rls.proposition4.proof.lower-bound.corrected", **PROP4, equations=("(7.13)",), kind="proof step", form="inequality",
    statement="Corrected: V(k, theta~) >= (1 + lambda_min(P_0^{-1})^2)^{-1} lambda_min(P_0^{-1})^2 ||theta~||^2.",
    corrects="ch7.rls.proposition4.proof.lower-bound", hypotheses=[H_PSD, H_P0], checks=[Fuzzed(R_LOWER_C, CASES)],
    title="Proposition 4's lower bound with lambda_min.",
)


def _dv714(b: Any, inputs: Mapping[str, Any]) -> Measure:
    _, X, Y, th = _state(inputs)
    n = X.nrows()
    th1 = Y.inv() * X * th  # (7.9)
    dv = _V(Y, th1) - _V(X, th)
    printed = (th.transpose() * X * ((eye(n) + Y * Y).inv() - (eye(n) + X * X).inv()) * X * th)[0, 0]
    return Measure(margin=dv - printed, test="==0", quantities={"Delta V": dv, "(7.14)": printed})


R_714 = Relation(
    "7.14",
    "Delta V(k, theta) = V(k+1, P_{k+1} P_k^{-1} theta) - V(k, theta) = theta^T P_k^{-1} [(I + P_{k+1}^{-2})^{-1} - (I + "
    "P_k^{-2})^{-1}] P_k^{-1} theta (7.14)",
    _dv714,
    trust=FUZZ_TRUST,
)


claim(
    "ch7.rls.proposition4.proof.7-14", **PROP4, equations=("(7.14)",), kind="proof step", form="identity",
    statement="Delta V(k, theta~) = V(k+1, P_{k+1} P_k^{-1} theta~) - V(k, theta~) = theta~^T P_k^{-1} [(I + "
    "P_{k+1}^{-2})^{-1} - (I + P_k^{-2})^{-1}] P_k^{-1} theta~ (7.14).",
    hypotheses=[H_PSD, H_P0], checks=[Fuzzed(R_714, CASES)], title="(7.14): the difference of V along (7.9).",
    notes="Decided exactly at fuzzed reachable states (n = 1..3).",
)


def _monotone(b: Any, inputs: Mapping[str, Any]) -> Measure:
    _, X, Y, _ = _state(inputs)
    n = X.nrows()
    D = (eye(n) + X * X).inv() - (eye(n) + Y * Y).inv()
    m = lam_min(D)
    return Measure(margin=m, test=">=0", quantities={"lambda_min((I+P_k^-2)^-1 - (I+P_k+1^-2)^-1)": m})


R_MONO = Relation(
    "P-inverse-order-implies-(I+P^-2)^-1-order",
    "P_{k+1}^{-1} >= P_k^{-1} implies (I + P_{k+1}^{-2})^{-1} <= (I + P_k^{-2})^{-1}",
    _monotone,
    trust=FUZZ_TRUST,
)
_MONO_W = {"P0": [[1, 0], [0, 100]], "S": [[[1, 1], [1, 1]]], "theta": [1, 0], "k0": 0}


claim(
    "ch7.rls.proposition4.proof.monotone", **PROP4, equations=("(7.14)",), kind="proof step", form="inequality",
    statement="P_{k+1}^{-1} >= P_k^{-1} implies that (I + P_{k+1}^{-2})^{-1} <= (I + P_k^{-2})^{-1}.",
    hypotheses=[H_PSD, H_P0],
    checks=[
        Given(R_MONO, _MONO_W, "P_k^{-1} = diag(1, 1/100), S_k = [1 1; 1 1]", instance=False),
        Fuzzed(R_MONO, CASES),
    ],
    title="Proposition 4's proof: the order of P^{-1} carried to (I + P^{-2})^{-1} -- false for n >= 2.",
    notes="""At P_k^{-1} = diag(1, 1/100) (k = 0) and S_k = [1 1; 1 1] (phi_k = (1, 1)): (I + P_k^{-2})^{-1} - (I +
    P_{k+1}^{-2})^{-1} has a negative eigenvalue (P_{k+1}^{-2} - P_k^{-2} is indefinite: squaring is not operator
    monotone); also fuzzed.

    Finding (proof of Proposition 4).  For n = 1 the implication holds (ch7.rls.proposition4.proof.monotone.corrected).""",
)


@st.composite
def _scalar_cases(draw: Any) -> dict[str, Any]:
    return draw(rls_cases(n=(1, 1), length=(1, 8)))


claim(
    "ch7.rls.proposition4.proof.monotone.corrected", **PROP4, equations=("(7.14)",), kind="proof step", form="inequality",
    statement="Corrected: for n = 1 (or, generally, when P_{k+1}^{-1} and P_k^{-1} commute), P_{k+1}^{-1} >= P_k^{-1} "
    "implies (I + P_{k+1}^{-2})^{-1} <= (I + P_k^{-2})^{-1}.",
    corrects="ch7.rls.proposition4.proof.monotone", hypotheses=[H_PSD, H_P0], checks=[Fuzzed(R_MONO, _scalar_cases())],
    title="The order step for scalars.", notes="Fuzzed scalar states (weights from 2^-40 to 2^40).",
)


def _decrease(b: Any, inputs: Mapping[str, Any]) -> Measure:
    _, X, Y, th = _state(inputs)
    th1 = Y.inv() * X * th
    dv = _V(Y, th1) - _V(X, th)
    return Measure(margin=-dv, test=">=0", quantities={"Delta V": dv}, scale=fl(_V(X, th)) or 1.0)


R_DEC = Relation("DeltaV<=0", "Delta V(k, theta) <= 0 along (7.9)-(7.10) (Theorem 8 iii))", _decrease, trust=FUZZ_TRUST)
_f4 = XF.proposition4_lyapunov()
_DEC_W = {"P0": [[1, 0], [0, 100]], "S": [[[1, 1], [1, 1]]], "theta": [Fraction(x) for x in _f4["theta_k"]], "k0": 0}


claim(
    "ch7.rls.proposition4.proof.decrease", **PROP4, equations=("(7.14)",), kind="proof step", form="inequality",
    statement="... and since P_{k+1}^{-1} >= P_k^{-1} implies (I + P_{k+1}^{-2})^{-1} <= (I + P_k^{-2})^{-1}, it follows "
    "that Delta V(k, theta~) <= 0 [Theorem 8 iii)].",
    uses=("ch7.rls.proposition4.proof.monotone", "ch7.rls.proposition4.proof.7-14"), hypotheses=[H_PSD, H_P0],
    checks=[
        Given(R_DEC, _DEC_W, "P_k^{-1} = diag(1, 1/100), S_k = [1 1; 1 1], theta of findings", instance=False),
        Fuzzed(R_DEC, CASES, examples=TRAJ),
    ],
    title="Proposition 4's proof: Delta V <= 0 -- false for n >= 2.",
    notes="""The state of ch7.rls.proposition4.proof.monotone with theta along the eigenvector of the positive eigenvalue
    (oracles.excitation.findings.proposition4_lyapunov): Delta V = 0.0909... > 0, exactly; also fuzzed over
    trajectories (n = 1..3).

    Finding (proof of Proposition 4): V (7.13) is not a Lyapunov function of (7.9)-(7.10).  The corrected decrease is
    that of theta~^T P_k^{-1} theta~ (ch7.rls.proposition4.proof.decrease.corrected).""",
)


def _decrease_c(b: Any, inputs: Mapping[str, Any]) -> Measure:
    _, X, Y, th = _state(inputs)
    th1 = Y.inv() * X * th
    v0 = (th.transpose() * X * th)[0, 0]
    v1 = (th1.transpose() * Y * th1)[0, 0]
    return Measure(margin=v0 - v1, test=">=0", quantities={"U_k": v0, "U_k+1": v1}, scale=fl(v0) or 1.0)


R_DEC_C = Relation(
    "theta^T-P^-1-theta-nonincreasing",
    "U(k, theta~) = theta~^T P_k^{-1} theta~ satisfies U(k+1, P_{k+1} P_k^{-1} theta~) <= U(k, theta~)",
    _decrease_c,
    trust=FUZZ_TRUST,
)


claim(
    "ch7.rls.proposition4.proof.decrease.corrected", **PROP4, equations=("(7.9)", "(7.10)"), kind="proof step", form="inequality",
    statement="Corrected: U(k, theta~) = theta~^T P_k^{-1} theta~ is nonincreasing along (7.9)-(7.10) (U(k+1, "
    "theta~_{k+1}) = theta~_k^T P_k^{-1} P_{k+1} P_k^{-1} theta~_k <= U(k, theta~_k) since P_{k+1} <= P_k); its "
    "bounds lambda_min(P_0^{-1}) |theta|^2 <= U <= lambda_max(P_k^{-1}) |theta|^2 depend on k, which gives Lyapunov "
    "stability, not uniform stability.",
    corrects="ch7.rls.proposition4.proof.decrease", hypotheses=[H_PSD, H_P0], checks=[Fuzzed(R_DEC_C, CASES)],
    title="The quadratic form of P_k^{-1} decreases along the RLS error.",
)


def _conclusion(b: Any, inputs: Mapping[str, Any]) -> Measure:
    S = as_mats(inputs)
    P0inv = mat(inputs["P0"]).inv()
    k0 = int(Fraction(inputs["k0"]))
    th = col(inputs["theta"])
    ths, _ = rls_path(P0inv, S, th, k0)
    n0 = lam_max(P0inv)
    c2 = (1 + n0 * n0) / (n0 * n0)  # h^{-1}(g(eps)) = eps sqrt(c): |theta~_k|^2 <= |theta~_k0|^2 / c
    if len(ths) < 2:
        return Measure(outside="no step after k_0")
    worst = rmin(c2 * sqn(th) - sqn(t) for t in ths[1:])
    growth = max(fl(sqn(t)) / fl(sqn(th)) for t in ths[1:]) ** 0.5
    return Measure(
        margin=worst,
        test=">=0",
        quantities={"max |theta~_k|/|theta~_k0|": growth, "bound (1 + ||P0^-1||^2)^(1/2) / ||P0^-1||": fl(c2) ** 0.5},
        scale=fl(c2 * sqn(th)),
    )


R_CONCL = Relation(
    "proof-delta",
    "Theorem 8 with the proof's g(r) = ||P_0^{-1}||^2/(1 + ||P_0^{-1}||^2) r^2 and h(r) = r^2: delta(eps) = "
    "h^{-1}(g(eps)), i.e. |theta~_k|^2 <= (1 + ||P_0^{-1}||^2)/||P_0^{-1}||^2 |theta~_{k_0}|^2 for k >= k_0",
    _conclusion,
    trust=FUZZ_TRUST,
)


claim(
    "ch7.rls.proposition4.proof.conclusion", **PROP4, equations=("(7.13)", "(7.14)"), kind="proof step",
    form="inequality",
    statement="... it follows that V(k, theta~) satisfies Theorem 5, and thus (7.9)-(7.10) is uniformly Lyapunov "
    "stable.",
    reading="'Theorem 5' read as Theorem 8 (Theorem 5 is chapter 4's rate theorem).  The conclusion Theorem 8 gives "
    "with the proof's g and h: |theta~_k| <= sqrt((1 + ||P_0^{-1}||^2)/||P_0^{-1}||^2) |theta~_{k_0}| for every "
    "k >= k_0.",
    uses=("ch7.rls.proposition4.proof.upper-bound", "ch7.rls.proposition4.proof.lower-bound", "ch7.rls.proposition4.proof.decrease", "ch7.stability.theorem8", "ch7.stability.definition6"),
    hypotheses=[H_PSD, H_P0],
    checks=[Fuzzed(R_CONCL, lambda ctx: rls_cases(n=(1, 3), length=(1, horizon(ctx))), examples=TRAJ, note=REACH)],
    title="Proposition 4's proof: the bound Theorem 8 would give -- exceeded by trajectories for n >= 2.",
    notes="""Theorem 5 is Theorem 8.

    Trajectories of (7.9)-(7.10) from every start k_0 fuzzed over n = 1..3, the search steered toward the largest
    growth |theta~_k| / |theta~_k0| relative to the bound; each case exact (||P_0^{-1}|| an Arb eigenvalue).

    Finding (typo): the proof cites Theorem 5 for Theorem 8.""",
)

"""Chapter 7, section 7.3: Definitions 5-6 (stability of an equilibrium, class K functions) and
Theorem 8 (Lyapunov's theorem for uniform stability).

Definition 5 is applied by the chapter to the error recursion (7.9)-(7.10), a linear time-varying
system whose maps ``f_k`` are fixed by ``P_0`` and ``(S_k)``: its well-formedness is checked there.
Theorem 8 is fuzzed on linear time-varying systems ``x_{k+1} = A_k x_k`` with quadratic Lyapunov
functions ``V(k, x) = x^T Q_k x``, ``a I <= Q_k <= b I`` and ``A_k^T Q_{k+1} A_k <= Q_k`` (so that
``g(r) = a r^2`` and ``h(r) = b r^2``), each hypothesis decided exactly; the conclusion is checked in
the form the proof gives, ``delta(eps) = h^{-1}(g(eps))``, i.e. ``|x_k|^2 <= (b/a) |x_{k_0}|^2`` for
every ``k >= k_0``, with ``hypothesis.target`` steering toward the largest growth.
"""

from __future__ import annotations

from collections.abc import Mapping
from fractions import Fraction
from typing import Any

import flint
import sympy as sp
from hypothesis import strategies as st

from oracles.excitation import linalg as XL
from oracles.numerics.exact import is_psd, parse_exact, to_fmpq, to_fractions
from theorems.engine.claims import Hypothesis, Measure, Relation, claim
from theorems.engine.sources import Fuzzed, Proved, rel
from theorems.engine.symbolic import Statement
from theorems.thesis.ch7._excitation import (
    FUZZ_TRUST,
    H_P0,
    H_PSD,
    as_mats,
    col,
    mat,
    rls_cases,
    rls_path,
    sqn,
)

SEC = {"chapter": 7, "section": "7.3"}


# ---- Definition 5 ---------------------------------------------------------------------------------------
def _def5(b: Any, inputs: Mapping[str, Any]) -> Measure:
    """(7.9)-(7.10) as a system (7.4)-(7.5): f_k maps R^n to R^n and fixes 0, from every start k_0."""
    S = as_mats(inputs)
    P0inv = mat(inputs["P0"]).inv()
    n = P0inv.nrows()
    k0 = int(Fraction(inputs["k0"]))
    zero = flint.fmpq_mat(n, 1)
    ths, _ = rls_path(P0inv, S, zero, k0)
    img, _ = rls_path(P0inv, S, col(inputs["theta"]), k0)
    shapes_ok = all(t.nrows() == n and t.ncols() == 1 for t in img)
    moved = sum((sqn(t) for t in ths), flint.fmpq(0))
    return Measure(
        margin=moved + (0 if shapes_ok else 1),
        test="==0",
        quantities={"sum_k |f_k(0)|^2": moved, "steps": len(S) - k0},
    )


R_DEF5 = Relation(
    "def5-equilibrium",
    "Definition 5 applied to (7.9)-(7.10): every f_k(theta~) = P_{k+1} P_k^{-1} theta~ maps R^n into R^n and "
    "f_k(0) = 0 for every k >= k_0 (0 is an equilibrium), whatever k_0",
    _def5,
    trust=FUZZ_TRUST,
)


claim(
    "ch7.stability.definition5", **SEC, label="Definition 5", equations=("(7.4)", "(7.5)"), kind="definition",
    form="well-formed",
    statement="Let D subset R^n, f_k: D -> D, x_e an equilibrium of (f_k), x_{k+1} = f_k(x_k) (7.4), x_{k0} in D "
    "(7.5). Then x_e is i) Lyapunov stable if for all k_0 and eps > 0 there exists delta(k_0, eps) > 0 such that "
    "||x_{k0} - x_e|| < delta implies ||x_k - x_e|| < eps for all k >= k_0; ii) uniformly Lyapunov stable if "
    "delta(eps) does not depend on k_0; iii) globally attractive if, for all k in N_0 and x_{k0} in D, "
    "lim_{k -> inf} x_k = x_e; iv) globally asymptotically stable if it is Lyapunov stable and globally attractive.",
    reading="iii) 'for all k in N_0' read 'for all k_0 in N_0' (k is the variable of the limit; k_0 is otherwise "
    "free): a typo that leaves the definition meaningful.  Applied to (7.9)-(7.10) with D = R^n and the maps f_k "
    "fixed by P_0 and (S_k) through (7.12), whatever the start k_0.",
    hypotheses=[H_PSD, H_P0], checks=[Fuzzed(R_DEF5, rls_cases(n=(1, 3), length=(1, 8)))],
    title="Definition 5: the stability notions, applied to the RLS error (7.9)-(7.10).",
    notes="""Definition 5 i)-iv) as printed, for the initial value problem (7.4)-(7.5).

    In iii) "for all k in N_0" is read "for all k_0 in N_0" (the typo of section 7.3).

    The chapter applies the definition to (7.9)-(7.10): on fuzzed prefixes (n = 1..3, rank-deficient, tiny and huge
    terms, ill-conditioned P_0) and every start k_0, each f_k maps R^n into R^n and f_k(0) = 0 (exact rationals),
    so the definition's objects exist for the chapter's system.

    Finding (typo, section 7.3): Definition 5 iii) writes k for k_0.""",
)


# ---- Definition 6 ---------------------------------------------------------------------------------------
r1, r2, c, a = sp.symbols("r1 r2 c a", real=True)
DEF6 = Statement(
    "def6-quadratic-class-K",
    "g(r) = c r^2 (c > 0) is increasing on [0, a) and g(0) = 0",
    (r1, r2, c, a),
    (
        ("c > 0", rel(c, ">", 0)),
        ("0 <= r1", rel(r1, ">=", 0)),
        ("r1 < r2", rel(r1, "<", r2)),
        ("r2 < a", rel(r2, "<", a)),
    ),
    rel(c * r1**2, "<", c * r2**2),
)


def _def6_inputs() -> Any:
    pos = st.fractions(min_value=Fraction(1, 2**20), max_value=Fraction(2**20), max_denominator=2**20)
    return st.builds(
        lambda x, d, e, cc: {"r1": x, "r2": x + d, "a": x + d + e, "c": cc},
        st.fractions(min_value=0, max_value=100, max_denominator=2**20),
        pos,
        pos,
        pos,
    )


claim(
    "ch7.stability.definition6", **SEC, label="Definition 6", kind="definition", form="well-formed",
    statement="Let a > 0. A function f: [0, a) -> [0, inf) is class K if it is increasing and f(0) = 0.",
    reading="'increasing' read as strictly increasing (the standard class K).  The functions the chapter uses with "
    "Theorem 8 (the proof of Proposition 4: g(r) = c r^2 with c = ||P_0^{-1}||^2 / (1 + ||P_0^{-1}||^2) > 0, and "
    "h(r) = r^2) are of this class.",
    checks=[Proved(DEF6, _def6_inputs())],
    title="Definition 6: class K functions, and the quadratic ones Proposition 4 uses.",
    notes="""Increasing = strictly increasing.

    z3 proves that r -> c r^2 with c > 0 is strictly increasing on [0, a) (and vanishes at 0), the form of the class
    K functions g, h of Proposition 4's proof; the same statement is fuzzed first.""",
)


# ---- Theorem 8 ------------------------------------------------------------------------------------------
def _lyap_data(inputs: Mapping[str, Any]) -> tuple[list[flint.fmpq_mat], list[flint.fmpq_mat], Any, Any]:
    Qs = [mat(M) for M in inputs["Q"]]
    As = [mat(M) for M in inputs["A"]]
    return Qs, As, flint.fmpq(*_qq(inputs["a"])), flint.fmpq(*_qq(inputs["b"]))


def _qq(x: Any) -> tuple[int, int]:
    f = Fraction(x)
    return f.numerator, f.denominator


def _h_t8(b: Any, inputs: Mapping[str, Any]) -> bool:
    Qs, As, lo, hi = _lyap_data(inputs)
    n = Qs[0].nrows()
    Id = flint.fmpq_mat([[int(i == j) for j in range(n)] for i in range(n)])
    if len(Qs) != len(As) + 1 or lo <= 0:
        return False
    for Q in Qs:  # ii): g(|x|) = a |x|^2 <= x^T Q_k x <= b |x|^2 = h(|x|)
        if Q != Q.transpose() or not is_psd(Q - lo * Id) or not is_psd(hi * Id - Q):
            return False
    for k, A in enumerate(As):  # iii): Delta V = x^T (A_k^T Q_{k+1} A_k - Q_k) x <= 0
        if not is_psd(Qs[k] - A.transpose() * Qs[k + 1] * A):
            return False
    return True


H_T8 = Hypothesis(
    "Theorem 8 i)-iii)",
    "V(k, x) = x^T Q_k x with a I <= Q_k <= b I (g(r) = a r^2, h(r) = b r^2 class K, a > 0) and Delta V(k, x) = "
    "x^T (A_k^T Q_{k+1} A_k - Q_k) x <= 0 for the system x_{k+1} = A_k x_k",
    _h_t8,
)


def _thm8(b: Any, inputs: Mapping[str, Any]) -> Measure:
    Qs, As, lo, hi = _lyap_data(inputs)
    k0 = int(Fraction(inputs["k0"]))
    if not (0 <= k0 <= len(As)):
        return Measure(outside="k_0 in 0..K")
    x = col(inputs["x"])
    x0 = sqn(x)
    worst, where = None, k0
    for k in range(k0, len(As)):
        x = As[k] * x
        m = hi * x0 - lo * sqn(x)  # |x_k|^2 <= (b/a) |x_k0|^2, scaled by a
        if worst is None or m < worst:
            worst, where = m, k + 1
    if worst is None:
        return Measure(outside="no step after k_0")
    return Measure(
        margin=worst,
        test=">=0",
        quantities={"k": where, "a |x_k|^2": hi * x0 - worst, "b |x_k0|^2": hi * x0},
        scale=float(hi * x0) or 1.0,
    )


R_T8 = Relation(
    "thm8-delta",
    "Theorem 8: under i)-iii), delta(eps) = h^{-1}(g(eps)) works for every k_0: |x_k|^2 <= (b/a) |x_k0|^2 for all "
    "k >= k_0 (g(r) = a r^2, h(r) = b r^2)",
    _thm8,
    trust=FUZZ_TRUST,
)


@st.composite
def lyapunov_systems(draw: Any, steps: int = 6) -> dict[str, Any]:
    """``x_{k+1} = A_k x_k`` with ``A_k = rho_k M_{k+1}^{-1} R_k M_k`` (``R_k`` rational orthogonal, ``rho_k in
    (0, 1]``, often exactly 1: the boundary of iii)) and ``Q_k = M_k^T M_k``; ``a``, ``b`` exact bounds."""
    n = draw(st.integers(1, 3))
    K = draw(st.integers(1, steps))
    Ms = []
    for _ in range(K + 1):  # lower triangular with a nonzero diagonal: invertible
        M = [[Fraction(draw(st.integers(-3, 3))) if j < i else Fraction(0) for j in range(n)] for i in range(n)]
        for i in range(n):
            M[i][i] = Fraction(2) ** draw(st.integers(-6, 6)) * draw(st.sampled_from([1, -1])) * 4
        Ms.append(M)
    Mq = [mat(M) for M in Ms]
    Qs = [M.transpose() * M for M in Mq]
    As = []
    for k in range(K):
        skew = [draw(st.sampled_from([0, 1, 2, -1, Fraction(1, 3)])) for _ in range(n * (n - 1) // 2)]
        R = mat([list(r) for r in XL.cayley(skew, n)]) if n > 1 else mat([[draw(st.sampled_from([1, -1]))]])
        rho = draw(st.sampled_from([Fraction(1), Fraction(1), Fraction(99, 100), Fraction(1, 2)]))
        rq = to_fmpq(rho)
        As.append(rq * Mq[k + 1].inv() * R * Mq[k])
    # exact bounds: a <= lambda_min(Q_k) via det / tr^(n-1), b >= lambda_max(Q_k) via the trace
    los, his = [], []
    for Q in Qs:
        tr = sum((Q[i, i] for i in range(n)), flint.fmpq(0))
        his.append(tr)
        los.append(Q[0, 0] if n == 1 else Q.det() / tr ** (n - 1))
    lo, hi = min(los), max(his)
    x = [Fraction(draw(st.integers(-3, 3))) for _ in range(n)]
    if not any(x):
        x[0] = Fraction(1)

    return {
        "Q": [to_fractions(Q) for Q in Qs],
        "A": [to_fractions(A) for A in As],
        "a": parse_exact(lo),
        "b": parse_exact(hi),
        "x": x,
        "k0": draw(st.integers(0, K - 1)),
    }


claim(
    "ch7.stability.theorem8", **SEC, label="Theorem 8", kind="theorem", form="statement",
    statement="Assume (7.4)-(7.5) has an equilibrium x_e and let N be a neighborhood of x_e. If there exist a "
    "continuous V: N_0 x N -> [0, inf) and class K functions g, h such that, for all k and x in N, i) V_k(x_e) = 0, "
    "ii) g(||x||) <= V(k, x) <= h(||x||), iii) Delta V(k, x) = V(k+1, f_k(x)) - V(k, x) <= 0, then x_e is "
    "uniformly Lyapunov stable.",
    reading="Checked on linear time-varying systems with quadratic V (g(r) = a r^2, h(r) = b r^2), where the "
    "conclusion takes the form the proof gives: delta(eps) = h^{-1}(g(eps)) for every k_0.",
    hypotheses=[H_T8],
    checks=[
        Fuzzed(
            R_T8,
            lambda ctx: lyapunov_systems(ctx.budget.scaled(6, 50, 100)),
            examples=lambda ctx: ctx.budget.scaled(60, 400, 4000),
            note="n = 1..3, rho_k = 1 (Delta V = 0), 99/100, 1/2; condition of Q_k up to 2^24; horizons of 6 (quick), 50 "
            "(standard), 100 (deep) steps",
        )
    ],
    title="Theorem 8: a Lyapunov function with class K bounds gives uniform Lyapunov stability.",
    notes="""Quadratic Lyapunov functions on linear time-varying systems.

    Fuzzed systems x_{k+1} = A_k x_k, n = 1..3, with V(k, x) = x^T Q_k x: Q_k = M_k^T M_k for rational M_k (condition
    numbers up to about 2^24), A_k = rho_k M_{k+1}^{-1} R_k M_k with R_k rational orthogonal and rho_k = 1 (Delta V
    = 0 on every x: the boundary of iii)), 99/100 or 1/2; a, b exact bounds of the spectra.  Hypotheses i)-iii)
    decided exactly; the conclusion |x_k|^2 <= (b/a) |x_k0|^2 for every k >= k_0 and every start k_0 decided exactly,
    the search steered toward the largest growth |x_k| / |x_k0| relative to sqrt(b/a).""",
)

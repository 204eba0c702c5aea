"""Theorem 3.1 (RLS), section 3.3: RLS with forgetting (3.3)-(3.4) is the minimiser (3.2) of (3.1)."""

from __future__ import annotations

from fractions import Fraction
from typing import Any

from hypothesis import strategies as st

from oracles import exact_strategies as S
from oracles.numerics.exact import lam_min
from theorems.engine.claims import Hypothesis, Measure, Relation, claim
from theorems.engine.fuzz import check_given, fuzz
from theorems.engine.sources import Computed
from theorems.thesis.ch3._bounded import declared, lam, mat, pd_hypothesis

REF = {"chapter": 3, "section": "3.3", "label": "Theorem 3.1 (RLS)"}


def _minimiser_rel(b: Any, inp: Any) -> Measure:
    la = b.num(inp["lam"])
    P = mat(b, inp["P0"])
    th = b.column([b.num(v) for v in inp["theta0"]])
    n = b.shape(P)[0]
    P0inv = b.inv(P)
    worst = b.num(0)
    # the normal equations of (3.1), built recursively: A_k = lam A_{k-1} + phi(k)^T phi(k) from A_0 = P_0^{-1},
    # r_k = lam r_{k-1} + phi(k)^T y(k) from r_0 = P_0^{-1} theta_0 -- the weighted sums of (3.1) exactly
    A = P0inv
    rhs = b.mul(P0inv, b.column([b.num(v) for v in inp["theta0"]]))
    for k in range(1, len(inp["phis"]) + 1):
        ph = mat(b, inp["phis"][k - 1])
        yk = b.column([b.num(v) for v in inp["ys"][k - 1]])
        p = b.shape(ph)[0]
        S_ = b.add(b.scale(la, b.eye(p)), b.mul(b.mul(ph, P), b.T(ph)))
        Si = b.inv(S_)
        e = b.sub(yk, b.mul(ph, th))
        th = b.add(th, b.mul(b.mul(b.mul(P, b.T(ph)), Si), e))  # (3.3)
        P = b.scale(1 / la, b.sub(P, b.mul(b.mul(b.mul(P, b.T(ph)), Si), b.mul(ph, P))))  # (3.4)
        # (3.1): J_k = sum_{i=1}^k lam^{k-i} |y(i) - phi(i) theta|^2 + lam^k (theta - theta_0)^T P_0^{-1} (theta - theta_0)
        A = b.add(b.scale(la, A), b.mul(b.T(ph), ph))
        rhs = b.add(b.scale(la, rhs), b.mul(b.T(ph), yk))
        arg = b.solve(A, rhs)  # (3.2), the unique minimiser
        d = b.sub(th, arg)
        for j in range(n):
            worst = worst + abs(b.entry(d, j, 0))
    return Measure(margin=worst, test="==0", quantities={"sum |theta_k(3.3) - argmin J_k|": worst})


R_MIN = Relation(
    "minimiser", "theta_k of (3.3)-(3.4) = argmin (3.1) for k = 1..K", _minimiser_rel, trust="exact rational arithmetic"
)


@st.composite
def rls_case(draw: Any, max_K: int = 4) -> dict[str, Any]:
    """n <= 3, p <= 2, 1..max_K steps, lambda from 1/100 to 1, P_0 with spectrum in [1/100, 100], entries on a grid of
    1/8 (repeated and zero regressors: rank-deficient and barely persistent data)."""
    n = draw(st.integers(1, 3))
    p = draw(st.integers(1, 2))
    K = draw(st.integers(1, max_K))
    small = S.interval(-4, 4).map(lambda v: Fraction(round(v * 8), 8))
    return {
        "lam": draw(
            st.sampled_from([Fraction(1), Fraction(1, 2), Fraction(9, 10), Fraction(99, 100), Fraction(1, 100)])
        ),
        "P0": draw(S.spread_spd(n, Fraction(1, 100), Fraction(100))),
        "theta0": [draw(small) for _ in range(n)],
        "phis": [[[draw(small) for _ in range(n)] for _ in range(p)] for _ in range(K)],
        "ys": [[draw(small) for _ in range(p)] for _ in range(K)],
    }


def check_minimiser(ctx: Any):
    """Fuzz with every case decided in exact rationals: (3.3)-(3.4) from theta_0, P_0 against the normal equations of
    (3.1) at each k up to 6 (quick), 50 (standard), 100 (deep) steps, n <= 3, p <= 2, lambda from 1/100 to 1
    (rank-deficient, repeated and zero regressors).
    """
    yield fuzz(
        ctx,
        R_MIN,
        rls_case(max_K=ctx.budget.scaled(6, 50, 100)),
        statement="minimiser",
        try_exact=True,
        examples=ctx.budget.scaled(25, 200, 2000),
        note="reach: horizons up to 6 / 50 / 100 steps, n <= 3, p <= 2, lambda 1/100..1, rank-deficient and zero regressors",
    )


claim(
    "ch3.rls.minimiser", **REF, equations=("(3.1)", "(3.2)", "(3.3)", "(3.4)"), kind="theorem", form="identity",
    statement="For all k >= 1 let phi(k) in R^{p x n}, y(k) in R^p, theta_0 in R^n, P_0 positive definite, lambda in (0, 1], and "
    "theta_k = argmin J_k (3.1)-(3.2). Then, for all k >= 1, theta_k is given by (3.3), (3.4).",
    hypotheses=[
        *declared((("lambda > 0", lam > 0), ("lambda <= 1", lam <= 1))),
        pd_hypothesis("P_0 positive definite", "P0"),
    ],
    relations=(R_MIN,),
    checks=[Computed(check_minimiser, trust="Exact rational arithmetic (flint fmpq); N cases: supported, not proved.")],
    title="Theorem 3.1 (RLS): the recursion equals the minimiser of (3.1).",
)


def _monotone(b: Any, inp: Any) -> Measure:
    la = b.num(inp["lam"])
    P = mat(b, inp["P0"])
    ph = mat(b, inp["phi"])
    p = b.shape(ph)[0]
    S_ = b.add(b.scale(la, b.eye(p)), b.mul(b.mul(ph, P), b.T(ph)))
    Pn = b.scale(1 / la, b.sub(P, b.mul(b.mul(b.mul(P, b.T(ph)), b.inv(S_)), b.mul(ph, P))))
    D = b.sub(P, Pn)
    if b.name == "exact":  # rank-deficient regressors give exact zero eigenvalues: decide by principal minors
        from itertools import combinations

        import flint

        n = b.shape(D)[0]
        m = min(
            flint.fmpq_mat([[D[i, j] for j in idx] for i in idx]).det()
            for r in range(1, n + 1)
            for idx in combinations(range(n), r)
        )
        return Measure(margin=m, test=">=0", quantities={"smallest principal minor of P_{k-1} - P_k": m})
    m = lam_min(D, exact=False)
    return Measure(margin=m, test=">=0", quantities={"lambda_min(P_{k-1} - P_k)": m})


R_MONO = Relation("nonincreasing", "P_k <= P_{k-1} (3.4)", _monotone, trust="Arb balls, eigenvalue enclosures")


def check_monotone(ctx: Any):
    """lambda = 1: fuzz of P_{k-1} - P_k >= 0, decided in exact rationals (principal minors: rank-deficient regressors
    give exact zero eigenvalues that a ball cannot decide), n <= 3, p <= 2.  lambda < 1: the instance phi = 0, lambda = 1/2, where P_1 = 2 P_0 (exact)
    is decided as a failure of monotonicity, which is what "not necessarily nonincreasing" asserts (negated relation).
    """
    strat = st.tuples(st.integers(1, 3), st.integers(1, 2)).flatmap(
        lambda t: st.fixed_dictionaries(
            {
                "lam": st.just(Fraction(1)),
                "P0": S.spread_spd(t[0], Fraction(1, 1000), Fraction(1000)),
                "phi": S.rows(t[1], t[0]),
            }
        )
    )
    yield fuzz(ctx, R_MONO, strat, statement="nonincreasing", max_prec=2048, try_exact=True)
    neg = Relation(
        "increase-possible",
        "P_1 <= P_0 fails for some lambda < 1",
        lambda b, i: Measure(margin=-_monotone(b, i).margin, test=">0", quantities={}),
    )
    yield check_given(
        ctx,
        neg,
        {
            "lam": Fraction(1, 2),
            "P0": [[Fraction(1), Fraction(0)], [Fraction(0), Fraction(1)]],
            "phi": [[Fraction(0), Fraction(0)]],
        },
        what="lambda = 1/2, phi = 0",
        statement="increase-possible",
    )


claim(
    "ch3.rls.covariance-monotone", **REF, equations=("(3.4)",), kind="remark", form="inequality",
    statement="In the case where lambda = 1, the sequence of covariance matrices is nonincreasing; in the case where lambda < 1, "
    "it is not necessarily nonincreasing.",
    hypotheses=[
        Hypothesis(
            "lambda = 1 (the nonincreasing case)",
            "lambda = 1",
            lambda b, inp: Fraction(inp["lam"]) == 1,
            ("nonincreasing",),
        ),
        pd_hypothesis("P_{k-1} positive definite", "P0", relations=("nonincreasing",)),
    ],
    relations=(R_MONO,),
    checks=[Computed(check_monotone, trust="Exact rational arithmetic (flint fmpq): N fuzzed cases and one exact instance; supported, not proved.")],
    title="The remark after Theorem 3.1 (RLS) on the monotonicity of P_k.",
)

"""Gaussian estimators (Lemma 4 (4.21)) and positive semidefinite test matrices: shared by the
claims of Lemmas 3-4 (chapter 4) and the chapter-2 remark that rests on Lemma 4."""

from __future__ import annotations

from collections.abc import Mapping
from fractions import Fraction
from typing import Any

import flint
import numpy as np
import sympy as sp
from hypothesis import strategies as st

from oracles import exact_strategies as S
from oracles.numerics.exact import qmat, to_float
from theorems.engine.claims import Measure, Relation
from theorems.engine.fuzz import fuzz
from theorems.engine.sources import reduction
from theorems.engine.stochastic import wilson
from theorems.maths import sequences as SQ
from theorems.maths.limits import limit_relation, prove_limit
from theorems.thesis.common.problems import guarded

__all__ = ["fl_matrix", "psd_matrices", "MC_CONF", "R_L4S", "R_L4M", "R_L4L", "ERF_EXPR", "lemma4_evidence"]

MC_CONF = 0.999  # family-wise confidence of the sampled lemmas (a refutation needs strong evidence)


def fl_matrix(A: Any) -> np.ndarray:
    if isinstance(A, list | tuple) and A and not isinstance(A[0], list | tuple):
        return np.array([float(Fraction(v)) for v in A])
    M = qmat(A)
    return np.array([[to_float(M[i, j]) for j in range(M.ncols())] for i in range(M.nrows())])


@st.composite
def psd_matrices(draw: Any, n: int, *, decades: int = 3) -> list[list[Fraction]]:
    """Exact positive *semi*definite n x n matrices: positive definite with spread spectrum, or a
    sum of 0..n rational outer products (rank-deficient, the zero matrix included)."""
    if draw(st.booleans()):
        return draw(SQ.spd_matrices(n, decades=decades))
    r = draw(st.integers(0, n))
    vs = [draw(SQ.vectors(n, scale_exp=2)) for _ in range(r)]
    return [[sum((v[i] * v[j] for v in vs), Fraction(0)) for j in range(n)] for i in range(n)]


# ---- Lemma 4 -------------------------------------------------------------------------------------------------------
@guarded
def _lemma4_scalar(b: Any, inputs: Mapping[str, Any]) -> Measure:
    s2 = flint.arb(qmat([[inputs["s2"]]])[0, 0])
    eps = flint.arb(qmat([[inputs["eps"]]])[0, 0])
    tail = (eps / (2 * s2).sqrt()).erfc()  # P(|X - theta| >= eps), X ~ N(theta, s2)
    cheb = s2 / (eps * eps)
    return Measure(margin=cheb - tail, test=">=0", quantities={"tail": tail, "s2/eps^2": cheb})


R_L4S = Relation(
    "lemma4-chebyshev-scalar",
    "n = 1: P(|X - theta| >= eps) = erfc(eps / sqrt(2 s2)) <= s2 / eps^2 (so s2 -> 0 gives consistency), and "
    "P(|X - theta| < eps) = erf(eps / sqrt(2 s2)) < 1 for s2 > 0",
    _lemma4_scalar,
    trust="Arb balls (erf, erfc) from exact inputs",
)


def _lemma4_mc(b: Any, inputs: Mapping[str, Any]) -> Measure:
    Sig = fl_matrix(inputs["Sigma"])
    eps = float(Fraction(inputs["eps"]))
    n = Sig.shape[0]
    B = int(Fraction(inputs["samples"]))
    rng = np.random.default_rng(int(Fraction(inputs["seed"])))
    w, U = np.linalg.eigh(0.5 * (Sig + Sig.T))
    X = (rng.standard_normal((B, n)) * np.sqrt(np.clip(w, 0, None))) @ U.T
    inside = int(np.sum(np.linalg.norm(X, axis=1) < eps))
    iv = wilson(inside, B, MC_CONF)
    import math

    lower = 1 - float(np.trace(Sig)) / eps**2
    lmax = float(max(w.max(), 0.0))
    upper = math.erf(eps / math.sqrt(2 * lmax)) if lmax > 0 else 1.0
    return Measure(
        margin=min(iv.hi - lower, upper - iv.lo),
        test=">=0",
        quantities={
            "P_inside": iv.estimate,
            "wilson_lo": iv.lo,
            "wilson_hi": iv.hi,
            "1-tr/eps^2": lower,
            "erf_bound": upper,
        },
    )


R_L4M = Relation(
    "lemma4-bounds-sampled",
    "X ~ N(theta, Sigma): 1 - tr(Sigma)/eps^2 <= P(||X - theta|| < eps) <= erf(eps / sqrt(2 lambda_max(Sigma))) "
    "(sampled, Wilson interval at 99.9%)",
    _lemma4_mc,
    trust="float64 Monte Carlo (numpy, seeded), Wilson interval",
    numeric="float",
)


e_, s_ = sp.symbols("eps s", positive=True)


ERF_EXPR = sp.erf(e_ / sp.sqrt(2 * s_))


R_L4L = limit_relation(
    "lemma4-erf-limit",
    "lim_{s -> 0+} erf(eps / sqrt(2 s)) = 1",
    lambda q: (ERF_EXPR.subs(e_, q["eps"]), s_, sp.Integer(1)),
    point=0,
)


def _l4_inputs(samples: int) -> Any:
    @st.composite
    def build(draw: Any) -> dict[str, Any]:
        n = draw(st.integers(2, 4))
        Sig = draw(psd_matrices(n, decades=2))
        import math

        tr = float(sum(Sig[i][i] for i in range(n)))
        f = draw(st.sampled_from([0.5, 1.0, 2.0, 4.0]))
        eps = Fraction(math.sqrt(max(tr, 1e-12)) * f)
        return {"Sigma": Sig, "eps": eps, "seed": draw(st.integers(0, 2**31 - 1)), "samples": samples}

    return build()


def lemma4_evidence(ctx: Any) -> Any:
    """The checks of Lemma 4 (also the evidence of the chapter-2 remark that rests on it)."""
    yield fuzz(
        ctx,
        R_L4S,
        st.fixed_dictionaries({"s2": S.positive(-8, 8), "eps": S.positive(-4, 4)}),
        statement=R_L4S.name,
    )
    B = ctx.budget.scaled(4000, 20000, 100000)
    yield fuzz(ctx, R_L4M, _l4_inputs(B), statement=R_L4M.name, examples=ctx.budget.scaled(8, 40, 200))
    yield fuzz(ctx, R_L4L, st.fixed_dictionaries({"eps": S.positive(-3, 3)}), statement=R_L4L.name, examples=6)
    yield reduction(
        prove_limit(R_L4L.name, R_L4L.text, ERF_EXPR, s_, sp.Integer(1), point=0, assumptions="eps > 0"),
        "the (=>) direction's bound",
    )

"""Chapter 8, section 8.2.5: the regret (8.7) of online convex optimisation.

(8.7) needs the minimum of ``sum_{k=0}^T J_k`` to exist; under A4 it does, because the sum of the
quadratics is again a quadratic whose linear term lies in the range of its Hessian (``sum b_k in
sum R(A_k) = R(sum A_k)`` for positive semidefinite ``A_k``).  Decided exactly.
"""

from __future__ import annotations

from collections.abc import Mapping
from fractions import Fraction
from typing import Any

import flint
from hypothesis import strategies as st

from oracles import exact_strategies as S
from oracles.numerics.exact import is_psd, qmat, qvec, to_fractions
from theorems.engine.claims import Measure, Relation, claim, hypothesis
from theorems.engine.sources import Fuzzed
from theorems.thesis.ch8 import _sgd as G
from theorems.thesis.ch8 import _sgd_strategies as GS
from theorems.thesis.common.problems import guarded


@st.composite
def _costs(draw: Any) -> dict[str, Any]:
    n = draw(st.integers(1, 3))
    K = draw(st.integers(1, 4))
    As, bs = [], []
    for _ in range(K):
        A = draw(GS.psd_block(n, 2, draw(st.booleans())))[0]
        if all(x == 0 for r in A for x in r):
            A = GS.rank_one([Fraction(1)] * n)
        z = qvec(draw(S.row(n, scale_exp=2)))  # b_k = -A_k z_k in R(A_k), a different minimiser per cost
        As.append(A)
        bs.append([-r[0] for r in to_fractions(qmat(A) * z)])
    return {"As": As, "bs": bs}


@hypothesis("A4: A_k in N^n \\ {0}, b_k in R(A_k)", "exact: PSD, nonzero, rank([A_k b_k]) = rank(A_k)")
def H_A4B(b: Any, inputs: Mapping[str, Any]) -> bool:
    for A, bb in zip(inputs["As"], inputs["bs"]):
        Am, bv = qmat(A), qvec(bb)
        if Am != Am.transpose() or not is_psd(Am) or Am.rank() == 0 or G.solution_set(Am, bv)[0] is None:
            return False
    return len(inputs["As"]) == len(inputs["bs"]) > 0


@guarded
def _well_defined(b: Any, inputs: Mapping[str, Any]) -> Measure:
    As = [qmat(A) for A in inputs["As"]]
    bs = [qvec(v) for v in inputs["bs"]]
    A = As[0]
    bb = bs[0]
    for Ak, bk in zip(As[1:], bs[1:]):
        A, bb = A + Ak, bb + bk
    x, N = G.solution_set(A, -bb)  # a stationary point of the convex sum: its minimiser
    ok = x is not None
    return Measure(
        margin=flint.fmpq(1 if ok else -1),
        test=">0",
        quantities={"sum b_k in R(sum A_k)": ok, "dimension of the minimiser set": len(N)},
    )


R_WD = Relation(
    "8.7-minimum-exists",
    "min over x of sum_{k=0}^T J_k(x) in (8.7) is attained: sum_k b_k lies in R(sum_k A_k)",
    _well_defined,
    trust="exact rational arithmetic (row reduction)",
)


claim(
    "ch8.regret.well-defined", chapter=8, section="8.2.5", label="(8.7)", equations=("(8.7)",), kind="definition",
    form="well-formed",
    statement="The regret of an OCO algorithm is defined by R_T = sum_{k=0}^T J_k(x_k) - min_{x in R^n} sum_{k=0}^T "
    "J_k(x) (8.7), where x_k is the estimated minimum of J_k at step k.",
    reading="Under A1-A4 (the standing assumptions of the section): the minimum in (8.7) exists.",
    hypotheses=[H_A4B], checks=[Fuzzed(R_WD, _costs())], title="(8.7) is well defined for quadratic costs.",
    notes="""As stated.

    Fuzzed sums of 1-4 quadratics (n <= 3, rank-deficient A_k, each with its own minimiser): the sum's stationarity equation is solvable (exact row reduction), so the minimum is attained.""",
)

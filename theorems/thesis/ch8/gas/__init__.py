"""``ch8.gas``, sections 8.4-8.5, global asymptotic stability (Theorem 13 in :mod:`.theorem13`, Theorem 14
in :mod:`.theorem14`): Definition 14 (ultimately positive, weakly ultimately positive), Definition 15 (8.13)
and the shapes of Theorem 14's weights.

Definition 15 introduces the weights ``W_{k,i}`` for ``1 <= i <= l_k`` while (8.13) sums from
``i = 0``: ``W_{k,0}`` is used and never introduced.  Theorem 14 asks ``W_{k,i} in P^n`` and
``W_{k,i} >= xi I_n`` of weights that (8.13) multiplies by ``phi_{k-i} in R^{p x n}`` on both sides,
i.e. ``p x p`` matrices.  Both are ill-formed as printed; the corrected forms take ``W_{k,i} in P^p``
for ``0 <= i <= l_k`` (as :class:`estimators.SGD` and its reference do).
"""

from __future__ import annotations

from collections.abc import Mapping
from fractions import Fraction
from typing import Any

import flint
from hypothesis import strategies as st

from oracles import exact_strategies as S
from oracles.numerics import definitions as D
from oracles.numerics.exact import is_psd, qmat, to_fractions
from theorems.engine.claims import Measure, Relation, claim, hypothesis
from theorems.engine.sources import Fuzzed
from theorems.thesis.ch8 import _sgd as G
from theorems.thesis.ch8 import _sgd_strategies as GS
from theorems.thesis.common.problems import guarded

SEC14 = {"chapter": 8, "section": "8.4", "label": "Definition 14"}
SEC15 = {"chapter": 8, "section": "8.5", "label": "Definition 15"}


# ---- Definition 14 -------------------------------------------------------------------------------------------------
@st.composite
def _psd_seq(draw: Any) -> dict[str, Any]:
    n, L = draw(st.integers(1, 3)), draw(st.integers(1, 3))
    Ss = []
    for _ in range(draw(st.integers(1, 2))):
        Ss += draw(GS.psd_block(n, L, draw(st.booleans())))
    return {"Ss": Ss, "L": L}


@hypothesis("(S_k) in N^n", "every S_k symmetric positive semidefinite (exact)")
def H_PSD(b: Any, inputs: Mapping[str, Any]) -> bool:
    return all(qmat(Sm) == qmat(Sm).transpose() and is_psd(qmat(Sm)) for Sm in inputs["Ss"])


@guarded
def _def14(b: Any, inputs: Mapping[str, Any]) -> Measure:
    Ss = [qmat(Sm) for Sm in inputs["Ss"]]
    L = int(Fraction(inputs["L"]))
    bad = 0
    for U in G.blocks(len(Ss), L):
        Sm = Ss[U[0]]
        for j in U[1:]:
            Sm = Sm + Ss[j]
        bad += 0 if is_psd(Sm) else 1  # the block sums are again in N^n: 'ultimately positive' applies to them
    return Measure(margin=flint.fmpq(bad), test="==0", quantities={"block sums outside N^n": bad})


R_D14 = Relation(
    "definition14-block-sums",
    "for (S_k) in N^n and a uniformly bounded interval partition (U_k), (sum_{j in U_k} S_j) is in N^n, where "
    "'ultimately positive' is defined",
    _def14,
    trust="exact rational arithmetic",
)


claim(
    "ch8.gas.definition14", **SEC14, kind="definition", form="well-formed",
    statement="Let (S_k) in N^n. Then (S_k) is ultimately positive if liminf lambda_min(S_k) > 0 and weakly ultimately "
    "positive if there exists a uniformly bounded interval partition (U_k) of N_0 such that (sum_{j in U_k} S_j) is "
    "ultimately positive. The sequence (phi_k) in R^{n x m} is ultimately positive, or weakly ultimately positive if "
    "(phi_k^T phi_k) is ultimately positive, or weakly ultimately positive, respectively.",
    reading="For (phi_k) in R^{n x m}, phi_k^T phi_k is in N^m: the definition applies with m for n (Theorem 14 uses "
    "(phi_k) in R^{p x n}, whose phi_k^T phi_k is in N^n).  A scalar sequence (mu_k) in [0, oo) is a sequence in N^1.",
    hypotheses=[H_PSD], checks=[Fuzzed(R_D14, _psd_seq())],
    title="Definition 14 is well formed: block sums of PSD matrices are PSD.",
    notes="""As stated.

    Fuzzed PSD sequences (n <= 3, rank deficient, blocks of 1-3): every block sum is in N^n, exactly.""",
)


# ---- Definition 15: W_{k,0} ----------------------------------------------------------------------------------------
def _w_indices(b: Any, inputs: Mapping[str, Any]) -> Measure:
    lk = int(Fraction(inputs["l"]))
    used = set(range(0, lk + 1))  # (8.13) sums i = 0..l_k
    introduced = set(range(1, lk + 1))  # 'for all 1 <= i <= l_k, W_{k,i} in P^p'
    missing = sorted(used - introduced)
    return Measure(
        margin=flint.fmpq(len(missing)), test="==0", quantities={"W_{k,i} used, not introduced": str(missing)}
    )


R_WIDX = Relation(
    "8.13-weights-introduced",
    "every W_{k,i} in (8.13) (i = 0..l_k) is introduced by Definition 15 (1 <= i <= l_k)",
    _w_indices,
    trust="counting the indices",
)


claim(
    "ch8.gas.definition15", **SEC15, equations=("(8.13)",), kind="definition", form="well-formed",
    statement="The sequence (J_k) of quadratic cost functions is a least squares sequence if, for all k in N_0, there "
    "exist phi_k in R^{p x n} \\ {0}, y_k in R^p, l_k in {0, ..., k} and, for all 1 <= i <= l_k, W_{k,i} in P^p such "
    "that J_k(x) = 1/2 sum_{i=0}^{l_k} (y_{k-i} - phi_{k-i} x)^T W_{k,i} (y_{k-i} - phi_{k-i} x) (8.13).",
    checks=[Fuzzed(R_WIDX, st.fixed_dictionaries({"l": st.integers(0, 6)}), try_exact=True)],
    title="Definition 15: the weights of (8.13).",
    notes="""The indices of the weights (8.13) uses against those Definition 15 introduces, for l_k = 0..6.

    W_{k,0}, the weight of the newest measurement, is used by (8.13) and not introduced; for l_k = 0 no weight is introduced at all.  Theorem 14 repeats the range 1 <= i <= l_k for its lower bound xi.  Meant: 0 <= i <= l_k.""",
)


@st.composite
def _ls_window(draw: Any) -> dict[str, Any]:
    d = draw(GS.ls_inputs(ell_max=3))
    x_star = draw(S.row(len(d["phis"][0][0]), scale_exp=2))
    return {**d, "x_star": x_star, "k": draw(st.integers(0, 6)), "t": draw(S.positive(-3, 3))}


@hypothesis(
    "Definition 15 (corrected): phi_k != 0, l_k in {0..k}, W_{k,i} in P^p for 0 <= i <= l_k",
    "every phi_k nonzero; every weight symmetric positive definite (exact)",
)
def H_D15C(b: Any, inputs: Mapping[str, Any]) -> bool:
    d = G.least_squares(inputs)
    return all(any(x != 0 for x in ph.entries()) for ph in d.phis) and all(
        W == W.transpose() and G.is_pd(W) for row in d.Ws for W in row
    )


@guarded
def _d15c(b: Any, inputs: Mapping[str, Any]) -> Measure:
    d = G.least_squares(inputs)
    k = int(Fraction(inputs["k"]))
    xs = qmat([[x] for x in inputs["x_star"]])
    phis = [to_fractions(d.phi(j)) for j in range(k + 1)]
    ys = [[r[0] for r in to_fractions(d.phi(j) * xs)] for j in range(k + 1)]
    Wk = {i: to_fractions(W) for i, W in enumerate(d.weights(k))}
    costs = D.sgd_costs(
        phis,
        ys,
        window=[d.l_k(j) for j in range(k + 1)],
        weights=lambda kk, i: Wk[i] if kk == k else [[1 if a == c else 0 for c in range(d.p)] for a in range(d.p)],
        backend="exact",
    )
    m = costs.minima[k]
    A = d.hessian(k)
    dev = G.sq((m.extras["hessian"] - A) * xs)  # the definition oracle's Hessian is (8.13)'s A_k
    nonzero = any(x != 0 for x in A.entries())
    g = A * xs  # sum phi^T W y with y = phi x*: in R(A_k)
    in_range = G.solution_set(A, g)[0] is not None
    N = G.nullspace(A)
    line = flint.fmpq(0)
    if N:  # rank-deficient: J_k is constant along x* + t N(A_k), so infinitely many minimisers
        t = G.fq(inputs["t"])
        line = abs(costs.cost(k, xs + N[0] * t) - costs.cost(k, xs))
    ok = is_psd(A) and nonzero and in_range and dev == 0 and line == 0 and m.value == 0
    return Measure(
        margin=flint.fmpq(0 if ok else 1),
        test="==0",
        quantities={"A_k in N^n \\ {0}": is_psd(A) and nonzero, "b_k in R(A_k)": in_range, "dim N(A_k)": len(N)},
    )


R_D15C = Relation(
    "8.13-quadratic",
    "(8.13) is an A4 quadratic: A_k = sum phi^T W phi in N^n \\ {0}, b_k in R(A_k); rank-deficient A_k: J_k constant "
    "along x* + N(A_k) (infinitely many global minimizers)",
    _d15c,
    trust="exact rational arithmetic (definition oracle oracles.numerics.definitions.sgd_costs and oracles.numerics.recursions.ls_window)",
)


claim(
    "ch8.gas.definition15.corrected", **SEC15, equations=("(8.13)",), kind="definition", form="statement",
    statement="Corrected: W_{k,i} in P^p for 0 <= i <= l_k. Then (8.13) is a quadratic cost satisfying A4, and in the "
    "case where sum_{i=0}^{l_k} phi_{k-i}^T W_{k,i} phi_{k-i} is rank-deficient, J_k has an infinite number of global "
    "minimizers.",
    corrects="ch8.gas.definition15", hypotheses=[H_D15C],
    checks=[Fuzzed(R_D15C, _ls_window(), examples=lambda ctx: ctx.budget.scaled(20, 200, 2000))],
    title="Definition 15 with W_{k,0}: (8.13) is an A4 quadratic with many minimisers when rank deficient.",
    notes=r"""Fuzzed least-squares data (n <= 3, p <= 2, windows up to 3, weights from xi I to 1000 xi, rank-deficient regressors): the Hessian by oracles.numerics.recursions.ls_window equals the definition oracle's, it is in N^n \ {0}, b_k is in its range, and along a null direction the cost is constant, exactly.

    The note after Definition 15 holds; A4 needs A_k != 0, which phi_k != 0 and W_{k,0} > 0 give.""",
)


# ---- Theorem 14: the shape of the weights ---------------------------------------------------------------------------
def _shape(b: Any, inputs: Mapping[str, Any]) -> Measure:
    p, n = int(Fraction(inputs["p"])), int(Fraction(inputs["n"]))
    # W_{k,i} is multiplied by phi_{k-i} in R^{p x n} on both sides in (8.13): a p x p matrix; P^n is n x n
    return Measure(margin=flint.fmpq((p - n) ** 2), test="==0", quantities={"p": p, "size of P^n": n})


R_SHAPE = Relation(
    "theorem14-weight-shape",
    "W_{k,i} in P^n with W_{k,i} >= xi I_n is conformable with phi_{k-i}^T W_{k,i} phi_{k-i}, phi in R^{p x n}",
    _shape,
    trust="matrix sizes",
)


R_SHAPE_C = Relation(
    "theorem14-weight-shape-corrected",
    "W_{k,i} in P^p with W_{k,i} >= xi I_p is conformable with phi_{k-i}^T W_{k,i} phi_{k-i}, phi in R^{p x n}",
    _shape,
    trust="matrix sizes",
)


claim(
    "ch8.gas.theorem14-weights", chapter=8, section="8.5", label="Theorem 14", equations=("(8.13)", "(8.14)"),
    kind="theorem", form="well-formed",
    statement="Let (phi_k) in R^{p x n} ... assume that, for all 1 <= i <= l_k, W_{k,i} in P^n and W_{k,i} >= xi I_n, "
    "where xi > 0.",
    checks=[Fuzzed(R_SHAPE, st.fixed_dictionaries({"p": st.integers(1, 4), "n": st.integers(1, 4)}), try_exact=True)],
    title="Theorem 14: the size of the weights.",
    notes="""The sizes the products of (8.13) need, p, n = 1..4.

    W_{k,i} is p x p (Definition 15 has P^p): P^n and I_n fit only when p = n.""",
)


claim(
    "ch8.gas.theorem14-weights.corrected", chapter=8, section="8.5", label="Theorem 14",
    equations=("(8.13)", "(8.14)"), kind="theorem", form="well-formed",
    statement="Corrected: W_{k,i} in P^p and W_{k,i} >= xi I_p (as Definition 15's P^p).",
    corrects="ch8.gas.theorem14-weights",
    checks=[Fuzzed(R_SHAPE_C, st.integers(1, 4).map(lambda p: {"p": p, "n": p}), try_exact=True)],
    title="Theorem 14 with p x p weights.",
)

"""Chapter 8, section 8.6: Example 4 -- a window of N_w + 1 measurements and steps up to 1/(N_w beta).

The cost ``J_k = 1/2 sum_{i=0}^{N_w} ||y_{k-i} - phi_{k-i} theta^||^2`` has ``N_w + 1`` terms, so its
Hessian has ``lambda_max <= (N_w + 1) beta`` (Weyl), with equality when the window's regressors are
aligned at the top of their range; the printed ``N_w beta`` is too small, and the printed steps
``mu_k <= 1/(N_w beta)`` break (8.14).  The GAS conclusion then fails at ``N_w = 1``: for aligned
regressors ``mu_k lambda_max(A_k) = 2`` and the error along them flips sign forever.  For ``N_w >= 2``
the printed range gives ``mu_k lambda_max(A_k) <= (N_w + 1)/N_w <= 3/2 < 2`` and GAS still holds
(a labelled variant).  ``N_w = 0``, allowed by ``N_w >= 0``, makes ``1/(N_w beta)`` undefined.

Windows: ``J_k`` needs ``phi_{k-i}`` for ``i <= N_w``, undefined for ``k < N_w``; read as
``l_k = min(N_w, k)`` (Definition 15's ``l_k <= k``, and :class:`estimators.SGD`'s constant window).
Decided exactly (rank-one rows: rational ``beta``), the spectral radius from the exact characteristic
polynomial.
"""

from __future__ import annotations

from collections.abc import Mapping
from fractions import Fraction
from typing import Any

import flint
from hypothesis import strategies as st

from oracles import exact_strategies as S
from oracles.numerics.exact import qmat, rmax, to_float
from theorems.engine.claims import Hypothesis, Measure, Relation, claim
from theorems.engine.sources import Fuzzed, Given
from theorems.thesis.ch8 import _sgd as G
from theorems.thesis.ch8 import _sgd_strategies as GS
from theorems.thesis.common.problems import Outside, guarded

SEC = {"chapter": 8, "section": "8.6", "label": "Example 4"}
TRUST = "exact rational arithmetic and Arb-enclosed eigenvalues"


# ---- the step range ---------------------------------------------------------------------------------------------
def _range(b: Any, inputs: Mapping[str, Any]) -> Measure:
    Nw, beta = int(Fraction(inputs["Nw"])), G.fq(inputs["beta"])
    return Measure(
        margin=flint.fmpq(Nw) * beta, test=">0", quantities={"N_w beta (the divisor)": flint.fmpq(Nw) * beta}
    )


R_RANGE = Relation("ex4-step-range-defined", "1/(N_w beta) is defined: N_w beta != 0", _range, trust="arithmetic")


claim(
    "ch8.ex4.step-range", **SEC, kind="example", form="well-formed",
    statement="Let theta in R^n, let N_w >= 0, ... and assume that beta = sup_{j >= 0} lambda_max(phi_j^T phi_j) < oo. "
    "... Finally, let (mu_k) be an ultimately positive sequence such that mu_k in [0, 1/(N_w beta)].",
    checks=[
        Fuzzed(
            R_RANGE,
            st.fixed_dictionaries({"Nw": st.integers(0, 4), "beta": S.positive(-3, 3)}),
            try_exact=True,
        )
    ],
    title="Example 4: the step range for every N_w >= 0.",
    notes="N_w = 0 (a window of the current measurement, allowed by N_w >= 0) gives 1/0.  With the corrected bound the range is [0, 1/((N_w + 1) beta)], defined for every N_w >= 0.",
)


# ---- the bound on lambda_max of the window sum --------------------------------------------------------------------------
@st.composite
def _windows(draw: Any, Nw_min: int = 0) -> dict[str, Any]:
    n, p = draw(st.integers(1, 3)), draw(st.integers(1, 2))
    Nw = draw(st.integers(Nw_min, 3))
    base = draw(S.rows(p, n, scale_exp=2))
    aligned = draw(st.booleans())
    win = [base if aligned else draw(S.rows(p, n, scale_exp=2)) for _ in range(Nw + 1)]
    others = [draw(S.rows(p, n, scale_exp=2)) for _ in range(draw(st.integers(0, 2)))]
    return {"window": win, "others": others, "Nw": Nw, "c": draw(st.one_of(st.just(Fraction(1)), S.unit(closed=True)))}


def _beta_sum(inputs: Mapping[str, Any], ex: bool) -> tuple[int, Any, Any]:
    Nw = int(Fraction(inputs["Nw"]))
    win = [qmat(ph) for ph in inputs["window"]]
    if len(win) != Nw + 1:
        raise Outside("the window holds N_w + 1 regressors")
    grams = [ph.transpose() * ph for ph in win] + [qmat(ph).transpose() * qmat(ph) for ph in inputs.get("others", [])]
    lams = [G.lmax(Sm, exact=True) for Sm in grams]
    beta = rmax(lams)  # sup over the sequence's regressors given
    Sw = win[0].transpose() * win[0]
    for ph in win[1:]:
        Sw += ph.transpose() * ph
    top = grams[0]
    if all(Sm == top for Sm in grams[: Nw + 1]) and all(
        Sm == top or G.below(lam, lams[0]) for Sm, lam in zip(grams, lams)
    ):
        # an aligned window of the largest regressor: lambda_max(Sw) = (N_w + 1) beta exactly (the boundary)
        return Nw, beta, ALIGNED
    return Nw, beta, G.lmax(Sw, exact=ex)


#: marks an aligned window of the largest regressor, where lambda_max(window sum) = (N_w + 1) beta exactly
ALIGNED = object()


def _bound(factor: int):
    @guarded
    def fn(b: Any, inputs: Mapping[str, Any]) -> Measure:
        Nw, beta, lm = _beta_sum(inputs, G.exact_of(b))
        rhs = (Nw + factor) * beta
        if lm is ALIGNED:  # margin (N_w + factor) beta - (N_w + 1) beta, decided without cancelling balls
            m = (factor - 1) * beta if factor != 1 else flint.fmpq(0)
            return Measure(
                margin=m, test=">=0", quantities={"lambda_max(window sum)": "(N_w + 1) beta", "beta": beta}, scale=1.0
            )
        return Measure(
            margin=rhs - lm,
            test=">=0",
            quantities={"lambda_max(window sum)": lm, "bound": rhs, "beta": beta},
            scale=float(to_float(rhs)) or 1.0,
        )

    return fn


R_BOUND = Relation(
    "ex4-bound",
    "lambda_max(sum_{i=0}^{N_w} phi_{k-i}^T phi_{k-i}) <= N_w beta",
    _bound(0),
    trust=TRUST,
)
R_BOUND_C = Relation(
    "ex4-bound-corrected",
    "lambda_max(sum_{i=0}^{N_w} phi_{k-i}^T phi_{k-i}) <= (N_w + 1) beta",
    _bound(1),
    trust=TRUST,
)
ONES = {"window": [[[1]], [[1]]], "others": [], "Nw": 1, "c": 1}
H_NW1 = Hypothesis("N_w >= 1 (where 1/(N_w beta) is defined)", "integer", lambda b, i: int(Fraction(i["Nw"])) >= 1)


claim(
    "ch8.ex4.bound", **SEC, kind="example", form="inequality",
    statement="lambda_max(sum_{i=0}^{N_w} phi_{k-i}^T phi_{k-i}) <= N_w beta.",
    reading="For k >= N_w (a full window); beta is the largest lambda_max(phi_j^T phi_j) of the regressors given (the "
    "window and others of the sequence).  Weak ultimate positivity of (phi_k) does not constrain one window (the "
    "sequence can continue with exciting regressors of norm <= beta).",
    checks=[Given(R_BOUND, ONES, "N_w = 1, phi_{k-1} = phi_k = 1 (beta = 1)"), Fuzzed(R_BOUND, _windows())],
    title="Example 4: the bound on the window's Hessian.",
    notes="""As stated.

    N_w = 1 with two equal unit regressors, and fuzzed windows (n <= 3, p <= 2, N_w = 0..3, entries 1e-2 to 1e2, aligned windows on half the draws), eigenvalues exact or in Arb.

    The sum has N_w + 1 terms: lambda_max = (N_w + 1) beta for aligned regressors at the top of their range, exceeding the printed N_w beta by beta (a factor (N_w + 1)/N_w; 2 at N_w = 1, and for N_w = 0 the bound 0 fails for every nonzero phi).""",
)


claim(
    "ch8.ex4.bound.corrected", **SEC, kind="example", form="inequality",
    statement="Corrected: lambda_max(sum_{i=0}^{N_w} phi_{k-i}^T phi_{k-i}) <= (N_w + 1) beta, with equality for aligned "
    "regressors of the largest norm.",
    corrects="ch8.ex4.bound",
    checks=[Given(R_BOUND_C, ONES, "N_w = 1, phi = 1: equality"), Fuzzed(R_BOUND_C, _windows())],
    title="Example 4: the bound (N_w + 1) beta.",
    notes="As for the printed form; the two-unit window attains it (margin 0).",
)


# ---- (mu_k) satisfies (8.14) ----------------------------------------------------------------------------------------
def _step(factor: int):
    @guarded
    def fn(b: Any, inputs: Mapping[str, Any]) -> Measure:
        Nw, beta, lm = _beta_sum(inputs, G.exact_of(b))
        c = G.fq(inputs["c"])
        if not 0 <= c <= 1:
            raise Outside("mu_k in the printed range: c in [0, 1]")
        if lm is ALIGNED:  # mu_k lambda_max(A_k) = c (N_w + 1) / (N_w + factor), exactly
            v = c * (Nw + 1) / flint.fmpq(Nw + factor)
            return Measure(margin=1 - v, test=">=0", quantities={"mu_k lambda_max(A_k)": v})
        mu = c / ((Nw + factor) * beta) if not G.is_ball(beta) else G.lift(c) / ((Nw + factor) * beta)
        return Measure(
            margin=1 - (G.lift(mu) * G.lift(lm) if G.is_ball(mu) or G.is_ball(lm) else mu * lm),
            test=">=0",
            quantities={
                "mu_k lambda_max(A_k)": mu * lm if not (G.is_ball(mu) or G.is_ball(lm)) else G.lift(mu) * G.lift(lm)
            },
        )

    return fn


R_STEP = Relation(
    "ex4-8.14",
    "mu_k = c/(N_w beta), c in [0, 1], satisfies (8.14): mu_k lambda_max(sum_{i=0}^{N_w} phi_{k-i}^T phi_{k-i}) <= 1",
    _step(0),
    trust=TRUST,
)
R_STEP_C = Relation(
    "ex4-8.14-corrected",
    "mu_k = c/((N_w + 1) beta), c in [0, 1], satisfies (8.14)",
    _step(1),
    trust=TRUST,
)


claim(
    "ch8.ex4.step-condition", **SEC, equations=("(8.14)",), kind="example", form="inequality",
    statement="Then (mu_k) satisfies (8.14), since lambda_max(sum_{i=0}^{N_w} phi_{k-i}^T phi_{k-i}) <= N_w beta.",
    reading="mu_k anywhere in the printed range [0, 1/(N_w beta)], N_w >= 1 (ch8.ex4.step-range); full windows.",
    uses=("ch8.ex4.bound",), about=("ch8.gas.theorem14",), hypotheses=[H_NW1],
    checks=[Given(R_STEP, ONES, "N_w = 1, phi = 1, mu_k = 1/(N_w beta) = 1"), Fuzzed(R_STEP, _windows(Nw_min=1))],
    title="Example 4: the printed steps against (8.14).",
    notes="""As stated.

    As for the bound, with mu_k = c/(N_w beta), c = 1 (the top of the range) or in [0, 1].

    At the top of the range mu_k lambda_max(A_k) reaches (N_w + 1)/N_w > 1: (8.14) holds for every window only for mu_k <= 1/((N_w + 1) beta).""",
)


claim(
    "ch8.ex4.step-condition.corrected", **SEC, equations=("(8.14)",), kind="example", form="inequality",
    statement="Corrected: mu_k in [0, 1/((N_w + 1) beta)] satisfies (8.14).", corrects="ch8.ex4.step-condition",
    uses=("ch8.ex4.bound.corrected",), about=("ch8.gas.theorem14",),
    checks=[Given(R_STEP_C, ONES, "N_w = 1, phi = 1, mu_k = 1/2: equality"), Fuzzed(R_STEP_C, _windows())],
    title="Example 4 with the corrected step range.", notes="As for the printed form (N_w = 0 included).",
)


# ---- the conclusion: GAS ---------------------------------------------------------------------------------------------
def _seq(inputs: Mapping[str, Any]) -> tuple[list[flint.fmpq_mat], int, int]:
    phis = [qmat(ph) for ph in inputs["phis"]]
    T0 = int(Fraction(inputs["T0"]))
    if not 0 <= T0 < len(phis):
        raise Outside("a transient and a nonempty period")
    return phis, T0, len(phis) - T0


def _phi(phis: list[flint.fmpq_mat], T0: int, T: int, k: int) -> flint.fmpq_mat:
    return phis[k] if k < T0 else phis[T0 + (k - T0) % T]


def _gas(factor: int):
    @guarded
    def fn(b: Any, inputs: Mapping[str, Any]) -> Measure:
        phis, T0, T = _seq(inputs)
        Nw = int(Fraction(inputs["Nw"]))
        beta = max(G.lmax(ph.transpose() * ph) for ph in phis)  # rank-one rows: rational
        c = G.fq(inputs["c"])
        mu = c / ((Nw + factor) * beta)
        n = phis[0].ncols()

        def A(k: int) -> flint.fmpq_mat:
            out = flint.fmpq_mat(n, n)
            for i in range(min(Nw, k) + 1):  # l_k = min(N_w, k)
                ph = _phi(phis, T0, T, k - i)
                out += ph.transpose() * ph
            return out

        k0 = T0 + Nw  # from here the windows are full and periodic
        M = G.product([G.emap(A(k), mu) for k in range(k0, k0 + T)], n)
        N = G.product([G.emap(A(k), mu) for k in range(k0)], n)  # the transient (it may annihilate errors)
        margin, how = G.reachable_attractivity(M, N)
        return Measure(margin=margin, test=">0", quantities={"mu_k": mu, "beta": beta, "decided by": how}, scale=1.0)

    return fn


R_GAS = Relation(
    "ex4-gas",
    "theta is GAS for mu_k = c/(N_w beta): the product of the error maps over one period of the steady regime has "
    "spectral radius < 1 on the errors the transient reaches",
    _gas(0),
    trust="exact rational arithmetic (spectral radius from the exact characteristic polynomial)",
)
R_GAS_C = Relation(
    "ex4-gas-corrected",
    "theta is GAS for mu_k = c/((N_w + 1) beta): the same product has spectral radius < 1",
    _gas(1),
    trust=R_GAS.trust,
)


def _h_wup(b: Any, inputs: Mapping[str, Any]) -> Measure:
    try:
        phis, T0, T = _seq(inputs)
    except Outside as exc:
        return Measure(outside=str(exc))
    Sm = flint.fmpq_mat(phis[0].ncols(), phis[0].ncols())
    for ph in phis[T0:]:
        Sm += ph.transpose() * ph
    return Measure(margin=G.lmin(Sm), test=">0")


def _h_rank1(b: Any, inputs: Mapping[str, Any]) -> bool:
    return all(len(ph) == 1 for ph in inputs["phis"]) and any(x != 0 for ph in inputs["phis"] for x in ph[0])


def _h_c(b: Any, inputs: Mapping[str, Any]) -> bool:
    return 0 < G.fq(inputs["c"]) <= 1


def _gas_hyps(*, nw_min: int) -> list[Hypothesis]:
    return [
        Hypothesis(
            "Example 4: (phi_k) weakly ultimately positive",
            "the blocks of one period excite every direction (lambda_min of the period's sum > 0)",
            _h_wup,
        ),
        Hypothesis("beta < oo (rows phi_k in R^{1 x n}, not all zero)", "p = 1", _h_rank1),
        Hypothesis("(mu_k) ultimately positive, mu_k in the range", "c in (0, 1]", _h_c),
        Hypothesis(f"N_w >= {nw_min}", "integer", lambda b, i, m=nw_min: int(Fraction(i["Nw"])) >= m),
    ]


@st.composite
def _periodic(draw: Any, Nw: tuple[int, int] = (1, 3)) -> dict[str, Any]:
    n = draw(st.integers(1, 3))
    basis = draw(GS.rational_basis(n, draw(st.booleans())))
    T = draw(st.integers(n, n + 2))
    idx = draw(GS.direction_slots(n, T))
    reps = draw(st.integers(1, 2))  # aligned runs: each direction repeated, as the window sees it
    period = [
        [[draw(st.sampled_from([Fraction(1), Fraction(1, 2), Fraction(2)])) * x for x in basis[i]]]
        for i in idx
        for _ in range(reps)
    ]
    transient = [[[x / 2 for x in period[0][0]]]] if draw(st.booleans()) else []
    return {
        "phis": transient + period,
        "T0": len(transient),
        "Nw": draw(st.integers(*Nw)),
        "c": draw(st.one_of(st.just(Fraction(1)), S.unit())),
    }


WITNESS = {"phis": [[[Fraction(1, 2)]], [[1]]], "T0": 1, "Nw": 1, "c": 1}


claim(
    "ch8.ex4.gas", **SEC, equations=("(8.5)", "(8.6)"), kind="example", form="behaviour",
    statement="Then ... Theorem 14 implies that theta is the GAS equilibrium of (8.5), (8.6).",
    reading="With mu_k anywhere in the printed range (the top of it included), N_w >= 1 (the range is undefined for "
    "N_w = 0), windows l_k = min(N_w, k); decided on periodic regressors (after a transient) by the spectral radius of "
    "the steady period's product of error maps, restricted to the errors the transient steps reach.",
    about=("ch8.gas.theorem14",), hypotheses=_gas_hyps(nw_min=1),
    checks=[
        Given(R_GAS, WITNESS, "n = p = 1, phi_0 = 1/2, phi_k = 1 (k >= 1), N_w = 1, mu_k = 1/(N_w beta) = 1"),
        Fuzzed(R_GAS, _periodic(), try_exact=True),
    ],
    title="Example 4 as printed: GAS fails at N_w = 1.",
    notes="""As stated.

    The witness (beta = 1; e_1 = (3/4) e_0, e_2 = -(1/4) e_1, then e_{k+1} = -e_k: |e_k| = 3/16 |e_0| forever), and fuzzed periodic rank-one regressors (n <= 3, each direction of a rational basis repeated in aligned runs, N_w = 1..3, c = 1 or in (0, 1)).

    phi_0 = 1/2 keeps the first step from annihilating the error (with phi_0 = 1 the single-term window at k = 0 has mu lambda_max = 1 and x_1 = theta).  For N_w >= 2 the printed range is safe for GAS (see the variant ch8.ex4.gas.nw-2).""",
)


claim(
    "ch8.ex4.gas.corrected", **SEC, equations=("(8.5)", "(8.6)"), kind="example", form="behaviour",
    statement="Corrected: with mu_k ultimately positive in [0, 1/((N_w + 1) beta)], theta is the GAS equilibrium "
    "(Theorem 14 applies).",
    corrects="ch8.ex4.gas", about=("ch8.gas.theorem14",), hypotheses=_gas_hyps(nw_min=0),
    checks=[
        Given(R_GAS_C, WITNESS, "the same data, mu_k = 1/((N_w + 1) beta) = 1/2"),
        Fuzzed(R_GAS_C, _periodic(Nw=(0, 3)), try_exact=True),
    ],
    title="Example 4 with the corrected steps: GAS.",
)


claim(
    "ch8.ex4.gas.nw-2", **SEC, equations=("(8.5)", "(8.6)"), kind="example", form="behaviour",
    statement="Variant: for N_w >= 2 the printed steps mu_k in [0, 1/(N_w beta)] still make theta GAS, although they "
    "break (8.14) (mu_k lambda_max(A_k) <= (N_w + 1)/N_w <= 3/2 < 2).",
    variant="N_w >= 2 only (the printed example covers N_w >= 0)", about=("ch8.ex4.gas",),
    hypotheses=_gas_hyps(nw_min=2), checks=[Fuzzed(R_GAS, _periodic(Nw=(2, 3)), try_exact=True)],
    title="Example 4 for N_w >= 2: the printed range is safe (a variant).",
)

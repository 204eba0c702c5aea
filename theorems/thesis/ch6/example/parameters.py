"""Section 6.6: the model (6.33), the input (6.34)-(6.35), the forgetting law (6.36)-(6.37) and the
parameter sets of Figure 6.1, against the displays and the hypotheses of the results they invoke.

(6.33) is compared coefficient by coefficient, at the precision printed, with the zero-order-hold
discretisation of the mass-spring-damper (Arb matrix exponential,
:func:`theorems.thesis.ch6._msd.zoh`); the inputs are evaluated with Arb (``sin`` of exact
rationals); the parameters are decided exactly.
"""

from __future__ import annotations

from collections.abc import Mapping
from fractions import Fraction
from typing import Any

import flint
import sympy as sp
from hypothesis import strategies as st

from oracles.exact_strategies import interval
from theorems.engine.claims import Measure, Relation, claim, hypothesis
from theorems.engine.sources import Fuzzed, Given, printed_relation
from theorems.thesis.ch6._msd import zoh
from theorems.thesis.common.sym import sympy_zero

SEC = {"chapter": 6, "section": "6.6"}

SYSTEMS = {
    "G1": ({"m": 5, "k": 1, "b": 1, "T": 1}, {"b0": "0.4606", "b1": "0.4307", "a1": "-1.64", "a2": "0.8187"}),
    "G2": (
        {"m": 5, "k": 10, "b": Fraction(1, 100), "T": 1},
        {"b0": "0.4218", "b1": "0.4215", "a1": "-0.3116", "a2": "0.998"},
    ),
    "G3": (
        {"m": 5, "k": Fraction(1, 10), "b": 10, "T": 1},
        {"b0": "0.2834", "b1": "0.1482", "a1": "-1.127", "a2": "0.1353"},
    ),
}


def _rels(per_unit_mass: bool) -> list[tuple[Relation, dict[str, Any], str]]:
    out = []
    for g, (params, printed) in SYSTEMS.items():
        for coef, text in printed.items():
            r = printed_relation(
                f"6.33-{g}-{coef}" + ("-per-unit-mass" if per_unit_mass else ""),
                text,
                (lambda c, pu: lambda b, inp: zoh(inp, pu)[c])(coef, per_unit_mass),
                what=f"{coef} of the ZOH of "
                + ("x'' + (b/m) x' + (k/m) x = u" if per_unit_mass else "m x'' + b x' + k x = u"),
            )
            out.append((r, params, f"{g}: m = 5, k = {params['k']}, b = {params['b']}, T = 1 s"))
    return out


MODEL = (
    "Consider a mass-spring-damper system with m = 5 kg, k = 1 N/m, and b = 1 N s/m sampled at 1 sample/s, and suppose "
    "that at 200 samples the parameters change to k = 10 N/m and b = 0.01 N s/m and then at 1200 samples to k = 0.1 N/m "
    "and b = 10 N s/m. This system is modeled by (6.33): G_k(q) = (0.4606 q + 0.4307)/(q^2 - 1.64 q + 0.8187), k < 200; "
    "(0.4218 q + 0.4215)/(q^2 - 0.3116 q + 0.998), 200 <= k <= 1200; (0.2834 q + 0.1482)/(q^2 - 1.127 q + 0.1353), k > 1200."
)


@claim(
    "ch6.example.model-6-33",
    **SEC,
    label="(6.33)",
    equations=("(6.33)",),
    kind="example",
    form="number",
    statement=MODEL,
    reading="m x'' + b x' + k x = u with u the force and x the position; 'sampled' is the zero-order hold, T = 1 s; each "
    "coefficient at the precision printed.",
    checks=[*Given.each(_rels(False), instance=False)],
)
def check_model_6_33(ctx: Any) -> Any:
    """(6.33) as the ZOH discretisation of the mass-spring-damper.

    Statement
    ---------
    As read.

    Checks
    ------
    ZOH by the Arb matrix exponential (certified), each of the 12 coefficients within half a unit of its last printed digit.

    Trust
    -----
    Arb balls (matrix exponential)

    Notes
    -----
    As in (4.27), the denominators match and the numerators are m = 5 times those of 1/(m s^2 + b s + k): the third system too is the ZOH of x'' + (b/m) x' + (k/m) x = u (ch6.example.model-6-33.corrected).
    """


@claim(
    "ch6.example.model-6-33.corrected",
    **SEC,
    label="(6.33)",
    equations=("(6.33)",),
    kind="example",
    form="number",
    statement="Corrected: (6.33) is the ZOH discretisation (T = 1 s) of x'' + (b/m) x' + (k/m) x = u (input force per unit "
    "mass), m = 5, with (k, b) = (1, 1), (10, 0.01), (0.1, 10).",
    corrects="ch6.example.model-6-33",
    checks=[*Given.each(_rels(True), instance=False)],
)
def check_model_6_33_corrected(ctx: Any) -> Any:
    """(6.33) with the input per unit mass.

    Statement
    ---------
    As stated.

    Checks
    ------
    The 12 coefficients at the printed precision, Arb.

    Trust
    -----
    Arb balls (matrix exponential)
    """


def _rel_switch(b: Any, inputs: Mapping[str, Any]) -> Measure:
    t1, f1 = int(inputs["text_first"]), int(inputs["formula_first"])
    t2, f2 = int(inputs["text_second"]), int(inputs["formula_second"])
    return Measure(
        margin=Fraction(abs(t1 - f1) + abs(t2 - f2)),
        test="==0",
        quantities={"first change: text, (6.33)": f"{t1}, {f1}", "second change: text, (6.33)": f"{t2}, {f2}"},
    )


R_SWITCH = Relation(
    "change-times",
    "the first sample of each new system: 'at 200 samples' and 'at 1200 samples' (text) against (6.33) (200 <= k; k > 1200)",
    _rel_switch,
    trust="exact (integers read from the print)",
)


@claim(
    "ch6.example.change-times",
    **SEC,
    label="(6.33)",
    equations=("(6.33)",),
    kind="example",
    form="equality",
    statement="... suppose that at 200 samples the parameters of the system abruptly change ... and then at 1200 samples "
    "the parameters of the system abruptly change again ...; G_k as in (6.33) for k < 200, 200 <= k <= 1200, k > 1200.",
    reading="'At N samples' is the first sample of the new system, k = N (as the text and (6.33) agree for the first "
    "change at k = 200, with k counted from 0).",
    checks=[
        Given(
            R_SWITCH,
            {"text_first": 200, "formula_first": 200, "text_second": 1200, "formula_second": 1201},
            "the printed change times",
            instance=False,
        )
    ],
)
def check_change_times(ctx: Any) -> Any:
    """Section 6.6: the change times of the text against (6.33).

    Statement
    ---------
    As printed.

    Checks
    ------
    The first sample of each new system, as the text and as (6.33) print it.

    Trust
    -----
    exact integers

    Notes
    -----
    (6.33) keeps G_2 at k = 1200; the text changes the parameters at 1200 samples. One sample, immaterial to the behaviour; the scenario follows (6.33) (first sample of G_3 at k = 1201).
    """


# ---- the input (6.34)-(6.35) ---------------------------------------------------------------------------------------
W = sp.Rational(1, 100)


def _sin(k: int, w: Fraction) -> flint.arb:
    return (flint.arb(flint.fmpq(w.numerator, w.denominator)) * k).sin()


def _u(k: int) -> flint.arb:
    """(6.34)-(6.35)."""
    s = _sin(k, Fraction(1, 100))
    if 100 <= k <= 1000:
        return s
    return s + _sin(k, Fraction(1, 10)) + _sin(k, Fraction(1)) + _sin(k, Fraction(10))


def _rel_recurrence(b: Any, inputs: Mapping[str, Any]) -> Measure:
    k = int(inputs["k"])
    c = (flint.arb(flint.fmpq(1, 100))).cos()
    r = _u(k) - 2 * c * _u(k - 1) + _u(k - 2)
    return Measure(margin=r, test="==0", quantities={"u_k": _u(k), "residual": r})


R_REC = Relation(
    "6.34-order-2-recurrence",
    "for 102 <= k <= 1000, u_k - 2 cos(0.01) u_{k-1} + u_{k-2} = 0 (u_k = sin(0.01 k), (6.34)): the lagged inputs "
    "(u_k, u_{k-1}, u_{k-2}) are linearly dependent, so no window Gram matrix of 3 or more lags is nonsingular",
    _rel_recurrence,
    trust="Arb balls (sin, cos of exact rationals)",
)


@hypothesis("102 <= k <= 1000", "the interval where (6.34) is sin(0.01 k) for k, k - 1, k - 2")
def h_k(b: Any, inputs: Mapping[str, Any]) -> bool:
    return 102 <= int(inputs["k"]) <= 1000


@claim(
    "ch6.example.input-not-pe",
    **SEC,
    label="(6.34)",
    equations=("(6.34)", "(6.35)"),
    kind="example",
    form="identity",
    statement="Note that, for all 100 < k < 1000, (6.34) is not persistently exciting.",
    reading="The input u_k = sin(0.01 k) of (6.34) on that interval satisfies a linear recurrence of order 2, so it is "
    "not persistently exciting of any order >= 3, in particular not of the order n = 4 the regressor phi_k = [-y_{k-1}, "
    "-y_{k-2}, u_{k-1}, u_{k-2}] needs.",
    hypotheses=(h_k,),
    checks=[
        Fuzzed(
            R_REC,
            st.fixed_dictionaries({"k": st.integers(102, 1000).map(Fraction)}),
            examples=lambda c: c.budget.scaled(10, 60, 300),
        )
    ],
)
def check_input_not_pe(ctx: Any) -> Any:
    """(6.34) loses persistency: a sinusoid satisfies an order-2 recurrence.

    Statement
    ---------
    As printed.

    Checks
    ------
    sympy: sin(w k) - 2 cos(w) sin(w (k - 1)) + sin(w (k - 2)) = 0 identically (a proof); Arb on fuzzed k (consistent).

    Trust
    -----
    sympy trigonometric simplification; Arb balls
    """
    kk, w = sp.symbols("k w", real=True)
    yield sympy_zero(
        R_REC.name,
        "sin(w k) - 2 cos(w) sin(w (k - 1)) + sin(w (k - 2))",
        sp.sin(w * kk) - 2 * sp.cos(w) * sp.sin(w * (kk - 1)) + sp.sin(w * (kk - 2)),
        simplifier=lambda e: sp.simplify(sp.expand_trig(e)),
    )


def _rel_pe(b: Any, inputs: Mapping[str, Any]) -> Measure:
    j, N = int(inputs["j"]), int(inputs["N"])
    lags = 4
    G = flint.arb_mat(lags, lags)
    for k in range(j, j + N + 1):
        v = [_u(k - 1 - i) for i in range(lags)]
        for r in range(lags):
            for c in range(lags):
                G[r, c] += v[r] * v[c]
    # smallest LDL^T pivot, rigorous: > 0 certifies positive definiteness
    M = [[G[r, c] for c in range(lags)] for r in range(lags)]
    low = None
    for col in range(lags):
        d = M[col][col]
        low = d if low is None else low.min(d)
        if not d > 0:
            break
        for r in range(col + 1, lags):
            f = M[r][col] / d
            for c in range(col + 1, lags):
                M[r][c] = M[r][c] - f * M[col][c]
    return Measure(margin=low, test=">0", quantities={"window": f"{j}..{j + N}", "smallest LDL pivot": low})


R_PE = Relation(
    "6.35-persistent-order-4",
    "outside 100 <= k <= 1000 the input (6.35) is persistently exciting of order 4: the Gram matrix of (u_{k-1}, ..., "
    "u_{k-4}) over a window of N + 1 samples is positive definite",
    _rel_pe,
    trust="Arb balls (sin of exact rationals, LDL^T pivots)",
)


@hypothesis("window outside the loss of persistency", "the window j-4..j+N lies in k < 100 or k > 1000")
def h_window(b: Any, inputs: Mapping[str, Any]) -> bool:
    j, N = int(inputs["j"]), int(inputs["N"])
    return (j - 4 >= 0 and j + N < 100) or j - 4 > 1000


@claim(
    "ch6.example.input-pe",
    **SEC,
    label="Figure 6.1",
    equations=("(6.34)", "(6.35)"),
    kind="example",
    form="inequality",
    statement="Intervals where the input is persistently exciting are shaded in light green, while the interval where "
    "persistency is lost is shaded in light red (Figure 6.1): the input is persistently exciting for k < 100 and k > 1000.",
    reading="Persistently exciting of order n = 4 on windows of N + 1 = 20 samples (a window length of our choice; four "
    "distinct frequencies make u~ persistently exciting of order 8).",
    hypotheses=(h_window,),
    checks=[
        Given(R_PE, {"j": 10, "N": 19}, "window k = 10..29"),
        Fuzzed(
            R_PE,
            st.fixed_dictionaries(
                {"j": st.one_of(st.integers(4, 80), st.integers(1005, 1980)).map(Fraction), "N": st.just(Fraction(19))}
            ),
            examples=lambda c: c.budget.scaled(6, 40, 200),
        ),
    ],
)
def check_input_pe(ctx: Any) -> Any:
    """Figure 6.1: the input (6.35) is persistently exciting outside the loss.

    Statement
    ---------
    As printed (the figure's caption).

    Checks
    ------
    The smallest LDL^T pivot of the lagged-input Gram matrix over fuzzed windows, Arb.

    Trust
    -----
    Arb balls
    """


# ---- the parameter sets ----------------------------------------------------------------------------------------------
def _rel_lambda(b: Any, inputs: Mapping[str, Any]) -> Measure:
    lam = flint.arb(flint.fmpq(Fraction(inputs["lam"]).numerator, Fraction(inputs["lam"]).denominator))
    f = 1 / lam.sqrt()  # the eigenvalue of B_k along forgotten directions: lambda^{-1/2} (6.29)-(6.30), CRF's B_k
    margin = lam.min(1 - lam).min(f)  # lambda in (0, 1) and B_k's eigenvalues {1, lambda^{-1/2}} > 0 (nonsingular)
    return Measure(margin=margin, test=">0", quantities={"lambda": lam, "lambda^{-1/2}": f})


R_LAM = Relation(
    "lambda-0.99",
    "lambda = 0.99 lies in (0, 1) ((6.29); Corollary 2's CRF needs (0, 1]) and B_k = U diag(1 or lambda^{-1/2}) U^T is "
    "nonsingular (Theorem 7)",
    _rel_lambda,
    trust="Arb balls from exact inputs",
)


@claim(
    "ch6.example.params-crf-vdf",
    **SEC,
    label="Figure 6.1",
    equations=("(6.29)", "(6.30)"),
    kind="example",
    form="parameters",
    statement="Figure 6.1 shows the performance of RLS-CRF and RLS-VDF, both with lambda = 0.99.",
    about=("ch6.spec.vdf-definition", "ch6.cor2.crf", "ch6.thm7.theorem"),
    checks=[Given(R_LAM, {"lam": Fraction(99, 100)}, "lambda = 0.99", instance=False)],
)
def check_params_crf_vdf(ctx: Any) -> Any:
    """Section 6.6: lambda = 0.99 against the hypotheses of VDF, CRF and Theorem 7.

    Statement
    ---------
    As printed.

    Checks
    ------
    lambda in (0, 1) and lambda^{-1/2} > 0, certified.

    Trust
    -----
    Arb balls from exact inputs
    """


def _beta636(E: Fraction, eta: Fraction, gamma: Fraction) -> Fraction:
    """(6.36): 1 + eta sat_gamma(E) if E > 1, else 1 (E = E_tau >= 0, sat_gamma the unit-slope saturation)."""
    return 1 + eta * min(max(E, -gamma), gamma) if E > 1 else Fraction(1)


def _rel_636(b: Any, inputs: Mapping[str, Any]) -> Measure:
    E, eta, gamma = (Fraction(inputs[k]) for k in ("E", "eta", "gamma"))
    be = _beta636(E, eta, gamma)
    m = min(be - 1, 1 + eta * gamma - be)
    return Measure(
        margin=flint.fmpq(m.numerator, m.denominator),
        test=">=0",
        quantities={"beta_k": flint.fmpq(be.numerator, be.denominator)},
    )


R_636 = Relation(
    "6.36-range",
    "beta_k of (6.36) lies in [1, 1 + eta gamma] ([1, 2] for eta = gamma = 1): a rate VRDF's (0, oo) and chapter 4's "
    "beta_k >= 1 allow, and B_k = U diag(1 or sqrt(beta_k)) U^T is nonsingular",
    _rel_636,
    trust="exact rational arithmetic",
)


@hypothesis("eta, gamma > 0, E_tau >= 0", "(6.36): eta and gamma positive; E_tau (6.37) is a root of a sum of squares")
def h_636(b: Any, inputs: Mapping[str, Any]) -> bool:
    return Fraction(inputs["eta"]) > 0 and Fraction(inputs["gamma"]) > 0 and Fraction(inputs["E"]) >= 0


@claim(
    "ch6.example.params-vrdf",
    **SEC,
    label="(6.36)",
    equations=("(6.31)", "(6.36)"),
    kind="example",
    form="parameters",
    statement="... and RLS-VRDF with beta_k given by (6.36) with gamma = eta = 1, where eta and gamma are positive numbers, "
    "sat_gamma is the unit-slope saturation function with saturation level gamma, tau is a positive integer.",
    about=("ch6.spec.vrdf-definition", "ch6.thm7.theorem"),
    hypotheses=(h_636,),
    checks=[
        Fuzzed(
            R_636,
            st.fixed_dictionaries(
                {
                    "E": st.one_of(interval(0, 5, lo_closed=True), st.just(Fraction(1))),
                    "eta": st.just(Fraction(1)),
                    "gamma": st.just(Fraction(1)),
                }
            ),
            examples=lambda c: c.budget.scaled(20, 100, 500),
        )
    ],
)
def check_params_vrdf(ctx: Any) -> Any:
    """Section 6.6: (6.36) with eta = gamma = 1 against the hypotheses it feeds.

    Statement
    ---------
    As printed.

    Checks
    ------
    beta_k in [1, 2] for every E_tau >= 0 (E_tau = 1 and the saturation included), exactly.

    Trust
    -----
    hypothesis cases, each decided in exact rational arithmetic

    Notes
    -----
    tau is not given for section 6.6 (the scenario uses tau = 10, section 4.7's value), nor is eps of (6.31) ('larger than the noise-to-signal ratio'; the scenario uses 0.1).
    """


def _rel_637(corrected: bool):
    def fn(b: Any, inputs: Mapping[str, Any]) -> Measure:
        tau, r = int(inputs["tau"]), Fraction(inputs["r"])
        terms = tau if corrected else tau + 1  # i = k - tau + 1..k, or k - tau..k as printed
        E2 = Fraction(terms) * r * r / tau  # every residual of the window of size r
        d = E2 - r * r
        return Measure(
            margin=flint.fmpq(d.numerator, d.denominator),
            test="==0",
            quantities={
                "E_tau^2": flint.fmpq(E2.numerator, E2.denominator),
                "mean square residual": flint.fmpq((r * r).numerator, (r * r).denominator),
            },
        )

    return fn


R_637 = Relation(
    "6.37-is-an-average",
    "E_tau = ((1/tau) sum_{i=k-tau}^k ||y_i - phi_i theta_i||^2)^{1/2} (6.37) is the root mean square of the residuals in its "
    "window: on a window of equal residuals r, E_tau = r",
    _rel_637(False),
    trust="exact rational arithmetic",
)
R_637C = Relation(
    "6.37-corrected",
    "((1/tau) sum_{i=k-tau+1}^k ||y_i - phi_i theta_i||^2)^{1/2} is the root mean square of its tau residuals",
    _rel_637(True),
    trust="exact rational arithmetic",
)


@hypothesis("tau positive integer, r != 0", "(6.36): tau a positive integer; a nonzero residual")
def h_tau(b: Any, inputs: Mapping[str, Any]) -> bool:
    return Fraction(inputs["tau"]) >= 1 and Fraction(inputs["tau"]).denominator == 1 and Fraction(inputs["r"]) != 0


TAU_IN = st.fixed_dictionaries({"tau": st.integers(1, 50).map(Fraction), "r": interval(-5, 5)})


@claim(
    "ch6.example.6-37",
    **SEC,
    label="(6.37)",
    equations=("(6.37)",),
    kind="example",
    form="identity",
    statement="To reduce sensitivity to noise, the output error is first fed through a moving average given by (6.37), "
    "E_tau = ((1/tau) sum_{i=k-tau}^k ||y_i - phi_i theta_i||^2)^{1/2}, and forgetting is only activated when the average "
    "output error exceeds unity.",
    reading="'Moving average': the root mean square of the residuals in the window (for k < tau the terms before k = 0 "
    "are absent).",
    hypotheses=(h_tau,),
    checks=[
        Given(R_637, {"tau": 10, "r": 1}, "tau = 10, residuals 1 on the window"),
        Fuzzed(R_637, TAU_IN, shrink_steps=10),
    ],
)
def check_6_37(ctx: Any) -> Any:
    """(6.37): E_tau as a moving average.

    Statement
    ---------
    As printed.

    Checks
    ------
    E_tau on a window of equal residuals, exactly.

    Trust
    -----
    exact rational arithmetic

    Notes
    -----
    The sum has tau + 1 terms (i = k - tau..k) and is divided by tau: E_tau = sqrt((tau + 1)/tau) times the root mean square (4.9% high at tau = 10), so forgetting activates at a root-mean-square residual of sqrt(tau/(tau + 1)), not unity. (4.29) prints the same formula. The scenario implements (6.37) as printed.
    """


@claim(
    "ch6.example.6-37.corrected",
    **SEC,
    label="(6.37)",
    equations=("(6.37)",),
    kind="example",
    form="identity",
    statement="Corrected: E_tau = ((1/tau) sum_{i=k-tau+1}^k ||y_i - phi_i theta_i||^2)^{1/2}, the root mean square of the "
    "last tau residuals.",
    corrects="ch6.example.6-37",
    hypotheses=(h_tau,),
    checks=[Fuzzed(R_637C, TAU_IN)],
)
def check_6_37_corrected(ctx: Any) -> Any:
    """(6.37) with tau terms.

    Statement
    ---------
    As stated.

    Checks
    ------
    Exact, fuzzed.

    Trust
    -----
    exact rational arithmetic
    """


_ = W

"""Section 6.6: the model (6.33), the input (6.34)-(6.35), the forgetting law (6.36)-(6.37) and the
parameter sets of Figure 6.1, against the displays and the hypotheses of the results they invoke.

(6.33) is compared coefficient by coefficient, at the precision printed, with the zero-order-hold
discretisation of the mass-spring-damper (Arb matrix exponential,
:func:`theorems.thesis.ch6._msd.zoh`); the inputs are evaluated with Arb (``sin`` of exact
rationals); the parameters are decided exactly.

Section 6.6 and Figure 6.1: the behaviours the text describes, measured by simulation over seeds.

The runs are those of the scenario ``sec6.6`` (:mod:`estimators.scenarios`: (6.33)-(6.35), sensor noise
sigma = 0.025, theta_0 = 0, P_0 = I, tau = 10, eps = 0.1 -- the thesis gives neither of the last four),
made, shared and decided over seeds by :mod:`theorems.engine.simulation` (8 seeds quick, 32
standard, 64 deep; the input is deterministic, so the seeds are noise realisations).  The readings:

* **reconverges more quickly** -- fewer steps to reconverge after the change under the scenarios'
  criterion (:class:`estimators.systems.ReconvergenceCriterion`: relative error <= 5 % for 10
  consecutive estimates), than both RLS-CRF and RLS-VDF; the steps under a 10 % threshold are reported
  beside the verdict (not deciding it);
* **begins to diverge** -- over the loss of persistency the largest eigenvalue of P_k exceeds that of
  P_0 = I (the prior uncertainty) and keeps growing at the open-loop rate of unexcited directions;
* **remain bounded** -- once the change at k = 200 is absorbed (from k = 300) the largest eigenvalue of
  P_k does not grow: its mean log-growth rate over k = 300..1000 is below a tenth of CRF's open-loop
  rate ln(1/lambda), the rate at which an unexcited covariance diverges;
* **Corollary 2 applies** -- the specialisations of section 6.5 are of Corollary 2, which assumes R_k
  nonsingular: every R_k of the VDF/VRDF runs is nonsingular at the estimator's rank tolerance;
* **beta_k increases when the parameters change** -- (6.36) activates (beta_k > 1) within 2 tau steps of
  each change and of the start, and stays 1 elsewhere (the noise alone never activates it).
"""

from __future__ import annotations

import functools
import math
from collections.abc import Mapping
from fractions import Fraction
from typing import Any

import flint
import numpy as np
import sympy as sp
from hypothesis import strategies as st

from oracles.exact_strategies import interval
from oracles.numerics.exact import to_fmpq
from theorems.engine import simulation as bh
from theorems.engine.claims import Measure, Relation, claim, hypothesis, table
from theorems.engine.sources import Computed, Fuzzed, Given, printed_relation
from theorems.thesis.ch6._msd import zoh
from theorems.thesis.common.reconvergence import (
    CRIT,
    SEEDS_TEXT,
    ScenarioRuns,
    criterion_of,
    segments_of,
    std_inputs,
    steps_of,
)
from theorems.thesis.common.sym import sympy_zero

# ---- from parameters.py -----------------------------------------------------------------------------------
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


claim(
    "ch6.example.model-6-33", **SEC, label="(6.33)", equations=("(6.33)",), kind="example", form="number",
    statement=MODEL,
    reading="m x'' + b x' + k x = u with u the force and x the position; 'sampled' is the zero-order hold, T = 1 s; each "
    "coefficient at the precision printed.",
    checks=[*Given.each(_rels(False), instance=False)],
    title="(6.33) as the ZOH discretisation of the mass-spring-damper.",
    notes="""ZOH by the Arb matrix exponential (certified), each of the 12 coefficients within half a unit of its last printed digit.

    As in (4.27), the denominators match and the numerators are m = 5 times those of 1/(m s^2 + b s + k): the third system too is the ZOH of x'' + (b/m) x' + (k/m) x = u (ch6.example.model-6-33.corrected).""",
)


claim(
    "ch6.example.model-6-33.corrected", **SEC, label="(6.33)", equations=("(6.33)",), kind="example", form="number",
    statement="Corrected: (6.33) is the ZOH discretisation (T = 1 s) of x'' + (b/m) x' + (k/m) x = u (input force per unit "
    "mass), m = 5, with (k, b) = (1, 1), (10, 0.01), (0.1, 10).",
    corrects="ch6.example.model-6-33", checks=[*Given.each(_rels(True), instance=False)],
    title="(6.33) with the input per unit mass.", notes="The 12 coefficients at the printed precision, Arb.",
)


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


claim(
    "ch6.example.change-times", **SEC, label="(6.33)", equations=("(6.33)",), kind="example", form="equality",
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
    title="Section 6.6: the change times of the text against (6.33).",
    notes="""The first sample of each new system, as the text and as (6.33) print it.

    (6.33) keeps G_2 at k = 1200; the text changes the parameters at 1200 samples. One sample, immaterial to the behaviour; the scenario follows (6.33) (first sample of G_3 at k = 1201).""",
)


# ---- the input (6.34)-(6.35) ---------------------------------------------------------------------------------------
W = sp.Rational(1, 100)


def _sin(k: int, w: Fraction) -> flint.arb:
    return (flint.arb(to_fmpq(w)) * k).sin()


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


def check_input_not_pe(ctx: Any) -> Any:
    """sympy: sin(w k) - 2 cos(w) sin(w (k - 1)) + sin(w (k - 2)) = 0 identically (a proof); Arb on fuzzed k (consistent)."""
    kk, w = sp.symbols("k w", real=True)
    yield sympy_zero(
        R_REC.name,
        "sin(w k) - 2 cos(w) sin(w (k - 1)) + sin(w (k - 2))",
        sp.sin(w * kk) - 2 * sp.cos(w) * sp.sin(w * (kk - 1)) + sp.sin(w * (kk - 2)),
        simplifier=lambda e: sp.simplify(sp.expand_trig(e)),
    )


claim(
    "ch6.example.input-not-pe", **SEC, label="(6.34)", equations=("(6.34)", "(6.35)"), kind="example",
    form="identity", statement="Note that, for all 100 < k < 1000, (6.34) is not persistently exciting.",
    reading="The input u_k = sin(0.01 k) of (6.34) on that interval satisfies a linear recurrence of order 2, so it is "
    "not persistently exciting of any order >= 3, in particular not of the order n = 4 the regressor phi_k = [-y_{k-1}, "
    "-y_{k-2}, u_{k-1}, u_{k-2}] needs.",
    hypotheses=(h_k,),
    checks=[
        Fuzzed(
            R_REC,
            st.fixed_dictionaries({"k": st.integers(102, 1000).map(Fraction)}),
            examples=lambda c: c.budget.scaled(10, 60, 300),
        ), Computed(check_input_not_pe, trust="sympy trigonometric simplification; Arb balls")],
    title="(6.34) loses persistency: a sinusoid satisfies an order-2 recurrence.",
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


claim(
    "ch6.example.input-pe", **SEC, label="Figure 6.1", equations=("(6.34)", "(6.35)"), kind="example",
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
    title="Figure 6.1: the input (6.35) is persistently exciting outside the loss.",
    notes="""As printed (the figure's caption).

    The smallest LDL^T pivot of the lagged-input Gram matrix over fuzzed windows, Arb.""",
)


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


claim(
    "ch6.example.params-crf-vdf", **SEC, label="Figure 6.1", equations=("(6.29)", "(6.30)"), kind="example",
    form="parameters",
    statement="Figure 6.1 shows the performance of RLS-CRF and RLS-VDF, both with lambda = 0.99.",
    about=("ch6.spec.vdf-definition", "ch6.cor2.crf", "ch6.thm7.theorem"),
    checks=[Given(R_LAM, {"lam": Fraction(99, 100)}, "lambda = 0.99", instance=False)],
    title="Section 6.6: lambda = 0.99 against the hypotheses of VDF, CRF and Theorem 7.",
    notes="lambda in (0, 1) and lambda^{-1/2} > 0, certified.",
)


def _beta636(E: Fraction, eta: Fraction, gamma: Fraction) -> Fraction:
    """(6.36): 1 + eta sat_gamma(E) if E > 1, else 1 (E = E_tau >= 0, sat_gamma the unit-slope saturation)."""
    return 1 + eta * min(max(E, -gamma), gamma) if E > 1 else Fraction(1)


def _rel_636(b: Any, inputs: Mapping[str, Any]) -> Measure:
    E, eta, gamma = (Fraction(inputs[k]) for k in ("E", "eta", "gamma"))
    be = _beta636(E, eta, gamma)
    m = min(be - 1, 1 + eta * gamma - be)
    return Measure(
        margin=to_fmpq(m),
        test=">=0",
        quantities={"beta_k": to_fmpq(be)},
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


claim(
    "ch6.example.params-vrdf", **SEC, label="(6.36)", equations=("(6.31)", "(6.36)"), kind="example",
    form="parameters",
    statement="... and RLS-VRDF with beta_k given by (6.36) with gamma = eta = 1, where eta and gamma are positive numbers, "
    "sat_gamma is the unit-slope saturation function with saturation level gamma, tau is a positive integer.",
    about=("ch6.spec.vrdf-definition", "ch6.thm7.theorem"), hypotheses=(h_636,),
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
    title="Section 6.6: (6.36) with eta = gamma = 1 against the hypotheses it feeds.",
    notes="""beta_k in [1, 2] for every E_tau >= 0 (E_tau = 1 and the saturation included), exactly.

    tau is not given for section 6.6 (the scenario uses tau = 10, section 4.7's value), nor is eps of (6.31) ('larger than the noise-to-signal ratio'; the scenario uses 0.1).""",
)


def _rel_637(corrected: bool):
    def fn(b: Any, inputs: Mapping[str, Any]) -> Measure:
        tau, r = int(inputs["tau"]), Fraction(inputs["r"])
        terms = tau if corrected else tau + 1  # i = k - tau + 1..k, or k - tau..k as printed
        E2 = Fraction(terms) * r * r / tau  # every residual of the window of size r
        d = E2 - r * r
        return Measure(
            margin=to_fmpq(d),
            test="==0",
            quantities={
                "E_tau^2": to_fmpq(E2),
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


claim(
    "ch6.example.6-37", **SEC, label="(6.37)", equations=("(6.37)",), kind="example", form="identity",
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
    title="(6.37): E_tau as a moving average.",
    notes="""E_tau on a window of equal residuals, exactly.

    The sum has tau + 1 terms (i = k - tau..k) and is divided by tau: E_tau = sqrt((tau + 1)/tau) times the root mean square (4.9% high at tau = 10), so forgetting activates at a root-mean-square residual of sqrt(tau/(tau + 1)), not unity. (4.29) prints the same formula. The scenario implements (6.37) as printed.""",
)


claim(
    "ch6.example.6-37.corrected", **SEC, label="(6.37)", equations=("(6.37)",), kind="example", form="identity",
    statement="Corrected: E_tau = ((1/tau) sum_{i=k-tau+1}^k ||y_i - phi_i theta_i||^2)^{1/2}, the root mean square of the "
    "last tau residuals.",
    corrects="ch6.example.6-37", hypotheses=(h_tau,), checks=[Fuzzed(R_637C, TAU_IN)],
    title="(6.37) with tau terms.",
)


_ = W


# ---- from simulation.py -----------------------------------------------------------------------------------
FIG = {**SEC, "label": "Figure 6.1"}
NAME = "sec6.6"
LAMBDA = 0.99
LOSS = (100, 1000)  # (6.34): the input is sin(0.01 k) for 100 <= k <= 1000 (data index j = k)


def _steps(run: bh.SimRun, crit: Any, seg: int) -> np.ndarray:
    return np.array([steps_of(s[seg], run.horizon + 1) for s in segments_of(run, crit)], dtype=float)


def _faster(seg: int):
    def per_seed(runs: Mapping[str, bh.SimRun], inputs: Mapping[str, Any]) -> tuple[np.ndarray, dict[str, Any]]:
        crit = criterion_of(inputs)
        from estimators.systems import ReconvergenceCriterion

        loose = ReconvergenceCriterion(threshold=0.1, hold=int(inputs["hold"]))
        st = {k: _steps(r, crit, seg) for k, r in runs.items()}
        lo = {k: _steps(r, loose, seg) for k, r in runs.items()}
        margin = np.minimum(st["crf"], st["vdf"]) - st["vrdf"]
        q = {f"{k}: steps to reconverge": [int(v) for v in s] for k, s in st.items()}
        q.update({f"{k}: with a 10% threshold (not the verdict)": [int(v) for v in s] for k, s in lo.items()})
        return margin, q

    return per_seed


FASTER = {
    seg: bh.seed_relation(
        f"vrdf-reconverges-faster-after-change-{seg}",
        f"sec6.6: after the change at k = {(200, 1201)[seg - 1]}, RLS-VRDF reconverges in fewer steps than both RLS-CRF and "
        "RLS-VDF (5% criterion)",
        NAME,
        ("crf", "vdf", "vrdf"),
        _faster(seg),
    )
    for seg in (1, 2)
}


def _faster_statement(seg: int) -> str:
    k = (200, 1201)[seg - 1]
    during = " (during the loss of persistency)" if seg == 1 else " (persistent input)"
    return (
        "Note that, after both parameter changes, RLS-VRDF reconverges to the modified parameters more quickly "
        f"than RLS-CRF and RLS-VDF -- the change at k = {k}{during}."
    )


# the two parameter changes of Figure 6.1: claims that differ only in the change, one table
table(
    ("id", "statement", "checks"),
    [
        ("ch6.example.sim.vrdf-faster-change-1", _faster_statement(1), [ScenarioRuns(((FASTER[1], std_inputs(NAME)),))]),
        ("ch6.example.sim.vrdf-faster-change-2", _faster_statement(2), [ScenarioRuns(((FASTER[2], std_inputs(NAME)),))]),
    ],
    **FIG, equations=("(6.23)", "(6.24)", "(6.29)", "(6.32)", "(6.33)", "(6.36)"), kind="example", form="behaviour",
    reading="'Reconverges': the scenarios' criterion (relative error <= 5% for 10 consecutive estimates, steps counted "
    "from the change); 'more quickly than RLS-CRF and RLS-VDF': fewer steps than each, per seed; scenario sec6.6 "
    "(theta_0 = 0, P_0 = I, tau = 10, eps = 0.1: not given by the thesis). " + SEEDS_TEXT,
    title="Figure 6.1: RLS-VRDF reconverges after a change more quickly than RLS-CRF and RLS-VDF.",
    notes="Simulation over seeds: the steps to reconverge of each estimator after the change, per seed; the steps "
    "under a 10% threshold reported.",
)


def _crf_diverges(runs: Mapping[str, bh.SimRun], inputs: Mapping[str, Any]) -> tuple[np.ndarray, dict[str, Any]]:
    r = runs["crf"]
    a, b = LOSS
    p0 = float(np.max(np.linalg.eigvalsh(r.P0)))
    end = r.eig_max[b]
    rate = (np.log(r.eig_max[b]) - np.log(r.eig_max[300])) / (b - 300)
    return np.minimum(np.log10(end / p0), rate / math.log(1 / LAMBDA) - 0.5), {
        "lambda_max(P_0)": p0,
        "lambda_max(P_k) at k = 100, per seed": [float(f"{v:.4g}") for v in r.eig_max[a]],
        "lambda_max(P_k) at k = 1000, per seed": [float(f"{v:.4g}") for v in end],
        "mean log-growth rate over 300..1000": [float(f"{v:.3g}") for v in rate],
        "ln(1/lambda)": math.log(1 / LAMBDA),
    }


def _bounded(runs: Mapping[str, bh.SimRun], inputs: Mapping[str, Any]) -> tuple[np.ndarray, dict[str, Any]]:
    m, q = None, {}
    b = LOSS[1]
    for key in ("vdf", "vrdf"):
        r = runs[key]
        rate = (np.log(r.eig_max[b]) - np.log(r.eig_max[300])) / (b - 300)
        mk = 0.1 * math.log(1 / LAMBDA) - rate
        m = mk if m is None else np.minimum(m, mk)
        q[f"{key}: mean log-growth rate of lambda_max(P_k), 300..1000"] = [float(f"{v:.3g}") for v in rate]
        q[f"{key}: largest lambda_max(P_k), 100..1000"] = float(np.max(r.eig_max[LOSS[0] : b + 1]))
    q["a tenth of ln(1/lambda)"] = 0.1 * math.log(1 / LAMBDA)
    return m, q


CRF_DIV = bh.seed_relation(
    "crf-covariance-diverges",
    "sec6.6: over the loss of persistency (100 <= k <= 1000) lambda_max(P_k) of RLS-CRF exceeds lambda_max(P_0) = 1 and "
    "grows at least at half the open-loop rate ln(1/lambda) over 300..1000",
    NAME,
    ("crf",),
    _crf_diverges,
)
BOUNDED = bh.seed_relation(
    "vdf-vrdf-covariance-bounded",
    "sec6.6: over 300..1000 (the loss of persistency, after the change at 200) the mean log-growth rate of lambda_max(P_k) "
    "of RLS-VDF and RLS-VRDF is below a tenth of ln(1/lambda)",
    NAME,
    ("vdf", "vrdf"),
    _bounded,
)


claim(
    "ch6.example.sim.crf-diverges", **FIG, equations=("(6.23)", "(6.24)", "(6.34)"), kind="example",
    form="behaviour",
    statement="During the loss of persistency between k = 100 and k = 1000 samples, the covariance of RLS-CRF begins to "
    "diverge ...",
    reading="'Begins to diverge': lambda_max(P_k) at k = 1000 exceeds that of P_0 = I (the margin is log10 of the ratio) "
    "and grows over 300..1000 at least at half the rate ln(1/lambda) of an unexcited direction. " + SEEDS_TEXT,
    checks=[ScenarioRuns(((CRF_DIV, std_inputs(NAME)),))],
    title="Figure 6.1: the RLS-CRF covariance during the loss of persistency.",
)


claim(
    "ch6.example.sim.vdf-vrdf-bounded", **FIG,
    equations=("(6.23)", "(6.24)", "(6.29)", "(6.30)", "(6.31)", "(6.32)", "(6.34)"), kind="example",
    form="behaviour", statement="... while the covariances of RLS-VDF and RLS-VRDF remain bounded.",
    reading="'Remain bounded' (against CRF's divergence): from k = 300 (after the change at 200, where VRDF forgets on "
    "purpose) to k = 1000 the mean log-growth rate of lambda_max(P_k) is below a tenth of ln(1/lambda). " + SEEDS_TEXT,
    about=("ch6.spec.vdf-unity",), checks=[ScenarioRuns(((BOUNDED, std_inputs(NAME)),))],
    title="Figure 6.1: the RLS-VDF and RLS-VRDF covariances during the loss of persistency.",
    notes="The runs start from P_0 = I: at the first excited steps the VDF/VRDF rule meets a repeated eigenvalue with mixed excitation, where (6.29)-(6.32) depend on the eigenbasis (ch6.spec.vdf-definition); the float runs use numpy's.",
)


# ---- runs with the estimators' extras (rank of R_k, beta_k) ---------------------------------------------------------
@functools.lru_cache(maxsize=4)
def _extras(key: str, seeds: tuple[int, ...], horizon: int) -> dict[str, np.ndarray]:
    import estimators as E
    from estimators.scenarios import scenario

    sc = scenario(NAME)
    cfg = bh.config(NAME, key)
    ds = [sc.generate(seed=s, horizon=horizon) for s in seeds]
    phis = np.stack([d.phis for d in ds], axis=1)
    ys = np.stack([d.ys for d in ds], axis=1)
    B, n = len(seeds), sc.n
    est = cfg(np.broadcast_to(sc.theta0, (B, n)).copy(), np.broadcast_to(sc.P0, (B, n, n)).copy())
    tr = E.run(est, phis, ys, record_P=False)
    out = {"rank_R": np.asarray(tr.extras["rank_R"]).reshape(horizon, B)}
    if "beta" in tr.extras:
        out["beta"] = np.asarray(tr.extras["beta"]).reshape(horizon, B)
    return out


def _cor2(runs: Mapping[str, bh.SimRun], inputs: Mapping[str, Any]) -> tuple[np.ndarray, dict[str, Any]]:
    seeds, K = tuple(int(s) for s in inputs["seeds"]), int(inputs["horizon"])
    m, q = None, {}
    for key in ("vdf", "vrdf"):
        rk = _extras(key, seeds, K)["rank_R"]
        n = runs[key].P0.shape[0]
        mk = np.min(rk, axis=0) - n + 0.5  # > 0 iff R_k has full rank at every step
        m = mk if m is None else np.minimum(m, mk)
        q[f"{key}: steps with a singular R_k, per seed"] = [int(v) for v in np.sum(rk < n, axis=0)]
    return m, q


COR2 = bh.seed_relation(
    "r-nonsingular",
    "sec6.6: every R_k of the RLS-VDF and RLS-VRDF runs is nonsingular (rank decided by estimators.MatrixForgetting at its "
    "rank tolerance)",
    NAME,
    ("vdf", "vrdf"),
    _cor2,
)


claim(
    "ch6.example.sim.corollary2-applies", **FIG, equations=("(6.14)", "(6.23)", "(6.24)"), kind="example",
    form="behaviour",
    statement="Note that the nonsingular matrix B_k in (6.19), (6.23), (6.24) can be chosen arbitrarily. In particular, "
    "the following specializations of Corollary 2 choose B_k ... (Corollary 2: assume that R_k is nonsingular) -- on the "
    "runs of Figure 6.1.",
    reading="The specialisations minimise (6.1) only where Corollary 2's hypothesis holds: R_k nonsingular at every step "
    "of the example's runs. " + SEEDS_TEXT,
    about=("ch6.cor2.theorem",), checks=[ScenarioRuns(((COR2, std_inputs(NAME)),))],
    title="Section 6.6: R_k stays nonsingular along the VDF and VRDF runs, so they minimise (6.1).",
    notes="The rank of R_k tracked by the fast MatrixForgetting (Theorem 7 form) on every step, every seed.",
)


def _beta(runs: Mapping[str, bh.SimRun], inputs: Mapping[str, Any]) -> tuple[np.ndarray, dict[str, Any]]:
    seeds, K = tuple(int(s) for s in inputs["seeds"]), int(inputs["horizon"])
    be = _extras("vrdf", seeds, K)["beta"]
    tau = 10
    starts = [0, *runs["vrdf"].changes]
    near = np.zeros(K, dtype=bool)
    m = None
    for s in starts:
        near[s : s + 2 * tau + 1] = True
        act = np.max(be[s : s + 2 * tau + 1], axis=0) - 1.0  # > 0: activated near the change
        m = act if m is None else np.minimum(m, act)
    far = be[~near]
    quiet = -np.max(far - 1.0, axis=0) if far.size else np.zeros(len(seeds))  # 0 when beta = 1 away from the changes
    off = np.sum(far > 1.0, axis=0)
    m = np.minimum(m, np.where(off == 0, 1.0, -off.astype(float)))
    return m, {
        "largest beta_k within 2 tau of each change": [float(f"{np.max(be[s : s + 2 * tau + 1]):.4g}") for s in starts],
        "steps with beta_k > 1 away from the changes, per seed": [int(v) for v in off],
        "largest beta_k - 1 away from the changes": float(-np.min(quiet)) if quiet.size else 0.0,
    }


BETA = bh.seed_relation(
    "beta-activates-at-changes",
    "sec6.6: beta_k of (6.36) exceeds 1 within 2 tau = 20 steps of the start and of each change, and equals 1 at every "
    "other step",
    NAME,
    ("vrdf",),
    _beta,
)


claim(
    "ch6.example.sim.beta-at-changes", **FIG, equations=("(6.36)", "(6.37)"), kind="example", form="behaviour",
    statement="The forgetting factor produced by (6.36) increases when output measurements differ significantly from the "
    "predicted output, which occurs when the parameters change. To reduce sensitivity to noise, ... forgetting is only "
    "activated when the average output error exceeds unity.",
    reading="beta_k > 1 within 2 tau steps of the start (theta_0 = 0 predicts badly) and of each change, and beta_k = 1 at "
    "every other step (the noise, sigma = 0.025, never activates it). " + SEEDS_TEXT,
    checks=[ScenarioRuns(((BETA, std_inputs(NAME)),))],
    title="Section 6.6: the forgetting law (6.36) acts at the changes only.",
    notes="The rates beta_k reported by the VRDF runs, every seed.",
)


_ = CRIT

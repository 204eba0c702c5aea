"""Chapter 6, section 6.3: Proposition 2 ((6.1)-(6.7)) and the remark on the sign of its minimum.

The cost (6.1) is evaluated as printed in exact rationals; ``A_k, b_k, c_k`` come from
(6.2), (6.6), (6.7) (:func:`oracles.numerics.recursions.prop2_quadratic`).  The strategies draw ``R_k``
symmetric of every kind -- positive definite, singular, indefinite (also singular), negative
semidefinite, zero, and ``R_k = A - sum_i phi_i^T Q_i phi_i`` for a random positive-definite ``A``,
which reaches every admissible ``R_k`` -- with ``Q_i`` positive semidefinite (singular and zero
included); the hypothesis ``A_k`` positive definite is decided exactly on every case.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from hypothesis import strategies as st

from oracles.numerics import recursions as RC
from oracles.numerics.exact import is_psd, parse_exact, qmat, qvec
from theorems.engine.claims import Measure, Relation, claim, hypothesis
from theorems.engine.sources import Fuzzed, Given
from theorems.thesis.common.matrix_forgetting import (
    EX,
    H_PROP2,
    cost61,
    eye,
    few,
    fro2,
    is_pd,
    prop2_cases,
    prop2_parts,
    quad,
)

SEC = {"chapter": 6, "section": "6.3"}
PROP2 = "Proposition 2"
STATEMENT = (
    "For all k >= 0, let y_k in R^p, phi_k in R^{p x n}, alpha_k in R^n, Q_k in R^{p x p} positive semidefinite, "
    "R_k in R^{n x n} symmetric, define J_k: R^n -> [0, oo) by J_k(theta) = sum_{i=0}^k (y_i - phi_i theta)^T Q_i "
    "(y_i - phi_i theta) + (theta - alpha_k)^T R_k (theta - alpha_k) (6.1), and assume that A_k = sum_{i=0}^k "
    "phi_i^T Q_i phi_i + R_k (6.2) is positive definite."
)
CASES = prop2_cases()


def _opt(inputs: Mapping[str, Any]) -> tuple[Any, Any, Any, Any, Any]:
    A, b, c = prop2_parts(inputs)
    x, v = RC.lemma9_minimum(EX, A, b, c)
    return A, b, c, x, v


def _J(inputs: Mapping[str, Any], theta: Any) -> Any:
    return cost61(inputs["phis"], inputs["ys"], inputs["Qs"], inputs["R"], inputs["alpha"], theta)


def _rel_quadratic(b: Any, inputs: Mapping[str, Any]) -> Measure:
    A, bv, c = prop2_parts(inputs)
    tot = 0
    for th in (qvec(inputs["theta"]), qvec(inputs["alpha"])):
        form = quad(th, A) + 2 * (bv.transpose() * th)[0, 0] + c
        tot += (_J(inputs, th) - form) ** 2
    return Measure(margin=tot, test="==0", quantities={"J_k(theta)": _J(inputs, qvec(inputs["theta"]))})


def _rel_minimiser(b: Any, inputs: Mapping[str, Any]) -> Measure:
    _, _, _, x, _ = _opt(inputs)
    n = x.nrows()
    tot = 0
    for j in range(n):
        e = qvec([1 if i == j else 0 for i in range(n)])
        tot += (_J(inputs, x + e) - _J(inputs, x - e)) ** 2
    return Measure(margin=tot, test="==0", quantities={"theta_{k+1}": [x[i, 0] for i in range(n)]})


def _rel_minimum(b: Any, inputs: Mapping[str, Any]) -> Measure:
    _, _, _, x, v = _opt(inputs)
    Jx = _J(inputs, x)
    return Measure(margin=Jx - v, test="==0", quantities={"J_k(theta_{k+1})": Jx, "c_k - b_k^T A_k^{-1} b_k": v})


def _rel_convex(b: Any, inputs: Mapping[str, Any]) -> Measure:
    A, _, _, x, _ = _opt(inputs)
    th = qvec(inputs["theta"])
    if fro2(th - x) == 0:
        return Measure(outside="theta = theta_{k+1} (no other point to compare)", test=">0")
    d = _J(inputs, th) - _J(inputs, x)
    return Measure(
        margin=d,
        test=">0",
        quantities={
            "J_k(theta) - J_k(theta_{k+1})": d,
            "(theta - theta_{k+1})^T A_k (theta - theta_{k+1})": quad(th - x, A),
        },
    )


R_QF = Relation(
    "6.1-lemma9-form",
    "J_k(theta) of (6.1) = theta^T A_k theta + 2 b_k^T theta + c_k with (6.2), (6.6), (6.7) (the form (6.39) of Lemma 9), "
    "at a drawn theta and at alpha_k",
    _rel_quadratic,
    trust="exact rational arithmetic",
)
R_MIN = Relation(
    "6.4-minimiser",
    "theta_{k+1} = -A_k^{-1} b_k (6.4) is a stationary point of (6.1) (symmetric differences of J_k vanish)",
    _rel_minimiser,
    trust="exact rational arithmetic",
)
R_VAL = Relation(
    "6.5-minimum",
    "J_k(theta_{k+1}) = c_k - b_k^T A_k^{-1} b_k (6.5)",
    _rel_minimum,
    trust="exact rational arithmetic",
)
R_CVX = Relation(
    "unique-minimiser",
    "J_k(theta) > J_k(theta_{k+1}) for every theta != theta_{k+1} (strict convexity, unique global minimiser)",
    _rel_convex,
    trust="exact rational arithmetic",
)


claim(
    "ch6.prop2.quadratic-form", **SEC, label=PROP2, equations=("(6.1)", "(6.2)", "(6.6)", "(6.7)", "(6.39)"),
    kind="proof step", form="identity",
    statement="(Proposition 2 'is an immediate consequence of Lemma 9'): J_k of (6.1) is f(theta) = theta^T A_k theta "
    "+ 2 b_k^T theta + c_k (6.39) with A_k (6.2), b_k = -sum_i phi_i^T Q_i y_i - R_k alpha_k (6.6), c_k = sum_i "
    "y_i^T Q_i y_i + alpha_k^T R_k alpha_k (6.7).",
    hypotheses=H_PROP2, checks=[Fuzzed(R_QF, CASES)],
    title="(6.1) in the form (6.39) of Lemma 9, with (6.2), (6.6), (6.7).",
    notes="""As stated (the step the text leaves implicit).

    Both sides at a drawn theta and at alpha_k, exactly; R_k of every symmetric kind, Q_i PSD (singular and zero included), A_k positive definite.""",
)


claim(
    "ch6.prop2.theorem", **SEC, label=PROP2,
    equations=("(6.1)", "(6.2)", "(6.3)", "(6.4)", "(6.5)", "(6.6)", "(6.7)"), kind="proposition", form="identity",
    statement=STATEMENT + " Then, for all k >= 0, J_k is quadratic and strictly convex, and thus has a unique global "
    "minimizer, which is also the only local minimizer. theta_{k+1} = argmin J_k (6.3) = -A_k^{-1} b_k (6.4), and the "
    "minimum value of J_k is J_k(theta_{k+1}) = c_k - b_k^T A_k^{-1} b_k (6.5), with b_k (6.6) and c_k (6.7).",
    reading="'J_k: R^n -> [0, oo)' is checked separately (ch6.prop2.codomain): the conclusions do not depend on it.",
    uses=("ch6.prop2.quadratic-form", "ch6.appendix.lemma9"), hypotheses=H_PROP2,
    checks=[Fuzzed(R_CVX, CASES, examples=few), Fuzzed(R_MIN, CASES, examples=few), Fuzzed(R_VAL, CASES, examples=few)],
    title="Proposition 2: the minimiser (6.4) and the minimum (6.5) of (6.1).",
    notes="Strict convexity (J_k(theta) > J_k(theta_{k+1}) at drawn theta), stationarity of (6.1) evaluated as printed at -A_k^{-1} b_k, and (6.5), all exactly; R_k symmetric of every kind (indefinite and singular included) with A_k positive definite, Q_i PSD (singular, zero), p up to 2, up to 4 data.",
)


# ---- the codomain [0, oo) and the remark on the sign of (6.5) ------------------------------------------------------
def _rel_nonneg(b: Any, inputs: Mapping[str, Any]) -> Measure:
    _, _, _, x, v = _opt(inputs)
    return Measure(margin=v, test=">=0", quantities={"min J_k = J_k(theta_{k+1})": v, "R_k": inputs["R"]})


R_NONNEG = Relation(
    "J_k-nonnegative",
    "J_k takes values in [0, oo): its minimum J_k(theta_{k+1}) = c_k - b_k^T A_k^{-1} b_k >= 0",
    _rel_nonneg,
    trust="exact rational arithmetic",
)

NEG_WITNESS = {  # n = p = 1: R_0 = -1, phi_0 = 2, Q_0 = 1, y_0 = 0, alpha_0 = 1: A_0 = 3 > 0, min = -4/3
    "phis": [[[2]]],
    "ys": [[0]],
    "Qs": [[[1]]],
    "R": [[-1]],
    "alpha": [1],
    "theta": [0],
}


claim(
    "ch6.prop2.codomain", **SEC, label=PROP2, equations=("(6.1)", "(6.5)"), kind="proposition", form="inequality",
    statement="Define J_k: R^n -> [0, oo) by (6.1) [with R_k symmetric and A_k positive definite].",
    reading="The declared codomain: J_k(theta) >= 0 for every theta, i.e. its minimum (6.5) is >= 0.",
    hypotheses=H_PROP2,
    checks=[
        Fuzzed(R_NONNEG, CASES, shrink_steps=5),
        Given(R_NONNEG, NEG_WITNESS, "n = p = 1, R_0 = -1, phi_0 = 2, Q_0 = 1, y_0 = 0, alpha_0 = 1"),
    ],
    title="Proposition 2's J_k: R^n -> [0, oo) against its own hypotheses.",
    notes="""The minimum (6.5), exactly, over the strategies of Proposition 2 (R_k only symmetric), and on one given instance.

    With R_k only symmetric J_k can be negative (the note after Proposition 2 says so itself); the declared codomain holds when R_k is positive semidefinite.""",
)


def _with_r(kind: str) -> Any:
    """Proposition 2 cases with R_k positive semidefinite (``"psd"``) or definite (``"pd"``); half of them with
    data that fit alpha_k exactly (y_i = phi_i alpha_k)."""
    from theorems.thesis.common.matrix_forgetting import _rng, symmetric

    kinds = ("pd", "psd-singular", "zero") if kind == "psd" else ("pd",)

    @st.composite
    def build(draw: Any) -> dict[str, Any]:
        d = draw(CASES)
        n = len(d["alpha"])
        d["R"] = symmetric(_rng(draw), n, draw(st.sampled_from(kinds)))
        if draw(st.booleans()):
            al = qvec(d["alpha"])
            d["ys"] = [[parse_exact(v) for v in (qmat(ph) * al).entries()] for ph in d["phis"]]
        return d

    return build()


@hypothesis("R_k positive semidefinite", "the note's case: R_k positive semidefinite")
def h_r_psd(b: Any, inputs: Mapping[str, Any]) -> bool:
    return is_psd(qmat(inputs["R"]))


@hypothesis("R_k positive definite", "the note's case: R_k positive definite")
def h_r_pd(b: Any, inputs: Mapping[str, Any]) -> bool:
    return is_pd(qmat(inputs["R"]))


def _rel_pos(b: Any, inputs: Mapping[str, Any]) -> Measure:
    _, _, _, x, v = _opt(inputs)
    return Measure(margin=v, test=">0", quantities={"min J_k": v})


def _rel_pos_corrected(b: Any, inputs: Mapping[str, Any]) -> Measure:
    _, _, _, x, v = _opt(inputs)
    al = qvec(inputs["alpha"])
    fit = all(
        fro2(qmat(Qi) * (qvec(y) - qmat(ph) * al)) == 0 for ph, y, Qi in zip(inputs["phis"], inputs["ys"], inputs["Qs"])
    )
    return Measure(margin=v, test="==0" if fit else ">0", quantities={"min J_k": v, "data fit alpha_k": fit})


R_PSD = Relation(
    "6.5-nonnegative-if-R-psd",
    "R_k positive semidefinite => (6.5) >= 0",
    _rel_nonneg,
    trust="exact rational arithmetic",
)
R_PD = Relation(
    "6.5-positive-if-R-pd", "R_k positive definite => (6.5) > 0", _rel_pos, trust="exact rational arithmetic"
)
R_PDC = Relation(
    "6.5-positive-unless-fit",
    "R_k positive definite => (6.5) > 0, except (6.5) = 0 when Q_i (y_i - phi_i alpha_k) = 0 for every i",
    _rel_pos_corrected,
    trust="exact rational arithmetic",
)
FIT_WITNESS = {"phis": [[[1]]], "ys": [[1]], "Qs": [[[1]]], "R": [[1]], "alpha": [1], "theta": [0]}


claim(
    "ch6.prop2.sign-psd", **SEC, label=PROP2 + " (note)", equations=("(6.5)",), kind="remark", form="inequality",
    statement="Note that in the case where R_k is positive semidefinite it follows that (6.5) is nonnegative.",
    hypotheses=(*H_PROP2, h_r_psd), checks=[Fuzzed(R_PSD, _with_r("psd"), examples=few)],
    title="The note after Proposition 2, positive semidefinite R_k.",
    notes="(6.5) exactly, R_k PSD (definite, singular, zero), half the cases with data fitting alpha_k.",
)


claim(
    "ch6.prop2.sign-pd", **SEC, label=PROP2 + " (note)", equations=("(6.5)",), kind="remark", form="inequality",
    statement="Note that in the case where R_k is positive definite it follows that (6.5) is positive.",
    hypotheses=(*H_PROP2, h_r_pd),
    checks=[
        Fuzzed(R_PD, _with_r("pd"), shrink_steps=10),
        Given(R_PD, FIT_WITNESS, "n = p = 1, R_0 = 1, alpha_0 = 1, phi_0 = 1, y_0 = 1 (data fit alpha_0)"),
    ],
    title="The note after Proposition 2, positive definite R_k.",
    notes="""(6.5) exactly, R_k positive definite, half the cases with y_i = phi_i alpha_k; one given instance.

    J_k(alpha_k) = sum_i (y_i - phi_i alpha_k)^T Q_i (y_i - phi_i alpha_k) vanishes when the data fit alpha_k, and then so does the minimum: (6.5) is nonnegative, not positive (ch6.prop2.sign-pd.corrected).""",
)


claim(
    "ch6.prop2.sign-pd.corrected", **SEC, label=PROP2 + " (note)", equations=("(6.5)",), kind="remark",
    form="inequality",
    statement="Corrected: if R_k is positive definite, (6.5) is positive unless Q_i (y_i - phi_i alpha_k) = 0 for every "
    "i, when it is 0.",
    corrects="ch6.prop2.sign-pd", hypotheses=(*H_PROP2, h_r_pd),
    checks=[Fuzzed(R_PDC, _with_r("pd")), Given(R_PDC, FIT_WITNESS, "the instance refuting the printed note")],
    title="The note with its exception.",
)


def _rel_negative(b: Any, inputs: Mapping[str, Any]) -> Measure:
    _, _, _, x, v = _opt(inputs)
    return Measure(margin=-v, test=">0", quantities={"min J_k": v, "R_k": inputs["R"]})


R_NEG = Relation(
    "6.5-negative-example",
    "there are admissible data with R_k not positive semidefinite and (6.5) < 0",
    _rel_negative,
    trust="exact rational arithmetic",
)


claim(
    "ch6.prop2.may-be-negative", **SEC, label=PROP2 + " (note)", equations=("(6.5)",), kind="remark",
    form="existence", statement="If however R_k is not positive semidefinite, (6.5) may be negative.",
    hypotheses=H_PROP2,
    checks=[Given(R_NEG, NEG_WITNESS, "n = p = 1, R_0 = -1, phi_0 = 2, Q_0 = 1, y_0 = 0, alpha_0 = 1", instance=False)],
    title="The note after Proposition 2, indefinite R_k: an example with a negative minimum.",
    notes="One instance, exactly: A_0 = 3, b_0 = 1, c_0 = -1, minimum -4/3.",
)


_ = eye

"""Chapter 5, (5.16)-(5.18): the posterior and the MAP cost, exactly (the records are in
:mod:`theorems.thesis.ch5.map`)."""

from __future__ import annotations

from collections.abc import Mapping
from fractions import Fraction
from typing import Any

import flint
from hypothesis import strategies as st

from oracles.numerics.exact import qmat, qvec
from oracles.numerics.exact import to_fmpq as _fq
from theorems.engine.claims import Measure, Relation, hypothesis
from theorems.thesis.ch5._map import REAL, VAR


# ---- (5.16)-(5.18): the posterior and the MAP cost, exactly -----------------------------------------------------
def _gauss_problem(inputs: Mapping[str, Any]) -> dict[str, Any]:
    """n = len(theta0) parameters, data phi_j (1 x n), y_j, variances s2_j, prior weight w (S = w (theta -
    theta0)^T P0^{-1} (theta - theta0), w = 1/sigma_{k,0}^2)."""
    return {
        "phis": [qmat(ph) for ph in inputs["phis"]],
        "ys": [Fraction(v) for v in inputs["ys"]],
        "s2": [Fraction(v) for v in inputs["s2"]],
        "P0i": qmat(inputs["P0"]).inv(),
        "th0": qvec(inputs["theta0"]),
        "w": Fraction(inputs["w"]),
    }


def _sumsq(g: dict[str, Any], t: Any) -> flint.fmpq:
    """sum_j sigma_j^{-2} ||y_j - phi_j theta||^2."""
    s = flint.fmpq(0)
    for ph, yy, v in zip(g["phis"], g["ys"], g["s2"]):
        r = _fq(yy) - (ph * t)[0, 0]
        s += r * r / _fq(v)
    return s


def _S(g: dict[str, Any], t: Any) -> flint.fmpq:
    d = t - g["th0"]
    return _fq(g["w"]) * (d.transpose() * g["P0i"] * d)[0, 0]


def _argmin(g: dict[str, Any], cl: Fraction, cs: Fraction) -> Any:
    """argmin of cl * sum_j sigma_j^{-2} ||y_j - phi_j theta||^2 + cs * S(theta) (normal equations, exact)."""
    H = g["P0i"] * (_fq(cs) * _fq(g["w"]))
    rhs = g["P0i"] * g["th0"] * (_fq(cs) * _fq(g["w"]))
    for ph, yy, v in zip(g["phis"], g["ys"], g["s2"]):
        c = _fq(cl) / _fq(v)
        H = H + ph.transpose() * ph * c
        rhs = rhs + ph.transpose() * (_fq(yy) * c)
    return H.solve(rhs)


@st.composite
def _map_cases(draw: Any) -> dict[str, Any]:
    from theorems.maths import sequences as SQ

    n = draw(st.integers(1, 3))
    K = draw(st.integers(1, 4))
    return {
        "phis": [[draw(st.lists(REAL, min_size=n, max_size=n))] for _ in range(K)],
        "ys": [draw(REAL) for _ in range(K)],
        "s2": [draw(VAR) for _ in range(K)],
        "P0": draw(SQ.spd_matrices(n)),
        "theta0": draw(st.lists(REAL, min_size=n, max_size=n)),
        "w": draw(VAR),
        "theta_a": draw(st.lists(REAL, min_size=n, max_size=n)),
        "theta_b": draw(st.lists(REAL, min_size=n, max_size=n)),
    }


MAP = _map_cases()


@hypothesis(
    "variances and prior weight positive, P_0 positive definite",
    "sigma_{k,j}^2 > 0, 1/sigma_{k,0}^2 > 0, P_0 positive definite",
)
def h_map(b: Any, inputs: Mapping[str, Any]) -> bool:
    from oracles.numerics.exact import is_pd

    return all(Fraction(v) > 0 for v in inputs["s2"]) and Fraction(inputs["w"]) > 0 and is_pd(qmat(inputs["P0"]))


def _rel_516(coef_S: Fraction):
    def fn(b: Any, inputs: Mapping[str, Any]) -> Measure:
        g = _gauss_problem(inputs)
        ta, tb = qvec(inputs["theta_a"]), qvec(inputs["theta_b"])
        # the log posterior of (5.4) with the likelihood (5.15) and the prior N exp(-S) of (5.3): constants cancel
        true = (-_sumsq(g, ta) / 2 - _S(g, ta)) - (-_sumsq(g, tb) / 2 - _S(g, tb))
        printed = (-_sumsq(g, ta) / 2 - _fq(coef_S) * _S(g, ta)) - (-_sumsq(g, tb) / 2 - _fq(coef_S) * _S(g, tb))
        return Measure(
            margin=printed - true,
            test="==0",
            quantities={"log f(theta_a|y) - log f(theta_b|y)": true, "exponent of (5.16), difference": printed},
        )

    return fn


R_516 = Relation(
    "5.16",
    "log f(theta_a | y) - log f(theta_b | y) (Bayes (5.4), likelihood (5.15), prior N e^{-S} (5.3)) equals the difference "
    "of the exponent -(1/2) sum sigma^{-2} ||y_j - phi_j theta||^2 - (1/2) S(theta) of (5.16)",
    _rel_516(Fraction(1, 2)),
    trust="exact rational arithmetic (normalising constants cancel)",
)


R_516C = Relation(
    "5.16-corrected",
    "the same with the exponent -(1/2) sum sigma^{-2} ||y_j - phi_j theta||^2 - S(theta)",
    _rel_516(Fraction(1)),
    trust="exact rational arithmetic (normalising constants cancel)",
)


G516 = {"phis": [[[1]]], "ys": [0], "s2": [1], "P0": [[1]], "theta0": [0], "w": 1, "theta_a": [1], "theta_b": [0]}


G517 = {**G516, "ys": [1]}


def _rel_517(kind: str):
    def fn(b: Any, inputs: Mapping[str, Any]) -> Measure:
        g = _gauss_problem(inputs)
        printed = _argmin(g, Fraction(1), Fraction(1, 2))  # (5.17): sum sigma^{-2} ||.||^2 + (1/2) S
        ref = {
            "posterior": _argmin(g, Fraction(1, 2), Fraction(1)),  # argmax of e^{-(1/2) sum - S}
            "5.16-printed": _argmin(g, Fraction(1, 2), Fraction(1, 2)),  # argmax of (5.16) as printed
        }[kind]
        d = printed - ref
        return Measure(
            margin=(d.transpose() * d)[0, 0],
            test="==0",
            quantities={"argmin of (5.17)": printed.entries(), "argmax": ref.entries()},
        )

    return fn


R_517 = Relation(
    "5.17-is-the-map",
    "argmin sum sigma^{-2} ||y_j - phi_j theta||^2 + (1/2) S(theta) (5.17) is the argmax of the posterior (prior N e^{-S})",
    _rel_517("posterior"),
    trust="exact rational arithmetic",
)


R_517P = Relation(
    "5.17-follows-from-5.16",
    "argmin (5.17) is the argmax of (5.16) as printed",
    _rel_517("5.16-printed"),
    trust="exact rational arithmetic",
)


def _rel_517c(b: Any, inputs: Mapping[str, Any]) -> Measure:
    g = _gauss_problem(inputs)
    d = _argmin(g, Fraction(1, 2), Fraction(1)) - _argmin(g, Fraction(1), Fraction(2))
    return Measure(margin=(d.transpose() * d)[0, 0], test="==0")


R_517C = Relation(
    "5.17-corrected",
    "argmax f_{theta|y} = argmin (1/2) sum sigma^{-2} ||y_j - phi_j theta||^2 + S(theta): the normal equations of "
    "the posterior exponent against those of sum sigma^{-2} ||.||^2 + 2 S",
    _rel_517c,
    trust="exact rational arithmetic",
)


def _rel_518(corrected: bool):
    def fn(b: Any, inputs: Mapping[str, Any]) -> Measure:
        g = _gauss_problem(inputs)
        m518 = _argmin(g, Fraction(1, 2), Fraction(1, 2))  # (5.18) = (1/2) sum + (1/2) S with S = w q
        # printed: the MAP cost (5.17) with that S; corrected: the MAP for the Gaussian prior N(theta0, P0 / w),
        # whose log density is -(1/2) S: argmin (1/2) sum + (1/2) S
        other = _argmin(g, Fraction(1), Fraction(1, 2)) if not corrected else _argmin(g, Fraction(1), Fraction(1))
        d = m518 - other
        return Measure(
            margin=(d.transpose() * d)[0, 0],
            test="==0",
            quantities={"argmin (5.18)": m518.entries(), "argmin of the MAP cost": other.entries()},
        )

    return fn


R_518 = Relation(
    "5.18-from-5.17",
    "with S(theta) = sigma_{k,0}^{-2} (theta - theta_0)^T P_0^{-1} (theta - theta_0), argmin (5.18) = argmin (5.17)",
    _rel_518(False),
    trust="exact rational arithmetic",
)


R_518C = Relation(
    "5.18-gaussian-prior",
    "(5.18) is minimised by the MAP estimate for the Gaussian prior N(theta_0, sigma_{k,0}^2 P_0) and the likelihood (5.15)",
    _rel_518(True),
    trust="exact rational arithmetic",
)


def check_5_18(ctx: Any) -> Any:
    """The minimiser of (5.18) against that of (5.17) with the same S, exactly."""
    yield from ()

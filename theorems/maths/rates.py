"""Asymptotic rates fitted over a long horizon, with a confidence interval.

An ``O(.)`` statement ("the error decays like ``1/k``", "like ``gamma^{-k}``") is about the tail
of an infinite sequence; over a finite horizon it can be *measured*: the slope of ``log e_k``
against ``log x_k`` (a power law, ``e_k ~ C x_k^s``) or against ``x_k`` (geometric,
``e_k ~ C r^{x_k}``) fitted by least squares on the last part of a long run.  The fit reports the
slope with a Student-t interval at a stated confidence.  The interval treats the residuals of the
fit as independent, which they are not (they are smooth in ``k``); it is a measure of how well a
straight line describes the tail, not a sampling statement, and the evidence says so.

:func:`rate_evidence` compares the fitted slope with the rate a claim states (``slope <= s0 + tol``
for an upper bound ``O(x^{s0})``) and returns evidence of method ``simulation``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import mpmath
import numpy as np

from theorems.engine.evidence import Evidence
from theorems.engine.stochastic import z_value

__all__ = ["Fit", "t_quantile", "fit_line", "fit_power", "fit_geometric", "rate_evidence"]


def t_quantile(confidence: float, dof: int) -> float:
    """Two-sided Student-t quantile ``t`` with ``P(|T| <= t) = confidence`` for ``dof`` degrees of freedom."""
    if dof <= 0:
        raise ValueError("dof must be positive")
    if dof > 1000:
        return z_value(confidence)
    d = mpmath.mpf(dof)

    def tail(t: Any) -> Any:  # P(|T| > t)
        return mpmath.betainc(d / 2, mpmath.mpf(1) / 2, 0, d / (d + t * t), regularized=True)

    target = 1 - mpmath.mpf(confidence)
    lo, hi = mpmath.mpf(0), mpmath.mpf(1)
    while tail(hi) > target:
        hi *= 2
    for _ in range(200):
        mid = (lo + hi) / 2
        if tail(mid) > target:
            lo = mid
        else:
            hi = mid
    return float(hi)


@dataclass(frozen=True)
class Fit:
    """A least-squares line ``y = intercept + slope x`` with a t interval for the slope."""

    slope: float
    intercept: float
    lo: float
    hi: float
    confidence: float
    n: int
    r2: float
    model: str

    def as_dict(self) -> dict[str, Any]:
        return {
            "slope": self.slope,
            "intercept": self.intercept,
            "lo": self.lo,
            "hi": self.hi,
            "confidence": self.confidence,
            "n": self.n,
            "r2": self.r2,
            "model": self.model,
        }


def fit_line(x: Sequence[float], y: Sequence[float], confidence: float = 0.95, *, model: str = "line") -> Fit:
    """Ordinary least squares of ``y`` on ``x`` with a t interval for the slope."""
    X = np.asarray(x, dtype=float)
    Y = np.asarray(y, dtype=float)
    ok = np.isfinite(X) & np.isfinite(Y)
    X, Y = X[ok], Y[ok]
    n = X.size
    if n < 3:
        raise ValueError("need at least three finite points")
    xm, ym = X.mean(), Y.mean()
    sxx = float(((X - xm) ** 2).sum())
    if sxx == 0:
        raise ValueError("all abscissae equal")
    slope = float(((X - xm) * (Y - ym)).sum() / sxx)
    icpt = float(ym - slope * xm)
    res = Y - icpt - slope * X
    sse = float((res**2).sum())
    syy = float(((Y - ym) ** 2).sum())
    se = math.sqrt(sse / (n - 2) / sxx)
    h = t_quantile(confidence, n - 2) * se
    r2 = 1 - sse / syy if syy > 0 else 1.0
    return Fit(slope, icpt, slope - h, slope + h, confidence, n, r2, model)


def fit_power(k: Sequence[float], err: Sequence[float], confidence: float = 0.95) -> Fit:
    """``err ~ C k^s``: slope of ``log err`` on ``log k``."""
    K = np.asarray(k, dtype=float)
    E = np.asarray(err, dtype=float)
    ok = (K > 0) & (E > 0)
    return fit_line(np.log(K[ok]), np.log(E[ok]), confidence, model="power: log err = log C + s log x")


def fit_geometric(k: Sequence[float], err: Sequence[float], confidence: float = 0.95) -> Fit:
    """``err ~ C r^k``: slope ``log r`` of ``log err`` on ``k``."""
    K = np.asarray(k, dtype=float)
    E = np.asarray(err, dtype=float)
    ok = E > 0
    return fit_line(K[ok], np.log(E[ok]), confidence, model="geometric: log err = log C + s x")


def rate_evidence(
    fit: Fit,
    *,
    claimed: float,
    tolerance: float,
    summary: str,
    statement: str | None = None,
    horizon: str = "",
    trusts: Sequence[str] = (),
) -> Evidence:
    """Evidence that a fitted tail slope agrees with an upper-bound rate ``O(x^claimed)``.

    ``holds`` when ``fit.hi <= claimed + tolerance`` (the decay is at least as fast as claimed, up
    to the stated tolerance); ``inconclusive`` otherwise -- a fit over a finite horizon never
    refutes an asymptotic statement, it only fails to support it.
    """
    ok = fit.hi <= claimed + tolerance
    text = (
        f"{summary}: fitted slope {fit.slope:.4g} [{fit.lo:.4g}, {fit.hi:.4g}] "
        f"({100 * fit.confidence:g}% t interval, {fit.n} points, R^2 = {fit.r2:.4f}) vs claimed {claimed:.4g} "
        f"(tolerance {tolerance:.3g})" + (f"; {horizon}" if horizon else "")
    )
    return Evidence(
        "simulation",
        "holds" if ok else "inconclusive",
        text,
        scope="instances",
        trusts=(
            "least-squares fit of the tail of one long run; the t interval treats residuals as independent "
            "(a description of the tail, not a sampling statement)",
            *trusts,
        ),
        statement=statement,
        cases=fit.n,
        confidence=fit.confidence,
        details={"fit": fit.as_dict(), "claimed": claimed, "tolerance": tolerance},
    )

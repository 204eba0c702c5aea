"""Monte Carlo with a stated confidence level: intervals for proportions and means, and the rule
by which a sampled statement holds, fails or stays inconclusive.

Checks of statements about probabilities (consistency, "the estimate reconverges in about 10
samples" over random inputs) sample, and a sample never proves.  This module turns samples into
evidence whose confidence is explicit:

* :func:`wilson` -- the Wilson score interval of a binomial proportion at confidence ``c``
  (two-sided, normal approximation of the score test; good coverage also near 0 and 1);
* :func:`mean_interval` -- a CLT interval for a mean, ``mean +/- z s / sqrt(n)``;
* :func:`z_value` -- the two-sided standard normal quantile ``z`` with ``P(|Z| <= z) = c``
  (mpmath ``erfinv``, no table);
* :func:`compare` -- the three-way decision of ``interval`` against a threshold: ``holds`` when
  the whole interval lies on the claimed side, ``fails`` when it lies on the other side,
  ``inconclusive`` when it straddles;
* :func:`montecarlo_evidence` -- :class:`~theorems.engine.evidence.Evidence` of method ``montecarlo``
  carrying the confidence, the number of samples and the intervals.

The confidence is per interval; a check that makes ``m`` comparisons states it and may use
:func:`bonferroni` for a family-wise level.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import flint
import mpmath
import numpy as np

from oracles.numerics.exact import to_fmpq
from theorems.engine.evidence import Evidence

__all__ = [
    "z_value",
    "bonferroni",
    "Interval",
    "wilson",
    "wilson_balls",
    "mean_interval",
    "compare",
    "montecarlo_evidence",
]


def z_value(confidence: float) -> float:
    """Two-sided standard normal quantile: ``P(|Z| <= z) = confidence``."""
    if not 0 < confidence < 1:
        raise ValueError(f"confidence {confidence} outside (0, 1)")
    return float(mpmath.sqrt(2) * mpmath.erfinv(confidence))


def bonferroni(confidence: float, m: int) -> float:
    """Per-interval confidence giving family-wise ``confidence`` over ``m`` intervals."""
    return 1 - (1 - confidence) / max(1, int(m))


@dataclass(frozen=True)
class Interval:
    """A point estimate with a two-sided interval at ``confidence`` from ``n`` samples."""

    estimate: float
    lo: float
    hi: float
    confidence: float
    n: int
    method: str

    def as_dict(self) -> dict[str, Any]:
        return {
            "estimate": self.estimate,
            "lo": self.lo,
            "hi": self.hi,
            "confidence": self.confidence,
            "n": self.n,
            "method": self.method,
        }

    def text(self, digits: int = 3) -> str:
        return (
            f"{self.estimate:.{digits}g} [{self.lo:.{digits}g}, {self.hi:.{digits}g}] "
            f"({100 * self.confidence:g}% {self.method}, n = {self.n})"
        )


def wilson_balls(successes: int, n: int, confidence: Any = 0.95, *, prec: int = 128) -> tuple[flint.arb, flint.arb]:
    """Wilson score interval ``(lo, hi)`` of the proportion ``successes / n`` as Arb balls.

    ``z = sqrt(2) erfinv(confidence)`` (two-sided), ``centre = (p + z^2 / 2n) / (1 + z^2 / n)``,
    ``half = z sqrt(p (1 - p) / n + z^2 / 4n^2) / (1 + z^2 / n)``; clipped to ``[0, 1]``.
    """
    if n <= 0 or not 0 <= successes <= n:
        raise ValueError(f"need 0 <= successes <= n, n > 0 (got {successes}, {n})")
    c = Fraction(confidence)
    if not 0 < c < 1:
        raise ValueError(f"confidence {confidence} outside (0, 1)")
    with flint.ctx.workprec(prec):
        z = flint.arb(2).sqrt() * flint.arb(to_fmpq(c)).erfinv()
        N = flint.arb(n)
        p = flint.arb(successes) / N
        z2 = z * z
        den = 1 + z2 / N
        centre = (p + z2 / (2 * N)) / den
        half = z * (p * (1 - p) / N + z2 / (4 * N * N)).sqrt() / den
        lo, hi = centre - half, centre + half
        lo = flint.arb(0) if successes == 0 else lo
        hi = flint.arb(1) if successes == n else hi
        return +lo, +hi


def wilson(successes: int, n: int, confidence: float = 0.95) -> Interval:
    """Wilson score interval of a proportion ``successes / n`` as floats, rounded outward from
    :func:`wilson_balls` (the one implementation of the interval)."""
    lo, hi = wilson_balls(successes, n, confidence)
    lo_f = max(0.0, float(lo.lower())) if successes else 0.0
    hi_f = min(1.0, float(hi.upper())) if successes != n else 1.0
    return Interval(successes / n, lo_f, hi_f, confidence, n, "Wilson score interval")


def mean_interval(samples: Sequence[float] | np.ndarray, confidence: float = 0.95) -> Interval:
    """CLT interval of the mean of i.i.d. samples: ``mean +/- z s / sqrt(n)``."""
    x = np.asarray(samples, dtype=float).ravel()
    n = x.size
    if n < 2:
        raise ValueError("need at least two samples")
    if not np.all(np.isfinite(x)):
        raise ValueError("samples contain NaN or inf")
    m = float(x.mean())
    s = float(x.std(ddof=1))
    h = z_value(confidence) * s / math.sqrt(n)
    return Interval(m, m - h, m + h, confidence, n, "CLT normal interval")


def compare(iv: Interval, op: str, threshold: float) -> str:
    """``holds`` / ``fails`` / ``inconclusive``: is the quantity ``op threshold`` (op in < <= > >=)?"""
    if op in (">", ">="):
        if iv.lo > threshold or (op == ">=" and iv.lo >= threshold):
            return "holds"
        if iv.hi < threshold or (op == ">" and iv.hi <= threshold):
            return "fails"
        return "inconclusive"
    if op in ("<", "<="):
        if iv.hi < threshold or (op == "<=" and iv.hi <= threshold):
            return "holds"
        if iv.lo > threshold or (op == "<" and iv.lo >= threshold):
            return "fails"
        return "inconclusive"
    raise ValueError(f"unknown comparison {op!r}")


def montecarlo_evidence(
    outcome: str,
    summary: str,
    *,
    samples: int,
    confidence: float,
    statement: str | None = None,
    intervals: Mapping[str, Interval] | None = None,
    trusts: Sequence[str] = (),
    witness: Any = None,
    details: Mapping[str, Any] | None = None,
    elapsed: float = 0.0,
) -> Evidence:
    """Evidence of method ``montecarlo`` with its confidence and intervals (outcome from :func:`compare`)."""
    d: dict[str, Any] = dict(details or {})
    if intervals:
        d["intervals"] = {k: v.as_dict() for k, v in intervals.items()}
    base = (
        f"Monte Carlo: {samples} seeded samples, intervals at {100 * confidence:g}% confidence "
        "(a sampled statement is supported, never proved)",
    )
    return Evidence(
        "montecarlo",
        outcome,
        summary,
        scope="instances",
        trusts=base + tuple(trusts),
        statement=statement,
        cases=int(samples),
        confidence=float(confidence),
        witness=witness,
        details=d,
        elapsed=elapsed,
    )

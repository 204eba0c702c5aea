"""Consistency checks shared by chapters 2 and 4: exact error moments and seeded Monte Carlo.

The estimation error of (4.11)-(4.13) with ``y_k = phi_k theta + nu_k`` obeys (proof of Theorem 6)

    theta~_{k+1} = F_k theta~_k + G_k nu_k,   F_k = beta_k^{-1} P_{k+1} P_k^{-1} = I - P_{k+1} phi_k^T phi_k,
                                              G_k = P_{k+1} phi_k^T,

with ``P_k`` deterministic, so its mean and covariance propagate exactly
(:func:`theorems.maths.covariance.propagate`) -- independently of every closed form the thesis prints.
:func:`mc_errors` runs the printed estimator itself in float64 on seeded Gaussian noise (a batch
of ``B`` independent runs), and :func:`tail_evidence` turns the tail frequencies
``P(||theta_k - theta|| >= eps)`` at two horizons into Monte Carlo evidence with Wilson intervals.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import flint
import numpy as np

from oracles.numerics.exact import to_float
from theorems.engine.stochastic import Interval, bonferroni, mean_interval, montecarlo_evidence, wilson
from theorems.maths.covariance import Moments, propagate
from theorems.thesis.common.problems import Problem, eye, outer, vrf_step

__all__ = ["error_moments", "mc_errors", "tail_evidence", "float_problem"]


def error_moments(pr: Problem, V: flint.fmpq_mat, *, random_theta0: bool, K: int | None = None) -> Moments:
    """Exact mean and covariance of ``theta~_k = theta_k - theta``, ``k = 0..K``.

    ``random_theta0``: ``theta_0 ~ N(theta, P_0)`` (Theorem 6), else ``theta_0`` deterministic
    (mean ``theta_0 - theta``, covariance 0).
    """
    K = pr.K if K is None else K
    n = pr.n
    F, G = [], []
    P = pr.P0
    for k in range(K):
        b = pr.betas[k] if pr.betas else flint.fmpq(1)
        _, P1 = vrf_step(pr.theta0, P, pr.phis[k], pr.ys[k] if pr.ys else pr.phis[k] * pr.theta0, b)
        F.append(eye(n) - P1 * outer(pr.phis[k]))
        G.append(P1 * pr.phis[k].transpose())
        P = P1
    if random_theta0:
        return propagate(F, G, pr.P0, V, mean0=flint.fmpq_mat(n, 1))
    assert pr.theta is not None
    return propagate(F, G, flint.fmpq_mat(n, n), V, mean0=pr.theta0 - pr.theta)


def float_problem(pr: Problem) -> dict[str, np.ndarray]:
    def f(A: flint.fmpq_mat) -> np.ndarray:
        return np.array([[to_float(A[i, j]) for j in range(A.ncols())] for i in range(A.nrows())])

    return {
        "P0": f(pr.P0),
        "theta0": f(pr.theta0)[:, 0],
        "theta": f(pr.theta)[:, 0],
        "phis": np.array([f(ph) for ph in pr.phis]),
        "betas": np.array([to_float(b) for b in pr.betas]) if pr.betas else np.ones(pr.K),
    }


def mc_errors(
    phis: np.ndarray,
    betas: np.ndarray,
    theta: np.ndarray,
    theta0: np.ndarray,
    P0: np.ndarray,
    V: np.ndarray,
    horizons: Sequence[int],
    samples: int,
    rng: np.random.Generator,
    *,
    random_theta0: bool,
) -> dict[int, np.ndarray]:
    """``||theta_k - theta||`` of ``samples`` independent runs of (4.11)-(4.13) (float64), at ``horizons``.

    ``y_k = phi_k theta + nu_k`` with ``nu_k ~ N(0, V)`` i.i.d.; ``theta_0 ~ N(theta, P_0)`` when
    ``random_theta0``, else the given ``theta0``.  ``beta_k = 1`` is RLS (2.17)-(2.18).
    """
    K, p, n = phis.shape
    B = int(samples)
    Lv = np.linalg.cholesky(V) if np.any(V) else np.zeros((p, p))
    if random_theta0:
        th = theta + rng.standard_normal((B, n)) @ np.linalg.cholesky(P0).T
    else:
        th = np.tile(theta0, (B, 1))
    P = P0.copy()
    want = set(int(h) for h in horizons)
    out: dict[int, np.ndarray] = {}
    if 0 in want:
        out[0] = np.linalg.norm(th - theta, axis=1)
    for k in range(K):
        ph = phis[k]
        L = betas[k] * P
        LpT = L @ ph.T
        P = L - LpT @ np.linalg.solve(np.eye(p) + ph @ LpT, LpT.T)  # (4.12)-(4.13)
        P = 0.5 * (P + P.T)
        y = ph @ theta + rng.standard_normal((B, p)) @ Lv.T
        e = y - th @ ph.T
        th = th + e @ (P @ ph.T).T  # (4.11)
        if k + 1 in want:
            out[k + 1] = np.linalg.norm(th - theta, axis=1)
    return out


def tail_evidence(
    errs: Mapping[int, np.ndarray],
    eps: float | None,
    *,
    expect: str,
    early: int,
    late: int,
    confidence: float,
    statement: str,
    what: str,
    exact_mse: Mapping[int, float] | None = None,
    delta: float = 0.05,
    trusts: Sequence[str] = (),
) -> Any:
    """Monte Carlo evidence on the tail ``P(||theta_k - theta|| >= eps)`` at ``early`` < ``late``.

    ``expect="vanishing"`` (consistency): holds when the Wilson upper bound at ``late`` is below
    ``delta`` and below the Wilson lower bound at ``early``.  ``expect="persisting"`` (no
    consistency): holds when the Wilson lower bounds at both horizons exceed ``delta``.  When
    ``exact_mse`` is given, the CLT interval of the sampled mean-square error at each horizon must
    contain the exact value from covariance propagation (the two methods agree), else the evidence
    is inconclusive.  A finite horizon never refutes an asymptotic statement: the outcome is
    ``holds`` or ``inconclusive``.

    ``eps=None`` takes ``eps`` as the median error at ``early``, so the early tail is about 1/2 and
    "vanishing" means the tail has fallen from there below ``delta`` (a fixed ``eps`` can be so
    large that both tails are already empty at ``early``, which shows nothing).
    """
    B = len(errs[late])
    if eps is None:
        eps = float(np.median(errs[early]))
    family = confidence
    confidence = bonferroni(family, 4 if exact_mse is not None else 2)  # per interval, Bonferroni
    iv: dict[str, Interval] = {}
    tails = {}
    for k in (early, late):
        c = int(np.sum(errs[k] >= eps))
        tails[k] = wilson(c, B, confidence)
        iv[f"P(||theta_{k} - theta|| >= eps)"] = tails[k]
    agree = True
    notes = []
    if exact_mse is not None:
        for k in (early, late):
            m = mean_interval(errs[k] ** 2, confidence)
            iv[f"E||theta_{k} - theta||^2"] = m
            ok = m.lo <= exact_mse[k] <= m.hi
            agree &= ok
            notes.append(
                f"E||theta~_{k}||^2: MC {m.text()} vs exact {exact_mse[k]:.6g}" + ("" if ok else " (DISAGREE)")
            )
    if expect == "vanishing":
        sig = tails[late].hi < delta and tails[late].hi < tails[early].lo
        want = f"tail at k = {late} below {delta:g} and below the tail at k = {early}"
    else:
        sig = tails[late].lo > delta and tails[early].lo > delta
        want = f"tail at k = {early} and k = {late} above {delta:g}"
    outcome = "holds" if (sig and agree) else "inconclusive"
    summary = (
        f"{what}: P(||theta_k - theta|| >= {eps:.3g}) at k = {early}: {tails[early].text()}, at k = {late}: "
        f"{tails[late].text()}; expected {want}: "
        + ("yes" if sig else "no")
        + ("; " + "; ".join(notes) if notes else "")
    )
    return montecarlo_evidence(
        outcome,
        summary,
        samples=B,
        confidence=family,
        statement=statement,
        intervals=iv,
        trusts=("float64 runs of the printed recursion (4.11)-(4.13), numpy Gaussian noise (seeded)", *trusts),
    )

"""Hypothesis strategies for RLS-with-forgetting problems, public for other projects to import.

Every strategy reaches the boundary of the hypotheses it serves: eigenvalues spread over many
decades, condition numbers up to ``1e12``, rank-deficient and vanishing regressors, forgetting
rates exactly 1, near 1 and up to 10, forgetting factors near 0 and exactly 1, long horizons.
Shrinking moves toward the simple end (identity matrices, constant sequences, short horizons).

Examples
--------
>>> import numpy as np
>>> from hypothesis import given
>>> from oracles import strategies as S
>>> @given(S.pd_matrices(3, max_cond=1e6))
... def test_positive(P):
...     assert (np.linalg.eigvalsh(P) > 0).all()

Public strategies
-----------------
* :func:`pd_matrices` -- symmetric positive-definite matrices with a chosen condition number.
* :func:`regressors` -- regressor sequences: ``"pe"`` (persistently exciting with a given window
  and lower bound, Definition 3/7), ``"losing-pe"`` (PE up to a step, then confined to a subspace),
  ``"rank-deficient"`` (confined to a subspace throughout), ``"tiny"``/``"huge"`` (scaled by
  ``1e-8``/``1e8``), ``"zero"`` (identically zero from some step on), for p >= 1 outputs.
* :func:`forgetting_rates` -- sequences ``beta_k`` (constant, exactly 1, near 1, large up to 10,
  with convergent or divergent products).
* :func:`forgetting_factors` -- ``lam`` in (0, 1], with 1 and values near 0 represented.
* :func:`problems` -- a whole estimation problem ``(theta0, P0, phis, ys)``.

Parameters at the edges of the theorems (each confirmed by the project's exact feasibility test)
------------------------------------------------------------------------------------------------
* :func:`efra_parameters` -- ``(alpha, gamma, beta, delta)`` of section 3.4 inside the feasible set
  ((3.5) and the ranges), near its boundary (``beta delta`` within a relative ``1e-12 .. 1e-1`` of
  the bound (3.5), ``gamma`` near ``alpha``), or just outside; :func:`efra_initial` draws ``P0``
  within ``[sigma, nu]`` (3.8), at its ends or just outside.
* :func:`mrls_parameters` -- section 3.5: ``gamma`` in ``[1, 3/2)`` (near 1 and near 3/2),
  ``beta delta`` near the bound of (3.12), ``alpha`` near ``alpha_bar`` (3.13), or just outside;
  :func:`mrls_initial` draws ``P0`` within ``[sigma(alpha), sigma(0)]`` (3.16).
* :func:`forgetting_laws` -- (4.28), (4.29) = (6.36) and (5.1) with their parameters.
* :func:`forgetting_matrices` -- sequences ``B_k`` of matrix forgetting: scalar (CRF), identity,
  orthogonal times scalings, symmetric VDF-like, nonsymmetric, near singular (``kappa(B_k)`` up to
  ``1e8``), mixed; :func:`singular_R_problems` builds dyadic problems whose Theorem-7 ``R_k`` is
  *exactly* singular at some steps (confirmed in rational arithmetic).
* :func:`vdf_rules`, :func:`vrdf_rules` -- the rules (6.28)-(6.32) with ``lam`` near 0 and 1 and
  thresholds ``eps`` across the data's scales.
* :func:`step_sizes`, :func:`windows` -- SGD step sizes (within and beyond (8.14), per step, the
  rule ``c / lambda_max(A_k)``) and windows ``l_k`` (constant or per step in ``[0, k]``).
* :func:`log_uniform`, :func:`spd_in`, :func:`power_of_two_in` -- scales over decades, SPD
  matrices with eigenvalues in (or just outside) given bounds, a power of two in bounds.

Whole conformance cases (what :func:`oracles.check` fuzzes) are drawn from these by
:mod:`oracles.conformance.case_strategies`.

Exact inputs
------------
``oracles.strategies.exact`` (the module :mod:`oracles.exact_strategies`) draws
:class:`fractions.Fraction` inputs for decisions in exact or ball arithmetic: intervals reaching
both ends, positive values over many decades, regressor rows, symmetric matrices with a chosen
spectrum.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from hypothesis import strategies as st

from oracles import exact_strategies as exact

__all__ = [
    "exact",
    "pd_matrices",
    "initial_covariances",
    "condition_numbers",
    "orthogonal_matrices",
    "regressors",
    "RegressorSequence",
    "pe_bounds",
    "forgetting_rates",
    "forgetting_factors",
    "problems",
    "Problem",
    "ParameterSet",
    "efra_parameters",
    "efra_initial",
    "mrls_parameters",
    "mrls_initial",
    "forgetting_laws",
    "forgetting_matrices",
    "singular_R_problems",
    "vdf_rules",
    "vrdf_rules",
    "step_sizes",
    "windows",
    "log_uniform",
    "power_of_two_in",
    "spd_in",
]

REGRESSOR_KINDS = ("pe", "losing-pe", "rank-deficient", "tiny", "huge", "zero")


def condition_numbers(max_cond: float = 1e12) -> st.SearchStrategy[float]:
    """Condition numbers ``10**u`` with ``u`` uniform in ``[0, log10(max_cond)]`` (1 and max included)."""
    top = float(np.log10(max_cond))
    return st.one_of(st.just(1.0), st.just(float(max_cond)), st.floats(0.0, top).map(lambda u: float(10.0**u)))


@st.composite
def orthogonal_matrices(draw: st.DrawFn, n: int) -> np.ndarray:
    """Orthogonal ``n x n`` matrices (QR of a drawn Gaussian-like matrix; shrinks to the identity)."""
    entries = draw(st.lists(st.floats(-1.0, 1.0, allow_nan=False), min_size=n * n, max_size=n * n))
    M = np.eye(n) + np.array(entries, dtype=float).reshape(n, n)
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):  # an exactly singular draw
        singular = not np.all(np.isfinite(M)) or not abs(np.linalg.det(M)) >= 1e-8
    if singular:
        return np.eye(n)
    Q, R = np.linalg.qr(M)
    return Q * np.sign(np.diag(R))


@st.composite
def pd_matrices(
    draw: st.DrawFn,
    n: int,
    *,
    max_cond: float = 1e12,
    min_eig: tuple[float, float] = (1e-6, 1e6),
) -> np.ndarray:
    """Symmetric positive-definite ``n x n`` matrices with condition number up to ``max_cond``.

    The smallest eigenvalue is drawn log-uniformly from ``min_eig``, the condition number from
    :func:`condition_numbers`; the extreme eigenvalues are attained exactly and the others lie
    log-uniformly between.  The result is exactly symmetric.
    """
    lo = draw(st.floats(np.log10(min_eig[0]), np.log10(min_eig[1])).map(lambda u: float(10.0**u)))
    cond = draw(condition_numbers(max_cond))
    if n == 1:
        return np.array([[lo]])
    inner = draw(st.lists(st.floats(0.0, 1.0), min_size=n - 2, max_size=n - 2))
    eig = np.array([lo] + [lo * cond**t for t in inner] + [lo * cond])
    Q = draw(orthogonal_matrices(n))
    P = (Q * eig) @ Q.T
    return 0.5 * (P + P.T)


@dataclass(frozen=True)
class RegressorSequence:
    """A drawn regressor sequence and what is known about it by construction.

    Attributes
    ----------
    phis : ndarray, shape (K, p, n)
    kind : str
        One of ``"pe"``, ``"losing-pe"``, ``"rank-deficient"``, ``"tiny"``, ``"huge"``, ``"zero"``.
    window : int or None
        ``N`` such that every ``N + 1`` consecutive terms sum to at least ``alpha I`` (on the PE part).
    alpha : float or None
        The lower bound ``alpha`` of (4.16)/Definition 7 computed on the drawn data (on the PE part).
    lost_at : int or None
        First step at which excitation is lost (``"losing-pe"``, ``"zero"``).
    """

    phis: np.ndarray
    kind: str
    window: int | None = None
    alpha: float | None = None
    lost_at: int | None = None


def pe_bounds(phis: np.ndarray, N: int) -> tuple[float, float]:
    """Lower and upper bounds ``(alpha, beta)`` of (4.16)-(4.17) for window ``N`` on a finite sequence.

    ``alpha = min_j lambda_min(sum_{i=0}^N phi_{i+j}^T phi_{i+j})`` and ``beta`` the max of
    ``lambda_max`` of the same sums, over the windows that fit in the sequence.
    """
    S = np.einsum("kpi,kpj->kij", phis, phis)
    K = S.shape[0]
    if K < N + 1:
        return 0.0, 0.0
    c = np.concatenate([np.zeros((1,) + S.shape[1:]), np.cumsum(S, axis=0)])
    W = c[N + 1 :] - c[: K - N]
    ev = np.linalg.eigvalsh(0.5 * (W + np.swapaxes(W, -1, -2)))
    return float(ev[:, 0].min()), float(ev[:, -1].max())


@st.composite
def regressors(
    draw: st.DrawFn,
    n: int,
    *,
    p: int = 1,
    length: tuple[int, int] = (1, 200),
    kinds: tuple[str, ...] = REGRESSOR_KINDS,
    window: tuple[int, int] = (0, 8),
    scale: tuple[float, float] = (1e-3, 1e3),
) -> RegressorSequence:
    """Regressor sequences ``phi_k`` of shape ``(K, p, n)`` of the requested kinds.

    A persistently exciting sequence with window ``N`` is built by cycling through the ``n``
    coordinate directions (rotated by a drawn orthogonal matrix) with drawn gains, so every run of
    ``N + 1 >= n`` consecutive terms spans the space; random extra components are mixed in.  The
    reported ``alpha`` is measured on the drawn data, not assumed.
    """
    kind = draw(st.sampled_from(kinds))
    K = draw(st.integers(*length))
    N = max(draw(st.integers(*window)), (n + p - 1) // p - 1)
    Q = draw(orthogonal_matrices(n))
    s = draw(st.floats(np.log10(scale[0]), np.log10(scale[1])).map(lambda u: float(10.0**u)))
    gains = draw(st.lists(st.floats(0.25, 4.0), min_size=n, max_size=n))
    noise = draw(st.floats(0.0, 1.0))
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    basis = Q.T * np.array(gains)[:, None]  # rows: scaled rotated coordinate directions
    phis = np.empty((K, p, n))
    for k in range(K):
        for r in range(p):
            j = (k * p + r) % n
            phis[k, r] = basis[j] + noise * rng.standard_normal(n) / np.sqrt(n)
    phis *= s
    lost_at = None
    if kind == "losing-pe":
        lost_at = draw(st.integers(0, K))
        d = draw(st.integers(1, max(1, n - 1))) if n > 1 else 1
        proj = Q[:, :d] @ Q[:, :d].T if n > 1 else np.zeros((1, 1))
        phis[lost_at:] = phis[lost_at:] @ proj
    elif kind == "rank-deficient":
        d = draw(st.integers(0, n - 1)) if n > 1 else 0
        proj = Q[:, :d] @ Q[:, :d].T
        phis = phis @ proj
    elif kind == "tiny":
        phis *= 1e-8 / s
    elif kind == "huge":
        phis *= 1e8 / s
    elif kind == "zero":
        lost_at = draw(st.integers(0, K))
        phis[lost_at:] = 0.0
    pe_part = phis if lost_at is None else phis[:lost_at]
    alpha, _ = pe_bounds(pe_part, N) if kind in ("pe", "tiny", "huge", "losing-pe", "zero") else (0.0, 0.0)
    return RegressorSequence(phis=phis, kind=kind, window=N, alpha=alpha, lost_at=lost_at)


@st.composite
def forgetting_rates(
    draw: st.DrawFn,
    length: int,
    *,
    kinds: tuple[str, ...] = ("constant", "one", "near-one", "large", "convergent", "divergent", "mixed"),
    max_beta: float = 10.0,
    min_beta: float = 1.0,
) -> np.ndarray:
    """Sequences ``beta_k`` of the given length with ``min_beta <= beta_k <= max_beta``.

    Kinds: ``"constant"``; ``"one"`` (exactly 1: RLS); ``"near-one"`` (``1 + 1e-12 .. 1e-6``);
    ``"large"`` (up to ``max_beta``); ``"convergent"`` (``1 + c/(k+1)^2``: the product converges,
    Corollary 4.2 i); ``"divergent"`` (``1 + 1/k``: Corollary 4.2 ii); ``"mixed"`` (independent draws).
    """
    kind = draw(st.sampled_from(kinds))
    k = np.arange(length, dtype=float)
    if kind == "constant":
        b = draw(st.floats(min_beta, max_beta))
        out = np.full(length, b)
    elif kind == "one":
        out = np.ones(length)
    elif kind == "near-one":
        e = draw(st.floats(-12.0, -6.0).map(lambda u: 10.0**u))
        out = np.full(length, 1.0 + e)
    elif kind == "large":
        out = np.full(length, max_beta)
    elif kind == "convergent":
        c = draw(st.floats(0.0, 1.0))
        out = 1.0 + c / (k + 1.0) ** 2
    elif kind == "divergent":
        out = np.where(k == 0, 1.0, 1.0 + 1.0 / np.maximum(k, 1.0))
    else:
        out = np.array(draw(st.lists(st.floats(min_beta, max_beta), min_size=length, max_size=length)))
    return np.clip(out, min_beta, max_beta)


def forgetting_factors(min_lam: float = 1e-3) -> st.SearchStrategy[float]:
    """Forgetting factors ``lam`` in ``[min_lam, 1]`` with 1, values near 1 and near ``min_lam``
    (log-uniform from ``min_lam`` up to ``0.1``) represented."""
    lo = float(np.log10(min_lam))
    parts = [
        st.just(1.0),
        st.floats(-9.0, -1.0).map(lambda u: 1.0 - 10.0**u),
        st.floats(min_lam, 1.0),
        st.just(float(min_lam)),
    ]
    if lo < -1.0:
        parts.append(st.floats(lo, -1.0).map(lambda u: float(min(1.0, max(min_lam, 10.0**u)))))
    return st.one_of(*parts)


@dataclass(frozen=True)
class Problem:
    """An estimation problem: initial state, data and the truth that generated noise-free data."""

    theta0: np.ndarray
    P0: np.ndarray
    phis: np.ndarray
    ys: np.ndarray
    theta: np.ndarray
    regressor: RegressorSequence


@st.composite
def problems(
    draw: st.DrawFn,
    *,
    n: tuple[int, int] = (1, 5),
    p: tuple[int, int] = (1, 3),
    length: tuple[int, int] = (1, 100),
    max_cond: float = 1e12,
    noise: tuple[float, float] = (0.0, 1.0),
    kinds: tuple[str, ...] = REGRESSOR_KINDS,
) -> Problem:
    """A whole problem ``(theta0, P0, phis, ys)`` with ``y_k = phi_k theta + noise``."""
    nn = draw(st.integers(*n))
    pp = draw(st.integers(*p))
    reg = draw(regressors(nn, p=pp, length=length, kinds=kinds))
    P0 = draw(pd_matrices(nn, max_cond=max_cond))
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    theta = rng.standard_normal(nn) * draw(st.floats(0.0, 10.0))
    theta0 = rng.standard_normal(nn) * draw(st.floats(0.0, 10.0))
    sigma = draw(st.floats(*noise))
    K = reg.phis.shape[0]
    ys = np.einsum("kpn,n->kp", reg.phis, theta) + sigma * rng.standard_normal((K, pp))
    return Problem(theta0=theta0, P0=P0, phis=reg.phis, ys=ys, theta=theta, regressor=reg)


# -- parameters of the bounded-covariance algorithms (chapter 3) --------------------------------
@dataclass(frozen=True)
class ParameterSet:
    """Drawn parameters with where they were aimed and what the project's exact test says.

    Attributes
    ----------
    values : dict of str to float
        ``alpha, gamma, beta, delta``.
    region : str
        ``"inside"``, ``"boundary"`` (inside, within a relative ``1e-12 .. 1e-1`` of a boundary)
        or ``"outside"`` (just beyond one).
    violated : tuple of str
        The hypotheses :func:`estimators.efra.feasibility` / :func:`estimators.mrls.feasibility`
        finds violated (decided exactly on the floats; empty when feasible).
    aim : str
        Which boundary was aimed at (``"(3.5)"``, ``"gamma near alpha"``, ``"alpha near
        alpha_bar"``, ...).
    """

    values: dict
    region: str
    violated: tuple[str, ...]
    aim: str = ""


def log_uniform(lo: float, hi: float) -> st.SearchStrategy[float]:
    """Floats in ``[lo, hi]`` with a uniform logarithm (``0 < lo <= hi``)."""
    return st.floats(float(np.log10(lo)), float(np.log10(hi))).map(lambda u: float(10.0**u))


@st.composite
def _inside(draw: st.DrawFn, lo: float, hi: float) -> float:
    """A float strictly inside ``(lo, hi)``, often within a relative 1e-12 .. 1e-1 of either end."""
    kind = draw(st.sampled_from(["mid", "lo", "hi"]))
    if kind == "mid":
        v = lo + draw(st.floats(0.01, 0.99)) * (hi - lo)
    else:
        d = (hi - lo) * 10.0 ** -draw(st.floats(1.0, 12.0))
        v = lo + d if kind == "lo" else hi - d
    return float(min(max(v, np.nextafter(lo, np.inf)), np.nextafter(hi, -np.inf)))


def _split(draw: st.DrawFn, bd: float) -> tuple[float, float]:
    """``(beta, delta)`` with product ``bd`` and a drawn ratio."""
    r = draw(log_uniform(1e-2, 1e2))
    root = float(np.sqrt(bd))
    return root * r, root / r


@st.composite
def efra_parameters(draw: st.DrawFn, region: str | None = None) -> ParameterSet:
    """EFRA parameters (section 3.4) inside, near the boundary of, or just outside the hypotheses
    ``alpha in (0, 1)``, ``gamma in (0, alpha)``, ``beta, delta > 0``, (3.5).

    (3.5) is ``beta delta < ((1 - alpha)^2 - (alpha - gamma)^2) / 4``, which needs
    ``gamma > 2 alpha - 1``.  Boundary: ``beta delta = bound (1 - 10^-s)``, or ``gamma`` within
    ``10^-s`` of ``alpha`` or of ``2 alpha - 1``; outside: ``beta delta = bound (1 + 10^-s)``, or
    ``gamma = alpha (1 + 10^-s)``, or ``alpha = 1``.  ``violated`` is decided by
    :func:`estimators.efra.feasibility`.
    """
    from estimators import efra as _efra

    region = region or draw(st.sampled_from(["inside", "boundary", "outside"]))
    alpha = draw(_inside(0.0, 1.0))
    g_lo = max(0.0, 2.0 * alpha - 1.0)
    aim = ""
    if region == "boundary" and draw(st.booleans()):
        s = draw(st.floats(1.0, 12.0))
        if draw(st.booleans()):
            gamma, aim = alpha - (alpha - g_lo) * 10.0**-s, "gamma near alpha"
        else:
            gamma, aim = g_lo + (alpha - g_lo) * 10.0**-s, "gamma near 2 alpha - 1"
    else:
        gamma = draw(_inside(g_lo, alpha))
    bound = ((1.0 - alpha) ** 2 - (alpha - gamma) ** 2) / 4.0
    if region == "inside":
        bd = bound * draw(st.floats(1e-6, 0.99))
    elif region == "boundary":
        if not aim:
            aim = "(3.5)"
            bd = bound * (1.0 - 10.0 ** -draw(st.floats(1.0, 12.0)))
        else:
            bd = bound * draw(st.floats(1e-6, 0.99))
    else:
        kind = draw(st.sampled_from(["(3.5)", "gamma >= alpha", "alpha = 1"]))
        aim = kind
        if kind == "(3.5)":
            bd = max(bound, 1e-300) * (1.0 + 10.0 ** -draw(st.floats(1.0, 12.0)))
        elif kind == "gamma >= alpha":
            gamma = alpha * (1.0 + 10.0 ** -draw(st.floats(1.0, 12.0)))
            bd = draw(log_uniform(1e-8, 1e-2))
        else:
            alpha, bd = 1.0, draw(log_uniform(1e-8, 1e-2))
    bd = max(bd, 1e-300)
    beta, delta = _split(draw, bd)
    vals = {"alpha": float(alpha), "gamma": float(gamma), "beta": float(beta), "delta": float(delta)}
    bad = tuple(_efra.feasibility(**vals))
    return ParameterSet(vals, region, bad, aim)


def power_of_two_in(lo: float, hi: float) -> float:
    """A power of two in ``[lo, hi]`` (the one nearest the geometric mean), or the one nearest ``lo``."""
    mid = math.sqrt(lo * hi)
    j = math.floor(math.log2(mid))
    for c in (2.0**j, 2.0 ** (j + 1), 2.0 ** (j - 1)):
        if lo <= c <= hi:
            return c
    return 2.0 ** math.ceil(math.log2(lo))


@st.composite
def initial_covariances(draw: st.DrawFn, n: int, kind: str = "any", *, max_cond: float = 1e12) -> np.ndarray:
    """``P_0`` of a profile (:mod:`oracles.conformance.profiles`): ``"any"`` (:func:`pd_matrices`),
    ``"scaled-identity"`` (``2^j I``, ``j`` in ``[-20, 20]``: ``c`` and ``1/c`` exact) or
    ``"diagonal"`` (positive entries spread over up to ``max_cond``, off-diagonal exactly 0)."""
    if kind == "scaled-identity":
        return 2.0 ** draw(st.integers(-20, 20)) * np.eye(n)
    if kind == "diagonal":
        lo = draw(st.floats(-6.0, 6.0).map(lambda u: float(10.0**u)))
        cond = draw(condition_numbers(max_cond))
        t = draw(st.lists(st.floats(0.0, 1.0), min_size=n, max_size=n))
        d = np.array([lo * cond**x for x in t])
        if n > 1:
            d[0], d[-1] = lo, lo * cond
        return np.diag(d)
    return draw(pd_matrices(n, max_cond=max_cond))


@st.composite
def spd_in(draw: st.DrawFn, n: int, lo: float, hi: float, region: str, rotate: bool = True) -> np.ndarray:
    """SPD with eigenvalues in ``[lo, hi]`` (often exactly at the ends), or one just outside."""
    eig = []
    for _ in range(n):
        k = draw(st.sampled_from(["inside", "lo", "hi"]))
        eig.append(lo if k == "lo" else hi if k == "hi" else draw(_inside(lo, hi)) if hi > lo else lo)
    if region == "outside":
        s = 10.0 ** -draw(st.floats(1.0, 9.0))
        i = draw(st.integers(0, n - 1))
        eig[i] = lo * (1.0 - s) if draw(st.booleans()) else hi * (1.0 + s)
    if not rotate:
        return np.diag(np.array(eig, dtype=float))
    Q = draw(orthogonal_matrices(n))
    P = (Q * np.array(eig)) @ Q.T
    return 0.5 * (P + P.T)


def efra_initial(n: int, sigma: float, nu: float, region: str = "inside") -> st.SearchStrategy[np.ndarray]:
    """``P0`` with ``sigma I <= P0 <= nu I`` (3.8) -- eigenvalues often exactly at the ends -- or,
    for ``region="outside"``, one eigenvalue a relative ``1e-9 .. 1e-1`` beyond an end."""
    return spd_in(n, sigma, nu, region)


@st.composite
def mrls_parameters(draw: st.DrawFn, region: str | None = None) -> ParameterSet:
    """MRLS parameters (section 3.5) inside, near the boundary of, or just outside its hypotheses
    ``beta, delta > 0``, ``gamma in [1, 3/2)``, (3.12) ``gamma + 2 beta delta < 3/2`` and
    ``alpha in (0, alpha_bar)`` (3.13).

    Boundary: ``gamma`` near 3/2, ``beta delta`` within ``10^-s`` of the bound of (3.12), or
    ``alpha = alpha_bar (1 - 10^-s)``; outside: ``alpha = alpha_bar (1 + 10^-s)``,
    ``beta delta`` beyond (3.12), or ``gamma = 3/2``.  ``violated`` is decided by
    :func:`estimators.mrls.feasibility`.
    """
    from estimators import mrls as _mrls

    region = region or draw(st.sampled_from(["inside", "boundary", "outside"]))
    aim = ""
    if region == "boundary" and draw(st.booleans()):
        gamma, aim = 1.5 - 0.5 * 10.0 ** -draw(st.floats(1.0, 12.0)), "gamma near 3/2"
    else:
        gamma = 1.0 if draw(st.integers(0, 3)) == 0 else draw(_inside(1.0, 1.5))
    bound = (1.5 - gamma) / 2.0
    t = draw(st.floats(1e-6, 0.99))
    outside_kind = draw(st.sampled_from(["alpha > alpha_bar", "(3.12)", "gamma = 3/2"])) if region == "outside" else ""
    if region == "boundary" and not aim and draw(st.booleans()):
        t, aim = 1.0 - 10.0 ** -draw(st.floats(1.0, 12.0)), "beta*delta near (3.12)"
    if outside_kind == "(3.12)":
        t = 1.0 + 10.0 ** -draw(st.floats(1.0, 12.0))
    if outside_kind == "gamma = 3/2":
        gamma, bound = 1.5, 1e-6
    beta, delta = _split(draw, max(bound * t, 1e-300))
    ab = float(_mrls.alpha_bar(gamma, beta, delta))
    if not (np.isfinite(ab) and ab > 0):
        ab = 0.5
    if region == "boundary" and not aim:
        alpha, aim = ab * (1.0 - 10.0 ** -draw(st.floats(1.0, 12.0))), "alpha near alpha_bar"
    elif outside_kind == "alpha > alpha_bar":
        alpha = ab * (1.0 + 10.0 ** -draw(st.floats(1.0, 12.0)))
    else:
        alpha = draw(_inside(0.0, ab))
    aim = aim or outside_kind
    vals = {"alpha": float(alpha), "gamma": float(gamma), "beta": float(beta), "delta": float(delta)}
    bad = tuple(_mrls.feasibility(**vals))
    return ParameterSet(vals, region, bad, aim)


def mrls_initial(n: int, lo: float, hi: float, region: str = "inside") -> st.SearchStrategy[np.ndarray]:
    """``P0`` with ``sigma(alpha) I <= P0 <= sigma(0) I`` (3.16), or one eigenvalue just outside."""
    return spd_in(n, lo, hi, region)


# -- forgetting laws and matrices -----------------------------------------------------------------
def forgetting_laws(
    scale: float = 1.0, kinds: tuple[str, ...] = ("saturated", "windowed", "power")
) -> st.SearchStrategy[Any]:
    """The laws of :mod:`estimators.forgetting`: (4.28) ``SaturatedResidual(eta, gamma)``, (4.29) =
    (6.36) ``WindowedResidual(eta, gamma, tau, threshold)`` and (5.1) ``ResidualPower(eta, alpha)``.

    ``scale`` is the size of the residuals the law will see: the saturation level ``gamma`` is
    drawn log-uniformly within ``scale * [0.1, 10]`` and the threshold of (4.29) is 1 as printed or
    ``scale * [0, 1.5]`` with ``gamma`` within ``10^[-1, 1.5]`` of it, so every regime -- below
    the threshold, active and unsaturated, saturated -- is reached; ``eta`` is log-uniform in
    ``[1e-2, 10]`` (``[1e-3, 1]`` divided by ``scale**alpha`` for (5.1), whose rate grows like a
    power of the residual)."""
    from estimators import forgetting as F

    s = float(scale) if scale > 0 and np.isfinite(scale) else 1.0
    eta = log_uniform(1e-2, 10.0)
    gam = log_uniform(0.1 * s, 10.0 * s)
    thr = st.one_of(st.just(1.0), st.floats(0.0, 1.5).map(lambda t: t * s))
    power = st.one_of(st.just(2.0), st.just(1.0), st.floats(0.25, 4.0))
    windowed = st.tuples(eta, thr, st.integers(1, 20), st.floats(-1.0, 1.5)).map(
        lambda a: F.WindowedResidual(a[0], max(a[1], 0.1 * s) * 10.0 ** a[3], a[2], a[1])
    )
    parts = {
        "saturated": st.builds(F.SaturatedResidual, eta, gam),
        "windowed": windowed,
        "power": power.flatmap(
            lambda a: st.builds(F.ResidualPower, log_uniform(1e-3, 1.0).map(lambda e: e / s**a), st.just(a))
        ),
    }
    return st.one_of(*(parts[k] for k in kinds))


MATRIX_KINDS = ("scalar", "identity", "orthogonal", "symmetric", "nonsymmetric", "near-singular", "mixed")


def _one_B(rng: np.random.Generator, n: int, kind: str, lam: float, cond: float) -> np.ndarray:
    if kind == "scalar":
        return np.eye(n) / np.sqrt(lam)
    if kind == "identity":
        return np.eye(n)
    U, _ = np.linalg.qr(rng.standard_normal((n, n)))
    if kind == "orthogonal":
        return U * rng.uniform(0.9, 1.12, n)
    if kind == "symmetric":
        d = np.where(rng.random(n) < 0.5, 1.0, 1.0 / np.sqrt(lam))
        B = (U * d) @ U.T
        return 0.5 * (B + B.T)
    if kind == "nonsymmetric":
        return np.eye(n) + 0.1 * rng.standard_normal((n, n)) / np.sqrt(n)
    if kind == "near-singular":
        V, _ = np.linalg.qr(rng.standard_normal((n, n)))
        s = np.ones(n)
        s[-1] = 1.0 / cond
        return (U * s) @ V.T
    raise ValueError(kind)


@st.composite
def forgetting_matrices(
    draw: st.DrawFn, n: int, K: int, *, kinds: tuple[str, ...] = MATRIX_KINDS
) -> tuple[np.ndarray, str]:
    """Per-step forgetting matrices ``B_k`` (``(K, n, n)``) and the kind drawn.

    ``"scalar"``: ``lam^{-1/2} I`` (CRF); ``"identity"``; ``"orthogonal"``: ``U_k diag(s)``,
    ``s`` in ``[0.9, 1.12]``; ``"symmetric"``: VDF-like ``U diag(1 or lam^{-1/2}) U^T``;
    ``"nonsymmetric"``: ``I + 0.1 G``; ``"near-singular"``: one step with ``kappa(B_k)`` up to
    ``1e8``; ``"mixed"``: a kind per step.  All nonsingular.
    """
    kind = draw(st.sampled_from(kinds))
    lam = draw(forgetting_factors(0.5))
    cond = draw(log_uniform(10.0, 1e8))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    simple = [k for k in MATRIX_KINDS if k not in ("mixed", "near-singular")]
    out = np.empty((K, n, n))
    at = int(rng.integers(0, max(K, 1)))
    for k in range(K):
        kk = kind
        if kind == "mixed":
            kk = simple[int(rng.integers(0, len(simple)))]
        elif kind == "near-singular" and k != at:
            kk = "orthogonal"
        out[k] = _one_B(rng, n, kk, lam, cond)
    return out, kind


@st.composite
def singular_R_problems(draw: st.DrawFn, n: tuple[int, int] = (2, 3), length: tuple[int, int] = (2, 8)) -> dict:
    """Dyadic problems whose Theorem-7 ``R_k`` is *exactly* singular at some step.

    ``P_0 = 4^m I``, ``phi_0 = 2^-m e_i`` (so ``A_0 = P_1^{-1} = 4^-m I + 4^-m e_i e_i^T``) and
    ``B_1`` a permutation swapping ``i`` and ``j``: then ``R_1 = 4^-m I + M_1 - A_0`` has
    ``R_1 e_i = 0``.  Later steps use signed permutations with power-of-two scalings and dyadic data
    (all exact in float64).  Returns ``theta0, P0, phis, ys, B`` and ``ranks`` (the ranks of
    ``R_k``, decided by the exact reference).
    """
    from oracles.numerics import reference as R
    nn = draw(st.integers(*n))
    K = draw(st.integers(*length))
    m = draw(st.integers(-2, 2))
    i, j = draw(st.permutations(list(range(nn))))[:2]
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    P0 = np.eye(nn) * 4.0**m
    phis = np.zeros((K, 1, nn))
    phis[0, 0, i] = 2.0**-m
    for k in range(1, K):
        phis[k, 0] = rng.integers(-4, 5, nn) / 4.0
    ys = rng.integers(-8, 9, (K, 1)) / 4.0
    theta0 = rng.integers(-4, 5, nn) / 2.0
    Bs = np.empty((K, nn, nn))
    Bs[0] = np.eye(nn)
    if K > 1:
        perm = np.arange(nn)
        perm[i], perm[j] = j, i
        Bs[1] = np.eye(nn)[perm]
    for k in range(2, K):
        perm = rng.permutation(nn)
        Bs[k] = np.eye(nn)[perm] * (2.0 ** rng.integers(-1, 2, nn)) * rng.choice([-1.0, 1.0], nn)
    traj = R.run(R.MatrixForgetting(theta0, P0, B=Bs, backend="exact"), phis, ys)
    ranks = [int(r) for r in traj.extras["rank_R"]]
    return {"theta0": theta0, "P0": P0, "phis": phis, "ys": ys, "B": Bs, "ranks": ranks}


def vdf_rules(scale: float = 1.0) -> st.SearchStrategy[Any]:
    """``estimators.matrix.VDF(lam, eps=...)``: ``lam`` from :func:`forgetting_factors` (near 0 and 1,
    and 1), ``eps`` log-uniform within ``1e-6 .. 2`` times ``scale`` (the regressors' size), so
    that excited and unexcited directions both occur."""
    from estimators.matrix import VDF

    return st.builds(VDF, forgetting_factors(1e-2), eps=log_uniform(1e-6 * scale, 2.0 * scale))


def vrdf_rules(scale: float = 1.0, residual_scale: float = 1.0) -> st.SearchStrategy[Any]:
    """``estimators.matrix.VRDF(beta, eps=...)`` with ``beta`` a constant in ``[1, 10]`` or a law of
    :func:`forgetting_laws` (for residuals of size ``residual_scale``); ``eps`` as for
    :func:`vdf_rules`."""
    from estimators.matrix import VRDF

    return st.builds(
        VRDF,
        st.one_of(st.floats(1.0, 10.0), forgetting_laws(residual_scale)),
        eps=log_uniform(1e-6 * scale, 2.0 * scale),
    )


# -- sequential-cost gradient descent ----------------------------------------------------------------
@st.composite
def windows(draw: st.DrawFn, K: int, max_window: int = 6) -> Any:
    """SGD windows: a constant ``l`` (``l_k = min(l, k)``) or per-step integers ``l_k in [0, k]``."""
    if draw(st.booleans()):
        return draw(st.integers(0, max_window))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    top = draw(st.integers(0, max_window))
    return np.array([int(rng.integers(0, min(k, top) + 1)) for k in range(K)], dtype=float)


@st.composite
def step_sizes(draw: st.DrawFn, lambda_max: np.ndarray) -> tuple[Any, str]:
    """SGD step sizes for Hessians with the given ``lambda_max(A_k)`` (per step): a constant
    ``c / max_k lambda_max`` (``c`` in ``(0, 1]``, i.e. within (8.14), or in ``(1, 2.5]``, beyond
    it), per-step ``c_k / lambda_max(A_k)``, or the rule ``InverseLambdaMax(c)``."""
    from estimators.sgd import InverseLambdaMax

    kind = draw(st.sampled_from(["constant", "rule", "sequence", "beyond"]))
    top = float(np.max(lambda_max)) if lambda_max.size and np.max(lambda_max) > 0 else 1.0
    if kind == "constant":
        return draw(st.floats(1e-3, 1.0)) / top, kind
    if kind == "beyond":
        return draw(st.floats(1.0, 2.5)) / top, kind
    if kind == "rule":
        return InverseLambdaMax(draw(st.one_of(st.just(1.0), st.floats(0.01, 1.0)))), kind
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    lm = np.where(lambda_max > 0, lambda_max, 1.0)
    return rng.uniform(0.01, 1.0, lambda_max.shape[0]) / lm, kind

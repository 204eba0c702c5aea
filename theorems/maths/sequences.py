"""Hypothesis strategies of *exact* regressor and forgetting-rate sequences for recursion claims.

The float strategies of :mod:`oracles.strategies` (PE, losing-PE, rank-deficient, tiny, huge and
vanishing regressors; forgetting rates exactly 1, near 1, large, with convergent and divergent
products) are the shared source; this module turns them into exact rationals (floats convert
exactly) and adds the exact families a rigorous check needs and floats cannot give:

* ``"cyclic"`` -- persistently exciting by construction: the rows cycle through the directions of
  a rational orthogonal basis (a Cayley transform of a small integer skew matrix) with gains
  spread over up to ``spread`` decades, so every ``N + 1 >= ceil(n/p)`` consecutive terms span
  R^n and the window sums have widely spread eigenvalues;
* ``"subspace"`` -- the same confined to a rational subspace of dimension ``d < n``: exactly
  rank-deficient windows, never persistent;
* ``"integer"`` -- small integer entries (exact zeros, repeated rows, sparse rows);
* ``"oracle"`` -- a draw of :func:`oracles.strategies.regressors` of any kind, made exact.

Every regressor draw is a dict ``{"phis": K x p x n Fractions, "N": window, "alpha": lower
bound, "kind": ...}``: ``alpha`` is a rational *candidate* lower bound of (4.16): the largest
window eigenvalue in float64, as a simple rational when that one is exactly valid, else a dyadic
just below it, scaled by a drawn factor in (0, 1] (reaching 1, where the bound is tight); a check
must verify it exactly (:func:`pe_lower_bound_holds`) and treat a failure as
"outside the hypotheses", never trust it.

:func:`forgetting_rates` draws exact ``beta_0..beta_{K-1}`` of the kinds of
:func:`oracles.strategies.forgetting_rates` plus ``"near-one"`` at ``1 + 2^-k`` (k up to 60),
``"huge"`` (up to 10^3), ``"convergent"`` with a closed-form product and ``"below-one"``
(``beta_k in (0, 1)``, outside the ``beta_k >= 1`` hypotheses, for the theorems that allow any
``beta_k > 0``).
"""

from __future__ import annotations

import math
from fractions import Fraction
from functools import cache
from typing import Any

import numpy as np
from hypothesis import strategies as st

from oracles import exact_strategies as S
from oracles import strategies as OS
from oracles.numerics.exact import cayley, to_fractions

__all__ = [
    "REGRESSOR_KINDS",
    "RATE_KINDS",
    "rational_orthogonal",
    "regressor_sequences",
    "forgetting_rates",
    "window_sums",
    "pe_lower_bound_holds",
    "pe_upper_bound_holds",
    "float_alpha",
    "spd_matrices",
    "vectors",
]

REGRESSOR_KINDS = ("cyclic", "subspace", "integer", "oracle")
_ALPHA_T = st.one_of(st.just(Fraction(1)), S.interval(0, 1, hi_closed=True))
RATE_KINDS = ("one", "constant", "near-one", "large", "huge", "convergent", "divergent", "mixed", "oracle")


def _F(x: Any) -> Fraction:
    return Fraction(x)


def rational_orthogonal(skew: list[int], n: int) -> list[list[Fraction]]:
    """A rational orthogonal ``n x n`` matrix: the Cayley transform ``(I - K)(I + K)^{-1}`` of the
    skew matrix with upper-triangle entries ``skew``."""
    return to_fractions(cayley(skew, n))


def window_sums(phis: list[list[list[Fraction]]], N: int) -> list[np.ndarray]:
    """Float64 window sums ``sum_{i=0}^N phi_{i+j}^T phi_{i+j}`` over the complete windows."""
    A = np.array([[[float(v) for v in r] for r in ph] for ph in phis], dtype=float)
    if A.ndim != 3:
        return []
    S_ = np.einsum("kpi,kpj->kij", A, A)
    return [S_[j : j + N + 1].sum(axis=0) for j in range(S_.shape[0] - N)]


def float_alpha(phis: list[list[list[Fraction]]], N: int) -> float:
    """Float64 estimate of the largest lower bound of (4.16) on the complete windows (0 if none)."""
    W = window_sums(phis, N)
    if not W:
        return 0.0
    return float(min(np.linalg.eigvalsh(0.5 * (w + w.T))[0] for w in W))


def pe_lower_bound_holds(phis: list[list[list[Fraction]]], N: int, alpha: Fraction) -> bool:
    """Exactly: ``alpha I <= sum_{i=0}^N phi_{i+j}^T phi_{i+j}`` for every complete window ``j``."""
    from oracles.numerics.exact import is_psd, qmat

    K = len(phis)
    if K < N + 1:
        return False
    Ss = [qmat(ph).transpose() * qmat(ph) for ph in phis]
    n = Ss[0].nrows()
    aI = qmat([[alpha if i == j else 0 for j in range(n)] for i in range(n)])
    for j in range(K - N):
        W = Ss[j]
        for i in range(1, N + 1):
            W = W + Ss[j + i]
        if not is_psd(W - aI):
            return False
    return True


def pe_upper_bound_holds(phis: list[list[list[Fraction]]], N: int, beta: Fraction) -> bool:
    """Exactly: ``sum_{i=0}^N phi_{i+j}^T phi_{i+j} <= beta I`` for every complete window ``j`` (4.17)."""
    from oracles.numerics.exact import is_psd, qmat

    K = len(phis)
    Ss = [qmat(ph).transpose() * qmat(ph) for ph in phis]
    n = Ss[0].nrows()
    bI = qmat([[beta if i == j else 0 for j in range(n)] for i in range(n)])
    for j in range(max(0, K - N)):
        W = Ss[j]
        for i in range(1, N + 1):
            W = W + Ss[j + i]
        if not is_psd(bI - W):
            return False
    return True


def _dyadic_below(x: float, bits: int = 40) -> Fraction:
    """A dyadic rational with ``bits`` significant bits strictly below the float ``x`` (0 if x <= 0)."""
    if not math.isfinite(x) or x <= 0:
        return Fraction(0)
    m, ex = math.frexp(x)
    mant = math.floor(m * 2**bits) - 1
    return Fraction(mant) * Fraction(2) ** (ex - bits)


@cache
def _interval(lo: Fraction, hi: Fraction, lo_closed: bool = False, hi_closed: bool = False) -> Any:
    return S.interval(lo, hi, lo_closed=lo_closed, hi_closed=hi_closed)


@cache
def _ints(lo: int, hi: int) -> Any:
    return st.integers(lo, hi)


@cache
def _os_regressors(n: int, p: int, length: tuple[int, int], window: tuple[int, int]) -> Any:
    return OS.regressors(n, p=p, length=length, window=window)


@cache
def _sampled(values: tuple[Any, ...]) -> Any:
    return st.sampled_from(values)


@cache
def _int_lists(lo: int, hi: int, size: int) -> Any:
    return st.lists(st.integers(lo, hi), min_size=size, max_size=size)


@cache
def _int_phis(n: int, p: int, K: int) -> Any:
    ent = st.integers(-3, 3).map(Fraction)
    return st.lists(st.lists(st.lists(ent, min_size=n, max_size=n), min_size=p, max_size=p), min_size=K, max_size=K)


@cache
def _eig_lists(n: int, decades: int) -> Any:
    e = st.one_of(
        st.just(Fraction(1)),
        st.integers(-decades, decades).map(lambda k: Fraction(10) ** k),
        st.tuples(st.integers(1, 9), st.integers(-decades, decades - 1)).map(lambda t: t[0] * Fraction(10) ** t[1]),
    )
    return st.lists(e, min_size=n, max_size=n)


@cache
def _gain(spread: int) -> st.SearchStrategy[Fraction]:
    return st.one_of(
        st.sampled_from([Fraction(1), Fraction(2), Fraction(1, 2), Fraction(3)]),
        st.integers(-spread, spread).map(lambda e: Fraction(10) ** e),
        _interval(Fraction(1, 4), Fraction(4)),
    )


@cache
@st.composite
def _cyclic(draw: Any, n: int, p: int, length: tuple[int, int], window: tuple[int, int], spread: int, d: int | None):
    dim = n if d is None else d
    N_min = max(0, math.ceil(dim / p) - 1)
    N = max(draw(_ints(*window)), N_min)
    K = draw(_ints(max(length[0], 1), max(length[1], 1)))
    skew = draw(_int_lists(-2, 2, n * (n - 1) // 2))
    Q = rational_orthogonal(skew, n)
    gains = [draw(_gain(spread)) for _ in range(dim)]
    basis = [[gains[j] * Q[j][c] for c in range(n)] for j in range(dim)]
    if dim == 0:
        basis = [[Fraction(0)] * n]
    offset = draw(_ints(0, max(0, dim - 1)))
    mix = draw(_sampled((Fraction(0), Fraction(0), Fraction(1, 3), Fraction(1))))
    phis = []
    for k in range(K):
        ph = []
        for r in range(p):
            j = (k * p + r + offset) % max(dim, 1)
            row = list(basis[j])
            if mix and dim > 1:  # a little of the next direction: windows stay spanning
                nxt = basis[(j + 1) % dim]
                row = [a + mix * b for a, b in zip(row, nxt)]
            ph.append(row)
        phis.append(ph)
    return {"phis": phis, "N": N, "kind": "cyclic" if d is None else f"subspace(d={dim})"}


@cache
@st.composite
def _integer(draw: Any, n: int, p: int, length: tuple[int, int], window: tuple[int, int]):
    K = draw(_ints(max(length[0], 1), max(length[1], 1)))
    N = draw(_ints(*window))
    phis = draw(_int_phis(n, p, K))
    return {"phis": phis, "N": N, "kind": "integer"}


@cache
@st.composite
def _oracle(draw: Any, n: int, p: int, length: tuple[int, int], window: tuple[int, int]):
    seq = draw(_os_regressors(n, p, length, window))
    phis = [[[_F(float(v)) for v in r] for r in ph] for ph in seq.phis]
    return {"phis": phis, "N": int(seq.window or 0), "kind": f"oracle:{seq.kind}"}


@cache
@st.composite
def regressor_sequences(
    draw: Any,
    n: int | tuple[int, int] = (1, 3),
    p: int | tuple[int, int] = (1, 2),
    *,
    length: tuple[int, int] = (1, 24),
    window: tuple[int, int] = (0, 6),
    kinds: tuple[str, ...] = REGRESSOR_KINDS,
    spread: int = 3,
) -> dict[str, Any]:
    """Exact regressor sequences (see the module docstring); ``n``, ``p`` fixed or drawn from a range."""
    nn = n if isinstance(n, int) else draw(_ints(*n))
    pp = p if isinstance(p, int) else draw(_ints(*p))
    kind = draw(_sampled(tuple(kinds)))
    if kind == "cyclic":
        out = draw(_cyclic(nn, pp, length, window, spread, None))
    elif kind == "subspace":
        d = draw(_ints(0, nn - 1)) if nn > 1 else 0
        out = draw(_cyclic(nn, pp, length, window, spread, d))
    elif kind == "integer":
        out = draw(_integer(nn, pp, length, window))
    else:
        out = draw(_oracle(nn, pp, length, window))
    a = float_alpha(out["phis"], out["N"])
    t = draw(_ALPHA_T)
    simple = Fraction(a).limit_denominator(1000) if a > 0 else Fraction(0)
    if simple > 0 and pe_lower_bound_holds(out["phis"], out["N"], simple):
        base = simple  # the exact largest bound is often a simple rational: prefer it (tight, readable witnesses)
    else:
        base = _dyadic_below(a)
    out["alpha"] = base * t
    out["n"], out["p"] = nn, pp
    return out


@cache
def _one_or(hi: Fraction) -> Any:
    return st.one_of(st.just(Fraction(1)), S.interval(1, hi, hi_closed=True))


@cache
def _two_or_interval() -> Any:
    return st.one_of(st.just(Fraction(2)), S.interval(1, 50, hi_closed=True))


def _closed_convergent(R: Fraction, decay: str, K: int, e: int) -> list[Fraction]:
    """beta_k = rho_k / rho_{k-1} for rho_k = R - (R - 1) h_k (h_{-1} = 1, h decreasing to 0):
    the product converges to R exactly, and rho_k is rational in closed form."""

    def h(k: int) -> Fraction:
        return Fraction(1, (k + 2) ** e) if decay == "power" else Fraction(1, 2 ** (e * (k + 1)))

    rho = [R - (R - 1) * h(k) for k in range(-1, K)]
    return [rho[i + 1] / rho[i] for i in range(K)]


@cache
@st.composite
def forgetting_rates(
    draw: Any,
    length: int,
    *,
    kinds: tuple[str, ...] = RATE_KINDS,
    allow_below_one: bool = False,
    max_beta: int = 10,
) -> list[Fraction]:
    """Exact ``beta_0, ..., beta_{length-1}`` (``>= 1`` unless ``allow_below_one``)."""
    ks = kinds + (("below-one",) if allow_below_one else ())
    kind = draw(_sampled(tuple(ks)))
    K = int(length)
    if kind == "one":
        return [Fraction(1)] * K
    if kind == "constant":
        g = draw(_one_or(Fraction(max_beta)))
        return [g] * K
    if kind == "near-one":
        e = draw(_ints(1, 60))
        return [1 + Fraction(1, 2**e)] * K
    if kind == "large":
        return [Fraction(max_beta)] * K
    if kind == "huge":
        return [Fraction(draw(_sampled((100, 1000))))] * K
    if kind == "convergent":
        R = draw(_two_or_interval())
        return _closed_convergent(R, draw(_sampled(("power", "geometric"))), K, draw(_ints(1, 3)))
    if kind == "divergent":
        return [Fraction(1)] + [1 + Fraction(1, k) for k in range(1, K)]
    if kind == "below-one":
        return [draw(_interval(Fraction(0), Fraction(1), False, True)) for _ in range(K)]
    if kind == "oracle":
        arr = draw(OS.forgetting_rates(max(K, 1), max_beta=float(max_beta)))
        return [_F(float(v)) for v in arr[:K]]
    return [draw(_interval(Fraction(1), Fraction(max_beta), True, True)) for _ in range(K)]


@cache
@st.composite
def spd_matrices(draw: Any, n: int, *, decades: int = 3) -> list[list[Fraction]]:
    """Exact symmetric positive-definite ``n x n`` matrices ``Q diag(d) Q^T`` (``Q`` rational
    orthogonal) with eigenvalues ``d_i`` spread log-uniformly over ``10^-decades .. 10^decades``,
    the identity and repeated eigenvalues included."""
    d = draw(_eig_lists(n, decades))
    skew = draw(_int_lists(-2, 2, n * (n - 1) // 2))
    Q = rational_orthogonal(skew, n)
    return [[sum(Q[i][m] * d[m] * Q[j][m] for m in range(n)) for j in range(n)] for i in range(n)]


@cache
def vectors(n: int, *, scale_exp: int = 3) -> st.SearchStrategy[list[Fraction]]:
    """Exact vectors of length ``n``: zero, sparse, small integers and entries spread over decades."""
    return S.row(n, scale_exp=scale_exp, allow_zero=True)

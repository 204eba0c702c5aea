"""Window sums of a regressor prefix and the windows of the proofs' constructions (a leaf of the
excitation package: the evidence on prefixes and the constructions both use it).

* :func:`lam_lower` -- a certified lower bound of ``lambda_min`` of a window sum;
* :func:`greedy_windows` -- the greedy BIP of Theorem 12's proof: consecutive windows, each closed as
  soon as its sum reaches ``eps I``;
* :func:`theorem11_windows` -- the windows (7.16) of Theorem 11's proof.
"""

from __future__ import annotations

from fractions import Fraction
from typing import Any

import flint
import numpy as np

from oracles.excitation import linalg as L
from oracles.excitation.kernel import _add, _sub
from oracles.excitation.sequences import Prefix

__all__ = ["lam_lower", "ge", "cumulative", "window_sum", "greedy_windows", "theorem11_windows", "q_text"]


def q_text(x: Fraction) -> str:
    """Text of a rational lower bound, shortened (rounded down) when it has more than 60 bits."""
    if max(x.numerator.bit_length(), x.denominator.bit_length()) > 60:
        s = 10**12
        x = Fraction((x * s).__floor__(), s)
    return str(x.numerator) if x.denominator == 1 else f"{x.numerator}/{x.denominator}"


def ge(W: Any, alpha: Fraction) -> bool:
    """``W >= alpha I``: exactly for rational ``W``; for Arb ``W``, certified ``W - alpha I > 0``
    (a tie on balls counts as not shown)."""
    if isinstance(W, flint.arb_mat):
        return L.arb_ge(W, alpha) is True
    return L.loewner_ge(W, alpha)


def lam_lower(W: Any) -> Fraction:
    """A certified rational lower bound of ``lambda_min(W)`` (0 when none positive is shown)."""
    if not isinstance(W, flint.arb_mat):
        lo, _ = L.lambda_min_bounds(W)
        return max(lo, Fraction(0))
    F = np.array([[float(W[i, j].mid()) for j in range(W.ncols())] for i in range(W.nrows())])
    est = float(np.linalg.eigvalsh(0.5 * (F + F.T))[0])
    if est <= 0:
        return Fraction(0)
    c = L.short_rational_below(est * (1 - 1e-9))
    for _ in range(40):
        if c > 0 and L.arb_ge(W, c) is True:
            return c
        c = c / 2
    return Fraction(0)


def _lam_max_upper(W: Any) -> Fraction:
    if isinstance(W, flint.arb_mat):
        F = np.array([[float(W[i, j].mid()) for j in range(W.ncols())] for i in range(W.nrows())])
        est = float(np.linalg.eigvalsh(0.5 * (F + F.T))[-1])
        c = Fraction(est * (1 + 1e-9) + 1e-300)
        for _ in range(60):
            cI = L.to_arb(L.scale(c, L.eye(W.nrows())))
            if L.arb_ge(cI - W, 0) is True:
                return c
            c *= 2
        raise ArithmeticError("no certified upper bound of lambda_max")
    lo, _ = L.lambda_min_bounds(L.scale(-1, W))
    return -lo


def cumulative(pre: Prefix) -> list[Any]:

    out: list[Any] = [L.zeros(pre.n)]
    for M in pre.mats:
        out.append(_add(out[-1], M))
    return out


def window_sum(cum: list[Any], a: int, b: int) -> Any:
    return _sub(cum[b + 1], cum[a])


def greedy_windows(pre: Prefix, eps: Fraction) -> list[tuple[int, int]]:
    """Consecutive windows from 0, each the shortest whose sum is ``>= eps I`` (the last, which
    does not reach it, is left out)."""
    cum = cumulative(pre)
    out = []
    a = 0
    for b in range(pre.K):
        if ge(window_sum(cum, a, b), eps):
            out.append((a, b))
            a = b + 1
    return out


def theorem11_windows(pre: Prefix, eps: Fraction) -> list[tuple[int, int]]:
    """The windows of Theorem 11's proof (7.16) on the prefix: ``U_0 = 0..m_0`` with ``m_0`` the
    first index where ``h_m = lambda_min(sum_{j<=m} S_j) >= eps``; then ``U_{k+1} = E+1..m_{k+1}``
    with ``E = max U_k`` and ``m_{k+1} = max(M, E + 1)``, ``M`` the first ``m`` with
    ``h_m >= lambda_max(sum_{j<=E} S_j) + eps`` (certified bounds of ``h`` from below and of
    ``lambda_max`` from above, so every window is a valid (7.16) window)."""
    cum = cumulative(pre)
    h = [lam_lower(cum[m + 1]) for m in range(pre.K)]
    out = []
    m0 = next((m for m in range(pre.K) if h[m] >= eps), None)
    if m0 is None:
        return out
    out.append((0, m0))
    E = m0
    while True:
        target = _lam_max_upper(cum[E + 1]) + eps
        M = next((m for m in range(E + 1, pre.K) if h[m] >= target), None)
        if M is None:
            return out
        m_next = max(M, E + 1)
        out.append((E + 1, m_next))
        E = m_next

"""Exact propagation of the mean and covariance of a linear recursion driven by white noise.

For ``x_{k+1} = F_k x_k + G_k w_k + c_k`` with ``E x_0 = m_0``, ``var(x_0) = Sigma_0`` and
``w_k`` zero-mean, uncorrelated with ``x_0`` and with each other, ``var(w_k) = V_k``,

    m_{k+1} = F_k m_k + c_k,            Sigma_{k+1} = F_k Sigma_k F_k^T + G_k V_k G_k^T.

These are identities of second moments (no Gaussianity needed); when ``x_0`` and ``w_k`` are
jointly Gaussian, ``x_k ~ N(m_k, Sigma_k)`` (Lemma 3 of chapter 4).  The recursion runs in any
flint matrix type supporting ``*``, ``+`` and ``transpose()``: exact rationals (``fmpq_mat``, no
rounding at all) or Arb balls (``arb_mat``, certified enclosures for long horizons where exact
denominators grow).  It is independent of every closed form a claim prints, so the claims of
consistency (Theorem 2, Theorem 6, Corollary 4.2) can be compared with it.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import flint

__all__ = ["Moments", "propagate", "to_arb"]


@dataclass(frozen=True)
class Moments:
    """Means ``m_0..m_K`` and covariances ``Sigma_0..Sigma_K`` of a propagated recursion."""

    means: tuple[Any, ...]
    covariances: tuple[Any, ...]

    def __len__(self) -> int:
        return len(self.covariances)


def to_arb(A: Any) -> flint.arb_mat:
    """An ``arb_mat`` from an ``fmpq_mat`` (exact entries become balls at the working precision)."""
    if isinstance(A, flint.arb_mat):
        return A
    return flint.arb_mat(A)


def propagate(
    F: Sequence[Any],
    G: Sequence[Any],
    Sigma0: Any,
    V: Any | Sequence[Any],
    *,
    mean0: Any = None,
    c: Sequence[Any] | None = None,
) -> Moments:
    """Means and covariances of ``x_{k+1} = F_k x_k + G_k w_k + c_k`` for ``k = 0..len(F)-1``.

    Parameters
    ----------
    F, G : sequences of matrices (``n x n`` and ``n x p``), same length ``K``.
    Sigma0 : ``n x n`` covariance of ``x_0``.
    V : the ``p x p`` noise covariance, or a sequence of ``K`` of them.
    mean0 : ``n x 1`` mean of ``x_0`` (default zero).
    c : sequence of ``K`` deterministic inputs ``n x 1`` (default zero).
    """
    K = len(F)
    if len(G) != K:
        raise ValueError(f"F has {K} terms, G has {len(G)}")
    Vs = list(V) if isinstance(V, list | tuple) else [V] * K
    if len(Vs) != K:
        raise ValueError(f"V has {len(Vs)} terms, expected {K}")
    n = Sigma0.nrows()
    zero = type(Sigma0)(n, 1)
    m = mean0 if mean0 is not None else zero
    S = Sigma0
    means, covs = [m], [S]
    for k in range(K):
        Fk, Gk = F[k], G[k]
        m = Fk * m + (c[k] if c is not None else zero)
        S = Fk * S * Fk.transpose() + Gk * Vs[k] * Gk.transpose()
        means.append(m)
        covs.append(S)
    return Moments(tuple(means), tuple(covs))

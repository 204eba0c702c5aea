"""The costs as printed, shared by chapters 2 and 4: the squared Frobenius norm, the residuals and
the CRF cost (4.1) with its regulariser, evaluated exactly (flint ``fmpq_mat``)."""

from __future__ import annotations

from fractions import Fraction
from typing import Any

import flint
from hypothesis import strategies as st

from oracles import exact_strategies as S
from theorems.thesis.common.problems import (
    Q,
    quad,
)


def fro2(A: flint.fmpq_mat) -> flint.fmpq:
    s = Q(0)
    for i in range(A.nrows()):
        for j in range(A.ncols()):
            s += A[i, j] ** 2
    return s


def residual_sq(pr: Any, i: int, th: flint.fmpq_mat) -> flint.fmpq:
    r = pr.ys[i] - pr.phis[i] * th
    return (r.transpose() * r)[0, 0]


# ---- the costs as printed and as read ----------------------------------------------------------------------------
def J41(pr: Any, k: int, lam: flint.fmpq, *, printed: bool, reg_power: int | None = None):
    """(4.1): sum_{i=0}^k lam^{k-i} ||e_k||^2 + lam^{k+1} (theta - theta_0)^T P_0^{-1} (theta - theta_0).

    ``printed``: ``||e_k||`` inside the sum as printed; else ``||e_i||``.  ``reg_power``: the power of
    lam on the regularisation (default ``k + 1`` as printed; ``k`` is (3.1)'s weight)."""
    P0i = pr.P0inv
    rp = k + 1 if reg_power is None else reg_power

    def J(th: flint.fmpq_mat) -> flint.fmpq:
        s = Q(0)
        for i in range(k + 1):
            s += lam ** (k - i) * residual_sq(pr, k if printed else i, th)
        return s + lam**rp * quad(th - pr.theta0, P0i)

    return J


LAM = st.one_of(st.just(Fraction(1)), S.interval(0, 1, hi_closed=True), st.just(Fraction(1, 10**6)))

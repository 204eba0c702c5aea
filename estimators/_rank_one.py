"""The p = 1 rank-one update, written once, with the one record of its coefficients.

CRF (3.3)-(3.4), VRF (4.11)-(4.13) with ``L_k = beta_k P_k``, MRLS (3.17)-(3.18) and EFRA
(3.9)-(3.10) with one output are the same recursion

    s = phi P_k phi^T,   d = c + g s,   e = y - phi theta_k,   u = P_k phi^T
    P_{k+1} = a P_k - (b / d) u u^T  [+ beta I - delta sym(P_k P_k)]
    theta_{k+1} = theta_k + (h / d) e u

with the coefficients of :class:`RankOne` (:func:`crf`, :func:`vrf`, :func:`mrls`, :func:`efra`):

============  ===========  ===========  =====  =====  =====  ==========  ==================
algorithm     ``a``        ``b``        ``c``  ``g``  ``h``  ``kappa``   bounded terms
============  ===========  ===========  =====  =====  =====  ==========  ==================
CRF           ``1/lam``    ``1/lam``    lam    1      1      ``lam``     --
VRF           ``beta``     ``beta^2``   1      beta   beta   ``1/beta``  --
MRLS          ``gamma``    ``alpha``    eps    1      eta    --          ``beta``, ``delta``
EFRA          ``1+gamma``  ``alpha``    1      1      alpha  --          ``beta``, ``delta``
============  ===========  ===========  =====  =====  =====  ==========  ==================

(``kappa = a c / b`` is the margin of the online path's certificate, :mod:`estimators._online`.)

The state is kept as one stacked array ``A = [P_k; theta_k^T]`` of shape ``(n+1, n)`` (a batch:
``(n+1, n, B)``, batch last), so that one product ``A phi^T`` gives both ``u`` and ``phi theta_k``,
and one outer product ``w u^T`` with ``w = [u; w_n]`` updates both: :func:`downdate` computes

    A_{k+1} = A_k * S - (w u^T) * F

with ``S`` equal to ``a`` on the rows of ``P`` and 1 on the row of ``theta``, and ``F`` the factors
that make the rows of ``(w u^T) * F`` the corrections ``(b/d) u_i u_j`` and ``-(h/d) e u_j``.  The
correction is formed as the products ``u_i u_j`` before it is scaled, so ``P`` stays exactly
symmetric.  The paths round the factors each in their own way (kept bit for bit from the earlier
kernels): the online path takes ``w_n = -e h / b`` and ``F = b / d``; the fused single-trajectory
kernel ``w_n = -e`` and ``F = (b, ..., b, h) * (1 / d)``; the fused batch kernel ``w_n = -1`` and
``F = (b/d, ..., b/d, e (h/d))``.

:func:`run_single` and :func:`run_batch` are the fused kernels of :func:`estimators.run` for
constant coefficients (every array they touch in the loop preallocated, with persistent views:
numpy's per-call overhead on tiny operations, not the arithmetic, dominates at small ``n``).  No
kernel tests for divergence; :func:`estimators.run` tests their output and, if it finds a bad step,
replays the run with the checked update to place the divergence exactly.
"""

from __future__ import annotations

import math
from typing import Any, NamedTuple

import numpy as np

from ._validation import underflowed

__all__ = ["RankOne", "crf", "vrf", "mrls", "efra", "downdate", "run_single", "run_batch"]


class RankOne(NamedTuple):
    """Coefficients of the rank-one update (module docstring): floats, or ``(B,)`` arrays for a batch.

    ``kappa`` (the online certificate's ``a c / b``) is set for CRF and VRF; ``beta`` and
    ``delta`` only for the bounded-covariance recursions (MRLS, EFRA), ``None`` otherwise.
    """

    a: Any
    b: Any
    c: Any
    g: Any
    h: Any
    kappa: Any = None
    beta: Any = None
    delta: Any = None

    @property
    def bounded(self) -> bool:
        """Whether the terms ``+ beta I - delta sym(P_k P_k)`` are part of the update."""
        return self.beta is not None


def crf(lam: Any, batch: int | None) -> RankOne | None:
    """``(1/lam, 1/lam, lam, 1, 1; kappa = lam)``; ``None`` for a ``lam`` the paths do not take
    (not positive and finite, or not a number / ``(B,)`` array)."""
    la = np.asarray(lam, dtype=float)
    if batch is None:
        if la.ndim != 0:
            return None
        lv = float(la)
        if not 0.0 < lv < math.inf:
            return None
        a = 1.0 / lv
        return RankOne(a, a, lv, 1.0, 1.0, lv)
    if la.shape not in ((), (batch,)) or not np.all((la > 0.0) & (la < math.inf)):
        return None
    with np.errstate(all="ignore"):
        a = 1.0 / la
    return RankOne(a, a, la, 1.0, 1.0, la)


def vrf(beta: Any, batch: int | None) -> RankOne | None:
    """``(beta, beta^2, 1, beta, beta; kappa = 1/beta)``; ``None`` when ``beta^2`` underflows to 0
    or overflows (or ``beta`` is not a number / ``(B,)`` array)."""
    b = np.asarray(beta, dtype=float)
    if batch is None:
        if b.ndim != 0:
            return None
        bv = float(b)
        if not 0.0 < bv * bv < math.inf:
            return None
        return RankOne(bv, bv * bv, 1.0, bv, bv, 1.0 / bv)
    with np.errstate(all="ignore"):
        if b.shape not in ((), (batch,)) or not np.all((b * b > 0.0) & (b * b < math.inf)):
            return None
        return RankOne(b, b * b, 1.0, b, b, 1.0 / b)


def mrls(*, eps: Any, eta: Any, alpha: Any, gamma: Any, beta: Any, delta: Any) -> RankOne:
    """MRLS (3.17)-(3.18) with constant ``eps_k = eps``, ``eta_k = eta``: ``(gamma, alpha, eps, 1, eta)``."""
    return RankOne(gamma, alpha, eps, 1.0, eta, beta=beta, delta=delta)


def efra(*, alpha: Any, gamma: Any, beta: Any, delta: Any) -> RankOne:
    """EFRA (3.9)-(3.10), the outer-product reading: ``(1 + gamma, alpha, 1, 1, alpha)``."""
    return RankOne(1.0 + gamma, alpha, 1.0, 1.0, alpha, beta=beta, delta=delta)


def downdate(A: np.ndarray, S: Any, O: np.ndarray, F: Any, out: np.ndarray | None = None) -> np.ndarray:
    """``A * S - O * F``: the update of the stacked state ``A = [P; theta^T]`` (module docstring).

    ``O`` holds the outer product ``w u^T`` (one rounded product per entry) and is scaled in
    place; the result goes to ``out`` (a new array when ``None``).
    """
    O *= F
    H = A * S if out is None else np.multiply(A, S, out=out)
    H -= O
    return H


def run_single(
    theta: np.ndarray, P: np.ndarray, phis: np.ndarray, ys: np.ndarray, coef: RankOne
) -> tuple[np.ndarray, np.ndarray]:
    """Run ``K`` steps for one trajectory; return ``theta`` ``(K+1, n)`` and ``P`` ``(K+1, n, n)``.

    ``phis`` is ``(K, n)``, ``ys`` is ``(K,)``.  Stops early (returning the prefix) if the
    denominator ``d`` is not positive, so the caller sees a short result and replays.  The bounded
    terms are added as ``+ beta I - delta sym(P_k P_k)``, ``sym(M) = (M + M^T) / 2`` formed as
    ``(M + M^T) * (delta / 2)``, so ``P`` stays exactly symmetric.
    """
    a, b, c, g, h = (float(v) for v in coef[:5])
    bounded = coef.bounded
    n = theta.shape[0]
    K = phis.shape[0]
    H = np.empty((K + 1, n + 1, n))
    A = H[0]
    A[:n] = P
    A[n] = theta
    S = np.full((n + 1, n), a)  # row scaling: a on the P rows, 1 on the theta row
    S[n] = 1.0
    T = np.full((n + 1, n), b)  # correction scaling: b on the P rows, h on the theta row
    T[n] = h
    w = np.empty(n + 1)  # w = [P phi^T; phi theta - y], reused every step
    Pphi = w[:n]
    w_col = w.reshape(n + 1, 1)  # persistent views: no view is created inside the loop
    Pphi_row = Pphi.reshape(1, n)
    O = np.empty((n + 1, n))
    SD = np.empty((n + 1, n))
    if bounded:
        R = np.zeros((n + 1, n))  # the state-independent additive term: beta I on the P rows
        R[np.arange(n), np.arange(n)] = float(coef.beta)
        Q = np.zeros((n + 1, n))  # delta * sym(P P) on the P rows, 0 on the theta row
        Qp = Q[:n]
        QT = Qp.T
        half_delta = 0.5 * float(coef.delta)
    dot = np.dot
    mul = np.multiply
    sub = np.subtract
    add = np.add
    k = 0
    with np.errstate(all="ignore"):
        for phi, y in zip(list(phis), ys.tolist()):
            dot(A, phi, out=w)
            d = c + g * float(dot(phi, Pphi))
            if not d > 0.0:
                break
            w[n] -= y
            if bounded:
                Pk = A[:n]
                dot(Pk, Pk, out=Qp)
                add(Qp, QT.copy(), out=Qp)  # P P + (P P)^T: exactly symmetric
                mul(Qp, half_delta, out=Qp)
            k += 1
            Hk = H[k]
            dot(w_col, Pphi_row, out=O)  # O_ij = w_i (P phi^T)_j: a single rounded product each
            mul(T, 1.0 / d, out=SD)
            downdate(A, S, O, SD, out=Hk)
            if bounded:
                add(Hk, R, out=Hk)
                sub(Hk, Q, out=Hk)
            A = Hk
    H = H[: k + 1]
    return H[:, n, :], H[:, :n, :]


def run_batch(
    theta: np.ndarray,
    P: np.ndarray,
    phis: np.ndarray,
    ys: np.ndarray,
    coef: RankOne,
    *,
    record_P: bool,
    check_every: int = 64,
) -> tuple[np.ndarray, np.ndarray | None, np.ndarray, np.ndarray, bool]:
    """Run ``K`` steps for ``B`` trajectories (``theta`` ``(B, n)``, ``P`` ``(B, n, n)``).

    ``phis`` is ``(K, B, n)`` and ``ys`` is ``(K, B)``; the coefficients are numbers or ``(B,)``
    arrays.  Returns ``(thetas (K+1, B, n), Ps (K+1, B, n, n) or None, final theta, final P, ok)``.
    ``ok`` is false when a non-positive or non-finite denominator was met or the state failed its
    periodic finiteness/Cholesky/underflow check (every ``check_every`` steps and at the end); the
    caller then replays with the checked path.
    """
    B = theta.shape[0]
    a, b, c, g, h = (np.broadcast_to(np.asarray(v, dtype=float), (B,)).copy() for v in coef[:5])
    K, _, n = phis.shape
    bounded = coef.bounded
    if bounded:
        beta_I = np.eye(n)[:, :, None] * np.broadcast_to(np.asarray(coef.beta, dtype=float), (B,))  # (n, n, B)
        half_delta = 0.5 * np.broadcast_to(np.asarray(coef.delta, dtype=float), (B,))
    H = np.empty((n + 1, n, B))  # [P; theta^T], batch last
    H[:n] = np.moveaxis(P, 0, -1)
    H[n] = theta.T
    S = np.ones((n + 1, 1, B))  # a on the P rows, 1 on the theta row
    S[:n] = a
    F = np.empty((n + 1, 1, B))  # b/d on the P rows, e (h/d) on the theta row
    w = np.empty((n + 1, B))  # [P phi^T; -1]
    w[n] = -1.0
    thetas = np.empty((K + 1, n, B))  # the kernel's layout; moved to (K+1, B, n) once at the end
    thetas[0] = H[n]
    PsT = np.empty((K + 1, n, n, B)) if record_P else None
    if PsT is not None:
        PsT[0] = H[:n]
    phisT = np.ascontiguousarray(np.moveaxis(phis, -1, 1))  # (K, n, B)
    einsum = np.einsum
    steps = 0
    ok = True
    with np.errstate(all="ignore"):
        for k in range(K):
            phi = phisT[k]
            Pt, tht = H[:n], H[n]
            Pphi = einsum("ijb,jb->ib", Pt, phi)
            w[:n] = Pphi
            d = c + g * einsum("ib,ib->b", phi, Pphi)
            if not (d > 0.0).all():
                ok = False
                break
            e = ys[k] - einsum("ib,ib->b", phi, tht)
            F[:n, 0] = b / d
            F[n, 0] = e * (h / d)
            if bounded:
                PP = einsum("ikb,kjb->ijb", Pt, Pt)
                sym_PP = (PP + PP.transpose(1, 0, 2)) * half_delta
            O = w[:, None, :] * Pphi[None, :, :]  # O_ijb = w_ib u_jb: a single rounded product each
            H = downdate(H, S, O, F)
            if bounded:
                H[:n] += beta_I
                H[:n] -= sym_PP
            steps = k + 1
            thetas[k + 1] = H[n]
            if PsT is not None:
                PsT[k + 1] = H[:n]
            if steps % check_every == 0 or steps == K:
                Pb = np.moveaxis(H[:n], -1, 0)
                if not (np.all(np.isfinite(Pb)) and np.all(np.isfinite(H[n]))):
                    ok = False
                    break
                try:
                    L = np.linalg.cholesky(Pb)
                except np.linalg.LinAlgError:
                    ok = False
                    break
                if np.any(underflowed(Pb, L)):
                    ok = False
                    break
    Pfinal = np.ascontiguousarray(np.moveaxis(H[:n], -1, 0))
    th_out = np.ascontiguousarray(np.moveaxis(thetas[: steps + 1], -1, 1))
    Ps = None if PsT is None else np.ascontiguousarray(np.moveaxis(PsT[: steps + 1], -1, 1))
    return th_out, Ps, H[n].T.copy(), Pfinal, ok

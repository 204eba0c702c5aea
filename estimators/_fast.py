"""Fused kernels for the hot case p = 1 with constant coefficients (CRF, VRF with constant beta,
MRLS with constant eps and eta, EFRA).

Both kernels compute the same recursion as :func:`estimators._base.gain_update` written as

    d = c + g * phi P phi^T
    P_{k+1} = a * P_k - (P_k phi^T)(P_k phi^T)^T * (b / d)
    theta_{k+1} = theta_k + P_k phi^T * e_k * (h / d)

with ``(c, g, a, b, h) = (lam, 1, 1/lam, 1/lam, 1)`` for CRF (3.3)-(3.4) and
``(1, beta, beta, beta**2, beta)`` for VRF (4.11)-(4.13).  The correction is formed as the product
``(P phi^T)_i (P phi^T)_j`` before it is scaled, so ``P`` stays exactly symmetric.

* :func:`run_single` keeps ``[P; theta^T]`` as one ``(n+1, n)`` array so that one matrix-vector
  product gives both ``P phi^T`` and ``phi theta`` and one outer product updates both.  Every
  array it touches in the loop is preallocated (with persistent views), and the per-row scalings
  are full ``(n+1, n)`` arrays: numpy's per-call overhead on tiny broadcast operations, not the
  arithmetic, dominates at small ``n``.  The outer product is a ``(n+1, 1) @ (1, n)`` product: each
  entry is a single rounded product, as with ``np.multiply``, so the result is the same to the bit.
* :func:`run_batch` stores the batch on the last axis, ``(n, n, B)``, so every operation is an
  einsum over contiguous length-B vectors.

:func:`run_single_bounded` (and :func:`run_batch` given seven coefficients) adds the terms
``+ beta I - delta P_k^2`` of the bounded-covariance recursions, MRLS (3.17)-(3.18) with constant
``eps_k, eta_k`` and EFRA (3.9)-(3.10), both with p = 1.

No kernel tests for divergence; :func:`estimators.run` tests their output and, if it finds a
bad step, replays the run with the checked generic update to place the divergence exactly.
"""

from __future__ import annotations

import numpy as np

from ._validation import underflowed


def run_single(
    theta: np.ndarray,
    P: np.ndarray,
    phis: np.ndarray,
    ys: np.ndarray,
    coef: tuple[float, float, float, float, float],
) -> tuple[np.ndarray, np.ndarray]:
    """Run ``K`` steps for one trajectory; return ``theta`` ``(K+1, n)`` and ``P`` ``(K+1, n, n)``.

    ``phis`` is ``(K, n)``, ``ys`` is ``(K,)``.  Stops early (returning the prefix) if the
    denominator ``d`` is not positive, so the caller sees a short result and replays.
    """
    c, g, a, b, h = (float(v) for v in coef)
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
    dot = np.dot
    mul = np.multiply
    sub = np.subtract
    k = 0
    with np.errstate(all="ignore"):
        for phi, y in zip(list(phis), ys.tolist()):
            dot(A, phi, out=w)
            d = c + g * float(dot(phi, Pphi))
            if not d > 0.0:
                break
            w[n] -= y
            k += 1
            Hk = H[k]
            dot(w_col, Pphi_row, out=O)  # O_ij = w_i (P phi^T)_j: a single rounded product each
            mul(T, 1.0 / d, out=SD)
            mul(O, SD, out=O)
            mul(A, S, out=Hk)
            sub(Hk, O, out=Hk)
            A = Hk
    H = H[: k + 1]
    return H[:, n, :], H[:, :n, :]


def run_batch(
    theta: np.ndarray,
    P: np.ndarray,
    phis: np.ndarray,
    ys: np.ndarray,
    coef: tuple[np.ndarray, ...],
    *,
    record_P: bool,
    check_every: int = 64,
) -> tuple[np.ndarray, np.ndarray | None, np.ndarray, np.ndarray, bool]:
    """Run ``K`` steps for ``B`` trajectories (``theta`` ``(B, n)``, ``P`` ``(B, n, n)``).

    ``phis`` is ``(K, B, n)`` and ``ys`` is ``(K, B)``; ``coef`` holds ``(B,)`` arrays: the five
    coefficients of :func:`run_single`, or the seven of :func:`run_single_bounded`.
    Returns ``(thetas (K+1, B, n), Ps (K+1, B, n, n) or None, final theta, final P, ok)``.
    ``ok`` is false when a non-positive or non-finite denominator was met or the state failed its
    periodic finiteness/Cholesky/underflow check (every ``check_every`` steps and at the end); the caller
    then replays with the checked path.
    """
    c, g, a, b, h, *bd = (np.broadcast_to(np.asarray(v, dtype=float), (theta.shape[0],)).copy() for v in coef)
    K, B, n = phis.shape
    bounded = bool(bd)  # (beta, delta): the terms + beta I - delta sym(P P) of run_single_bounded
    if bounded:
        beta_I = np.eye(n)[:, :, None] * bd[0]  # (n, n, B)
        half_delta = 0.5 * bd[1]
    Pt = np.ascontiguousarray(np.moveaxis(P, 0, -1))  # (n, n, B)
    tht = np.ascontiguousarray(theta.T)  # (n, B)
    thetas = np.empty((K + 1, n, B))  # the kernel's layout; moved to (K+1, B, n) once at the end
    thetas[0] = tht
    PsT = np.empty((K + 1, n, n, B)) if record_P else None
    if PsT is not None:
        PsT[0] = Pt
    phisT = np.ascontiguousarray(np.moveaxis(phis, -1, 1))  # (K, n, B)
    einsum = np.einsum
    steps = 0
    ok = True
    with np.errstate(all="ignore"):
        for k in range(K):
            phi = phisT[k]
            Pphi = einsum("ijb,jb->ib", Pt, phi)
            d = c + g * einsum("ib,ib->b", phi, Pphi)
            if not (d > 0.0).all():
                ok = False
                break
            e = ys[k] - einsum("ib,ib->b", phi, tht)
            tht = tht + Pphi * (e * (h / d))
            if bounded:
                PP = einsum("ikb,kjb->ijb", Pt, Pt)
                sym_PP = (PP + PP.transpose(1, 0, 2)) * half_delta
                Pt = Pt * a - (Pphi[:, None, :] * Pphi[None, :, :]) * (b / d) + beta_I - sym_PP
            else:
                Pt = Pt * a - (Pphi[:, None, :] * Pphi[None, :, :]) * (b / d)
            steps = k + 1
            thetas[k + 1] = tht
            if PsT is not None:
                PsT[k + 1] = Pt
            if steps % check_every == 0 or steps == K:
                Pb = np.moveaxis(Pt, -1, 0)
                if not (np.all(np.isfinite(Pb)) and np.all(np.isfinite(tht))):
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
    Pfinal = np.ascontiguousarray(np.moveaxis(Pt, -1, 0))
    th_out = np.ascontiguousarray(np.moveaxis(thetas[: steps + 1], -1, 1))
    Ps = None if PsT is None else np.ascontiguousarray(np.moveaxis(PsT[: steps + 1], -1, 1))
    return th_out, Ps, tht.T.copy(), Pfinal, ok


def run_single_bounded(
    theta: np.ndarray,
    P: np.ndarray,
    phis: np.ndarray,
    ys: np.ndarray,
    coef: tuple[float, ...],
) -> tuple[np.ndarray, np.ndarray]:
    """:func:`run_single` with the bounded-covariance terms ``+ beta I - delta P_k^2``.

    ``coef = (c, g, a, b, h, beta, delta)``:

        d = c + g * phi P phi^T
        P_{k+1} = a * P_k - (P_k phi^T)(P_k phi^T)^T * (b / d) + beta I - delta * sym(P_k P_k)
        theta_{k+1} = theta_k + P_k phi^T * e_k * (h / d)

    MRLS (3.17)-(3.18) with constant ``eps, eta`` is ``(eps, 1, gamma, alpha, eta, beta, delta)``,
    EFRA (3.9)-(3.10) is ``(1, 1, 1 + gamma, alpha, alpha, beta, delta)``.  ``sym(M) = (M + M^T)/2``
    keeps ``P`` exactly symmetric, as in the estimators' own updates.  Stops early (returning the
    prefix) if ``d`` is not positive.
    """
    c, g, a, b, h, beta, delta = (float(v) for v in coef)
    n = theta.shape[0]
    K = phis.shape[0]
    H = np.empty((K + 1, n + 1, n))
    A = H[0]
    A[:n] = P
    A[n] = theta
    S = np.full((n + 1, n), a)
    S[n] = 1.0
    T = np.full((n + 1, n), b)
    T[n] = h
    R = np.zeros((n + 1, n))  # the state-independent additive term: beta I on the P rows
    R[np.arange(n), np.arange(n)] = beta
    w = np.empty(n + 1)
    Pphi = w[:n]
    w_col = w.reshape(n + 1, 1)
    Pphi_row = Pphi.reshape(1, n)
    O = np.empty((n + 1, n))
    SD = np.empty((n + 1, n))
    Q = np.zeros((n + 1, n))  # delta * sym(P P) on the P rows, 0 on the theta row
    Qp = Q[:n]
    QT = Qp.T
    half_delta = 0.5 * delta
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
            Pk = A[:n]
            dot(Pk, Pk, out=Qp)
            add(Qp, QT.copy(), out=Qp)  # P P + (P P)^T: exactly symmetric
            mul(Qp, half_delta, out=Qp)
            k += 1
            Hk = H[k]
            dot(w_col, Pphi_row, out=O)
            mul(T, 1.0 / d, out=SD)
            mul(O, SD, out=O)
            mul(A, S, out=Hk)
            sub(Hk, O, out=Hk)
            add(Hk, R, out=Hk)
            sub(Hk, Q, out=Hk)
            A = Hk
    H = H[: k + 1]
    return H[:, n, :], H[:, :n, :]

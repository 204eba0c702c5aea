"""Agreement of a candidate trajectory with the reference, against a *predicted* tolerance.

A candidate (any implementation, any floating-point precision) produces ``theta_k, P_k`` for
``k = 0..K`` from the same data as the reference.  :func:`compare` measures, per step, the error
of ``theta_k`` (2-norm) and ``P_k`` (Frobenius norm) against the reference, their relative sizes
and digits of agreement (LRE), and decides each step against a tolerance that :func:`predict`
derives from the problem -- the working precision, the horizon and the conditioning along the
trajectory -- never from what made a test pass.

The forward-error model
-----------------------
Write one step of the algorithm as ``x_{k+1} = f_k(x_k)`` with ``x = (theta, vec P)`` (SGD:
``x = theta``; Theorem 7 also carries ``r_k = R_k alpha_k``), ``f_k`` depending on the data
``(phi_k, y_k)`` and the step's parameters.  Assumptions:

(A1) Working precision.  The candidate computes in floating point with unit roundoff ``u``
     (``2^-53`` for binary64, ``2^-24`` for binary32; taken from the dtype of its output or given).
     Inputs are float64; a candidate working with ``u > 2^-53`` first rounds them, which adds two
     roundings to every input-dependent quantity (``m += 4`` below) and perturbs ``theta_0, P_0``.
(A2) Per-step stability.  Each computed step is the exact step of the computed state plus a local
     error bounded by ``gamma_m = m u / (1 - m u)`` times the sizes of the quantities the step
     forms (the standard model ``fl(a op b) = (a op b)(1 + delta)``, ``|delta| <= u``, applied to
     a normwise-stable evaluation of the recursion as printed, e.g. covariance-form RLS).  With
     Frobenius norms of the reference's quantities, for ``G = L phi^T``, ``S = C + phi G``,
     ``K = G S^{-1}``, correction ``K G^T`` and ``theta' = theta + K e`` (:func:`_local_gain`):

     * ``dG = gamma ||L|| ||phi||`` (not ``gamma ||G||``: ``L phi^T`` cancels when ``phi`` lies
       along small eigenvalues of ``L``), ``dS = gamma (||phi|| ||G|| + ||C||) + ||phi|| dG``,
       ``dK = ||S^{-1}|| (dG + ||K|| dS) + gamma ||K||``;
     * covariance: ``||E_P|| <= dK ||G|| + ||K|| dG + gamma ||K|| ||G||`` plus ``gamma (2 ||L|| +
       ||B||_2^2 ||P||)`` for forming ``L = B P B^T`` and the subtraction (Riccati family: RLS,
       CRF with ``B = lam^{-1/2} I``, VRF with ``beta_k^{1/2} I``, matrix forgetting), or ``alpha``
       times the correction's plus ``gamma (|c| ||P|| + alpha ||P|| + beta sqrt(n) + delta
       ||P||^2)`` and the rounding of ``P^2`` (EFRA/MRLS, ``c`` = ``1 + gamma`` or ``gamma``);
     * estimate: ``||E_theta|| <= dK ||e|| + ||K|| gamma ||rho|| + gamma ||K|| ||e|| + u
       ||theta'||`` with ``rho = |y| + |phi| |theta|`` (the rounding of the residual ``e``); SGD
       sums ``mu gamma ||phi^T W|| ||rho||`` over its window, plus the rounding of ``mu`` (the
       rule ``c / lambda_max``) and of the final addition.

     ``m`` is the length of the longest chain of roundings in one entry of the step:
     ``2n + 2p + 2`` for the Riccati family (``L phi^T``: n, ``S``: n + 1, the p x p solve: p,
     the correction: p, the subtraction: 1; ``+2n`` for a general ``B_k``, ``+p`` for weights
     ``Q_k``), ``3n + 6`` for EFRA, ``3n + 2p + 6`` for MRLS (``P_k^2`` adds n, four terms are
     summed), ``2n + 2p + l_k + 4`` for SGD (a window of ``l_k + 1`` terms).  Theorem 7 adds
     the rounding of ``R_k`` (6.21), ``gamma_k`` (6.20) and the inversions ``P_k^{-1}``,
     ``B_k^{-1}`` (relative ``kappa u``), and at a singular ``R_k`` the error of ``Pi_k``
     (Davis-Kahan: the error of ``R_k`` over the gap to its smallest nonzero eigenvalue).
(A3) First order.  The local errors propagate through the exact linearisation ``J_k = Df_k``
     evaluated on the reference trajectory (``J_k`` is computed analytically per algorithm; for
     the Riccati family ``dP' = F X F^T`` with ``F = (I - K_k phi_k) B_k``).  This is valid while
     the covariance error is small in the Loewner sense: steps with ``tol_P / lambda_min(P_k) >
     0.1`` are *beyond working precision* (not checked); below that, tolerances carry the factor
     ``1 / (1 - tol_P / lambda_min(P_k))`` (the geometric series of the second-order terms of
     ``P -> P^{-1}``).  (For SGD the recursion is affine and the model is exact to first order.)
(A4) Accumulation.  The error ``x_k - x_hat_k`` lies in an ellipsoid ``{x: x^T Y_k^+ x <= 1}``
     propagated as ``Y_{k+1} = (J_k Y_k J_k^T)/t_0 + sum_i (ell_i^2 E_i)/t_i`` (the Minkowski
     sum of the propagated ellipsoid and the local error balls of the theta- and P-blocks, outer-
     bounded with weights ``t_i`` proportional to the square roots of their relative traces,
     ``sum t_i = 1``).  Products of the ``J_k`` are tracked exactly, so contraction (CRF's
     ``sqrt(lam)``, excitation shrinking ``P_k``) and growth (forgetting without excitation,
     ``beta_k < 1``) are both predicted, and the accumulated bound is the triangle inequality
     over the steps (tight for aligned local errors, ~``sqrt(K)`` pessimistic for random ones).

The tolerances are then ``tol_theta_k = sqrt(lambda_max(Y_k[theta]))`` and ``tol_P_k =
sqrt(lambda_max(Y_k[P]))``, plus the reference's own radius (Arb), which is required to be below
1 % of the tolerance (the reference is recomputed at a higher precision until it is).

What the model does not cover, and how it is reported
-----------------------------------------------------
* An implementation that is not normwise stable (e.g. one that inverts an ill-conditioned p x p
  innovation matrix ``S_k``, or runs the information form through two inversions) can lose more
  than ``gamma_m`` per step and is reported, with ``kappa(S_k)`` and ``kappa(P_k)`` at the step.
* Discontinuities: the activation test of (4.29), the excitation tests of (6.29)/(6.31) and the
  rank of ``R_k`` in Theorem 7.  Where the decision is within rounding of its threshold the step
  is *ill-posed*: either outcome is accepted (:func:`check_law`, :func:`check_rule`) or, for the
  rank, the comparison stops there with that verdict.

See the README section "Checking your own implementation" for the evidence (distribution of the
observed error/tolerance ratios on correct code, and the mutants the tolerance catches).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

import flint
import numpy as np

__all__ = [
    "PRECISIONS",
    "unit_roundoff",
    "precision_name",
    "ExactTrajectory",
    "exact_trajectory",
    "StepData",
    "Prediction",
    "predict",
    "Agreement",
    "compare",
    "lre",
    "LawCheck",
    "check_law",
    "RuleCheck",
    "check_rule",
    "ALGORITHMS",
    "LINEARISATION_LIMIT",
]

#: The algorithms the model covers.
ALGORITHMS = ("rls", "crf", "vrf", "efra", "mrls", "matrix", "sgd")

#: Unit roundoff of the IEEE binary formats.
PRECISIONS: dict[str, float] = {
    "binary16": 2.0**-11,
    "binary32": 2.0**-24,
    "binary64": 2.0**-53,
    "binary128": 2.0**-113,
}

#: Steps whose covariance tolerance exceeds this fraction of lambda_min(P_k) are beyond working
#: precision (the first-order model (A3) is not trusted there).
LINEARISATION_LIMIT = 0.1

#: The reference radius must be below this fraction of the tolerance for a step to be checked.
REFERENCE_FRACTION = 0.01

U64 = 2.0**-53
_TINY = np.finfo(float).tiny
_CHUNK = 256


def unit_roundoff(x: Any) -> float:
    """Unit roundoff of the floating-point type of ``x`` (an array, a dtype or a format name).

    ``float64`` gives ``2^-53``, ``float32`` ``2^-24``, ``float16`` ``2^-11``, ``longdouble`` its
    ``eps / 2``; integer and object arrays count as binary64.
    """
    if isinstance(x, str):
        if x in PRECISIONS:
            return PRECISIONS[x]
        x = np.dtype(x)
    if isinstance(x, type) and issubclass(x, np.generic):
        x = np.dtype(x)
    dt = x if isinstance(x, np.dtype) else np.asarray(x).dtype
    if dt.kind in "fc":
        return float(np.finfo(dt).eps) / 2.0
    return U64


def precision_name(u: float) -> str:
    """``"binary64"`` etc. for a unit roundoff of an IEEE format, else ``"u=<value>"``."""
    for name, v in PRECISIONS.items():
        if v == u:
            return name
    return f"u={u:.3g}"


# -- the reference in double-double ---------------------------------------------------------
def _hilo_entries(backend: Any, M: Any) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(hi, lo, rad)`` float arrays of a backend matrix: ``hi + lo`` is the value (midpoint) to
    about ``2^-106`` relative, ``rad`` the Arb radius (0 for exact and mpmath numbers)."""
    rows = backend.rows(M)
    r, c = len(rows), (len(rows[0]) if rows else 0)
    hi, lo, rad = np.zeros((r, c)), np.zeros((r, c)), np.zeros((r, c))
    name = getattr(backend, "name", "")
    with flint.ctx.workprec(max(128, int(getattr(backend, "prec", 0) or 0))):
        for i, row in enumerate(rows):
            for j, x in enumerate(row):
                if name == "arb":
                    m = x.mid()
                    h = float(m)
                    hi[i, j] = h
                    lo[i, j] = float(m - h) if math.isfinite(h) else 0.0
                    rad[i, j] = float(x.rad())
                else:
                    q = backend.to_fraction(x)
                    try:
                        h = float(q)
                    except OverflowError:
                        h = math.inf if q > 0 else -math.inf
                    hi[i, j] = h
                    lo[i, j] = float(q - Fraction(h)) if math.isfinite(h) else 0.0
    return hi, lo, rad


@dataclass
class ExactTrajectory:
    """A reference trajectory as double-double float arrays (value ``hi + lo``) with radii.

    Attributes
    ----------
    theta, theta_lo : ndarray (K+1, n)
    P, P_lo : ndarray (K+1, n, n) or None
    theta_rad, P_rad : ndarray (K+1,)
        Norms (2-norm, Frobenius) of the Arb radii; zeros for exact and mpmath references.
    extras : dict of str to ndarray
        Float views of the reference's per-step extras (first axis the step).
    backend : str
        ``"arb"``, ``"exact"`` or ``"mpmath"``; ``prec`` its precision in bits (``None`` for exact).
    """

    theta: np.ndarray
    theta_lo: np.ndarray
    P: np.ndarray | None
    P_lo: np.ndarray | None
    theta_rad: np.ndarray
    P_rad: np.ndarray | None
    extras: dict[str, np.ndarray] = field(default_factory=dict)
    backend: str = "arb"
    prec: int | None = None

    @property
    def steps(self) -> int:
        return int(self.theta.shape[0]) - 1

    @property
    def n(self) -> int:
        return int(self.theta.shape[1])


def exact_trajectory(traj: Any, extras: Sequence[str] = ()) -> ExactTrajectory:
    """Convert an :class:`oracles.numerics.reference.RefTrajectory` to an :class:`ExactTrajectory`.

    ``extras`` names the extras to convert (scalars, vectors or matrices per step).
    """
    b = traj.backend
    th = [_hilo_entries(b, M) for M in traj.theta_matrices]
    theta = np.array([t[0][:, 0] for t in th])
    theta_lo = np.array([t[1][:, 0] for t in th])
    theta_rad = np.array([float(_fro(t[2])) for t in th])
    P = P_lo = P_rad = None
    if traj.P_matrices is not None:
        Ps = [_hilo_entries(b, M) for M in traj.P_matrices]
        P = np.array([t[0] for t in Ps])
        P_lo = np.array([t[1] for t in Ps])
        P_rad = np.array([float(_fro(t[2])) for t in Ps])
    ex: dict[str, np.ndarray] = {}
    for name in extras:
        if name in traj.extras:
            ex[name] = traj.extra_float(name)
    return ExactTrajectory(
        theta, theta_lo, P, P_lo, theta_rad, P_rad, ex, getattr(b, "name", "?"), getattr(b, "prec", None)
    )


# -- the data of each step --------------------------------------------------------------------
@dataclass
class StepData:
    """Per-step inputs of a run, as float64 arrays (first axis the step ``k = 0..K-1``).

    Attributes
    ----------
    algorithm : str
        One of :data:`ALGORITHMS`.
    phis : (K, p, n); ys : (K, p)
    B : (K, n, n) or None
        The forgetting matrices of the Riccati family (``lam^{-1/2} I`` for CRF, ``beta_k^{1/2} I``
        for VRF, ``B_k`` for matrix forgetting).
    scalar_B : bool
        Whether every ``B_k`` is a multiple of the identity (fewer roundings).
    Qinv : (K, p, p) or None
        Inverse weights ``Q_k^{-1}`` (matrix forgetting); ``None`` is ``I_p``.
    params : dict
        EFRA/MRLS: ``alpha, gamma, beta, delta`` (floats), ``eps, eta`` (K,) (MRLS), ``form``
        (EFRA); SGD: ``mu`` (K,), ``window`` (K,) ints, ``W`` (p, p) or None, ``mu_rule`` (bool).
    theorem7 : dict or None
        Matrix forgetting in the theorem-7 form: ``rank`` (K,), ``Pi`` (K, n, n), ``gamma``
        (K, n), ``R`` (K, n, n) of the reference.
    """

    algorithm: str
    phis: np.ndarray
    ys: np.ndarray
    B: np.ndarray | None = None
    scalar_B: bool = True
    Qinv: np.ndarray | None = None
    params: dict[str, Any] = field(default_factory=dict)
    theorem7: dict[str, np.ndarray] | None = None

    @property
    def steps(self) -> int:
        return int(self.phis.shape[0])


# -- linearisations (batched over a chunk of steps) ----------------------------------------------
def _T(X: np.ndarray) -> np.ndarray:
    return np.swapaxes(X, -1, -2)


def _fro(X: np.ndarray) -> np.ndarray:
    """Frobenius norms of a (stack of) matrices, scaled so that huge entries do not overflow."""
    with np.errstate(all="ignore"):
        s = np.max(np.abs(X), axis=(-2, -1), initial=0.0)
        d = np.where((s > 0) & np.isfinite(s), s, 1.0)
        r = s * np.sqrt(np.sum((X / d[..., None, None]) ** 2, axis=(-2, -1)))
    return np.where(s > 0, r, 0.0)


def _cond(S: np.ndarray) -> np.ndarray:
    """2-norm condition numbers of a stack of matrices (inf where the SVD fails)."""
    try:
        return np.linalg.cond(S)
    except np.linalg.LinAlgError:
        return np.full(S.shape[:-2], np.inf)


def _nrm(x: np.ndarray) -> np.ndarray:
    """2-norms of a (stack of) vectors along the last axis, without overflow."""
    return _fro(np.asarray(x)[..., None])


def _gamma(m: Any, u: float) -> Any:
    mu = np.asarray(m, dtype=float) * u
    return mu / (1.0 - mu)


def _commutation(n: int) -> np.ndarray:
    """``T`` with ``T vec(X) = vec(X^T)`` (row-major vec)."""
    T = np.zeros((n * n, n * n))
    for i in range(n):
        for j in range(n):
            T[i * n + j, j * n + i] = 1.0
    return T


def _kron(A: np.ndarray, B: np.ndarray) -> np.ndarray:
    """Batched Kronecker product: ``vec(A X B^T) = kron(A, B) vec(X)`` for row-major ``vec``."""
    k, i, a = A.shape
    _, j, b = B.shape
    return np.einsum("kia,kjb->kijab", A, B).reshape(k, i * j, a * b)


@dataclass
class _Lin:
    """One chunk of linearised steps: Jacobians and local error radii."""

    J: np.ndarray  # (k, M, M)
    l_theta: np.ndarray  # (k,)
    l_P: np.ndarray | None  # (k,)
    l_r: np.ndarray | None = None  # (k,)  theorem 7
    aux: dict[str, np.ndarray] = field(default_factory=dict)


def _rho(phi: np.ndarray, y: np.ndarray, theta: np.ndarray) -> np.ndarray:
    """``|| |y| + |phi| |theta| ||``, the size of the terms of the residual, (k,)."""
    r = np.abs(y) + np.einsum("kpn,kn->kp", np.abs(phi), np.abs(theta))
    return _nrm(r)


def _eta(u: float) -> float:
    """The smallest positive (subnormal) number of the format with unit roundoff ``u``: the
    absolute error a rounding can add on top of ``u |x|`` (underflow)."""
    return {2.0**-11: 2.0**-24, 2.0**-24: 2.0**-149, 2.0**-113: 2.0**-16494}.get(u, 2.0**-1074)


def _local_gain(g, u, nL, nphi, nG, nK, nSi, nC0, e, rho, thn, eta_m=0.0):
    """Local rounding errors of the measurement update ``K = G S^{-1}``, ``G = L phi^T``,
    ``S = C_0 + phi G``, correction ``K G^T`` and ``theta + K e`` (A2), from the sizes of the
    intermediate quantities (so a ``phi`` with components along small eigenvalues of ``L``, whose
    ``L phi^T`` cancels, is accounted for).  ``eta_m`` is the absolute error underflow can add to
    an entry over the chain of roundings (``m max(n, p)`` times the format's smallest number).
    Returns ``(l_correction, l_theta)``."""
    dG = g * nL * nphi + eta_m
    dS = g * (nphi * nG + nC0) + nphi * dG + eta_m
    dK = nSi * (dG + nK * dS) + g * nK + eta_m
    l_corr = dK * nG + nK * dG + g * nK * nG + eta_m
    ne = _nrm(e)
    l_theta = dK * ne + nK * (g * rho + eta_m) + g * nK * ne + u * _nrm(thn) + eta_m
    return l_corr, l_theta


def _lin_riccati(th, P, phi, y, Bm, Qinv, u, m_extra, theorem7=None) -> _Lin:
    k, n = th.shape
    p = phi.shape[1]
    scalarB, weighted = m_extra["scalarB"], Qinv is not None
    m = 2 * n + 2 * p + 2 + (0 if scalarB else 2 * n) + (p if weighted else 0) + m_extra["input"]
    g = _gamma(m, u)
    L = Bm @ P @ _T(Bm)
    L = 0.5 * (L + _T(L))
    G = L @ _T(phi)  # (k, n, p)
    S = phi @ G + (np.eye(p)[None] if Qinv is None else Qinv)
    Sinv = np.linalg.inv(S)
    K = G @ Sinv
    e = y - np.einsum("kpn,kn->kp", phi, th)
    F = np.eye(n)[None] - K @ phi
    w = np.einsum("kqn,kq->kn", phi, np.einsum("kpq,kq->kp", Sinv, e))  # phi^T S^{-1} e
    FB = F @ Bm
    v = np.einsum("kan,ka->kn", Bm, w)  # B^T w
    M = n + n * n
    J = np.zeros((k, M, M))
    J[:, :n, :n] = F
    J[:, :n, n:] = np.einsum("kia,kb->kiab", FB, v).reshape(k, n, n * n)
    J[:, n:, n:] = _kron(FB, FB)
    thn = th + np.einsum("knp,kp->kn", K, e)
    nB2 = np.linalg.norm(Bm, ord=2, axis=(-2, -1)) ** 2
    nQi = np.full(k, math.sqrt(p)) if Qinv is None else _fro(Qinv)
    eta_m = m * max(n, p) * _eta(u)
    l_P, l_theta = _local_gain(
        g, u, _fro(L), _fro(phi), _fro(G), _fro(K), _fro(Sinv), nQi, e, _rho(phi, y, th), thn, eta_m
    )
    l_P = l_P + g * (nB2 * _fro(P) + 2.0 * _fro(L))
    aux = {"kappa_S": _cond(S)}
    form = m_extra.get("formulation")
    if form:
        d_theta, d_P, aux["loss"] = _formulation_terms(form, g, P, L, phi, G, K, F, S, Bm, Qinv, e, l_P)
        l_theta, l_P = l_theta + d_theta, l_P + d_P
    return _Lin(J, l_theta, l_P, aux=aux)


def _formulation_terms(form, g, P, L, phi, G, K, F, S, Bm, Qinv, e, l_P):
    """Extra local errors ``(d_theta, d_P)`` of a weaker textbook formulation of the Riccati step
    (:mod:`oracles.conformance.formulations`), added to those of the stable evaluation, and the predicted
    loss ``(local tolerance with / without)`` per step.

    * ``conventional`` -- ``theta' = theta + P' phi^T W e`` with the computed ``P'`` (``W = Q`` or
      ``I``): the local error ``E_P`` of ``P'`` (bounded by ``l_P``, which holds the cancellation
      ``gamma ||L||`` of the subtraction ``L - K G^T``) reaches theta as ``E_P phi^T W e``, plus
      the rounding of the product: ``d_theta = l_P ||phi^T W e|| + gamma ||P'|| ||phi|| ||W e||``.
    * ``joseph`` -- ``P' = F L F^T + K C K^T``: first order in the gain error it is insensitive
      (the derivative in ``K`` vanishes at the optimal gain), but forming ``F = I - K phi`` rounds
      at ``gamma (sqrt(n) + ||K|| ||phi||)`` and the products at the size of their factors:
      ``d_P = gamma (||F||^2 ||L|| + 2 (sqrt(n) + ||K|| ||phi||) ||L F^T|| + ||K||^2 ||C||)``.
    * ``information`` -- ``R' = B^{-T} R B^{-1} + phi^T W phi``, ``P' = R'^{-1}``: the rounding
      ``gamma (||B^{-1}||^2 ||R|| + ||phi||^2 ||W||)`` of ``R'`` maps to ``P'`` through
      ``dP = -P' dR P'`` (a factor ``||P'||_2^2``) and the inversion adds ``gamma kappa(P')
      ||P'||``; theta then as in the conventional form with this ``d_P``.
    """
    k, n = P.shape[0], P.shape[-1]
    p = phi.shape[1]
    W = None if Qinv is None else np.linalg.inv(Qinv)
    We = e if W is None else np.einsum("kpq,kq->kp", W, e)
    phiTWe = np.einsum("kpn,kp->kn", phi, We)
    Pn = L - K @ _T(G)
    Pn = 0.5 * (Pn + _T(Pn))
    nPn, nphi = _fro(Pn), _fro(phi)
    d_theta = np.zeros(k)
    d_P = np.zeros(k)
    if form == "conventional":
        d_theta = l_P * _nrm(phiTWe) + g * nPn * nphi * _nrm(We)
    elif form == "joseph":
        nK = _fro(K)
        C = np.broadcast_to(np.eye(p), (k, p, p)) if Qinv is None else Qinv
        d_P = g * (_fro(F) ** 2 * _fro(L) + 2.0 * (math.sqrt(n) + nK * nphi) * _fro(L @ _T(F)) + nK * nK * _fro(C))
    elif form == "information":
        Binv = np.linalg.inv(Bm)
        R = np.linalg.inv(P)
        nW = math.sqrt(p) if W is None else _fro(W)
        n2 = np.linalg.norm(Pn, ord=2, axis=(-2, -1))
        d_P = n2 * n2 * g * (np.linalg.norm(Binv, ord=2, axis=(-2, -1)) ** 2 * _fro(R) + nphi * nphi * nW)
        d_P = d_P + g * _cond(Pn) * nPn
        d_theta = (l_P + d_P) * _nrm(phiTWe) + g * nPn * nphi * _nrm(We)
    else:
        raise ValueError(f"formulation: no model for {form!r}")
    return d_theta, d_P, (d_theta, d_P)


def _lin_efra(th, P, phi, y, prm, u, m_extra) -> _Lin:
    k, n = th.shape
    a_, c_, b_, d_ = (float(prm[x]) for x in ("alpha", "gamma", "beta", "delta"))
    printed = prm.get("form", "outer") == "printed"
    m = 3 * n + 6 + m_extra["input"]
    g = _gamma(m, u)
    I = np.eye(n)
    G = P @ _T(phi)  # (k, n, 1)
    s = 1.0 + (phi @ G)[:, 0, 0]  # (k,)
    e = y[:, 0] - np.einsum("kn,kn->k", phi[:, 0], th)  # (k,)
    a = a_ / s
    f = phi[:, 0]  # (k, n)
    g_ = G[:, :, 0]
    ff = np.einsum("ka,kb->kab", f, f).reshape(k, n * n)
    M = n + n * n
    J = np.zeros((k, M, M))
    J[:, :n, :n] = I[None] - a[:, None, None] * np.einsum("ki,kj->kij", g_, f)
    kIf = np.einsum("ia,kb->kiab", I, f).reshape(k, n, n * n)
    J[:, :n, n:] = (a * e)[:, None, None] * kIf - (a * e / s)[:, None, None] * np.einsum("ki,kc->kic", g_, ff)
    T = _commutation(n)
    Ik = np.broadcast_to(I, (k, n, n))
    P2 = P @ P
    JPP = (1.0 + c_) * np.eye(n * n)[None] - d_ * (_kron(P, Ik) + _kron(Ik, P))
    if printed:
        nf2 = np.sum(f * f, axis=-1)
        JPP = JPP - (a * nf2)[:, None, None] * (_kron(P, Ik) + _kron(Ik, P))
        JPP = JPP + (a * nf2 / s)[:, None, None] * np.einsum("kc,kd->kcd", P2.reshape(k, n * n), ff)
        corr = (a * nf2) * _fro(P2)
    else:
        Gf = np.einsum("ki,kj->kij", g_, f)
        JPP = JPP - a[:, None, None] * (_kron(Ik, Gf) + _kron(Gf, Ik) @ T)
        GG = np.einsum("ki,kj->kij", g_, g_)
        JPP = JPP + (a / s)[:, None, None] * np.einsum("kc,kd->kcd", GG.reshape(k, n * n), ff)
        corr = a * np.sum(g_ * g_, axis=-1)
    J[:, n:, n:] = JPP
    thn = th + (a * e)[:, None] * g_
    nP, nf = _fro(P), _nrm(f)
    nG = _nrm(g_)
    dG = g * nP * nf
    ds = g * (nf * nG + 1.0) + nf * dG
    da = a * (ds / s + u)
    dP2 = g * nP * nP
    if printed:
        nf2 = nf * nf
        dC = da * nf2 * _fro(P2) + a * (g * nf2 * _fro(P2) + nf2 * dP2)
    else:
        dC = da * nG * nG + 2.0 * a * nG * dG + g * corr
    l_P = dC + d_ * dP2 + g * (abs(1.0 + c_) * nP + corr + b_ * math.sqrt(n) + d_ * _fro(P2))
    ae = np.abs(e)
    l_theta = da * nG * ae + a * dG * ae + a * nG * g * _rho(phi, y, th) + g * a * nG * ae
    l_theta = l_theta + u * _nrm(thn)
    return _Lin(J, l_theta, l_P)


def _lin_mrls(th, P, phi, y, prm, eps, eta, u, m_extra) -> _Lin:
    k, n = th.shape
    p = phi.shape[1]
    a_, c_, b_, d_ = (float(prm[x]) for x in ("alpha", "gamma", "beta", "delta"))
    m = 3 * n + 2 * p + 6 + m_extra["input"]
    g = _gamma(m, u)
    I = np.eye(n)
    G = P @ _T(phi)
    S = phi @ G + eps[:, None, None] * np.eye(p)[None]
    Sinv = np.linalg.inv(S)
    K = G @ Sinv
    e = y - np.einsum("kpn,kn->kp", phi, th)
    Kf = K @ phi
    F = I[None] - Kf
    w = np.einsum("kqn,kq->kn", phi, np.einsum("kpq,kq->kp", Sinv, e))
    M = n + n * n
    J = np.zeros((k, M, M))
    J[:, :n, :n] = I[None] - eta[:, None, None] * Kf
    J[:, :n, n:] = eta[:, None, None] * np.einsum("kia,kb->kiab", F, w).reshape(k, n, n * n)
    T = _commutation(n)
    Ik = np.broadcast_to(I, (k, n, n))
    J[:, n:, n:] = (
        c_ * np.eye(n * n)[None]
        - a_ * (_kron(Ik, Kf) + _kron(Kf, Ik) @ T - _kron(Kf, Kf))
        - d_ * (_kron(P, Ik) + _kron(Ik, P))
    )
    thn = th + eta[:, None] * np.einsum("knp,kp->kn", K, e)
    nP = _fro(P)
    d_corr, l_gain = _local_gain(
        g, u, nP, _fro(phi), _fro(G), _fro(K), _fro(Sinv), eps * math.sqrt(p), e, _rho(phi, y, th), thn
    )
    dP2 = g * nP * nP
    l_P = a_ * d_corr + d_ * dP2 + g * ((abs(c_) + a_) * nP + b_ * math.sqrt(n) + d_ * _fro(P @ P))
    l_theta = eta * (l_gain - u * _nrm(thn)) + u * _nrm(thn)
    return _Lin(J, l_theta, l_P, aux={"kappa_S": _cond(S)})


# -- propagation -------------------------------------------------------------------------------
def _data_chunk(data: StepData, ref: ExactTrajectory, k0: int, k1: int):
    th = ref.theta[k0:k1] + ref.theta_lo[k0:k1]
    P = None if ref.P is None else ref.P[k0:k1] + ref.P_lo[k0:k1]
    return th, P, data.phis[k0:k1], data.ys[k0:k1]


def _lin_chunk(
    data: StepData, ref: ExactTrajectory, k0: int, k1: int, u: float, inp: int, formulation: str | None = None
) -> _Lin:
    th, P, phi, y = _data_chunk(data, ref, k0, k1)
    alg = data.algorithm
    m_extra = {"input": inp, "scalarB": data.scalar_B, "formulation": formulation}
    if alg in ("rls", "crf", "vrf", "matrix"):
        assert data.B is not None and P is not None
        Qinv = None if data.Qinv is None else data.Qinv[k0:k1]
        return _lin_riccati(th, P, phi, y, data.B[k0:k1], Qinv, u, m_extra)
    if alg == "efra":
        assert P is not None
        return _lin_efra(th, P, phi, y, data.params, u, m_extra)
    if alg == "mrls":
        assert P is not None
        eps = np.asarray(data.params["eps"], dtype=float)[k0:k1]
        eta = np.asarray(data.params["eta"], dtype=float)[k0:k1]
        return _lin_mrls(th, P, phi, y, data.params, eps, eta, u, m_extra)
    if alg == "sgd":
        return _lin_sgd(data, th, k0, k1, u, inp)
    raise ValueError(f"algorithm: expected one of {ALGORITHMS}, found {alg!r}")


def _lin_sgd(data: StepData, th: np.ndarray, k0: int, k1: int, u: float, inp: int) -> _Lin:
    """(8.5) on (8.13): ``x' = x + mu sum_i phi_{k-i}^T W (y_{k-i} - phi_{k-i} x)``, ``J = I - mu A_k``."""
    n = th.shape[1]
    mu = np.asarray(data.params["mu"], dtype=float)
    window = np.asarray(data.params["window"], dtype=int)
    W = data.params.get("W")
    rule = bool(data.params.get("mu_rule", False))
    k = k1 - k0
    J = np.zeros((k, n, n))
    l_theta = np.zeros(k)
    for j in range(k):
        kk = k0 + j
        lk = int(window[kk])
        Phi = data.phis[kk - lk : kk + 1][::-1]  # phi_{k-i}, i = 0..l_k
        Y = data.ys[kk - lk : kk + 1][::-1]
        p = Phi.shape[1]
        Wm = np.eye(p) if W is None else np.asarray(W, dtype=float)
        A = np.einsum("ipn,pq,iqm->nm", Phi, Wm, Phi)
        x = th[j]
        r = Y - np.einsum("ipn,n->ip", Phi, x)
        grad = -np.einsum("ipn,pq,iq->n", Phi, Wm, r)
        m = 2 * n + 2 * p + lk + 4 + inp
        g = _gamma(m, u)
        rho = np.linalg.norm(np.abs(Y) + np.einsum("ipn,n->ip", np.abs(Phi), np.abs(x)), axis=-1)
        nPW = np.sqrt(np.sum(Phi * Phi, axis=(-2, -1))) * np.linalg.norm(Wm)
        J[j] = np.eye(n) - mu[kk] * A
        xn = x - mu[kk] * grad
        dmu = 0.0
        if rule:
            lmax = float(np.linalg.eigvalsh(A)[-1]) if np.any(A) else 0.0
            if lmax > 0:
                dmu = float(_gamma(2 * n + p + lk + 2 + inp, u)) * mu[kk] * float(np.linalg.norm(A)) / lmax
        elif inp:
            dmu = u * mu[kk]
        l_theta[j] = (
            g * mu[kk] * float(np.sum(nPW * rho)) + dmu * float(np.linalg.norm(grad)) + u * float(np.linalg.norm(xn))
        )
    return _Lin(J, l_theta, None)


def _theorem7_extend(
    lin: _Lin, data: StepData, ref: ExactTrajectory, k0: int, k1: int, u: float, inp: int, block: bool
) -> dict:
    """Theorem 7 beyond Corollary 2: the error bound of a float ``R_k`` (always) and, when some
    ``R_k`` is singular (``block``), the ``r_k = R_k alpha_k`` block of the state and the
    ``P_{k+1} (Pi_k - I) gamma_k`` term of (6.18) in the Jacobians.

    With ``A = P_k^{-1}``, ``M = B_k^{-T} A B_k^{-1}``, ``D = M - A``: ``r' = Pi (r + D theta)``,
    ``d(D theta) = -B^{-T} A X A B^{-1} theta + A X A theta``; the term's derivative is
    ``dP' v + P' (Pi - I)(dr + d(D theta) + D dtheta)`` with ``v = (Pi - I) gamma``.  ``Pi`` is
    held fixed (the rank decision is the reference's); its rounding enters as a local error
    ``||dR|| / gap`` (Davis-Kahan) with ``gap`` the smallest nonzero ``|eig(R_k)|``.
    """
    t7 = data.theorem7
    assert t7 is not None and data.B is not None and ref.P is not None
    k = k1 - k0
    n = ref.n
    th = ref.theta[k0:k1] + ref.theta_lo[k0:k1]
    P = ref.P[k0:k1] + ref.P_lo[k0:k1]
    Bm = data.B[k0:k1]
    A = np.linalg.inv(P)
    A = 0.5 * (A + _T(A))
    Binv = np.linalg.inv(Bm)
    Mk = _T(Binv) @ A @ Binv
    D = Mk - A
    kP = np.linalg.cond(P)
    kB = np.linalg.cond(Bm)
    m = 4 * n + 4 + inp
    g = float(_gamma(m, u))
    nA, nM = _fro(A), _fro(Mk)
    dA = g * kP * nA  # inversion of P_k: relative error kappa(P_k) u
    dM = g * (kP + 2 * kB) * nM  # and of B_k, used twice
    nth = _nrm(th)
    r_prev = t7["r_prev"][k0:k1]
    d_gamma = g * (_nrm(r_prev) + _fro(D) * nth) + (dA + dM) * nth
    out = {
        "nA": nA,
        "nM": nM,
        "dA": dA,
        "dM": dM,
        "nBinv2": np.linalg.norm(Binv, ord=2, axis=(-2, -1)) ** 2,
        "d_gamma": d_gamma,
        "g": np.full(k, g),
        "singular": t7["rank"][k0:k1] < n,
    }
    if not block:
        return out
    Pn = ref.P[k0 + 1 : k1 + 1] + ref.P_lo[k0 + 1 : k1 + 1]
    Pi = t7["Pi"][k0:k1]
    gam = t7["gamma"][k0:k1]
    I = np.eye(n)
    N1 = n + n * n
    J = np.zeros((k, N1 + n, N1 + n))
    J[:, :N1, :N1] = lin.J
    BtA = _T(Binv) @ A
    ABt = np.einsum("kab,kb->ka", A @ Binv, th)
    At = np.einsum("kab,kb->ka", A, th)
    dDtheta = -np.einsum("kia,kb->kiab", BtA, ABt).reshape(k, n, n * n) + np.einsum("kia,kb->kiab", A, At).reshape(
        k, n, n * n
    )
    J[:, N1:, N1:] = Pi
    J[:, N1:, :n] = Pi @ D
    J[:, N1:, n:N1] = Pi @ dDtheta
    singular = out["singular"]
    PmI = Pi - I[None]
    if np.any(singular):
        vv = np.einsum("kab,kb->ka", PmI, gam)  # (Pi - I) gamma
        phi = data.phis[k0:k1]
        L = Bm @ P @ _T(Bm)
        G = L @ _T(phi)
        S = phi @ G + (np.eye(phi.shape[1])[None] if data.Qinv is None else data.Qinv[k0:k1])
        Kg = G @ np.linalg.inv(S)
        FB = (I[None] - Kg @ phi) @ Bm
        w2 = np.einsum("kan,ka->kn", FB, vv)  # FB^T v
        PP = Pn @ PmI
        add_P = np.einsum("kia,kb->kiab", FB, w2).reshape(k, n, n * n) + PP @ dDtheta
        sel = singular[:, None, None]
        J[:, :n, :n] += np.where(sel, PP @ D, 0.0)
        J[:, :n, n:N1] += np.where(sel, add_P, 0.0)
        J[:, :n, N1:] = np.where(sel, PP, 0.0)
    lin.J = J
    out["gamma_norm"] = _nrm(gam)
    out["Pn_norm"] = np.linalg.norm(Pn, ord=2, axis=(-2, -1))
    out["PmI_norm"] = np.linalg.norm(PmI, ord=2, axis=(-2, -1))
    return out


@dataclass
class Prediction:
    """Predicted tolerances along a reference trajectory (see the module docstring).

    Attributes
    ----------
    u : float
        Unit roundoff the prediction is for.
    tol_theta, tol_P : ndarray (K+1,)
        Bounds on ``||theta_hat_k - theta_k||_2`` and ``||P_hat_k - P_k||_F`` (``tol_P`` is
        ``None`` for SGD); after :meth:`certified` they include the reference's radius.
    valid : ndarray (K+1,) of bool
        Steps the model covers (linearisation valid, finite, and after :meth:`certified` the
        reference certified to 1 % of the tolerance).  Invalid steps are beyond working precision;
        once a step is invalid every later one is.
    loewner : ndarray (K+1,)
        ``tol_P_k / lambda_min(P_k)``, the relative covariance error the bound allows.
    kappa_P : ndarray (K+1,)
        Condition numbers of the reference ``P_k``.
    band_R : ndarray (K,) or None
        Theorem 7: the bound on the error of a float ``R_k``; the rank of ``R_k`` is ill-posed where
        an eigenvalue of the reference ``R_k`` lies within it (including exact zeros).
    kappa_S : ndarray (K,) or None
        Condition numbers of the innovation matrices ``S_k``.
    reason : str
        Why the first invalid step is invalid ("" if all valid).
    reason_uncertified : str
        After :meth:`certified`: why the reference is too wide at some step (``""`` if it is not).
    bits_needed : int
        After :meth:`certified`: more bits that would make the reference narrow enough.
    """

    u: float
    tol_theta: np.ndarray
    tol_P: np.ndarray | None
    valid: np.ndarray
    loewner: np.ndarray
    kappa_P: np.ndarray
    band_R: np.ndarray | None = None
    kappa_S: np.ndarray | None = None
    reason: str = ""
    reason_uncertified: str = ""
    bits_needed: int = 0

    @property
    def verifiable_steps(self) -> int:
        """Index of the first invalid step (``K + 1`` if every step is covered)."""
        bad = np.flatnonzero(~self.valid)
        return int(bad[0]) if bad.size else int(self.valid.shape[0])

    def certified(self, ref: ExactTrajectory) -> Prediction:
        """Add the reference's radius to the tolerances; steps where the radius exceeds
        :data:`REFERENCE_FRACTION` of the tolerance become invalid, and ``bits_needed`` says how
        many more bits would bring the radius there."""
        K = self.tol_theta.shape[0]
        rads = [(ref.theta_rad[:K], self.tol_theta)]
        if self.tol_P is not None and ref.P_rad is not None:
            rads.append((ref.P_rad[:K], self.tol_P))
        ok = np.ones(K, dtype=bool)
        worst = 1.0
        for rad, tol in rads:
            with np.errstate(divide="ignore", invalid="ignore"):
                q = np.where(rad == 0, 0.0, rad / (REFERENCE_FRACTION * tol))
            q = np.where(self.valid, q, 0.0)
            ok &= q <= 1.0
            worst = max(worst, float(np.max(q)) if q.size else 0.0)
        valid = self.valid & ok
        reason_unc = ""
        bits = 0
        if not np.all(ok):
            kb = int(np.flatnonzero(~ok)[0])
            reason_unc = f"step {kb}: the reference radius exceeds {REFERENCE_FRACTION:g} of the tolerance"
            bits = int(math.ceil(math.log2(worst))) + 8 if math.isfinite(worst) else 10**6
        if not np.all(valid):
            valid[int(np.flatnonzero(~valid)[0]) :] = False
        reason = self.reason if self.reason else reason_unc
        return Prediction(
            self.u,
            self.tol_theta + ref.theta_rad[:K],
            None if self.tol_P is None or ref.P_rad is None else self.tol_P + ref.P_rad[:K],
            valid,
            self.loewner,
            self.kappa_P,
            self.band_R,
            self.kappa_S,
            reason,
            reason_unc,
            bits,
        )


def predict(
    data: StepData,
    ref: ExactTrajectory,
    u: float,
    *,
    until: int | None = None,
    formulation: str | None = None,
) -> Prediction:
    """Predict per-step tolerances for a candidate with unit roundoff ``u`` (see module docstring).

    Parameters
    ----------
    data : StepData
        The inputs of every step (with the reference's Theorem-7 extras for matrix forgetting).
    ref : ExactTrajectory
        The reference trajectory (double-double).
    u : float
        The candidate's unit roundoff.
    until : int, optional
        Predict only steps ``0..until`` (default: the whole trajectory).
    formulation : str, optional
        A weaker textbook formulation of :mod:`oracles.conformance.formulations` (Riccati family): its own
        local errors are added to those of the stable evaluation (:func:`_formulation_terms`).

    Returns
    -------
    Prediction
        Without the reference's radius; call :meth:`Prediction.certified` to add it.
    """
    K = ref.steps if until is None else min(int(until), ref.steps)
    n = ref.n
    has_P = ref.P is not None
    inp = 4 if u > U64 else 0
    u_in = u if u > U64 else 0.0
    band = data.algorithm == "matrix" and data.theorem7 is not None
    t7 = band and bool(np.any(data.theorem7["rank"][:K] < n))  # type: ignore[index]
    N1 = n + (n * n if has_P else 0)
    Mdim = N1 + (n if t7 else 0)
    # initial state: rounding of theta_0, P_0 to working precision
    Y = np.zeros((Mdim, Mdim))
    th0 = ref.theta[0] + ref.theta_lo[0]
    Y[:n, :n] = np.eye(n) * (u_in * float(np.linalg.norm(th0))) ** 2
    dR = 0.0
    if has_P:
        assert ref.P is not None
        Y[n:N1, n:N1] = np.eye(n * n) * (u_in * float(_fro(ref.P[0]))) ** 2
        if formulation == "information":  # P_0 -> R_0 = P_0^{-1} -> P_0 again: two inversions
            with np.errstate(all="ignore"):
                r0 = 2.0 * float(_gamma(2 * n + 2 + inp, u)) * float(_cond(ref.P[0])) * float(_fro(ref.P[0]))
            Y[n:N1, n:N1] += np.eye(n * n) * (r0 if math.isfinite(r0) else 0.0) ** 2
    if band:
        assert ref.P is not None
        A0 = np.linalg.inv(ref.P[0])
        gi = float(_gamma(n + 2 + inp, u)) * float(np.linalg.cond(ref.P[0]))
        dR = gi * float(_fro(A0))  # R_{-1} = P_0^{-1}
        if t7:
            Y[N1:, N1:] = np.eye(n) * (gi * float(np.linalg.norm(A0 @ th0))) ** 2  # r_{-1} = P_0^{-1} theta_0
    # the state is propagated in normalised coordinates: theta_k (and r_k) divided by ||theta_k||,
    # P_k by ||P_k||_F, so that neither huge nor tiny states under- or overflow the squared radii
    # of Y (any positive scaling is an exact change of coordinates of the ellipsoid)
    # per step: ||theta_k|| (a zero theta_k borrows its successor's norm, or 1)
    nth = _nrm(ref.theta[: K + 1] + ref.theta_lo[: K + 1])
    s_th = np.where((nth > 0) & np.isfinite(nth), nth, 0.0)
    nxt = np.concatenate([s_th[1:], [0.0]])
    s_th = np.where(s_th > 0, s_th, np.where(nxt > 0, nxt, 1.0))
    if has_P:
        assert ref.P is not None
        sP = _fro(ref.P[: K + 1])
        sP = np.where((sP > 0) & np.isfinite(sP), sP, 1.0)
    else:
        sP = np.ones(K + 1)

    def scale(k: int) -> np.ndarray:
        d = np.full(Mdim, 1.0 / s_th[k])
        if has_P:
            d[n:N1] = 1.0 / sP[k]
        return d

    d0 = scale(0)
    Y = Y * np.outer(d0, d0)
    tol_theta = np.zeros(K + 1)
    tol_P = np.zeros(K + 1) if has_P else None
    tol_theta[0] = s_th[0] * math.sqrt(max(float(np.linalg.eigvalsh(Y[:n, :n])[-1]), 0.0))
    if has_P:
        assert tol_P is not None
        tol_P[0] = sP[0] * math.sqrt(max(float(Y[n, n]), 0.0))
    band_R = np.full(K, np.nan) if band else None
    kappa_S = np.full(K, np.nan)
    # steps are linearised while the reference states stay finite (an overflowed reference makes
    # every later bound infinite: those states are beyond the range the model covers)
    fin_states = np.all(np.isfinite(ref.theta[: K + 1]), axis=-1)
    if has_P:
        fin_states &= np.all(np.isfinite(ref.P[: K + 1]), axis=(-2, -1))  # type: ignore[index]
    K_lin = K if np.all(fin_states) else max(0, int(np.flatnonzero(~fin_states)[0]) - 1)
    tol_theta[K_lin + 1 :] = np.inf
    if tol_P is not None:
        tol_P[K_lin + 1 :] = np.inf
    with np.errstate(all="ignore"):
        for k0 in range(0, K_lin, _CHUNK):
            k1 = min(K_lin, k0 + _CHUNK)
            try:
                lin = _lin_chunk(data, ref, k0, k1, u, inp, formulation)
                t7x = _theorem7_extend(lin, data, ref, k0, k1, u, inp, t7) if band else None
            except (np.linalg.LinAlgError, ValueError, FloatingPointError):
                tol_theta[k0 + 1 :] = np.inf
                if tol_P is not None:
                    tol_P[k0 + 1 :] = np.inf
                break
            if "kappa_S" in lin.aux:
                kappa_S[k0:k1] = lin.aux["kappa_S"]
            for j in range(k1 - k0):
                k = k0 + j
                dk, dk1 = scale(k), scale(k + 1)
                Jk = lin.J[j] * (dk1[:, None] / dk[None, :])
                Yp = Jk @ Y @ Jk.T
                l_th = float(lin.l_theta[j])
                l_P = float(lin.l_P[j]) if lin.l_P is not None else 0.0
                l_r = 0.0
                if t7x is not None:
                    # the error of a float R_k: rounding of the sum (6.21), the inversions, and the
                    # propagated covariance error (dA = A dP A)
                    tolPk = float(tol_P[k]) if tol_P is not None else 0.0
                    nA = float(t7x["nA"][j])
                    dR += float(t7x["g"][j]) * (float(t7x["nM"][j]) + nA) + float(t7x["dA"][j]) + float(t7x["dM"][j])
                    dR += nA * nA * (1.0 + float(t7x["nBinv2"][j])) * tolPk
                    assert band_R is not None
                    band_R[k] = dR
                    if t7:
                        l_r = float(t7x["d_gamma"][j])
                        if bool(t7x["singular"][j]):
                            gap = float(data.theorem7["gap"][k])  # type: ignore[index]
                            dPi = dR / gap if gap > 0 else math.inf
                            l_r += dPi * float(t7x["gamma_norm"][j])
                            l_th += float(t7x["Pn_norm"][j]) * (
                                float(t7x["PmI_norm"][j]) * float(t7x["d_gamma"][j]) + dPi * float(t7x["gamma_norm"][j])
                            )
                # Minkowski sum of the propagated ellipsoid and the local balls of each block (A4),
                # with weights t_i proportional to the square roots of the traces
                lt, lp, lr = l_th / s_th[k + 1], l_P / sP[k + 1], l_r / s_th[k + 1]
                parts = [
                    float(np.trace(Yp)),
                    lt * lt * n,
                    lp * lp * n * n if has_P else 0.0,
                    lr * lr * n if t7 else 0.0,
                ]
                roots = [math.sqrt(max(x, 0.0)) if math.isfinite(x) else math.inf for x in parts]
                tot = sum(roots)
                if not math.isfinite(tot):
                    Y = np.full_like(Y, np.inf)
                elif tot > 0:
                    Ynew = Yp * (tot / roots[0]) if roots[0] > 0 else np.zeros_like(Y)
                    if roots[1] > 0:
                        Ynew[:n, :n] += np.eye(n) * (lt * lt * tot / roots[1])
                    if has_P and roots[2] > 0:
                        Ynew[n:N1, n:N1] += np.eye(n * n) * (lp * lp * tot / roots[2])
                    if t7 and roots[3] > 0:
                        Ynew[N1:, N1:] += np.eye(n) * (lr * lr * tot / roots[3])
                    Y = 0.5 * (Ynew + Ynew.T)
                else:
                    Y = Yp
                blk = Y[:n, :n]
                ev_t = np.linalg.eigvalsh(blk)[-1] if np.all(np.isfinite(blk)) else np.inf
                tol_theta[k + 1] = s_th[k + 1] * math.sqrt(max(float(ev_t), 0.0))
                if has_P:
                    blk = Y[n:N1, n:N1]
                    ev_p = np.linalg.eigvalsh(blk)[-1] if np.all(np.isfinite(blk)) else np.inf
                    tol_P[k + 1] = sP[k + 1] * math.sqrt(max(float(ev_p), 0.0))  # type: ignore[index]
    # validity (A3) and the safety factor of the second-order terms
    valid = np.ones(K + 1, dtype=bool)
    reason = ""
    if has_P:
        assert ref.P is not None and tol_P is not None
        Pk = ref.P[: K + 1]
        with np.errstate(all="ignore"):
            fin = np.all(np.isfinite(Pk), axis=(-2, -1))
            ev = np.linalg.eigvalsh(np.where(fin[:, None, None], 0.5 * (Pk + _T(Pk)), np.eye(n)))
            lmin = np.where(fin, ev[:, 0], np.nan)
            kappa = np.where(fin, np.abs(ev[:, -1] / lmin), np.inf)
            loew = np.where(lmin > 0, tol_P / lmin, np.inf)
        lin_ok = loew <= LINEARISATION_LIMIT
        safety = np.where(lin_ok, 1.0 / (1.0 - np.minimum(loew, LINEARISATION_LIMIT)), 1.0)
        tol_theta = tol_theta * safety
        tol_P = tol_P * safety
        valid &= lin_ok
        if not np.all(lin_ok):
            kb = int(np.flatnonzero(~lin_ok)[0])
            reason = (
                f"step {kb}: the covariance error bound {tol_P[kb]:.3g} exceeds {LINEARISATION_LIMIT:g} "
                f"lambda_min(P_k) = {lmin[kb]:.3g} (kappa(P_k) = {kappa[kb]:.3g}): beyond working precision"
            )
    else:
        loew = np.zeros(K + 1)
        kappa = np.ones(K + 1)
    fin = np.isfinite(tol_theta) & (np.isfinite(tol_P) if tol_P is not None else True)
    if not np.all(fin) and not reason:
        kb = int(np.flatnonzero(~fin)[0])
        reason = f"step {kb}: the error bound is not finite (overflow, or an infinitely ill-conditioned step)"
    valid &= fin
    if not np.all(valid):
        valid[int(np.flatnonzero(~valid)[0]) :] = False
    return Prediction(u, tol_theta, tol_P, valid, loew, kappa, band_R, kappa_S, reason)


# -- comparison ----------------------------------------------------------------------------------
def lre(err: np.ndarray, size: np.ndarray, u: float) -> np.ndarray:
    """Digits of agreement ``-log10(err / size)`` (log relative error), capped at ``-log10(u)``;
    ``size = 0`` uses the absolute error."""
    cap = -math.log10(u)
    err = np.asarray(err, dtype=float)
    size = np.asarray(size, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        rel = np.where(size > 0, err / np.where(size > 0, size, 1.0), err)
        out = np.where(rel > 0, -np.log10(rel), cap)
    return np.clip(np.where(np.isfinite(out), out, 0.0), 0.0, cap)


@dataclass
class Agreement:
    """Per-step agreement of a candidate with the reference.

    Attributes
    ----------
    steps : int
        Number of states compared (``0..steps-1``).
    err_theta, err_P : ndarray
        ``||theta_hat_k - theta_k||_2`` and ``||P_hat_k - P_k||_F`` (``err_P`` None without P).
    rel_theta, rel_P : ndarray
        The same relative to ``||theta_k||``, ``||P_k||_F``.
    lre_theta, lre_P : ndarray
        Digits of agreement.
    tol_theta, tol_P : ndarray
        The predicted tolerances at these steps.
    ratio : ndarray
        ``max(err_theta / tol_theta, err_P / tol_P)`` per step (0 where both are 0).
    first_failure : int or None
        First step checked with ``ratio > 1``.
    failed_part : str
        ``"theta"`` or ``"P"`` (the part that failed first), ``""`` otherwise.
    checked : int
        Number of states checked (the model's verifiable prefix, within ``until``).
    verdict : str
        ``"pass"``, ``"fail"`` or ``"beyond-precision"`` (passed every checked step but stopped at
        an unverifiable one before the end).
    """

    steps: int
    err_theta: np.ndarray
    err_P: np.ndarray | None
    rel_theta: np.ndarray
    rel_P: np.ndarray | None
    lre_theta: np.ndarray
    lre_P: np.ndarray | None
    tol_theta: np.ndarray
    tol_P: np.ndarray | None
    ratio: np.ndarray
    first_failure: int | None
    failed_part: str
    checked: int
    verdict: str
    reason: str = ""

    @property
    def max_ratio(self) -> float:
        r = self.ratio[: self.checked]
        return float(r.max()) if r.size else 0.0

    def summary(self) -> str:
        if self.verdict == "fail":
            k = self.first_failure
            assert k is not None
            part = self.failed_part
            err = self.err_theta[k] if part == "theta" else self.err_P[k]  # type: ignore[index]
            tol = self.tol_theta[k] if part == "theta" else self.tol_P[k]  # type: ignore[index]
            return f"{part}_{k}: error {err:.3g} > tolerance {tol:.3g} (ratio {self.ratio[k]:.3g})"
        lre_min = float(self.lre_theta[: self.checked].min()) if self.checked else float("nan")
        return (
            f"{self.verdict}: {self.checked} states checked, max error/tolerance {self.max_ratio:.3g}, "
            f"min LRE(theta) {lre_min:.1f}"
        )


def _diff(hat: np.ndarray, hi: np.ndarray, lo: np.ndarray) -> np.ndarray:
    with np.errstate(all="ignore"):
        return (hat - hi) - lo


def compare(
    theta: np.ndarray,
    P: np.ndarray | None,
    ref: ExactTrajectory,
    pred: Prediction,
    *,
    until: int | None = None,
) -> Agreement:
    """Compare a candidate's ``theta_k`` (and ``P_k``) with the reference, step by step.

    Parameters
    ----------
    theta : ndarray (K'+1, n)
        The candidate's states ``theta_0..theta_K'`` (``K' <= K``; a candidate that stopped early
        has fewer).
    P : ndarray (K'+1, n, n) or None
    ref : ExactTrajectory
    pred : Prediction
        From :func:`predict` for the candidate's unit roundoff.
    until : int, optional
        Compare only states ``0..until`` (an ill-posed step after it).

    Returns
    -------
    Agreement
    """
    th = np.asarray(theta, dtype=np.float64)
    steps = min(th.shape[0], pred.tol_theta.shape[0], ref.theta.shape[0])
    if until is not None:
        steps = min(steps, int(until) + 1)
    th = th[:steps]
    with np.errstate(all="ignore"):
        dth = _nrm(_diff(th, ref.theta[:steps], ref.theta_lo[:steps]))
        sth = _nrm(ref.theta[:steps])
    dth = np.where(np.isfinite(dth), dth, np.inf)
    tol_t = pred.tol_theta[:steps]
    has_P = P is not None and ref.P is not None and pred.tol_P is not None
    dP = sP = tol_p = None
    if has_P:
        Pc = np.asarray(P, dtype=np.float64)[:steps]
        with np.errstate(all="ignore"):
            dP = _fro(_diff(Pc, ref.P[:steps], ref.P_lo[:steps]))  # type: ignore[index]
            sP = _fro(ref.P[:steps])  # type: ignore[index]
        dP = np.where(np.isfinite(dP), dP, np.inf)
        tol_p = pred.tol_P[:steps]  # type: ignore[index]

    def ratio(d: np.ndarray, t: np.ndarray) -> np.ndarray:
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(t > 0, d / np.where(t > 0, t, 1.0), np.where(d > 0, np.inf, 0.0))

    r_t = ratio(dth, tol_t)
    r_p = ratio(dP, tol_p) if has_P else np.zeros_like(r_t)  # type: ignore[arg-type]
    r = np.maximum(r_t, r_p)
    checked = min(steps, pred.verifiable_steps)
    bad = np.flatnonzero(r[:checked] > 1.0)
    first = int(bad[0]) if bad.size else None
    part = ""
    if first is not None:
        part = "theta" if r_t[first] > 1.0 else "P"
        verdict = "fail"
    elif checked < min(th.shape[0], ref.theta.shape[0]) and (until is None or checked <= until):
        verdict = "beyond-precision"
    else:
        verdict = "pass"
    with np.errstate(all="ignore"):
        rel_t = np.where(sth > 0, dth / np.where(sth > 0, sth, 1.0), dth)
        rel_p = None if not has_P else np.where(sP > 0, dP / np.where(sP > 0, sP, 1.0), dP)  # type: ignore[operator]
    return Agreement(
        steps=steps,
        err_theta=dth,
        err_P=dP,
        rel_theta=rel_t,
        rel_P=rel_p,
        lre_theta=lre(dth, sth, pred.u),
        lre_P=None if not has_P else lre(dP, sP, pred.u),  # type: ignore[arg-type]
        tol_theta=tol_t,
        tol_P=tol_p,
        ratio=r,
        first_failure=first,
        failed_part=part,
        checked=checked,
        verdict=verdict,
        reason=pred.reason if verdict == "beyond-precision" else "",
    )


# -- forgetting laws (threshold-aware) -----------------------------------------------------------
@dataclass
class LawCheck:
    """A candidate's ``beta_k`` against a forgetting law evaluated on the candidate's own residuals.

    Attributes
    ----------
    ok : bool
    first_bad : int or None
        First step whose ``beta_k`` is outside the tolerance of every admissible branch.
    expected, found, tol : ndarray (K,)
        The law's value (the active branch, or the candidate's branch where the activation is
        ambiguous), the candidate's ``beta_k`` and the tolerance.
    ambiguous : ndarray (K,) of bool
        Steps where the activation test of (4.29) is within rounding of its threshold.
    """

    ok: bool
    first_bad: int | None
    expected: np.ndarray
    found: np.ndarray
    tol: np.ndarray
    ambiguous: np.ndarray
    law: str = ""

    def summary(self) -> str:
        if self.ok:
            return f"{self.law}: every beta_k within tolerance ({int(self.ambiguous.sum())} ambiguous activations)"
        k = self.first_bad
        assert k is not None
        return (
            f"{self.law} at step {k}: beta_k = {self.found[k]!r}, the law gives {self.expected[k]!r} "
            f"+/- {self.tol[k]:.3g}"
        )


def _residuals_exact(theta: np.ndarray, phis: np.ndarray, ys: np.ndarray) -> np.ndarray:
    """``y_k - phi_k theta_hat_k`` in exact arithmetic from the candidate's floats, as float64."""
    K, p, n = phis.shape
    out = np.empty((K, p))
    for k in range(K):
        for i in range(p):
            s = Fraction(float(ys[k, i]))
            for j in range(n):
                s -= Fraction(float(phis[k, i, j])) * Fraction(float(theta[k, j]))
            out[k, i] = float(s)
    return out


def check_law(
    law: Any, theta: np.ndarray, phis: np.ndarray, ys: np.ndarray, beta: np.ndarray, u: float, scale: float = 1.0
) -> LawCheck:
    """Check reported ``beta_k`` against ``law`` ((4.28), (4.29) = (6.36), (5.1)) on the candidate's
    own residuals ``y_k - phi_k theta_hat_k`` (recomputed exactly from its ``theta_hat_k``).

    The tolerance is the effect of the candidate's rounding: the residual's (``gamma_{n+1}`` times
    ``|y| + |phi| |theta|``), the norm's and the law's own arithmetic (``pow`` as ``exp(alpha
    log r)``).  Where ``E_tau^2`` of (4.29) is within that rounding of ``threshold^2``, both branches
    are accepted (the step is *ambiguous*, not a failure).
    """
    from estimators import forgetting as FL

    K, p, n = phis.shape
    beta = np.asarray(beta, dtype=np.float64).reshape(-1)[:K]
    K = min(K, beta.shape[0], theta.shape[0])
    e = _residuals_exact(theta[:K], phis[:K], ys[:K])
    g = float(_gamma(n + p + 2, u))
    rho = np.linalg.norm(np.abs(ys[:K]) + np.einsum("kpn,kn->kp", np.abs(phis[:K]), np.abs(theta[:K])), axis=-1)
    de = g * rho  # bound on the rounding of ||e_k||
    r = np.linalg.norm(e, axis=-1)
    exp = np.empty(K)
    tol = np.empty(K)
    amb = np.zeros(K, dtype=bool)
    alt = np.full(K, np.nan)
    name = type(law).__name__
    if isinstance(law, FL.SaturatedResidual):
        exp = 1.0 + law.eta * np.minimum(r, law.gamma)
        tol = law.eta * (de + g * r) + 2 * u * exp
        name = "(4.28) SaturatedResidual"
    elif isinstance(law, FL.ResidualPower):
        a = float(law.alpha)
        with np.errstate(divide="ignore", invalid="ignore"):
            rp = r**a
            d_pow = np.where(r > 0, a * r ** (a - 1.0) * de, de**a)
            lg = np.where(r > 0, np.abs(np.log(np.where(r > 0, r, 1.0))), 0.0)
        exp = 1.0 + law.eta * rp
        tol = law.eta * (d_pow + rp * g * (1.0 + a * lg)) + 2 * u * exp
        name = "(5.1) ResidualPower"
    elif isinstance(law, FL.WindowedResidual):
        tau = int(law.tau)
        r2 = r * r
        dr2 = 2 * r * de + de * de + g * r2
        for k in range(K):
            lo = max(0, k - tau)
            E2 = float(np.sum(r2[lo : k + 1])) / tau
            dE2 = float(np.sum(dr2[lo : k + 1])) / tau + float(_gamma(tau + 2, u)) * E2
            E = math.sqrt(E2)
            dE = dE2 / (2 * E) if E > 0 else math.sqrt(dE2)
            on = 1.0 + law.eta * min(E, law.gamma)
            thr2 = float(law.threshold) ** 2
            d_on = law.eta * dE + 2 * u * on
            if abs(E2 - thr2) <= dE2 + 2 * u * max(E2, thr2):
                amb[k] = True
                exp[k] = on if E2 > thr2 else 1.0
                alt[k] = 1.0 if E2 > thr2 else on
                tol[k] = d_on
            elif E2 > thr2:
                exp[k], tol[k] = on, d_on
            else:
                exp[k], tol[k] = 1.0, 0.0
        name = "(4.29) WindowedResidual"
    else:
        raise TypeError(f"law: no threshold-aware check for {type(law).__name__}")
    tol = tol * scale
    with np.errstate(invalid="ignore"):
        ok_main = np.abs(beta[:K] - exp) <= tol
        ok_alt = np.where(amb, np.abs(beta[:K] - alt) <= tol, False)
    good = ok_main | ok_alt
    expected = np.where(ok_alt & ~ok_main, alt, exp)
    bad = np.flatnonzero(~good)
    return LawCheck(bool(bad.size == 0), int(bad[0]) if bad.size else None, expected, beta[:K], tol, amb, name)


# -- VDF / VRDF rules ------------------------------------------------------------------------------
@dataclass
class RuleCheck:
    """A candidate's ``B_k`` against (6.28)-(6.30) (VDF) or (6.31)-(6.32) (VRDF) on its own ``P_k``.

    Attributes
    ----------
    ok : bool
    first_bad : int or None
    detail : str
        What failed at ``first_bad`` (symmetry, eigenvalues, a clearly excited or unexcited
        direction with the wrong factor).
    ambiguous : ndarray (K,) of bool
        Steps with a direction whose excitation ``||phi_k u_i||`` is within rounding of ``eps``,
        or an eigenvalue cluster of ``P_k`` holding directions on both sides (either outcome
        accepted there).
    """

    ok: bool
    first_bad: int | None
    detail: str
    ambiguous: np.ndarray
    rule: str = ""

    def summary(self) -> str:
        if self.ok:
            return f"{self.rule}: every B_k is the rule's ({int(self.ambiguous.sum())} ambiguous steps)"
        return f"{self.rule} at step {self.first_bad}: {self.detail}"


def check_rule(
    rule: Any,
    P: np.ndarray,
    phis: np.ndarray,
    B: np.ndarray,
    u: float,
    beta: np.ndarray | None = None,
    scale: float = 1.0,
) -> RuleCheck:
    """Check reported ``B_k`` against a VDF/VRDF rule evaluated on the candidate's own ``P_k``.

    For each eigenvalue cluster of ``P_hat_k`` (eigenvalues closer than ``gamma_n ||P_hat_k||``
    are one cluster, since a float eigensolver cannot separate them) with orthonormal basis
    ``U_C``, the singular values of ``psi = phi_k U_C`` decide: all above ``eps`` (with the
    rounding ``gamma ||phi|| (1 + ||P||/gap)`` of a computed eigenvector) -> ``B_k U_C = f U_C``;
    all below -> ``B_k U_C = U_C``; otherwise ambiguous: ``B_k`` must map the cluster's span into
    itself with eigenvalues in ``{1, f}``.  ``f = 1/sqrt(lam)`` (VDF) or ``sqrt(beta_k)`` (VRDF,
    ``beta_k`` the candidate's reported rate).  ``B_k`` must be symmetric to the same rounding.
    """
    K = min(phis.shape[0], B.shape[0], P.shape[0])
    n = P.shape[-1]
    name = type(rule).__name__
    eps_thr = float(rule.eps)
    amb = np.zeros(K, dtype=bool)
    g = float(_gamma(4 * n + 4, u)) * scale
    for k in range(K):
        if name == "VDF":
            f = 1.0 / math.sqrt(float(rule.lam))
        else:
            b = rule.beta if not callable(rule.beta) or beta is None else None
            if beta is not None:
                f = math.sqrt(float(beta[k]))
            elif b is not None and not callable(b):
                f = math.sqrt(float(b))
            else:
                return RuleCheck(False, k, "VRDF with a computed rate needs the reported extra 'beta'", amb, name)
        Pk = 0.5 * (P[k] + P[k].T)
        Bk = np.asarray(B[k], dtype=float)
        phi = phis[k]
        w, U = np.linalg.eigh(Pk)
        nP = float(np.max(np.abs(w))) if w.size else 0.0
        fs = abs(f - 1.0) + 1.0
        tol_sym = g * fs * max(1.0, float(np.linalg.norm(Bk)))
        if float(np.linalg.norm(Bk - Bk.T)) > tol_sym:
            return RuleCheck(
                False, k, f"B_k is not symmetric (||B - B^T|| = {np.linalg.norm(Bk - Bk.T):.3g})", amb, name
            )
        # clusters of eigenvalues a float eigensolver cannot separate
        sep = 4 * g * nP
        clusters: list[list[int]] = [[0]]
        for i in range(1, n):
            if w[i] - w[i - 1] <= sep:
                clusters[-1].append(i)
            else:
                clusters.append([i])
        nphi = float(np.linalg.norm(phi, 2)) if phi.size else 0.0
        for c in clusters:
            Uc = U[:, c]
            others = [w[j] for j in range(n) if j not in c]
            gap = min((min(abs(w[i] - o) for i in c) for o in others), default=math.inf)
            angle = g * (1.0 + (nP / gap if gap > 0 else math.inf))
            d_psi = g * nphi + nphi * angle
            sv = np.linalg.svd(phi @ Uc, compute_uv=False) if phi.size else np.zeros(1)
            hi = float(sv.max()) if sv.size else 0.0
            lo = float(sv.min()) if len(c) <= phi.shape[0] and sv.size else 0.0
            tol_B = fs * (g + 2 * angle) * 4
            if lo > eps_thr + d_psi:
                target = f
            elif hi < eps_thr - d_psi:
                target = 1.0
            else:
                amb[k] = True
                target = None
            if target is not None:
                err = float(np.linalg.norm(Bk @ Uc - target * Uc))
                if err > tol_B:
                    what = "excited" if target == f else "unexcited"
                    return RuleCheck(
                        False,
                        k,
                        f"an {what} direction of P_k (||phi_k u|| in [{lo:.6g}, {hi:.6g}], eps = {eps_thr:g}) "
                        f"is scaled by B_k with error {err:.3g} from {target:.6g} (tolerance {tol_B:.3g})",
                        amb,
                        name,
                    )
            else:
                # invariance of the cluster span, eigenvalues in {1, f}
                off = float(np.linalg.norm(Bk @ Uc - Uc @ (Uc.T @ Bk @ Uc)))
                ev = np.linalg.eigvalsh(0.5 * (Uc.T @ Bk @ Uc + (Uc.T @ Bk @ Uc).T))
                dist = float(np.max(np.minimum(np.abs(ev - 1.0), np.abs(ev - f)))) if ev.size else 0.0
                if off > tol_B or dist > tol_B:
                    return RuleCheck(
                        False,
                        k,
                        f"on an ambiguous eigenspace of P_k, B_k is not a choice of factors in {{1, {f:.6g}}} "
                        f"(off-span {off:.3g}, eigenvalue distance {dist:.3g}, tolerance {tol_B:.3g})",
                        amb,
                        name,
                    )
    return RuleCheck(True, None, "", amb, name)

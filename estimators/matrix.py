"""RLS with matrix forgetting, Theorem 7 (6.14)-(6.20) and Corollary 2 (6.23)-(6.24), with the
variable-direction rules VDF (6.28)-(6.30) and VRDF (6.31)-(6.32) of section 6.5.

Theorem 7 minimises the cost (6.1) with the regularisation ``R_k``, ``alpha_k`` of (6.14)-(6.16).
Written recursively (the proof's (6.21)-(6.22)), with ``A_{k-1} = P_k^{-1}`` and
``M_k = B_k^{-T} A_{k-1} B_k^{-1}``:

* (6.21)  ``R_k = R_{k-1} + M_k - A_{k-1}``,  ``R_{-1} = P_0^{-1}``
* (6.20)  ``gamma_k = R_{k-1} alpha_{k-1} + (M_k - A_{k-1}) theta_k``,  ``R_{-1} alpha_{-1} = P_0^{-1} theta_0``
* (6.22)  ``R_k alpha_k = R_k R_k^+ gamma_k = Pi_k gamma_k``
* (6.19)  ``L_k = B_k P_k B_k^T``
* (6.17)  ``P_{k+1} = L_k - L_k phi_k^T (Q_k^{-1} + phi_k L_k phi_k^T)^{-1} phi_k L_k``
* (6.18)  ``theta_{k+1} = theta_k + P_{k+1} phi_k^T Q_k (y_k - phi_k theta_k) + P_{k+1} (Pi_k - I) gamma_k``

When ``R_k`` is nonsingular, ``Pi_k = I`` and the last term vanishes: Corollary 2 (6.23)-(6.24).
Section 6.5 defines VRF, VDF and VRDF by "(6.19), (6.23), (6.24)", i.e. Corollary 2 whatever
``R_k`` is; ``form="corollary2"`` runs exactly that (no ``R_k`` is tracked and no ``n x n``
inverse is needed), ``form="theorem7"`` (the default) the minimiser of (6.1).

Printed inconsistencies (implemented as stated here, not absorbed)
------------------------------------------------------------------
* Section 6.5 writes the VRF specialisation as ``B_k = beta_k I_n``; by (6.19) that gives
  ``L_k = beta_k^2 P_k``, not (6.25) ``L_k = beta_k P_k``.  ``B_k = sqrt(beta_k) I_n`` is
  consistent with (6.25) and with the text after Corollary 2 (``B_k = lambda^{-1/2} I_n`` gives
  CRF), and with VDF/VRDF's square roots in (6.29), (6.31).  This module takes ``B`` as given;
  ``B = sqrt(beta) I`` reproduces :class:`~estimators.VRF`.
* (6.31) indexes ``i = 1, ..., p``; ``psi_k = phi_k U_k`` is ``p x n`` and its columns, which
  ``Dbar_k(i, i)`` needs, run to ``n``.  :class:`VRDF` uses ``i = 1, ..., n``.
* Section 6.5 says "singular value decomposition ``P_k = U_k Sigma_k U_k^T``"; for the symmetric
  positive-definite ``P_k`` this is its eigendecomposition, computed with ``eigh``.

The rank decision for ``Pi_k``
------------------------------
``R_k`` is the sum (6.14) of the matrices ``B_i^{-T} A_{i-1} B_i^{-1}`` and ``-A_{i-1}``; in
floating point a singular ``R_k`` comes out with eigenvalues of the size of the rounding error of
that sum, not zero.  An eigenvalue of the computed ``R_k`` counts as zero when its modulus is at
most

    ``tol_k = rank_tol * (||P_0^{-1}|| + sum_{i=0}^{k} (||M_i|| + ||A_{i-1}||))``,
    ``rank_tol = n * eps`` by default,

with ``M_i = B_i^{-T} A_{i-1} B_i^{-1}`` and Frobenius norms: the rounding error of the recursive
sum (6.21) of terms of these sizes.  Not included are the errors that ``A_{i-1} = P_i^{-1}`` and
``B_i^{-1}`` inherit from their inversions (relative ``kappa eps``); when the data make these
matter (an ill-conditioned ``P_k`` or ``B_k`` with a large ``||A||``), raise ``rank_tol``.  The
minimiser of (6.1) jumps when ``R_k`` becomes singular (``Pi_k`` jumps from ``I`` to a
projector), so an ``R_k`` within ``tol_k`` of a singular matrix is indistinguishable from one at
working precision and is treated as singular.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np

from ._base import Estimator, Parameter, Schedule, State, residual, sym
from ._gain import remaining_fraction, svd_update, weighted_sum
from ._validation import as_float_array, check_finite, check_in_interval, symmetric_positive_definite
from .errors import InputError, ShapeError, SingularMatrixError
from .forgetting import ForgettingLaw

__all__ = ["MatrixForgetting", "ForgettingMatrix", "VDF", "VRDF"]

EPS = float(np.finfo(float).eps)


def _T(X: np.ndarray) -> np.ndarray:
    return np.swapaxes(X, -1, -2)


class ForgettingMatrix:
    """Base class of rules that compute the forgetting matrix ``B_k`` as the estimator runs.

    A rule has ``start(batch) -> state`` and ``rule(state, k, P, phi, e) -> (B_k, new_state,
    extras)`` where ``P`` is ``P_k``, ``phi`` is ``phi_k`` ``([B,] p, n)`` and ``e`` the a-priori
    residual ``([B,] p)``; the state is a value, never mutated in place.
    """

    def start(self, batch: int | None) -> Any:
        return None

    def __call__(self, state: Any, k: int, P: np.ndarray, phi: np.ndarray, e: np.ndarray) -> tuple[Any, ...]:
        raise NotImplementedError


def _directions(P: np.ndarray, phi: np.ndarray, eps: float) -> tuple[np.ndarray, np.ndarray]:
    """(6.28): ``P_k = U_k Sigma_k U_k^T``, ``psi_k = phi_k U_k``; which columns ``||psi_{k,i}|| > eps``."""
    _, U = np.linalg.eigh(P)
    psi = phi @ U
    return U, np.linalg.norm(psi, axis=-2) > eps


def _positive(value: float, name: str) -> float:
    check_in_interval(value, name, 0.0, np.inf, low_closed=False, high_closed=False)
    return float(value)


@dataclass(frozen=True)
class VDF(ForgettingMatrix):
    """Variable-direction forgetting, (6.28)-(6.30).

    ``Lambdabar_k(i, i) = sqrt(lam)`` where ``||psi_{k,i}|| > eps`` and 1 otherwise (6.29), and
    ``B_k = U_k Lambdabar_k^{-1} U_k^T`` (6.30): forgetting at rate ``lam`` only along the
    eigenvectors of ``P_k`` that the regressor excites.

    Parameters
    ----------
    lam : float
        Forgetting factor; (6.29) states ``lam in (0, 1)``, ``lam = 1`` (no forgetting) is also
        accepted.
    eps : float
        Excitation threshold ``eps > 0`` ("larger than the noise-to-signal ratio or ... the
        machine zero").
    """

    lam: float = 0.99
    eps: float = field(default=1e-8, kw_only=True)

    def __post_init__(self) -> None:
        check_in_interval(self.lam, "lam", 0.0, 1.0, low_closed=False, high_closed=True, what="forgetting factor")
        _positive(self.eps, "eps")

    def __call__(self, state: Any, k: int, P: np.ndarray, phi: np.ndarray, e: np.ndarray) -> tuple[Any, ...]:
        U, excited = _directions(P, phi, self.eps)
        d = np.where(excited, 1.0 / np.sqrt(self.lam), 1.0)  # diagonal of Lambdabar_k^{-1}
        return (U * d[..., None, :]) @ _T(U), state, {}


@dataclass(frozen=True)
class VRDF(ForgettingMatrix):
    """Variable-rate and -direction forgetting, (6.31)-(6.32).

    ``Dbar_k(i, i) = sqrt(beta_k)`` where ``||psi_{k,i}|| > eps`` and 1 otherwise, for
    ``i = 1, ..., n`` (see the module docstring on the printed ``i = 1, ..., p``), and
    ``B_k = U_k Dbar_k U_k^T``.

    Parameters
    ----------
    beta : float, callable or ForgettingLaw
        The rate ``beta_k > 0``: a constant, a callable ``k -> beta_k`` (a float or a ``(B,)``
        array), or a forgetting law of :mod:`estimators.forgetting` fed with the a-priori residual
        (section 6.6 uses (6.36), :class:`~estimators.forgetting.WindowedResidual`).  One rate is
        used for every excited direction, as in section 6.6; (6.31)'s per-direction
        ``beta_{i,k}`` are not offered (the directions are ordered by the eigenvalues of ``P_k``,
        which gives a per-direction rate no stable meaning).
    eps : float
        Excitation threshold ``eps > 0``.

    Notes
    -----
    Each step's ``beta_k`` is reported in the extras under ``"beta"``.
    """

    beta: Any = 1.0
    eps: float = field(default=1e-8, kw_only=True)

    def __post_init__(self) -> None:
        _positive(self.eps, "eps")
        if not (isinstance(self.beta, ForgettingLaw) or callable(self.beta)):
            _positive(self.beta, "beta")

    def start(self, batch: int | None) -> Any:
        return self.beta.start(batch) if isinstance(self.beta, ForgettingLaw) else None

    def __call__(self, state: Any, k: int, P: np.ndarray, phi: np.ndarray, e: np.ndarray) -> tuple[Any, ...]:
        if isinstance(self.beta, ForgettingLaw):
            b, state = self.beta(state, k, e)
        elif callable(self.beta):
            b = self.beta(k)
        else:
            b = self.beta
        b = np.asarray(b, dtype=float)
        check_finite(b, "beta_k")
        check_in_interval(b, "beta_k", 0.0, np.inf, low_closed=False, high_closed=False, what="forgetting rate")
        U, excited = _directions(P, phi, self.eps)
        bb = b[..., None] if b.ndim else b
        d = np.where(excited, np.sqrt(bb), 1.0)
        batch_shape = P.shape[:-2]
        return (U * d[..., None, :]) @ _T(U), state, {"beta": np.broadcast_to(b, batch_shape)}


class _CallableMatrix:
    """A per-step matrix from a callable ``k -> value`` whose size is known only at the step."""

    def __init__(self, fn: Callable[[int], Any], name: str, batch: int | None):
        self.fn, self.name, self.batch = fn, name, batch
        self.is_constant = False

    def at(self, k: int) -> np.ndarray:
        v = as_float_array(self.fn(k), f"{self.name}_k")
        ok = v.ndim == 2 or (self.batch is not None and v.ndim == 3 and v.shape[0] == self.batch)
        if not ok or v.shape[-1] != v.shape[-2]:
            raise ShapeError(f"{self.name}_k", "a square matrix (or a batch of them)", f"shape {v.shape} at k={k}")
        return symmetric_positive_definite(v, f"{self.name}_k")


def _spd_check(a: np.ndarray, name: str) -> None:
    symmetric_positive_definite(a, name)


def _weight_parameter(Q: Any, name: str, batch: int | None) -> Any:
    """``None``, a constant PD matrix, or per-step PD matrices (Schedule, sequence, callable)."""
    if Q is None:
        return None
    raw = Q.values if isinstance(Q, Schedule) else Q
    if callable(raw) and not isinstance(raw, np.ndarray):
        return _CallableMatrix(raw, name, batch)
    a = as_float_array(raw, name)
    if a.ndim < 2 or a.shape[-1] != a.shape[-2]:
        raise ShapeError(name, "a square positive-definite matrix, or per-step ones", f"shape {a.shape}")
    return Parameter(Q, name, batch, value_shape=a.shape[-2:], check=_spd_check)


def _check_nonsingular(B: np.ndarray, name: str, k: int | None) -> None:
    """``B`` (or each of a stack) is nonsingular to working precision: ``s_min > n eps s_max``."""
    n = B.shape[-1]
    s = np.linalg.svd(B, compute_uv=False).reshape(-1, n)
    bad = s[:, -1] <= n * EPS * s[:, 0]
    if np.any(bad):
        i = int(np.flatnonzero(bad)[0])
        where = ("" if k is None else f" at k={k}") + (f" in entry {i}" if B.ndim > 2 else "")
        raise SingularMatrixError(
            name,
            "a nonsingular matrix (smallest singular value > n eps times the largest)",
            f"singular values from {s[i, 0]:.6g} down to {s[i, -1]:.6g}{where}",
        )


def _fro(X: np.ndarray) -> np.ndarray:
    return np.sqrt(np.sum(X * X, axis=(-2, -1)))


class MatrixForgetting(Estimator):
    """RLS with matrix forgetting: Theorem 7, (6.14)-(6.20), and Corollary 2, (6.23)-(6.24).

    ``B_k = lam^{-1/2} I`` gives CRF (3.3)-(3.4); ``B_k = sqrt(beta_k) I`` gives VRF (4.11)-(4.13)
    (see the module docstring on the printed ``B_k = beta_k I``).

    Parameters
    ----------
    theta0 : array_like, shape (n,) or (B, n)
    P0 : array_like, shape (n, n) or (B, n, n)
    B : array_like, Schedule, callable or ForgettingMatrix
        The nonsingular forgetting matrices ``B_k``: a constant ``(n, n)`` (or ``(B, n, n)`` for a
        batch); per step a :class:`~estimators.Schedule` or array of shape ``(K, n, n)`` (or
        ``(K, B, n, n)`` for a batch), or a callable ``k -> B_k``; or a rule such as :class:`VDF`
        or :class:`VRDF` computing ``B_k`` from ``P_k``, ``phi_k`` and the residual.
    Q : None, array_like, Schedule or callable
        The weights ``Q_k`` (``p x p``, positive definite) of (6.1): ``None`` for ``I_p``, a
        constant, or per-step values as for ``B``.
    form : {"theorem7", "corollary2"}, keyword-only
        ``"theorem7"`` (default): the minimiser of (6.1), tracking ``R_k`` and adding
        ``P_{k+1} (Pi_k - I) gamma_k`` when ``R_k`` is singular.  ``"corollary2"``: (6.19),
        (6.23), (6.24) at every step, as section 6.5 defines VRF, VDF and VRDF.
    rank_tol : float, keyword-only
        Factor of the rank tolerance for ``R_k``: an eigenvalue of ``R_k`` is zero when its
        modulus is at most ``rank_tol`` times the summed sizes of the terms of (6.14) (default
        ``n * eps``; see the module docstring).

    Raises
    ------
    SingularMatrixError
        A singular ``B_k`` (argument ``"B"`` for a constant, ``"B_k"`` at a step; the state is
        then unchanged).
    ShapeError, NonFiniteError, NotPositiveDefiniteError
        Bad ``theta0``, ``P0``, ``B`` or ``Q``.

    Notes
    -----
    (6.17) is evaluated as ``P_{k+1} = C W diag(1/(1 + s^2)) W^T C^T`` with ``L_k = C C^T`` and
    the SVD ``Q_k^{1/2} phi_k C = U diag(s) W^T`` (:mod:`estimators._gain`): positive definite
    and exactly symmetric by construction, and no inverse of ``Q_k^{-1} + phi_k L_k phi_k^T``
    (singular in float64 for repeated large rows) is formed.  The data term of (6.18) uses
    ``P_{k+1} phi_k^T Q_k = L_k phi_k^T (Q_k^{-1} + phi_k L_k phi_k^T)^{-1}`` (push-through
    identity).  Extras: ``"residual"``, ``"B"`` and, for
    ``form="theorem7"``, ``"Pi"`` (``Pi_k``) and ``"rank_R"`` (the rank of ``R_k``); a rule's own
    extras (``"beta"`` for VRDF).

    Examples
    --------
    >>> import numpy as np
    >>> from estimators import MatrixForgetting, CRF
    >>> mf = MatrixForgetting(np.zeros(2), np.eye(2), B=np.eye(2) / np.sqrt(0.9))
    >>> crf = CRF(np.zeros(2), np.eye(2), lam=0.9)
    >>> for phi, y in [([1.0, 0.0], 1.0), ([1.0, 1.0], 2.0), ([0.0, 1.0], 0.5)]:
    ...     _ = mf.update(phi, y), crf.update(phi, y)
    >>> bool(np.allclose(mf.theta, crf.theta)), bool(np.allclose(mf.P, crf.P))
    (True, True)
    """

    def __init__(
        self,
        theta0: Any,
        P0: Any,
        *,
        B: Any,
        Q: Any = None,
        form: Literal["theorem7", "corollary2"] = "theorem7",
        rank_tol: float | None = None,
    ):
        super().__init__(theta0, P0)
        batch, n = self._batch, self._n
        if form not in ("theorem7", "corollary2"):
            raise InputError("form", '"theorem7" or "corollary2"', repr(form))
        self.form = form
        self._rule: ForgettingMatrix | None = None
        self._B: Parameter | None = None
        if isinstance(B, ForgettingMatrix):
            self._rule = B
            self._state["rule"] = B.start(batch)
        else:
            if batch is not None and isinstance(B, np.ndarray | list | tuple) and np.ndim(B) == 4:
                B = Schedule(B)
            self._B = Parameter(B, "B", batch, value_shape=(n, n))
            if self._B.is_constant:
                c = self._B.constant
                if c.shape[-2:] != (n, n):
                    raise ShapeError("B", f"an (n, n) = ({n}, {n}) matrix, or per-step ones", f"shape {c.shape}")
                _check_nonsingular(c, "B", None)
        self._Q = _weight_parameter(Q, "Q", batch)
        if rank_tol is not None:
            check_in_interval(rank_tol, "rank_tol", 0.0, np.inf, low_closed=True, high_closed=False)
        self.rank_tol = n * EPS if rank_tol is None else float(rank_tol)
        if form == "theorem7":
            P = self._state["P"]
            A0 = sym(np.linalg.inv(P))
            self._state["R"] = A0  # R_{-1} = P_0^{-1}
            self._state["r"] = (A0 @ self._state["theta"][..., None])[..., 0]  # R_{-1} alpha_{-1}
            self._state["scale"] = _fro(A0)

    @property
    def R(self) -> np.ndarray:
        """``R_{k-1}`` of (6.14) (the regularisation of the last cost minimised); theorem7 form only."""
        if "R" not in self._state:
            raise AttributeError('R is tracked only with form="theorem7"')
        return self._state["R"].copy()

    def _forgetting_matrix(self, state: State, k: int, P: np.ndarray, phi: np.ndarray, e: np.ndarray):
        if self._rule is not None:
            Bk, rule_state, extras = self._rule(state["rule"], k, P, phi, e)
            Bk = as_float_array(Bk, "B_k")
            check_finite(Bk, "B_k")
        else:
            assert self._B is not None
            Bk, rule_state, extras = np.asarray(self._B.at(k)), None, {}
        shape = (self._n, self._n) if self._batch is None else (self._batch, self._n, self._n)
        if Bk.shape != shape and Bk.shape != (self._n, self._n):
            raise ShapeError("B_k", f"a matrix of shape {shape}", f"shape {Bk.shape} at k={k}")
        if self._B is None or not self._B.is_constant:
            _check_nonsingular(Bk, "B_k", k)
        return np.broadcast_to(Bk, shape), rule_state, extras

    def _weights_sqrt(self, k: int, p: int) -> np.ndarray | None:
        """``Q_k^{1/2}`` (symmetric square root), or ``None`` for the identity."""
        if self._Q is None:
            return None
        Qk = sym(np.asarray(self._Q.at(k), dtype=float))
        if Qk.shape[-1] != p:
            raise ShapeError("Q", f"p x p weights with p = {p} (the rows of phi)", f"shape {Qk.shape} at k={k}")
        w, V = np.linalg.eigh(Qk)
        return sym((V * np.sqrt(w)[..., None, :]) @ _T(V))

    def _step(self, state: State, phi: np.ndarray, y: np.ndarray, k: int) -> tuple[State, dict[str, np.ndarray]]:
        theta, P = state["theta"], state["P"]
        e = residual(phi, y, theta)
        Bk, rule_state, rule_extras = self._forgetting_matrix(state, k, P, phi, e)
        Qh = self._weights_sqrt(k, phi.shape[-2])
        L = sym(Bk @ P @ _T(Bk))  # (6.19)
        # (6.17) and the data term of (6.18), P_{k+1} phi^T Q (y - phi theta) = L phi^T S^{-1} e with
        # S = Q^{-1} + phi L phi^T = Q^{-1/2} (I + (Q^{1/2} phi) L (Q^{1/2} phi)^T) Q^{-1/2}
        phi_w, e_w = (phi, e) if Qh is None else (Qh @ phi, (Qh @ e[..., None])[..., 0])
        dtheta, CW, s = svd_update(L, phi_w, e_w, 1.0)
        Pn = weighted_sum(CW, remaining_fraction(s, 1.0))
        new: State = {"theta": theta + dtheta, "P": Pn}
        extras: dict[str, np.ndarray] = {"residual": e, "B": Bk}
        if self._rule is not None:
            new["rule"] = rule_state
        if self.form == "theorem7":
            new, extras = self._theorem7(state, new, extras, Bk, P)
        extras.update(rule_extras)
        return new, extras

    def _theorem7(self, state: State, new: State, extras: dict, Bk: np.ndarray, P: np.ndarray):
        """``R_k``, ``Pi_k``, ``gamma_k`` and the term ``P_{k+1} (Pi_k - I) gamma_k`` of (6.18)."""
        theta, R, r = state["theta"], state["R"], state["r"]
        A = sym(np.linalg.inv(P))  # A_{k-1} = P_k^{-1}
        Binv = np.linalg.inv(Bk)
        M = sym(_T(Binv) @ A @ Binv)
        D = M - A
        Rk = sym(R + D)  # (6.21)
        gamma = r + (D @ theta[..., None])[..., 0]  # (6.20)
        scale = state["scale"] + _fro(M) + _fro(A)
        tol = self.rank_tol * scale
        ev, V = np.linalg.eigh(Rk)
        null = np.abs(ev) <= np.asarray(tol)[..., None]
        c = (_T(V) @ gamma[..., None])[..., 0]
        off_range = (V @ np.where(null, c, 0.0)[..., None])[..., 0]  # (I - Pi_k) gamma_k
        Pn = new["P"]
        new = dict(new)
        new["theta"] = new["theta"] - (Pn @ off_range[..., None])[..., 0]  # + P_{k+1} (Pi_k - I) gamma_k
        new["R"], new["r"], new["scale"] = Rk, gamma - off_range, scale  # R_k, R_k alpha_k = Pi_k gamma_k
        keep = (~null).astype(float)
        extras = dict(extras)
        extras["Pi"] = (V * keep[..., None, :]) @ _T(V)
        extras["rank_R"] = keep.sum(axis=-1)
        return new, extras

    def _diverged(self, new: State) -> tuple[str | None, np.ndarray | bool]:
        reason, bad = super()._diverged(new)
        if reason is None and "R" in new:
            bad = ~np.all(np.isfinite(new["R"]), axis=(-2, -1)) | ~np.all(np.isfinite(new["r"]), axis=-1)
            if np.any(bad):
                return "non-finite R_k", bad
        return reason, bad

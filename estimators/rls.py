"""Recursive least squares: ordinary RLS (2.17)-(2.18) and constant-rate forgetting (3.3)-(3.4)."""

from __future__ import annotations

from typing import Any

import numpy as np

from . import _online
from . import _rank_one as rank_one
from ._base import Estimator, State, batch_scalar, gain_update, online_eligible, residual
from ._validation import as_float_array, check_in_interval
from .errors import ShapeError

__all__ = ["RLS", "CRF"]


class CRF(Estimator):
    """RLS with constant-rate forgetting (CRF), Theorem 3.1 (3.3)-(3.4) = Proposition 1 (4.2)-(4.3).

    For each measurement ``(phi_k, y_k)``, with ``S_k = lam I_p + phi_k P_k phi_k^T``,

    * (3.3)  ``theta_{k+1} = theta_k + P_k phi_k^T S_k^{-1} (y_k - phi_k theta_k)``
    * (3.4)  ``P_{k+1} = (P_k - P_k phi_k^T S_k^{-1} phi_k P_k) / lam``

    which minimises the cost (4.1) (equivalently (3.1)) over ``theta``.

    Parameters
    ----------
    theta0 : array_like, shape (n,) or (B, n)
        Initial estimate ``theta_0``.
    P0 : array_like, shape (n, n) or (B, n, n)
        Initial covariance ``P_0``, symmetric positive definite.
    lam : float or array_like of shape (B,)
        Forgetting factor ``lambda`` in (0, 1]; ``lam = 1`` is RLS without forgetting.  Stored as
        a read-only array ``est.lam``; assign a new value to change it between updates.

    Raises
    ------
    ShapeError, NonFiniteError, NotPositiveDefiniteError
        Bad ``theta0`` or ``P0``.
    ParameterRangeError
        ``lam`` outside (0, 1].

    Notes
    -----
    ``P`` is kept exactly symmetric: for p = 1 the correction is an outer product of one vector
    with itself; for p >= 2 the updated matrix is replaced by ``(P + P^T) / 2``.

    With p = 1, ``update`` runs the online path of :mod:`estimators._online` (no factorisation;
    every new state certified finite, positive definite and free of underflow, or tested).

    Examples
    --------
    >>> import numpy as np
    >>> from estimators import CRF
    >>> est = CRF(theta0=np.zeros(2), P0=np.eye(2), lam=0.99)
    >>> _ = est.update(np.array([[1.0, 2.0]]), np.array([3.0]))
    >>> est.theta.shape, est.P.shape
    ((2,), (2, 2))
    """

    def __init__(self, theta0: Any, P0: Any, lam: Any = 1.0):
        super().__init__(theta0, P0)
        lam_a = as_float_array(lam, "lam")
        if not (lam_a.ndim == 0 or (self._batch is not None and lam_a.shape == (self._batch,))):
            exp = "a number" + ("" if self._batch is None else f" or an array of shape ({self._batch},)")
            raise ShapeError("lam", exp, f"shape {lam_a.shape}")
        check_in_interval(lam_a, "lam", 0.0, 1.0, low_closed=False, high_closed=True, what="forgetting factor")
        self.lam = lam_a
        if online_eligible(type(self), CRF._step):
            n = self._n
            self._online = _online.OnlineSingle(n) if self._batch is None else _online.OnlineBatch(n, self._batch)

    @property
    def lam(self) -> np.ndarray:
        """The forgetting factor (read-only array); assigning a new value takes effect at the next update."""
        return self._lam

    @lam.setter
    def lam(self, value: Any) -> None:
        a = np.array(value, dtype=float)
        a.flags.writeable = False
        self._lam = a
        self._coefficients: tuple[rank_one.RankOne | None, Any, Any] | None = None  # recomputed from the new value

    def _step(self, state: State, phi: np.ndarray, y: np.ndarray, k: int) -> tuple[State, dict[str, np.ndarray]]:
        theta, P, e = _crf_update(state["theta"], state["P"], phi, y, batch_scalar(self.lam, self._batch))
        return {"theta": theta, "P": P}, {"residual": e}

    def _step_entries(
        self, idx: np.ndarray, theta: np.ndarray, P: np.ndarray, phi: np.ndarray, y: np.ndarray, coef: rank_one.RankOne
    ) -> State:
        lam = coef.c
        lam = np.reshape(lam[idx], (-1, 1, 1)) if np.ndim(lam) else lam
        theta, P, e = _crf_update(theta, P, phi, y, lam)
        return {"theta": theta, "P": P, "residual": e}

    def _online_coefficients(self, state: State, k: int, e: np.ndarray) -> tuple[rank_one.RankOne | None, Any, Any]:
        """:func:`estimators._rank_one.crf` of ``lam``, kept until ``lam`` is reassigned; no beta
        extra, no law."""
        if self._coefficients is None:
            self._coefficients = (rank_one.crf(self.lam, self._batch), None, _online.NO_LAW)
        return self._coefficients

    def _fused_coefficients(self) -> rank_one.RankOne | None:
        return rank_one.crf(self.lam, self._batch)


def _crf_update(theta: np.ndarray, P: np.ndarray, phi: np.ndarray, y: np.ndarray, lam: Any) -> tuple[Any, Any, Any]:
    """(3.3)-(3.4) in covariance form: ``(theta_{k+1}, P_{k+1}, e_k)``, the checked update's arithmetic."""
    e = residual(phi, y, theta)
    dtheta, Pn = gain_update(P, phi, e, lam)
    return theta + dtheta, Pn / lam, e


class RLS(CRF):
    """Ordinary recursive least squares (2.17)-(2.18), the minimiser of (2.11)-(2.12).

    * (2.17)  ``theta_{k+1} = theta_k + P_{k+1} phi_k^T (y_k - phi_k theta_k)``
    * (2.18)  ``P_{k+1} = P_k - P_k phi_k^T (I + phi_k P_k phi_k^T)^{-1} phi_k P_k``

    (2.18) prints ``I_n`` inside the inverse; the matrix there is p x p, so it is read as ``I_p``.
    This is :class:`CRF` with ``lam = 1``.

    Parameters
    ----------
    theta0 : array_like, shape (n,) or (B, n)
    P0 : array_like, shape (n, n) or (B, n, n)

    Examples
    --------
    >>> import numpy as np
    >>> from estimators import RLS
    >>> est = RLS(theta0=np.zeros(2), P0=np.eye(2))
    >>> _ = est.update(np.array([1.0, 0.0]), 2.0)
    >>> float(est.theta[0])
    1.0
    """

    def __init__(self, theta0: Any, P0: Any):
        super().__init__(theta0, P0, lam=1.0)

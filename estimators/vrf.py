"""RLS with variable-rate forgetting (VRF), Theorem 3 (4.11)-(4.13)."""

from __future__ import annotations

from typing import Any

import numpy as np

from . import _online
from . import _rank_one as rank_one
from ._base import Estimator, Parameter, State, batch_scalar, gain_update, online_eligible, residual
from ._validation import check_finite, check_in_interval
from .forgetting import ForgettingLaw

__all__ = ["VRF"]


def _positive(a: np.ndarray, name: str) -> None:
    check_in_interval(a, name, 0.0, np.inf, low_closed=False, high_closed=False, what="forgetting rate")


class VRF(Estimator):
    """RLS with variable-rate forgetting, Theorem 3, the minimiser of the cost (4.5).

    For each measurement, with the forgetting rate ``beta_k > 0``,

    * (4.13)  ``L_k = beta_k P_k``
    * (4.12)  ``P_{k+1} = L_k - L_k phi_k^T (I_p + phi_k L_k phi_k^T)^{-1} phi_k L_k``
    * (4.11)  ``theta_{k+1} = theta_k + P_{k+1} phi_k^T (y_k - phi_k theta_k)``

    ``beta_k = 1/lam`` for all k gives CRF (3.3)-(3.4); ``beta_k = 1`` gives RLS.

    Parameters
    ----------
    theta0 : array_like, shape (n,) or (B, n)
    P0 : array_like, shape (n, n) or (B, n, n)
    beta : float, array_like, Schedule, callable or ForgettingLaw
        The forgetting rate.  A number (or a ``(B,)`` array for a batch) is constant; a
        :class:`~estimators.Schedule`, a callable ``k -> beta_k`` or (single trajectory) a 1-D array
        gives ``beta_k`` per step; a :class:`~estimators.forgetting.ForgettingLaw` computes it from
        the residual ((4.28), (4.29), (5.1)).

    Raises
    ------
    ParameterRangeError
        A ``beta_k <= 0`` (at construction for given values, at the update for computed ones;
        the state is then unchanged).

    Notes
    -----
    Each step's ``beta_k`` is reported in the extras under ``"beta"``.  With p = 1, ``update``
    runs the online path of :mod:`estimators._online` (no factorisation; every new state
    certified finite, positive definite and free of underflow, or tested).

    Examples
    --------
    >>> import numpy as np
    >>> from estimators import VRF
    >>> from estimators.forgetting import SaturatedResidual
    >>> est = VRF(np.zeros(2), np.eye(2), beta=SaturatedResidual(eta=1.0, gamma=1.0))
    >>> float(est.update(np.array([1.0, 1.0]), 5.0)["beta"])
    2.0
    """

    def __init__(self, theta0: Any, P0: Any, beta: Any = 1.0):
        super().__init__(theta0, P0)
        self._law: ForgettingLaw | None = None
        self._beta: Parameter | None = None
        if isinstance(beta, ForgettingLaw):
            self._law = beta
            self._state["law"] = beta.start(self._batch)
        else:
            self._beta = Parameter(beta, "beta", self._batch, check=_positive)
        #: the online path's coefficients, beta extra and law state for a constant beta, computed once
        self._coefficients: tuple[rank_one.RankOne, Any, Any] | None = None
        if self._beta is not None and self._beta.is_constant:
            const = self._beta.constant
            coef = rank_one.vrf(const, self._batch)
            if coef is not None:
                shape = () if self._batch is None else (self._batch,)
                self._coefficients = (coef, np.broadcast_to(np.asarray(const, dtype=float), shape), _online.NO_LAW)
        if online_eligible(type(self), VRF._step) and getattr(type(self), "_beta_k", None) is VRF._beta_k:
            n = self._n
            self._online = _online.OnlineSingle(n) if self._batch is None else _online.OnlineBatch(n, self._batch)

    @property
    def beta(self) -> Any:
        """The forgetting law, or the constant/sequence parameter as given."""
        return self._law if self._law is not None else self._beta

    def _beta_k(self, state: State, k: int, e: np.ndarray) -> tuple[np.ndarray, Any]:
        if self._law is not None:
            b, law_state = self._law(state["law"], k, e)
            b = np.asarray(b, dtype=float)
            check_finite(b, "beta_k")
            _positive(b, "beta_k")
            return b, law_state
        assert self._beta is not None
        return np.asarray(self._beta.at(k), dtype=float), None

    def _step(self, state: State, phi: np.ndarray, y: np.ndarray, k: int) -> tuple[State, dict[str, np.ndarray]]:
        theta, P = state["theta"], state["P"]
        e = residual(phi, y, theta)
        b, law_state = self._beta_k(state, k, e)
        theta1, Pn = _vrf_update(theta, P, phi, e, batch_scalar(b, self._batch))
        new: State = {"theta": theta1, "P": Pn}
        if self._law is not None:
            new["law"] = law_state
        return new, {"residual": e, "beta": np.broadcast_to(b, () if self._batch is None else (self._batch,))}

    def _step_entries(
        self, idx: np.ndarray, theta: np.ndarray, P: np.ndarray, phi: np.ndarray, y: np.ndarray, coef: rank_one.RankOne
    ) -> State:
        b = coef.a
        b = np.reshape(b[idx], (-1, 1, 1)) if np.ndim(b) else b
        e = residual(phi, y, theta)
        theta1, Pn = _vrf_update(theta, P, phi, e, b)
        return {"theta": theta1, "P": Pn, "residual": e}

    def _online_coefficients(self, state: State, k: int, e: np.ndarray) -> tuple[rank_one.RankOne | None, Any, Any]:
        """:func:`estimators._rank_one.vrf` of ``beta_k``, the step's ``beta`` extra and law state.

        A law is evaluated on the residual ``e`` as in the checked update (and raises its errors).
        """
        if self._coefficients is not None:
            return self._coefficients
        shape = () if self._batch is None else (self._batch,)
        if self._law is None:
            prm = self._beta
            assert prm is not None
            b = np.asarray(prm.at(k), dtype=float)
            law_state: Any = _online.NO_LAW
        else:
            with np.errstate(all="ignore"):
                b, law_state = self._beta_k(state, k, e)
        return rank_one.vrf(b, self._batch), np.broadcast_to(b, shape), law_state

    def _fused_coefficients(self) -> rank_one.RankOne | None:
        """:func:`estimators._rank_one.vrf` when ``beta`` is constant, else ``None``."""
        if self._beta is None or not self._beta.is_constant:
            return None
        return rank_one.vrf(self._beta.constant, self._batch)

    def _fused_extras(self, steps: int) -> dict[str, np.ndarray]:
        assert self._beta is not None
        shape = (steps,) if self._batch is None else (steps, self._batch)
        return {"beta": np.broadcast_to(np.asarray(self._beta.constant, dtype=float), shape).copy()}


def _vrf_update(theta: np.ndarray, P: np.ndarray, phi: np.ndarray, e: np.ndarray, beta: Any) -> tuple[Any, Any]:
    """(4.11)-(4.13) from the residual ``e``: ``(theta_{k+1}, P_{k+1})`` with ``L_k = beta_k P_k``,
    the checked update's arithmetic."""
    dtheta, Pn = gain_update(beta * P, phi, e, 1.0)
    return theta + dtheta, Pn

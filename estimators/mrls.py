"""Modified RLS (MRLS) with forgetting and bounded covariance, section 3.5, (3.12)-(3.19).

MRLS keeps ``sigma(alpha) I <= P_k <= sigma(0) I`` (3.19) for any number p of outputs when the
parameters satisfy the hypotheses of the theorem of section 3.5: ``beta, delta > 0``,
``gamma in [1, 3/2)``, (3.12), ``alpha in (0, alpha_bar)`` with ``alpha_bar`` from (3.13), and
(3.16) for ``P0``.  The coefficient procedure of section 3.7 is
:func:`estimators.mrls_coefficients.select_coefficients`.

Reduction to RLS (section 3.6)
------------------------------
With ``beta = delta = 0`` and ``alpha = 1``, (3.17)-(3.18) are (3.38)-(3.39) with
``lambda = 1/gamma`` exactly when ``eps_k = lambda`` and ``eta_k = 1`` (the choice of step vi of
section 3.7).  Section 3.6 prints ``eps_k = 1``, ``eta_k = 1/gamma``, which gives
``theta_{k+1} = theta_k + (1/gamma) P phi^T (I + phi P phi^T)^{-1} e`` and
``P_{k+1} = gamma P - P phi^T (I + phi P phi^T)^{-1} phi P``: not (3.38)-(3.39) unless
``gamma = 1``.  With ``alpha = gamma = 1/lambda``, ``eps_k = lambda``, ``eta_k = 1`` (outside the
theorem's ``alpha < 1``) (3.17)-(3.18) are CRF (3.3)-(3.4) exactly.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from . import _rank_one as rank_one
from ._base import Estimator, Parameter, State, batch_scalar, residual, sym
from ._exact import exact, sign_sqrt_affine
from ._gain import correction_fraction, svd_update, weighted_sum
from ._hypotheses import Violation, for_each_entry, matrix_between, raise_first, scalar_parameter
from ._validation import check_in_interval

__all__ = ["MRLS", "alpha_bar", "sigma", "feasibility"]

HYP_BETA = "beta > 0"
HYP_DELTA = "delta > 0"
HYP_GAMMA = "gamma in [1, 3/2)"
HYP_312 = "(3.12) gamma + 2*beta*delta < 3/2"
HYP_ALPHA = "alpha in (0, alpha_bar) with alpha_bar from (3.13)"
HYP_316 = "(3.16) sigma(alpha) I <= P0 <= sigma(0) I"


def alpha_bar(gamma: Any, beta: Any, delta: Any) -> Any:
    """The upper limit ``alpha_bar`` of ``alpha``, (3.13).

    With ``b = gamma - 1``, ``f = sqrt(b^2 + 4 beta delta)`` and ``g = 2 - gamma``, (3.13) is
    ``alpha_bar = 2 [f (g - f) + b] / (1 - (g - f)^2)``.  Numerator and denominator share the
    factor ``b + f``: ``2 [f (g - f) + b] = 2 (b + f)(1 - f)`` and
    ``1 - (g - f)^2 = (b + f)(2 - b - f)``, so

        ``alpha_bar = 2 (1 - f) / (2 - b - f)``,

    which is evaluated here, with ``1 - f = ((1 - b)(1 + b) - 4 beta delta) / (1 + f)``: the
    printed form subtracts nearly equal numbers when ``beta delta`` is small (its numerator and
    denominator both tend to 0 as ``gamma -> 1``, ``beta delta -> 0``).  The two forms agree
    wherever ``b + f > 0``, i.e. for all ``beta delta > 0``.

    Parameters
    ----------
    gamma, beta, delta : float or ndarray

    Returns
    -------
    float or ndarray
    """
    g_, b_, d_ = (np.asarray(v, dtype=float) for v in (gamma, beta, delta))
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        b = g_ - 1.0
        h = 2.0 * np.sqrt(b_) * np.sqrt(d_)  # sqrt(4 beta delta)
        f = np.hypot(b, h)
        one_minus_f = ((1.0 - b) * (1.0 + b) - h * h) / (1.0 + f)
        out = 2.0 * one_minus_f / (2.0 - b - f)
    return float(out) if out.ndim == 0 else out


def sigma(alpha: Any, gamma: Any, beta: Any, delta: Any) -> Any:
    """The covariance bound ``sigma(alpha)``, (3.14); ``sigma(0)`` is the upper bound.

    (3.14) ``sigma(alpha) = (c + sqrt(c^2 + 4 beta delta)) / (2 delta)`` with
    ``c = gamma - 1 - alpha``, the positive root of ``delta s^2 - c s - beta``.  For ``c < 0``
    (every ``alpha > gamma - 1``, the usual case) the printed form subtracts nearly equal numbers;
    it is evaluated in the conjugate form ``2 beta / (sqrt(c^2 + 4 beta delta) - c)``, equal to
    (3.14) for ``beta delta >= 0``.  The square root is ``hypot(c, 2 sqrt(beta) sqrt(delta))``,
    free of overflow.

    Parameters
    ----------
    alpha, gamma, beta, delta : float or ndarray

    Returns
    -------
    float or ndarray
    """
    a_, g_, b_, d_ = (np.asarray(v, dtype=float) for v in (alpha, gamma, beta, delta))
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        c = (g_ - 1.0) - a_
        r = np.hypot(c, 2.0 * np.sqrt(b_) * np.sqrt(d_))
        out = np.where(c >= 0, (c + r) / (2.0 * d_), 2.0 * b_ / (r - c))
    return float(out) if out.ndim == 0 else out


def alpha_below_alpha_bar(alpha: float, gamma: float, beta: float, delta: float) -> bool | None:
    """Exact decision of ``alpha < alpha_bar`` with ``alpha_bar`` as printed in (3.13).

    ``None`` when (3.13)'s denominator ``1 - (g - f)^2`` is not positive (``alpha_bar`` undefined
    or not positive).  With ``w = f^2 = (gamma - 1)^2 + 4 beta delta`` (rational),
    ``num - alpha den = 2 g (1 - alpha) f + (2 b - alpha + alpha g^2 + (alpha - 2) w)`` and
    ``den = 2 g f + (1 - g^2 - w)``; both signs are decided exactly.
    """
    a, g_, b_, d_ = (exact(v) for v in (alpha, gamma, beta, delta))
    b, g = g_ - 1, 2 - g_
    w = b * b + 4 * b_ * d_
    if w < 0 or sign_sqrt_affine(2 * g, 1 - g * g - w, w) <= 0:
        return None
    return sign_sqrt_affine(2 * g * (1 - a), 2 * b - a + a * g * g + (a - 2) * w, w) > 0


def _violations(alpha: float, gamma: float, beta: float, delta: float, P0: np.ndarray | None) -> list[Violation]:
    """Violated hypotheses of the theorem of section 3.5 for one trajectory (exact where scalar)."""
    out: list[Violation] = []
    a, g, b, d = (exact(v) for v in (alpha, gamma, beta, delta))
    if not b > 0:
        out.append(Violation("beta", HYP_BETA, f"beta = {beta!r}"))
    if not d > 0:
        out.append(Violation("delta", HYP_DELTA, f"delta = {delta!r}"))
    if not (1 <= g < exact(1.5)):
        out.append(Violation("gamma", HYP_GAMMA, f"gamma = {gamma!r}"))
    lhs = g + 2 * b * d
    if not lhs < exact(1.5):
        out.append(Violation("beta*delta", HYP_312, f"gamma + 2*beta*delta = {float(lhs):.17g}"))
    below = alpha_below_alpha_bar(alpha, gamma, beta, delta) if not out else None
    if not a > 0 or below is False:
        ab = alpha_bar(gamma, beta, delta) if not out else float("nan")
        out.append(Violation("alpha", HYP_ALPHA, f"alpha = {alpha!r}, alpha_bar = {ab!r}"))
    if P0 is not None and b > 0 and d > 0:
        lo, hi = sigma(alpha, gamma, beta, delta), sigma(0.0, gamma, beta, delta)
        lo_ok, hi_ok, w = matrix_between(P0, lo, hi)
        if not (lo_ok and hi_ok):
            found = f"eigenvalues of P0 in [{w[0]:.6g}, {w[-1]:.6g}], sigma(alpha) = {lo:.6g}, sigma(0) = {hi:.6g}"
            out.append(Violation("P0", HYP_316, found))
    return out


def feasibility(alpha: Any, gamma: Any, beta: Any, delta: Any, P0: Any = None) -> list[str]:
    """The hypotheses of the theorem of section 3.5 that the parameters violate.

    Hypotheses: ``beta > 0``, ``delta > 0``, ``gamma in [1, 3/2)``, (3.12)
    ``gamma + 2 beta delta < 3/2``, ``alpha in (0, alpha_bar)`` with (3.13) and, when ``P0`` is
    given, (3.16) ``sigma(alpha) I <= P0 <= sigma(0) I``.

    The scalar hypotheses are decided exactly on the values of the float inputs (``alpha <
    alpha_bar`` on (3.13) as printed, by :func:`alpha_below_alpha_bar`; ``alpha_bar`` is only
    defined once the other scalar hypotheses hold).  (3.16) is decided from the eigenvalues of
    ``P0`` to within their rounding error (:func:`estimators._hypotheses.matrix_between`).

    Parameters
    ----------
    alpha, gamma, beta, delta : float or array_like of shape (B,)
    P0 : array_like of shape (n, n) or (B, n, n), optional

    Returns
    -------
    list of str
        One entry per violated hypothesis (with its equation number); empty when feasible.

    Examples
    --------
    >>> feasibility(0.99998, 1.001, 0.001, 1e-7, P0=[[100.0]])  # Example 1, (3.45)
    []
    >>> [v.split(":")[0] for v in feasibility(0.999998, 1.001, 0.001, 1.0, P0=[[100.0]])]  # (3.46)
    ['alpha in (0, alpha_bar) with alpha_bar from (3.13)', '(3.16) sigma(alpha) I <= P0 <= sigma(0) I']
    """
    return [str(v) for v in for_each_entry(_violations, (alpha, gamma, beta, delta), P0)]


def _positive(a: np.ndarray, name: str) -> None:
    check_in_interval(a, name, 0.0, np.inf, low_closed=False, high_closed=False)


class MRLS(Estimator):
    """Modified RLS, (3.17)-(3.18), any number p of outputs.

    For each measurement, with ``S_k = eps_k I_p + phi_k P_k phi_k^T``,

    * (3.17)  ``theta_{k+1} = theta_k + eta_k P_k phi_k^T S_k^{-1} (y_k - phi_k theta_k)``
    * (3.18)  ``P_{k+1} = gamma P_k - alpha P_k phi_k^T S_k^{-1} phi_k P_k + beta I - delta P_k^2``

    Under the hypotheses of the theorem (see :func:`feasibility`), (3.19)
    ``sigma(alpha) I <= P_k <= sigma(0) I`` for all k.

    Parameters
    ----------
    theta0 : array_like, shape (n,) or (B, n)
    P0 : array_like, shape (n, n) or (B, n, n)
        Symmetric positive definite; with ``check_feasible`` it must satisfy (3.16).
    alpha, gamma, beta, delta : float or array_like of shape (B,)
        MRLS parameters.
    eps, eta : float, array_like, Schedule or callable
        ``eps_k > 0`` and ``eta_k > 0``: a number (or ``(B,)`` array) is constant; a
        :class:`~estimators.Schedule`, a callable ``k -> value`` or (single trajectory) a 1-D
        array gives the value per step.  Both are hypotheses of the theorem and are required in
        every case (``eps_k > 0`` makes ``S_k`` invertible).
    check_feasible : bool, keyword-only
        Require the hypotheses of the theorem (default).  ``False`` is the explicit opt-out (the
        thesis's (3.46) and (3.54) violate ``alpha < alpha_bar`` and (3.16)); finiteness, a
        positive-definite ``P0`` and ``eps_k, eta_k > 0`` are still required, and a divergence
        raises :class:`~estimators.errors.DivergenceError`.

    Attributes
    ----------
    sigma_lower, sigma_upper : float or ndarray
        ``sigma(alpha)`` and ``sigma(0)`` from (3.14).
    alpha_bar : float or ndarray
        (3.13).

    Raises
    ------
    InfeasibleParametersError
        With ``check_feasible``, a violated hypothesis (``.argument``, ``.hypothesis``).
    ParameterRangeError
        An ``eps_k`` or ``eta_k`` that is not positive (the state is then unchanged).

    Notes
    -----
    ``P`` stays exactly symmetric: the correction is an outer product for p = 1 and symmetrised
    for p >= 2, and ``P_k^2`` is symmetrised; a sum of exactly symmetric matrices is exactly
    symmetric.  For p >= 2, ``S_k`` is not inverted: with ``P_k = C C^T`` and the SVD
    ``phi_k C = U diag(s) W^T``, ``P_k phi_k^T S_k^{-1} = C W diag(s/(eps_k + s^2)) U^T`` and the
    correction is ``C W diag(s^2/(eps_k + s^2)) W^T C^T`` (:mod:`estimators._gain`): repeated
    large rows make ``S_k`` singular in float64 although it is positive definite.  Each step's
    ``eps_k`` and ``eta_k`` are reported in the extras.

    Examples
    --------
    >>> import numpy as np
    >>> from estimators import MRLS
    >>> est = MRLS(np.zeros(2), 100 * np.eye(2), alpha=0.991, gamma=1.001, beta=0.001, delta=1e-5,
    ...            eps=0.999, eta=1.0)  # Example 2, (3.50)
    >>> _ = est.update([1.0, 0.5], 2.0)
    >>> bool(np.all(np.linalg.eigvalsh(est.P) <= est.sigma_upper))
    True
    """

    def __init__(
        self,
        theta0: Any,
        P0: Any,
        *,
        alpha: Any,
        gamma: Any,
        beta: Any,
        delta: Any,
        eps: Any = 1.0,
        eta: Any = 1.0,
        check_feasible: bool = True,
    ):
        super().__init__(theta0, P0)
        B = self._batch
        self.alpha = scalar_parameter(alpha, "alpha", B)
        self.gamma = scalar_parameter(gamma, "gamma", B)
        self.beta = scalar_parameter(beta, "beta", B)
        self.delta = scalar_parameter(delta, "delta", B)
        self.eps = Parameter(eps, "eps", B, check=_positive)
        self.eta = Parameter(eta, "eta", B, check=_positive)
        self.check_feasible = bool(check_feasible)
        params = (self.alpha, self.gamma, self.beta, self.delta)
        if self.check_feasible:
            raise_first(for_each_entry(_violations, params, self._state["P"]))
        self.sigma_lower = sigma(*params)
        self.sigma_upper = sigma(0.0, self.gamma, self.beta, self.delta)
        self.alpha_bar = alpha_bar(self.gamma, self.beta, self.delta)

    def _step(self, state: State, phi: np.ndarray, y: np.ndarray, k: int) -> tuple[State, dict[str, np.ndarray]]:
        theta, P = state["theta"], state["P"]
        B = self._batch
        eps_k, eta_k = np.asarray(self.eps.at(k)), np.asarray(self.eta.at(k))
        a, g, b, d = (batch_scalar(v, B) for v in (self.alpha, self.gamma, self.beta, self.delta))
        e = residual(phi, y, theta)
        p = phi.shape[-2]
        if p == 1:
            PphiT = P @ np.swapaxes(phi, -1, -2)  # (..., n, 1)
            S = phi @ PphiT + batch_scalar(eps_k, B)
            dtheta = PphiT[..., 0] * (e / S[..., 0])
            G = (PphiT @ np.swapaxes(PphiT, -1, -2)) / S
        else:  # S is never inverted: see estimators._gain (S can be singular in float64)
            c = eps_k if B is None or eps_k.ndim == 0 else eps_k[:, None]
            dtheta, CW, s = svd_update(P, phi, e, c)
            G = weighted_sum(CW, correction_fraction(s, c))
        eta_v = eta_k if B is None or eta_k.ndim == 0 else eta_k[:, None]
        Pn = g * P - a * G + b * np.eye(self._n) - d * sym(P @ P)
        shape = () if B is None else (B,)
        extras = {"residual": e, "eps": np.broadcast_to(eps_k, shape), "eta": np.broadcast_to(eta_k, shape)}
        return {"theta": theta + eta_v * dtheta, "P": Pn}, extras

    def _fused_coefficients(self) -> rank_one.RankOne | None:
        """:func:`estimators._rank_one.mrls` when ``eps`` and ``eta`` are constant, else ``None``."""
        if not (self.eps.is_constant and self.eta.is_constant):
            return None
        return rank_one.mrls(
            eps=self.eps.constant,
            eta=self.eta.constant,
            alpha=self.alpha,
            gamma=self.gamma,
            beta=self.beta,
            delta=self.delta,
        )

    def _fused_extras(self, steps: int) -> dict[str, np.ndarray]:
        shape = (steps,) if self._batch is None else (steps, self._batch)
        return {
            "eps": np.broadcast_to(np.asarray(self.eps.constant, dtype=float), shape).copy(),
            "eta": np.broadcast_to(np.asarray(self.eta.constant, dtype=float), shape).copy(),
        }

"""The exponential forgetting and resetting algorithm (EFRA), section 3.4, (3.5)-(3.10).

EFRA (Goodwin et al.) is an RLS-like recursion for one output (p = 1) with the extra terms
``beta I`` and ``- delta P_k^2`` that keep the covariance between the bounds ``sigma`` (3.6) and
``nu`` (3.7) of statement i) of the theorem of section 3.4.

The printed (3.10) and its two readings
---------------------------------------
(3.10) prints the correction as ``P_k phi(k) phi(k)^T P_k`` with ``phi(k)`` a ``1 x n`` row.  As
printed, ``P_k phi(k)`` is not defined for n > 1; the only way to give the printed product a
meaning is to read ``phi(k) phi(k)^T`` as the scalar ``||phi(k)||^2``, which makes the correction
``||phi(k)||^2 P_k^2`` (``form="printed"``).  Goodwin's EFRA, and the RLS correction it modifies,
is the outer product ``P_k phi(k)^T phi(k) P_k`` (``form="outer"``, the default).  For n = 1 the
two coincide.  Both are offered so that claims about (3.10) can be checked as printed.
"""

from __future__ import annotations

from typing import Any, Literal

import numpy as np

from . import _rank_one as rank_one
from ._base import Estimator, State, batch_scalar, residual, sym
from ._exact import exact
from ._hypotheses import Violation, for_each_entry, matrix_between, raise_first, scalar_parameter
from .errors import InputError

__all__ = ["EFRA", "bounds", "feasibility"]

HYP_ALPHA = "alpha in (0, 1)"
HYP_GAMMA = "gamma in (0, alpha)"
HYP_BETA = "beta > 0"
HYP_DELTA = "delta > 0"
HYP_35 = "(3.5) (alpha - gamma)^2 + 4*beta*delta < (1 - alpha)^2"
HYP_38 = "(3.8) sigma I <= P0 <= nu I"


def bounds(alpha: Any, gamma: Any, beta: Any, delta: Any) -> tuple[Any, Any]:
    """The covariance bounds ``(sigma, nu)`` of (3.6) and (3.7).

    * (3.6)  ``sigma = (alpha - gamma)/(2 delta) (sqrt(1 + 4 beta delta/(alpha - gamma)^2) - 1)``
    * (3.7)  ``nu = gamma/(2 delta) (1 + sqrt(1 + 4 beta delta / gamma^2))``

    Evaluated in forms equal to these for ``alpha > gamma > 0``, ``beta, delta > 0``:
    ``sigma = 2 beta / (a + sqrt(a^2 + 4 beta delta))`` with ``a = alpha - gamma`` (the conjugate
    form: (3.6) as printed subtracts 1 from a square root close to 1 when ``4 beta delta`` is small
    against ``a^2`` and loses all digits), and ``nu = (gamma + sqrt(gamma^2 + 4 beta delta)) /
    (2 delta)``.  ``sigma`` is the positive root of ``delta s^2 + (alpha - gamma) s - beta`` and
    ``nu`` of ``delta s^2 - gamma s - beta``: the fixed points of the bounding maps in the proof.

    Parameters
    ----------
    alpha, gamma, beta, delta : float or ndarray
        EFRA parameters (broadcast together).

    Returns
    -------
    (sigma, nu) : floats or ndarrays
    """
    a_, g_, b_, d_ = (np.asarray(v, dtype=float) for v in (alpha, gamma, beta, delta))
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        h = 2.0 * np.sqrt(b_) * np.sqrt(d_)  # sqrt(4 beta delta) without overflow
        a = a_ - g_
        sigma = 2.0 * b_ / (a + np.hypot(a, h))
        nu = (g_ + np.hypot(g_, h)) / (2.0 * d_)
    if sigma.ndim == 0:
        return float(sigma), float(nu)
    return sigma, nu


def _violations(alpha: float, gamma: float, beta: float, delta: float, P0: np.ndarray | None) -> list[Violation]:
    """Violated hypotheses of the theorem of section 3.4 for one trajectory (exact where scalar)."""
    out: list[Violation] = []
    a, g, b, d = (exact(v) for v in (alpha, gamma, beta, delta))
    if not (0 < a < 1):
        out.append(Violation("alpha", HYP_ALPHA, f"alpha = {alpha!r}"))
    if not (0 < g < a):
        out.append(Violation("gamma", HYP_GAMMA, f"gamma = {gamma!r}, alpha = {alpha!r}"))
    if not b > 0:
        out.append(Violation("beta", HYP_BETA, f"beta = {beta!r}"))
    if not d > 0:
        out.append(Violation("delta", HYP_DELTA, f"delta = {delta!r}"))
    lhs, rhs = (a - g) ** 2 + 4 * b * d, (1 - a) ** 2
    if not lhs < rhs:
        out.append(Violation("beta*delta", HYP_35, f"{float(lhs):.17g} >= {float(rhs):.17g}"))
    ranges_ok = 0 < a < 1 and 0 < g < a and b > 0 and d > 0
    if P0 is not None and ranges_ok:
        sigma, nu = bounds(alpha, gamma, beta, delta)
        lo_ok, hi_ok, w = matrix_between(P0, sigma, nu)
        if not (lo_ok and hi_ok):
            out.append(
                Violation(
                    "P0",
                    HYP_38,
                    f"eigenvalues of P0 in [{w[0]:.6g}, {w[-1]:.6g}], sigma = {sigma:.6g}, nu = {nu:.6g}",
                )
            )
    return out


def feasibility(alpha: Any, gamma: Any, beta: Any, delta: Any, P0: Any = None) -> list[str]:
    """The hypotheses of the theorem of section 3.4 that the parameters violate.

    Hypotheses: ``alpha in (0, 1)``, ``gamma in (0, alpha)``, ``beta > 0``, ``delta > 0``, (3.5)
    ``(alpha - gamma)^2 + 4 beta delta < (1 - alpha)^2`` and, when ``P0`` is given, (3.8)
    ``sigma I <= P0 <= nu I``.

    The scalar hypotheses are decided exactly, in rational arithmetic on the values of the float
    inputs; (3.8) is decided from the eigenvalues of ``P0`` to within their rounding error
    (see :func:`estimators._hypotheses.matrix_between`), and only when ``sigma`` and ``nu`` are
    defined (the four range hypotheses hold).

    Parameters
    ----------
    alpha, gamma, beta, delta : float or array_like of shape (B,)
    P0 : array_like of shape (n, n) or (B, n, n), optional

    Returns
    -------
    list of str
        One entry per violated hypothesis, each starting with the hypothesis (with its equation
        number); empty when the parameters are feasible.

    Examples
    --------
    >>> feasibility(0.375, 0.001, 1.2525, 0.05, P0=[[100.0]])  # Example 2, (3.49) with P0 = 100
    ['(3.8) sigma I <= P0 <= nu I: found eigenvalues of P0 in [100, 100], sigma = 2.50801, nu = 5.01501']
    """
    return [str(v) for v in for_each_entry(_violations, (alpha, gamma, beta, delta), P0)]


class EFRA(Estimator):
    """EFRA, (3.9)-(3.10), single output (p = 1).

    For each measurement, with ``s_k = 1 + phi_k P_k phi_k^T``,

    * (3.9)   ``theta_{k+1} = theta_k + (alpha / s_k) P_k phi_k^T (y_k - phi_k theta_k)``
    * (3.10)  ``P_{k+1} = (1 + gamma) P_k - (alpha / s_k) P_k phi_k^T phi_k P_k + beta I
      - delta P_k^2``  (``form="outer"``)

    Under the hypotheses ``alpha in (0, 1)``, ``gamma in (0, alpha)``, ``beta, delta > 0``, (3.5)
    and (3.8), statement i) of the theorem gives ``sigma I <= P_k <= nu I`` for all k with
    ``sigma``, ``nu`` from :func:`bounds`.

    Parameters
    ----------
    theta0 : array_like, shape (n,) or (B, n)
    P0 : array_like, shape (n, n) or (B, n, n)
        Symmetric positive definite; with ``check_feasible`` it must satisfy (3.8).
    alpha, gamma, beta, delta : float or array_like of shape (B,)
        EFRA parameters.
    check_feasible : bool, keyword-only
        Require the hypotheses of the theorem (default).  ``False`` is the explicit opt-out for
        parameters outside them, as in the thesis's own examples ((3.49) with ``P0 = 100``
        violates (3.8)); finiteness and a positive-definite ``P0`` are still required, and a
        divergence during an update raises :class:`~estimators.errors.DivergenceError`.
    form : {"outer", "printed"}, keyword-only
        ``"outer"``: the correction ``P_k phi_k^T phi_k P_k`` (Goodwin's EFRA).  ``"printed"``:
        (3.10) as printed, ``P_k phi(k) phi(k)^T P_k`` read as ``||phi_k||^2 P_k^2`` (see the
        module docstring).  The two agree for n = 1.

    Attributes
    ----------
    sigma, nu : float or ndarray
        The bounds (3.6), (3.7) (NaN or meaningless where the hypotheses fail).

    Raises
    ------
    InfeasibleParametersError
        With ``check_feasible``, a violated hypothesis; ``.argument`` names the argument and
        ``.hypothesis`` the hypothesis with its equation number.
    ShapeError, NonFiniteError, NotPositiveDefiniteError
        Bad ``theta0``, ``P0`` or parameters; ``phi`` with more than one row in ``update``.

    Notes
    -----
    ``P`` stays exactly symmetric: the correction is an outer product of one vector with itself
    (or a multiple of ``P_k^2``), and ``P_k^2`` is symmetrised before it is used.

    Examples
    --------
    >>> import numpy as np
    >>> from estimators import EFRA
    >>> est = EFRA(np.zeros(2), np.eye(2), alpha=0.5, gamma=0.1, beta=0.2, delta=0.1)
    >>> _ = est.update([1.0, 0.5], 2.0)
    >>> bool(np.all(np.linalg.eigvalsh(est.P) >= est.sigma))
    True
    """

    multi_output = False

    def __init__(
        self,
        theta0: Any,
        P0: Any,
        *,
        alpha: Any,
        gamma: Any,
        beta: Any,
        delta: Any,
        check_feasible: bool = True,
        form: Literal["outer", "printed"] = "outer",
    ):
        super().__init__(theta0, P0)
        B = self._batch
        self.alpha = scalar_parameter(alpha, "alpha", B)
        self.gamma = scalar_parameter(gamma, "gamma", B)
        self.beta = scalar_parameter(beta, "beta", B)
        self.delta = scalar_parameter(delta, "delta", B)
        if form not in ("outer", "printed"):
            raise InputError("form", '"outer" or "printed"', repr(form))
        self.form = form
        self.check_feasible = bool(check_feasible)
        if self.check_feasible:
            raise_first(for_each_entry(_violations, (self.alpha, self.gamma, self.beta, self.delta), self._state["P"]))
        self.sigma, self.nu = bounds(self.alpha, self.gamma, self.beta, self.delta)

    def _step(self, state: State, phi: np.ndarray, y: np.ndarray, k: int) -> tuple[State, dict[str, np.ndarray]]:
        theta, P = state["theta"], state["P"]
        a, g, b, d = (batch_scalar(v, self._batch) for v in (self.alpha, self.gamma, self.beta, self.delta))
        e = residual(phi, y, theta)  # (..., 1)
        PphiT = P @ np.swapaxes(phi, -1, -2)  # (..., n, 1)
        s = 1.0 + phi @ PphiT  # (..., 1, 1)
        dtheta = (PphiT * (a * e[..., None, :] / s))[..., 0]
        P2 = sym(P @ P)
        if self.form == "outer":
            G = (PphiT @ np.swapaxes(PphiT, -1, -2)) / s
        else:
            G = (phi @ np.swapaxes(phi, -1, -2)) * P2 / s
        Pn = (1.0 + g) * P - a * G + b * np.eye(self._n) - d * P2
        return {"theta": theta + dtheta, "P": Pn}, {"residual": e}

    def _fused_coefficients(self) -> rank_one.RankOne | None:
        """:func:`estimators._rank_one.efra` for ``form="outer"``; the printed reading runs the
        checked update."""
        if self.form != "outer":
            return None
        return rank_one.efra(alpha=self.alpha, gamma=self.gamma, beta=self.beta, delta=self.delta)

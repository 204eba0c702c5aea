"""Reference RLS (2.17)-(2.18), CRF (3.3)-(3.4) = (4.2)-(4.3) and VRF (4.11)-(4.13) in a backend."""

from __future__ import annotations

from typing import Any

from estimators.forgetting import ForgettingLaw
from oracles.numerics.backends import Backend
from oracles.numerics.recursions import crf_a_priori, gain_update, residual
from oracles.numerics.reference._base import Reference, State, StepParam, in_interval, positive, to_scalar
from oracles.numerics.reference.forgetting import ReferenceLaw, as_reference_law

__all__ = ["RLS", "CRF", "VRF"]


class CRF(Reference):
    """RLS with constant-rate forgetting, (3.3)-(3.4) = Proposition 1 (4.2)-(4.3), in a backend.

    With ``S_k = lam I_p + phi_k P_k phi_k^T``:

    * (3.3)  ``theta_{k+1} = theta_k + P_k phi_k^T S_k^{-1} (y_k - phi_k theta_k)``
    * (3.4)  ``P_{k+1} = (P_k - P_k phi_k^T S_k^{-1} phi_k P_k) / lam``

    Parameters
    ----------
    theta0 : array_like, shape (n,)
        ``theta_0``: floats (exact), ints, Fractions, decimal or rational strings.
    P0 : array_like, shape (n, n)
        ``P_0``, symmetric positive definite (decided in the backend).
    lam : number or string
        Forgetting factor in (0, 1].
    backend : {"arb", "mpmath", "exact"} or Backend
    digits : int
        Decimal digits of the mpmath/arb working precision (ignored by "exact").

    Raises
    ------
    ShapeError, NonFiniteError, NotPositiveDefiniteError, ParameterRangeError
        As the fast :class:`estimators.CRF`.
    """

    def __init__(
        self, theta0: Any, P0: Any, lam: Any = 1.0, *, backend: str | Backend = "arb", digits: int | None = 50
    ):
        super().__init__(theta0, P0, backend=backend, digits=digits)
        b = self.backend
        with b.scope():
            self.lam = to_scalar(b, lam, "lam")
            in_interval(b, self.lam, "lam", 0, 1, low_closed=False, high_closed=True, what="forgetting factor")

    def _step(self, state: State, phi: Any, y: Any, k: int) -> tuple[State, dict[str, Any]]:
        b = self.backend
        theta_n, Pn, e = crf_a_priori(b, state["theta"], state["P"], phi, y, lam=self.lam)
        return {"theta": theta_n, "P": Pn}, {"residual": b.vector(e)}


class RLS(CRF):
    """Ordinary RLS (2.17)-(2.18) (``I_n`` in (2.18) read as ``I_p``): :class:`CRF` with ``lam = 1``."""

    def __init__(self, theta0: Any, P0: Any, *, backend: str | Backend = "arb", digits: int | None = 50):
        super().__init__(theta0, P0, 1, backend=backend, digits=digits)


def _beta_check(b: Backend, x: Any, name: str) -> None:
    positive(b, x, name, "forgetting rate")


class VRF(Reference):
    """RLS with variable-rate forgetting, Theorem 3 (4.11)-(4.13), in a backend.

    * (4.13)  ``L_k = beta_k P_k``
    * (4.12)  ``P_{k+1} = L_k - L_k phi_k^T (I_p + phi_k L_k phi_k^T)^{-1} phi_k L_k``
    * (4.11)  ``theta_{k+1} = theta_k + P_{k+1} phi_k^T (y_k - phi_k theta_k)``, computed as
      ``theta_k + L_k phi_k^T (I_p + phi_k L_k phi_k^T)^{-1} e_k`` (equal in exact arithmetic).

    Parameters
    ----------
    theta0, P0, backend, digits
        As :class:`CRF`.
    beta : number, string, sequence, Schedule, callable or forgetting law
        A constant, per-step values, or a law of :mod:`estimators.forgetting` ((4.28), (4.29),
        (5.1)) evaluated in the backend (see :mod:`oracles.numerics.reference.forgetting`).

    Notes
    -----
    Extras: ``"residual"`` and ``"beta"`` (``beta_k``, a backend number).
    """

    def __init__(
        self, theta0: Any, P0: Any, beta: Any = 1.0, *, backend: str | Backend = "arb", digits: int | None = 50
    ):
        super().__init__(theta0, P0, backend=backend, digits=digits)
        b = self.backend
        self._law: ReferenceLaw | None = None
        self._beta: StepParam | None = None
        with b.scope():
            self._one = b.num(1)
            if isinstance(beta, ForgettingLaw | ReferenceLaw):
                self._law = as_reference_law(beta)
                self._state["law"] = self._law.start(b)
            else:
                self._beta = StepParam(beta, "beta", b, check=_beta_check)

    def _beta_k(self, state: State, k: int, e: Any) -> tuple[Any, Any]:
        b = self.backend
        if self._law is not None:
            beta, law_state = self._law.beta(b, state["law"], k, b.vector(e))
            _beta_check(b, beta, "beta_k")
            return beta, law_state
        assert self._beta is not None
        return self._beta.at(k), None

    def _step(self, state: State, phi: Any, y: Any, k: int) -> tuple[State, dict[str, Any]]:
        b = self.backend
        theta, P = state["theta"], state["P"]
        e = residual(b, phi, y, theta)
        beta, law_state = self._beta_k(state, k, e)
        L = b.smul(beta, P)
        dtheta, Pn = gain_update(b, L, phi, e, self._one)
        new: State = {"theta": b.add(theta, dtheta), "P": Pn}
        if self._law is not None:
            new["law"] = law_state
        return new, {"residual": b.vector(e), "beta": beta}

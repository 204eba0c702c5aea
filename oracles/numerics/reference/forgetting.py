"""Forgetting laws evaluated in a backend: (4.28), (4.29) = (6.36) with (6.37), and (5.1).

The fast laws of :mod:`estimators.forgetting` are small frozen objects holding their parameters;
:func:`as_reference_law` reads those parameters (floats convert exactly) and returns a law that
computes ``beta_k`` with the backend's arithmetic.  A reference law has two methods:

* ``start(b) -> state`` (the initial state, backend numbers);
* ``beta(b, state, k, e) -> (beta_k, new_state)`` with ``e`` the a-priori residual as a tuple
  of ``p`` backend numbers.

Continuous and discontinuous parts are treated differently.  The saturation
``sat_gamma(x) = min(x, gamma)`` (for ``x >= 0``) is continuous, so a ball that straddles
``gamma`` is enclosed by Arb's ``min`` without deciding anything.  The activation test
``E_tau > threshold`` of (4.29) is a jump; it is decided on ``E_tau^2`` versus ``threshold^2``
(no square root needed) and an overlap raises :class:`~oracles.numerics.backends.UndecidableError`.  The
exact backend computes ``sqrt`` only of perfect squares: (4.28) and (4.29) are exact when the
residual saturates (``||e|| >= gamma``), (5.1) when ``alpha`` is an even integer; otherwise they
raise :class:`ArithmeticError` asking for the arb or mpmath backend.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from estimators import forgetting as fast_forgetting
from oracles.numerics.backends import Backend

__all__ = [
    "ReferenceLaw",
    "SaturatedResidual",
    "WindowedResidual",
    "ResidualPower",
    "as_reference_law",
    "sat_norm",
]


class ReferenceLaw:
    """Base class of forgetting laws evaluated in a backend."""

    def start(self, b: Backend) -> Any:
        return None

    def beta(self, b: Backend, state: Any, k: int, e: tuple[Any, ...]) -> tuple[Any, Any]:
        raise NotImplementedError


def _sq_norm(e: tuple[Any, ...]) -> Any:
    s = e[0] * e[0]
    for x in e[1:]:
        s = s + x * x
    return s


def sat_norm(b: Backend, r2: Any, gamma: Any) -> Any:
    """``sat_gamma(sqrt(r2)) = min(sqrt(r2), gamma)`` for ``r2 >= 0``, ``gamma > 0``.

    Decides ``r2 >= gamma^2`` when it can (then the value is ``gamma``, exactly); otherwise the
    square root is taken and, for balls, the minimum enclosed.
    """
    g2 = gamma * gamma
    try:
        if b.less_equal(g2, r2):
            return gamma
        return b.sqrt(r2)
    except ArithmeticError:
        if b.name != "arb":
            raise
    return b.min(b.sqrt(r2), gamma)


@dataclass(frozen=True)
class SaturatedResidual(ReferenceLaw):
    """(4.28): ``beta_k = 1 + eta * sat_gamma(||y_k - phi_k theta_k||)``."""

    eta: Any = 1.0
    gamma: Any = 1.0

    def beta(self, b: Backend, state: Any, k: int, e: tuple[Any, ...]) -> tuple[Any, Any]:
        return 1 + b.num(self.eta) * sat_norm(b, _sq_norm(e), b.num(self.gamma)), state


@dataclass(frozen=True)
class WindowedResidual(ReferenceLaw):
    """(4.29) = (6.36) with (6.37), as printed (``tau + 1`` terms divided by ``tau``).

    ``E_tau^2 = (1/tau) sum_{i=k-tau}^{k} ||y_i - phi_i theta_i||^2`` (terms with ``i < 0`` omitted);
    ``beta_k = 1 + eta sat_gamma(E_tau)`` if ``E_tau > threshold``, else ``1``.
    """

    eta: Any = 1.0
    gamma: Any = 1.0
    tau: int = 10
    threshold: Any = 1.0

    def start(self, b: Backend) -> Any:
        return tuple(b.num(0) for _ in range(int(self.tau) + 1))

    def beta(self, b: Backend, state: Any, k: int, e: tuple[Any, ...]) -> tuple[Any, Any]:
        window = tuple(state[1:]) + (_sq_norm(e),)
        total = window[0]
        for x in window[1:]:
            total = total + x
        E2 = total / b.num(int(self.tau))
        thr = b.num(self.threshold)
        if b.less(thr * thr, E2):  # E_tau > threshold, decided on squares (both sides >= 0)
            return 1 + b.num(self.eta) * sat_norm(b, E2, b.num(self.gamma)), window
        return b.num(1), window


@dataclass(frozen=True)
class ResidualPower(ReferenceLaw):
    """(5.1): ``beta_k = 1 + eta * ||y_k - phi_k theta_k||^alpha`` (the a-priori residual)."""

    eta: Any = 1.0
    alpha: Any = 2.0

    def beta(self, b: Backend, state: Any, k: int, e: tuple[Any, ...]) -> tuple[Any, Any]:
        half = b.num(self.alpha) / 2
        return 1 + b.num(self.eta) * b.pow(_sq_norm(e), half), state


def as_reference_law(law: Any) -> ReferenceLaw:
    """The reference law for a fast law of :mod:`estimators.forgetting` (or a reference law as is).

    Raises
    ------
    TypeError
        For a law whose arithmetic the reference cannot reproduce in a backend (a user-defined
        subclass of :class:`estimators.forgetting.ForgettingLaw`); pass a :class:`ReferenceLaw`.
    """
    if isinstance(law, ReferenceLaw):
        return law
    if isinstance(law, fast_forgetting.SaturatedResidual):
        return SaturatedResidual(law.eta, law.gamma)
    if isinstance(law, fast_forgetting.WindowedResidual):
        return WindowedResidual(law.eta, law.gamma, int(law.tau), law.threshold)
    if isinstance(law, fast_forgetting.ResidualPower):
        return ResidualPower(law.eta, law.alpha)
    raise TypeError(
        f"beta: cannot evaluate the forgetting law {type(law).__name__} in a backend; "
        "pass an oracles.numerics.reference.forgetting.ReferenceLaw"
    )

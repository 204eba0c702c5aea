"""Reference EFRA, the exponential forgetting and resetting algorithm (3.9)-(3.10), in a backend."""

from __future__ import annotations

from typing import Any

from estimators.errors import InfeasibleParametersError, InputError
from oracles.numerics.backends import Backend, resolve
from oracles.numerics.recursions import efra_step
from oracles.numerics.reference._base import Reference, State, to_scalar
from oracles.numerics.reference._feasible import convert, convert_matrix, decide

__all__ = ["EFRA", "bounds", "feasibility", "violations"]


def bounds(alpha: Any, gamma: Any, beta: Any, delta: Any, *, backend: str | Backend = "arb") -> tuple[Any, Any]:
    """``(sigma, nu)`` of (3.6) and (3.7) as numbers of ``backend`` (arb or mpmath: square roots).

    * (3.6)  ``sigma = (alpha - gamma) / (2 delta) * (sqrt(1 + 4 beta delta / (alpha - gamma)^2) - 1)``
    * (3.7)  ``nu = gamma / (2 delta) * (1 + sqrt(1 + 4 beta delta / gamma^2))``
    """
    b = resolve(backend)
    with b.scope():
        a, g, be, d = (b.num(x) for x in (alpha, gamma, beta, delta))
        ag = a - g
        sigma = ag / (2 * d) * (b.sqrt(1 + 4 * be * d / (ag * ag)) - 1)
        nu = g / (2 * d) * (1 + b.sqrt(1 + 4 * be * d / (g * g)))
    return sigma, nu


def feasibility(
    alpha: Any, gamma: Any, beta: Any, delta: Any, P0: Any = None, *, backend: str | Backend = "arb"
) -> list[str]:
    """The hypotheses of the EFRA theorem that fail (see :func:`violations`); empty when feasible."""
    return [h for _, h in violations(alpha, gamma, beta, delta, P0, backend=backend)]


def violations(
    alpha: Any, gamma: Any, beta: Any, delta: Any, P0: Any = None, *, backend: str | Backend = "arb"
) -> list[tuple[str, str]]:
    """``(argument, hypothesis)`` for each failing hypothesis of the EFRA theorem (empty: feasible).

    Decided in ``backend`` (exact inputs in Arb, see :mod:`oracles.numerics.reference._feasible`):
    ``alpha in (0, 1)``, ``gamma in (0, alpha)``, ``beta > 0``, ``delta > 0``,
    (3.5) ``(alpha - gamma)^2 + 4 beta delta < (1 - alpha)^2`` and, given ``P0``,
    (3.8) ``sigma I <= P0 <= nu I``.
    """
    src = resolve(backend)

    def fn(b: Backend) -> list[tuple[str, str]]:
        a, g, be, d = (convert(src, b, src.num(x)) for x in (alpha, gamma, beta, delta))
        bad = []
        if not (b.less(b.num(0), a) and b.less(a, b.num(1))):
            bad.append(("alpha", "alpha in (0, 1)"))
        if not (b.less(b.num(0), g) and b.less(g, a)):
            bad.append(("gamma", "gamma in (0, alpha)"))
        if not b.is_positive(be):
            bad.append(("beta", "beta > 0"))
        if not b.is_positive(d):
            bad.append(("delta", "delta > 0"))
        if bad:
            return bad
        if not b.less((a - g) * (a - g) + 4 * be * d, (1 - a) * (1 - a)):
            bad.append(("alpha", "(3.5) (alpha - gamma)^2 + 4*beta*delta < (1 - alpha)^2"))
        if P0 is not None:
            sigma, nu = bounds(a, g, be, d, backend=b)
            P = convert_matrix(src, b, P0)
            n = b.shape(P)[0]
            low = b.sub(P, b.scale(sigma, b.eye(n)))
            high = b.sub(b.scale(nu, b.eye(n)), P)
            if not (b.is_positive_semidefinite(low) and b.is_positive_semidefinite(high)):
                bad.append(("P0", "(3.8) sigma I <= P0 <= nu I"))
        return bad

    with src.scope():
        return decide(src, fn)


class EFRA(Reference):
    """EFRA (3.9)-(3.10) of Goodwin et al. as stated in section 3.4, single output (p = 1).

    * (3.9)   ``theta_{k+1} = theta_k + alpha / (1 + phi_k P_k phi_k^T) P_k phi_k^T (y_k - phi_k theta_k)``
    * (3.10)  ``P_{k+1} = (1 + gamma) P_k - alpha / (1 + phi_k P_k phi_k^T) P_k phi_k^T phi_k P_k
      + beta I - delta P_k^2``

    (3.10) prints ``P_k phi(k) phi(k)^T P_k``, which does not conform for a ``1 x n`` regressor
    with n > 1.  ``form="outer"`` (default) reads it as ``P_k phi(k)^T phi(k) P_k``, Goodwin's
    EFRA and the correction of RLS (3.4); ``form="printed"`` reads ``phi(k) phi(k)^T`` as the
    scalar ``||phi(k)||^2``, giving ``||phi(k)||^2 P_k^2`` (as :class:`estimators.EFRA` does).
    The two agree for n = 1.

    Parameters
    ----------
    theta0, P0 : array_like
        ``theta_0``, ``P_0`` (the theorem allows ``P_0`` positive semidefinite; the reference,
        like the fast estimator, requires it positive definite).
    alpha, gamma, beta, delta : number or string
    form : {"outer", "printed"}
        The reading of (3.10) (see above).
    check_feasible : bool
        Raise :class:`~estimators.errors.InfeasibleParametersError` when a hypothesis of the
        theorem fails (decided in the backend, see :func:`feasibility`); ``False`` runs the
        recursion anyway (the thesis's own examples break the hypotheses).
    backend, digits
        As :class:`oracles.numerics.reference.CRF`.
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
        form: str = "outer",
        backend: str | Backend = "arb",
        digits: int | None = 50,
    ):
        if form not in ("outer", "printed"):
            raise InputError("form", '"outer" or "printed"', repr(form))
        self.form = form
        super().__init__(theta0, P0, backend=backend, digits=digits)
        b = self.backend
        with b.scope():
            self.alpha, self.gamma, self.beta, self.delta = (
                to_scalar(b, v, name)
                for v, name in ((alpha, "alpha"), (gamma, "gamma"), (beta, "beta"), (delta, "delta"))
            )
            if check_feasible:
                bad = violations(self.alpha, self.gamma, self.beta, self.delta, self._state["P"], backend=b)
                if bad:
                    raise InfeasibleParametersError(
                        bad[0][0],
                        "parameters satisfying the hypotheses of the EFRA theorem (section 3.4)",
                        "; ".join(h for _, h in bad),
                        hypothesis=bad[0][1],
                    )

    def _step(self, state: State, phi: Any, y: Any, k: int) -> tuple[State, dict[str, Any]]:
        b = self.backend
        theta_n, Pn, e = efra_step(
            b,
            state["theta"],
            state["P"],
            phi,
            y,
            alpha=self.alpha,
            gamma=self.gamma,
            beta=self.beta,
            delta=self.delta,
            form=self.form,
        )
        return {"theta": theta_n, "P": Pn}, {"residual": b.vector(e)}

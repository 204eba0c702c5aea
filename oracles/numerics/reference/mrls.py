"""Reference MRLS, modified RLS with forgetting and bounded covariance (3.17)-(3.18), in a backend."""

from __future__ import annotations

from typing import Any

from estimators.errors import InfeasibleParametersError
from oracles.numerics.backends import Backend, resolve
from oracles.numerics.recursions import mrls_step
from oracles.numerics.reference._base import Reference, State, StepParam, positive, to_scalar
from oracles.numerics.reference._feasible import convert, convert_matrix, decide

__all__ = ["MRLS", "alpha_bar", "sigma", "feasibility", "violations"]


def _nums(b: Backend, *xs: Any) -> list[Any]:
    return [b.num(x) for x in xs]


def alpha_bar(gamma: Any, beta: Any, delta: Any, *, backend: str | Backend = "arb") -> Any:
    """(3.13): ``2 [f (g - f) + b] / (1 - (g - f)^2)`` with ``b = gamma - 1``,
    ``f = sqrt((gamma - 1)^2 + 4 beta delta)``, ``g = 2 - gamma`` ((3.21)-(3.24))."""
    bk = resolve(backend)
    with bk.scope():
        g_, be, d = _nums(bk, gamma, beta, delta)
        bb = g_ - 1
        f = bk.sqrt(bb * bb + 4 * be * d)
        gg = 2 - g_
        return 2 * (f * (gg - f) + bb) / (1 - (gg - f) * (gg - f))


def sigma(alpha: Any, gamma: Any, beta: Any, delta: Any, *, backend: str | Backend = "arb") -> Any:
    """(3.14): ``sigma(alpha) = (gamma - 1 - alpha + sqrt((gamma - 1 - alpha)^2 + 4 beta delta)) / (2 delta)``."""
    bk = resolve(backend)
    with bk.scope():
        a, g_, be, d = _nums(bk, alpha, gamma, beta, delta)
        t = g_ - 1 - a
        return (t + bk.sqrt(t * t + 4 * be * d)) / (2 * d)


def feasibility(
    alpha: Any, gamma: Any, beta: Any, delta: Any, P0: Any = None, *, backend: str | Backend = "arb"
) -> list[str]:
    """The hypotheses of the MRLS theorem that fail (see :func:`violations`); empty when feasible."""
    return [h for _, h in violations(alpha, gamma, beta, delta, P0, backend=backend)]


def violations(
    alpha: Any, gamma: Any, beta: Any, delta: Any, P0: Any = None, *, backend: str | Backend = "arb"
) -> list[tuple[str, str]]:
    """``(argument, hypothesis)`` for each failing hypothesis of the MRLS theorem (empty: feasible).

    ``beta > 0``, ``delta > 0``, ``gamma in [1, 3/2)``, (3.12) ``gamma + 2 beta delta < 3/2``,
    ``alpha in (0, alpha_bar)`` with (3.13), and given ``P0`` (3.16)
    ``sigma(alpha) I <= P0 <= sigma(0) I``; decided in ``backend`` (exact inputs in Arb).
    """
    src = resolve(backend)

    def fn(b: Backend) -> list[tuple[str, str]]:
        a, g_, be, d = (convert(src, b, src.num(x)) for x in (alpha, gamma, beta, delta))
        bad = []
        if not b.is_positive(be):
            bad.append(("beta", "beta > 0"))
        if not b.is_positive(d):
            bad.append(("delta", "delta > 0"))
        if not (b.less_equal(b.num(1), g_) and b.less(g_, b.num("3/2"))):
            bad.append(("gamma", "gamma in [1, 3/2)"))
        if bad:
            return bad
        if not b.less(g_ + 2 * be * d, b.num("3/2")):
            return [("gamma", "(3.12) gamma + 2*beta*delta < 3/2")]
        if not (b.is_positive(a) and b.less(a, alpha_bar(g_, be, d, backend=b))):
            return [("alpha", "alpha in (0, alpha_bar) with alpha_bar from (3.13)")]
        if P0 is not None:
            lo, hi = sigma(a, g_, be, d, backend=b), sigma(b.num(0), g_, be, d, backend=b)
            P = convert_matrix(src, b, P0)
            n = b.shape(P)[0]
            if not (
                b.is_positive_semidefinite(b.sub(P, b.scale(lo, b.eye(n))))
                and b.is_positive_semidefinite(b.sub(b.scale(hi, b.eye(n)), P))
            ):
                bad.append(("P0", "(3.16) sigma(alpha) I <= P0 <= sigma(0) I"))
        return bad

    with src.scope():
        return decide(src, fn)


def _pos(b: Backend, x: Any, name: str) -> None:
    positive(b, x, name)


class MRLS(Reference):
    """MRLS (3.17)-(3.18), section 3.5, any number of outputs p.

    With ``S_k = eps_k I_p + phi_k P_k phi_k^T``:

    * (3.17)  ``theta_{k+1} = theta_k + eta_k P_k phi_k^T S_k^{-1} (y_k - phi_k theta_k)``
    * (3.18)  ``P_{k+1} = gamma P_k - alpha P_k phi_k^T S_k^{-1} phi_k P_k + beta I - delta P_k^2``

    Parameters
    ----------
    theta0, P0 : array_like
    alpha, gamma, beta, delta : number or string
    eps, eta : number, string, sequence, Schedule or callable
        ``eps_k > 0`` and ``eta_k > 0`` (constants or per step).
    check_feasible : bool
        Raise :class:`~estimators.errors.InfeasibleParametersError` when a hypothesis of the theorem
        fails (see :func:`feasibility`); ``False`` runs the recursion anyway.
    backend, digits
        As :class:`oracles.numerics.reference.CRF`.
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
        backend: str | Backend = "arb",
        digits: int | None = 50,
    ):
        super().__init__(theta0, P0, backend=backend, digits=digits)
        b = self.backend
        with b.scope():
            self.alpha, self.gamma, self.beta, self.delta = (
                to_scalar(b, v, name)
                for v, name in ((alpha, "alpha"), (gamma, "gamma"), (beta, "beta"), (delta, "delta"))
            )
            self._eps = StepParam(eps, "eps", b, check=_pos)
            self._eta = StepParam(eta, "eta", b, check=_pos)
            if check_feasible:
                bad = violations(self.alpha, self.gamma, self.beta, self.delta, self._state["P"], backend=b)
                if bad:
                    raise InfeasibleParametersError(
                        bad[0][0],
                        "parameters satisfying the hypotheses of the MRLS theorem (section 3.5)",
                        "; ".join(h for _, h in bad),
                        hypothesis=bad[0][1],
                    )

    def _step(self, state: State, phi: Any, y: Any, k: int) -> tuple[State, dict[str, Any]]:
        b = self.backend
        eps, eta = self._eps.at(k), self._eta.at(k)
        theta_n, Pn, e = mrls_step(
            b,
            state["theta"],
            state["P"],
            phi,
            y,
            alpha=self.alpha,
            gamma=self.gamma,
            beta=self.beta,
            delta=self.delta,
            eps=eps,
            eta=eta,
        )
        return {"theta": theta_n, "P": Pn}, {"residual": b.vector(e), "eps": eps, "eta": eta}

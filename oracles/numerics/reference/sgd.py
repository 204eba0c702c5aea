"""Reference sequential-cost gradient descent (8.5)-(8.6) on the least-squares costs (8.13)."""

from __future__ import annotations

from typing import Any

import numpy as np

from estimators._base import Schedule
from estimators.errors import InputError, NotPositiveDefiniteError, ParameterRangeError, ShapeError
from oracles.numerics.backends import Backend, UndecidableError, is_native
from oracles.numerics.recursions import gradient_step, ls_window, residual
from oracles.numerics.reference._base import Reference, State, StepParam, as_entries, positive, to_matrix, to_scalar

__all__ = ["SGD", "InverseLambdaMax", "StepRule", "window_matrices"]


class StepRule:
    """Base class of step-size rules: ``mu(b, k, A_k) -> mu_k`` with ``A_k`` of (8.13)."""

    def mu(self, b: Backend, k: int, A: Any) -> Any:
        raise NotImplementedError


class InverseLambdaMax(StepRule):
    """``mu_k = c / lambda_max(A_k)``, ``A_k = sum_{i=0}^{l_k} phi_{k-i}^T W_{k,i} phi_{k-i}`` ((8.14) with ``c <= 1``).

    ``lambda_max`` is enclosed in Arb, computed by mpmath, and exact only for ``rank(A_k) <= 1``
    (then it is the trace).  ``A_k = 0`` (a zero regressor window, excluded by Definition 15)
    makes the gradient zero for every ``x``: the step is skipped and ``mu_k`` reported as 0.
    """

    def __init__(self, c: Any = 1.0):
        self.c = c

    def mu(self, b: Backend, k: int, A: Any) -> Any:
        try:
            if all(b.is_zero(x) for row in b.rows(A) for x in row):
                return b.num(0)
        except UndecidableError:
            pass
        return b.div(b.num(self.c), b.lambda_max(A))

    def __repr__(self) -> str:
        return f"InverseLambdaMax(c={self.c!r})"


def _nonneg(b: Backend, x: Any, name: str) -> None:
    if b.is_positive(-x):
        raise ParameterRangeError(name, "a step size in [0, inf)", b.decimal(x, 17))


def window_matrices(b: Backend, window: list[tuple[Any, Any]], weights: list[Any]) -> tuple[Any, Any, Any]:
    """``(A_k, sum phi^T W y, sum y^T W y)`` of (8.13) over the window ``[(phi_k, y_k), (phi_{k-1}, y_{k-1}), ...]``
    (:func:`oracles.numerics.recursions.ls_window`)."""
    return ls_window(b, window, weights)


class SGD(Reference):
    """Sequential-cost gradient descent (8.5): ``x_{k+1} = x_k - mu_k grad J_k(x_k)`` with (8.13).

    ``J_k(x) = 1/2 sum_{i=0}^{l_k} (y_{k-i} - phi_{k-i} x)^T W_{k,i} (y_{k-i} - phi_{k-i} x)``, so
    ``-grad J_k(x) = sum_i phi_{k-i}^T W_{k,i} (y_{k-i} - phi_{k-i} x)``.  (8.13) prints ``W_{k,i}``
    for ``1 <= i <= l_k`` although the sum starts at ``i = 0``; ``W_{k,0}`` is taken like the others.

    Parameters
    ----------
    theta0 : array_like, shape (n,)
        ``x_0`` (8.6).
    mu : number, string, sequence, Schedule, callable or StepRule
        ``mu_k >= 0``; e.g. :class:`InverseLambdaMax` (``estimators.sgd.InverseLambdaMax`` is
        converted).
    window : int, sequence, Schedule or callable
        ``l_k``: a constant ``l`` means ``l_k = min(l, k)``; per-step values (a sequence, a
        Schedule or a callable ``k -> l_k``) must be integers in ``[0, k]`` (Definition 15).
    weights : None, (p, p) matrix, number or callable
        ``W_{k,i}`` (positive definite): ``None`` is ``I_p``; a matrix (or a number ``w``, meaning
        ``w I_p``) is used for every ``k, i``; a callable ``(k, i) -> W_{k,i}`` (matrix or number).
    backend, digits
        As :class:`oracles.numerics.reference.CRF`.

    Notes
    -----
    Extras: ``"residual"`` (``y_k - phi_k x_k``), ``"mu"`` (``mu_k``), ``"window"`` (``l_k``) -- the
    names of :class:`estimators.SGD` -- and ``"grad"`` (``grad J_k(x_k)``).
    """

    has_P = False

    def __init__(
        self,
        theta0: Any,
        mu: Any,
        *,
        window: Any = 0,
        weights: Any = None,
        backend: str | Backend = "arb",
        digits: int | None = 50,
    ):
        super().__init__(theta0, None, backend=backend, digits=digits)
        b = self.backend
        w = window.values if isinstance(window, Schedule) else window
        self._window_fun = None
        if callable(w) and not isinstance(w, np.ndarray):
            self._window_fun, self._window_const, self._capacity = w, None, None
        else:
            a = np.asarray(w, dtype=object)
            vals = [a[()]] if a.ndim == 0 else list(a.reshape(-1)) if a.ndim == 1 else None
            if vals is None or not all(_is_int(v) and v >= 0 for v in vals):
                raise ParameterRangeError("window", "a nonnegative integer or a sequence of them (l_k)", repr(window))
            if a.ndim == 0:
                self._window_const, self._capacity = int(vals[0]), int(vals[0]) + 1
            else:
                self._window_fun, self._window_const = (lambda k, v=[int(x) for x in vals]: v[k]), None
                self._capacity = max((int(x) for x in vals), default=0) + 1
        self.window = window
        with b.scope():
            self._rule = _as_step_rule(mu)
            self._mu = None if self._rule is not None else StepParam(mu, "mu", b, check=_nonneg)
            self._weights = weights if (weights is None or callable(weights)) else self._weight(weights, "weights")
        self._state["window"] = ()

    def _window_k(self, k: int) -> int:
        if self._window_const is not None:
            return min(self._window_const, k)
        assert self._window_fun is not None
        try:
            lk = self._window_fun(k)
        except IndexError:
            raise InputError("window", f"a value for step k={k}", "a shorter sequence") from None
        if not (_is_int(lk) and 0 <= lk <= k):
            raise ParameterRangeError("window_k", f"an integer l_k in [0, k] = [0, {k}]", f"{lk!r} at k={k}")
        return int(lk)

    def _weight(self, w: Any, name: str) -> Any:
        b = self.backend
        a = as_entries(w, name) if not is_native(w) else None
        if a is not None and a.ndim == 0:
            x = to_scalar(b, w, name)
            positive(b, x, name, "weight")
            return x
        W = to_matrix(b, w, name)
        if not b.is_positive_definite(b.sym(W)):
            raise NotPositiveDefiniteError(name, "a positive-definite weight W_{k,i}", "a matrix that is not")
        return W

    def _W(self, k: int, i: int, p: int) -> Any:
        b = self.backend
        w = self._weights
        if w is None:
            return b.eye(p)
        if callable(w):
            w = self._weight(w(k, i), "weights_k")
        if is_native(w):
            if b.shape(w) != (p, p):
                raise ShapeError("weights", f"({p}, {p}) weights matching phi", f"shape {b.shape(w)} at k={k}, i={i}")
            return w
        return b.smul(w, b.eye(p))

    def _step(self, state: State, phi: Any, y: Any, k: int) -> tuple[State, dict[str, Any]]:
        b = self.backend
        x = state["theta"]
        lk = self._window_k(k)
        history = ((phi, y),) + tuple(state["window"])
        if self._capacity is not None:
            history = history[: self._capacity]
        window = list(history[: lk + 1])  # (phi_{k-i}, y_{k-i}), i = 0..l_k
        Ws = [self._W(k, i, b.shape(ph)[0]) for i, (ph, _) in enumerate(window)]
        A, g, _ = ls_window(b, window, Ws)
        mu = self._rule.mu(b, k, A) if self._rule is not None else self._mu.at(k)  # type: ignore[union-attr]
        x_next, grad = gradient_step(b, x, A, g, mu)  # (8.5)
        e = residual(b, phi, y, x)
        return {"theta": x_next, "window": history}, {
            "residual": b.vector(e),
            "mu": mu,
            "window": lk,
            "grad": b.vector(grad),
        }


def _is_int(v: Any) -> bool:
    try:
        return not isinstance(v, bool | str) and float(v) == int(v)
    except (TypeError, ValueError, OverflowError):
        return False


def _as_step_rule(mu: Any) -> StepRule | None:
    if isinstance(mu, StepRule):
        return mu
    cls = type(mu)
    if cls.__module__.startswith("estimators") and cls.__name__ == "InverseLambdaMax":
        return InverseLambdaMax(mu.c)
    return None

"""Estimator configurations of the scenarios (:mod:`estimators.scenarios`), their classes resolved lazily.

A configuration names its estimator class as a string (``"CRF"``, ``"estimators.matrix:VDF"``)
resolved when it is built, so the scenarios import without the classes they configure.
"""

from __future__ import annotations

import importlib
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

__all__ = ["EstimatorUnavailable", "Lazy", "EstimatorConfig", "resolve", "crf_config", "efra_config", "mrls_config"]


class EstimatorUnavailable(ImportError):
    """An estimator configuration names a class that is not importable (yet) in this installation."""


def resolve(target: str) -> Any:
    """``"CRF"`` -> ``estimators.CRF``; ``"estimators.matrix:VDF"`` -> that attribute."""
    module, _, attr = target.rpartition(":")
    module = module or "estimators"
    try:
        return getattr(importlib.import_module(module), attr)
    except (ImportError, AttributeError) as exc:
        raise EstimatorUnavailable(f"{module}.{attr} is not available: {exc}") from None


@dataclass(frozen=True)
class Lazy:
    """An object to build when a configuration is built: ``Lazy("estimators.matrix:VDF", lam=0.99)``."""

    target: str
    params: Mapping[str, Any] = field(default_factory=dict)

    def build(self) -> Any:
        return resolve(self.target)(**self.params)

    def __repr__(self) -> str:
        args = ", ".join(f"{k}={v!r}" for k, v in self.params.items())
        return f"{self.target.rpartition(':')[2]}({args})"


@dataclass(frozen=True)
class EstimatorConfig:
    """One of the thesis's estimator configurations for a scenario; call it with ``(theta0, P0)``.

    Attributes
    ----------
    key : str
        Short name used on the command line (``"rls"``, ``"efra"``, ``"vrf"``, ...).
    label : str
        Human-readable description with the thesis's equation numbers.
    cls : str
        The estimator class, ``"CRF"`` (in :mod:`estimators`) or ``"module:Name"``; resolved when
        the configuration is built, so this module imports without it.
    params : mapping
        Keyword arguments (values may be :class:`Lazy`).
    bounds : tuple of (str, str, mapping)
        Covariance bounds to draw: ``(label, "module:function", kwargs)``; the function returns a
        number or a tuple of numbers.
    feasibility : str or None
        ``"module:function"`` taking the parameters (and ``P0``) and returning violated hypotheses.
    P0_bound : str or None
        For a variant that starts inside the theorem's covariance bounds instead of the scenario's
        ``P_0``: the label of the bound (from :attr:`bounds`) to use as ``P_0 = bound * I``
        (see :meth:`initial_P`).  ``None``: the scenario's ``P_0``.
    """

    key: str
    label: str
    cls: str
    params: Mapping[str, Any] = field(default_factory=dict)
    bounds: tuple[tuple[str, str, Mapping[str, Any]], ...] = ()
    feasibility: str | None = None
    feasibility_params: tuple[str, ...] = ()
    P0_bound: str | None = None

    def initial_P(self, P0: Any) -> np.ndarray:
        """The ``P_0`` this configuration runs from: the scenario's ``P0``, or ``bound * I`` for a variant."""
        P = np.asarray(P0, dtype=float)
        if self.P0_bound is None:
            return P
        values = dict(self.covariance_bounds())
        if self.P0_bound not in values:
            raise EstimatorUnavailable(f"covariance bound {self.P0_bound!r} of {self.key} is not available")
        return values[self.P0_bound] * np.eye(P.shape[-1])

    def available(self) -> str | None:
        """``None`` when the class (and lazy parameters) resolve, else the reason."""
        try:
            resolve(self.cls)
            for v in self.params.values():
                if isinstance(v, Lazy):
                    resolve(v.target)
        except EstimatorUnavailable as exc:
            return str(exc)
        return None

    def __call__(self, theta0: Any, P0: Any) -> Any:
        cls = resolve(self.cls)
        kwargs = {k: (v.build() if isinstance(v, Lazy) else v) for k, v in self.params.items()}
        return cls(theta0, P0, **kwargs)

    def covariance_bounds(self) -> list[tuple[str, float]]:
        """The configured covariance bounds as ``(label, value)`` pairs (empty when unavailable)."""
        out: list[tuple[str, float]] = []
        for label, fn, kw in self.bounds:
            try:
                v = resolve(fn)(**kw)
            except EstimatorUnavailable:
                return []
            names = [s.strip() for s in label.split(",")]
            vals = v if isinstance(v, tuple) else (v,)
            out.extend((nm, float(x)) for nm, x in zip(names, vals))
        return out

    def violated(self, P0: Any = None) -> list[str] | None:
        """Hypotheses of the algorithm's theorem these parameters (and ``P0``) violate; ``None`` if unknown."""
        if self.feasibility is None:
            return []
        try:
            fn = resolve(self.feasibility)
        except EstimatorUnavailable:
            return None
        return list(fn(*(self.params[k] for k in self.feasibility_params), P0=P0))

    def describe(self) -> str:
        args = ", ".join(f"{k}={v!r}" for k, v in self.params.items())
        return f"{self.cls.rpartition(':')[2]}({args})"


def crf_config(key: str, lam: float, label: str) -> EstimatorConfig:
    """CRF (3.3)-(3.4) with forgetting factor ``lam``."""
    return EstimatorConfig(key, label, "CRF", {"lam": lam})


def efra_config(
    key: str, eq: str, alpha: float, gamma: float, beta: float, delta: float, *, P0_bound: str | None = None
) -> EstimatorConfig:
    """EFRA with the thesis's parameters.  With ``P_0 = 100 I`` they violate (3.8) ``P_0 <= nu I``
    (``nu = 5.015`` by (3.7)), so the configuration opts out of the feasibility check.  With
    ``P0_bound="nu (3.7)"``: the variant started at ``P_0 = nu I`` (our choice, see the notes)."""
    ps = {"alpha": alpha, "gamma": gamma, "beta": beta, "delta": delta}
    label = f"EFRA (3.9)-(3.10) with {eq}"
    if P0_bound:
        label += ", started at P_0 = nu I (3.7) [our variant: the thesis's P_0 = 100 I breaks (3.8)]"
    return EstimatorConfig(
        key,
        label,
        "EFRA",
        {**ps, "check_feasible": bool(P0_bound)},
        bounds=(("sigma (3.6), nu (3.7)", "estimators.efra:bounds", ps),),
        feasibility="estimators.efra:feasibility",
        feasibility_params=("alpha", "gamma", "beta", "delta"),
        P0_bound=P0_bound,
    )


def mrls_config(
    key: str,
    eq: str,
    alpha: float,
    gamma: float,
    beta: float,
    delta: float,
    eps: float,
    eta: float,
    *,
    infeasible: bool,
    P0_bound: str | None = None,
) -> EstimatorConfig:
    """MRLS with the thesis's parameters; ``infeasible`` (our computation of (3.13)-(3.16) with the
    configuration's ``P_0``, checked by the tests against ``estimators.mrls.feasibility``) selects
    the explicit opt-out ``check_feasible=False``; feasible sets keep the check on.  With
    ``P0_bound="sigma(0) (3.14)"``: the variant started at ``P_0 = sigma(0) I`` (our choice)."""
    ps = {"alpha": alpha, "gamma": gamma, "beta": beta, "delta": delta}
    opt_out = {"check_feasible": False} if infeasible else {}
    label = f"MRLS (3.17)-(3.18) with {eq}"
    if P0_bound:
        label += ", started at P_0 = sigma(0) I (3.14) [our variant: the thesis's P_0 = 100 I breaks (3.16)]"
    return EstimatorConfig(
        key,
        label,
        "MRLS",
        {**ps, "eps": eps, "eta": eta, **opt_out},
        bounds=(
            ("sigma(alpha) (3.14)", "estimators.mrls:sigma", ps),
            ("sigma(0) (3.14)", "estimators.mrls:sigma", {**ps, "alpha": 0.0}),
        ),
        feasibility="estimators.mrls:feasibility",
        feasibility_params=("alpha", "gamma", "beta", "delta"),
        P0_bound=P0_bound,
    )

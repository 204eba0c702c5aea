"""Running a reference estimator over a data set, and certifying the whole trajectory.

:func:`run` feeds the data one measurement at a time and returns a :class:`RefTrajectory` with the
per-step ``theta_k``, ``P_k`` and extras as backend numbers, and their float64 views (and, for
Arb, radii).  :func:`certify_run` reruns a run in Arb at increasing precision until every
requested output of every step has a relative radius below a target.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any

import numpy as np

from estimators.errors import ShapeError
from oracles.numerics.backends import ArbBackend, Backend, PrecisionNotReached, certify
from oracles.numerics.reference._base import Reference, as_entries

__all__ = ["run", "RefTrajectory", "certify_run", "CertifiedTrajectory"]


def _plain(v: Any) -> bool:
    return isinstance(v, bool | int | float | np.integer | np.floating)


def _float(b: Backend, v: Any) -> Any:
    if isinstance(v, tuple):
        return np.array([_float(b, x) for x in v], dtype=float)
    return float(v) if _plain(v) else b.to_float(v)


def _rad(b: Backend, v: Any) -> Any:
    if isinstance(v, tuple):
        return np.array([_rad(b, x) for x in v], dtype=float)
    return 0.0 if _plain(v) else b.rad(v)


def _relrad(b: Backend, v: Any) -> float:
    if isinstance(v, tuple):
        return max((_relrad(b, x) for x in v), default=0.0)
    return 0.0 if _plain(v) else b.rel_radius(v)


class RefTrajectory:
    """The states and extras of one reference run.

    Attributes
    ----------
    backend : Backend
    k0 : int
        Index of the first state.
    steps : int
        Number of updates.
    theta_matrices, P_matrices : list
        Backend-native ``theta_k`` (``(n, 1)``) and ``P_k`` for ``k = k0, ..., k0 + steps``
        (``P_matrices`` is ``None`` for SGD).
    extras : dict of str to list
        Per-step extras as backend numbers (scalars, tuples for vectors, tuples of tuples for
        matrices), one entry per update.

    Float views (computed on first use): :attr:`theta` / :attr:`P` (tuples of backend numbers per
    step), :attr:`theta_float` ``(steps+1, n)``, :attr:`P_float` ``(steps+1, n, n)``,
    :attr:`theta_rad`, :attr:`P_rad` (absolute radii, zeros outside Arb), :meth:`extra_float`.
    """

    def __init__(self, backend: Backend, thetas: list, Ps: list | None, extras: dict[str, list], k0: int):
        self.backend = backend
        self.theta_matrices = thetas
        self.P_matrices = Ps
        self.extras = extras
        self.k0 = k0

    @property
    def steps(self) -> int:
        return len(self.theta_matrices) - 1

    @cached_property
    def theta(self) -> list[tuple[Any, ...]]:
        return [self.backend.vector(t) for t in self.theta_matrices]

    @cached_property
    def P(self) -> list[tuple[tuple[Any, ...], ...]] | None:
        if self.P_matrices is None:
            return None
        return [tuple(tuple(r) for r in self.backend.rows(M)) for M in self.P_matrices]

    @cached_property
    def theta_float(self) -> np.ndarray:
        return np.array([self.backend.to_numpy(t)[:, 0] for t in self.theta_matrices])

    @cached_property
    def P_float(self) -> np.ndarray | None:
        if self.P_matrices is None:
            return None
        return np.array([self.backend.to_numpy(M) for M in self.P_matrices])

    @cached_property
    def theta_rad(self) -> np.ndarray:
        return np.array([self.backend.rad_numpy(t)[:, 0] for t in self.theta_matrices])

    @cached_property
    def P_rad(self) -> np.ndarray | None:
        if self.P_matrices is None:
            return None
        return np.array([self.backend.rad_numpy(M) for M in self.P_matrices])

    def extra_float(self, name: str) -> np.ndarray:
        """Float64 array of an extra, first axis the step."""
        return np.array([_float(self.backend, v) for v in self.extras[name]], dtype=float)

    def extra_rad(self, name: str) -> np.ndarray:
        """Absolute radii of an extra (zeros outside Arb)."""
        return np.array([_rad(self.backend, v) for v in self.extras[name]], dtype=float)

    def __getattr__(self, name: str) -> Any:
        extras = self.__dict__.get("extras", {})
        if name in extras:
            return extras[name]
        raise AttributeError(name)

    def native_outputs(self, names: Sequence[str] = ("theta", "P"), steps: Sequence[int] | None = None) -> list:
        """The backend values named (``"theta"``, ``"P"`` or an extra) at the given steps (all by default)."""
        idx = range(self.steps + 1) if steps is None else steps
        out: list = []
        for name in names:
            if name == "theta":
                out.extend(self.theta_matrices[i] for i in idx)
            elif name == "P":
                if self.P_matrices is not None:
                    out.extend(self.P_matrices[i] for i in idx)
            else:
                vals = self.extras[name]
                out.extend(vals[i - 1] for i in idx if 1 <= i <= len(vals))
        return out

    def rel_radius(self, names: Sequence[str] = ("theta", "P"), steps: Sequence[int] | None = None) -> float:
        """Worst relative radius of the named outputs (0 outside Arb)."""
        b = self.backend
        worst = 0.0
        for v in self.native_outputs(names, steps):
            worst = max(worst, _relrad(b, v) if isinstance(v, tuple) or _plain(v) else b.rel_radius(v))
        return worst

    def worst(self, names: Sequence[str] = ("theta", "P")) -> tuple[str, int, float]:
        """``(name, step, relative radius)`` of the widest output."""
        b = self.backend
        best = ("", -1, -1.0)
        for name in names:
            if name == "theta":
                seq = list(enumerate(self.theta_matrices))
            elif name == "P":
                seq = list(enumerate(self.P_matrices or []))
            else:
                seq = [(i + 1, v) for i, v in enumerate(self.extras[name])]
            for i, v in seq:
                r = _relrad(b, v) if isinstance(v, tuple) or _plain(v) else b.rel_radius(v)
                if r > best[2]:
                    best = (name, self.k0 + i, r)
        return best

    def __repr__(self) -> str:
        return f"RefTrajectory(steps={self.steps}, k0={self.k0}, backend={self.backend!r})"


def _data(ref: Reference, phis: Any, ys: Any) -> tuple[np.ndarray, np.ndarray]:
    P = as_entries(phis, "phis")
    Y = as_entries(ys, "ys")
    n = ref.n
    if P.ndim == 2:
        P = P[:, None, :]
    if Y.ndim == 1:
        Y = Y[:, None]
    if P.ndim != 3 or P.shape[2] != n:
        raise ShapeError("phis", f"regressors of shape (K, p, {n}) or (K, {n})", f"shape {P.shape}")
    if Y.shape != P.shape[:2]:
        raise ShapeError(
            "ys", f"measurements of shape {P.shape[:2]} or ({P.shape[0]},) matching phis", f"shape {Y.shape}"
        )
    return P, Y


def run(ref: Reference, phis: Any, ys: Any, *, record_P: bool = True) -> RefTrajectory:
    """Feed a data set to a reference estimator and record its trajectory.

    Parameters
    ----------
    ref : Reference
        A reference estimator; it is advanced in place.
    phis : array_like
        ``(K, p, n)`` or ``(K, n)`` regressors (floats exact, strings, rationals).
    ys : array_like
        ``(K, p)`` or ``(K,)`` measurements.
    record_P : bool
        Record ``P_k`` at every step.

    Returns
    -------
    RefTrajectory
    """
    b = ref.backend
    k0 = ref.k
    thetas = [ref.theta_matrix]
    Ps = [ref.P_matrix] if (ref.has_P and record_P) else None
    extras: dict[str, list] = {}
    with b.scope():
        for phi_m, y_m in _native_data(ref, phis, ys):
            ex = ref._advance(phi_m, y_m)
            thetas.append(ref.theta_matrix)
            if Ps is not None:
                Ps.append(ref.P_matrix)
            for key, v in ex.items():
                extras.setdefault(key, []).append(v)
    return RefTrajectory(b, thetas, Ps, extras, k0)


def _native_data(ref: Reference, phis: Any, ys: Any) -> Any:
    """Yield each measurement as backend-native ``(phi_k, y_k)``; float arrays take a fast exact path."""
    b = ref.backend
    if isinstance(phis, np.ndarray) and isinstance(ys, np.ndarray) and phis.dtype.kind == "f" and ys.dtype.kind == "f":
        P = phis[:, None, :] if phis.ndim == 2 else phis
        Y = ys[:, None] if ys.ndim == 1 else ys
        if (
            P.ndim == 3
            and P.shape[2] == ref.n
            and Y.shape == P.shape[:2]
            and np.all(np.isfinite(P))
            and np.all(np.isfinite(Y))
        ):
            if P.shape[1] > 1 and not ref.multi_output:
                raise ShapeError(
                    "phis", f"p = 1: {type(ref).__name__} is a single-output algorithm", f"p = {P.shape[1]}"
                )
            for phi, y in zip(P.tolist(), Y.tolist()):
                yield b.from_floats(phi), b.from_floats([[v] for v in y])
            return
    P_data, Y = _data(ref, phis, ys)
    for j in range(P_data.shape[0]):
        yield ref._measurement(P_data[j], Y[j])


@dataclass(frozen=True)
class CertifiedTrajectory:
    """A trajectory whose requested outputs all have relative radius <= ``target``.

    Attributes
    ----------
    trajectory : RefTrajectory
    prec : int
        Arb precision (bits) that achieved it.
    rel_radius : float
        Worst relative radius of the requested outputs.
    target : float
    attempts : list of (int, float)
        Every precision tried with its worst relative radius.
    """

    trajectory: RefTrajectory
    prec: int
    rel_radius: float
    target: float
    attempts: list = field(default_factory=list)


def certify_run(
    factory: Callable[[Backend], Reference],
    phis: Any,
    ys: Any,
    *,
    target: float = 1e-30,
    outputs: Sequence[str] = ("theta", "P"),
    steps: Sequence[int] | None = None,
    start_prec: int = 128,
    max_prec: int = 8192,
) -> CertifiedTrajectory:
    """Run ``factory(backend)`` over the data in Arb until every requested output is certified.

    Parameters
    ----------
    factory : callable
        ``backend -> reference estimator``, e.g.
        ``lambda b: oracles.numerics.reference.CRF(theta0, P0, 0.99, backend=b)``.
    phis, ys : array_like
        The data, as for :func:`run`.
    target : float
        Required relative radius of every output at every requested step.
    outputs : sequence of str
        ``"theta"``, ``"P"`` and/or extras' names.
    steps : sequence of int, optional
        Indices into the trajectory (0 = initial state); all steps by default.
    start_prec, max_prec : int
        Precision range in bits (see :func:`oracles.numerics.backends.certify`).

    Returns
    -------
    CertifiedTrajectory

    Raises
    ------
    PrecisionNotReached
        With the worst output (name, step, relative radius) or the undecidable comparison in its
        ``reason``.
    """
    last: dict[str, Any] = {}

    def fn(b: ArbBackend) -> RefTrajectory:
        traj = run(factory(b), phis, ys)
        last["traj"] = traj
        return traj

    try:
        c = certify(
            fn,
            outputs=lambda t: t.native_outputs(outputs, steps),
            target=target,
            start_prec=start_prec,
            max_prec=max_prec,
        )
    except PrecisionNotReached as exc:
        traj = last.get("traj")
        if traj is not None and math.isfinite(exc.achieved):
            name, step, r = traj.worst(outputs)
            exc.reason = f"widest output {name} at step {step}: relative radius {r:.3g}"
            exc.args = (f"{exc.args[0]}; {exc.reason}",)
        raise
    return CertifiedTrajectory(c.value, c.prec, c.rel_radius, target, c.attempts)

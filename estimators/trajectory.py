"""Running an estimator over a data set: :func:`run` and the :class:`Trajectory` it returns."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np

from . import _fast
from ._base import Estimator, State
from ._validation import as_float_array, check_finite, check_ndim_shape, underflowed
from .errors import DivergenceError, InputError, ShapeError

__all__ = ["run", "Trajectory"]


@dataclass(frozen=True)
class Trajectory:
    """The estimates of one run.

    Attributes
    ----------
    theta : ndarray
        ``theta_k`` for ``k = k0, ..., k0 + steps``: shape ``(steps+1, n)`` or ``(steps+1, B, n)``.
    P : ndarray or None
        ``P_k`` likewise, ``(steps+1, [B,] n, n)``; ``None`` when not recorded or for SGD.
    extras : dict of str to ndarray
        Per-step quantities, first axis the step (length ``steps``): ``"residual"``
        ``y_k - phi_k theta_k`` ``(steps, [B,] p)``, and e.g. ``"beta"``, ``"B"``, ``"mu"``.
    k0 : int
        Index of the first state (the estimator's ``k`` when the run started).
    diverged_at : int, ndarray or None
        With ``on_divergence="flag"``: for one trajectory the step whose update diverged (the run
        stops there) or ``None``; for a batch a ``(B,)`` array, ``-1`` where no divergence occurred.
        Entries of a diverged trajectory after its divergence are NaN.
    """

    theta: np.ndarray
    P: np.ndarray | None
    extras: dict[str, np.ndarray] = field(default_factory=dict)
    k0: int = 0
    diverged_at: Any = None

    @property
    def steps(self) -> int:
        """Number of updates recorded."""
        return int(self.theta.shape[0]) - 1

    def __getattr__(self, name: str) -> np.ndarray:
        extras = self.__dict__.get("extras", {})
        if name in extras:
            return extras[name]
        raise AttributeError(name)

    def eigvals_P(self) -> np.ndarray:
        """Eigenvalues of every recorded ``P_k`` in ascending order, shape ``(steps+1, [B,] n)``."""
        if self.P is None:
            raise ValueError("P was not recorded (run with record_P=True)")
        return np.linalg.eigvalsh(self.P)


def _as_data(est: Estimator, phis: Any, ys: Any) -> tuple[np.ndarray, np.ndarray]:
    """Validate a whole data set once: ``phis`` ``(K, [B,] p, n)``, ``ys`` ``(K, [B,] p)``."""
    P = as_float_array(phis, "phis")
    Y = as_float_array(ys, "ys")
    n, B = est.n, est.batch_size
    if B is None:
        if P.ndim == 2:
            P = P[:, None, :]
        if Y.ndim == 1:
            Y = Y[:, None]
        check_ndim_shape(P, "phis", (None, None, n), "regressors (K, p, n) or (K, n)")
        K, p = P.shape[0], P.shape[1]
        check_ndim_shape(Y, "ys", (K, p), "measurements (K, p) or (K,) matching phis")
    else:
        if P.ndim == 3:
            P = P[:, :, None, :]
        if Y.ndim == 2:
            Y = Y[:, :, None]
        check_ndim_shape(P, "phis", (None, B, None, n), "regressors (K, B, p, n) or (K, B, n)")
        K, p = P.shape[0], P.shape[2]
        check_ndim_shape(Y, "ys", (K, B, p), "measurements (K, B, p) or (K, B) matching phis")
    if p < 1:
        raise ShapeError("phis", "at least one row per regressor (p >= 1)", f"shape {P.shape}")
    if p > 1 and not est.multi_output:
        raise ShapeError("phis", f"p = 1: {type(est).__name__} is a single-output algorithm", f"p = {p}")
    check_finite(P, "phis")
    check_finite(Y, "ys")
    return P, Y


def _merge(bad: np.ndarray, old: Any, new: Any, batch: int) -> Any:
    """Per-trajectory select: take ``old`` where ``bad`` for every array with a leading batch axis."""
    if isinstance(new, dict):
        # A key first created by this step (e.g. SGD's measurement history) has nothing to roll back to.
        return {key: _merge(bad, old[key], new[key], batch) if key in old else new[key] for key in new}
    if isinstance(new, tuple):
        return tuple(_merge(bad, o, v, batch) for o, v in zip(old, new))
    if isinstance(new, np.ndarray) and new.ndim >= 1 and new.shape[0] == batch:
        m = bad.reshape((batch,) + (1,) * (new.ndim - 1))
        old = np.asarray(old)
        if old.shape != new.shape and old.ndim == new.ndim and all(o <= s for o, s in zip(old.shape, new.shape)):
            # a buffer that grows as the run goes (SGD with a callable window): zero-pad the old one
            old = np.pad(old, [(0, s - o) for o, s in zip(old.shape, new.shape)])
        return np.where(m, old, new)
    return new


def run(
    est: Estimator,
    phis: Any,
    ys: Any,
    *,
    record_P: bool = True,
    on_divergence: Literal["raise", "flag"] = "raise",
) -> Trajectory:
    """Feed a data set to an estimator, one measurement per update, and record the trajectory.

    Parameters
    ----------
    est : Estimator
        Any estimator of this package; it is advanced in place (its ``k`` grows by the steps run).
    phis : array_like
        Regressors ``phi_k``: ``(K, p, n)`` or ``(K, n)`` for p = 1; ``(K, B, p, n)`` or
        ``(K, B, n)`` for a batch.
    ys : array_like
        Measurements ``y_k``: ``(K, p)`` or ``(K,)``; ``(K, B, p)`` or ``(K, B)`` for a batch.
    record_P : bool
        Record ``P_k`` at every step (memory ``K * B * n^2`` floats).
    on_divergence : {"raise", "flag"}
        ``"raise"``: raise :class:`~estimators.errors.DivergenceError` (with the partial trajectory
        attached as ``.trajectory``), the estimator left at the last good step.  ``"flag"``: for
        one trajectory stop and record ``diverged_at``; for a batch freeze each diverged
        trajectory at its last good state, fill its later entries with NaN and go on with the rest.

    Returns
    -------
    Trajectory

    Notes
    -----
    The data are validated once.  For CRF, constant-rate VRF, MRLS with constant ``eps`` and
    ``eta``, and EFRA (``form="outer"``), with p = 1, a fused kernel runs the steps
    (:mod:`estimators._fast`); its output is then checked (finite, Cholesky of every
    recorded ``P_k``, or periodically for a batch not recording ``P``) and on any failure the run
    is replayed with the checked update, so divergence is reported at the exact step either way.
    The same holds for a ``P_k`` whose smallest eigenvalue underflowed (below the smallest normal
    number), which the checked update reports as a divergence.
    """
    if on_divergence not in ("raise", "flag"):
        raise InputError("on_divergence", '"raise" or "flag"', repr(on_divergence))
    P_data, Y = _as_data(est, phis, ys)
    K = P_data.shape[0]
    p = P_data.shape[-2]
    coef = getattr(est, "_fast_coef", lambda: None)() if p == 1 and K > 0 else None
    if coef is not None:
        out = _run_fast(est, P_data, Y, coef, record_P)
        if out is not None:
            return out
    return _run_checked(est, P_data, Y, record_P, on_divergence)


def _extras_after(est: Estimator, thetas: np.ndarray, P_data: np.ndarray, Y: np.ndarray) -> dict[str, np.ndarray]:
    e = Y - (P_data @ thetas[:-1][..., None])[..., 0]
    extras = {"residual": e}
    extras.update(est._fast_extras(e.shape[0]))
    return extras


def _run_fast(est: Estimator, P_data: np.ndarray, Y: np.ndarray, coef: Any, record_P: bool) -> Trajectory | None:
    st = est._state
    K = P_data.shape[0]
    k0 = est.k
    if est.batch_size is None:
        kernel = _fast.run_single if len(coef) == 5 else _fast.run_single_bounded
        th, Ps = kernel(st["theta"], st["P"], P_data[:, 0, :], Y[:, 0], coef)
        if th.shape[0] != K + 1:
            return None
        if not (np.all(np.isfinite(Ps)) and np.all(np.isfinite(th))):
            return None
        try:
            L = np.linalg.cholesky(Ps[1:])
        except np.linalg.LinAlgError:
            return None
        if np.any(underflowed(Ps[1:], L)):  # a P_k whose smallest eigenvalue underflowed
            return None
        thf, Pf = th[-1].copy(), Ps[-1].copy()
    else:
        th, Ps, thf, Pf, ok = _fast.run_batch(
            st["theta"], st["P"], P_data[:, :, 0, :], Y[:, :, 0], coef, record_P=record_P
        )
        if not ok:
            return None
    extras = _extras_after(est, th, P_data, Y)
    new = dict(st)
    new["theta"], new["P"] = thf, Pf
    est._state = new
    est._k = k0 + K
    return Trajectory(theta=th, P=Ps if record_P else None, extras=extras, k0=k0)


def _run_checked(est: Estimator, P_data: np.ndarray, Y: np.ndarray, record_P: bool, on_divergence: str) -> Trajectory:
    K = P_data.shape[0]
    B = est.batch_size
    k0 = est.k
    has_P = est.has_P
    theta0 = est._state["theta"]
    thetas = np.empty((K + 1,) + theta0.shape)
    thetas[0] = theta0
    Ps = np.empty((K + 1,) + est._state["P"].shape) if (has_P and record_P) else None
    if Ps is not None:
        Ps[0] = est._state["P"]
    extras: dict[str, np.ndarray] = {}
    frozen = np.zeros(B, dtype=bool) if B is not None else None
    diverged_at: Any = None if B is None else np.full(B, -1, dtype=int)
    state: State = est._state
    steps = K
    for j in range(K):
        k = k0 + j
        try:
            with np.errstate(all="ignore"):
                new, ex = est._step(state, P_data[j], Y[j], k)
            reason, bad = est._diverged(new)
        except np.linalg.LinAlgError:
            new, ex = state, {}
            reason, bad = "singular innovation matrix", np.ones(B, dtype=bool) if B is not None else True
        if reason is not None:
            if B is not None and frozen is not None:
                bad = np.asarray(bad, dtype=bool) & ~frozen
            if on_divergence == "raise" or B is None:
                if B is None and on_divergence == "flag":
                    diverged_at = k
                    steps = j
                    break
                idx = None if B is None else tuple(int(i) for i in np.flatnonzero(bad))
                err = DivergenceError(k, reason, idx)
                est._state = state
                est._k = k
                err.trajectory = _finish(thetas, Ps, extras, j, k0, diverged_at)
                raise err
        if B is not None and frozen is not None:
            newly = np.asarray(bad, dtype=bool) if reason is not None else np.zeros(B, dtype=bool)
            diverged_at[newly & ~frozen] = k
            frozen = frozen | newly
            if np.any(frozen):
                new = _merge(frozen, state, new, B)
                ex = {key: _blank(frozen, v, B) for key, v in ex.items()}
        state = new
        for key, v in ex.items():
            v = np.asarray(v, dtype=float)
            if key not in extras:
                extras[key] = np.full((K,) + v.shape, np.nan)
            extras[key][j] = v
        thetas[j + 1] = state["theta"]
        if Ps is not None:
            Ps[j + 1] = state["P"]
        if B is not None and frozen is not None and np.any(frozen):
            thetas[j + 1][frozen] = np.nan
            if Ps is not None:
                Ps[j + 1][frozen] = np.nan
    est._state = state
    est._k = k0 + steps
    return _finish(thetas, Ps, extras, steps, k0, diverged_at)


def _blank(frozen: np.ndarray, v: Any, batch: int) -> Any:
    """NaN the entries of frozen trajectories in a per-step extra with a leading batch axis."""
    if np.ndim(v) >= 1 and np.shape(v)[0] == batch:
        return np.where(frozen.reshape((batch,) + (1,) * (np.ndim(v) - 1)), np.nan, v)
    return v


def _finish(thetas, Ps, extras, steps, k0, diverged_at) -> Trajectory:
    return Trajectory(
        theta=thetas[: steps + 1],
        P=None if Ps is None else Ps[: steps + 1],
        extras={key: v[:steps] for key, v in extras.items()},
        k0=k0,
        diverged_at=diverged_at,
    )

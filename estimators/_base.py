"""The estimator protocol and the machinery every estimator shares.

Protocol (what :mod:`oracles` checks other people's code against)
-----------------------------------------------------------------
An estimator is constructed with thesis-named keyword parameters, holds ``theta`` of shape
``(n,)`` and ``P`` of shape ``(n, n)`` (SGD holds ``theta`` only), and consumes one measurement
per call of ``update(phi, y)`` with ``phi`` of shape ``(p, n)`` and ``y`` of shape ``(p,)``.
A leading batch axis runs ``B`` independent trajectories in one object: ``theta0`` ``(B, n)``,
``P0`` ``(B, n, n)``, ``update`` with ``phi`` ``(B, p, n)`` and ``y`` ``(B, p)``.

Conventions
-----------
Indices follow chapter 4: the estimator starts at ``theta_0, P_0``; the update with the k-th
measurement ``(phi_k, y_k)`` produces ``theta_{k+1}, P_{k+1}``.  Chapter 3 writes the same
recursion with ``phi(k)`` producing ``theta_k`` for ``k >= 1``; the examples are simulated with
the chapter-4 indexing.

Updates are transactional: the new state is computed aside, checked (finite ``theta`` and ``P``,
``P`` positive definite by a Cholesky factorisation, its smallest eigenvalue a normal number) and
only then committed.  A rejected update (bad input or divergence) leaves the state as it was.

CRF and VRF with p = 1 run a faster online update (:mod:`estimators._online`) that certifies
the same properties of every new state from bounds carried along, in O(n) scalar operations,
and falls back to these checks (and to this checked update for every error) when the
certificate is inconclusive.

:func:`run` feeds a whole data set, through the fused kernels of :mod:`estimators._rank_one` when
an estimator's update is the p = 1 rank-one update with constant coefficients
(:meth:`Estimator._fused_coefficients`), and checks their output.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, ClassVar, Literal

import numpy as np

from ._gain import remaining_fraction, svd_update, weighted_sum
from ._rank_one import RankOne, run_batch, run_single
from ._validation import (
    as_float_array,
    check_finite,
    check_ndim_shape,
    definiteness,
    symmetric_positive_definite,
    underflowed,
)
from .errors import DivergenceError, InputError, ShapeError
from .trajectory import Trajectory

__all__ = ["Estimator", "Schedule", "run"]

State = dict[str, Any]


def _readonly(a: np.ndarray) -> np.ndarray:
    v = a.view()
    v.flags.writeable = False
    return v


class Schedule:
    """Explicit per-step values of a parameter: ``values[k]`` is used by the k-th update.

    Parameters
    ----------
    values : array_like or callable
        Either an array whose first axis is the step ``k`` (shape ``(K,) + value_shape`` or, for a
        batch, ``(K, B) + value_shape``), or a callable ``k -> value``.

    Examples
    --------
    >>> import numpy as np
    >>> from estimators import VRF, Schedule
    >>> est = VRF(np.zeros(2), np.eye(2), beta=Schedule([1.0, 1.5, 2.0]))
    """

    def __init__(self, values: Any):
        self.values = values

    def __repr__(self) -> str:
        v = self.values
        return f"Schedule({'callable' if callable(v) else np.shape(v)})"


class Parameter:
    """A parameter resolved per step: constant, :class:`Schedule`, plain sequence or callable.

    Resolution rules (documented on every estimator):

    * a number (or, for a batch, an array of shape ``(B,) + value_shape``) is a constant;
    * a :class:`Schedule`, a callable ``k -> value``, or (single trajectory only) an array with one
      more axis than a value is a sequence indexed by ``k``.
    """

    def __init__(
        self,
        value: Any,
        name: str,
        batch: int | None,
        value_shape: tuple[int, ...] = (),
        check: Callable[[np.ndarray, str], None] | None = None,
    ):
        self.name = name
        self.batch = batch
        self.value_shape = value_shape
        self._check = check
        self._const: np.ndarray | None = None
        self._seq: np.ndarray | None = None
        self._fun: Callable[[int], Any] | None = None
        vdim = len(value_shape)
        if isinstance(value, Schedule):
            value = value.values
            if callable(value):
                self._fun = value
            else:
                self._seq = self._as_sequence(value)
        elif callable(value) and not isinstance(value, np.ndarray):
            self._fun = value
        else:
            a = as_float_array(value, name)
            if a.ndim == vdim:
                self._const = self._checked(a, name)
            elif batch is not None and a.shape == (batch,) + value_shape:
                self._const = self._checked(a, name)
            elif batch is None and a.ndim == vdim + 1:
                self._seq = self._as_sequence(a)
            else:
                shape = ("(B,) + " if batch is not None else "") + str(value_shape)
                raise ShapeError(
                    name,
                    f"a constant of shape {shape} or a Schedule of per-step values",
                    f"shape {a.shape}",
                )

    @property
    def is_constant(self) -> bool:
        return self._const is not None

    @property
    def constant(self) -> np.ndarray:
        assert self._const is not None
        return self._const

    def _checked(self, a: np.ndarray, name: str) -> np.ndarray:
        check_finite(a, name)
        if self._check is not None:
            self._check(a, name)
        return a

    def _as_sequence(self, values: Any) -> np.ndarray:
        a = as_float_array(values, self.name)
        vdim = len(self.value_shape)
        ok_single = a.ndim == vdim + 1 and a.shape[1:] == self.value_shape
        ok_batch = self.batch is not None and a.ndim == vdim + 2 and a.shape[1:] == (self.batch,) + self.value_shape
        if not (ok_single or ok_batch):
            raise ShapeError(self.name, f"per-step values of shape (K,) + {self.value_shape}", f"shape {a.shape}")
        check_finite(a, self.name)
        if self._check is not None:
            self._check(a, self.name)
        return a

    def at(self, k: int) -> np.ndarray:
        """Value used by the k-th update (validated; error names ``<name>_k``)."""
        if self._const is not None:
            return self._const
        if self._seq is not None:
            if k >= self._seq.shape[0]:
                raise InputError(
                    self.name,
                    f"a value for step k={k}",
                    f"a sequence of {self._seq.shape[0]} values",
                )
            return self._seq[k]
        assert self._fun is not None
        v = as_float_array(self._fun(k), f"{self.name}_k")
        shape_ok = v.shape == self.value_shape or (
            self.batch is not None and v.shape == (self.batch,) + self.value_shape
        )
        if not shape_ok:
            raise ShapeError(f"{self.name}_k", f"a value of shape {self.value_shape}", f"shape {v.shape} at k={k}")
        return self._checked(v, f"{self.name}_k")


def batch_scalar(v: np.ndarray, batch: int | None) -> np.ndarray:
    """Reshape a scalar-or-(B,) parameter so it broadcasts against ``(B, ...)`` arrays: ``(B, 1, 1)``."""
    v = np.asarray(v, dtype=float)
    if batch is None or v.ndim == 0:
        return v
    return v.reshape((batch, 1, 1))


class Estimator:
    """Base class of the estimators: shapes, batch axis, validation and transactional updates.

    Subclasses implement :meth:`_step` as a pure function of the state, written once with
    leading-axis broadcasting so the same code runs one trajectory or a batch.
    """

    #: Whether the estimator propagates a covariance ``P``.
    has_P: ClassVar[bool] = True
    #: Whether the estimator accepts p >= 2 outputs per measurement.
    multi_output: ClassVar[bool] = True
    #: The fast online update (:mod:`estimators._online`), for the estimators that have one.
    _online: Any = None

    def __init__(self, theta0: Any, P0: Any = None):
        theta = as_float_array(theta0, "theta0")
        if theta.ndim not in (1, 2) or theta.shape[-1] < 1:
            raise ShapeError("theta0", "shape (n,) or, for a batch of B trajectories, (B, n)", f"shape {theta.shape}")
        check_finite(theta, "theta0")
        self._batch: int | None = None if theta.ndim == 1 else int(theta.shape[0])
        if self._batch is not None and self._batch < 1:
            raise ShapeError("theta0", "at least one trajectory in the batch", f"shape {theta.shape}")
        self._n = int(theta.shape[-1])
        state: State = {"theta": theta.copy()}
        if self.has_P:
            if P0 is None:
                raise InputError("P0", "a positive-definite matrix", "None")
            P = as_float_array(P0, "P0")
            n = self._n
            expected = (n, n) if self._batch is None else (self._batch, n, n)
            check_ndim_shape(P, "P0", expected, "a matrix matching theta0")
            state["P"] = symmetric_positive_definite(P, "P0")
        self._state = state
        self._k = 0

    # -- protocol -------------------------------------------------------------------------
    @property
    def theta(self) -> np.ndarray:
        """Current estimate ``theta_k``, shape ``(n,)`` or ``(B, n)`` (read-only view)."""
        return _readonly(self._state["theta"])

    @property
    def P(self) -> np.ndarray:
        """Current covariance ``P_k``, shape ``(n, n)`` or ``(B, n, n)`` (read-only view)."""
        if not self.has_P:
            raise AttributeError(f"{type(self).__name__} has no covariance P")
        return _readonly(self._state["P"])

    @property
    def k(self) -> int:
        """Number of measurements consumed so far (the index of the next update)."""
        return self._k

    @property
    def n(self) -> int:
        return self._n

    @property
    def batch_size(self) -> int | None:
        """``B`` for a batch of trajectories, ``None`` for a single trajectory."""
        return self._batch

    def update(self, phi: Any, y: Any) -> dict[str, np.ndarray]:
        """Consume one measurement ``(phi_k, y_k)``; return this step's extras.

        Parameters
        ----------
        phi : array_like
            Regressor ``phi_k`` of shape ``(p, n)`` (or ``(n,)`` for p = 1); ``(B, p, n)`` for a batch.
        y : array_like
            Measurement ``y_k`` of shape ``(p,)`` (or a scalar for p = 1); ``(B, p)`` for a batch.

        Returns
        -------
        dict
            Per-step extras, at least ``"residual"`` (the a-priori residual ``y_k - phi_k theta_k``)
            and algorithm-specific ones such as ``"beta"`` or ``"B"``.

        Raises
        ------
        ShapeError, NonFiniteError, NotRealError
            Bad ``phi`` or ``y``; the state is unchanged.
        DivergenceError
            The update produced non-finite numbers, a ``P`` that is not positive definite or whose
            smallest eigenvalue underflowed (below the smallest normal number); the state is
            unchanged.

        Notes
        -----
        For CRF and VRF with p = 1 the update runs the online path of :mod:`estimators._online`:
        each new state is certified finite, positive definite (its Cholesky factorisation would
        succeed) and free of underflow from bounds carried along; a state it cannot certify is
        tested as here, and every error is raised by this checked update.
        """
        online = self._online
        if online is not None:
            out = online.step(self._state, self._k, phi, y, self._online_coefficients, self._checked_entries)
            if out is not None:
                self._state, extras = out
                self._k += 1
                return extras
        return self._update_checked(phi, y)

    def _update_checked(self, phi: Any, y: Any) -> dict[str, np.ndarray]:
        """The checked update: validate, compute aside with :meth:`_step`, test, commit."""
        phi_a, y_a = self._measurement(phi, y)
        try:
            with np.errstate(all="ignore"):
                new, extras = self._step(self._state, phi_a, y_a, self._k)
        except np.linalg.LinAlgError as exc:
            raise DivergenceError(self._k, f"linear algebra failed in the update ({exc})", None) from None
        reason, bad = self._diverged(new)
        if reason is not None:
            idx = None if self._batch is None else tuple(int(i) for i in np.flatnonzero(bad))
            raise DivergenceError(self._k, reason, idx)
        self._state = new
        self._k += 1
        return extras

    # -- machinery ------------------------------------------------------------------------
    def _measurement(self, phi: Any, y: Any) -> tuple[np.ndarray, np.ndarray]:
        """Validate one measurement and return ``phi`` ``([B,] p, n)`` and ``y`` ``([B,] p)``."""
        phi_a = as_float_array(phi, "phi")
        y_a = as_float_array(y, "y")
        n = self._n
        if self._batch is None:
            if phi_a.ndim == 1:
                phi_a = phi_a[None, :]
            if y_a.ndim == 0:
                y_a = y_a[None]
            check_ndim_shape(phi_a, "phi", (None, n), "a regressor (p, n)")
            p = phi_a.shape[0]
            check_ndim_shape(y_a, "y", (p,), "a measurement matching phi")
        else:
            B = self._batch
            check_ndim_shape(phi_a, "phi", (B, None, n), "a batch of regressors (B, p, n)")
            p = phi_a.shape[1]
            check_ndim_shape(y_a, "y", (B, p), "a batch of measurements (B, p)")
        if p < 1:
            raise ShapeError("phi", "at least one row (p >= 1)", f"shape {phi_a.shape}")
        if p > 1 and not self.multi_output:
            raise ShapeError(
                "phi", f"a single row (p = 1): {type(self).__name__} is a single-output algorithm", f"p = {p}"
            )
        check_finite(phi_a, "phi")
        check_finite(y_a, "y")
        return phi_a, y_a

    def _step(self, state: State, phi: np.ndarray, y: np.ndarray, k: int) -> tuple[State, dict[str, np.ndarray]]:
        """Return the state after the k-th measurement and this step's extras (no side effects)."""
        raise NotImplementedError

    def _diverged(self, new: State) -> tuple[str | None, np.ndarray | bool]:
        """Divergence test on a candidate state: reason (or ``None``) and the per-trajectory mask."""
        theta = new["theta"]
        bad = ~np.all(np.isfinite(theta), axis=-1)
        if np.any(bad):
            return "non-finite theta", bad
        if self.has_P:
            P = new["P"]
            bad = ~np.all(np.isfinite(P), axis=(-2, -1))
            if np.any(bad):
                return "non-finite P", bad
            bad, under = definiteness(P)
            if np.any(bad):
                return "P not positive definite", bad
            if np.any(under):
                return "P underflow (smallest eigenvalue below the smallest normal number)", under
        return None, bad

    # -- the p = 1 rank-one update (estimators._rank_one) ------------------------------------------
    def _fused_coefficients(self) -> RankOne | None:
        """Constant coefficients of the fused p = 1 kernels of :func:`run`, or ``None`` when the
        update is not the rank-one update with constant coefficients."""
        return None

    def _fused_extras(self, steps: int) -> dict[str, np.ndarray]:
        """Per-step extras other than the residual for a run of the fused kernel (constant ones)."""
        return {}

    def _online_coefficients(self, state: State, k: int, e: np.ndarray) -> tuple[RankOne | None, Any, Any]:
        """``(coefficients, beta extra, law state)`` of the k-th online step (:mod:`estimators._online`)
        from the residual ``e``; coefficients ``None`` hand the step to the checked update."""
        return None, None, None

    def _step_entries(
        self, idx: np.ndarray, theta: np.ndarray, P: np.ndarray, phi: np.ndarray, y: np.ndarray, coef: RankOne
    ) -> State:
        """:meth:`_step`'s arithmetic for the batch entries ``idx`` with the step's coefficients
        (with ``"residual"``); the online path's fallback for the entries it does not certify."""
        raise NotImplementedError

    def _checked_entries(
        self, idx: np.ndarray, theta: np.ndarray, P: np.ndarray, phi: np.ndarray, y: np.ndarray, coef: RankOne
    ) -> State | None:
        """:meth:`_step_entries` and the divergence test on them: the new entries, or ``None`` if one
        diverged (the online path then hands the step to the checked update, which raises)."""
        sub = self._step_entries(idx, theta, P, phi, y, coef)
        reason, _ = self._diverged(sub)
        return None if reason is not None else sub

    def __repr__(self) -> str:
        b = "" if self._batch is None else f", batch={self._batch}"
        return f"{type(self).__name__}(n={self._n}{b}, k={self._k})"


def online_eligible(cls: type, own_step: Callable[..., Any]) -> bool:
    """Whether ``cls`` keeps the update machinery the online path replaces.

    A subclass that overrides ``_step`` (here ``own_step`` is the defining class's), the divergence
    test, the validation or the checked update itself runs the checked update, so that what it
    changes takes effect.
    """
    return (
        getattr(cls, "_step", None) is own_step
        and getattr(cls, "_diverged", None) is Estimator._diverged
        and getattr(cls, "_measurement", None) is Estimator._measurement
        and getattr(cls, "_update_checked", None) is Estimator._update_checked
    )


def sym(M: np.ndarray) -> np.ndarray:
    """Exactly symmetric part ``(M + M^T) / 2`` of a (stack of) square matrices.

    Floating-point addition is commutative, so the result is symmetric to the last bit.
    """
    return 0.5 * (M + np.swapaxes(M, -1, -2))


def gain_update(L: np.ndarray, phi: np.ndarray, e: np.ndarray, C: np.ndarray | float) -> tuple[np.ndarray, np.ndarray]:
    """The shared RLS measurement update in covariance form.

    With ``S = C + phi L phi^T`` (``C`` a scalar, a ``(B, 1, 1)`` array, or ``(..., p, p)``),
    return ``(L phi^T S^{-1} e, L - L phi^T S^{-1} phi L)``.

    * p = 1: the correction is the outer product of ``L phi^T`` with itself divided by the scalar
      ``S``, exactly symmetric in floating point.
    * p >= 2, scalar ``C``: evaluated through the SVD of ``phi L^{1/2}``
      (:func:`estimators._gain.svd_update`), which never inverts ``S`` -- ``S`` is positive
      definite but can be singular in float64 for repeated huge rows -- and yields a positive
      definite, exactly symmetric result.
    * p >= 2, matrix ``C``: ``S`` is solved directly and the result symmetrised with :func:`sym`.

    ``L`` and ``phi`` are made contiguous first: numpy's matrix products take different kernels
    (with different roundings) for strided operands, and the result must depend on the values
    alone -- the online update of a batch recomputes some entries with this function and relies on
    getting the checked update's numbers.
    """
    L = np.ascontiguousarray(L)
    phi = np.ascontiguousarray(phi)
    p = phi.shape[-2]
    C = np.asarray(C, dtype=float)
    if p > 1 and not (C.ndim >= 2 and C.shape[-2:] == (p, p)):
        c = C.reshape(C.shape[:-2] + (1,)) if C.ndim >= 2 else C
        dtheta, CW, s_n = svd_update(L, phi, e, c)
        return dtheta, weighted_sum(CW, remaining_fraction(s_n, c))
    LphiT = L @ np.swapaxes(phi, -1, -2)  # (..., n, p)
    S = phi @ LphiT + C  # (..., p, p)
    if p == 1:
        dtheta = LphiT[..., 0] * (e / S[..., 0])
        Pn = L - (LphiT @ np.swapaxes(LphiT, -1, -2)) / S
        return dtheta, Pn
    S = sym(S)
    rhs = np.concatenate([np.swapaxes(LphiT, -1, -2), e[..., :, None]], axis=-1)  # (..., p, n+1)
    X = np.linalg.solve(S, rhs)
    dtheta = (LphiT @ X[..., -1][..., None])[..., 0]  # L phi^T S^{-1} e
    Pn = sym(L - LphiT @ X[..., :-1])  # L - L phi^T S^{-1} phi L
    return dtheta, Pn


def residual(phi: np.ndarray, y: np.ndarray, theta: np.ndarray) -> np.ndarray:
    """A-priori residual ``y_k - phi_k theta_k``, shape ``(..., p)`` (layout-independent, see :func:`gain_update`)."""
    return y - (np.ascontiguousarray(phi) @ np.ascontiguousarray(theta)[..., None])[..., 0]


# -- runs over a whole data set ---------------------------------------------------------------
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
    (:mod:`estimators._rank_one`); its output is then checked (finite, Cholesky of every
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
    coef = est._fused_coefficients() if p == 1 and K > 0 else None
    if coef is not None:
        out = _run_fused(est, P_data, Y, coef, record_P)
        if out is not None:
            return out
    return _run_checked(est, P_data, Y, record_P, on_divergence)


def _extras_after(est: Estimator, thetas: np.ndarray, P_data: np.ndarray, Y: np.ndarray) -> dict[str, np.ndarray]:
    e = Y - (P_data @ thetas[:-1][..., None])[..., 0]
    extras = {"residual": e}
    extras.update(est._fused_extras(e.shape[0]))
    return extras


def _run_fused(est: Estimator, P_data: np.ndarray, Y: np.ndarray, coef: RankOne, record_P: bool) -> Trajectory | None:
    st = est._state
    K = P_data.shape[0]
    k0 = est.k
    if est.batch_size is None:
        Ps: np.ndarray | None
        th, Ps = run_single(st["theta"], st["P"], P_data[:, 0, :], Y[:, 0], coef)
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
        th, Ps, thf, Pf, ok = run_batch(st["theta"], st["P"], P_data[:, :, 0, :], Y[:, :, 0], coef, record_P=record_P)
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

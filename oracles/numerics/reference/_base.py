"""Machinery shared by the reference estimators: input conversion, per-step parameters, the base class.

A reference estimator holds its state as backend-native matrices (``theta`` an ``(n, 1)`` column,
``P`` ``(n, n)``) and computes each update with the backend's arithmetic only, so the same code
gives mpmath numbers, certified Arb balls or exact rationals.  Inputs are converted *exactly*
(floats by their binary value, decimal and rational strings by :func:`oracles.numerics.backends.parse_exact`),
and bad input raises the typed errors of :mod:`estimators.errors` naming the argument, as the fast
estimators do.  A rejected update leaves the state as it was.

The reference runs one trajectory (no batch axis); a checker loops over a batch.
"""

from __future__ import annotations

from collections.abc import Callable
from fractions import Fraction
from typing import Any, ClassVar

import flint
import numpy as np

from estimators._base import Schedule
from estimators.errors import (
    InputError,
    NonFiniteError,
    NotPositiveDefiniteError,
    ParameterRangeError,
    ShapeError,
)
from oracles.numerics.backends import Backend, is_native, resolve

__all__ = ["Reference", "StepParam", "as_entries", "to_matrix", "to_vector", "to_scalar", "spd"]

#: Relative asymmetry accepted (and removed exactly) in a user's covariance, as in the fast estimators.
SYMMETRY_TOL = Fraction(1, 10**10)

State = dict[str, Any]


def _native_entries(x: Any) -> np.ndarray:
    if isinstance(x, flint.arb_mat | flint.fmpq_mat):
        rows = x.tolist()
    else:
        rows = [[x[i, j] for j in range(x.cols)] for i in range(x.rows)]
    a = np.empty((len(rows), len(rows[0]) if rows else 0), dtype=object)
    for i, r in enumerate(rows):
        for j, v in enumerate(r):
            a[i, j] = v
    return a


def as_entries(x: Any, name: str) -> np.ndarray:
    """An object array of the entries of ``x`` (numbers, strings, backend numbers), shape kept."""
    if is_native(x):
        return _native_entries(x)
    if isinstance(x, np.ndarray) and x.dtype.kind in "fiu":
        if x.dtype.kind == "f" and not np.all(np.isfinite(x)):
            bad = tuple(int(i) for i in np.argwhere(~np.isfinite(x))[0])
            raise NonFiniteError(name, "finite numbers", f"{x[bad]} at index {bad}")
        return x.astype(object)
    try:
        a = np.empty(np.shape(np.asarray(x, dtype=object)), dtype=object)
        a[...] = np.asarray(x, dtype=object)
    except (TypeError, ValueError) as exc:
        raise ShapeError(name, "an array of numbers", type(x).__name__, detail=str(exc)) from None
    return a


def _num(b: Backend, v: Any, name: str, where: Any = None) -> Any:
    at = "" if where is None or where == () else f" at index {where}"
    if isinstance(v, float | np.floating) and not np.isfinite(v):
        raise NonFiniteError(name, "finite numbers", f"{v!r}{at}")
    try:
        return b.num(v)
    except ValueError as exc:
        if "finite" in str(exc):
            raise NonFiniteError(name, "finite numbers", f"{v!r}{at}") from None
        raise InputError(
            name, "numbers (int, float, Fraction, decimal or rational string)", f"{v!r}{at}", detail=str(exc)
        ) from None


def to_matrix(b: Backend, x: Any, name: str, shape: tuple[int | None, int | None] | None = None) -> Any:
    """Backend matrix from a 2-D array-like, checked against ``shape`` (``None`` = any size)."""
    a = as_entries(x, name)
    if a.ndim != 2 or (shape is not None and any(e is not None and e != s for e, s in zip(shape, a.shape))):
        exp = (
            "a matrix"
            if shape is None
            else "a matrix of shape (" + ", ".join("?" if e is None else str(e) for e in shape) + ")"
        )
        raise ShapeError(name, exp, f"shape {a.shape}")
    rows = [[_num(b, a[i, j], name, (i, j)) for j in range(a.shape[1])] for i in range(a.shape[0])]
    return b.matrix(rows)


def to_vector(b: Backend, x: Any, name: str, n: int | None = None) -> Any:
    """Backend column ``(n, 1)`` from a 1-D array-like."""
    a = as_entries(x, name)
    if a.ndim == 2 and a.shape[1] == 1:
        a = a[:, 0]
    if a.ndim != 1 or (n is not None and a.shape[0] != n) or a.shape[0] < 1:
        raise ShapeError(name, f"a vector of shape ({'n' if n is None else n},)", f"shape {a.shape}")
    return b.matrix([[_num(b, a[i], name, (i,))] for i in range(a.shape[0])])


def to_scalar(b: Backend, x: Any, name: str) -> Any:
    """Backend number from a number or string."""
    a = as_entries(x, name)
    if a.ndim != 0:
        raise ShapeError(name, "a number", f"shape {a.shape}")
    return _num(b, a[()], name)


def spd(b: Backend, P: Any, name: str) -> Any:
    """Validate a symmetric positive-definite matrix; return its exactly symmetric part.

    The asymmetry ``max|P - P^T| / max|P|`` must be at most ``1e-10`` (as in the fast estimators);
    positive definiteness is decided by :meth:`Backend.is_positive_definite`.
    """
    n = b.shape(P)[0]
    scale = Fraction(0)
    asym = Fraction(0)
    for i in range(n):
        for j in range(n):
            scale = max(scale, abs(b.to_fraction(b.entry(P, i, j))))
            if j > i:
                asym = max(asym, abs(b.to_fraction(b.entry(P, i, j)) - b.to_fraction(b.entry(P, j, i))))
    if scale > 0 and asym / scale > SYMMETRY_TOL:
        raise NotPositiveDefiniteError(
            name,
            f"a symmetric matrix (relative asymmetry <= {float(SYMMETRY_TOL):g})",
            f"relative asymmetry {float(asym / scale):.3g}",
        )
    S = b.sym(P) if asym else P
    if not b.is_positive_definite(S):
        ev = np.linalg.eigvalsh(b.to_numpy(S))
        raise NotPositiveDefiniteError(name, "a positive-definite matrix", f"smallest eigenvalue about {ev.min():.6g}")
    return S


class StepParam:
    """A parameter resolved per step in a backend.

    Resolution rules (the same as :class:`estimators._base.Parameter`):

    * a number or string (``kind="scalar"``) or a 2-D array (``kind="matrix"``) is a constant;
    * a :class:`estimators.Schedule`, a callable ``k -> value`` or an array with one more axis is a
      sequence indexed by the step ``k``.

    Constants and sequences are converted (and checked) at construction, under the parameter's
    name; values of a callable at the update, under ``<name>_k``.
    """

    def __init__(
        self,
        value: Any,
        name: str,
        b: Backend,
        *,
        kind: str = "scalar",
        shape: tuple[int | None, ...] | None = None,
        check: Callable[[Backend, Any, str], None] | None = None,
    ):
        self.name, self.b, self.kind, self.shape, self._check = name, b, kind, shape, check
        self._const: Any = None
        self._seq: list[Any] | None = None
        self._fun: Callable[[int], Any] | None = None
        if isinstance(value, Schedule):
            value = value.values
            if callable(value):
                self._fun = value
            else:
                self._seq = self._sequence(value)
            return
        if callable(value) and not isinstance(value, np.ndarray) and not is_native(value):
            self._fun = value
            return
        vdim = 0 if kind == "scalar" else 2
        ndim = 2 if is_native(value) else np.ndim(np.asarray(value, dtype=object)) if not isinstance(value, str) else 0
        if ndim == vdim:
            self._const = self._convert(value, name)
        elif ndim == vdim + 1:
            self._seq = self._sequence(value)
        else:
            raise ShapeError(
                name,
                f"a {'number' if kind == 'scalar' else 'matrix'} or a Schedule of per-step values",
                f"{ndim} dimensions",
            )

    def _convert(self, v: Any, name: str) -> Any:
        if self.kind == "scalar":
            x = to_scalar(self.b, v, name)
        else:
            x = to_matrix(self.b, v, name, self.shape)  # type: ignore[arg-type]
        if self._check is not None:
            self._check(self.b, x, name)
        return x

    def _sequence(self, values: Any) -> list[Any]:
        if is_native(values):
            raise ShapeError(self.name, "a sequence of per-step values", "a single matrix")
        return [self._convert(v, self.name) for v in values]

    @property
    def is_constant(self) -> bool:
        return self._const is not None

    @property
    def constant(self) -> Any:
        return self._const

    def at(self, k: int) -> Any:
        """Value for the k-th update."""
        if self._const is not None:
            return self._const
        if self._seq is not None:
            if k >= len(self._seq):
                raise InputError(self.name, f"a value for step k={k}", f"a sequence of {len(self._seq)} values")
            return self._seq[k]
        assert self._fun is not None
        return self._convert(self._fun(k), f"{self.name}_k")


def positive(b: Backend, x: Any, name: str, what: str = "") -> None:
    """Check ``x > 0`` (decided in the backend) or raise :class:`ParameterRangeError`."""
    if not b.is_positive(x):
        raise ParameterRangeError(name, f"{what + ' ' if what else ''}in (0, inf)", b.decimal(x, 17))


def in_interval(
    b: Backend, x: Any, name: str, low: Any, high: Any, *, low_closed: bool, high_closed: bool, what: str = ""
) -> None:
    """Check ``x`` lies in an interval (decided in the backend) or raise :class:`ParameterRangeError`."""
    ok_low = (b.less_equal(b.num(low), x) if low_closed else b.less(b.num(low), x)) if low is not None else True
    ok_high = (b.less_equal(x, b.num(high)) if high_closed else b.less(x, b.num(high))) if high is not None else True
    if not (ok_low and ok_high):
        lo = "-inf" if low is None else str(low)
        hi = "inf" if high is None else str(high)
        interval = ("[" if low_closed else "(") + f"{lo}, {hi}" + ("]" if high_closed else ")")
        raise ParameterRangeError(name, f"{what + ' ' if what else ''}in {interval}", b.decimal(x, 17))


class Reference:
    """Base class of the reference estimators (one trajectory, any backend).

    Attributes
    ----------
    backend : Backend
        The number system.
    k : int
        Number of measurements consumed (chapter-4 indexing: the state is ``theta_k, P_k``).
    n : int
        Number of parameters.
    """

    has_P: ClassVar[bool] = True
    multi_output: ClassVar[bool] = True

    def __init__(self, theta0: Any, P0: Any = None, *, backend: str | Backend = "arb", digits: int | None = 50):
        self.backend = resolve(backend, digits)
        b = self.backend
        with b.scope():
            theta = to_vector(b, theta0, "theta0")
            self._n = b.shape(theta)[0]
            state: State = {"theta": theta}
            if self.has_P:
                if P0 is None:
                    raise InputError("P0", "a positive-definite matrix", "None")
                state["P"] = spd(b, to_matrix(b, P0, "P0", (self._n, self._n)), "P0")
        self._state = state
        self._k = 0

    # -- protocol -------------------------------------------------------------------------
    @property
    def k(self) -> int:
        return self._k

    @property
    def n(self) -> int:
        return self._n

    @property
    def theta(self) -> tuple[Any, ...]:
        """``theta_k`` as a tuple of ``n`` backend numbers."""
        return self.backend.vector(self._state["theta"])

    @property
    def P(self) -> tuple[tuple[Any, ...], ...]:
        """``P_k`` as a tuple of ``n`` tuples of backend numbers."""
        if not self.has_P:
            raise AttributeError(f"{type(self).__name__} has no covariance P")
        return tuple(tuple(r) for r in self.backend.rows(self._state["P"]))

    @property
    def theta_matrix(self) -> Any:
        """``theta_k`` as a backend-native ``(n, 1)`` matrix (do not modify)."""
        return self._state["theta"]

    @property
    def P_matrix(self) -> Any:
        """``P_k`` as a backend-native ``(n, n)`` matrix (do not modify)."""
        return self._state["P"]

    def theta_float(self) -> np.ndarray:
        """Float64 view of ``theta_k`` (ball midpoints), shape ``(n,)``."""
        return self.backend.to_numpy(self._state["theta"])[:, 0]

    def P_float(self) -> np.ndarray:
        """Float64 view of ``P_k``, shape ``(n, n)``."""
        return self.backend.to_numpy(self._state["P"])

    def theta_rad(self) -> np.ndarray:
        """Absolute radii of ``theta_k``'s balls (zeros outside Arb)."""
        return self.backend.rad_numpy(self._state["theta"])[:, 0]

    def P_rad(self) -> np.ndarray:
        """Absolute radii of ``P_k``'s balls (zeros outside Arb)."""
        return self.backend.rad_numpy(self._state["P"])

    def rel_radius(self) -> float:
        """Worst relative radius over ``theta_k`` and ``P_k`` (0 outside Arb)."""
        b = self.backend
        r = b.rel_radius(self._state["theta"])
        return max(r, b.rel_radius(self._state["P"])) if self.has_P else r

    def P_is_positive_definite(self) -> bool:
        """Whether ``P_k`` is positive definite, decided in the backend (may be undecidable)."""
        with self.backend.scope():
            return self.backend.is_positive_definite(self._state["P"])

    def update(self, phi: Any, y: Any) -> dict[str, Any]:
        """Consume one measurement ``(phi_k, y_k)`` (converted exactly); return this step's extras.

        Extras are backend numbers: ``"residual"`` (a tuple of ``p`` numbers, the a-priori residual
        ``y_k - phi_k theta_k``) and the algorithm's own (``"beta"``, ``"B"``, ``"mu"``, ...).

        Raises
        ------
        ShapeError, NonFiniteError, InputError
            Bad ``phi`` or ``y``.
        ParameterRangeError
            A per-step parameter out of range (e.g. ``beta_k <= 0``).
        UndecidableError, SingularError
            The precision of an Arb backend no longer decides a comparison or certifies a matrix
            nonsingular (:func:`oracles.numerics.reference.certify_run` retries at a higher precision).
        """
        with self.backend.scope():
            phi_m, y_m = self._measurement(phi, y)
            return self._advance(phi_m, y_m)

    def _advance(self, phi_m: Any, y_m: Any) -> dict[str, Any]:
        """One update from backend-native ``phi_k`` ``(p, n)`` and ``y_k`` ``(p, 1)`` (inside the scope)."""
        new, extras = self._step(self._state, phi_m, y_m, self._k)
        # No per-step finiteness test: a ball that lost every digit is still an enclosure, its
        # relative radius is reported as inf (so certification retries), and a covariance that lost
        # every digit makes the next innovation not certifiably nonzero (SingularError).
        self._state = new
        self._k += 1
        return extras

    def _measurement(self, phi: Any, y: Any) -> tuple[Any, Any]:
        b = self.backend
        n = self._n
        a = as_entries(phi, "phi")
        if a.ndim == 1:
            a = a[None, :]
        if a.ndim != 2 or a.shape[1] != n or a.shape[0] < 1:
            raise ShapeError("phi", f"a regressor of shape (p, {n})", f"shape {a.shape}")
        p = a.shape[0]
        if p > 1 and not self.multi_output:
            raise ShapeError(
                "phi", f"a single row (p = 1): {type(self).__name__} is a single-output algorithm", f"p = {p}"
            )
        ya = as_entries(y, "y")
        if ya.ndim == 0:
            ya = ya[None]
        if ya.ndim == 2 and ya.shape[1] == 1:
            ya = ya[:, 0]
        if ya.shape != (p,):
            raise ShapeError("y", f"a measurement of shape ({p},) matching phi", f"shape {ya.shape}")
        phi_m = to_matrix(b, a, "phi")
        y_m = b.matrix([[_num(b, ya[i], "y", (i,))] for i in range(p)])
        return phi_m, y_m

    def _step(self, state: State, phi: Any, y: Any, k: int) -> tuple[State, dict[str, Any]]:
        raise NotImplementedError

    def __repr__(self) -> str:
        return f"{type(self).__name__}(n={self._n}, k={self._k}, backend={self.backend!r})"


# -- shared algebra: the recursions are written once in oracles.numerics.recursions ----------------------

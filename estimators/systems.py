"""Systems and scenarios: ARX regressors (1.2)/(2.9), switched transfer functions, the thesis's examples.

ARX models and the regressor
----------------------------
A SISO system ``G(q) = (b_0 q^m + ... + b_m) / (q^na + a_1 q^(na-1) + ... + a_na)`` in the forward
shift ``q`` with relative degree ``d = na - m`` is the difference equation (2.7)

    y_k + a_1 y_{k-1} + ... + a_na y_{k-na} = b_0 u_{k-d} + ... + b_m u_{k-d-m},

i.e. the linear regressor form (2.9) ``y_k = phi_k theta`` with

    phi_k = [-y_{k-1} ... -y_{k-na}  u_{k-d} ... u_{k-d-m}],   theta = [a_1 ... a_na  b_0 ... b_m]^T.

(1.2) prints the regressor with ``u_k ... u_{k-m}``, i.e. ``d = 0``; every system of the thesis is
strictly proper (``d = 1``), so the known-zero coefficient of ``u_k`` is left out and ``n`` is the
number of coefficients of ``G`` (4 for the second-order systems of chapters 3, 4 and 6).
:class:`ARXStructure` holds ``(na, nb, d)``; ``delay=0`` gives (1.2) literally.

MIMO (2.1.2): with ``p`` outputs and ``m`` inputs, ``y_k = Theta x_k`` where
``x_k = [-y_{k-1}; ...; -y_{k-na}; u_{k-d}; ...; u_{k-d-nb+1}]`` (length ``q = na p + nb m``) and
``Theta = [A_1 ... A_na  B_0 ... B_{nb-1}]`` (``p x q``).  The thesis's identity
``A x = (I kron x^T) vec(A)`` holds when ``vec`` stacks the **rows** of ``A`` (it is the
column-stacking ``vec`` of ``A^T``); with the usual column-stacking ``vec`` the identity reads
``A x = (x^T kron I_p) vec(A)`` instead.  This module uses the row-stacking convention
throughout, :func:`vec` ``(Theta) = Theta.reshape(-1)`` (numpy's C order), so the regressor is
``phi_k = I_p kron x_k^T`` (``p x p q``) and ``y_k = phi_k vec(Theta)``.  (The identity prints
``I_n``; the identity matrix there is ``p x p``, the number of rows of ``A``.)

Before the first sample the system is at rest: ``y_j = u_j = 0`` for ``j < 0`` (the thesis does
not state its initial conditions).

Switching
---------
A switched system has coefficients ``theta_k`` that change at given steps: system ``i`` is active
from ``switch_at[i-1]`` (inclusive) to ``switch_at[i]`` (exclusive).  The switch acts on the
difference equation: ``y_k = phi_k theta_k`` with the coefficients active at step ``k``, the past
outputs carried over (the "ARX" reading of a time-varying transfer function ``G_k(q)``; a state-space
realisation switched at the same step would give different outputs right after the switch).  So the
regression ``y_k = phi_k theta_k`` holds exactly at every step, including across a switch.

Noise models (2.9) and (2.10), stated explicitly
------------------------------------------------
``NOISE_MODELS``:

* ``"sensor"`` -- the implementation model of section 2.1.2: the system runs noise free,
  ``y_k = phi(y)_k theta_k``, a sensor measures ``y~_k = y_k + nu_k`` (2.10), and the regressor is
  built from the **measured** outputs, ``phi_k = phi(y~)_k``, as an implementation must ("since only
  noisy output data is available in practice, the implementation ... will conform more closely to
  (2.9)").  Then ``y~_k - phi_k theta_k = nu_k + a_1 nu_{k-1} + ... + a_na nu_{k-na}``: coloured
  noise correlated with the regressor (errors in variables).
* ``"equation"`` -- the ARX model (2.9): ``y_k = phi_k theta_k + nu_k``, the noise drives the
  recursion and ``phi_k`` is built from these (noisy) outputs.
* ``"analysis"`` -- (2.10) as analysed: ``y~_k = y_k + nu_k`` with the regressor built from the
  noise-free outputs (a noiseless regressor, which no implementation can build; it is the model of
  the consistency results).

``nu_k`` is zero-mean Gaussian white noise with the scenario's standard deviation.  Without noise
the three models coincide.

Reconvergence
-------------
:func:`reconvergence` measures the number of steps an estimate needs to converge initially and to
reconverge after each parameter change, under an explicit :class:`ReconvergenceCriterion`
(relative-error threshold and hold length; see there).  The claims engine uses the same function.

Scenarios
---------
The thesis's examples, as seeded objects with their true parameters and estimator configurations,
are in :mod:`estimators.scenarios` (:data:`SCENARIOS`, :func:`scenario`, :class:`Scenario`,
:class:`ScenarioData`), which builds on this module.

This module depends on numpy alone.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ._validation import as_float_array, check_finite
from .errors import InputError, ParameterRangeError, ShapeError

__all__ = [
    "NOISE_MODELS",
    "vec",
    "unvec",
    "mimo_regressor",
    "ARXStructure",
    "arx_regressors",
    "TransferFunction",
    "common_structure",
    "switched_parameters",
    "simulate",
    "Simulation",
    "simulate_switched",
    "relative_error",
    "ReconvergenceCriterion",
    "Convergence",
    "reconvergence",
]

NOISE_MODELS: dict[str, str] = {
    "sensor": "measurement noise y~_k = y_k + nu_k (2.10), regressor built from the measured outputs y~",
    "equation": "equation noise y_k = phi_k theta_k + nu_k (2.9), regressor built from these outputs",
    "analysis": "measurement noise y~_k = y_k + nu_k (2.10), regressor built from the noise-free outputs",
}


# ---------------------------------------------------------------------------------------------
# Regressors
# ---------------------------------------------------------------------------------------------
def vec(Theta: Any) -> np.ndarray:
    """Row-stacking vectorisation: ``vec(Theta) = [row_1, ..., row_p]`` (``Theta.reshape(-1)``).

    With this convention ``Theta @ x == np.kron(np.eye(p), x) @ vec(Theta)`` (section 2.1.2).
    """
    T = as_float_array(Theta, "Theta")
    if T.ndim != 2:
        raise ShapeError("Theta", "a matrix (p, q)", f"shape {T.shape}")
    return T.reshape(-1).copy()


def unvec(theta: Any, p: int) -> np.ndarray:
    """Inverse of :func:`vec`: the ``p x q`` matrix whose rows are stacked in ``theta``."""
    t = as_float_array(theta, "theta")
    if t.ndim != 1 or p < 1 or t.shape[0] % p:
        raise ShapeError("theta", f"a vector whose length is a multiple of p = {p}", f"shape {t.shape}")
    return t.reshape(p, -1).copy()


def mimo_regressor(x: Any, p: int) -> np.ndarray:
    """``I_p kron x^T``: the ``(p, p q)`` regressor with ``Theta x = (I_p kron x^T) vec(Theta)``.

    ``x`` may carry leading axes (``(..., q)`` gives ``(..., p, p q)``).
    """
    xa = as_float_array(x, "x")
    q = xa.shape[-1]
    out = np.zeros(xa.shape[:-1] + (p, p * q))
    for i in range(p):
        out[..., i, i * q : (i + 1) * q] = xa
    return out


def _signal(a: Any, name: str, width: int) -> np.ndarray:
    s = as_float_array(a, name)
    if s.ndim == 1 and width == 1:
        s = s[:, None]
    if s.ndim != 2 or s.shape[1] != width:
        raise ShapeError(
            name, f"a signal of shape (K, {width})" + (" or (K,)" if width == 1 else ""), f"shape {s.shape}"
        )
    check_finite(s, name)
    return s


@dataclass(frozen=True)
class ARXStructure:
    """Orders of an ARX model: ``na`` output lags, ``nb`` input taps from delay ``delay``, ``p x m``.

    ``y_k + A_1 y_{k-1} + ... + A_na y_{k-na} = B_0 u_{k-d} + ... + B_{nb-1} u_{k-d-nb+1}`` with
    ``A_i`` ``p x p`` and ``B_j`` ``p x m``; ``theta = vec([A_1 ... A_na B_0 ... B_{nb-1}])``
    (row-stacking, see the module docstring) has ``n = p (na p + nb m)`` entries.

    Examples
    --------
    >>> import numpy as np
    >>> s = ARXStructure(na=2, nb=2)  # (b_0 q + b_1) / (q^2 + a_1 q + a_2)
    >>> s.n
    4
    >>> s.regressors(np.array([1.0, 2.0, 3.0]), np.array([1.0, 0.0, 0.0]))[2]
    array([[-2., -1.,  0.,  1.]])
    """

    na: int
    nb: int
    delay: int = 1
    p: int = 1
    m: int = 1

    def __post_init__(self) -> None:
        for name in ("na", "nb", "delay"):
            v = getattr(self, name)
            if int(v) != v or v < 0:
                raise ParameterRangeError(name, "a non-negative integer", repr(v))
        for name in ("p", "m"):
            v = getattr(self, name)
            if int(v) != v or v < 1:
                raise ParameterRangeError(name, "a positive integer", repr(v))
        if self.na + self.nb == 0:
            raise ParameterRangeError("na", "na + nb >= 1 (at least one coefficient)", "na = nb = 0")

    @property
    def q(self) -> int:
        """Length of the stacked past signals ``x_k``."""
        return self.na * self.p + self.nb * self.m

    @property
    def n(self) -> int:
        """Number of parameters, ``p q``."""
        return self.p * self.q

    def x(self, y: Any, u: Any) -> np.ndarray:
        """Stacked past signals ``x_k`` for ``k = 0, ..., K-1``, shape ``(K, q)`` (zeros before ``k = 0``)."""
        Y = _signal(y, "y", self.p)
        U = _signal(u, "u", self.m)
        K = Y.shape[0]
        if U.shape[0] != K:
            raise ShapeError("u", f"a signal of {K} samples (as y)", f"{U.shape[0]} samples")
        p, m, na, nb, d = self.p, self.m, self.na, self.nb, self.delay
        X = np.empty((K, self.q))
        Yp = np.concatenate([np.zeros((na, p)), Y])
        for i in range(1, na + 1):  # -y_{k-i}
            X[:, (i - 1) * p : i * p] = -Yp[na - i : na - i + K]
        lag = d + nb - 1
        Up = np.concatenate([np.zeros((lag, m)), U])
        for j in range(nb):  # u_{k-d-j}
            s = lag - d - j
            X[:, na * p + j * m : na * p + (j + 1) * m] = Up[s : s + K]
        return X

    def regressors(self, y: Any, u: Any) -> np.ndarray:
        """Regressors ``phi_k = I_p kron x_k^T`` (1.2)/(2.9), shape ``(K, p, n)``."""
        X = self.x(y, u)
        return X[:, None, :].copy() if self.p == 1 else mimo_regressor(X, self.p)

    def theta(self, A: Sequence[Any], B: Sequence[Any]) -> np.ndarray:
        """``vec([A_1 ... A_na  B_0 ... B_{nb-1}])`` from the coefficient matrices (scalars for SISO)."""
        if len(A) != self.na or len(B) != self.nb:
            raise ShapeError("A, B", f"{self.na} matrices A_i and {self.nb} matrices B_j", f"{len(A)} and {len(B)}")
        blocks = [np.broadcast_to(as_float_array(a, "A"), (self.p, self.p)) for a in A]
        blocks += [np.broadcast_to(as_float_array(b, "B"), (self.p, self.m)) for b in B]
        return vec(np.concatenate(blocks, axis=1)) if blocks else np.zeros(0)

    def coefficients(self, theta: Any) -> tuple[list[np.ndarray], list[np.ndarray]]:
        """Inverse of :meth:`theta`: the lists ``[A_1, ..., A_na]`` and ``[B_0, ..., B_{nb-1}]``."""
        T = unvec(theta, self.p)
        if T.shape[1] != self.q:
            raise ShapeError("theta", f"a vector of {self.n} parameters", f"{T.size}")
        p, m, na = self.p, self.m, self.na
        A = [T[:, i * p : (i + 1) * p] for i in range(na)]
        B = [T[:, na * p + j * m : na * p + (j + 1) * m] for j in range(self.nb)]
        return A, B


def arx_regressors(y: Any, u: Any, na: int, nb: int, delay: int = 1) -> np.ndarray:
    """SISO regressors (1.2): ``phi_k = [-y_{k-1} ... -y_{k-na}  u_{k-delay} ... u_{k-delay-nb+1}]``.

    Returns an array of shape ``(K, 1, na + nb)``; signals before ``k = 0`` are zero.
    ``delay=0, nb=m+1`` is (1.2) as printed.
    """
    return ARXStructure(na, nb, delay).regressors(y, u)


# ---------------------------------------------------------------------------------------------
# Transfer functions and simulation
# ---------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class TransferFunction:
    """A proper SISO transfer function ``G(q) = num(q) / den(q)`` in the forward shift ``q``.

    ``num`` and ``den`` hold coefficients in descending powers of ``q``; ``den`` is normalised to be
    monic.  ``theta`` is ``[a_1 ... a_na  b_0 ... b_m]`` (see the module docstring).

    Examples
    --------
    >>> G = TransferFunction([1.0, 0.2], [1.0, -0.6, 0.08])  # (3.51)
    >>> G.theta.tolist(), G.structure
    ([-0.6, 0.08, 1.0, 0.2], ARXStructure(na=2, nb=2, delay=1, p=1, m=1))
    """

    num: tuple[float, ...]
    den: tuple[float, ...]

    def __init__(self, num: Sequence[float], den: Sequence[float]):
        nu = np.atleast_1d(as_float_array(num, "num"))
        de = np.atleast_1d(as_float_array(den, "den"))
        for a, name in ((nu, "num"), (de, "den")):
            if a.ndim != 1:
                raise ShapeError(name, "a 1-D sequence of coefficients", f"shape {a.shape}")
            check_finite(a, name)
        nz = np.flatnonzero(de)
        if nz.size == 0:
            raise InputError("den", "a nonzero polynomial", "all zero coefficients")
        de = de[nz[0] :]
        nzn = np.flatnonzero(nu)
        nu = nu[nzn[0] :] if nzn.size else np.zeros(1)
        if nu.size > de.size:
            raise InputError("num", f"degree <= deg den = {de.size - 1} (a proper, causal G)", f"degree {nu.size - 1}")
        object.__setattr__(self, "num", tuple(float(v) for v in nu / de[0]))
        object.__setattr__(self, "den", tuple(float(v) for v in de / de[0]))

    @property
    def structure(self) -> ARXStructure:
        return ARXStructure(na=len(self.den) - 1, nb=len(self.num), delay=len(self.den) - len(self.num))

    @property
    def theta(self) -> np.ndarray:
        return np.array(self.den[1:] + self.num)

    def theta_for(self, structure: ARXStructure) -> np.ndarray:
        """``theta`` in a (larger) common structure, zero-padded (see :func:`common_structure`)."""
        own = self.structure
        off = own.delay - structure.delay
        if structure.p != 1 or own.na > structure.na or off < 0 or off + own.nb > structure.nb:
            raise ShapeError("structure", f"a SISO structure that contains {own}", repr(structure))
        a = np.zeros(structure.na)
        a[: own.na] = self.den[1:]
        b = np.zeros(structure.nb)
        b[off : off + own.nb] = self.num
        return np.concatenate([a, b])


def common_structure(systems: Sequence[TransferFunction]) -> ARXStructure:
    """The smallest SISO ARX structure that holds every system's coefficients."""
    ss = [G.structure for G in systems]
    if not ss:
        raise InputError("systems", "at least one transfer function", "none")
    d = min(s.delay for s in ss)
    return ARXStructure(na=max(s.na for s in ss), nb=max(s.delay + s.nb for s in ss) - d, delay=d)


def switched_parameters(thetas: Sequence[Any], switch_at: Sequence[int], steps: int) -> np.ndarray:
    """Per-step true parameters: ``thetas[i]`` from ``switch_at[i-1]`` (inclusive) to ``switch_at[i]``.

    Returns an array of shape ``(steps, n)``.  ``switch_at`` must be increasing with one entry fewer
    than ``thetas``; switches at or beyond ``steps`` have no effect.
    """
    T = [as_float_array(t, "thetas") for t in thetas]
    if len(T) != len(switch_at) + 1:
        raise ShapeError("switch_at", f"{len(T) - 1} switch steps for {len(T)} systems", f"{len(switch_at)}")
    sw = [int(s) for s in switch_at]
    if any(b <= a for a, b in zip(sw, sw[1:])) or (sw and sw[0] < 1):
        raise InputError("switch_at", "strictly increasing steps >= 1", repr(tuple(switch_at)))
    out = np.empty((steps, T[0].shape[0]))
    bounds = [0] + sw + [max(steps, sw[-1] if sw else 0)]
    for i, t in enumerate(T):
        if t.shape != T[0].shape:
            raise ShapeError("thetas", f"vectors of shape {T[0].shape}", f"shape {t.shape}")
        out[min(bounds[i], steps) : min(bounds[i + 1], steps)] = t
    return out


def simulate(
    structure: ARXStructure,
    thetas: Any,
    u: Any,
    *,
    noise: Any = None,
    noise_model: str = "sensor",
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Run the (switched) ARX system ``y_k = Theta_k x_k`` and build the data an estimator sees.

    Parameters
    ----------
    structure : ARXStructure
    thetas : array_like, shape (K, n)
        The true parameters ``theta_k`` at every step (row-stacked ``vec(Theta_k)``).
    u : array_like, shape (K, m) or (K,)
        Input.
    noise : array_like, shape (K, p) or (K,), optional
        The noise sequence ``nu_k`` (default none).
    noise_model : {"sensor", "equation", "analysis"}
        How ``nu_k`` enters (see the module docstring and :data:`NOISE_MODELS`).

    Returns
    -------
    phis : ndarray, shape (K, p, n)
        Regressors as an estimator builds them.
    ys : ndarray, shape (K, p)
        Measurements.
    y_clean : ndarray, shape (K, p)
        ``phi_k theta_k`` without noise: the noise-free system output for "sensor" and "analysis",
        ``ys - nu`` for "equation".

    Notes
    -----
    The recursion is evaluated as a difference equation of its own (not through
    :meth:`ARXStructure.regressors`), so ``y_k = phi_k theta_k`` is a genuine check of both.
    """
    if noise_model not in NOISE_MODELS:
        raise InputError("noise_model", f"one of {sorted(NOISE_MODELS)}", repr(noise_model))
    T = as_float_array(thetas, "thetas")
    U = _signal(u, "u", structure.m)
    K = U.shape[0]
    if T.shape != (K, structure.n):
        raise ShapeError("thetas", f"per-step parameters of shape ({K}, {structure.n})", f"shape {T.shape}")
    check_finite(T, "thetas")
    p, na = structure.p, structure.na
    if noise is None:
        N = np.zeros((K, p))
    else:
        N = _signal(noise, "noise", p)
        if N.shape[0] != K:
            raise ShapeError("noise", f"a sequence of {K} samples", f"{N.shape[0]} samples")
    Th = T.reshape(K, p, structure.q)
    # input part of Theta_k x_k, vectorised; the output part is the recursion below
    Xu = structure.x(np.zeros((K, p)), U)[:, na * p :]
    cu = np.einsum("kij,kj->ki", Th[:, :, na * p :], Xu)
    A = Th[:, :, : na * p]  # [A_1 ... A_na] per step
    drive = noise_model == "equation"
    y = np.zeros((K + na, p))  # y[na + k] = y_k; y[0:na] = 0 (at rest)
    if p == 1:
        a = A[:, 0, :].tolist()
        c = cu[:, 0].tolist()
        nu = N[:, 0].tolist()
        ys = [0.0] * na + [0.0] * K
        for k in range(K):
            acc = c[k]
            ak = a[k]
            for i in range(na):
                acc -= ak[i] * ys[na + k - 1 - i]
            ys[na + k] = acc + (nu[k] if drive else 0.0)
        y[:, 0] = ys
    else:
        for k in range(K):
            past = y[k : k + na][::-1].reshape(-1)  # y_{k-1}, ..., y_{k-na}
            y[na + k] = cu[k] - A[k] @ past + (N[k] if drive else 0.0)
    y = y[na:]
    if noise_model == "equation":
        return structure.regressors(y, U), y.copy(), y - N
    measured = y + N
    phis = structure.regressors(measured if noise_model == "sensor" else y, U)
    return phis, measured, y


@dataclass(frozen=True)
class Simulation:
    """Output of :func:`simulate_switched` (see :class:`ScenarioData` for the fields)."""

    structure: ARXStructure
    phis: np.ndarray
    ys: np.ndarray
    y_clean: np.ndarray
    theta_true: np.ndarray
    changes: tuple[int, ...]


def simulate_switched(
    systems: Sequence[TransferFunction],
    switch_at: Sequence[int],
    u: Any,
    *,
    noise: Any = None,
    noise_model: str = "sensor",
) -> Simulation:
    """Simulate transfer functions ``G_k(q)`` whose coefficients switch at the steps ``switch_at``.

    System ``i`` drives the outputs ``y_k`` for ``switch_at[i-1] <= k < switch_at[i]``.  Returns
    the regressors and measurements of :func:`simulate` and ``theta_true`` of shape ``(K+1, n)``:
    ``theta_true[k]`` is the parameter of the system active at step ``k`` (``theta_true[K]`` that
    of step ``K``, so it lines up with the estimates ``theta_0, ..., theta_K``); ``changes`` are the
    switch steps inside the data, where ``theta_true[k] != theta_true[k-1]``.
    """
    systems = list(systems)
    s = common_structure(systems)
    U = _signal(u, "u", 1)
    K = U.shape[0]
    thetas = [G.theta_for(s) for G in systems]
    T = switched_parameters(thetas, switch_at, K + 1)
    phis, ys, yc = simulate(s, T[:K], U, noise=noise, noise_model=noise_model)
    changes = tuple(int(c) for c in switch_at if 0 < c <= K and not np.array_equal(T[c], T[c - 1]))
    return Simulation(s, phis, ys, yc, T, changes)


# ---------------------------------------------------------------------------------------------
# Convergence and reconvergence
# ---------------------------------------------------------------------------------------------
def relative_error(theta: Any, theta_true: Any) -> np.ndarray:
    """``||theta_k - theta_k^true|| / ||theta_k^true||`` per step (absolute error where the truth is 0).

    ``theta`` and ``theta_true`` have shape ``(K+1, n)``, or ``theta`` ``(K+1, B, n)`` for a batch.
    NaN estimates (a flagged divergence) give NaN.
    """
    th = as_float_array(theta, "theta")
    tt = as_float_array(theta_true, "theta_true")
    if th.ndim == 3 and tt.ndim == 2:
        tt = tt[:, None, :]
    if th.shape[0] != tt.shape[0] or th.shape[-1] != tt.shape[-1]:
        raise ShapeError("theta_true", f"parameters matching theta {th.shape}", f"shape {tt.shape}")
    num = np.linalg.norm(th - tt, axis=-1)
    den = np.linalg.norm(tt, axis=-1)
    return num / np.where(den > 0, den, 1.0)


@dataclass(frozen=True)
class Convergence:
    """(Re)convergence of one segment of a trajectory (between two parameter changes).

    Attributes
    ----------
    start, end : int
        The segment's estimates are ``theta_start, ..., theta_{end-1}``; ``start`` is 0 (initial
        convergence) or a change step, ``end`` the next change step or ``K + 1``.
    steps : int or None
        Steps from ``start`` to the first estimate at which the criterion holds; ``None`` when it
        never holds inside the segment (the segment is censored: see :attr:`available`).
    leaves : int or None
        First step after convergence at which the error exceeds the threshold again within the
        segment (e.g. a divergence after a loss of persistency), or ``None``.
    error_start, error_end : float
        Relative error at ``start`` and at ``end - 1``.
    """

    start: int
    end: int
    steps: int | None
    leaves: int | None
    error_start: float
    error_end: float

    @property
    def converged(self) -> bool:
        return self.steps is not None

    @property
    def available(self) -> int:
        """Number of estimates in the segment (the censoring bound when ``steps`` is None)."""
        return self.end - self.start

    def describe(self) -> str:
        if self.steps is None:
            return f"not within {self.available}"
        return f"{self.steps}" + ("" if self.leaves is None else f" (leaves at {self.leaves})")


@dataclass(frozen=True)
class ReconvergenceCriterion:
    """When an estimate counts as (re)converged.

    Let ``r_j = ||theta_j - theta_j^true|| / ||theta_j^true||`` (:func:`relative_error`).  In a
    segment ``[s, e)`` (``s`` = 0 or a change step, ``e`` = the next change step or ``K + 1``) the
    estimate has converged at the first ``j >= s`` with ``r_j, ..., r_{j+hold-1} <= threshold``
    and ``j + hold <= e`` (the whole hold window before the next change); the number of steps to
    (re)converge is ``j - s``.  If no such ``j`` exists the segment is reported as *not converged
    within* ``e - s`` steps (censored: it may converge later, but not before the next change or the
    end of the data).  NaN errors (diverged estimates) never count as converged.

    Parameters
    ----------
    threshold : float
        Relative-error threshold (default 0.05, i.e. 5 %).
    hold : int
        Number of consecutive estimates that must stay below the threshold (default 10).
    """

    threshold: float = 0.05
    hold: int = 10

    def __post_init__(self) -> None:
        if not (np.isfinite(self.threshold) and self.threshold > 0):
            raise ParameterRangeError("threshold", "a positive relative error", repr(self.threshold))
        if int(self.hold) != self.hold or self.hold < 1:
            raise ParameterRangeError("hold", "a positive integer", repr(self.hold))

    def describe(self) -> str:
        return (
            f"(re)converged at step j when ||theta_i - theta_i^true|| / ||theta_i^true|| <= {self.threshold:g} "
            f"for the {self.hold} estimates i = j, ..., j+{self.hold - 1}, all before the next change; "
            f"steps = j - (change step, or 0 initially); 'not within N' when that never happens "
            f"in the N estimates before the next change or the end of the data"
        )

    def segment(self, errors: np.ndarray, start: int, end: int) -> Convergence:
        r = errors[start:end]
        ok = r <= self.threshold  # NaN compares False
        h = int(self.hold)
        steps = leaves = None
        if ok.size >= h:
            run = np.convolve(ok.astype(np.int64), np.ones(h, dtype=np.int64), mode="valid")
            hit = np.flatnonzero(run == h)
            if hit.size:
                steps = int(hit[0])
                bad = np.flatnonzero(~ok[steps:])
                leaves = None if bad.size == 0 else start + steps + int(bad[0])
        return Convergence(start, end, steps, leaves, float(r[0]), float(r[-1]))

    def __call__(self, errors: Any, changes: Sequence[int]) -> tuple[Convergence, ...]:
        """Apply the criterion to relative errors ``(K+1,)`` with the change steps ``changes``."""
        e = as_float_array(errors, "errors")
        if e.ndim != 1 or e.size < 1:
            raise ShapeError("errors", "a 1-D sequence of relative errors (K+1,)", f"shape {e.shape}")
        cuts = [int(c) for c in changes]
        if any(c <= 0 or c >= e.size for c in cuts) or any(b <= a for a, b in zip(cuts, cuts[1:])):
            raise InputError("changes", f"increasing steps in 1..{e.size - 1}", repr(tuple(changes)))
        bounds = [0] + cuts + [e.size]
        return tuple(self.segment(e, a, b) for a, b in zip(bounds, bounds[1:]))


def reconvergence(
    theta: Any,
    theta_true: Any,
    changes: Sequence[int],
    criterion: ReconvergenceCriterion | None = None,
) -> tuple[Convergence, ...] | list[tuple[Convergence, ...]]:
    """Steps to converge initially and to reconverge after each change (:class:`ReconvergenceCriterion`).

    Parameters
    ----------
    theta : array_like, shape (K+1, n) or (K+1, B, n)
        Estimates ``theta_0, ..., theta_K`` (e.g. ``Trajectory.theta``).
    theta_true : array_like, shape (K+1, n)
        True parameters (``ScenarioData.theta_true``).
    changes : sequence of int
        Change steps (``ScenarioData.changes``).
    criterion : ReconvergenceCriterion, optional
        Default ``ReconvergenceCriterion()`` (5 %, hold 10).

    Returns
    -------
    tuple of Convergence
        One per segment (initial convergence first); a list of such tuples for a batch.

    Examples
    --------
    >>> import numpy as np
    >>> truth = np.repeat([[1.0], [2.0]], [5, 6], axis=0)            # change at step 5
    >>> est = np.array([0, 0.5, 1, 1, 1, 1, 1.5, 2, 2, 2, 2])[:, None]
    >>> [c.steps for c in reconvergence(est, truth, [5], ReconvergenceCriterion(0.05, hold=2))]
    [2, 2]
    """
    crit = criterion or ReconvergenceCriterion()
    r = relative_error(theta, theta_true)
    if r.ndim == 1:
        return crit(r, changes)
    return [crit(r[:, b], changes) for b in range(r.shape[1])]

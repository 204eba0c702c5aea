"""Small validation helpers that echo the argument's name (after python-control's ``_check_shape``)."""

from __future__ import annotations

import numbers
from collections.abc import Sequence
from typing import Any

import numpy as np

from .errors import (
    NonFiniteError,
    NotPositiveDefiniteError,
    NotRealError,
    ParameterRangeError,
    ShapeError,
)

#: Relative asymmetry ``max|P - P^T| / max|P|`` accepted (and removed) in a covariance given by a
#: user.  Rounding in a product such as ``A @ A.T`` or ``inv(X)`` leaves asymmetry of order
#: ``cond * eps``; 1e-10 accepts that for condition numbers up to about 1e6 and rejects a matrix
#: that is genuinely not symmetric.
SYMMETRY_TOL = 1e-10

#: The smallest positive normal float64 number, 2^-1022.  A covariance whose smallest eigenvalue
#: lies below it has underflowed: its least uncertain directions are held in subnormal numbers
#: (with fewer than 53 bits) or have become 0, which is flagged as a divergence, like overflow.
TINY = float(np.finfo(np.float64).tiny)

#: Unit roundoff of float64, 2^-53.
U64 = 2.0**-53

_REAL_KINDS = frozenset("biuf")  # bool, signed and unsigned integers, floating point


def _not_real(x, name: str, what: str) -> NotRealError:
    return NotRealError(name, "an array of real numbers", what)


def as_float_array(x, name: str) -> np.ndarray:
    """Convert ``x`` to a float64 array, naming ``name`` on failure.

    Booleans, integers and floating-point numbers are accepted; complex numbers (whatever their
    imaginary part), text, ``None`` and other objects raise :class:`NotRealError`; ragged nested
    sequences raise :class:`ShapeError`.
    """
    try:
        a = np.asarray(x)
    except (TypeError, ValueError) as exc:
        raise ShapeError(name, "an array of real numbers", f"{type(x).__name__}", detail=str(exc)) from None
    kind = a.dtype.kind
    if kind in _REAL_KINDS:
        return a.astype(np.float64, copy=False)
    if kind == "c":
        raise _not_real(x, name, f"complex numbers (dtype {a.dtype})")
    if kind != "O":
        raise _not_real(x, name, f"dtype {a.dtype}" + (" (text)" if kind in "US" else ""))
    for v in a.flat:  # an object array: Python numbers (Fraction, Decimal, mpmath's mpf) are fine
        if (
            v is None
            or isinstance(v, (str, bytes, complex))
            or (isinstance(v, numbers.Complex) and not isinstance(v, numbers.Real))
        ):
            raise _not_real(x, name, f"{type(v).__name__} {v!r:.40}")
    try:
        return a.astype(np.float64)
    except (TypeError, ValueError, OverflowError) as exc:
        raise NotRealError(name, "an array of real numbers", f"{type(x).__name__}", detail=str(exc)) from None


def describe_shape(a: np.ndarray) -> str:
    return f"shape {tuple(a.shape)}"


def check_ndim_shape(a: np.ndarray, name: str, expected: Sequence[int | None], what: str) -> None:
    """Check ``a.shape`` against ``expected`` (``None`` entries match any size)."""
    ok = a.ndim == len(expected) and all(e is None or e == s for e, s in zip(expected, a.shape))
    if not ok:
        exp = "(" + ", ".join("?" if e is None else str(e) for e in expected) + ")"
        raise ShapeError(name, f"{what} of shape {exp}", describe_shape(a))


def check_finite(a: np.ndarray, name: str) -> None:
    if not np.all(np.isfinite(a)):
        bad = np.argwhere(~np.isfinite(a))
        where = tuple(int(i) for i in bad[0]) if bad.size else ()
        raise NonFiniteError(name, "finite numbers", f"{a[where] if where else a} at index {where}")


def symmetric_positive_definite(P: np.ndarray, name: str) -> np.ndarray:
    """Validate a (stack of) symmetric positive-definite matrices; return it exactly symmetrised.

    Raises
    ------
    NonFiniteError, NotPositiveDefiniteError
    """
    check_finite(P, name)
    scale = np.max(np.abs(P), axis=(-2, -1), keepdims=True)
    asym = np.max(np.abs(P - np.swapaxes(P, -1, -2)), axis=(-2, -1), keepdims=True)
    with np.errstate(invalid="ignore", divide="ignore"):
        rel = np.where(scale > 0, asym / np.where(scale > 0, scale, 1.0), 0.0)
    if np.any(rel > SYMMETRY_TOL):
        idx = np.unravel_index(int(np.argmax(rel)), rel.shape)[: P.ndim - 2]
        raise NotPositiveDefiniteError(
            name,
            f"a symmetric matrix (relative asymmetry <= {SYMMETRY_TOL:g})",
            f"relative asymmetry {float(np.max(rel)):.3g}" + (f" in batch entry {idx}" if idx else ""),
        )
    S = 0.5 * (P + np.swapaxes(P, -1, -2))
    bad, under = definiteness(S)
    if np.any(bad):
        where = tuple(int(i) for i in np.argwhere(bad)[0]) if np.ndim(bad) else ()
        ev = np.linalg.eigvalsh(S[where] if where else S)
        raise NotPositiveDefiniteError(
            name,
            "a positive-definite matrix",
            f"smallest eigenvalue {ev.min():.6g}" + (f" in batch entry {where}" if where else ""),
        )
    if np.any(under):
        where = tuple(int(i) for i in np.argwhere(under)[0]) if np.ndim(under) else ()
        ev = np.linalg.eigvalsh(S[where] if where else S)
        raise NotPositiveDefiniteError(
            name,
            f"a positive-definite matrix whose smallest eigenvalue is a normal number (>= {TINY:.6g})",
            f"smallest eigenvalue {ev.min():.6g} (underflow)" + (f" in batch entry {where}" if where else ""),
        )
    return S


def _cholesky(P: np.ndarray) -> tuple[np.ndarray | bool, np.ndarray | None]:
    """Cholesky factors of a (stack of) symmetric matrices and the mask of those that fail."""
    try:
        return (np.zeros(P.shape[:-2], dtype=bool) if P.ndim > 2 else False), np.linalg.cholesky(P)
    except np.linalg.LinAlgError:
        pass
    if P.ndim == 2:
        return True, None
    flat = P.reshape((-1,) + P.shape[-2:])
    out = np.zeros(flat.shape[0], dtype=bool)
    L = np.zeros_like(flat)
    for i, M in enumerate(flat):
        try:
            L[i] = np.linalg.cholesky(M)
        except np.linalg.LinAlgError:
            out[i] = True
    return out.reshape(P.shape[:-2]), L.reshape(P.shape)


def not_positive_definite(P: np.ndarray) -> np.ndarray | bool:
    """``True`` where a symmetric matrix (or each matrix of a stack) fails its Cholesky factorisation.

    Cholesky succeeds exactly when the floating-point matrix is numerically positive definite; it is
    the cheapest test (a stack of 10^4 4x4 matrices takes about 2 ms) and only on failure is each
    matrix of the stack tested on its own.
    """
    return _cholesky(P)[0]


def underflowed(P: np.ndarray, L: np.ndarray) -> np.ndarray | bool:
    """``True`` where a positive-definite matrix has its smallest eigenvalue below :data:`TINY`.

    ``L`` holds the Cholesky factors of ``P`` (entries that failed are ignored).  A cheap bound
    decides most matrices: for a lower-triangular ``L`` with diagonal at least ``m > 0`` and
    off-diagonal entries at most ``M`` in magnitude, ``||L^{-1}||_2 <= (1 + M/m)^{n-1} / m``
    (the comparison-matrix bound, Higham, *Accuracy and Stability of Numerical Algorithms*,
    section 8.3), so ``lambda_min(P) >= m^2 / (1 + M/m)^{2(n-1)}``, less ``2 (n+1) u tr(P)`` for
    the rounding of the computed factor (``L L^T = P + dP``, ``|dP| <= gamma_{n+1} |L| |L^T|``)
    and a few subnormal units for underflow.  Where that lower bound does not clear ``TINY``, the
    smallest eigenvalue is computed (``eigvalsh``) and compared with ``TINY``.
    """
    n = P.shape[-1]
    with np.errstate(all="ignore"):
        diag = np.diagonal(L, axis1=-2, axis2=-1)
        m = np.min(diag, axis=-1)
        M = np.max(np.abs(np.tril(L, -1)), axis=(-2, -1))
        low = m * m / (1.0 + M / m) ** (2 * (n - 1))
        slack = 2.0 * (n + 1) * U64 * np.trace(P, axis1=-2, axis2=-1) + n * n * 2.0**-1070
        clear = (low - slack >= TINY) & (m > 0)
    if np.all(clear):
        return np.zeros(P.shape[:-2], dtype=bool) if P.ndim > 2 else False
    if P.ndim == 2:
        return bool(np.linalg.eigvalsh(P)[0] < TINY)
    out = np.zeros(P.shape[:-2], dtype=bool)
    idx = np.nonzero(~clear)
    out[idx] = np.linalg.eigvalsh(P[idx])[..., 0] < TINY
    return out


def definiteness(P: np.ndarray) -> tuple[np.ndarray | bool, np.ndarray | bool]:
    """``(not positive definite, underflowed)`` masks of a (stack of) symmetric matrices.

    The first fails the Cholesky factorisation (:func:`not_positive_definite`); the second passes it
    but has its smallest eigenvalue below the smallest normal number (:func:`underflowed`).
    """
    bad, L = _cholesky(P)
    if L is None:
        return bad, False
    if P.ndim == 2:
        return bad, bool(underflowed(P, L))
    ok = ~np.asarray(bad)
    if np.all(ok):
        return bad, np.asarray(underflowed(P, L), dtype=bool)
    under = np.zeros(P.shape[:-2], dtype=bool)
    under[ok] = underflowed(P[ok], L[ok])
    return bad, under


def check_in_interval(
    value: Any,
    name: str,
    low: float,
    high: float,
    *,
    low_closed: bool,
    high_closed: bool,
    what: str = "",
) -> None:
    """Check every entry of ``value`` lies in the interval; name the interval in the error."""
    v = as_float_array(value, name)
    check_finite(v, name)
    ok_low = v >= low if low_closed else v > low
    ok_high = v <= high if high_closed else v < high
    ok = ok_low & ok_high
    if not np.all(ok):
        interval = ("[" if low_closed else "(") + f"{low:g}, {high:g}" + ("]" if high_closed else ")")
        bad = v[~ok] if v.ndim else v
        first = bad.flat[0] if np.ndim(bad) else bad
        raise ParameterRangeError(name, f"{what + ' ' if what else ''}in {interval}", f"{float(first)!r}")

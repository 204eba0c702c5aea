"""Arb balls (:class:`ArbBackend`) and :func:`certify`, which reruns a computation in them at
increasing precision until its outputs are certified.

Every number of :class:`ArbBackend` is a midpoint-radius ball via python-flint that encloses the
exact result of the same operations on the exact inputs, so the output radius certifies the result.
The backend sets the flint working precision only inside ``with backend.scope():``, and
:func:`certify` reruns a computation at increasing precision until every requested output has a
relative radius below a target, or reports (:class:`PrecisionNotReached`) that it could not be
reached.
"""

from __future__ import annotations

import contextlib
import math
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

import flint
import numpy as np

from oracles.numerics.exact import MPF, RATIONAL, UndecidableError, eigenvalue_balls, mpf_fraction, parse_exact
from oracles.numerics.interface import FlintBackend, SingularError, is_float

__all__ = ["ArbBackend", "certify", "Certified", "PrecisionNotReached"]


class PrecisionNotReached(ArithmeticError):
    """:func:`certify` could not reach the target relative radius within the precision cap.

    Attributes
    ----------
    target, achieved : float
        Requested and best achieved relative radius (``inf`` if every attempt failed).
    prec : int
        The precision cap (bits) of the last attempt.
    reason : str
        Why the last attempt failed: the worst output, or the undecidable comparison / the matrix
        that could not be certified nonsingular.
    attempts : list of (int, float)
        Every precision tried with the relative radius it achieved.
    """

    def __init__(
        self, target: float, achieved: float, prec: int, reason: str = "", attempts: list | None = None
    ) -> None:
        self.target, self.achieved, self.prec, self.reason = target, achieved, prec, reason
        self.attempts = list(attempts or [])
        msg = f"relative radius {achieved:.3g} > target {target:.3g} at the cap of {prec} bits"
        if reason:
            msg += f" ({reason})"
        super().__init__(msg)


_ARB_ZERO = flint.arb(0)


class ArbBackend(FlintBackend):
    """Arb balls at ``prec`` bits (or ``digits`` decimal digits) via python-flint.

    Every arithmetic result encloses the exact result of the same operations on the exact inputs.
    Use inside ``with backend.scope():`` -- flint's precision is a process-wide setting, and the
    scope sets and restores it.  ``digits`` decimal digits give
    ``ceil(digits * log2(10)) + 10`` bits (10 guard bits).
    """

    name = "arb"
    rigorous = True
    prec: int
    mat_type = flint.arb_mat

    def __init__(self, digits: int | None = 50, *, prec: int | None = None):
        if prec is None:
            prec = int(math.ceil((digits or 50) * math.log2(10))) + 10  # 10 guard bits
        self.prec = int(prec)
        self.digits = int(self.prec * math.log10(2))

    @contextlib.contextmanager
    def scope(self) -> Iterator[ArbBackend]:
        with flint.ctx.workprec(self.prec):
            yield self

    def num(self, x: Any) -> Any:
        if isinstance(x, flint.arb):
            if not x.is_finite():
                raise ValueError(f"not a finite number: {x!r}")
            return x
        if is_float(x):
            parse_exact(x)  # rejects inf/nan
            return flint.arb(float(x))  # exact: a double fits any precision
        if isinstance(x, int) and not isinstance(x, bool):
            return flint.arb(flint.fmpz(x))  # exact up to prec bits, else an enclosing ball
        if isinstance(x, str) and not RATIONAL.match(x):
            parse_exact(x)  # validates the syntax
            return flint.arb(x.strip())
        if isinstance(x, MPF):
            q = parse_exact(x)
            return flint.arb(flint.fmpz(q.numerator)) / flint.fmpz(q.denominator)
        q = parse_exact(x)
        if q.denominator == 1:
            return flint.arb(flint.fmpz(q.numerator))
        return flint.arb(flint.fmpq(q.numerator, q.denominator))

    def sqrt(self, x: Any) -> Any:
        if x < 0:
            raise ArithmeticError(f"sqrt of the negative number {x.str(5)}")
        return x.sqrt() if x > 0 else x.nonnegative_part().sqrt()

    def pow(self, x: Any, a: Any) -> Any:
        return x.nonnegative_part() ** self.num(a)

    def to_float(self, x: Any) -> float:
        return float(x.mid())

    def to_fraction(self, x: Any) -> Fraction:
        return mpf_fraction(x.mid())

    def is_positive(self, x: Any) -> bool:
        if x > 0:
            return True
        if x <= 0:
            return False
        raise UndecidableError(f"sign of {x.str(5)} undecidable at {self.prec} bits")

    def is_zero(self, x: Any) -> bool:
        if x.is_zero():
            return True
        if not x.contains(0):
            return False
        raise UndecidableError(f"whether {x.str(5)} is zero is undecidable at {self.prec} bits")

    def abs(self, x: Any) -> Any:
        return abs(x)

    def min(self, x: Any, y: Any) -> Any:
        if x <= y:
            return x
        if y <= x:
            return y
        return x.min(y)  # enclosure of min over the two balls

    def max(self, x: Any, y: Any) -> Any:
        if x >= y:
            return x
        if y >= x:
            return y
        return x.max(y)

    def rad(self, x: Any) -> float:
        return float(x.rad())

    def show(self, x: Any) -> str:
        return x.str(8)

    def div(self, x: Any, y: Any) -> Any:
        if y > _ARB_ZERO or y < _ARB_ZERO:
            return x / y
        raise SingularError(f"division by {self.show(y)} (not certifiably nonzero{self._at()})")

    def encloses(self, x: Any, q: Any) -> bool:
        """Whether the ball ``x`` contains the exact number ``q`` (decided in exact rationals).

        (``arb.contains(fmpq)`` first rounds ``q`` to a ball at the working precision, which can
        fail for a ball narrower than that rounding.)
        """
        mid, rad = mpf_fraction(x.mid().mid()), mpf_fraction(x.rad().mid())
        return abs(parse_exact(q) - mid) <= rad

    def rel_radius(self, x: Any) -> float:
        if hasattr(x, "nrows"):
            worst = 0.0
            for i in range(x.nrows()):
                for j in range(x.ncols()):
                    worst = max(worst, self.rel_radius(x[i, j]))
            return worst
        if not x.is_finite():
            return math.inf
        rad = float(x.rad())
        if rad == 0.0:
            return 0.0
        mag = abs(float(x.mid()))
        if mag == 0.0 or x.contains(0):
            return math.inf
        r = rad / mag
        return r if math.isfinite(r) else math.inf

    def decimal(self, x: Any, digits: int = 40) -> str:
        return x.mid().str(digits, radius=False)

    def from_floats(self, rows: list[list[float]]) -> Any:
        return flint.arb_mat(rows)  # each float converts exactly

    def singular(self, exc: ZeroDivisionError) -> str:
        return f"{exc} (not certifiably nonsingular at {self.prec} bits)"

    def lambda_max(self, A: Any) -> Any:
        """Largest eigenvalue of a symmetric matrix, enclosed (:func:`~oracles.numerics.exact.eigenvalue_balls`)."""
        E = eigenvalue_balls(A)
        top = E[0]
        for z in E[1:]:
            top = self.max(top, z)
        if not top.is_finite():
            raise UndecidableError(f"eigenvalues not isolated at {self.prec} bits")
        return top

    def to_numpy(self, A: Any) -> np.ndarray:
        return np.array([[float(x.mid()) for x in row] for row in A.tolist()], dtype=float)

    def rad_numpy(self, A: Any) -> np.ndarray:
        return np.array([[float(x.rad()) for x in row] for row in A.tolist()], dtype=float)

    def __repr__(self) -> str:
        return f"ArbBackend(prec={self.prec})"


@dataclass(frozen=True)
class Certified:
    """Result of :func:`certify`: the value, the precision (bits) that certified it, the radius.

    ``attempts`` lists every ``(precision, achieved relative radius)`` tried.
    """

    value: Any
    prec: int
    rel_radius: float
    attempts: list = field(default_factory=list)


def _next_prec(prec: int, achieved: float, target: float, max_prec: int) -> int:
    """Next precision: enough bits to gain ``log2(achieved / target)`` (+ a margin), else double."""
    if math.isfinite(achieved) and achieved > 0:
        need = prec + int(math.ceil(math.log2(achieved / target))) + 32
        nxt = max(need, prec + prec // 4)
    else:
        nxt = 2 * prec
    return min(nxt, max_prec)


def certify(
    fn: Callable[[ArbBackend], Any],
    *,
    outputs: Callable[[Any], Sequence[Any]] | None = None,
    target: float = 1e-30,
    start_prec: int = 128,
    max_prec: int = 8192,
) -> Certified:
    """Run ``fn(arb_backend)`` at increasing precision until all outputs are certified to ``target``.

    Parameters
    ----------
    fn : callable
        Computation written against a :class:`Backend`; called inside the backend's scope.
    outputs : callable, optional
        Maps ``fn``'s result to the scalars/matrices whose relative radius must be below
        ``target`` (default: the result itself).
    target : float
        Required relative radius of every requested output.
    start_prec, max_prec : int
        First and largest working precision in bits.  After an attempt that reached a finite
        relative radius ``r``, the next precision adds ``log2(r / target) + 32`` bits (at least
        25 %); after an undecidable comparison or a singular ball matrix, it doubles.

    Raises
    ------
    PrecisionNotReached
        When ``max_prec`` bits do not suffice (also when a comparison stayed undecidable or a
        matrix stayed not certifiably nonsingular); its ``reason`` says which.
    """
    if not (target > 0):
        raise ValueError(f"target: expected a positive relative radius, found {target!r}")
    prec = int(start_prec)
    attempts: list[tuple[int, float]] = []
    while True:
        b = ArbBackend(prec=prec)
        reason = ""
        try:
            with b.scope():
                value = fn(b)
                outs = outputs(value) if outputs is not None else [value]
                achieved = max((b.rel_radius(o) for o in outs), default=0.0)
        except (UndecidableError, SingularError) as exc:
            achieved, value, reason = math.inf, None, f"{type(exc).__name__}: {exc}"
        attempts.append((prec, achieved))
        if achieved <= target:
            return Certified(value, prec, achieved, attempts)
        if prec >= max_prec:
            raise PrecisionNotReached(target, achieved, prec, reason or "outputs too wide", attempts)
        prec = _next_prec(prec, achieved, target, max_prec)

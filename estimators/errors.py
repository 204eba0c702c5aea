"""Typed errors raised by the estimators.

Every error about bad input subclasses :class:`ValueError` (as python-control's
dimension errors do) and names the offending argument, what was expected and
what was found.  A rejected call never changes an estimator's state.

A numerical divergence during an update (non-finite numbers, loss of positive
definiteness of ``P``, underflow of its smallest eigenvalue) is not bad input; it
raises :class:`DivergenceError`, an :class:`ArithmeticError`, unless the caller
asked :func:`estimators.run` to flag it instead.
"""

from __future__ import annotations

from typing import Any

__all__ = [
    "InputError",
    "ShapeError",
    "NonFiniteError",
    "NotRealError",
    "NotPositiveDefiniteError",
    "ParameterRangeError",
    "InfeasibleParametersError",
    "SingularMatrixError",
    "DivergenceError",
]


class InputError(ValueError):
    """Bad input to an estimator.

    Attributes
    ----------
    argument : str
        Name of the offending argument, as in the signature (``"P0"``, ``"lam"``,
        ``"phi"``, ``"beta_k"``).
    expected : str
        What was expected.
    found : str
        What was found.
    """

    def __init__(self, argument: str, expected: str, found: str, *, detail: str = ""):
        self.argument = argument
        self.expected = expected
        self.found = found
        msg = f"{argument}: expected {expected}, found {found}"
        if detail:
            msg += f" ({detail})"
        super().__init__(msg)


class ShapeError(InputError):
    """An array argument has the wrong number of dimensions or wrong sizes."""


class NonFiniteError(InputError):
    """An argument contains NaN or infinity."""


class NotRealError(InputError, TypeError):
    """An argument is not made of real numbers: complex, text, ``None`` or other objects.

    Complex input is refused whatever its imaginary part (converting it would silently drop the
    imaginary part).  Also a :class:`TypeError`, as Python reports a wrong type; catching
    :class:`InputError` or :class:`ValueError` catches it like every other bad input.
    """


class NotPositiveDefiniteError(InputError):
    """A matrix that must be symmetric positive definite is not."""


class ParameterRangeError(InputError):
    """A scalar parameter lies outside its admissible range (e.g. ``lam`` outside (0, 1])."""


class InfeasibleParametersError(InputError):
    """Parameters violate a hypothesis of the theorem that gives the algorithm its guarantees.

    Attributes
    ----------
    hypothesis : str
        The violated hypothesis with its equation number, e.g. ``"(3.12) gamma + 2*beta*delta < 3/2"``.
    """

    def __init__(self, argument: str, expected: str, found: str, *, hypothesis: str, detail: str = ""):
        self.hypothesis = hypothesis
        super().__init__(argument, expected, found, detail=detail or f"violates {hypothesis}")


class SingularMatrixError(InputError):
    """A matrix that must be nonsingular (e.g. the forgetting matrix ``B_k``) is singular."""


class DivergenceError(ArithmeticError):
    """An update produced non-finite numbers or a covariance that is not positive definite or underflowed.

    The estimator's state is left at the last good step.

    Attributes
    ----------
    step : int
        Index ``k`` of the measurement whose update diverged.
    reason : str
        ``"non-finite theta"``, ``"non-finite P"``, ``"P not positive definite"`` or
        ``"P underflow (smallest eigenvalue below the smallest normal number)"``.
    batch_index : tuple of int or None
        Trajectories (batch indices) that diverged, ``None`` for a single trajectory.
    trajectory : object or None
        The partial :class:`estimators.Trajectory` up to the last good step when raised by
        :func:`estimators.run`.
    """

    def __init__(self, step: int, reason: str, batch_index: tuple[int, ...] | None = None):
        self.step = step
        self.reason = reason
        self.batch_index = batch_index
        self.trajectory: Any = None  # the run's Trajectory up to the divergence, set by estimators.run
        where = "" if batch_index is None else f" in trajectories {list(batch_index)[:10]}"
        super().__init__(f"update at step k={step} diverged: {reason}{where}; state left at step {step}")

"""The :class:`Trajectory` that :func:`estimators.run` returns: the estimates of one run."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

__all__ = ["Trajectory"]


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

"""Fast float64 estimators for the algorithms of *Learning to Forget* (Bruce, 2022).

Every estimator follows one protocol (see :mod:`estimators._base`): constructed with thesis-named
keyword parameters, it holds ``theta`` ``(n,)`` and ``P`` ``(n, n)`` and consumes one measurement
per ``update(phi, y)`` with ``phi`` ``(p, n)`` and ``y`` ``(p,)``; a leading batch axis runs ``B``
independent trajectories at once.  :func:`run` feeds a whole data set and returns a
:class:`Trajectory`.

This package depends on numpy alone.
"""

from . import efra, errors, forgetting, matrix, mrls, scenarios, sgd, systems
from ._base import Estimator, Schedule, run
from .efra import EFRA
from .matrix import MatrixForgetting
from .mrls import MRLS
from .rls import CRF, RLS
from .scenarios import scenario
from .sgd import SGD
from .trajectory import Trajectory
from .vrf import VRF

__all__ = [
    "Estimator",
    "Schedule",
    "RLS",
    "CRF",
    "VRF",
    "EFRA",
    "MRLS",
    "MatrixForgetting",
    "SGD",
    "run",
    "scenario",
    "Trajectory",
    "errors",
    "forgetting",
    "efra",
    "mrls",
    "matrix",
    "sgd",
    "systems",
    "scenarios",
]

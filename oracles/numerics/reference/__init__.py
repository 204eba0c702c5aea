"""High-precision and certified reference estimators, written once over a number backend.

Each class has the name and the arguments of its fast counterpart in :mod:`estimators`, plus the
keyword-only ``backend=`` (``"arb"``, ``"mpmath"``, ``"exact"`` or a
:class:`~oracles.numerics.backends.Backend`) and ``digits=`` (default 50).  The state is held as backend
numbers: ``.theta`` is a tuple of ``n`` numbers, ``.P`` a tuple of ``n`` tuples;
``.theta_float()``, ``.P_float()`` are float64 views and ``.theta_rad()``, ``.P_rad()`` the Arb
radii.  ``update(phi, y)`` converts its inputs exactly and returns the step's extras as backend
numbers.  :func:`run` records a whole trajectory and :func:`certify_run` certifies one.

Modules, one per algorithm family: :mod:`~oracles.numerics.reference.rls` (RLS, CRF, VRF),
:mod:`~oracles.numerics.reference.efra`, :mod:`~oracles.numerics.reference.mrls`,
:mod:`~oracles.numerics.reference.matrix`
(MatrixForgetting, VDF, VRDF), :mod:`~oracles.numerics.reference.sgd`, :mod:`~oracles.numerics.reference.forgetting`
(the forgetting laws in a backend), :mod:`~oracles.numerics.reference.trajectory` (run, certify_run).

One trajectory per object (no batch axis).  The exact backend's rationals grow with the horizon
(linearly in bits per step for given forgetting; exponentially when a law feeds the residual back
into ``beta_k``), so it is for short runs.
"""

from oracles.numerics.reference import efra, forgetting, matrix, mrls, sgd
from oracles.numerics.reference._base import Reference
from oracles.numerics.reference.efra import EFRA
from oracles.numerics.reference.matrix import VDF, VRDF, IllDefinedRuleError, MatrixForgetting
from oracles.numerics.reference.mrls import MRLS
from oracles.numerics.reference.rls import CRF, RLS, VRF
from oracles.numerics.reference.sgd import SGD, InverseLambdaMax
from oracles.numerics.reference.trajectory import CertifiedTrajectory, RefTrajectory, certify_run, run

__all__ = [
    "Reference",
    "RLS",
    "CRF",
    "VRF",
    "EFRA",
    "MRLS",
    "MatrixForgetting",
    "VDF",
    "VRDF",
    "IllDefinedRuleError",
    "SGD",
    "InverseLambdaMax",
    "run",
    "RefTrajectory",
    "certify_run",
    "CertifiedTrajectory",
    "forgetting",
    "efra",
    "mrls",
    "matrix",
    "sgd",
]

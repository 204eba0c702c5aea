"""High-precision and certified references, definition oracles and agreement checking.

* :mod:`oracles.backends` -- number backends (mpmath, Arb balls, exact rationals), ``certify``.
* :mod:`oracles.reference` -- the reference estimators, written once over a backend.
* :mod:`oracles.definitions` -- minimisers and minimum values of the thesis's costs.
* :mod:`oracles.strd` -- the NIST StRD tier (``ltf strd``).
* :mod:`oracles.strategies` -- hypothesis strategies.
* :mod:`oracles.agreement` -- agreement of a candidate trajectory with the reference against a
  predicted tolerance (the forward-error model).
* :mod:`oracles.cases` -- test cases, their exact JSON form, the certified reference of a case.
* :func:`oracles.check` (module :mod:`oracles.campaign`) -- fuzz any implementation of the protocol;
  :mod:`oracles.trace` runs and decides one case, :mod:`oracles.generation` seeds hypothesis
  reproducibly, :mod:`oracles.files` reads untrusted JSON.
* :mod:`oracles.conform` -- test vectors and trace checking for other languages (``ltf conform``).
"""

from oracles import agreement, backends, cases, definitions, reference
from oracles.backends import (
    ArbBackend,
    Backend,
    ExactBackend,
    MpmathBackend,
    PrecisionNotReached,
    SingularError,
    UndecidableError,
    backend,
    certify,
    parse_exact,
)
from oracles.campaign import CheckReport, Failure, check, replay

__all__ = [
    "check",
    "CheckReport",
    "Failure",
    "replay",
    "agreement",
    "cases",
    "backends",
    "reference",
    "definitions",
    "Backend",
    "MpmathBackend",
    "ArbBackend",
    "ExactBackend",
    "backend",
    "certify",
    "parse_exact",
    "PrecisionNotReached",
    "SingularError",
    "UndecidableError",
]

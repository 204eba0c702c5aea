"""High-precision and certified references, definition oracles and agreement checking.

* :mod:`oracles.numerics.backends` -- number backends (mpmath, Arb balls, exact rationals), ``certify``.
* :mod:`oracles.numerics.exact` -- the exact layer: conversions, rational matrices, definiteness, spectra.
* :mod:`oracles.numerics.reference` -- the reference estimators, written once over a backend.
* :mod:`oracles.numerics.definitions` -- minimisers and minimum values of the thesis's costs.
* :mod:`oracles.strd` -- the NIST StRD tier (``ltf strd``).
* :mod:`oracles.strategies` -- hypothesis strategies.
* :mod:`oracles.conformance.agreement` -- agreement of a candidate trajectory with the reference against a
  predicted tolerance (the forward-error model).
* :mod:`oracles.conformance.cases` -- test cases, their exact JSON form, the certified reference of a case.
* :func:`oracles.check` (module :mod:`oracles.conformance.campaign`) -- fuzz any implementation of the protocol;
  :mod:`oracles.conformance.trace` runs and decides one case, :mod:`oracles.generation` seeds hypothesis
  reproducibly, :mod:`oracles.files` reads untrusted JSON.
* :mod:`oracles.conformance.conform` -- test vectors and trace checking for other languages (``ltf conform``).
"""

from oracles.conformance import agreement, cases
from oracles.conformance.campaign import CheckReport, Failure, check, replay
from oracles.numerics import backends, definitions, reference
from oracles.numerics.backends import (
    ArbBackend,
    Backend,
    ExactBackend,
    MpmathBackend,
    PrecisionNotReached,
    SingularError,
    UndecidableError,
    backend,
    certify,
)
from oracles.numerics.exact import parse_exact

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

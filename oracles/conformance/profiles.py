"""What an implementation supports: a *profile* restricts the cases it is checked on.

Most libraries fix part of the problem: one output (``p = 1``), an initial covariance
``P_0 = I / delta`` or ``P_0 = c I``, an initial estimate ``theta_0 = 0``.  A profile says so;
:func:`oracles.check` and ``ltf conform vectors`` then draw only cases inside it, and ``ltf
conform check`` reports a case outside it as ``unsupported`` instead of judging the trace.

``P0``:

* ``"any"`` -- symmetric positive definite with condition numbers up to ``max_cond``;
* ``"scaled-identity"`` -- ``P_0 = c I`` with ``c = 2^j`` (``j`` in ``[-20, 20]``), so that both
  conventions are exact: pass ``c`` to a library taking ``P_0 = c I`` and ``delta = 1 / c`` (also
  a power of two, computed without rounding) to one taking ``P_0 = I / delta``;
* ``"diagonal"`` -- ``P_0 = diag(d_1, ..., d_n)`` with positive entries drawn over many decades
  (no rotation: the off-diagonal entries are exactly 0).

``theta0``: ``"any"`` or ``"zero"`` (exactly 0).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from estimators.errors import InputError

__all__ = ["Profile", "P0_KINDS", "THETA0_KINDS", "parse_range"]

P0_KINDS = ("any", "scaled-identity", "diagonal")
THETA0_KINDS = ("any", "zero")


def parse_range(v: Any, name: str, lo: int = 1, hi: int = 64) -> tuple[int, int]:
    """``(lo, hi)`` from an int, a pair, or a string ``"2"`` / ``"1-3"`` / ``"1:3"``."""
    try:
        if isinstance(v, str):
            parts = v.replace(":", "-").split("-")
            if len(parts) not in (1, 2) or not all(x.strip().isdigit() for x in parts):
                raise ValueError
            a = int(parts[0])
            b = int(parts[-1])
        elif isinstance(v, int | np.integer) and not isinstance(v, bool):
            a = b = int(v)
        else:
            a, b = (int(x) for x in v)
    except (TypeError, ValueError):
        raise InputError(name, f"an integer or a range lo-hi within [{lo}, {hi}]", repr(v)) from None
    if not lo <= a <= b <= hi:
        raise InputError(name, f"an integer or a range lo-hi within [{lo}, {hi}]", repr(v))
    return a, b


@dataclass(frozen=True)
class Profile:
    """The cases an implementation supports.

    Attributes
    ----------
    n, p : (int, int)
        Ranges of the number of parameters and of outputs per measurement.
    P0 : str
        One of :data:`P0_KINDS`.
    theta0 : str
        One of :data:`THETA0_KINDS`.
    """

    n: tuple[int, int] = (1, 4)
    p: tuple[int, int] = (1, 3)
    P0: str = "any"
    theta0: str = "any"

    @classmethod
    def of(cls, *, n: Any = (1, 4), p: Any = (1, 3), P0: str = "any", theta0: str = "any") -> Profile:
        """A validated profile (``n``, ``p`` as ints, pairs or ``"lo-hi"`` strings)."""
        if P0 not in P0_KINDS:
            raise InputError("P0", f"one of {', '.join(P0_KINDS)}", repr(P0))
        if theta0 not in THETA0_KINDS:
            raise InputError("theta0", f"one of {', '.join(THETA0_KINDS)}", repr(theta0))
        return cls(parse_range(n, "n"), parse_range(p, "p"), P0, theta0)

    def contains(self, case: Any) -> str:
        """``""`` if the case is inside the profile, else the reason it is not."""
        if not self.n[0] <= case.n <= self.n[1]:
            return f"n = {case.n} outside the profile's n in [{self.n[0]}, {self.n[1]}]"
        if not self.p[0] <= case.p <= self.p[1]:
            return f"p = {case.p} outside the profile's p in [{self.p[0]}, {self.p[1]}]"
        P0 = case.P0
        if P0 is not None and self.P0 != "any":
            off = P0 - np.diag(np.diag(P0))
            if np.any(off != 0):
                return f"P_0 is not {self.P0} (nonzero off-diagonal entries)"
            d = np.diag(P0)
            if self.P0 == "scaled-identity":
                if np.any(d != d[0]):
                    return "P_0 is not a scaled identity (unequal diagonal)"
                m, _ = np.frexp(d[0])
                if m != 0.5:
                    return f"P_0 = c I with c = {d[0]!r} not a power of two (1/c would round)"
        if self.theta0 == "zero" and np.any(case.theta0 != 0):
            return "theta_0 is not zero"
        return ""

    def to_json(self) -> dict[str, Any]:
        return {"n": list(self.n), "p": list(self.p), "P0": self.P0, "theta0": self.theta0}

"""The mass-spring-damper of sections 4.7 and 6.6: its zero-order-hold discretisation in Arb.

``m x'' + b x' + k x = u`` with ``u`` the force (or, ``per_unit_mass``, ``u`` = force / m), output the
position ``x``, sampled with a zero-order hold of period ``T``: ``G(q) = (b0 q + b1) / (q^2 + a1 q + a2)``
from the Arb matrix exponential of the state matrix (certified).  The same computation as chapter 4's
claim on (4.27), shared here for chapter 6's (6.33).
"""

from __future__ import annotations

from collections.abc import Mapping
from fractions import Fraction
from typing import Any

import flint

from oracles.numerics.exact import to_fmpq

__all__ = ["zoh"]


def zoh(inputs: Mapping[str, Any], per_unit_mass: bool) -> dict[str, flint.arb]:
    """ZOH at period ``T`` of ``m x'' + b x' + k x = u`` (inputs ``m, k, b, T``): the coefficients
    ``b0, b1, a1, a2`` of ``(b0 q + b1) / (q^2 + a1 q + a2)``, with Arb at the working precision."""

    def a(v: Any) -> flint.arb:
        f = Fraction(v)
        return flint.arb(to_fmpq(f))

    m, k, bb, T = a(inputs["m"]), a(inputs["k"]), a(inputs["b"]), a(inputs["T"])
    A = flint.arb_mat([[0, 1], [-k / m, -bb / m]])
    Bv = flint.arb_mat([[0], [1 if per_unit_mass else 1 / m]])
    Ad = (A * T).exp()
    Bd = A.solve((Ad - flint.arb_mat([[1, 0], [0, 1]])) * Bv)
    return {
        "b0": Bd[0, 0],
        "b1": Ad[0, 1] * Bd[1, 0] - Ad[1, 1] * Bd[0, 0],
        "a1": -(Ad[0, 0] + Ad[1, 1]),
        "a2": Ad[0, 0] * Ad[1, 1] - Ad[0, 1] * Ad[1, 0],
    }

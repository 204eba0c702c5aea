"""Chapter 3's examples (sections 3.6 and 3.8-3.10): the printed parameter sets, the hypotheses of the
theorems they invoke and the first covariance update from the printed ``P_0 = 100 I``, shared by the
claims of ``ch3.ex1``-``ch3.ex3`` (the readings of their runs are in
:mod:`theorems.thesis.common.reconvergence`, which chapter 6 shares).
"""

from __future__ import annotations

from fractions import Fraction
from typing import Any

import sympy as sp

from theorems.engine.claims import Measure, Relation
from theorems.engine.sources import hypotheses_on
from theorems.thesis.ch3._bounded import EFRA_H, EFRA_V, MRLS_HA, MRLS_VA, NU, SIGMA_0, SIGMA_A, SIGMA_E

Q = Fraction

P0 = sp.Symbol("P0", real=True)

P0_VALUE = Q(100)  # "Let lambda = 0.999, P_0 = 100, and theta_0 = 0" (P_0 = 100 I)

MRLS_EX = (*MRLS_HA, ("(3.16) sigma(alpha) <= P_0", SIGMA_A <= P0), ("(3.16) P_0 <= sigma(0)", P0 <= SIGMA_0))

EFRA_EX = (*EFRA_H, ("(3.8) sigma <= P_0", SIGMA_E <= P0), ("(3.8) P_0 <= nu", P0 <= NU))

SETS = {
    "3.45": {"alpha": Q("0.99998"), "gamma": Q("1.001"), "delta": Q("1e-7"), "beta": Q("0.001")},
    "3.46": {"alpha": Q("0.999998"), "gamma": Q("1.001"), "delta": Q(1), "beta": Q("0.001")},
    "3.49": {"alpha": Q("0.375"), "gamma": Q("0.001"), "delta": Q("0.05"), "beta": Q("1.2525")},
    "3.50": {"alpha": Q("0.991"), "gamma": Q("1.001"), "delta": Q("0.00001"), "beta": Q("0.001")},
    "3.53": {"alpha": Q("0.375"), "gamma": Q("0.001"), "delta": Q("0.05"), "beta": Q("1.2525")},
    "3.54": {"alpha": Q("0.991"), "gamma": Q("1.001"), "delta": Q(1), "beta": Q("0.001")},
}


def printed_hypotheses(ctx: Any, algo: str, eq: str, label: str) -> Any:
    """Each hypothesis of the theorem the ``algo`` parameters (``eq``) invoke, on the printed numbers."""
    hyps, variables = (MRLS_EX, (*MRLS_VA, P0)) if algo == "MRLS" else (EFRA_EX, (*EFRA_V, P0))
    yield from hypotheses_on(ctx, hyps, variables, {**SETS[eq], "P0": P0_VALUE}, what=f"({eq}) with P_0 = 100")


# ---- the first step from P_0 = 100 I ------------------------------------------------------------------
def first_step_relation(algo: str):
    """v^T P_1 v on a unit v orthogonal to phi(0) (n = 4 >= 2), where the phi-terms of (3.10) (read with the outer
    product P phi^T phi P) and of (3.18) vanish: an upper bound of lambda_min(P_1), so a negative value shows that
    P_1 is not a covariance (not positive semidefinite), whatever the data."""

    def fn(b: Any, inp: Any) -> Measure:
        g, be, d, p0 = (b.num(inp[k]) for k in ("gamma", "beta", "delta", "P0"))
        v = (g * p0 if algo == "MRLS" else (1 + g) * p0) + be - d * p0 * p0
        return Measure(
            margin=v,
            test=">=0",
            quantities={"v^T P_1 v (v orthogonal to phi(0), |v| = 1), an upper bound of lambda_min(P_1)": v},
        )

    return fn


R_FIRST_M = Relation(
    "first-step-mrls",
    "P_1 from P_0 = 100 I by (3.18) is a covariance: v^T P_1 v >= 0 on a unit v orthogonal to phi(0)",
    first_step_relation("MRLS"),
)

R_FIRST_E = Relation(
    "first-step-efra",
    "P_1 from P_0 = 100 I by (3.10) (outer product) is a covariance: v^T P_1 v >= 0 on a unit v orthogonal to phi(0)",
    first_step_relation("EFRA"),
)

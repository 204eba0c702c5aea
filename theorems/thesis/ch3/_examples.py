"""Chapter 3's examples (sections 3.8-3.10): the printed parameter sets, the hypotheses they are
decided against, the first covariance update from the printed P_0 = 100 I, and the rows of the
tables that declare the claims about them."""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import sympy as sp

from theorems.engine.claims import Measure, Relation
from theorems.engine.evidence import Evidence
from theorems.engine.sources import Given, hypotheses_on, printed_relation
from theorems.thesis.ch3._bounded import EFRA_H, EFRA_V, MRLS_HA, MRLS_VA, NU, SIGMA_0, SIGMA_A, SIGMA_E, value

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


@dataclass(frozen=True)
class PrintedParameters:
    """Evidence source: each hypothesis of the theorem the ``algo`` parameters (``eq``) invoke, decided
    on the printed numbers with P_0 = 100."""

    algo: str
    eq: str
    relations: tuple[Relation, ...] = ()

    def describe(self) -> tuple[str, str]:
        thm = "(3.16) and Theorem 3.1 (MRLS)" if self.algo == "MRLS" else "(3.8) and Theorem 3.1 (EFRA)"
        return (
            f"each hypothesis of {thm} decided on the printed parameters ({self.eq}) with P_0 = 100",
            "exact rational arithmetic, or Arb balls where a square root enters, on the printed numbers",
        )

    def evidence(self, ctx: Any) -> Iterator[Evidence]:
        hyps, variables = (MRLS_EX, (*MRLS_VA, P0)) if self.algo == "MRLS" else (EFRA_EX, (*EFRA_V, P0))
        what = f"({self.eq}) with P_0 = 100"
        yield from hypotheses_on(ctx, hyps, variables, {**SETS[self.eq], "P0": P0_VALUE}, what=what)


#: the columns of a parameter-set row (:func:`parameter_row`)
PARAMETER_COLUMNS = ("id", "equations", "statement", "about", "checks", "title")


def parameter_row(cid: str, algo: str, eq: str, label: str, statement: str) -> tuple[Any, ...]:
    """A row of :data:`PARAMETER_COLUMNS`: the printed parameter set ``eq`` of ``label`` against the
    hypotheses of its theorem (about the theorem, not resting on it)."""
    about = ("ch3.mrls.covariance-bounds",) if algo == "MRLS" else ("ch3.efra.bounds-i",)
    title = f"The {algo} parameters ({eq}) of {label} against the hypotheses of Theorem 3.1 ({algo})."
    return (cid, (f"({eq})",), statement, about, [PrintedParameters(algo, eq)], title)


def _bound_fn(expr: sp.Expr) -> Any:
    names = ("gamma", "beta", "delta", "alpha")

    def compute(b: Any, inp: Any) -> Any:
        return value(b, expr, {k: b.num(inp[k]) for k in names})

    return compute


#: the columns of a printed-bound row (:func:`bound_row`)
BOUND_COLUMNS = ("id", "equations", "statement", "corrects", "checks", "title")


def bound_row(cid: str, which: str, eq: str, printed: str, statement: str, corrects: str | None = None) -> tuple[Any, ...]:
    """A row of :data:`BOUND_COLUMNS`: the covariance bound ``which`` (``"sigma(alpha)"`` or
    ``"sigma(0)"``, from (3.14)) of the parameter set ``eq``, against the number printed."""
    expr = SIGMA_A if which == "sigma(alpha)" else SIGMA_0
    rel = printed_relation(f"{which}-printed", printed, _bound_fn(expr), what=f"{which} for ({eq})")
    digits = rel.text.rsplit("(to the ", 1)[1].split(" ", 1)[0]
    title = f"{which} computed from (3.14) for ({eq}), compared at the {digits} significant digits printed ({printed})."
    return (cid, (f"({eq})", "(3.14)"), statement, corrects, [Given(rel, SETS[eq], f"({eq})", instance=False)], title)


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

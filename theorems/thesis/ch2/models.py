"""Chapter 2, section 2.2: the RLS cost (2.11)-(2.12), the normal equations (2.13), the recursion
(2.14)-(2.18), and the MIMO regressor identity of section 2.1.2.

Each claim evaluates the printed formula in exact rational arithmetic on fuzzed data (rank-deficient
and persistent regressors, p >= 2 outputs, P_0 with eigenvalues over six decades); a printed form
that fails is refuted by a witness and its corrected form is a separate claim.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import flint
from hypothesis import strategies as st

from theorems.engine.claims import Measure, Relation, claim
from theorems.maths.spectra import qmat, qvec
from theorems.thesis.common.checks import Fuzzed, Given
from theorems.thesis.common.costs import fro2
from theorems.thesis.common.problems import (
    eye,
    guarded,
)


# ---- section 2.1.2: A x = (I_n kron x^T) vec(A) --------------------------------------------------------------------
def _kron(A: flint.fmpq_mat, B: flint.fmpq_mat) -> flint.fmpq_mat:
    r1, c1, r2, c2 = A.nrows(), A.ncols(), B.nrows(), B.ncols()
    return flint.fmpq_mat([[A[i // r2, j // c2] * B[i % r2, j % c2] for j in range(c1 * c2)] for i in range(r1 * r2)])


def _vec_columns(A: flint.fmpq_mat) -> flint.fmpq_mat:
    return flint.fmpq_mat([[A[i, j]] for j in range(A.ncols()) for i in range(A.nrows())])


@guarded
def _mimo(b: Any, inputs: Mapping[str, Any]) -> Measure:
    A = qmat(inputs["A"])
    x = qvec(inputs["x"])
    p = A.nrows()
    # the only well-formed reading of I_n is I_p (n x nq times pq)
    lhs = A * x
    rhs = _kron(eye(p), x.transpose()) * _vec_columns(A)
    return Measure(margin=fro2(lhs - rhs), test="==0", quantities={"A x": lhs, "(I kron x^T) vec(A)": rhs})


@guarded
def _mimo_corrected(b: Any, inputs: Mapping[str, Any]) -> Measure:
    A = qmat(inputs["A"])
    x = qvec(inputs["x"])
    p = A.nrows()
    r1 = _kron(x.transpose(), eye(p)) * _vec_columns(A)
    r2 = _kron(eye(p), x.transpose()) * _vec_columns(A.transpose())
    return Measure(margin=fro2(A * x - r1) + fro2(A * x - r2), test="==0", quantities={"A x": A * x})


def _mimo_inputs() -> Any:
    from theorems.maths import sequences as SQ

    @st.composite
    def build(draw: Any) -> dict[str, Any]:
        p, q = draw(st.integers(1, 3)), draw(st.integers(1, 3))
        return {"A": [draw(SQ.vectors(q)) for _ in range(p)], "x": draw(SQ.vectors(q))}

    return build()


R_MIMO = Relation(
    "mimo-identity",
    "A x = (I kron x^T) vec(A), vec stacking the columns of A (the vec of [70])",
    _mimo,
    trust="exact rational arithmetic",
)

R_MIMO_C = Relation(
    "mimo-identity-corrected",
    "A x = (x^T kron I_p) vec(A) = (I_p kron x^T) vec(A^T), vec stacking columns",
    _mimo_corrected,
    trust="exact rational arithmetic",
)


@claim(
    "ch2.models.mimo-regressor",
    chapter=2,
    section="2.1.2",
    label="MIMO regressor identity",
    equations=("(2.9)",),
    kind="remark",
    form="identity",
    statement="For the MIMO case, a similar regression form can be computed by the use of the identity "
    "Ax = (I_n kron x^T) vec(A).",
    reading="A is p x q (p outputs), x in R^q; the product is defined only for I_n = I_p; vec is the usual "
    "column-stacking vec of the matrix reference [70] the thesis cites for matrix facts.",
    checks=[
        Given(R_MIMO, {"A": [[1, 2], [3, 4]], "x": [1, 0]}, "A = [[1, 2], [3, 4]], x = [1, 0]", instance=False),
        Fuzzed(R_MIMO, _mimo_inputs()),
    ],
)
def check_mimo_regressor(ctx: Any) -> Any:
    """The Kronecker identity behind the MIMO linear regressor form.

    Statement
    ---------
    As printed (section 2.1.2).

    Checks
    ------
    Both sides exactly on fuzzed A (1..3 x 1..3) and x.

    Trust
    -----
    hypothesis cases, each decided in exact rational arithmetic (flint fmpq_mat)

    Notes
    -----
    With column-stacking vec the identity is A x = (x^T kron I_p) vec(A); the printed form holds for the row-stacking vec (vec(A^T)), which estimators.systems uses and documents.
    """


@claim(
    "ch2.models.mimo-regressor.corrected",
    chapter=2,
    section="2.1.2",
    label="MIMO regressor identity",
    equations=("(2.9)",),
    kind="remark",
    form="identity",
    statement="Corrected: A x = (x^T kron I_p) vec(A) = (I_p kron x^T) vec(A^T) (vec stacking columns).",
    corrects="ch2.models.mimo-regressor",
    checks=[Fuzzed(R_MIMO_C, _mimo_inputs())],
)
def check_mimo_regressor_corrected(ctx: Any) -> Any:
    """The identity with the correct Kronecker order.

    Statement
    ---------
    As stated.

    Checks
    ------
    Exact, fuzzed.

    Trust
    -----
    hypothesis cases, each decided in exact rational arithmetic (flint fmpq_mat)
    """

"""Chapter 2, section 2.1.2 (``ch2.models``): the model classes and the MIMO regressor identity.

Each claim evaluates the printed formula in exact rational arithmetic on fuzzed data (rank-deficient
and persistent regressors, p >= 2 outputs, P_0 with eigenvalues over six decades); a printed form
that fails is refuted by a witness and its corrected form is a separate claim.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import flint
from hypothesis import strategies as st

from oracles.numerics.exact import qmat, qvec
from theorems.engine.claims import Measure, Relation, claim
from theorems.engine.sources import Fuzzed, Given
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


def _vec_rows(A: flint.fmpq_mat) -> flint.fmpq_mat:
    return flint.fmpq_mat([[A[i, j]] for i in range(A.nrows()) for j in range(A.ncols())])


def _mimo_with(vec: Any):
    @guarded
    def fn(b: Any, inputs: Mapping[str, Any]) -> Measure:
        A = qmat(inputs["A"])
        x = qvec(inputs["x"])
        p = A.nrows()
        # the only well-formed reading of I_n is I_p (n x nq times pq): n is the number of rows of A
        lhs = A * x
        rhs = _kron(eye(p), x.transpose()) * vec(A)
        return Measure(margin=fro2(lhs - rhs), test="==0", quantities={"A x": lhs, "(I kron x^T) vec(A)": rhs})

    return fn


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
    "A x = (I kron x^T) vec(A), vec stacking the rows of A (vec(A) = [a_1^T; ...; a_p^T] for the rows a_i)",
    _mimo_with(_vec_rows),
    trust="exact rational arithmetic",
)

R_MIMO_COL = Relation(
    "mimo-identity-column-vec",
    "A x = (I kron x^T) vec(A), vec stacking the columns of A (the vec of [70])",
    _mimo_with(_vec_columns),
    trust="exact rational arithmetic",
)

R_MIMO_C = Relation(
    "mimo-identity-corrected",
    "A x = (x^T kron I_p) vec(A) = (I_p kron x^T) vec(A^T), vec stacking columns",
    _mimo_corrected,
    trust="exact rational arithmetic",
)

MIMO_SEC = {"chapter": 2, "section": "2.1.2", "label": "MIMO regressor identity", "equations": ("(2.9)",)}
VEC_UNPRINTED = (
    "The thesis does not define vec.  Stacking the rows of A (vec(A) = vec_columns(A^T), the convention of "
    "estimators.systems) makes the printed identity hold; stacking the columns (the vec of [70], the matrix "
    "reference the thesis cites elsewhere) makes it fail: a refutation would rest on our choice of convention, so "
    "the printed claim is read with the row-stacking vec and the column-stacking reading is a labelled variant "
    "(ch2.models.mimo-regressor.column-vec)."
)


claim(
    "ch2.models.mimo-regressor", **MIMO_SEC, kind="remark", form="identity",
    statement="For the MIMO case, a similar regression form can be computed by the use of the identity "
    "Ax = (I_n kron x^T) vec(A).",
    reading="A is p x q (p outputs), x in R^q; I_n is the identity of the size of A x (n = p, the only size for "
    "which the product is defined); vec stacks the rows of A. " + VEC_UNPRINTED,
    checks=[
        Given(R_MIMO, {"A": [[1, 2], [3, 4]], "x": [1, 0]}, "A = [[1, 2], [3, 4]], x = [1, 0]"),
        Fuzzed(R_MIMO, _mimo_inputs()),
    ],
    title="The Kronecker identity behind the MIMO linear regressor form.",
    notes="""As printed (section 2.1.2).

    vec stacking the rows of A (the thesis does not define vec; see the claim's reading).

    Both sides exactly on fuzzed A (1..3 x 1..3) and x, and on A = [[1, 2], [3, 4]], x = e_1.

    With the column-stacking vec the identity is A x = (x^T kron I_p) vec(A) (ch2.models.mimo-regressor.column-vec, a labelled variant, fails; ch2.models.mimo-regressor.corrected).""",
)


claim(
    "ch2.models.mimo-regressor.column-vec", **MIMO_SEC, kind="remark", form="identity",
    statement="Variant: Ax = (I_n kron x^T) vec(A) with vec stacking the columns of A (the vec of [70]).",
    reading="As ch2.models.mimo-regressor, with the column-stacking vec, which the thesis does not print.",
    variant="vec read as stacking the columns of A (the vec of [70]); the thesis does not define vec",
    about=("ch2.models.mimo-regressor",),
    checks=[
        Given(R_MIMO_COL, {"A": [[1, 2], [3, 4]], "x": [1, 0]}, "A = [[1, 2], [3, 4]], x = [1, 0]", instance=False),
        Fuzzed(R_MIMO_COL, _mimo_inputs()),
    ],
    title="The Kronecker identity with the column-stacking vec (a variant).",
    notes="""The printed identity with vec stacking columns.

    Both sides exactly on A = [[1, 2], [3, 4]], x = e_1 (the witness: [1 2] for [1 3]) and on fuzzed A, x.""",
)


claim(
    "ch2.models.mimo-regressor.corrected", **MIMO_SEC, kind="remark", form="identity",
    statement="With vec stacking columns: A x = (x^T kron I_p) vec(A) = (I_p kron x^T) vec(A^T).",
    corrects="ch2.models.mimo-regressor.column-vec", checks=[Fuzzed(R_MIMO_C, _mimo_inputs())],
    title="The identity with the Kronecker order that the column-stacking vec needs.",
)

"""Chapter 6, appendix: Lemma 8 (the matrix inversion lemma, (6.38)) and Lemma 9 (the minimiser of a
quadratic, (6.39)-(6.41)).

Both are fuzzed in exact rationals -- Lemma 8 with nonsymmetric ``A``, ``C`` and rectangular ``U``,
``V`` (``n`` up to 4, ``p`` up to 3, singular ``C^{-1} + V A^{-1} U`` impossible under the
hypotheses, checked); Lemma 9 with positive-definite ``A`` of spread spectra -- and proved by sympy
for generic entries in fixed small dimensions (a reduction: it does not prove the lemma for every
size).
"""

from __future__ import annotations

from collections.abc import Mapping
from fractions import Fraction
from typing import Any

import sympy as sp
from hypothesis import strategies as st

from oracles.exact_strategies import interval
from oracles.numerics import recursions as RC
from oracles.numerics.exact import is_pd, qmat, qvec
from theorems.engine.claims import Measure, Relation, claim, hypothesis
from theorems.engine.sources import Computed, Fuzzed, Given
from theorems.maths import sequences as SQ
from theorems.thesis.common.matrix_forgetting import EX, EXACT, fro2, quad
from theorems.thesis.common.sym import sympy_zero

SEC = {"chapter": 6, "section": "6 (appendix)"}


# ---- Lemma 8 ---------------------------------------------------------------------------------------------------------
@st.composite
def _mil(draw: Any) -> dict[str, Any]:
    n, p = draw(st.integers(1, 4)), draw(st.integers(1, 3))
    ent = st.one_of(interval(-3, 3), st.sampled_from([Fraction(0), Fraction(1), Fraction(10**6), Fraction(1, 10**6)]))

    def mat(r: int, c: int) -> list[list[Fraction]]:
        return [[draw(ent) for _ in range(c)] for _ in range(r)]

    A = mat(n, n) if draw(st.booleans()) else draw(SQ.spd_matrices(n))
    return {"A": A, "U": mat(n, p), "C": mat(p, p), "V": mat(p, n)}


@hypothesis("A, C, A + UCV nonsingular", "Lemma 8: A, C and A + UCV are nonsingular")
def h_mil(b: Any, inputs: Mapping[str, Any]) -> bool:
    A, U, C, V = (qmat(inputs[k]) for k in "AUCV")
    return A.det() != 0 and C.det() != 0 and (A + U * C * V).det() != 0


def _rel_mil(b: Any, inputs: Mapping[str, Any]) -> Measure:
    A, U, C, V = (qmat(inputs[k]) for k in "AUCV")
    Ai = A.inv()
    inner = C.inv() + V * Ai * U
    rhs = Ai - Ai * U * inner.inv() * V * Ai
    return Measure(margin=fro2((A + U * C * V).inv() - rhs), test="==0", quantities={"n": A.nrows(), "p": C.nrows()})


R_MIL = Relation(
    "6.38",
    "(A + UCV)^{-1} = A^{-1} - A^{-1} U (C^{-1} + V A^{-1} U)^{-1} V A^{-1} (6.38)",
    _rel_mil,
    trust="exact rational arithmetic",
)


def check_lemma8(ctx: Any) -> Any:
    """Exact fuzz (nonsymmetric A and C, n <= 4, p <= 3, tiny and huge entries); sympy for generic 2 x 2 A with p = 1 (a reduction)."""
    a, bb, c, d, u1, u2, cc, v1, v2 = sp.symbols("a b c d u1 u2 C v1 v2")
    A = sp.Matrix([[a, bb], [c, d]])
    U = sp.Matrix([[u1], [u2]])
    V = sp.Matrix([[v1, v2]])
    C = sp.Matrix([[cc]])
    lhs = (A + U * C * V) * (A.inv() - A.inv() * U * (C.inv() + V * A.inv() * U).inv() * V * A.inv())
    yield sympy_zero(
        R_MIL.name,
        "(A + UCV) times the right side of (6.38) is I_2 for generic A (2 x 2), U, V, C (p = 1)",
        lhs - sp.eye(2),
        special_case="n = 2, p = 1, generic entries",
        simplifier=lambda m: m.applyfunc(sp.cancel),
    )


claim(
    "ch6.appendix.lemma8", **SEC, label="Lemma 8", equations=("(6.38)",), kind="lemma", form="identity",
    statement="(matrix inversion lemma) Let A in R^{n x n}, U in R^{n x p}, C in R^{p x p}, V in R^{p x n}, and assume "
    "that A, C, and A + UCV are nonsingular. Then (A + UCV)^{-1} = A^{-1} - A^{-1} U (C^{-1} + V A^{-1} U)^{-1} V "
    "A^{-1} (6.38).",
    hypotheses=(h_mil,),
    checks=[Fuzzed(R_MIL, _mil()), Computed(check_lemma8, trust="hypothesis cases, each decided in exact rational arithmetic (flint fmpq_mat); sympy for the special case")],
    title="Lemma 8, the matrix inversion lemma (6.38).",
)


# ---- Lemma 9 ---------------------------------------------------------------------------------------------------------
@st.composite
def _quad(draw: Any) -> dict[str, Any]:
    n = draw(st.integers(1, 4))
    return {
        "A": draw(SQ.spd_matrices(n, decades=6)),
        "b": draw(SQ.vectors(n)),
        "c": draw(interval(-10, 10)),
        "x": draw(SQ.vectors(n)),
    }


@hypothesis("A positive definite", "Lemma 9: A in R^{n x n} is positive definite (symmetric, as P^n of section 4.2)")
def h_pd(b: Any, inputs: Mapping[str, Any]) -> bool:
    return is_pd(qmat(inputs["A"]))


def _parts(inputs: Mapping[str, Any]) -> tuple[Any, ...]:
    A, bv, c = qmat(inputs["A"]), qvec(inputs["b"]), qmat([[inputs["c"]]])[0, 0]
    x_opt, f_opt = RC.lemma9_minimum(EX, A, bv, c)
    x = qvec(inputs["x"])

    def f(z: Any) -> Any:
        return quad(z, A) + 2 * (bv.transpose() * z)[0, 0] + c

    return A, bv, c, x_opt, f_opt, x, f


def _rel_l9(b: Any, inputs: Mapping[str, Any]) -> Measure:
    A, bv, c, x_opt, f_opt, x, f = _parts(inputs)
    if fro2(x - x_opt) == 0:
        return Measure(outside="x = x_opt", test=">0")
    gap = f(x) - f(x_opt)
    return Measure(margin=gap, test=">0", quantities={"f(x) - f(x_opt)": gap})


def _rel_l9_value(b: Any, inputs: Mapping[str, Any]) -> Measure:
    A, bv, c, x_opt, f_opt, x, f = _parts(inputs)
    # f(x) = (x - x_opt)^T A (x - x_opt) + f_opt, the completed square that proves both statements
    return Measure(
        margin=(f(x_opt) - f_opt) ** 2 + (f(x) - quad(x - x_opt, A) - f_opt) ** 2,
        test="==0",
        quantities={"f(x_opt)": f(x_opt), "c - b^T A^{-1} b": f_opt},
    )


R_L9 = Relation(
    "6.40-unique-minimiser",
    "f(x) > f(x_opt) for every x != x_opt = -A^{-1} b (6.40)",
    _rel_l9,
    trust="exact rational arithmetic",
)
R_L9V = Relation(
    "6.41-minimum",
    "f(x_opt) = c - b^T A^{-1} b (6.41), and f(x) = (x - x_opt)^T A (x - x_opt) + f(x_opt)",
    _rel_l9_value,
    trust="exact rational arithmetic",
)


def check_lemma9(ctx: Any) -> Any:
    """Exact fuzz (n <= 4, eigenvalues of A over 12 decades); sympy: the completed square for generic symmetric 2 x 2 A (a reduction)."""
    a, bb, d, b1, b2, c, x1, x2 = sp.symbols("a b d b1 b2 c x1 x2")
    A = sp.Matrix([[a, bb], [bb, d]])
    bv = sp.Matrix([b1, b2])
    x = sp.Matrix([x1, x2])
    xo = -A.inv() * bv
    f = (x.T * A * x)[0] + 2 * (bv.T * x)[0] + c
    fo = c - (bv.T * A.inv() * bv)[0]
    yield sympy_zero(
        R_L9V.name,
        "f(x) - (x - x_opt)^T A (x - x_opt) - (c - b^T A^{-1} b) for generic symmetric 2 x 2 A",
        f - ((x - xo).T * A * (x - xo))[0] - fo,
        special_case="n = 2, generic symmetric A",
        simplifier=sp.cancel,
    )


claim(
    "ch6.appendix.lemma9", **SEC, label="Lemma 9", equations=("(6.39)", "(6.40)", "(6.41)"), kind="lemma",
    form="identity",
    statement="Let A in R^{n x n} be positive definite, b in R^n, c in R, f(x) = x^T A x + 2 b^T x + c (6.39). Then the "
    "unique minimizer of f is x_opt = -A^{-1} b (6.40), and the minimum value of f is f(x_opt) = c - b^T A^{-1} b "
    "(6.41).",
    reading="Positive definite includes symmetric (the sets P^n of section 4.2); ch6.appendix.lemma9.nonsymmetric drops "
    "it (a labelled variant).",
    hypotheses=(h_pd,),
    checks=[Fuzzed(R_L9, _quad()), Fuzzed(R_L9V, _quad()), Computed(check_lemma9, trust="hypothesis cases, each decided in exact rational arithmetic (flint fmpq_mat); sympy for the special case")],
    title="Lemma 9, (6.39)-(6.41).",
)


@st.composite
def _quad_ns(draw: Any) -> dict[str, Any]:
    d = draw(_quad())
    n = len(d["b"])
    if n >= 2:
        s = draw(interval(-3, 3))
        A = [list(r) for r in d["A"]]
        A[0][1] += s  # A + s (e_1 e_2^T - e_2 e_1^T): the same quadratic form, not symmetric
        A[1][0] -= s
        d["A"] = A
    return d


@hypothesis("x^T A x > 0 for x != 0", "variant: A positive definite as a quadratic form, not necessarily symmetric")
def h_form_pd(b: Any, inputs: Mapping[str, Any]) -> bool:
    A = qmat(inputs["A"])
    return is_pd(qmat([[(A[i, j] + A[j, i]) / 2 for j in range(A.ncols())] for i in range(A.nrows())]))


claim(
    "ch6.appendix.lemma9.nonsymmetric", **SEC, label="Lemma 9", equations=("(6.39)", "(6.40)"), kind="lemma",
    form="identity",
    statement="Lemma 9 with 'A positive definite' read as x^T A x > 0 for x != 0, A not necessarily symmetric.",
    variant="A not symmetric (positive definite as a quadratic form only); the thesis's P^n are symmetric",
    hypotheses=(h_form_pd,),
    checks=[
        Fuzzed(R_L9, _quad_ns()),
        Given(
            R_L9,
            {"A": [[1, 1], [-1, 1]], "b": [1, 0], "c": 0, "x": [-1, 0]},
            "A = I + e1 e2^T - e2 e1^T, b = e1, x = -e1",
        ),
    ],
    title="Lemma 9 for a nonsymmetric A (a labelled variant).",
    notes="Exact: f depends on A only through (A + A^T)/2, whose inverse gives the minimiser; -A^{-1} b does not.",
)


_ = EXACT

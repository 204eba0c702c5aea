"""The number backends: exact conversions, ball enclosures, decisions, and certification.

Enclosure tests follow mpmath's interval tests: inputs are exact (strings or rationals), the value
is computed independently in plain Python rationals, and every ball must contain it.
"""

from __future__ import annotations

import math
from fractions import Fraction as F

import flint
import mpmath
import numpy as np
import pytest

from oracles.numerics.backends import (
    ArbBackend,
    ExactBackend,
    MpmathBackend,
    PrecisionNotReached,
    SingularError,
    UndecidableError,
    backend,
    certify,
    resolve,
)
from oracles.numerics.exact import parse_exact


def fraction_solve(A: list[list[F]], b: list[F]) -> list[F]:
    """Gauss-Jordan in Python Fractions: an independent exact solver."""
    n = len(A)
    M = [row[:] + [b[i]] for i, row in enumerate(A)]
    for j in range(n):
        piv = next(i for i in range(j, n) if M[i][j] != 0)
        M[j], M[piv] = M[piv], M[j]
        M[j] = [x / M[j][j] for x in M[j]]
        for i in range(n):
            if i != j:
                M[i] = [a - M[i][j] * c for a, c in zip(M[i], M[j])]
    return [M[i][n] for i in range(n)]


def contains(ball: flint.arb, q: F) -> bool:
    return ArbBackend(prec=53).encloses(ball, q)


# -- parse_exact ---------------------------------------------------------------------------------
@pytest.mark.parametrize(
    "text, value",
    [
        ("0.1", F(1, 10)),
        ("-1.25e-3", F(-1, 800)),
        (" 3/4 ", F(3, 4)),
        ("-7/14", F(-1, 2)),
        ("1E2", F(100)),
        (".5", F(1, 2)),
        ("5.", F(5)),
    ],
)
def test_parse_exact_reads_decimal_and_rational_strings(text, value):
    assert parse_exact(text) == value


@pytest.mark.parametrize("bad", ["1+1", "__import__('os')", "0x10", "1/0", "nan", "inf", "", "1/2/3", "2**3"])
def test_parse_exact_rejects_anything_else(bad):
    with pytest.raises(ValueError):
        parse_exact(bad)


def test_parse_exact_floats_are_their_binary_value():
    assert parse_exact(0.1) == F(0.1) != F(1, 10)
    assert parse_exact(np.float64(2.5)) == F(5, 2)
    for bad in (math.nan, math.inf, True):
        with pytest.raises(ValueError):
            parse_exact(bad)


def test_parse_exact_reads_mpf_and_exact_balls_but_not_inexact_ones():
    ctx = mpmath.MPContext()
    ctx.prec = 200
    assert parse_exact(ctx.mpf(3) / 8) == F(3, 8)
    assert parse_exact(flint.arb(0.375)) == F(3, 8)
    with pytest.raises(ValueError):
        parse_exact(flint.arb(1) / 3)


@pytest.mark.parametrize("name", ["mpmath", "arb", "exact"])
def test_floats_convert_exactly_in_every_backend(name):
    b = backend(name, 30)
    with b.scope():
        for x in (0.1, -1e-300, 2.0**-1074, 1.7976931348623157e308, 123456789.123):
            v = b.num(x)
            assert b.to_fraction(v) == F(x)
            assert b.rad(v) == 0.0


# -- enclosures ----------------------------------------------------------------------------------
def test_arb_solve_encloses_the_exact_solution_of_a_decimal_system():
    A_txt = [["0.1", "2.5", "-1/3"], ["4", "0.001", "7.25"], ["-2/7", "1e-3", "3.3"]]
    b_txt = ["1", "-0.2", "1/9"]
    exact = fraction_solve([[parse_exact(x) for x in r] for r in A_txt], [parse_exact(x) for x in b_txt])
    for prec in (53, 100, 300):
        ab = ArbBackend(prec=prec)
        with ab.scope():
            x = ab.solve(ab.matrix(A_txt), ab.column(b_txt))
            assert all(contains(x[i, 0], exact[i]) for i in range(3))
            assert ab.rel_radius(x) < 2.0 ** (-prec + 20)


def test_arb_inverse_of_the_hilbert_matrix_encloses_its_integer_inverse():
    n = 6
    H = [[F(1, i + j + 1) for j in range(n)] for i in range(n)]
    cols = [fraction_solve(H, [F(int(i == j)) for i in range(n)]) for j in range(n)]
    ab = ArbBackend(prec=120)
    with ab.scope():
        Hi = ab.inv(ab.matrix([[f"{q.numerator}/{q.denominator}" for q in r] for r in H]))
        assert all(contains(Hi[i, j], cols[j][i]) for i in range(n) for j in range(n))
        assert all(cols[j][i].denominator == 1 for i in range(n) for j in range(n))


def test_arb_sqrt_encloses_the_high_precision_value():
    ab = ArbBackend(prec=150)
    ctx = mpmath.MPContext()
    ctx.prec = 600
    with ab.scope():
        s = ab.sqrt(ab.num("2"))
        lo, hi = F(ab.to_fraction(s.lower())), F(ab.to_fraction(s.upper()))
        assert contains(s * s, F(2))
    assert lo < parse_exact(ctx.sqrt(2)) < hi


@pytest.mark.parametrize("digits", [20, 50, 100])
def test_mpmath_and_arb_agree_with_exact_to_their_precision(digits):
    rng = np.random.default_rng(digits)
    A = rng.standard_normal((4, 4)) + 4 * np.eye(4)
    y = rng.standard_normal(4)
    ex = ExactBackend()
    xe = [ex.to_fraction(v) for v in ex.vector(ex.solve(ex.matrix(A), ex.column(y)))]
    for name in ("mpmath", "arb"):
        b = backend(name, digits)
        with b.scope():
            x = [b.to_fraction(v) for v in b.vector(b.solve(b.matrix(A), b.column(y)))]
        rel = max(abs(p - q) / abs(q) for p, q in zip(x, xe))
        assert rel < F(10) ** (-digits + 3)


# -- decisions -----------------------------------------------------------------------------------
def test_overlapping_balls_are_undecidable_not_guessed():
    ab = ArbBackend(prec=64)
    with ab.scope():
        x = ab.num("0.1")
        d = x * 3 - ab.num("0.3")
        with pytest.raises(UndecidableError):
            ab.is_positive(d)
        with pytest.raises(UndecidableError):
            ab.is_zero(d)
        assert ab.is_zero(ab.num(0.5) - ab.num(0.5))
        with pytest.raises(SingularError):
            ab.div(ab.num(1), d)
        m = ab.min(x, ab.num("1/10"))  # continuous: enclosed without deciding
        assert contains(m, F(1, 10))


def test_positive_definiteness_is_decided_exactly():
    ex = ExactBackend()
    assert ex.is_positive_definite(ex.matrix([[2, 1], [1, 2]]))
    assert not ex.is_positive_definite(ex.matrix([[1, 2], [2, 1]]))
    assert not ex.is_positive_definite(ex.matrix([[1, 1], [1, 1]]))
    assert ex.is_positive_semidefinite(ex.matrix([[1, 1], [1, 1]]))
    assert not ex.is_positive_semidefinite(ex.matrix([[0, 1], [1, 0]]))
    ab = ArbBackend(prec=64)
    with ab.scope():
        with pytest.raises(UndecidableError):  # on the boundary of the cone, given as balls
            ab.is_positive_semidefinite(ab.matrix([["1/3", "1/3"], ["1/3", "1/3"]]))


def test_pinv_satisfies_the_moore_penrose_conditions_exactly():
    ex = ExactBackend()
    A = ex.matrix([[1, 2, 3], [2, 4, 6], [1, 0, 1], [0, 2, 2]])  # rank 2
    Ap, rank = ex.pinv(A)
    assert rank == 2
    assert ex.mul(ex.mul(A, Ap), A) == A
    assert ex.mul(ex.mul(Ap, A), Ap) == Ap
    assert ex.T(ex.mul(A, Ap)) == ex.mul(A, Ap)
    assert ex.T(ex.mul(Ap, A)) == ex.mul(Ap, A)
    assert ex.pinv(ex.zeros(2, 2)) == (ex.zeros(2, 2), 0)


def test_arb_pinv_decides_rank_only_with_exact_zeros_or_given_pivots():
    ab = ArbBackend(prec=100)
    with ab.scope():
        A = ab.matrix([[1, 2], [2, 4]])  # exact small integers: exact zero pivot
        Ap, rank = ab.pinv(A)
        assert rank == 1 and contains(Ap[0, 0], F(1, 25))
        B = ab.matrix([["1/3", "2/3"], ["2/3", "4/3"]])  # rank 1, but as balls
        with pytest.raises(UndecidableError):
            ab.pinv(B)
        Bp, rank = ab.pinv(B, pivots=[0])
        assert rank == 1 and contains(Bp[1, 1], F(12, 25))


def test_lambda_max_in_each_backend():
    ab = ArbBackend(prec=100)
    with ab.scope():
        assert contains(ab.lambda_max(ab.matrix([[2, 1], [1, 2]])), F(3))
    ex = ExactBackend()
    assert ex.lambda_max(ex.matrix([[1, 2], [2, 4]])) == 5
    with pytest.raises(ArithmeticError):
        ex.lambda_max(ex.matrix([[2, 1], [1, 2]]))
    mp = MpmathBackend(30)
    assert abs(mp.lambda_max(mp.matrix([[2, 1], [1, 2]])) - 3) < 1e-25


def test_singular_matrices_are_reported():
    for name in ("mpmath", "arb", "exact"):
        b = backend(name)
        with b.scope():
            S = b.matrix([[1, 2], [2, 4]])
            with pytest.raises(SingularError):
                b.solve(S, b.eye(2))
            assert not b.is_nonsingular(S)
            assert b.is_nonsingular(b.eye(2))


# -- precision scopes and certification ----------------------------------------------------------
def test_scopes_leave_global_precision_alone():
    before_flint, before_mp = flint.ctx.prec, mpmath.mp.dps
    b = ArbBackend(prec=500)
    with b.scope():
        assert flint.ctx.prec == 500
    MpmathBackend(80).num("0.1")
    assert flint.ctx.prec == before_flint and mpmath.mp.dps == before_mp


def test_certify_raises_precision_until_the_target_is_met():
    def fn(b):  # (1 + 1e-60) - 1 loses ~200 bits to cancellation
        return (b.num("1") + b.num("1e-60")) - b.num("1")

    c = certify(fn, target=1e-30, start_prec=64)
    assert c.rel_radius <= 1e-30 and c.prec > 64
    assert [p for p, _ in c.attempts][-1] == c.prec and len(c.attempts) >= 2
    assert contains(c.value, F(1, 10**60))


def test_certify_reports_what_it_could_not_decide():
    with pytest.raises(PrecisionNotReached) as info:
        certify(lambda b: b.is_positive(b.num("0.1") * 3 - b.num("0.3")) and b.num(1), max_prec=512)
    assert "UndecidableError" in info.value.reason and info.value.prec == 512
    with pytest.raises(PrecisionNotReached) as info:
        certify(lambda b: b.inv(b.matrix([["1/3", "1"], ["1", "3"]])), max_prec=256)
    assert "SingularError" in info.value.reason
    assert info.value.attempts and info.value.achieved == math.inf


def test_backend_by_name_and_instance():
    assert resolve("exact").exact and resolve("arb", 30).prec == 110
    b = MpmathBackend(40)
    assert resolve(b) is b
    with pytest.raises(ValueError):
        resolve("float")

"""The exact layer (``oracles.numerics.exact``) on random and edge inputs, against independent oracles.

The layer replaced copies in ``theorems.maths.spectra``, ``oracles.excitation.linalg``,
``theorems.engine.numeric`` (``min_eig``, ``is_psd_exact``, ``to_float``), the chapter helpers of
chapters 3, 7 and 8 and ``thesis/common`` (``fq``, ``fl``, ``is_pd``, ``psd_exact``, ``rmax``, ...)
and ``oracles.numerics.reference.matrix`` (``_ball_pd``).  Before they were deleted, a version of
this file compared each copy with its replacement on these inputs (commit "oracles.numerics.exact:
one exact layer ..."): equal values of the same type, equal balls (midpoint and radius), with these
documented differences -- a matrix that is not symmetric is neither positive semidefinite nor
definite (``spectra.is_psd`` raised ``ValueError``, ``linalg.is_psd``/``is_pd`` and
``is_psd_exact`` read one triangle); the ``lambda_min`` ball of a ``1 x 1`` rational matrix is its
entry (as ``min_eig`` gave it; ``ch8._sgd.lmin(..., exact=False)`` gave a ball); the ``fq`` copies
read strings with ``Fraction()``, the layer with the grammar of ``parse_exact``.

Here the layer is checked against what does not share its code: numpy's ``eigvalsh`` where the
spectrum is well separated from 0, principal minors, traces and determinants, orthogonality.
"""

from __future__ import annotations

import itertools
from fractions import Fraction

import flint
import numpy as np
import pytest

from oracles.numerics import exact as X
from oracles.numerics.backends import UndecidableError as BackendUndecidable


# -- inputs ---------------------------------------------------------------------------------------------
def _rat(rng: np.random.Generator, scale: int) -> Fraction:
    return Fraction(int(rng.integers(-scale, scale + 1)), int(rng.integers(1, scale + 1)))


def symmetric_cases(seed: int = 0, count: int = 120) -> list[list[list[Fraction]]]:
    """Random rational symmetric matrices, n = 1..4: Gram matrices (PSD, often PD), rank-deficient
    Gram matrices (PSD, singular), indefinite ones, tiny and huge scales, plus edge cases."""
    rng = np.random.default_rng(seed)
    out: list[list[list[Fraction]]] = []
    for t in range(count):
        n = 1 + t % 4
        kind = t % 5
        scale = Fraction(1) if t % 7 else Fraction(10) ** int(rng.integers(-40, 40))
        if kind in (0, 1):
            r = n if kind == 0 else max(1, n - 1)
            Xr = [[_rat(rng, 9) for _ in range(n)] for _ in range(r)]
            A = [
                [sum((Xr[k][i] * Xr[k][j] for k in range(r)), Fraction(0)) * scale for j in range(n)] for i in range(n)
            ]
        else:
            A = [[Fraction(0)] * n for _ in range(n)]
            for i in range(n):
                for j in range(i + 1):
                    A[i][j] = A[j][i] = _rat(rng, 7) * scale
        out.append(A)
    F = Fraction
    out += [
        [[F(0)]],
        [[F(1)]],
        [[F(-1)]],
        [[F(0), F(0)], [F(0), F(0)]],
        [[F(1), F(1)], [F(1), F(1)]],  # PSD, singular
        [[F(1), F(2)], [F(2), F(1)]],  # indefinite
        [[F(2), F(1)], [F(1), F(2)]],  # PD, rational eigenvalues 1, 3
        [[F(1), F(0)], [F(0), F(10) ** -300]],  # PD, a tiny eigenvalue
        [[F(1), F(0)], [F(0), -(F(10) ** -300)]],  # indefinite by a tiny eigenvalue
        [[F(1, 3), F(1, 7), F(0)], [F(1, 7), F(1, 5), F(1, 11)], [F(0), F(1, 11), F(1, 2)]],
    ]
    return out


NONSYMMETRIC = [
    [[Fraction(1), Fraction(2)], [Fraction(0), Fraction(1)]],
    [[Fraction(2), Fraction(-1)], [Fraction(1), Fraction(2)]],  # complex eigenvalues 2 +- i
    [
        [Fraction(1), Fraction(1), Fraction(0)],
        [Fraction(0), Fraction(1), Fraction(0)],
        [Fraction(0), Fraction(0), Fraction(1)],
    ],
]


def outcome(fn, *args, **kw):
    """``("ok", value)`` or ``("raises", kind)`` (the two UndecidableError classes read as one)."""
    try:
        return "ok", fn(*args, **kw)
    except X.UndecidableError:
        return "raises", "UndecidableError"
    except (ValueError, TypeError, ArithmeticError) as exc:
        return "raises", type(exc).__name__


def _same(a, b) -> bool:
    """Equal values of the same kind; balls equal as balls (midpoint and radius)."""
    if isinstance(a, flint.arb) or isinstance(b, flint.arb):
        return isinstance(a, flint.arb) and isinstance(b, flint.arb) and a.mid() == b.mid() and a.rad() == b.rad()
    return type(a) is type(b) and a == b


def _ball_cases(prec: int) -> list[flint.arb_mat]:
    out = []
    with flint.ctx.workprec(prec):
        for A in symmetric_cases(1, 60):
            M = flint.arb_mat([[flint.arb(flint.fmpq(v.numerator, v.denominator)) for v in r] for r in A])
            out.append(M)
            n = M.nrows()
            R = flint.arb_mat(n, n)
            for i in range(n):
                for j in range(n):
                    R[i, j] = M[i, j] + flint.arb(0, 2.0**-40)  # wider balls (mirrored entries still equal)
            out.append(R)
    return out


CASES = symmetric_cases()


# -- definiteness ---------------------------------------------------------------------------------------
def _minors_psd(A: list[list[Fraction]], strict: bool) -> bool:
    """Every principal minor >= 0 (PSD), or every leading principal minor > 0 (PD, Sylvester)."""
    n = len(A)
    if strict:
        return all(X.qmat([r[:k] for r in A[:k]]).det() > 0 for k in range(1, n + 1))
    return all(
        X.qmat([[A[i][j] for j in idx] for i in idx]).det() >= 0
        for r in range(1, n + 1)
        for idx in itertools.combinations(range(n), r)
    )


def test_definiteness_is_decided_exactly_as_principal_minors_decide_it():
    for A in CASES:
        Q = X.qmat(A)
        assert X.is_symmetric(A) and X.is_symmetric(Q) and X.is_symmetric(X.qrows(A))
        assert X.is_psd(A) == X.is_psd(Q) == X.is_psd(X.qrows(A)) == _minors_psd(A, strict=False)
        assert X.is_pd(A) == X.is_pd(Q) == _minors_psd(A, strict=True)
        assert X.is_pd(A) == (X.is_psd(A) and Q.det() != 0)
        for alpha in (Fraction(0), Fraction(1, 3), Fraction(-2), A[0][0]):
            shifted = [[A[i][j] - (alpha if i == j else 0) for j in range(len(A))] for i in range(len(A))]
            assert (
                X.loewner_ge(A, alpha)
                == X.is_psd(shifted)
                == X.loewner_le(X.qmat([[alpha * (i == j) for j in range(len(A))] for i in range(len(A))]), A)
            )


def test_a_matrix_that_is_not_symmetric_is_neither_psd_nor_pd():
    for A in NONSYMMETRIC:
        assert not X.is_symmetric(A) and not X.is_psd(A) and not X.is_pd(A)
        with pytest.raises(ValueError):
            X.eigenvalues(A)
        with pytest.raises(ValueError):
            X.eigenvalue_balls(A)
    with flint.ctx.workprec(64):
        near = flint.arb_mat([[1, 2], [flint.arb(2) + flint.arb(0, 0.5), 1]])  # the mirrored balls overlap
        assert X.is_symmetric(near)
        apart = flint.arb_mat([[1, 2], [3, 1]])
        assert not X.is_symmetric(apart) and not X.is_pd(apart) and not X.is_psd(apart)


def test_ball_definiteness_agrees_with_the_exact_decision_or_says_undecidable():
    for M, A in zip(_ball_cases(128), [A for A in symmetric_cases(1, 60) for _ in range(2)]):
        with flint.ctx.workprec(128):
            got = outcome(X.is_pd, M)
            assert got == ("ok", X.is_pd(A)) or got == ("raises", "UndecidableError")
            ldl = X.pd_certified(M)
            assert ldl is None or ldl == X.is_pd(A)


# -- spectra ----------------------------------------------------------------------------------------------
def test_eigenvalues_are_exact_where_rational_and_match_trace_determinant_and_numpy():
    for A in CASES:
        Q = X.qmat(A)
        ev = X.eigenvalues(A)
        n = len(A)
        assert len(ev) == n
        mids = [flint.arb(e).mid() if isinstance(e, flint.fmpq) else e.mid() for e in ev]
        assert all(a >= b for a, b in zip(mids, mids[1:])), "largest first"
        with flint.ctx.workprec(200):
            tr, det = flint.arb(0), flint.arb(1)
            for e in ev:
                tr, det = tr + e, det * e
            assert tr.contains(flint.arb(sum((Q[i, i] for i in range(n)), flint.fmpq(0))))
            assert det.contains(flint.arb(Q.det()))
        if all(isinstance(e, flint.fmpq) for e in ev):
            assert X.lam_min(A) == ev[-1] and X.lam_max(A) == ev[0]
        F = np.array([[float(v) for v in r] for r in A])
        if np.all(np.isfinite(F)) and np.max(np.abs(F)) < 1e100:
            w = np.linalg.eigvalsh(F)
            assert abs(X.to_float(ev[-1]) - w[0]) <= 1e-9 * max(1.0, np.max(np.abs(w)))
        for i in range(1, n + 1):
            assert _same(X.lam(A, i), ev[i - 1])
        with pytest.raises(IndexError):
            X.lam(A, n + 1)


def test_ball_extremes_enclose_the_exact_ones():
    for prec in (64, 128):
        with flint.ctx.workprec(prec):
            for A in CASES:
                Q = X.qmat(A)
                lo, hi = X.lam_min(Q, exact=False), X.lam_max(Q, exact=False)
                if Q.nrows() == 1:
                    assert lo == hi == Q[0, 0], "the entry of a 1 x 1 matrix, exactly"
                    continue
                for ball, ex in ((lo, X.lam_min(Q)), (hi, X.lam_max(Q))):
                    assert ball.overlaps(flint.arb(ex) if isinstance(ex, flint.fmpq) else ex)
                    if isinstance(ex, flint.fmpq):
                        assert ball.contains(flint.arb(ex))
                M = X.to_arb(Q)
                assert _same(X.lam_min(M), lo) and _same(X.lam_max(M), hi)
                assert all(isinstance(e, flint.arb) for e in X.eigenvalue_balls(Q))


def test_lambda_min_bounds_bracket_lambda_min():
    for A in CASES:
        lo, hi = X.lambda_min_bounds(A)
        m = X.lam_min(A)
        with flint.ctx.workprec(200):
            mb = flint.arb(m) if isinstance(m, flint.fmpq) else m
            assert not (mb < flint.arb(X.to_fmpq(lo))) and not (mb > flint.arb(X.to_fmpq(hi)))
        assert isinstance(lo, Fraction) and isinstance(hi, Fraction) and lo <= hi
        if X.is_psd(A):
            assert lo >= 0 or X.lam_min(A) < 1  # a PSD matrix's bound is 0 at worst (or the float estimate)
    for x in (0.0, 1e-300, -3.7, 2.0**60, 1 / 3):
        q = X.short_rational_below(x)
        assert q <= Fraction(x) and (x == 0 or abs(q - Fraction(x)) <= abs(Fraction(x)) * Fraction(1, 2**38))


def test_cayley_is_orthogonal_and_rational():
    rng = np.random.default_rng(3)
    for n in range(1, 5):
        for _ in range(10):
            skew = [Fraction(int(rng.integers(-5, 6)), int(rng.integers(1, 5))) for _ in range(n * (n - 1) // 2)]
            Q = X.cayley(skew, n)
            eye = flint.fmpq_mat(n, n)
            for i in range(n):
                eye[i, i] = 1
            assert Q.transpose() * Q == eye


# -- conversions and comparisons -----------------------------------------------------------------------------
def test_conversions_are_exact_and_read_every_exact_number():
    import sympy as sp

    values = [0, 1, -7, 2**200, Fraction(1, 3), Fraction(-5, 2**80), "0.1", "-1.25e-3", "3/4", " 7 / 9 ", 0.1, -2.5]
    for v in values:
        f = X.parse_exact(v)
        q = X.to_fmpq(v)
        assert isinstance(f, Fraction) and isinstance(q, flint.fmpq) and X.parse_exact(q) == f
        assert str(q) == str(f), "the exact text p/q is the same for both"
    assert X.parse_exact(flint.fmpq(-(2**300), 3)) == Fraction(-(2**300), 3)
    assert X.parse_exact(flint.fmpz(12)) == 12 and X.parse_exact(flint.arb(5) / 4) == Fraction(5, 4)
    assert X.parse_exact(sp.Rational(-3, 7)) == Fraction(-3, 7) and X.parse_exact(sp.Integer(4)) == 4
    for bad in ("1e100000", "x", "1/0", float("nan"), True, "1_000", flint.arb(1) / 3, sp.sqrt(2)):
        with pytest.raises(ValueError):
            X.parse_exact(bad)
    assert X.to_float(flint.fmpq(1, 3)) == 1 / 3 and X.to_float(flint.arb(2) / 3) == 2 / 3
    assert X.to_float(flint.fmpq(10**400, 3)) == float("inf") and X.to_float(flint.fmpq(-(10**400), 7)) == -float("inf")
    assert X.to_float(Fraction(2, 7)) == 2 / 7
    assert X.UndecidableError is BackendUndecidable, "one error class for the layer and the backends"


def test_certified_comparisons_decide_or_say_undecidable():
    with flint.ctx.workprec(64):
        third, wide = flint.arb(1) / 3, flint.arb(0, 1)
        assert X.less(flint.fmpq(1, 3), flint.fmpq(1, 2)) and not X.less(flint.fmpq(1, 2), flint.fmpq(1, 2))
        assert X.less(third, Fraction(1, 2)) and not X.less(Fraction(1, 2), third)
        assert outcome(X.less, wide, 0) == ("raises", "UndecidableError")
        assert X.rmax([flint.fmpq(1), flint.fmpq(-2)]) == 1 and X.rmin([flint.fmpq(1), flint.fmpq(-2)]) == -2
        top = X.rmax([third, flint.fmpq(1, 5)])
        assert top.contains(third) and not top.contains(flint.arb(1) / 5)
        assert X.rmin([wide, third]).contains(flint.arb(-1))
        assert X.arb_ge([[2, 0], [0, 2]], 1) is True and X.arb_ge([[2, 0], [0, 2]], 3) is False
        assert X.arb_ge([[1, 0], [0, 1]], 1) is False, "an exact zero pivot is decided"
        assert X.arb_ge(flint.arb_mat([[flint.arb(1, 0.5)]]), 1) is None, "a pivot straddling 0 is not"

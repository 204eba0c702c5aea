"""The exact layer (``oracles.numerics.exact``) against the copies it replaces, on random and edge inputs.

Every function the layer replaces is compared with its replacement on the same inputs: exact
results must be equal (same value, same type), ball results the same balls (midpoint and radius).
Where an old copy disagreed with the others outside its domain (a matrix that is not symmetric),
the new function follows the documented rule -- not symmetric is neither positive semidefinite nor
definite -- and the test states which copy that changes.
"""

from __future__ import annotations

import itertools
from fractions import Fraction

import flint
import numpy as np
import pytest

from oracles.numerics import exact as X
from oracles.numerics.backends import UndecidableError as OldUndecidable

UNDECIDABLE = (X.UndecidableError, OldUndecidable)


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
    except UNDECIDABLE:
        return "raises", "UndecidableError"
    except (ValueError, TypeError, ArithmeticError) as exc:
        return "raises", type(exc).__name__


def same_outcome(a, b) -> bool:
    if a[0] != b[0]:
        return False
    return a[1] == b[1] if a[0] == "raises" else _same(a[1], b[1])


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


# -- old against new: the copies being replaced ------------------------------------------------------------
def test_spectra_copy_agrees_exactly():
    from theorems.maths import spectra as S

    for A in CASES:
        assert S.qmat(A) == X.qmat(A)
        assert S.to_fractions(S.qmat(A)) == X.to_fractions(X.qmat(A))
        assert S.is_symmetric(S.qmat(A)) == X.is_symmetric(A)
        assert S.is_psd(A) == X.is_psd(A)
        old, new = S.eigenvalues(A), X.eigenvalues(A)
        assert len(old) == len(new) and all(_same(a, b) for a, b in zip(old, new))
        assert _same(S.lam_min(A), X.lam_min(A)) and _same(S.lam_max(A), X.lam_max(A))
        for i in range(1, len(A) + 1):
            assert _same(S.lam(A, i), X.lam(A, i))
        v = [r[0] for r in A]
        assert S.qvec(v) == X.qvec(v) and S.sqnorm(v) == X.sqnorm(v)
    for A, B in zip(CASES, CASES[1:]):
        if len(A) == len(B):
            assert S.loewner_le(A, B) == X.loewner_le(A, B)


def test_excitation_linalg_copy_agrees_exactly():
    from oracles.excitation import linalg as L

    for A in CASES:
        Q = L.qmat(A)
        assert Q == X.qrows(A) == X.qrows(X.qmat(A))
        assert L.is_symmetric(Q) == X.is_symmetric(Q)
        assert L.is_psd(Q) == X.is_psd(Q) == X.is_psd(A)
        assert L.is_pd(Q) == X.is_pd(Q)
        for alpha in (Fraction(0), Fraction(1, 3), Fraction(-2), Q[0][0]):
            assert L.loewner_ge(Q, alpha) == X.loewner_ge(Q, alpha)
        assert L.lambda_min_bounds(Q) == X.lambda_min_bounds(Q)
        for prec in (64, 128):
            assert L.arb_ge(Q, Fraction(1, 2), prec=prec) == X.arb_ge(Q, Fraction(1, 2), prec=prec)
        with flint.ctx.workprec(96):
            a, b = L.to_arb(Q), X.to_arb(Q)
            assert all(_same(a[i, j], b[i, j]) for i in range(a.nrows()) for j in range(a.ncols()))
    for x in (0.0, 1e-300, -3.7, 2.0**60, 1 / 3):
        assert L.short_rational_below(x) == X.short_rational_below(x)


def test_definiteness_copies_agree_exactly():
    from theorems.engine.numeric import is_psd_exact
    from theorems.thesis.ch7 import _excitation as E7
    from theorems.thesis.ch8 import _sgd
    from theorems.thesis.common import matrix_forgetting as MF

    for A in CASES:
        Q = X.qmat(A)
        assert is_psd_exact(Q) == X.is_psd(Q)
        assert E7.psd_exact(Q) == X.is_psd(Q) and E7.pd_exact(Q) == X.is_pd(Q)
        assert MF.is_pd(Q) == X.is_pd(Q) == _sgd.is_pd(Q)
    for M in _ball_cases(128):
        with flint.ctx.workprec(128):
            try:
                old = _sgd.is_pd(M)
            except UNDECIDABLE:
                old = "undecided"
            try:
                new = X.is_pd(M)
            except UNDECIDABLE:
                new = "undecided"
            assert old == new


def test_definiteness_of_a_matrix_that_is_not_symmetric():
    """Not symmetric: neither PSD nor PD.  This is what ``MF.is_pd``, ``E7.psd_exact``/``pd_exact``
    answered already; ``spectra.is_psd`` raised ValueError, ``linalg.is_psd``/``is_pd`` and
    ``is_psd_exact`` read one triangle (and could answer True)."""
    from theorems.thesis.ch7 import _excitation as E7
    from theorems.thesis.common import matrix_forgetting as MF

    for A in NONSYMMETRIC:
        Q = X.qmat(A)
        assert not X.is_symmetric(A) and not X.is_psd(A) and not X.is_pd(A)
        assert not MF.is_pd(Q) and not E7.psd_exact(Q) and not E7.pd_exact(Q)
        with pytest.raises(ValueError):
            X.eigenvalues(A)
        with pytest.raises(ValueError):
            X.eigenvalue_balls(A)
    with flint.ctx.workprec(64):
        far = flint.arb_mat([[1, 2], [flint.arb(2) + flint.arb(0, 0.5), 1]])  # the mirrored balls overlap
        assert X.is_symmetric(far)
        apart = flint.arb_mat([[1, 2], [3, 1]])
        assert not X.is_symmetric(apart) and not X.is_pd(apart)


def test_ball_eigenvalue_copies_agree_exactly():
    from oracles.numerics.backends import ArbBackend
    from theorems.engine.numeric import min_eig
    from theorems.thesis.ch3 import _bounded
    from theorems.thesis.ch8 import _sgd

    for prec in (64, 128, 256):
        b = ArbBackend(prec=prec)
        with b.scope():
            for M in _ball_cases(prec):
                new_min, new_max = outcome(X.lam_min, M), outcome(X.lam_max, M)
                assert same_outcome(outcome(min_eig, b, M), new_min)
                assert same_outcome(outcome(_bounded.lam_min, b, M), new_min)
                assert same_outcome(outcome(_sgd.lmin, M), new_min)
                assert same_outcome(outcome(_sgd.lmax, M), new_max)
                old_max = outcome(b.lambda_max, M)
                if M.nrows() > 1 and old_max[0] == "ok" and new_max[0] == "ok":
                    # ArbBackend.lambda_max picked the larger ball when decided, the others take the Arb max
                    assert (
                        old_max[1].overlaps(new_max[1])
                        and new_max[1].contains(old_max[1])
                        or _same(old_max[1], new_max[1])
                    )
                lo = outcome(_bounded.lam_max, b, M)
                assert lo[0] == new_max[0] and (lo[0] == "raises" or lo[1].overlaps(new_max[1]))
            for A in CASES:
                Q = X.qmat(A)
                assert same_outcome(outcome(min_eig, b, Q), outcome(X.lam_min, Q, exact=False))
                ball_min = outcome(X.lam_min, Q, exact=False)
                if Q.nrows() > 1:
                    assert same_outcome(outcome(_sgd.lmin, Q, exact=False), ball_min)
                else:  # the entry of a 1 x 1 matrix, as min_eig gave it (_sgd.lmin gave its ball)
                    assert ball_min == ("ok", Q[0, 0]) and _sgd.lmin(Q, exact=False).contains(Q[0, 0])
                exact_min = outcome(X.lam_min, Q)
                if all(isinstance(e, flint.fmpq) for e in X.eigenvalues(Q)):
                    assert same_outcome(outcome(_sgd.lmin, Q), exact_min)


def test_conversion_copies_agree_exactly():
    from oracles.numerics import backends as B
    from theorems.engine import numeric as N
    from theorems.thesis.ch8 import _sgd
    from theorems.thesis.common import matrix_forgetting as MF
    from theorems.thesis.common import problems as PR

    values = [0, 1, -7, 2**200, Fraction(1, 3), Fraction(-5, 2**80), "0.1", "-1.25e-3", "3/4", "7/9", 0.1, -2.5]
    for v in values:
        assert B.parse_exact(v) == X.parse_exact(v)
        q = X.to_fmpq(v)
        assert q == PR.fq(v) == _sgd.fq(v) == MF.fq(v) and isinstance(q, flint.fmpq)
    # the fq copies read strings with Fraction(): the grammar of parse_exact is the rule now (it also
    # reads spaces around "/" and refuses bools, underscores and over-long strings)
    assert X.to_fmpq(" 7 / 9 ") == flint.fmpq(7, 9)
    for v in (True, "1_000"):
        assert outcome(X.to_fmpq, v)[0] == "raises" and outcome(PR.fq, v)[0] == "ok"
    for v in (flint.fmpq(3, 4), flint.fmpq(-(2**300), 3), flint.fmpz(12), flint.arb(5) / 4):
        assert X.parse_exact(v) == B.parse_exact(v)
    for bad in ("1e100000", "x", "1/0", float("nan"), True):
        with pytest.raises(ValueError):
            B.parse_exact(bad)
        with pytest.raises(ValueError):
            X.parse_exact(bad)
    floats = [
        flint.fmpq(1, 3),
        flint.fmpq(10**400, 3),
        flint.fmpq(-(10**400), 7),
        flint.arb(2) / 3,
        0.25,
        3,
        Fraction(2, 7),
    ]
    for v in floats:
        assert N.to_float(v) == X.to_float(v) == PR.fl(v)
    assert X.to_fmpq(flint.fmpz(5)) == 5


def test_certified_comparisons_copies_agree_exactly():
    from theorems.thesis.ch8 import _sgd
    from theorems.thesis.common import problems as PR

    with flint.ctx.workprec(64):
        third = flint.arb(1) / 3
        wide = flint.arb(0, 1)
        vals = [flint.fmpq(1, 3), flint.fmpq(1, 2), third, Fraction(1, 4), 0, wide]
        for x, y in itertools.product(vals, vals):
            assert same_outcome(outcome(_sgd.below, x, y), outcome(X.less, x, y)), (x, y)
        for vs in ([flint.fmpq(1), flint.fmpq(-2)], [third, flint.fmpq(1, 5)], [wide, third]):
            assert _same(PR.rmax(vs), X.rmax(vs)) and _same(PR.rmin(vs), X.rmin(vs))


def test_ldl_ball_copy_agrees_exactly():
    from oracles.numerics.reference.matrix import _ball_pd

    for M in _ball_cases(64):
        with flint.ctx.workprec(64):
            assert _ball_pd(M) == (X.pd_certified(M) is True)

"""Hypothesis strategies of exact inputs that reach the edges of the hypotheses (the claims' inputs).

Every strategy yields :class:`fractions.Fraction` values (floats convert exactly), so a case is an
exact input that the engine decides rigorously and a witness can store exactly.  Edges are reached
on purpose, not by luck: each interval strategy mixes uniform values, values within ``2**-k`` of
either end (``k`` up to 60), the ends themselves where closed, and simple rationals.
"""

from __future__ import annotations

from fractions import Fraction

from hypothesis import strategies as st

from oracles.numerics.exact import cayley, qmat, to_fractions

__all__ = ["interval", "unit", "positive", "row", "rows", "spread_spd", "eigen_spd"]


def _frac(x: float) -> Fraction:
    return Fraction(x)


def interval(
    lo: Fraction | float | int,
    hi: Fraction | float | int,
    *,
    lo_closed: bool = False,
    hi_closed: bool = False,
    max_k: int = 60,
) -> st.SearchStrategy[Fraction]:
    """Rationals in the interval between ``lo`` and ``hi``, reaching both ends."""
    lo, hi = Fraction(lo), Fraction(hi)
    if not lo < hi:
        raise ValueError(f"empty interval ({lo}, {hi})")
    w = hi - lo
    parts = [
        st.floats(0, 1, exclude_min=True, exclude_max=True, allow_subnormal=False).map(lambda u: lo + w * _frac(u)),
        st.integers(1, max_k).map(lambda k: lo + w / 2**k),
        st.integers(1, max_k).map(lambda k: hi - w / 2**k),
        st.integers(1, 12).flatmap(
            lambda q: st.integers(1, q - 1).map(lambda p: lo + w * Fraction(p, q)) if q > 1 else st.just(lo + w / 2)
        ),
    ]
    if lo_closed:
        parts.append(st.just(lo))
    if hi_closed:
        parts.append(st.just(hi))
    return st.one_of(parts)


def unit(*, closed: bool = False) -> st.SearchStrategy[Fraction]:
    """A fraction in (0, 1) (or [0, 1]) reaching both ends."""
    return interval(0, 1, lo_closed=closed, hi_closed=closed)


def positive(lo_exp: int = -12, hi_exp: int = 12) -> st.SearchStrategy[Fraction]:
    """Positive rationals, log-uniform over ``10**lo_exp .. 10**hi_exp``, plus simple values."""
    return st.one_of(
        st.floats(lo_exp, hi_exp).map(lambda e: Fraction(10.0**e)),
        st.sampled_from([Fraction(1), Fraction(1, 2), Fraction(2), Fraction(1, 10), Fraction(10)]),
        st.integers(lo_exp, hi_exp).map(lambda e: Fraction(10) ** e),
    )


def _entry(scale_exp: int) -> st.SearchStrategy[Fraction]:
    return st.one_of(
        st.floats(-1, 1).map(_frac),
        st.integers(-3, 3).map(Fraction),
        st.floats(-scale_exp, scale_exp).flatmap(
            lambda e: st.sampled_from([-1, 1]).map(lambda s: Fraction(s * 10.0**e))
        ),
    )


def row(n: int, *, scale_exp: int = 6, allow_zero: bool = True) -> st.SearchStrategy[list[Fraction]]:
    """A regressor row of length ``n``: tiny, huge, sparse (rank-deficient directions) or zero."""
    dense = st.lists(_entry(scale_exp), min_size=n, max_size=n)
    sparse = st.tuples(st.integers(0, n - 1), _entry(scale_exp)).map(
        lambda t: [t[1] if i == t[0] else Fraction(0) for i in range(n)]
    )
    scaled = st.tuples(dense, st.integers(-scale_exp, scale_exp)).map(
        lambda t: [x * Fraction(10) ** t[1] for x in t[0]]
    )
    parts = [dense, sparse, scaled]
    if allow_zero:
        parts.append(st.just([Fraction(0)] * n))
    return st.one_of(parts)


def rows(p: int, n: int, **kw) -> st.SearchStrategy[list[list[Fraction]]]:
    """A ``p x n`` regressor: ``p`` rows from :func:`row` (rank deficiency when rows repeat)."""
    return st.one_of(
        st.lists(row(n, **kw), min_size=p, max_size=p),
        row(n, **kw).map(lambda r: [list(r) for _ in range(p)]),
    )


def spread_spd(n: int, lo: Fraction, hi: Fraction) -> st.SearchStrategy[list[list[Fraction]]]:
    """Symmetric matrices with spectrum in ``[lo, hi]``: ``Q diag(d) Q^T`` for a rational
    orthogonal ``Q`` (Cayley transform of a skew matrix), eigenvalues reaching both ends."""
    return eigen_spd(n, lo, hi).map(lambda t: t[0])


def eigen_spd(
    n: int, lo: Fraction, hi: Fraction
) -> st.SearchStrategy[tuple[list[list[Fraction]], list[Fraction], list[list[Fraction]]]]:
    """``(A, d, Q)``: a matrix of :func:`spread_spd` with its eigenvalues ``d`` and orthonormal
    rational eigenvectors (the columns of ``Q``, returned as its rows ``Q[i]`` = column ``i``), so a
    strategy can excite exactly one eigendirection -- e.g. the smallest, where a regressor along it
    meets a covariance that is large in every other direction."""
    lo, hi = Fraction(lo), Fraction(hi)
    eig = interval(lo, hi, lo_closed=True, hi_closed=True)

    @st.composite
    def build(draw):
        d = [draw(eig) for _ in range(n)]
        skew_entries = draw(
            st.lists(st.integers(-3, 3).map(Fraction), min_size=n * (n - 1) // 2, max_size=n * (n - 1) // 2)
        )
        A, Q = _rotate(d, skew_entries, n)
        return A, d, Q

    return build()


def _rotate(d: list[Fraction], skew: list[Fraction], n: int) -> tuple[list[list[Fraction]], list[list[Fraction]]]:
    # (I - S)^{-1} (I + S) = (I + S)(I - S)^{-1}: the Cayley transform of the skew matrix -S
    Q = cayley([-v for v in skew], n)
    A = Q * qmat([[d[i] if i == j else 0 for j in range(n)] for i in range(n)]) * Q.transpose()
    return to_fractions(A), to_fractions(Q.transpose())

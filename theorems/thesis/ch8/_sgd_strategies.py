"""Chapter 8: hypothesis strategies of exact data at the edges of the hypotheses (quadratic costs (A4)
and least-squares costs (8.13)), for the claims of :mod:`theorems.thesis.ch8`."""

from __future__ import annotations

from collections.abc import Sequence
from fractions import Fraction
from typing import Any

from hypothesis import strategies as st

from oracles import exact_strategies as S
from oracles.numerics.exact import to_float as fl


# ---- strategies (exact data at the edges of the hypotheses) ---------------------------------------------------------
def rank_one(v: Sequence[Fraction], s: Fraction = Fraction(1)) -> list[list[Fraction]]:
    """``s v v^T`` (rank one, ``lambda_max = s ||v||^2`` rational)."""
    return [[s * a * c for c in v] for a in v]


_SMALL = st.one_of(
    st.integers(-3, 3).map(Fraction),
    st.sampled_from([Fraction(1, 2), Fraction(-1, 3), Fraction(1, 10**6), Fraction(10**3)]),
)


@st.composite
def _direction(draw: Any, n: int) -> list[Fraction]:
    v = [draw(_SMALL) for _ in range(n)]
    if all(x == 0 for x in v):
        v[draw(st.integers(0, n - 1))] = Fraction(1)
    return v


@st.composite
def rational_basis(draw: Any, n: int, barely: bool) -> list[list[Fraction]]:
    """A rational basis: orthonormal (Cayley transform), or -- ``barely`` -- with the second
    direction nearly parallel to the first (``q_1 + eps q_2``, eps down to 1e-9)."""
    _, _, Qrows = draw(S.eigen_spd(n, Fraction(1), Fraction(2)))
    if barely and n >= 2:
        eps = draw(st.sampled_from([Fraction(1, 10**k) for k in (1, 3, 6, 9)]))
        Qrows = [list(Qrows[0]), [a + eps * c for a, c in zip(Qrows[0], Qrows[1])], *Qrows[2:]]
    return [list(q) for q in Qrows]


_SCALE = st.sampled_from([Fraction(1), Fraction(2), Fraction(1, 3), Fraction(1, 1000), Fraction(1000)])


@st.composite
def direction_slots(draw: Any, n: int, slots: int) -> list[int]:
    """Direction indices for ``slots >= n`` places, every direction at least once, shuffled."""
    idx = list(range(n)) + [draw(st.integers(0, n - 1)) for _ in range(slots - n)]
    return draw(st.permutations(idx))


@st.composite
def psd_block(draw: Any, n: int, L: int, barely: bool) -> list[list[list[Fraction]]]:
    """``L`` PSD matrices whose sum is positive definite, each exciting a proper subset of the
    directions of a rational basis when ``L >= 2`` (rank-deficient costs), with scales from 1e-3 to
    1e3; ``barely``: two directions nearly parallel, so the block sum is only just positive definite."""
    basis = draw(rational_basis(n, barely))
    parts = draw(direction_slots(n, max(n, L)))
    support: list[set[int]] = [set() for _ in range(L)]
    for t, i in enumerate(parts):
        support[t % L].add(i)
    out = []
    for j in range(L):
        M = [[Fraction(0)] * n for _ in range(n)]
        for i in support[j]:
            s = draw(_SCALE)
            for a in range(n):
                for c in range(n):
                    M[a][c] += s * basis[i][a] * basis[i][c]
        out.append(M)
    return out


def _cs() -> st.SearchStrategy[Fraction]:
    """``c_k`` in ``(0, 1]``: the boundary ``c = 1`` of (8.12)/(8.14), tiny and generic values."""
    return st.one_of(st.just(Fraction(1)), S.interval(0, 1, hi_closed=True), st.just(Fraction(1, 10**6)))


@st.composite
def quadratic_inputs(
    draw: Any, n: tuple[int, int] = (1, 3), L: tuple[int, int] = (1, 3), periods: tuple[int, int] = (1, 2)
) -> dict[str, Any]:
    """One period of quadratic costs inside the hypotheses of Theorem 13: rank-deficient ``A_k``
    (nonzero), ``mu_k = c_k / lambda_max(A_k)`` reaching the (8.12) boundary, blocks of length ``L``
    jointly exciting (barely, sometimes)."""
    nn = draw(st.integers(*n))
    LL = draw(st.integers(*L))
    m = draw(st.integers(*periods))
    As: list[Any] = []
    for _ in range(m):
        As += draw(psd_block(nn, LL, draw(st.booleans())))
    As = [A if any(x != 0 for r in A for x in r) else rank_one([Fraction(1)] * nn) for A in As]
    return {"As": As, "cs": [draw(_cs()) for _ in As], "L": LL}


@st.composite
def ls_inputs(
    draw: Any,
    n: tuple[int, int] = (1, 3),
    p: tuple[int, int] = (1, 2),
    L: tuple[int, int] = (1, 3),
    ell_max: int = 3,
    blocks: tuple[int, int] = (1, 2),
    w0_below: bool = False,
) -> dict[str, Any]:
    """One period of least-squares data (8.13) inside the hypotheses of Theorem 14 (corrected):
    rank-deficient ``phi_k`` (rows along directions of a rational basis, two nearly parallel ones
    when "barely" exciting), blocks of length ``L >= ceil(n/p)`` that jointly excite every
    direction, windows ``l_k`` up to ``ell_max``, weights ``W_{k,i} >= xi I_p`` from ``xi`` (the
    boundary) to ``1000 xi``, the rule ``mu_k = c_k / lambda_max(A_k)`` with ``c_k`` at the (8.14)
    boundary ``c_k = 1``.  ``blocks``: blocks per period (many: a long non-periodic horizon);
    ``w0_below``: ``W_{k,0}`` drawn between ``xi/1000`` and ``xi`` (what the printed range of Theorem 14
    allows, its lower bound covering only ``1 <= i <= l_k``)."""
    pp = draw(st.integers(*p))
    nn = draw(st.integers(n[0], min(n[1], pp * L[1])))
    LL = draw(st.integers(max(L[0], -(-nn // pp)), L[1]))
    T = LL * draw(st.integers(*blocks))
    xi = draw(st.sampled_from([Fraction(1), Fraction(1, 100), Fraction(1, 10**6)]))
    phis: list[Any] = []
    for _ in range(T // LL):
        basis = draw(rational_basis(nn, draw(st.booleans())))
        slots = draw(direction_slots(nn, LL * pp))
        for j in range(LL):
            scales = draw(st.lists(_SCALE, min_size=pp, max_size=pp))
            phis.append([[scales[r] * x for x in basis[slots[j * pp + r]]] for r in range(pp)])
    ell = [draw(st.integers(0, ell_max)) for _ in range(T)]
    top = max(ell) + 1
    weight = st.one_of(
        st.just([[xi if i == j else Fraction(0) for j in range(pp)] for i in range(pp)]),  # W = xi I, the boundary
        st.sampled_from([2, 1000]).flatmap(lambda r: S.spread_spd(pp, xi, xi * r)),
    )
    below = S.spread_spd(pp, xi / 1000, xi / 2)
    Ws = [[draw(below if (w0_below and i == 0) else weight) for i in range(top)] for _ in range(T)]
    return {"phis": phis, "ell": ell, "Ws": Ws, "cs": [draw(_cs()) for _ in range(T)], "L": LL, "xi": xi}


def float_slack(x: Any) -> float:
    """A float for the fuzzer's target only (never a decision)."""
    return fl(x)

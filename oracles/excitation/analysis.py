"""Structural facts about a :class:`~oracles.excitation.sequences.Family`, computed without search.

Both the deciders and the independent checker reduce the definitions of chapter 7 to a few facts
per term, all decided exactly here:

* the weight's monomial bounds ``l <= w <= u`` (:func:`oracles.excitation.series.bounds`; ``l``
  nonincreasing on the reals);
* the pattern's period ``T`` and period sum ``A = sum_{s < T} M_s`` (any ``T`` consecutive indices
  of a ``fixed``/``cycle`` pattern sum to ``A``), and for a ``rotation`` the Krylov sum
  ``sum_{i < n} R^i M R^{-i}``, whose null space is exactly the set of ``x`` with
  ``x^T R^i M R^{-i} x = 0`` for every ``i`` (the smallest ``R``-invariant subspace containing
  ``range(M)`` is spanned by ``n`` steps, Cayley-Hamilton);
* for a direction ``x``, an upper bound of ``q_x(k) = x^T S_k x`` term by term
  (:func:`quad_bounds`), and the sums ``sum_k q_x(k)`` and ``sum_k (k + 1) q_x(k)`` bounded above
  (:func:`direction_sum`) -- the convergence facts behind the refutations of (7.15), WPE and
  GPE-2 -- and whether every term's share of ``q_x`` vanishes along windows (:func:`vanishing`) --
  the refutation of PE.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from functools import lru_cache

from oracles.excitation import grammar as G
from oracles.excitation import linalg as L
from oracles.excitation import series as SR
from oracles.excitation.sequences import Family, Term

__all__ = [
    "TermInfo",
    "term_info",
    "span_matrix",
    "QuadBound",
    "quad_bounds",
    "direction_sum",
    "vanishing",
    "pulse_degree",
]


@dataclass(frozen=True)
class TermInfo:
    """What the deciders know about one term.

    Attributes
    ----------
    index : int
    term : Term
    lower, upper : MonoSum or None
        Bounds of the weight in the term's own index (``k``, held ``repeat`` steps; or ``m``).
    how : str
        How the bounds were proved.
    period : int or None
        Period of a ``fixed``/``cycle`` pattern.
    block : QMat or None
        Its period sum ``A``.
    degree : int or None
        Degree of the pulse positions.
    """

    index: int
    term: Term
    lower: SR.MonoSum | None
    upper: SR.MonoSum | None
    how: str
    period: int | None
    block: L.QMat | None
    degree: int | None

    @property
    def kind(self) -> str:
        return self.term.kind

    @property
    def positive(self) -> bool:
        """The weight is proved positive at every index (a nonzero monomial lower bound)."""
        return self.lower is not None and not self.lower.is_zero


def pulse_degree(t: Term) -> int:
    return len(t.positions) - 1


@lru_cache(maxsize=256)
def term_info(f: Family) -> tuple[TermInfo, ...]:
    """The :class:`TermInfo` of every term of ``f``."""
    out = []
    for i, t in enumerate(f.terms):
        if t.kind == "initial":
            out.append(TermInfo(i, t, None, None, "", None, None, None))
            continue
        b = t.bounds
        pat = t.pattern
        assert pat is not None
        out.append(
            TermInfo(
                i,
                t,
                None if b is None else b.lower,
                None if b is None else b.upper,
                "" if b is None else b.how,
                pat.period,
                pat.block(),
                pulse_degree(t) if t.kind == "pulse" else None,
            )
        )
    return tuple(out)


def span_matrix(info: TermInfo, n: int) -> L.QMat | None:
    """A PSD matrix whose null space is ``{x : x^T M(i) x = 0 for every index i}`` of the term's
    pattern (``None`` for ``direction`` patterns and initial terms)."""
    t = info.term
    if t.kind == "initial" or t.pattern is None:
        return None
    if t.pattern.kind in ("fixed", "cycle"):
        return info.block
    if t.pattern.kind == "rotation":
        return t.pattern.rotation_block(n)
    return None


@dataclass(frozen=True)
class QuadBound:
    """An upper bound of one term's share of ``q_x(k) = x^T S_k x``.

    ``zero``: the share is identically zero; otherwise ``upper`` bounds ``q`` as a function of the
    term's own index (weight and pattern together), ``None`` when no bound is known.  ``values``:
    the exact shares of an initial term.
    """

    zero: bool
    upper: SR.MonoSum | None
    how: str
    values: tuple[Fraction, ...] = ()


def _dot_expr(x: tuple[Fraction, ...], dirs: tuple[G.Expr, ...]) -> G.Expr:
    out: G.Expr | None = None
    for c, d in zip(x, dirs):
        if c == 0:
            continue
        term = G.const(c) * d
        out = term if out is None else out + term
    return out if out is not None else G.const(0)


def _is_zero_expr(e: G.Expr, var: str) -> bool:
    """Whether ``e`` is identically zero (sympy ``simplify``; a symbolic decision)."""
    import sympy as sp

    try:
        return bool(sp.simplify(G.to_sympy(e)) == 0)
    except Exception:  # noqa: BLE001 - sympy failing is "not proved"
        return False


def quad_bounds(f: Family, x: tuple[Fraction, ...]) -> list[QuadBound]:
    """Per term, an upper bound of its share of ``x^T S_k x`` (see :class:`QuadBound`)."""
    out = []
    nx = sum((c * c for c in x), Fraction(0))
    for info in term_info(f):
        t = info.term
        if t.kind == "initial":
            vals = tuple(L.quad(M, x) for M in t.values)
            out.append(QuadBound(all(v == 0 for v in vals), SR.ZERO, "exact (initial matrices)", vals))
            continue
        pat = t.pattern
        assert pat is not None
        if pat.kind in ("fixed", "cycle"):
            gam = [L.quad(M, x) for M in pat.mats]
            gmax = max(gam)
            if gmax == 0:
                out.append(QuadBound(True, SR.ZERO, "x^T M x = 0 for every matrix of the pattern (exact)"))
                continue
            up = None if info.upper is None else info.upper.scale(gmax)
            out.append(QuadBound(False, up, f"max_s x^T M_s x = {gmax} (exact) times the weight's bound"))
            continue
        if pat.kind == "rotation":
            K = pat.rotation_block(f.n)
            if L.quad(K, x) == 0:
                out.append(QuadBound(True, SR.ZERO, "x is orthogonal to the R-orbit of range(M) (exact Krylov sum)"))
                continue
            g = L.trace(pat.mats[0]) * nx
            up = None if info.upper is None else info.upper.scale(g)
            out.append(QuadBound(False, up, f"x^T R^i M R^-i x <= tr(M) |x|^2 = {g}"))
            continue
        # direction pattern: q = w * (x . d)^2 as one closed form
        dot = _dot_expr(x, pat.dirs)
        if _is_zero_expr(dot, t.var):
            out.append(QuadBound(True, SR.ZERO, "x . d(i) = 0 identically (sympy simplify)"))
            continue
        if t.kind == "smooth" and t.repeat != 1:
            out.append(QuadBound(False, None, "a direction pattern with repeat > 1 is not analysed"))
            continue
        assert t.weight is not None
        q = t.weight * G.Bin("^", dot, G.const(2))
        b = SR.bounds(q, t.var)
        out.append(QuadBound(False, None if b is None else b.upper, "" if b is None else f"w (x . d)^2: {b.how}"))
    return out


def direction_sum(f: Family, x: tuple[Fraction, ...], *, weighted: bool) -> tuple[Fraction | None, list[str]]:
    """An upper bound of ``sum_k q_x(k)`` (``weighted``: of ``sum_k (k + 1) q_x(k)``), or ``None``
    with the reasons when some term's share is not proved summable.

    Smooth terms held ``r`` steps: ``sum_k u(floor(k/r)) = r sum_j u(j)`` and
    ``sum_k (k+1) u(floor(k/r)) <= r^2 sum_j (j+1) u(j)``; pulse terms:
    ``sum_m (p(m) + 1) u(m) <= sum_m C (m+1)^d u(m)`` with ``C = 1 + sum |p_i|``.
    """
    total = Fraction(0)
    notes: list[str] = []
    ok = True
    for info, qb in zip(term_info(f), quad_bounds(f, x)):
        t = info.term
        tag = f"term {info.index}"
        if qb.zero:
            notes.append(f"{tag}: 0 ({qb.how})")
            continue
        if t.kind == "initial":
            s = sum((((k + 1) if weighted else 1) * v for k, v in enumerate(qb.values)), Fraction(0))
            total += s
            notes.append(f"{tag}: {s} (exact, {len(qb.values)} initial matrices)")
            continue
        u = qb.upper
        if u is None:
            ok = False
            notes.append(f"{tag}: no upper bound of its share of x^T S_k x ({qb.how or 'weight not bounded'})")
            continue
        if t.kind == "smooth":
            r = t.repeat
            ser = u.times_linear(1, upper=True).scale(r * r) if weighted else u.scale(r)
        else:
            coeffs = list(t.positions)
            coeffs[0] += 1
            ser = u.times_poly_upper(coeffs) if weighted else u
        if not ser.summable:
            ok = False
            notes.append(f"{tag}: the bound {ser.text()} of its share is not summable")
            continue
        B, how = ser.sum_upper()
        total += B
        notes.append(f"{tag}: <= {float(B):.6g} (sum of {ser.text()}; {how})")
    return (total if ok else None), notes


def vanishing(f: Family, x: tuple[Fraction, ...]) -> tuple[bool, list[str]]:
    """Whether every term's share of ``q_x`` vanishes along windows: ``-> 0`` (smooth or pulse with
    decaying bound), or zero on gaps of unbounded length (pulses at positions of degree >= 2), or
    finitely supported (initial).  Then, for every ``N`` and ``alpha > 0``, some window
    ``j..j+N`` has ``x^T (sum S) x < alpha |x|^2``: the refutation of PE (Definition 7)."""
    ok = True
    notes = []
    for info, qb in zip(term_info(f), quad_bounds(f, x)):
        t = info.term
        tag = f"term {info.index}"
        if qb.zero or t.kind == "initial":
            notes.append(f"{tag}: {'0' if qb.zero else 'finitely supported'}")
            continue
        if t.kind == "pulse" and (info.degree or 0) >= 2:
            notes.append(f"{tag}: pulses at positions of degree {info.degree}: gaps grow without bound")
            continue
        if qb.upper is not None and qb.upper.decays:
            notes.append(f"{tag}: its share is at most {qb.upper.text()} -> 0")
            continue
        ok = False
        notes.append(f"{tag}: its share of x^T S_k x is not shown to vanish")
    return ok, notes

"""Sequences ``(S_k) subset N^n`` of chapter 7: exact finite prefixes and symbolic families.

Chapter 7 states every condition on ``S_k = phi_k^T phi_k`` (section 7.4.1), a sequence of
``n x n`` positive-semidefinite matrices.  Two forms are supported:

* :class:`Prefix` -- ``S_0, ..., S_{K-1}`` given exactly (rationals), or the regressors ``phi_k``
  (then ``S_k = phi_k^T phi_k``).  A prefix only gives *evidence* about the infinite sequence.
* :class:`Family` -- ``S_k`` for every ``k in N_0`` by closed forms: a sum of terms

  ``smooth``   ``w(floor(k / repeat)) M(k)``: a weight ``w`` (a closed form in ``k``) times a
               direction pattern indexed by ``k``;
  ``pulse``    ``w(m) M(m)`` at ``k = p(m)``, ``m = 0, 1, ...``, and zero elsewhere: an index set
               given by a strictly increasing integer-valued polynomial ``p`` ("``k + 1`` is a
               triangular number" is ``p(m) = m (m + 3) / 2``);
  ``initial``  given matrices for ``k < K0``, zero after.

  Patterns: ``fixed`` (one matrix), ``cycle`` (``M_{i mod T}``: periodic blocks, alternating
  directions), ``rotation`` (``R^i M R^{-i}``, ``R`` a rational orthogonal matrix: a direction that
  rotates with rational entries), ``direction`` (``d(i) d(i)^T`` with ``d`` a vector of closed
  forms: e.g. ``((1 - t^2)/(1 + t^2), 2t/(1 + t^2))`` rotating towards ``e_1`` as ``t -> 0``).
  ``vector`` / ``vectors`` are the rank-one shorthands of ``fixed`` / ``cycle``.

Spec files (JSON, inside a certificate file's ``sequence``) are read by :func:`from_json`; every
expression goes through :mod:`oracles.excitation.grammar`, every number through
:func:`oracles.numerics.backends.parse_exact`; a bad field raises :class:`ExcitationFormatError` naming it.
Each matrix must be symmetric positive semidefinite (decided exactly) and each weight is
nonnegative where evaluated; whether it is nonnegative *everywhere* is proved when its
:func:`~oracles.excitation.series.bounds` are found (the deciders need them).

Example: the thesis's GPE-2 sequence ``1, 1, 1/2^2, 1/2^2, 1/3^2, ...`` (section 7.5) is
``Family.scalar("1/(k+1)^2", repeat=2)``; the WPE sequence ``1, 0, 1, 0, 0, 1, ...`` is
``Family.pulses("m*(m+3)/2")``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from fractions import Fraction
from functools import cached_property
from typing import Any

import flint

from oracles.excitation import grammar as G
from oracles.excitation import linalg as L
from oracles.excitation import series as SR
from oracles.files import CaseFormatError
from oracles.numerics import exact as X

__all__ = [
    "ExcitationFormatError",
    "Pattern",
    "Term",
    "Family",
    "Prefix",
    "Sequence_",
    "from_json",
    "to_json",
    "MAX_N",
    "MAX_TERMS",
    "MAX_PERIOD",
    "MAX_PREFIX",
    "PREFIX_PREC",
]

MAX_N = 6
MAX_TERMS = 12
MAX_PERIOD = 64
MAX_PREFIX = 5000
MAX_INITIAL = 2000
MAX_DEGREE = 6
#: Arb precision (bits) of prefix values with irrational weights.
PREFIX_PREC = 192


class ExcitationFormatError(CaseFormatError):
    """A sequence spec or certificate file that does not follow its schema (``.path`` says where)."""


def _err(path: str, msg: str) -> ExcitationFormatError:
    return ExcitationFormatError(path, msg)


def _q(x: Fraction) -> str:
    return str(x.numerator) if x.denominator == 1 else f"{x.numerator}/{x.denominator}"


# -- patterns ----------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Pattern:
    """A direction pattern ``M(i)`` (PSD), indexed by the term's index ``i`` (``k`` or ``m``).

    Attributes
    ----------
    kind : {"fixed", "cycle", "rotation", "direction"}
    mats : tuple of QMat
        ``fixed``: one matrix; ``cycle``: ``M_0..M_{T-1}``; ``rotation``: ``(M,)``.
    R : QMat or None
        ``rotation``: the rational orthogonal matrix.
    dirs : tuple of Expr
        ``direction``: the entries of ``d(i)`` (closed forms in the index).
    vectors : tuple of vectors or None
        The rank-one factors when the pattern was given by vectors (exact regressors).
    """

    kind: str
    mats: tuple[L.QMat, ...] = ()
    R: L.QMat | None = None
    dirs: tuple[G.Expr, ...] = ()
    index: str = "k"
    vectors: tuple[tuple[Fraction, ...], ...] | None = None

    @property
    def n(self) -> int:
        return len(self.dirs) if self.kind == "direction" else len(self.mats[0])

    @property
    def period(self) -> int | None:
        """``T`` with ``M(i + T) = M(i)`` (``fixed``: 1, ``cycle``: its length), else ``None``."""
        if self.kind == "fixed":
            return 1
        if self.kind == "cycle":
            return len(self.mats)
        return None

    def block(self) -> L.QMat | None:
        """``A = sum of M over one period`` (any ``T`` consecutive indices give it)."""
        if self.kind in ("fixed", "cycle"):
            out = self.mats[0]
            for M in self.mats[1:]:
                out = L.add(out, M)
            return out
        return None

    def rotation_block(self, length: int) -> L.QMat:
        """``A_L = sum_{i < L} R^i M R^{-i}``: ``L`` consecutive indices starting at ``j`` give
        ``R^j A_L R^{-j}``, with the same eigenvalues."""
        assert self.kind == "rotation" and self.R is not None
        out = L.zeros(self.n)
        for i in range(length):
            out = L.add(out, self.at(i))
        return out

    @cached_property
    def _flint(self) -> tuple[flint.fmpq_mat, flint.fmpq_mat, list[flint.fmpq_mat]]:
        assert self.R is not None
        R = X.qmat(self.R)
        return R, X.qmat(self.mats[0]), [X.qmat(L.eye(self.n))]

    def _rpow(self, i: int) -> flint.fmpq_mat:
        """``R^i`` (flint): consecutive powers are cached up to 4096, a far one is a flint power."""
        R, _, pw = self._flint
        if i >= len(pw) + 64 or i > 4096:
            return R**i
        while len(pw) <= i:
            pw.append(pw[-1] * R)
        return pw[i]

    def at(self, i: int) -> L.QMat:
        """``M(i)`` exactly (``direction`` with irrational entries raises ``NotRational``)."""
        if self.kind == "fixed":
            return self.mats[0]
        if self.kind == "cycle":
            return self.mats[i % len(self.mats)]
        if self.kind == "rotation":
            Ri = self._rpow(i)
            return X.qrows(Ri * self._flint[1] * Ri.transpose())
        d = [G.evaluate(e, {self.index: i}) for e in self.dirs]
        return L.outer(d)

    def at_arb(self, i: int) -> flint.arb_mat:
        if self.kind != "direction":
            return L.to_arb(self.at(i))
        d = [G.evaluate_arb(e, {self.index: i}) for e in self.dirs]
        return flint.arb_mat([[a * b for b in d] for a in d])

    def factors(self, i: int) -> list[tuple[Fraction, tuple[Fraction, ...]]]:
        """``M(i) = sum_j d_j v_j v_j^T`` exactly (``direction``: ``[(1, d(i))]`` if rational)."""
        if self.vectors is not None and self.kind in ("fixed", "cycle"):
            v = self.vectors[0 if self.kind == "fixed" else i % len(self.vectors)]
            return [(Fraction(1), v)] if any(v) else []
        if self.kind == "direction":
            return [(Fraction(1), tuple(G.evaluate(e, {self.index: i}) for e in self.dirs))]
        return L.ldl_rows(self.at(i))

    def to_json(self) -> dict[str, Any]:
        if self.vectors is not None and self.kind == "fixed":
            return {"vector": [_q(x) for x in self.vectors[0]]}
        if self.vectors is not None and self.kind == "cycle":
            return {"vectors": [[_q(x) for x in v] for v in self.vectors]}
        if self.kind == "fixed":
            return {"fixed": L.mat_text(self.mats[0])}
        if self.kind == "cycle":
            return {"cycle": [L.mat_text(M) for M in self.mats]}
        if self.kind == "rotation":
            assert self.R is not None
            return {"rotation": {"R": L.mat_text(self.R), "M": L.mat_text(self.mats[0])}}
        return {"direction": [G.unparse(e) for e in self.dirs]}

    def describe(self) -> str:
        if self.kind == "fixed":
            v = self.vectors[0] if self.vectors else None
            return f"v v^T, v = ({', '.join(_q(x) for x in v)})" if v else f"M = {L.mat_text(self.mats[0])}"
        if self.kind == "cycle":
            if self.vectors:
                vs = "; ".join("(" + ", ".join(_q(x) for x in v) + ")" for v in self.vectors)
                return f"v_(i mod {len(self.vectors)}) v^T over [{vs}]"
            return f"M_(i mod {len(self.mats)})"
        if self.kind == "rotation":
            return f"R^i M R^-i, R = {L.mat_text(self.R or ())}, M = {L.mat_text(self.mats[0])}"
        return "d d^T, d = (" + ", ".join(G.unparse(e) for e in self.dirs) + ")"

    # constructors -----------------------------------------------------------------------------------
    @staticmethod
    def vector(v: Sequence[Any]) -> Pattern:
        v = L.qvec(v)
        return Pattern("fixed", (L.outer(v),), vectors=(v,))

    @staticmethod
    def vectors_(vs: Sequence[Sequence[Any]]) -> Pattern:
        vv = tuple(L.qvec(v) for v in vs)
        return Pattern("cycle", tuple(L.outer(v) for v in vv), vectors=vv)

    @staticmethod
    def fixed(M: Any) -> Pattern:
        return Pattern("fixed", (L.qmat(M),))

    @staticmethod
    def cycle(Ms: Sequence[Any]) -> Pattern:
        return Pattern("cycle", tuple(L.qmat(M) for M in Ms))

    @staticmethod
    def rotation(R: Any, M: Any) -> Pattern:
        return Pattern("rotation", (L.qmat(M),), R=L.qmat(R))

    @staticmethod
    def direction(d: Sequence[str | G.Expr], index: str = "k") -> Pattern:
        return Pattern(
            "direction", dirs=tuple(G.parse(x, variables=(index,)) if isinstance(x, str) else x for x in d), index=index
        )


# -- terms --------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Term:
    """One summand of a :class:`Family` (see the module docstring).

    Attributes
    ----------
    kind : {"smooth", "pulse", "initial"}
    weight : Expr or None
        ``w`` in ``k`` (smooth, evaluated at ``floor(k / repeat)``) or in ``m`` (pulse).
    pattern : Pattern or None
    repeat : int
        Smooth terms: each weight value is held for ``repeat`` consecutive steps.
    at : Expr or None
        Pulse terms: the positions ``p(m)``.
    values : tuple of QMat
        Initial terms: ``S_0..S_{K0-1}`` of this term.
    """

    kind: str
    weight: G.Expr | None = None
    pattern: Pattern | None = None
    repeat: int = 1
    at: G.Expr | None = None
    values: tuple[L.QMat, ...] = ()

    @property
    def var(self) -> str:
        return "m" if self.kind == "pulse" else "k"

    @cached_property
    def bounds(self) -> SR.Bounds | None:
        """Monomial bounds of the weight (``None``: not proved nonnegative, no bounds)."""
        if self.weight is None:
            return None
        return SR.bounds(self.weight, self.var)

    @cached_property
    def positions(self) -> list[Fraction]:
        """Coefficients of the pulse positions ``p(m)`` (a polynomial)."""
        assert self.at is not None
        p = G.polynomial(self.at, "m", max_degree=MAX_DEGREE)
        assert p is not None
        return p

    def position(self, m: int) -> int:
        v = sum((c * m**i for i, c in enumerate(self.positions)), Fraction(0))
        return int(v)

    def pulse_index(self, k: int) -> int | None:
        """``m`` with ``p(m) = k``, if any (``p(m) >= m`` since ``p`` is strictly increasing)."""
        lo, hi = 0, k + 1
        while lo < hi:
            mid = (lo + hi) // 2
            if self.position(mid) < k:
                lo = mid + 1
            else:
                hi = mid
        return lo if lo <= k + 1 and self.position(lo) == k else None

    def weight_at(self, i: int) -> Fraction | flint.arb:
        assert self.weight is not None
        try:
            w = G.evaluate(self.weight, {self.var: i})
        except G.NotRational:
            w = G.evaluate_arb(self.weight, {self.var: i})
            if not (w >= 0):
                raise ValueError(f"weight {G.unparse(self.weight)} is not certainly >= 0 at {self.var} = {i}") from None
            return w
        if w < 0:
            raise ValueError(f"weight {G.unparse(self.weight)} is negative at {self.var} = {i}: {w}")
        return w

    def index_at(self, k: int) -> int | None:
        """The weight/pattern index of step ``k`` (``None``: the term is zero at ``k``)."""
        if self.kind == "smooth":
            return k
        if self.kind == "pulse":
            return self.pulse_index(k)
        return k if k < len(self.values) else None

    def to_json(self) -> dict[str, Any]:
        if self.kind == "initial":
            return {"kind": "initial", "values": [L.mat_text(M) for M in self.values]}
        assert self.weight is not None and self.pattern is not None
        out: dict[str, Any] = {"kind": self.kind}
        if self.kind == "pulse":
            assert self.at is not None
            out["at"] = G.unparse(self.at)
        out["weight"] = G.unparse(self.weight)
        if self.kind == "smooth" and self.repeat != 1:
            out["repeat"] = self.repeat
        out["pattern"] = self.pattern.to_json()
        return out

    def describe(self) -> str:
        if self.kind == "initial":
            return f"initial: {len(self.values)} given matrices, then 0"
        assert self.weight is not None and self.pattern is not None
        w = G.unparse(self.weight)
        if self.kind == "smooth":
            arg = "k" if self.repeat == 1 else f"floor(k/{self.repeat})"
            return f"smooth: w({arg}) with w(k) = {w}; {self.pattern.describe()}"
        assert self.at is not None
        return f"pulse at k = {G.unparse(self.at)}: w(m) = {w}; {self.pattern.describe()}"


# -- sequences ----------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Prefix:
    """``S_0, ..., S_{K-1}`` exactly (rational matrices), or as Arb balls when computed from a
    family with irrational weights (then ``exact`` is false and no file holds them).

    ``phis`` keeps the regressors when the prefix was given by them (``S_k = phi_k^T phi_k``)."""

    n: int
    mats: tuple[Any, ...]
    phis: tuple[L.QMat, ...] | None = None
    name: str = ""

    @property
    def K(self) -> int:
        return len(self.mats)

    @property
    def exact(self) -> bool:
        return all(not isinstance(M, flint.arb_mat) for M in self.mats)

    def __getitem__(self, k: int) -> Any:
        return self.mats[k]

    def window(self, a: int, b: int) -> Any:
        """``sum_{i=a}^{b} S_i`` (``b < K``)."""
        return _sum(self.mats[a : b + 1], self.n)

    def to_json(self) -> dict[str, Any]:
        if not self.exact:
            raise ValueError("a prefix of Arb balls has no exact file form")
        out: dict[str, Any] = {"type": "prefix", "n": self.n}
        if self.name:
            out["name"] = self.name
        if self.phis is not None:
            out["phi"] = [L.mat_text(p) for p in self.phis]
        else:
            out["S"] = [L.mat_text(M) for M in self.mats]
        return out

    def describe(self) -> str:
        return f"prefix of {self.K} exact {self.n}x{self.n} matrices" + (f" ({self.name})" if self.name else "")


def _sum(mats: Sequence[Any], n: int) -> Any:
    if any(isinstance(M, flint.arb_mat) for M in mats):
        with flint.ctx.workprec(PREFIX_PREC):
            out = flint.arb_mat(n, n)
            for M in mats:
                out += L.to_arb(M)
            return out
    out_q = L.zeros(n)
    for M in mats:
        out_q = L.add(out_q, M)
    return out_q


@dataclass(frozen=True)
class Family:
    """``S_k = sum of terms`` for every ``k in N_0`` (see the module docstring).

    Build from Python (``Family(n, (Term(...), ...))``, :meth:`scalar`, :meth:`pulses`) or read with
    :func:`from_json`.  ``S(k)`` is exact when every weight is rational at ``k``, else an Arb ball.
    """

    n: int
    terms: tuple[Term, ...]
    name: str = ""
    notes: str = ""

    def S(self, k: int) -> Any:
        """``S_k`` (a ``QMat``, or an ``arb_mat`` at :data:`PREFIX_PREC` bits)."""
        return self._S(k, None)

    def prefix(self, K: int) -> Prefix:
        """``S_0..S_{K-1}`` (the last few prefixes computed are cached)."""
        if K > 200_000:
            raise ValueError(f"prefix length {K} beyond 200000")
        for fam, pre in _PREFIXES:
            if fam == self and pre.K >= K:
                return pre if pre.K == K else Prefix(self.n, pre.mats[:K], name=self.name)
        pre = self._prefix(K)
        if K <= 5000:
            _PREFIXES.insert(0, (self, pre))
            del _PREFIXES[8:]
        return pre

    def _prefix(self, K: int) -> Prefix:
        cache: dict[int, dict[int, int]] = {}
        for t in self.terms:
            if t.kind == "pulse":
                d: dict[int, int] = {}
                m = 0
                while (p := t.position(m)) < K:
                    d[p] = m
                    m += 1
                cache[id(t)] = d
        return Prefix(self.n, tuple(self._S(k, cache) for k in range(K)), name=self.name)

    def _S(self, k: int, cache: dict[int, dict[int, int]] | None) -> Any:
        exact = L.zeros(self.n)
        arb: flint.arb_mat | None = None
        for t in self.terms:
            if t.kind == "initial":
                if k < len(t.values):
                    exact = L.add(exact, t.values[k])
                continue
            if t.kind == "pulse":
                i = cache[id(t)].get(k) if cache is not None else t.pulse_index(k)
                if i is None:
                    continue
                wi = i
            else:
                i, wi = k, k // t.repeat
            with flint.ctx.workprec(PREFIX_PREC):
                w = t.weight_at(wi)
            assert t.pattern is not None
            if isinstance(w, Fraction):
                if w == 0:
                    continue
                try:
                    exact = L.add(exact, L.scale(w, t.pattern.at(i)))
                    continue
                except G.NotRational:
                    pass
            with flint.ctx.workprec(PREFIX_PREC):
                wa = w if isinstance(w, flint.arb) else SR.arb_of(w)
                M = t.pattern.at_arb(i)
                arb = wa * M if arb is None else arb + wa * M
        if arb is None:
            return exact
        with flint.ctx.workprec(PREFIX_PREC):
            return arb + L.to_arb(exact)

    def regressor(self, k: int, *, rows: int | None = None) -> flint.arb_mat:
        """``phi_k`` with ``phi_k^T phi_k = S_k`` as an Arb matrix (``rows x n``, zero rows padded):
        each rank-one piece ``w d v v^T`` of ``S_k`` gives the row ``sqrt(w d) v^T``."""
        pieces: list[tuple[Any, tuple[Fraction, ...]]] = []
        for t in self.terms:
            if t.kind == "initial":
                if k < len(t.values):
                    pieces += [(d, v) for d, v in L.ldl_rows(t.values[k])]
                continue
            i = t.index_at(k)
            if i is None:
                continue
            wi = i if t.kind == "pulse" else k // t.repeat
            with flint.ctx.workprec(PREFIX_PREC):
                w = t.weight_at(wi)
            assert t.pattern is not None
            for d, v in t.pattern.factors(i):
                pieces.append((w * d if isinstance(w, Fraction) else w * SR.arb_of(d), v))
        r = rows if rows is not None else max(len(pieces), 1)
        if len(pieces) > r:
            raise ValueError(f"S_{k} needs {len(pieces)} regressor rows, more than {r}")
        with flint.ctx.workprec(PREFIX_PREC):
            out = flint.arb_mat(r, self.n)
            for j, (c, v) in enumerate(pieces):
                s = (SR.arb_of(c) if isinstance(c, Fraction) else c).sqrt()
                for col in range(self.n):
                    out[j, col] = s * SR.arb_of(v[col])
            return out

    def max_rows(self) -> int:
        """An upper bound of the rank pieces per step (rows of :meth:`regressor`)."""
        r = 0
        for t in self.terms:
            if t.kind == "initial":
                r += self.n
            elif t.pattern is not None:
                r += 1 if (t.pattern.vectors is not None or t.pattern.kind == "direction") else self.n
        return max(r, 1)

    def to_json(self) -> dict[str, Any]:
        out: dict[str, Any] = {"type": "family", "n": self.n}
        if self.name:
            out["name"] = self.name
        if self.notes:
            out["notes"] = self.notes
        out["terms"] = [t.to_json() for t in self.terms]
        return out

    def describe(self) -> str:
        head = f"family in N^{self.n}" + (f" ({self.name})" if self.name else "")
        return head + ": S_k = " + " + ".join(f"[{t.describe()}]" for t in self.terms)

    # constructors -------------------------------------------------------------------------------------
    @staticmethod
    def scalar(weight: str | G.Expr, *, repeat: int = 1, name: str = "") -> Family:
        """``S_k = w(floor(k / repeat))`` in ``N^1``."""
        w = G.parse(weight) if isinstance(weight, str) else weight
        t = Term("smooth", w, Pattern.vector([1]), repeat=repeat)
        return validate(Family(1, (t,), name=name))

    @staticmethod
    def pulses(
        at: str | G.Expr, weight: str | G.Expr = "1", *, pattern: Pattern | None = None, n: int = 1, name: str = ""
    ) -> Family:
        """Pulses ``w(m) M(m)`` at ``k = p(m)`` (default: scalar ones)."""
        a = G.parse(at, variables=("m",)) if isinstance(at, str) else at
        w = G.parse(weight, variables=("m",)) if isinstance(weight, str) else weight
        pat = pattern or Pattern.vector([1] + [0] * (n - 1))
        if pat.kind == "direction":
            pat = Pattern("direction", dirs=pat.dirs, index="m")
        return validate(Family(pat.n, (Term("pulse", w, pat, at=a),), name=name))


Sequence_ = Family | Prefix

#: the last prefixes computed, most recent first (a family is immutable, so a prefix is reusable)
_PREFIXES: list[tuple[Family, Prefix]] = []


# -- validation and JSON -----------------------------------------------------------------------------
def _check_matrix(M: L.QMat, n: int, path: str) -> None:
    if len(M) != n or any(len(r) != n for r in M):
        raise _err(path, f"expected a {n}x{n} matrix")
    if not L.is_symmetric(M):
        raise _err(path, "the matrix is not symmetric")
    if not L.is_psd(M):
        raise _err(path, "the matrix is not positive semidefinite (chapter 7 needs S_k in N^n)")


def _check_positions(t: Term, path: str) -> None:
    assert t.at is not None
    p = G.polynomial(t.at, "m", max_degree=MAX_DEGREE)
    if p is None:
        raise _err(path, f"pulse positions must be a polynomial in m of degree <= {MAX_DEGREE}")
    d = len(p) - 1
    # integer-valued iff the forward differences at 0 are integers
    vals = [sum((c * m**i for i, c in enumerate(p)), Fraction(0)) for m in range(d + 1)]
    diffs = list(vals)
    for _ in range(d + 1):
        if any(v.denominator != 1 for v in diffs):
            raise _err(path, "pulse positions p(m) must be integers for every m >= 0")
        diffs = [b - a for a, b in zip(diffs, diffs[1:])]
    if vals[0] < 0:
        raise _err(path, "pulse positions must start at p(0) >= 0")
    # strictly increasing: q(m) = p(m+1) - p(m) >= 1 for all m >= 0; beyond the Cauchy bound the
    # sign of q is its leading coefficient's
    q = [Fraction(0)] * max(d, 1)
    for i, c in enumerate(p):
        for j in range(i):
            q[j] += c * math.comb(i, j)
    while len(q) > 1 and q[-1] == 0:
        q.pop()
    if d == 0 or q[-1] <= 0:
        raise _err(path, "pulse positions must be strictly increasing in m")
    bound = 1 + max((abs(c / q[-1]) for c in q[:-1]), default=Fraction(0))
    if bound > 10_000:
        raise _err(path, "pulse positions: coefficients too spread to check monotonicity")
    for m in range(int(math.ceil(bound)) + 1):
        if sum((c * m**i for i, c in enumerate(q)), Fraction(0)) < 1:
            raise _err(path, f"pulse positions are not strictly increasing at m = {m}")


def validate(f: Family, path: str = "sequence") -> Family:
    """Check a family's shapes, matrices and pulse positions (raises :class:`ExcitationFormatError`)."""
    if not (1 <= f.n <= MAX_N):
        raise _err(f"{path}.n", f"dimension must be in 1..{MAX_N}")
    if not (1 <= len(f.terms) <= MAX_TERMS):
        raise _err(f"{path}.terms", f"expected 1..{MAX_TERMS} terms")
    for i, t in enumerate(f.terms):
        tp = f"{path}.terms[{i}]"
        if t.kind == "initial":
            if not (1 <= len(t.values) <= MAX_INITIAL):
                raise _err(f"{tp}.values", f"expected 1..{MAX_INITIAL} matrices")
            for j, M in enumerate(t.values):
                _check_matrix(M, f.n, f"{tp}.values[{j}]")
            continue
        if t.kind not in ("smooth", "pulse"):
            raise _err(f"{tp}.kind", f"expected smooth, pulse or initial, found {t.kind!r}")
        if t.weight is None or t.pattern is None:
            raise _err(tp, "a smooth or pulse term needs a weight and a pattern")
        if G.variables(t.weight) - {t.var}:
            raise _err(f"{tp}.weight", f"the weight of a {t.kind} term is a closed form in {t.var}")
        if not (1 <= t.repeat <= 10_000):
            raise _err(f"{tp}.repeat", "repeat must be in 1..10000")
        pat = t.pattern
        if pat.kind in ("fixed", "cycle", "rotation"):
            if not (1 <= len(pat.mats) <= MAX_PERIOD):
                raise _err(f"{tp}.pattern", f"a cycle has 1..{MAX_PERIOD} matrices")
            for j, M in enumerate(pat.mats):
                _check_matrix(M, f.n, f"{tp}.pattern[{j}]")
            if pat.kind == "rotation":
                if pat.R is None or len(pat.R) != f.n or any(len(r) != f.n for r in pat.R):
                    raise _err(f"{tp}.pattern.rotation.R", f"expected a {f.n}x{f.n} matrix")
                if not L.is_orthogonal(pat.R):
                    raise _err(f"{tp}.pattern.rotation.R", "R must be orthogonal (R^T R = I exactly)")
        elif pat.kind == "direction":
            if len(pat.dirs) != f.n:
                raise _err(f"{tp}.pattern.direction", f"expected {f.n} entries")
            for e in pat.dirs:
                if G.variables(e) - {t.var}:
                    raise _err(f"{tp}.pattern.direction", f"entries are closed forms in {t.var}")
        else:
            raise _err(f"{tp}.pattern", f"unknown pattern kind {pat.kind!r}")
        if pat.kind == "direction" and pat.index != t.var:
            raise _err(f"{tp}.pattern.direction", f"entries are closed forms in {t.var}")
        if t.kind == "pulse":
            if t.at is None:
                raise _err(f"{tp}.at", "a pulse term needs its positions")
            _check_positions(t, f"{tp}.at")
        # the weight is evaluated at the start: a negative or undefined value is refused now
        for j in range(3):
            try:
                t.weight_at(j)
            except (ValueError, ZeroDivisionError, ArithmeticError, G.GrammarError) as exc:
                raise _err(f"{tp}.weight", str(exc)) from None
    return f


def _expr(v: Any, path: str, variables: tuple[str, ...]) -> G.Expr:
    if isinstance(v, int) and not isinstance(v, bool):
        return G.const(v)
    if not isinstance(v, str):
        raise _err(path, f"expected an expression (text), found {type(v).__name__}")
    try:
        return G.parse(v, variables=variables)
    except G.GrammarError as exc:
        raise _err(path, str(exc)) from None


def _matrix(v: Any, n: int, path: str) -> L.QMat:
    if n == 1 and not isinstance(v, list):
        v = [[v]]
    if not isinstance(v, list) or any(not isinstance(r, list) for r in v):
        raise _err(path, "expected a matrix (a list of rows)")
    try:
        return L.qmat(v)
    except ValueError as exc:
        raise _err(path, str(exc)) from None


def _vector(v: Any, n: int, path: str) -> tuple[Fraction, ...]:
    if n == 1 and not isinstance(v, list):
        v = [v]
    if not isinstance(v, list) or len(v) != n:
        raise _err(path, f"expected a vector of {n} numbers")
    try:
        return L.qvec(v)
    except ValueError as exc:
        raise _err(path, str(exc)) from None


def _keys(obj: Any, path: str, allowed: set[str], required: set[str]) -> dict[str, Any]:
    if not isinstance(obj, dict):
        raise _err(path, "expected an object")
    extra = set(obj) - allowed
    if extra:
        raise _err(path, f"unknown field(s) {', '.join(sorted(extra))}")
    missing = required - set(obj)
    if missing:
        raise _err(path, f"missing field(s) {', '.join(sorted(missing))}")
    return obj


def _pattern(obj: Any, n: int, path: str, index: str) -> Pattern:
    if obj is None:
        if n != 1:
            raise _err(path, "a pattern is required when n > 1")
        return Pattern.vector([1])
    o = _keys(obj, path, {"fixed", "cycle", "rotation", "direction", "vector", "vectors"}, set())
    if len(o) != 1:
        raise _err(path, "expected exactly one of fixed, cycle, rotation, direction, vector, vectors")
    ((kind, v),) = o.items()
    if kind == "vector":
        vec = _vector(v, n, f"{path}.vector")
        return Pattern("fixed", (L.outer(vec),), vectors=(vec,))
    if kind == "vectors":
        if not isinstance(v, list) or not (1 <= len(v) <= MAX_PERIOD):
            raise _err(f"{path}.vectors", f"expected 1..{MAX_PERIOD} vectors")
        vv = tuple(_vector(x, n, f"{path}.vectors[{i}]") for i, x in enumerate(v))
        return Pattern("cycle", tuple(L.outer(x) for x in vv), vectors=vv)
    if kind == "fixed":
        return Pattern("fixed", (_matrix(v, n, f"{path}.fixed"),))
    if kind == "cycle":
        if not isinstance(v, list) or not (1 <= len(v) <= MAX_PERIOD):
            raise _err(f"{path}.cycle", f"expected 1..{MAX_PERIOD} matrices")
        return Pattern("cycle", tuple(_matrix(x, n, f"{path}.cycle[{i}]") for i, x in enumerate(v)))
    if kind == "rotation":
        r = _keys(v, f"{path}.rotation", {"R", "M"}, {"R", "M"})
        return Pattern(
            "rotation", (_matrix(r["M"], n, f"{path}.rotation.M"),), R=_matrix(r["R"], n, f"{path}.rotation.R")
        )
    if not isinstance(v, list) or len(v) != n:
        raise _err(f"{path}.direction", f"expected {n} expressions")
    return Pattern(
        "direction", dirs=tuple(_expr(x, f"{path}.direction[{i}]", (index,)) for i, x in enumerate(v)), index=index
    )


def _int(v: Any, path: str, lo: int, hi: int) -> int:
    if not isinstance(v, int) or isinstance(v, bool) or not (lo <= v <= hi):
        raise _err(path, f"expected an integer in {lo}..{hi}")
    return v


def from_json(obj: Any, path: str = "sequence") -> Family | Prefix:
    """A :class:`Family` or :class:`Prefix` from its JSON form (see the module docstring).

    Raises
    ------
    ExcitationFormatError
        Naming the field, for any deviation from the schema.
    """
    o = _keys(obj, path, {"type", "n", "terms", "S", "phi", "name", "notes"}, {"type", "n"})
    n = _int(o["n"], f"{path}.n", 1, MAX_N)
    name = o.get("name", "")
    if not isinstance(name, str) or len(name) > 200:
        raise _err(f"{path}.name", "expected a short text")
    notes = o.get("notes", "")
    if not isinstance(notes, str) or len(notes) > 4000:
        raise _err(f"{path}.notes", "expected a text")
    if o["type"] == "prefix":
        if ("S" in o) == ("phi" in o):
            raise _err(path, "a prefix gives exactly one of S or phi")
        if "terms" in o:
            raise _err(f"{path}.terms", "a prefix has no terms")
        key = "S" if "S" in o else "phi"
        v = o[key]
        if not isinstance(v, list) or not (1 <= len(v) <= MAX_PREFIX):
            raise _err(f"{path}.{key}", f"expected 1..{MAX_PREFIX} matrices")
        if key == "S":
            mats = tuple(_matrix(x, n, f"{path}.S[{k}]") for k, x in enumerate(v))
            for k, M in enumerate(mats):
                _check_matrix(M, n, f"{path}.S[{k}]")
            return Prefix(n, mats, name=name)
        phis = []
        for k, x in enumerate(v):
            if not isinstance(x, list) or not x or not all(isinstance(r, list) and len(r) == n for r in x):
                raise _err(f"{path}.phi[{k}]", f"expected a p x {n} matrix")
            if len(x) > 4 * MAX_N:
                raise _err(f"{path}.phi[{k}]", "too many rows")
            try:
                phis.append(L.qmat(x))
            except ValueError as exc:
                raise _err(f"{path}.phi[{k}]", str(exc)) from None
        mats = tuple(L.matmul(L.transpose(p), p) for p in phis)
        return Prefix(n, mats, phis=tuple(phis), name=name)
    if o["type"] != "family":
        raise _err(f"{path}.type", f"expected 'family' or 'prefix', found {o['type']!r}")
    if "S" in o or "phi" in o:
        raise _err(path, "a family has terms, not S or phi")
    terms_v = o.get("terms")
    if not isinstance(terms_v, list) or not (1 <= len(terms_v) <= MAX_TERMS):
        raise _err(f"{path}.terms", f"expected 1..{MAX_TERMS} terms")
    terms = []
    for i, tv in enumerate(terms_v):
        tp = f"{path}.terms[{i}]"
        if not isinstance(tv, dict) or "kind" not in tv:
            raise _err(tp, "expected an object with a kind")
        kind = tv["kind"]
        if kind == "initial":
            t = _keys(tv, tp, {"kind", "values"}, {"kind", "values"})
            vals = t["values"]
            if not isinstance(vals, list) or not (1 <= len(vals) <= MAX_INITIAL):
                raise _err(f"{tp}.values", f"expected 1..{MAX_INITIAL} matrices")
            terms.append(Term("initial", values=tuple(_matrix(x, n, f"{tp}.values[{j}]") for j, x in enumerate(vals))))
        elif kind == "smooth":
            t = _keys(tv, tp, {"kind", "weight", "repeat", "pattern"}, {"kind", "weight"})
            w = _expr(t["weight"], f"{tp}.weight", ("k",))
            rep = _int(t.get("repeat", 1), f"{tp}.repeat", 1, 10_000)
            terms.append(Term("smooth", w, _pattern(t.get("pattern"), n, f"{tp}.pattern", "k"), repeat=rep))
        elif kind == "pulse":
            t = _keys(tv, tp, {"kind", "weight", "at", "pattern"}, {"kind", "at"})
            w = _expr(t.get("weight", "1"), f"{tp}.weight", ("m",))
            at = _expr(t["at"], f"{tp}.at", ("m",))
            terms.append(Term("pulse", w, _pattern(t.get("pattern"), n, f"{tp}.pattern", "m"), at=at))
        else:
            raise _err(f"{tp}.kind", f"expected smooth, pulse or initial, found {kind!r}")
    return validate(Family(n, tuple(terms), name=name, notes=notes), path)


def to_json(seq: Family | Prefix) -> dict[str, Any]:
    """The JSON form (inverse of :func:`from_json`)."""
    return seq.to_json()

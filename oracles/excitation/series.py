"""Closed-form nonnegative sequences: sums of monomials ``c (k + a)^(-p) r^k``.

The deciders of chapter 7 reduce every claim to facts about nonnegative scalar sequences -- a
window's lower bound, a quadratic form ``x^T S_k x`` -- and these facts are decided exactly on
the normal form of this module:

    ``f(k) = sum_i c_i (k + a_i)^(-p_i) r_i^k``,   ``c_i > 0``, ``a_i > 0``, ``r_i > 0`` rational,
    ``p_i`` rational, ``c_i`` a rational times rational powers of rationals (:class:`Const`).

Every ``f`` of this form is positive on ``[0, inf)``, and:

* ``f`` is nonincreasing on ``[0, inf)`` if every monomial has ``p_i >= 0`` and ``r_i <= 1``;
* ``f(k) -> 0`` iff every monomial has ``r_i < 1``, or ``r_i = 1`` and ``p_i > 0``;
* ``sum_k f(k) < inf`` iff every monomial has ``r_i < 1``, or ``r_i = 1`` and ``p_i > 1``
  (geometric series and p-series); the sum is bounded above rigorously by Arb's Lerch
  transcendent ``Phi(r, p, a) = sum_k r^k (k + a)^(-p)`` (Hurwitz ``zeta(p, a)`` when ``r = 1``),
  and equals a rational exactly for geometric terms with rational coefficients;
* ``sum_k f(k) = inf`` iff some monomial has ``r_i > 1``, or ``r_i = 1`` and ``p_i <= 1`` --
  **comparison with a p-series**: ``f(k) >= c (k + a)^(-p)`` with ``p <= 1``.

:func:`recognize` finds the normal form of a grammar expression (``1/(k+1)^2``, ``2^-k``,
``3/(2*k+4)``, ``(k+1)^(-1/2) + (1/2)^k``); :func:`bounds` also bounds *rational functions* that
are not of this form between two monomials, each inequality proved exactly on ``[0, inf)`` by
Sturm sequences (sympy's real-root counting of an integer polynomial), and gives up (``None``)
on anything else.  :func:`mono_le` and :func:`le` prove ``g <= f`` pointwise by monotone ratios.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import flint

from oracles.excitation import grammar as G

__all__ = [
    "Const",
    "Mono",
    "MonoSum",
    "ZERO",
    "recognize",
    "bounds",
    "Bounds",
    "mono_le",
    "le",
    "arb_of",
    "lower_fraction",
    "upper_fraction",
    "PREC",
]

#: Working precision (bits) of the Arb bounds of this module.
PREC = 128


def arb_of(q: Fraction | int) -> flint.arb:
    q = Fraction(q)
    return flint.arb(flint.fmpq(q.numerator, q.denominator)) if q.denominator != 1 else flint.arb(q.numerator)


def _arf_fraction(x: Any) -> Fraction:
    man, exp = x.man_exp()
    man, exp = int(man), int(exp)
    return Fraction(man * 2**exp) if exp >= 0 else Fraction(man, 2**-exp)


def lower_fraction(x: flint.arb) -> Fraction:
    """A rational ``<=`` every point of the ball (its lower endpoint)."""
    return _arf_fraction(x.lower().mid())


def upper_fraction(x: flint.arb) -> Fraction:
    """A rational ``>=`` every point of the ball (its upper endpoint)."""
    return _arf_fraction(x.upper().mid())


# -- constants -------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Const:
    """``q * prod(b_i ** e_i)``: ``q >= 0`` rational, ``b_i > 0`` rational, ``e_i`` non-integer
    rationals in ``(0, 1)`` (normalised), exact and comparable through Arb."""

    q: Fraction
    powers: tuple[tuple[Fraction, Fraction], ...] = ()

    @staticmethod
    def of(x: Fraction | int) -> Const:
        return Const(Fraction(x))

    def exact(self) -> Fraction | None:
        return self.q if not self.powers else None

    def __mul__(self, o: Const | Fraction | int) -> Const:
        if not isinstance(o, Const):
            o = Const(Fraction(o))
        pw: dict[Fraction, Fraction] = {}
        for b, e in self.powers + o.powers:
            pw[b] = pw.get(b, Fraction(0)) + e
        return _normal(self.q * o.q, pw)

    __rmul__ = __mul__

    def pow(self, e: Fraction) -> Const:
        """``self ** e`` (``e`` rational)."""
        e = Fraction(e)
        if self.q == 0:
            if e <= 0:
                raise ZeroDivisionError("0 ** e with e <= 0")
            return Const(Fraction(0))
        pw: dict[Fraction, Fraction] = {self.q: e}
        for b, x in self.powers:
            pw[b] = pw.get(b, Fraction(0)) + x * e
        return _normal(Fraction(1), pw)

    def arb(self) -> flint.arb:
        with flint.ctx.workprec(PREC):
            v = arb_of(self.q)
            for b, e in self.powers:
                v *= arb_of(b) ** arb_of(e)
            return v

    def le(self, other: Const) -> bool:
        """``self <= other``, decided exactly: with ``D`` the common denominator of the exponents of
        ``self / other = q prod b_i^e_i``, compare ``q^D prod b_i^(e_i D)`` with 1 (integer powers);
        Arb only when those integers would be huge (then a tie is not decided: ``False``)."""
        if self.q == 0:
            return True
        if other.q == 0:
            return False
        r = self * other.pow(Fraction(-1))
        if not r.powers:
            return r.q <= 1
        D = 1
        for _, e in r.powers:
            D = D * e.denominator // math.gcd(D, e.denominator)
        bits = D * max(r.q.numerator.bit_length(), r.q.denominator.bit_length()) + sum(
            abs(e.numerator) * D // e.denominator * max(b.numerator.bit_length(), b.denominator.bit_length())
            for b, e in r.powers
        )
        if bits <= 200_000:
            v = r.q**D
            for b, e in r.powers:
                v *= b ** int(e * D)
            return v <= 1
        with flint.ctx.workprec(PREC):
            return bool(r.arb() <= 1)

    def lower(self) -> Fraction:
        return self.q if not self.powers else lower_fraction(self.arb())

    def upper(self) -> Fraction:
        return self.q if not self.powers else upper_fraction(self.arb())

    def text(self) -> str:
        parts = [] if (self.q == 1 and self.powers) else [_qtext(self.q)]
        parts += [f"{_qtext(b, True)}^({_qtext(e)})" for b, e in self.powers]
        return "*".join(parts)

    def expr(self) -> G.Expr:
        out: G.Expr = G.const(self.q)
        for b, e in self.powers:
            out = out * G.Bin("^", G.const(b), G.const(e))
        return out


def _qtext(q: Fraction, paren: bool = False) -> str:
    s = str(q.numerator) if q.denominator == 1 else f"{q.numerator}/{q.denominator}"
    return f"({s})" if paren and q.denominator != 1 else s


def _normal(q: Fraction, pw: dict[Fraction, Fraction]) -> Const:
    out: dict[Fraction, Fraction] = {}
    for b, e in pw.items():
        if b == 1 or e == 0:
            continue
        whole = math.floor(e)
        q *= b**whole
        e -= whole
        if e == 0:
            continue
        try:  # an exact root folds in
            q *= G._qpow(b, e, G.LIMITS)
            continue
        except G.NotRational:
            pass
        out[b] = out.get(b, Fraction(0)) + e
    return Const(q, tuple(sorted(out.items())))


# -- monomials -------------------------------------------------------------------------------------
@dataclass(frozen=True)
class Mono:
    """``c (k + a)^(-p) r^k`` with ``c > 0``, ``a > 0``, ``r > 0`` (``a = 1`` when ``p = 0``)."""

    c: Const
    a: Fraction
    p: Fraction
    r: Fraction

    def __post_init__(self) -> None:
        if self.a <= 0 or self.r <= 0 or self.c.q <= 0:
            raise ValueError(f"a monomial needs c, a, r > 0: {self}")

    @staticmethod
    def make(c: Const | Fraction | int, a: Fraction | int, p: Fraction | int, r: Fraction | int = 1) -> Mono:
        c = c if isinstance(c, Const) else Const(Fraction(c))
        p = Fraction(p)
        return Mono(c, Fraction(1) if p == 0 else Fraction(a), p, Fraction(r))

    # properties -----------------------------------------------------------------------------------
    @property
    def nonincreasing(self) -> bool:
        return self.p >= 0 and self.r <= 1

    @property
    def nondecreasing(self) -> bool:
        return self.p <= 0 and self.r >= 1

    @property
    def decays(self) -> bool:
        return self.r < 1 or (self.r == 1 and self.p > 0)

    @property
    def summable(self) -> bool:
        return self.r < 1 or (self.r == 1 and self.p > 1)

    @property
    def weighted_summable(self) -> bool:
        """``sum_k (k + 1) f(k) < inf``."""
        return self.r < 1 or (self.r == 1 and self.p > 2)

    def arb(self, k: Any) -> flint.arb:
        with flint.ctx.workprec(PREC):
            kk = arb_of(k) if isinstance(k, int | Fraction) else k
            return self.c.arb() * (kk + arb_of(self.a)) ** (-arb_of(self.p)) * arb_of(self.r) ** kk

    def exact(self, k: int | Fraction) -> Fraction | None:
        c = self.c.exact()
        if c is None:
            return None
        try:
            return c * G._qpow(Fraction(k) + self.a, -self.p, G.LIMITS) * G._qpow(self.r, Fraction(k), G.LIMITS)
        except G.NotRational:
            return None

    def at0(self) -> Const:
        """``f(0) = c a^(-p)``."""
        return self.c * _cpow(self.a, -self.p)

    def subst(self, alpha: Fraction | int, beta: Fraction | int) -> Mono:
        """``f(alpha k + beta)`` as a monomial in ``k`` (``alpha > 0``, ``beta >= 0``; ``alpha`` an
        integer unless ``r = 1``)."""
        alpha, beta = Fraction(alpha), Fraction(beta)
        if alpha <= 0 or beta < 0:
            raise ValueError("subst needs alpha > 0 and beta >= 0")
        if self.r != 1 and alpha.denominator != 1:
            raise ValueError("a geometric factor r^(alpha k) with non-integer alpha is not rational")
        c = self.c * _cpow(alpha, -self.p) * _cpow(self.r, beta)
        return Mono.make(c, (beta + self.a) / alpha, self.p, self.r ** int(alpha) if self.r != 1 else 1)

    def times_linear(self, b: Fraction, *, upper: bool) -> Mono:
        """A monomial bound of ``(k + b) f(k)`` on ``k >= 0``: ``(k+b)/(k+a)`` lies between ``b/a``
        and ``1``, so ``min(1, b/a)`` (lower) or ``max(1, b/a)`` (upper) times ``(k+a) f(k)``."""
        b = Fraction(b)
        if b <= 0:
            raise ValueError("times_linear needs b > 0")
        f = max(Fraction(1), b / self.a) if upper else min(Fraction(1), b / self.a)
        return Mono.make(self.c * f, self.a, self.p - 1, self.r)

    def text(self, name: str = "k") -> str:
        parts = []
        ct = self.c.text()
        if ct != "1":
            parts.append(ct if "/" not in ct or "*" in ct else f"({ct})")
        if self.p == -1:
            parts.append(f"({name} + {_qtext(self.a)})")
        elif self.p != 0:
            parts.append(f"({name} + {_qtext(self.a)})^({_qtext(-self.p)})")
        if self.r != 1:
            parts.append(f"{_qtext(self.r, True)}^{name}")
        return "*".join(parts) if parts else "1"

    def expr(self, name: str = "k") -> G.Expr:
        out = self.c.expr()
        v = G.var(name)
        if self.p != 0:
            out = out * G.Bin("^", v + G.const(self.a), G.const(-self.p))
        if self.r != 1:
            out = out * G.Bin("^", G.const(self.r), v)
        return out


def _cpow(b: Fraction, e: Fraction) -> Const:
    return Const(Fraction(1)) if e == 0 else Const(Fraction(b)).pow(e)


# -- sums of monomials -------------------------------------------------------------------------------
@dataclass(frozen=True)
class MonoSum:
    """A finite sum of :class:`Mono` (the empty sum is zero)."""

    terms: tuple[Mono, ...] = ()

    def __add__(self, o: MonoSum) -> MonoSum:
        return MonoSum(self.terms + o.terms)

    def scale(self, c: Const | Fraction | int) -> MonoSum:
        c = c if isinstance(c, Const) else Const(Fraction(c))
        if c.q == 0:
            return ZERO
        return MonoSum(tuple(Mono(t.c * c, t.a, t.p, t.r) for t in self.terms))

    @property
    def is_zero(self) -> bool:
        return not self.terms

    @property
    def nonincreasing(self) -> bool:
        """Nonincreasing on the reals ``[0, inf)``."""
        return all(t.nonincreasing for t in self.terms)

    @property
    def nondecreasing(self) -> bool:
        return all(t.nondecreasing for t in self.terms)

    @property
    def decays(self) -> bool:
        return all(t.decays for t in self.terms)

    @property
    def summable(self) -> bool:
        return all(t.summable for t in self.terms)

    @property
    def weighted_summable(self) -> bool:
        return all(t.weighted_summable for t in self.terms)

    def divergence_witness(self) -> Mono | None:
        """A monomial ``c (k+a)^(-p) r^k <= f`` whose series diverges (``r > 1`` or ``r = 1, p <= 1``)."""
        cands = [t for t in self.terms if not t.summable]
        if not cands:
            return None
        return min(cands, key=lambda t: (-float(t.r), float(t.p)))

    def weighted_divergence_witness(self) -> Mono | None:
        cands = [t for t in self.terms if not t.weighted_summable]
        if not cands:
            return None
        return min(cands, key=lambda t: (-float(t.r), float(t.p)))

    def inf_lower(self) -> Fraction | None:
        """A rational ``c0 > 0`` with ``f(k) >= c0`` for all ``k >= 0``, if the nondecreasing
        monomials give one (their value at 0); else ``None``."""
        incs = [t for t in self.terms if t.nondecreasing]
        if not incs:
            return None
        return sum((t.at0().lower() for t in incs), Fraction(0))

    def sup_upper(self) -> Fraction | None:
        """A rational ``>= f(k)`` for all ``k >= 0`` when ``f`` is nonincreasing (``f(0)``)."""
        if not self.nonincreasing:
            return None
        return sum((t.at0().upper() for t in self.terms), Fraction(0))

    def minorant(self) -> MonoSum:
        """A nonincreasing ``l <= f``: the nonincreasing monomials, the nondecreasing ones replaced
        by their value at 0, the others dropped."""
        out = []
        for t in self.terms:
            if t.nonincreasing:
                out.append(t)
            elif t.nondecreasing:
                out.append(Mono.make(t.at0(), 1, 0, 1))
        return MonoSum(tuple(out))

    def subst(self, alpha: Fraction | int, beta: Fraction | int) -> MonoSum:
        return MonoSum(tuple(t.subst(alpha, beta) for t in self.terms))

    def times_linear(self, b: Fraction | int, *, upper: bool) -> MonoSum:
        return MonoSum(tuple(t.times_linear(Fraction(b), upper=upper) for t in self.terms))

    def times_poly_upper(self, coeffs: list[Fraction]) -> MonoSum:
        """An upper bound of ``poly(k) f(k)`` on ``k >= 0`` with ``poly = sum coeffs[i] k^i``:
        ``|poly(k)| <= (sum |c_i|) (k+1)^d``."""
        d = len(coeffs) - 1
        C = sum((abs(c) for c in coeffs), Fraction(0))
        out = self.scale(C)
        for _ in range(d):
            out = out.times_linear(1, upper=True)
        return out

    def arb(self, k: Any) -> flint.arb:
        with flint.ctx.workprec(PREC):
            return sum((t.arb(k) for t in self.terms), flint.arb(0))

    def exact(self, k: int | Fraction) -> Fraction | None:
        tot = Fraction(0)
        for t in self.terms:
            v = t.exact(k)
            if v is None:
                return None
            tot += v
        return tot

    def sum_arb(self, k0: int = 0) -> flint.arb:
        """An Arb ball enclosing ``sum_{k >= k0} f(k)`` (``ValueError`` if the series diverges)."""
        if not self.summable:
            raise ValueError(f"the series of {self.text()} diverges")
        with flint.ctx.workprec(PREC):
            tot = flint.arb(0)
            for t in self.terms:
                c = t.c.arb()
                a = arb_of(t.a + k0)
                if t.r == 1:
                    tot += c * arb_of(t.p).zeta(a)
                else:
                    z = flint.acb(arb_of(t.r))
                    phi = z.lerch_phi(flint.acb(arb_of(t.p)), flint.acb(a))
                    tot += c * arb_of(t.r) ** k0 * phi.real
            return tot

    def sum_exact(self, k0: int = 0) -> Fraction | None:
        """``sum_{k >= k0} f(k)`` exactly when every monomial is geometric with a rational factor."""
        if not self.summable:
            return None
        tot = Fraction(0)
        for t in self.terms:
            c = t.c.exact()
            if c is None or t.p != 0:
                return None
            tot += c * t.r**k0 / (1 - t.r)
        return tot

    def sum_upper(self, k0: int = 0) -> tuple[Fraction, str]:
        """A rational upper bound of ``sum_{k >= k0} f(k)`` and how it was obtained."""
        ex = self.sum_exact(k0)
        if ex is not None:
            return ex, "exact (geometric series)"
        return upper_fraction(self.sum_arb(k0)), "Arb (Hurwitz zeta / Lerch transcendent)"

    def text(self, name: str = "k") -> str:
        return " + ".join(t.text(name) for t in self.terms) if self.terms else "0"

    def expr(self, name: str = "k") -> G.Expr:
        if not self.terms:
            return G.const(0)
        out = self.terms[0].expr(name)
        for t in self.terms[1:]:
            out = out + t.expr(name)
        return out

    def to_json(self) -> list[dict[str, Any]]:
        """``[{"c", "cpow", "a", "p", "r"}]``: ``c * prod(b^e for [b, e] in cpow) (k+a)^(-p) r^k``."""
        out = []
        for t in self.terms:
            d: dict[str, Any] = {"c": _qtext(t.c.q)}
            if t.c.powers:
                d["cpow"] = [[_qtext(b), _qtext(e)] for b, e in t.c.powers]
            d.update({"a": _qtext(t.a), "p": _qtext(t.p), "r": _qtext(t.r)})
            out.append(d)
        return out

    @staticmethod
    def from_json(v: Any) -> MonoSum:
        """Inverse of :meth:`to_json` (``ValueError`` naming the problem)."""
        from oracles.numerics.backends import parse_exact

        if not isinstance(v, list) or len(v) > 32:
            raise ValueError("expected a list of at most 32 monomials")
        out = []
        for i, d in enumerate(v):
            if not isinstance(d, dict) or set(d) - {"c", "cpow", "a", "p", "r"} or not {"c", "a", "p", "r"} <= set(d):
                raise ValueError(f"monomial {i}: expected an object with c, a, p, r (and cpow)")
            pw = d.get("cpow", [])
            if not isinstance(pw, list) or len(pw) > 8 or any(not isinstance(x, list) or len(x) != 2 for x in pw):
                raise ValueError(f"monomial {i}: cpow is a list of [base, exponent] pairs")
            powers: dict[Fraction, Fraction] = {}
            for b, e in pw:
                qb, qe = parse_exact(b), parse_exact(e)
                if qb <= 0 or qe.denominator > 64 or abs(qe.numerator) > 1000:
                    raise ValueError(f"monomial {i}: cpow base must be positive, exponent small")
                powers[qb] = powers.get(qb, Fraction(0)) + qe
            q = parse_exact(d["c"])
            a, p, r = parse_exact(d["a"]), parse_exact(d["p"]), parse_exact(d["r"])
            if q <= 0 or a <= 0 or r <= 0:
                raise ValueError(f"monomial {i}: c, a and r must be positive")
            if p.denominator > 64 or abs(p.numerator) > 1000:
                raise ValueError(f"monomial {i}: the exponent p is too large")
            for x in (q, a, r):
                if max(x.numerator.bit_length(), x.denominator.bit_length()) > 2000:
                    raise ValueError(f"monomial {i}: a number is too large")
            out.append(Mono.make(_normal(q, powers), a, p, r))
        return MonoSum(tuple(out))


ZERO = MonoSum(())


# -- recognition ------------------------------------------------------------------------------------
def _linear(e: G.Expr, name: str) -> tuple[Fraction, Fraction] | None:
    """``(alpha, beta)`` if ``e`` is ``alpha * name + beta`` with ``alpha > 0``, ``beta > 0``."""
    p = G.polynomial(e, name, max_degree=1)
    if p is None or len(p) != 2 or p[1] <= 0 or p[0] <= 0:
        return None
    return p[1], p[0]


def _single(s: MonoSum | None) -> Mono | None:
    return s.terms[0] if s is not None and len(s.terms) == 1 else None


def _mul(x: Mono, y: Mono) -> Mono | None:
    if x.p != 0 and y.p != 0 and x.a != y.a:
        return None
    a = x.a if x.p != 0 else y.a
    return Mono.make(x.c * y.c, a, x.p + y.p, x.r * y.r)


def recognize(e: G.Expr, name: str = "k") -> MonoSum | None:
    """The normal form of ``e`` in the variable ``name``, or ``None`` if ``e`` is not a sum of
    monomials ``c (name + a)^(-p) r^name`` (with ``c, a, r > 0``)."""
    try:
        return _rec(e, name)
    except (ValueError, ZeroDivisionError, G.GrammarError):
        return None


def _rec(e: G.Expr, name: str) -> MonoSum | None:
    if not (G.variables(e) - {name}) == frozenset():
        return None
    if not G.variables(e):
        try:
            q = G.evaluate(e, {})
        except G.NotRational:
            q = None
        if q is not None:
            return ZERO if q == 0 else (MonoSum((Mono.make(q, 1, 0, 1),)) if q > 0 else None)
    lin = _linear(e, name)
    if lin is not None:
        alpha, beta = lin
        return MonoSum((Mono.make(alpha, beta / alpha, -1, 1),))
    if isinstance(e, G.Bin):
        if e.op == "+":
            a, b = _rec(e.left, name), _rec(e.right, name)
            return None if a is None or b is None else a + b
        if e.op == "*":
            a, b = _rec(e.left, name), _rec(e.right, name)
            if a is None or b is None:
                return None
            out = []
            for x in a.terms:
                for y in b.terms:
                    m = _mul(x, y)
                    if m is None:
                        return None
                    out.append(m)
            return MonoSum(tuple(out))
        if e.op == "/":
            a, d = _rec(e.left, name), _single(_rec(e.right, name))
            if a is None or d is None:
                return None
            inv = Mono.make(d.c.pow(Fraction(-1)), d.a, -d.p, 1 / d.r)
            out = []
            for x in a.terms:
                m = _mul(x, inv)
                if m is None:
                    return None
                out.append(m)
            return MonoSum(tuple(out))
        if e.op == "^":
            if not G.variables(e.right):
                try:
                    ex = G.evaluate(e.right, {})
                except G.NotRational:
                    return None
                base = _single(_rec(e.left, name))
                if base is None:
                    # a constant base with constant exponent: a constant
                    if not G.variables(e.left):
                        b = _const_value(e.left)
                        return None if b is None or b <= 0 else MonoSum((Mono.make(Const(b).pow(ex), 1, 0, 1),))
                    return None
                if base.r != 1 and ex.denominator != 1:
                    return None
                return MonoSum((Mono.make(base.c.pow(ex), base.a, base.p * ex, base.r**ex if base.r != 1 else 1),))
            # constant base, affine exponent
            b = _const_value(e.left)
            aff = G.polynomial(e.right, name, max_degree=1)
            if b is None or b <= 0 or aff is None:
                return None
            c0, c1 = aff[0], (aff[1] if len(aff) > 1 else Fraction(0))
            if c1.denominator != 1:
                return None
            return MonoSum((Mono.make(Const(b).pow(c0), 1, 0, b ** int(c1)),))
    if isinstance(e, G.Call) and e.name == "sqrt":
        base = _single(_rec(e.args[0], name))
        if base is None or base.r != 1:
            return None
        return MonoSum((Mono.make(base.c.pow(Fraction(1, 2)), base.a, base.p / 2, 1),))
    return None


def _const_value(e: G.Expr) -> Fraction | None:
    if G.variables(e):
        return None
    try:
        return G.evaluate(e, {})
    except (G.NotRational, ZeroDivisionError, G.GrammarError):
        return None


# -- inequalities between monomials ----------------------------------------------------------------
def mono_le(g: Mono, f: Mono) -> bool:
    """Proof that ``g(k) <= f(k)`` for every real ``k >= 0`` (``False``: not proved).

    Rules, each sufficient:

    1. equal ``r`` and ``p``: the ratio ``g/f = (c_g/c_f) ((k+a_f)/(k+a_g))^p`` is monotone
       between its values at ``0`` and ``inf``, both ``<= 1``;
    2. ``r_g <= r_f``, ``p_f <= p_g`` and ``p_f a_g <= p_g a_f``: the ratio is nonincreasing (its
       log-derivative ``-p_g/(k+a_g) + p_f/(k+a_f) + log(r_g/r_f) <= 0``) and ``g(0) <= f(0)``;
    3. ``r_g <= r_f``, ``p_g >= p_f >= 0``, ``a_g >= max(1, a_f)`` and ``c_g <= c_f``:
       ``(k+a_g)^(-p_g) <= (k+a_g)^(-p_f) <= (k+a_f)^(-p_f)`` since ``k + a_g >= 1``;
    4. ``g`` nonincreasing, ``f`` nondecreasing and ``g(0) <= f(0)``.
    """
    if g.r == f.r and g.p == f.p:
        # sup of the ratio: its value at infinity (c_g / c_f) or at 0 (c_g (a_f / a_g)^p / c_f)
        if g.c.le(f.c) and (g.c * _cpow(f.a / g.a, g.p)).le(f.c):
            return True
    if g.r <= f.r and f.p <= g.p and f.p * g.a <= g.p * f.a and g.at0().le(f.at0()):
        return True
    if g.r <= f.r and g.p >= f.p >= 0 and g.a >= max(Fraction(1), f.a) and g.c.le(f.c):
        return True
    if g.nonincreasing and f.nondecreasing and g.at0().le(f.at0()):
        return True
    return False


def le(g: MonoSum, f: MonoSum) -> tuple[bool, str]:
    """Proof that ``g(k) <= f(k)`` for all ``k >= 0``, with the rule used.

    Rules: ``g = 0``; every monomial of ``g`` below a distinct monomial of ``f`` (:func:`mono_le`,
    greedy matching); ``g`` nonincreasing, ``f`` nondecreasing and ``g(0) <= f(0)``.
    """
    if g.is_zero:
        return True, "g = 0"
    used: set[int] = set()
    ok = True
    for t in g.terms:
        for i, u in enumerate(f.terms):
            if i not in used and mono_le(t, u):
                used.add(i)
                break
        else:
            ok = False
            break
    if ok:
        return True, "termwise (monotone ratios)"
    if g.nonincreasing and f.nondecreasing:
        with flint.ctx.workprec(PREC):
            g0 = sum((t.at0().arb() for t in g.terms), flint.arb(0))
            f0 = sum((t.at0().arb() for t in f.terms), flint.arb(0))
            if g0 <= f0:
                return True, "g nonincreasing, f nondecreasing, g(0) <= f(0)"
    return False, "no rule proves it"


# -- bounds of other closed forms --------------------------------------------------------------------
@dataclass(frozen=True)
class Bounds:
    """Monomial bounds ``lower <= f <= upper`` on the integers ``k >= 0``, and how they were proved.

    ``lower`` is nonincreasing on the reals (so a window's minimum is at its last index);
    ``upper`` is ``None`` when no bound was found.  ``exact`` says ``f`` *is* ``upper``.
    """

    lower: MonoSum
    upper: MonoSum | None
    how: str
    exact: bool = False


def bounds(e: G.Expr, name: str = "k") -> Bounds | None:
    """Bounds of a nonnegative weight: its normal form, or two monomials around a positive rational
    function (proved by Sturm sequences), or ``None``."""
    nf = recognize(e, name)
    if nf is not None:
        return Bounds(nf.minorant(), nf, "normal form", exact=True)
    return _rational_bounds(e, name)


def _rational_bounds(e: G.Expr, name: str) -> Bounds | None:
    try:
        import sympy as sp
    except ImportError:  # pragma: no cover
        return None
    if G.variables(e) - {name}:
        return None
    if _has_calls(e):
        return None
    x = sp.Symbol("x", real=True)
    try:
        f = sp.together(G.to_sympy(e, {name: x}))
        num, den = sp.fraction(f)
        P, Q = sp.Poly(num, x), sp.Poly(den, x)
    except (sp.PolynomialError, sp.GeneratorsNeeded, ValueError, TypeError):
        return None
    if not (P.domain.is_QQ or P.domain.is_ZZ) or not (Q.domain.is_QQ or Q.domain.is_ZZ):
        return None
    if P.degree() > 12 or Q.degree() > 12 or Q.is_zero:
        return None
    if Q.eval(0) < 0:
        P, Q = -P, -Q
    # Q > 0 and P > 0 on [0, inf)
    if not (_positive_on(Q, x) and _positive_on(P, x)):
        return None
    d = Q.degree() - P.degree()
    one = sp.Poly(x + 1, x)
    if d >= 0:
        Pd, Qd = P * one**d, Q
    else:
        Pd, Qd = P, Q * one ** (-d)
    # g(x) = P (x+1)^d / Q is bounded between two positive constants on [0, inf): find them
    import numpy as np

    xs = np.concatenate([np.linspace(0, 10, 201), np.logspace(1, 8, 200)])
    try:
        vals = [float(Pd.eval(sp.Rational(float(v)))) / float(Qd.eval(sp.Rational(float(v)))) for v in xs]
    except (ZeroDivisionError, OverflowError):
        return None
    lead = float(Pd.LC()) / float(Qd.LC())
    lo_est, hi_est = min(min(vals), lead), max(max(vals), lead)
    if not (lo_est > 0):
        return None
    lo = Fraction(lo_est * 0.98).limit_denominator(10**6)
    hi = Fraction(hi_est * 1.02).limit_denominator(10**6)
    for _ in range(20):
        if lo > 0 and _nonneg_on(Pd - sp.Rational(lo.numerator, lo.denominator) * Qd, x):
            break
        lo /= 2
    else:
        return None
    for _ in range(20):
        if _nonneg_on(sp.Rational(hi.numerator, hi.denominator) * Qd - Pd, x):
            break
        hi *= 2
    else:
        return None
    lower = MonoSum((Mono.make(lo, 1, d, 1),))
    upper = MonoSum((Mono.make(hi, 1, d, 1),))
    how = f"rational function between {lo} (k+1)^({-d}) and {hi} (k+1)^({-d}) (Sturm sequences)"
    return Bounds(lower.minorant(), upper, how, exact=False)


def _has_calls(e: G.Expr) -> bool:
    if isinstance(e, G.Call):
        return True
    if isinstance(e, G.Neg):
        return _has_calls(e.arg)
    if isinstance(e, G.Bin):
        return _has_calls(e.left) or _has_calls(e.right)
    return False


def _positive_on(P: Any, x: Any) -> bool:
    """``P(x) > 0`` for every real ``x >= 0`` (exact: no root in ``[0, inf)`` and ``P(0) > 0``)."""
    import sympy as sp

    if P.is_zero:
        return False
    if P.eval(0) <= 0:
        return False
    if P.degree() == 0:
        return True
    return P.count_roots(0, sp.oo) == 0


def _nonneg_on(P: Any, x: Any) -> bool:
    """``P(x) >= 0`` for every real ``x >= 0``, exactly: with ``P = c prod f_i^m_i`` square-free,
    only the factors of odd multiplicity change sign, so ``P >= 0`` on ``[0, inf)`` iff their
    product ``O`` has no root in ``(0, inf)`` and ``c O`` is positive at infinity."""
    import sympy as sp

    if P.is_zero:
        return True
    c, factors = P.sqf_list()
    O = sp.Poly(1, x)
    for f, m in factors:
        if m % 2 == 1:
            O = O * f
    if O.degree() > 0:
        roots = O.count_roots(0, sp.oo) - (1 if O.eval(0) == 0 else 0)
        if roots > 0:
            return False
    return bool(c * O.LC() > 0)

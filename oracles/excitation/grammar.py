"""The expression grammar of sequence specs: a hand-written, bounded tokenizer and parser.

A spec file describes ``S_k`` by closed forms in ``k`` (or in the pulse counter ``m``, or in the
witness arguments ``N`` and ``alpha``).  Their text goes through this grammar only -- never through
``eval`` or ``sympify`` -- and becomes a small immutable AST (:class:`Expr`) that can be printed
back (:func:`unparse`, a canonical form that parses to the same tree), evaluated exactly
(:func:`evaluate`, rationals) or as an Arb ball (:func:`evaluate_arb`), and converted to sympy
(:func:`to_sympy`) by building sympy objects node by node.

Grammar
-------
::

    expr   := term (("+" | "-") term)*
    term   := unary (("*" | "/") unary)*
    unary  := ("+" | "-") unary | power
    power  := atom ("^" unary)?          # right-associative; "**" is accepted for "^"
    atom   := number | name | name "(" expr ("," expr)* ")" | "(" expr ")"
    number := digits ["." digits] [("e" | "E") ["+" | "-"] digits]    # exact: 0.1 is 1/10

Names are the variables a field allows (``k``; ``m``; ``N``, ``alpha``) and the functions of
:data:`FUNCTIONS`: ``floor``, ``ceil``, ``sqrt``, ``log`` (natural), ``abs``, ``min``, ``max`` and
``mod(x, T)`` (``T`` a positive integer constant).  ``-2^2`` is ``-(2^2)``; ``2^-k`` is ``2^(-k)``.

Bounds (checked before any work, see :class:`Limits`)
-----------------------------------------------------
The text length, the number of tokens, the nesting depth and the digits of each number are capped
before parsing goes deeper; a constant exponent must be a rational with a small numerator and
denominator; an exponent that depends on a variable must be affine in the variables, with a small
coefficient, over a positive rational base (``2^(-k)``, ``(1/3)^(2*m+1)``; never ``2^(k^2)`` or
``k^k``).  Evaluation refuses intermediate rationals larger than :attr:`Limits.max_bits` bits.
Every refusal is a :class:`GrammarError` (a :class:`ValueError`) naming the position.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import flint

__all__ = [
    "Expr",
    "Num",
    "Var",
    "Neg",
    "Bin",
    "Call",
    "Limits",
    "LIMITS",
    "FUNCTIONS",
    "GrammarError",
    "NotRational",
    "parse",
    "unparse",
    "evaluate",
    "evaluate_arb",
    "evaluate_number",
    "to_sympy",
    "variables",
    "polynomial",
    "const",
    "var",
    "floor",
    "ceil",
    "sqrt",
    "log",
]


class GrammarError(ValueError):
    """An expression that the grammar refuses: syntax, an unknown name, or a bound exceeded."""


class NotRational(ArithmeticError):
    """An exact evaluation met an irrational value (``sqrt(2)``, ``log(3)``, ``2^(1/2)``)."""


@dataclass(frozen=True)
class Limits:
    """Bounds of the grammar, all checked before the work they bound.

    Attributes
    ----------
    max_chars, max_tokens, max_depth : int
        Length of the text, number of tokens, nesting depth of the tree.
    max_digits : int
        Digits of one number literal (mantissa and exponent together).
    max_exponent : int
        Largest ``|numerator|`` of a constant exponent (and of a decimal literal's ``e`` part).
    max_exponent_den : int
        Largest denominator of a constant exponent.
    max_rate : int
        Largest ``|coefficient|`` of a variable in an exponent, and of its constant term
        (``2^(64*k+1000)`` at most).
    max_base_digits : int
        Digits of numerator and denominator of a base raised to a variable exponent.
    max_bits : int
        Largest numerator or denominator (bits) of an exact intermediate value.
    """

    max_chars: int = 2000
    max_tokens: int = 600
    max_depth: int = 40
    max_digits: int = 60
    max_exponent: int = 1000
    max_exponent_den: int = 64
    max_rate: int = 1000
    max_base_digits: int = 40
    max_bits: int = 1_000_000


LIMITS = Limits()

#: name -> number of arguments (``None``: two or more)
FUNCTIONS: dict[str, int | None] = {
    "floor": 1,
    "ceil": 1,
    "sqrt": 1,
    "log": 1,
    "abs": 1,
    "min": None,
    "max": None,
    "mod": 2,
}


# -- the tree --------------------------------------------------------------------------------------
class Expr:
    """A node of an expression.  Build with Python operators (``1 / (var("k") + 1) ** 2``) or
    :func:`parse`; ``str(e)`` is the canonical text."""

    __slots__ = ()

    def __add__(self, o: Any) -> Expr:
        return Bin("+", self, _lift(o))

    def __radd__(self, o: Any) -> Expr:
        return Bin("+", _lift(o), self)

    def __sub__(self, o: Any) -> Expr:
        return Bin("-", self, _lift(o))

    def __rsub__(self, o: Any) -> Expr:
        return Bin("-", _lift(o), self)

    def __mul__(self, o: Any) -> Expr:
        return Bin("*", self, _lift(o))

    def __rmul__(self, o: Any) -> Expr:
        return Bin("*", _lift(o), self)

    def __truediv__(self, o: Any) -> Expr:
        return Bin("/", self, _lift(o))

    def __rtruediv__(self, o: Any) -> Expr:
        return Bin("/", _lift(o), self)

    def __pow__(self, o: Any) -> Expr:
        return Bin("^", self, _lift(o))

    def __rpow__(self, o: Any) -> Expr:
        return Bin("^", _lift(o), self)

    def __neg__(self) -> Expr:
        return Neg(self)

    def __str__(self) -> str:
        return unparse(self)


@dataclass(frozen=True, eq=True, repr=False)
class Num(Expr):
    """A rational constant."""

    value: Fraction

    def __post_init__(self) -> None:
        if not isinstance(self.value, Fraction) or self.value < 0:
            raise ValueError(f"Num holds a nonnegative Fraction, found {self.value!r} (use const())")

    def __repr__(self) -> str:
        return f"Num({self.value})"


@dataclass(frozen=True, eq=True, repr=False)
class Var(Expr):
    """A variable (``k``, ``m``, ``N``, ``alpha``)."""

    name: str

    def __repr__(self) -> str:
        return f"Var({self.name})"


@dataclass(frozen=True, eq=True, repr=False)
class Neg(Expr):
    """Unary minus."""

    arg: Expr

    def __repr__(self) -> str:
        return f"Neg({self.arg!r})"


@dataclass(frozen=True, eq=True, repr=False)
class Bin(Expr):
    """A binary operation ``+ - * / ^``."""

    op: str
    left: Expr
    right: Expr

    def __repr__(self) -> str:
        return f"Bin({self.op!r}, {self.left!r}, {self.right!r})"


@dataclass(frozen=True, eq=True, repr=False)
class Call(Expr):
    """A call of one of :data:`FUNCTIONS`."""

    name: str
    args: tuple[Expr, ...]

    def __repr__(self) -> str:
        return f"Call({self.name!r}, {self.args!r})"


def _lift(x: Any) -> Expr:
    if isinstance(x, Expr):
        return x
    if isinstance(x, bool):
        raise TypeError("a boolean is not a number")
    if isinstance(x, int | Fraction):
        return const(x)
    if isinstance(x, str):
        return parse(x, variables=("k", "m", "N", "alpha"))
    raise TypeError(f"cannot use {type(x).__name__} {x!r} in an expression (ints, Fractions, Expr)")


def const(x: int | Fraction | str) -> Expr:
    """A constant node; a negative constant is ``Neg(Num(...))`` (the parser's form)."""
    q = Fraction(x)
    return Neg(Num(-q)) if q < 0 else Num(q)


def var(name: str) -> Var:
    """A variable node."""
    return Var(name)


def floor(x: Any) -> Expr:
    return Call("floor", (_lift(x),))


def ceil(x: Any) -> Expr:
    return Call("ceil", (_lift(x),))


def sqrt(x: Any) -> Expr:
    return Call("sqrt", (_lift(x),))


def log(x: Any) -> Expr:
    return Call("log", (_lift(x),))


# -- tokenizer -------------------------------------------------------------------------------------
_TOKEN = re.compile(
    r"\s*(?:(?P<num>\d+(?:\.\d*)?(?:[eE][+-]?\d+)?|\.\d+(?:[eE][+-]?\d+)?)"
    r"|(?P<name>[A-Za-z_][A-Za-z_0-9]*)|(?P<op>\*\*|[-+*/^(),]))"
)


def _tokens(text: str, lim: Limits) -> list[tuple[str, str, int]]:
    if not isinstance(text, str):
        raise GrammarError(f"expected the text of an expression, found {type(text).__name__}")
    if len(text) > lim.max_chars:
        raise GrammarError(f"{len(text)} characters exceeds the limit of {lim.max_chars}")
    out: list[tuple[str, str, int]] = []
    pos = 0
    n = len(text)
    while pos < n:
        if text[pos:].strip() == "":
            break
        m = _TOKEN.match(text, pos)
        if m is None or m.end() == pos:
            at = pos + len(text[pos:]) - len(text[pos:].lstrip())
            raise GrammarError(f"unexpected character {text[at]!r} at position {at}")
        kind = m.lastgroup or ""
        tok = m.group(kind)
        start = m.start(kind)
        if kind == "num" and len(tok) > lim.max_digits:
            raise GrammarError(f"the number at position {start} has {len(tok)} characters (limit {lim.max_digits})")
        if kind == "op" and tok == "**":
            tok = "^"
        out.append((kind, tok, start))
        if len(out) > lim.max_tokens:
            raise GrammarError(f"more than {lim.max_tokens} tokens")
        pos = m.end()
    if not out:
        raise GrammarError("empty expression")
    return out


def _number(tok: str, pos: int, lim: Limits) -> Fraction:
    mant, _, exp = tok.lower().partition("e")
    e = int(exp) if exp else 0
    if abs(e) > lim.max_exponent:
        raise GrammarError(f"the exponent of the number at position {pos} exceeds {lim.max_exponent}")
    if "." in mant:
        whole, _, frac = mant.partition(".")
        q = Fraction(int(whole or "0") * 10 ** len(frac) + int(frac or "0"), 10 ** len(frac))
    else:
        q = Fraction(int(mant))
    return q * Fraction(10) ** e


# -- parser ----------------------------------------------------------------------------------------
class _Parser:
    def __init__(self, tokens: list[tuple[str, str, int]], variables: tuple[str, ...], lim: Limits):
        self.t = tokens
        self.i = 0
        self.vars = variables
        self.lim = lim
        self.depth = 0

    def peek(self) -> tuple[str, str, int] | None:
        return self.t[self.i] if self.i < len(self.t) else None

    def take(self) -> tuple[str, str, int]:
        tok = self.peek()
        if tok is None:
            raise GrammarError("unexpected end of the expression")
        self.i += 1
        return tok

    def expect(self, op: str) -> None:
        tok = self.peek()
        if tok is None or tok[1] != op or tok[0] != "op":
            where = "the end" if tok is None else f"{tok[1]!r} at position {tok[2]}"
            raise GrammarError(f"expected {op!r}, found {where}")
        self.i += 1

    def enter(self) -> None:
        self.depth += 1
        if self.depth > self.lim.max_depth:
            tok = self.peek()
            at = f" at position {tok[2]}" if tok else ""
            raise GrammarError(f"nested deeper than {self.lim.max_depth}{at}")

    def expr(self) -> Expr:
        self.enter()
        node = self.term()
        while (tok := self.peek()) is not None and tok[0] == "op" and tok[1] in "+-":
            self.i += 1
            node = Bin(tok[1], node, self.term())
        self.depth -= 1
        return node

    def term(self) -> Expr:
        node = self.unary()
        while (tok := self.peek()) is not None and tok[0] == "op" and tok[1] in "*/":
            self.i += 1
            rhs = self.unary()
            if tok[1] == "/" and isinstance(node, Num) and isinstance(rhs, Num) and rhs.value != 0:
                node = Num(node.value / rhs.value)  # a rational literal: 3/4 is one constant
            else:
                node = Bin(tok[1], node, rhs)
        return node

    def unary(self) -> Expr:
        tok = self.peek()
        if tok is not None and tok[0] == "op" and tok[1] in "+-":
            self.i += 1
            self.enter()
            arg = self.unary()
            self.depth -= 1
            return Neg(arg) if tok[1] == "-" else arg
        return self.power()

    def power(self) -> Expr:
        base = self.atom()
        tok = self.peek()
        if tok is not None and tok[0] == "op" and tok[1] == "^":
            self.i += 1
            self.enter()
            expo = self.unary()
            self.depth -= 1
            node = Bin("^", base, expo)
            _check_power(node, tok[2], self.lim)
            return node
        return base

    def atom(self) -> Expr:
        kind, tok, pos = self.take()
        if kind == "num":
            return Num(_number(tok, pos, self.lim))
        if kind == "name":
            nxt = self.peek()
            if nxt is not None and nxt[0] == "op" and nxt[1] == "(":
                if tok not in FUNCTIONS:
                    raise GrammarError(f"unknown function {tok!r} at position {pos} (allowed: {', '.join(FUNCTIONS)})")
                self.i += 1
                self.enter()
                args = [self.expr()]
                while (c := self.peek()) is not None and c[0] == "op" and c[1] == ",":
                    self.i += 1
                    args.append(self.expr())
                self.expect(")")
                self.depth -= 1
                arity = FUNCTIONS[tok]
                if (arity is None and len(args) < 2) or (arity is not None and len(args) != arity):
                    want = "two or more" if arity is None else str(arity)
                    raise GrammarError(f"{tok}() at position {pos} takes {want} arguments, found {len(args)}")
                node = Call(tok, tuple(args))
                if tok == "mod":
                    T = _constant(args[1])
                    if T is None or T.denominator != 1 or not (1 <= T <= 10**6):
                        raise GrammarError(f"mod(x, T) at position {pos}: T must be an integer constant in [1, 10^6]")
                return node
            if tok in FUNCTIONS:
                raise GrammarError(f"function {tok!r} at position {pos} needs arguments in parentheses")
            if tok not in self.vars:
                allowed = ", ".join(self.vars) if self.vars else "none"
                raise GrammarError(f"unknown name {tok!r} at position {pos} (variables allowed here: {allowed})")
            return Var(tok)
        if tok == "(":
            self.enter()
            node = self.expr()
            self.expect(")")
            self.depth -= 1
            return node
        raise GrammarError(f"unexpected {tok!r} at position {pos}")


def parse(text: str, *, variables: tuple[str, ...] | list[str] = ("k",), limits: Limits = LIMITS) -> Expr:
    """Parse an expression (see the module docstring); the only variables allowed are ``variables``.

    Raises
    ------
    GrammarError
        With the position, for a syntax error, an unknown name or function, or a bound exceeded.
    """
    toks = _tokens(text, limits)
    p = _Parser(toks, tuple(variables), limits)
    node = p.expr()
    if p.peek() is not None:
        kind, tok, pos = p.peek()  # type: ignore[misc]
        raise GrammarError(f"unexpected {tok!r} at position {pos}")
    return node


# -- analysis helpers ----------------------------------------------------------------------------
def variables(e: Expr) -> frozenset[str]:
    """The variables occurring in ``e``."""
    if isinstance(e, Var):
        return frozenset((e.name,))
    if isinstance(e, Num):
        return frozenset()
    if isinstance(e, Neg):
        return variables(e.arg)
    if isinstance(e, Bin):
        return variables(e.left) | variables(e.right)
    if isinstance(e, Call):
        out: frozenset[str] = frozenset()
        for a in e.args:
            out |= variables(a)
        return out
    raise TypeError(e)


def _constant(e: Expr) -> Fraction | None:
    """Exact value of a variable-free expression, if rational and cheap; else ``None``."""
    if variables(e):
        return None
    try:
        return evaluate(e, {})
    except (NotRational, GrammarError, ZeroDivisionError, ValueError):
        return None


def polynomial(e: Expr, name: str, *, max_degree: int = 16) -> list[Fraction] | None:
    """Coefficients ``[c0, c1, ...]`` of ``e`` as a polynomial in ``name`` (other variables not
    allowed), or ``None`` when ``e`` is not a polynomial of degree <= ``max_degree``."""

    def mul(a: list[Fraction], b: list[Fraction]) -> list[Fraction] | None:
        if len(a) + len(b) - 2 > max_degree:
            return None
        out = [Fraction(0)] * (len(a) + len(b) - 1)
        for i, x in enumerate(a):
            for j, y in enumerate(b):
                out[i + j] += x * y
        return out

    def add(a: list[Fraction], b: list[Fraction], s: int) -> list[Fraction]:
        out = [Fraction(0)] * max(len(a), len(b))
        for i, x in enumerate(a):
            out[i] += x
        for i, y in enumerate(b):
            out[i] += s * y
        return out

    def go(x: Expr) -> list[Fraction] | None:
        if isinstance(x, Num):
            return [x.value]
        if isinstance(x, Var):
            return [Fraction(0), Fraction(1)] if x.name == name else None
        if isinstance(x, Neg):
            a = go(x.arg)
            return None if a is None else [-c for c in a]
        if isinstance(x, Bin):
            if x.op in "+-":
                a, b = go(x.left), go(x.right)
                return None if a is None or b is None else add(a, b, 1 if x.op == "+" else -1)
            if x.op == "*":
                a, b = go(x.left), go(x.right)
                return None if a is None or b is None else mul(a, b)
            if x.op == "/":
                a, c = go(x.left), _constant(x.right)
                if a is None or c is None or c == 0:
                    return None
                return [v / c for v in a]
            if x.op == "^":
                a, e = go(x.left), _constant(x.right)
                if a is None or e is None or e.denominator != 1 or not (0 <= e <= max_degree):
                    return None
                out: list[Fraction] | None = [Fraction(1)]
                for _ in range(int(e)):
                    out = mul(out, a) if out is not None else None
                return out
        return None

    coeffs = go(e)
    if coeffs is None:
        return None
    while len(coeffs) > 1 and coeffs[-1] == 0:
        coeffs.pop()
    return coeffs


def _affine(e: Expr) -> dict[str, Fraction] | None:
    """``{"": c0, "k": c1, ...}`` if ``e`` is affine in its variables (rational coefficients)."""
    names = sorted(variables(e))
    if not names:
        c = _constant(e)
        return None if c is None else {"": c}
    if len(names) > 1:
        return None
    p = polynomial(e, names[0], max_degree=1)
    if p is None:
        return None
    return {"": p[0], names[0]: p[1] if len(p) > 1 else Fraction(0)}


def _check_power(node: Bin, pos: int, lim: Limits) -> None:
    base, expo = node.left, node.right
    if not variables(expo):
        e = _constant(expo)
        if e is None:
            raise GrammarError(f"the exponent at position {pos} must be a rational constant or affine in a variable")
        if abs(e.numerator) > lim.max_exponent or e.denominator > lim.max_exponent_den:
            raise GrammarError(
                f"the exponent {e} at position {pos} is too large (|numerator| <= {lim.max_exponent}, "
                f"denominator <= {lim.max_exponent_den})"
            )
        return
    if variables(base):
        raise GrammarError(f"at position {pos}: a variable exponent needs a constant base (no k^k)")
    b = _constant(base)
    if b is None or b <= 0:
        raise GrammarError(f"at position {pos}: a variable exponent needs a positive rational base")
    if len(str(b.numerator)) > lim.max_base_digits or len(str(b.denominator)) > lim.max_base_digits:
        raise GrammarError(f"at position {pos}: the base {b} of a variable exponent has too many digits")
    aff = _affine(expo)
    if aff is None:
        raise GrammarError(f"the exponent at position {pos} must be affine in the variable (no 2^(k^2))")
    for v in aff.values():
        if abs(v) > lim.max_rate:
            raise GrammarError(f"the exponent at position {pos} has a coefficient {v} beyond +-{lim.max_rate}")


# -- printing --------------------------------------------------------------------------------------
_PREC = {"+": 1, "-": 1, "*": 2, "/": 2, "^": 4}


def _prec(e: Expr) -> int:
    if isinstance(e, Num):
        return 5 if e.value.denominator == 1 else 2
    if isinstance(e, Neg):
        return 3
    if isinstance(e, Bin):
        return _PREC[e.op]
    return 5


def unparse(e: Expr) -> str:
    """Canonical text of ``e``; :func:`parse` of it gives the same tree (the parser folds a
    quotient of two number literals, ``3/4``, into one rational constant)."""
    if isinstance(e, Num):
        q = e.value
        return str(q.numerator) if q.denominator == 1 else f"{q.numerator}/{q.denominator}"
    if isinstance(e, Var):
        return e.name
    if isinstance(e, Call):
        return f"{e.name}(" + ", ".join(unparse(a) for a in e.args) + ")"
    if isinstance(e, Neg):
        s = unparse(e.arg)
        return f"-({s})" if _prec(e.arg) < 3 or (isinstance(e.arg, Num) and e.arg.value.denominator != 1) else f"-{s}"
    if isinstance(e, Bin):
        p = _PREC[e.op]
        ls, rs = unparse(e.left), unparse(e.right)
        if e.op == "^":
            # right-associative: the base needs parentheses unless it is an atom
            if _prec(e.left) <= 4:
                ls = f"({ls})"
            if _prec(e.right) < 3 or (isinstance(e.right, Num) and e.right.value.denominator != 1):
                rs = f"({rs})"
            return f"{ls}^{rs}"
        if _prec(e.left) < p:
            ls = f"({ls})"
        # left-associative: a right operand of the same precedence needs parentheses
        if _prec(e.right) <= p:
            rs = f"({rs})"
        return f"{ls} {e.op} {rs}" if p == 1 else f"{ls}{e.op}{rs}"
    raise TypeError(e)


# -- evaluation ------------------------------------------------------------------------------------
def _guard(q: Fraction, lim: Limits) -> Fraction:
    if q.numerator.bit_length() > lim.max_bits or q.denominator.bit_length() > lim.max_bits:
        raise GrammarError(f"an intermediate value exceeds {lim.max_bits} bits")
    return q


def _iroot(n: int, b: int) -> int | None:
    """The integer ``b``-th root of ``n >= 0`` if exact."""
    if n < 2:
        return n
    r = int(round(n ** (1.0 / b))) if n.bit_length() < 1000 else 1 << (n.bit_length() // b)
    # Newton iteration for robustness on huge n
    for _ in range(200):
        nr = ((b - 1) * r + n // r ** (b - 1)) // b
        if abs(nr - r) <= 1:
            r = nr
            break
        r = nr
    for c in (r - 1, r, r + 1):
        if c >= 0 and c**b == n:
            return c
    return None


def _qpow(x: Fraction, e: Fraction, lim: Limits) -> Fraction:
    if x == 0:
        if e <= 0:
            raise ZeroDivisionError("0 raised to a nonpositive power")
        return Fraction(0)
    p, q = e.numerator, e.denominator
    if q != 1:
        if x < 0:
            raise NotRational(f"{x}^{e} is not real")
        a, b = _iroot(x.numerator, q), _iroot(x.denominator, q)
        if a is None or b is None:
            raise NotRational(f"{x}^({e}) is irrational")
        x = Fraction(a, b)
    bits = abs(p) * max(x.numerator.bit_length(), x.denominator.bit_length())
    if bits > lim.max_bits:
        raise GrammarError(f"a power exceeds {lim.max_bits} bits")
    return x**p


def evaluate(e: Expr, env: dict[str, Any], *, limits: Limits = LIMITS) -> Fraction:
    """Exact value of ``e`` with the variables of ``env`` (ints or Fractions).

    Raises
    ------
    NotRational
        When the value is irrational (then use :func:`evaluate_arb`).
    ZeroDivisionError, GrammarError
        Division by zero; a value beyond the bit limit; ``log`` of a nonpositive number.
    """
    if isinstance(e, Num):
        return e.value
    if isinstance(e, Var):
        try:
            return Fraction(env[e.name])
        except KeyError:
            raise GrammarError(f"no value for the variable {e.name!r}") from None
    if isinstance(e, Neg):
        return -evaluate(e.arg, env, limits=limits)
    if isinstance(e, Bin):
        a = evaluate(e.left, env, limits=limits)
        b = evaluate(e.right, env, limits=limits)
        if e.op == "+":
            return _guard(a + b, limits)
        if e.op == "-":
            return _guard(a - b, limits)
        if e.op == "*":
            return _guard(a * b, limits)
        if e.op == "/":
            if b == 0:
                raise ZeroDivisionError(f"division by zero in {unparse(e)}")
            return _guard(a / b, limits)
        return _qpow(a, b, limits)
    if isinstance(e, Call):
        vals = [evaluate(a, env, limits=limits) for a in e.args]
        x = vals[0]
        if e.name == "floor":
            return Fraction(math.floor(x))
        if e.name == "ceil":
            return Fraction(math.ceil(x))
        if e.name == "abs":
            return abs(x)
        if e.name == "min":
            return min(vals)
        if e.name == "max":
            return max(vals)
        if e.name == "mod":
            return x - vals[1] * math.floor(x / vals[1])
        if e.name == "sqrt":
            if x < 0:
                raise GrammarError(f"sqrt of the negative number {x}")
            return _qpow(x, Fraction(1, 2), limits)
        if e.name == "log":
            if x <= 0:
                raise GrammarError(f"log of the nonpositive number {x}")
            if x == 1:
                return Fraction(0)
            raise NotRational(f"log({x}) is irrational")
    raise TypeError(e)


def _arb(q: Fraction) -> flint.arb:
    return flint.arb(flint.fmpq(q.numerator, q.denominator)) if q.denominator != 1 else flint.arb(q.numerator)


def evaluate_arb(e: Expr, env: dict[str, Any], *, limits: Limits = LIMITS) -> flint.arb:
    """An Arb ball enclosing the value of ``e`` (at flint's current working precision; call inside
    ``with ArbBackend(...).scope():``).  Exact sub-results are kept exact as long as possible.

    Raises
    ------
    ArithmeticError
        When a floor/ceil/min/max/comparison cannot be decided on overlapping balls, or ``sqrt``/``log``
        of a ball that is not certainly positive.
    """
    try:
        return _arb(evaluate(e, env, limits=limits))
    except NotRational:
        pass
    return _ev_arb(e, env, limits)


def evaluate_number(e: Expr, env: dict[str, Any], *, limits: Limits = LIMITS, prec: int = 128) -> Fraction:
    """The exact value of ``e`` when it is rational and decidable: :func:`evaluate`, else Arb at
    ``prec`` and ``4 prec`` bits, accepted only if the ball is exact (e.g. ``ceil`` of an
    irrational).  Raises :class:`NotRational` otherwise."""
    try:
        return evaluate(e, env, limits=limits)
    except NotRational:
        pass
    for bits in (prec, 4 * prec):
        with flint.ctx.workprec(bits):
            try:
                v = _ev_arb(e, env, limits)
            except ArithmeticError:
                continue
            if v.is_exact():
                man, exp = v.mid().man_exp()
                man, exp = int(man), int(exp)
                return Fraction(man * 2**exp) if exp >= 0 else Fraction(man, 2**-exp)
    raise NotRational(f"{unparse(e)} is not decided as a rational number")


def _ev_arb(e: Expr, env: dict[str, Any], lim: Limits) -> flint.arb:
    try:
        return _arb(evaluate(e, env, limits=lim))
    except NotRational:
        pass
    if isinstance(e, Neg):
        return -_ev_arb(e.arg, env, lim)
    if isinstance(e, Bin):
        a, b = _ev_arb(e.left, env, lim), _ev_arb(e.right, env, lim)
        if e.op == "+":
            return a + b
        if e.op == "-":
            return a - b
        if e.op == "*":
            return a * b
        if e.op == "/":
            if not (b > 0 or b < 0):
                raise ArithmeticError(f"cannot certify a nonzero divisor in {unparse(e)}")
            return a / b
        if not (a > 0):
            raise ArithmeticError(f"cannot certify a positive base in {unparse(e)}")
        return a**b
    if isinstance(e, Call):
        vals = [_ev_arb(a, env, lim) for a in e.args]
        x = vals[0]
        if e.name in ("floor", "ceil"):
            f = x.floor() if e.name == "floor" else x.ceil()
            if not f.is_exact():
                raise ArithmeticError(f"{e.name} of {x.str(10)} is undecided at this precision")
            return f
        if e.name == "abs":
            return abs(x)
        if e.name in ("min", "max"):
            out = vals[0]
            for v in vals[1:]:
                out = out.min(v) if e.name == "min" else out.max(v)
            return out
        if e.name == "mod":
            q = (x / vals[1]).floor()
            if not q.is_exact():
                raise ArithmeticError(f"mod of {x.str(10)} is undecided at this precision")
            return x - vals[1] * q
        if e.name == "sqrt":
            if not (x >= 0):
                raise ArithmeticError(f"cannot certify a nonnegative argument of sqrt: {x.str(10)}")
            return x.sqrt()
        if e.name == "log":
            if not (x > 0):
                raise ArithmeticError(f"cannot certify a positive argument of log: {x.str(10)}")
            return x.log()
    raise TypeError(e)


# -- sympy -------------------------------------------------------------------------------------------
def to_sympy(e: Expr, symbols: dict[str, Any] | None = None) -> Any:
    """The sympy expression of ``e``, built node by node (no text reaches sympy).

    ``symbols`` maps variable names to sympy symbols; by default ``k``, ``m``, ``N`` are
    nonnegative integer symbols and ``alpha`` a positive real one.
    """
    import sympy as sp

    syms = dict(symbols or {})

    def sym(name: str) -> Any:
        if name not in syms:
            syms[name] = (
                sp.Symbol(name, positive=True) if name == "alpha" else sp.Symbol(name, integer=True, nonnegative=True)
            )
        return syms[name]

    def go(x: Expr) -> Any:
        if isinstance(x, Num):
            return sp.Rational(x.value.numerator, x.value.denominator)
        if isinstance(x, Var):
            return sym(x.name)
        if isinstance(x, Neg):
            return -go(x.arg)
        if isinstance(x, Bin):
            a, b = go(x.left), go(x.right)
            return {"+": lambda: a + b, "-": lambda: a - b, "*": lambda: a * b, "/": lambda: a / b, "^": lambda: a**b}[
                x.op
            ]()
        if isinstance(x, Call):
            args = [go(a) for a in x.args]
            f = {
                "floor": sp.floor,
                "ceil": sp.ceiling,
                "sqrt": sp.sqrt,
                "log": sp.log,
                "abs": sp.Abs,
                "min": sp.Min,
                "max": sp.Max,
                "mod": sp.Mod,
            }[x.name]
            return f(*args)
        raise TypeError(x)

    return go(e)

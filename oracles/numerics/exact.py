"""The exact layer: exact numbers, rational matrices, definiteness, spectra, certified comparisons.

Everything in the house that computes exactly -- the number backends, the engine, the claims, the
reference estimators and the excitation toolkit -- converts and decides through this module, so
that each conversion and each decision is written once.

Numbers
-------
* :func:`parse_exact` -- the exact :class:`~fractions.Fraction` of an exact number (``int``,
  ``Fraction``, flint ``fmpq``/``fmpz``, a sympy ``Rational``, mpmath ``mpf``, an exact Arb ball,
  a float's binary value) or of a decimal/rational string, read by a regular grammar (never
  ``eval``, never sympify);
* :func:`to_fmpq` -- the same value as a flint ``fmpq``; ``str`` of either is the exact text
  ``"p/q"`` (``"p"`` for an integer);
* :func:`to_float` -- the nearest float of an exact number or the midpoint of a ball.

Rational matrices
-----------------
The matrix type is flint's ``fmpq_mat`` (:func:`qmat`, :func:`qvec`); the excitation toolkit keeps
its hashable tuples of Fraction rows (:data:`QMat`, :func:`qrows`), and every function below takes
either, or nested rows of exact numbers.

Definiteness and spectra
------------------------
A matrix is first checked symmetric (never a real part of a complex eigenvalue is read as an
eigenvalue): a matrix that is not symmetric is neither positive semidefinite nor positive definite.

* :func:`is_psd`, :func:`is_pd` -- exactly for rational matrices: a real symmetric matrix is
  positive semidefinite (definite) iff the coefficients of ``(-1)^n det(-x I - A) = prod (x +
  lambda_i)`` are all nonnegative (positive), since its characteristic polynomial has real roots
  only; for Arb ball matrices from the enclosure of ``lambda_min`` (:class:`UndecidableError` when
  the ball cannot decide);
* :func:`eigenvalues` -- every eigenvalue of a rational symmetric matrix with its multiplicity,
  rational ones exactly (``fmpq``), the others as Arb balls of the roots of their irreducible
  factors (call inside ``with backend.scope():`` for at least the backend's precision);
* :func:`eigenvalue_balls` -- Arb balls enclosing the eigenvalues of a symmetric ball (or rational)
  matrix at the working precision, clusters allowed;
* :func:`lam`, :func:`lam_max`, :func:`lam_min` -- ``lambda_i`` numbered as in the thesis (section
  4.2: ``lambda_1 = lambda_max``), exact for rational matrices, balls otherwise;
* :func:`lambda_min_bounds` -- rationals ``lo <= lambda_min(A) <= hi``, both certified.

Certified comparisons
---------------------
:func:`less` decides ``x < y`` for exact numbers and balls (:class:`UndecidableError` when a ball
straddles), :func:`rmax` and :func:`rmin` enclose a maximum and a minimum without deciding anything,
:func:`loewner_le` and :func:`loewner_ge` decide the Loewner order exactly, and :func:`pd_certified`
and :func:`arb_ge` decide positive definiteness of ball matrices by an LDL^T factorisation.
"""

from __future__ import annotations

import math
import re
import sys
from collections.abc import Iterable, Sequence
from fractions import Fraction
from typing import Any

import flint
import mpmath
import numpy as np

__all__ = [
    "NotSymmetricError",
    "symmetric_rows",
    "UndecidableError",
    "MAX_NUMBER_STRING",
    "MAX_DECIMAL_EXPONENT",
    "RATIONAL",
    "MPF",
    "parse_exact",
    "mpf_fraction",
    "to_fmpq",
    "to_float",
    "QMat",
    "qmat",
    "qvec",
    "qrows",
    "to_fractions",
    "to_arb",
    "cayley",
    "is_symmetric",
    "is_psd",
    "is_pd",
    "loewner_le",
    "loewner_ge",
    "eigenvalues",
    "eigenvalue_balls",
    "lam",
    "lam_max",
    "lam_min",
    "lambda_min_bounds",
    "short_rational_below",
    "sqnorm",
    "less",
    "rmax",
    "rmin",
    "pd_certified",
    "arb_ge",
]


class UndecidableError(ArithmeticError):
    """A comparison of balls cannot be decided at the current precision."""


# -- numbers ------------------------------------------------------------------------------------------
#: A rational number string ``"p/q"`` (the backends parse it exactly; decimals go to their own parsers).
RATIONAL = re.compile(r"^\s*([+-]?[0-9]+)\s*/\s*([0-9]+)\s*$", re.ASCII)
_DECIMAL = re.compile(r"^\s*[+-]?([0-9]+(\.[0-9]*)?|\.[0-9]+)([eE]([+-]?[0-9]+))?\s*$", re.ASCII)
#: Longest number string parse_exact reads (characters) and largest decimal exponent: checked before
#: any arithmetic, so "1e100000000" is refused at once instead of building a 10^8-digit integer.
MAX_NUMBER_STRING = 100_000
MAX_DECIMAL_EXPONENT = 10_000

#: The base class of every mpmath context's ``mpf``.
MPF = mpmath.ctx_mp_python._mpf


def mpf_fraction(x: Any) -> Fraction:
    """Exact value of an mpmath ``mpf`` or a flint ``arf`` midpoint."""
    if isinstance(x, MPF):
        sign, man, exp, _ = x._mpf_
        man, exp = (-int(man) if sign else int(man)), int(exp)
    else:
        man, exp = x.man_exp()
        man, exp = int(man), int(exp)
    return Fraction(man * 2**exp) if exp >= 0 else Fraction(man, 2**-exp)


def _sympy_rational(x: Any) -> bool:
    sp = sys.modules.get("sympy")  # never imported here: a sympy number exists only if sympy is loaded
    return sp is not None and isinstance(x, sp.Rational)


def parse_exact(x: Any) -> Fraction:
    """Exact rational value of a number or of a decimal/rational string (no ``eval``, no sympify).

    Accepts ``int``, ``float`` (its exact binary value), numpy scalars, :class:`~fractions.Fraction`,
    flint ``fmpq``/``fmpz``, sympy ``Rational``/``Integer``, mpmath ``mpf`` and exact flint ``arb``
    (zero radius).

    Raises
    ------
    ValueError
        For strings that are neither decimal (``"-1.25e-3"``) nor rational (``"3/4"``), for
        non-finite numbers and for balls with a nonzero radius.
    """
    if isinstance(x, Fraction):
        return x
    if isinstance(x, flint.fmpq):
        return Fraction(int(x.p), int(x.q))
    if isinstance(x, bool | np.bool_):
        raise ValueError(f"not a number: {x!r}")
    if isinstance(x, int):
        return Fraction(x)
    if isinstance(x, float | np.floating):
        if not math.isfinite(float(x)):
            raise ValueError(f"not a finite number: {x!r}")
        return Fraction(float(x))
    if isinstance(x, np.integer):
        return Fraction(int(x))
    if isinstance(x, flint.fmpz):
        return Fraction(int(x))
    if isinstance(x, MPF):
        if not mpmath.isfinite(x):
            raise ValueError(f"not a finite number: {x!r}")
        return mpf_fraction(x)
    if isinstance(x, flint.arb):
        if not x.is_finite():
            raise ValueError(f"not a finite number: {x!r}")
        if not x.is_exact():
            raise ValueError(f"a ball with nonzero radius has no exact value: {x!r}")
        return mpf_fraction(x.mid())
    if isinstance(x, str):
        if len(x) > MAX_NUMBER_STRING:
            raise ValueError(f"number string of {len(x)} characters (the limit is {MAX_NUMBER_STRING})")
        m = RATIONAL.match(x)
        if m:
            q = int(m.group(2))
            if q == 0:
                raise ValueError(f"zero denominator in {x[:40]!r}")
            return Fraction(int(m.group(1)), q)
        m = _DECIMAL.match(x)
        if m:
            e = (m.group(4) or "0").lstrip("+-").lstrip("0") or "0"
            if len(e) > 6 or int(e) > MAX_DECIMAL_EXPONENT:
                raise ValueError(f"number {x[:40]!r}: decimal exponent beyond +-{MAX_DECIMAL_EXPONENT}")
            return Fraction(x.strip())
        raise ValueError(f"not a decimal or rational number: {x[:40]!r}")
    if _sympy_rational(x):
        return Fraction(int(x.p), int(x.q))
    raise ValueError(f"cannot read {type(x).__name__} {x!r} as an exact number")


def to_fmpq(x: Any) -> flint.fmpq:
    """The exact ``fmpq`` of anything :func:`parse_exact` reads."""
    if isinstance(x, flint.fmpq):
        return x
    if isinstance(x, flint.fmpz):
        return flint.fmpq(x)
    f = parse_exact(x)
    return flint.fmpq(f.numerator, f.denominator)


def to_float(x: Any) -> float:
    """Nearest float of an exact number (correctly rounded) or of a ball's midpoint.

    A value beyond the float range gives an infinity of its sign."""
    try:
        if isinstance(x, flint.arb):
            return float(x.mid())
        if isinstance(x, flint.fmpq):
            return int(x.p) / int(x.q)  # the correctly rounded quotient, as float(Fraction)
        return float(x)
    except OverflowError:  # a huge exact value: its sign, at infinite size
        return -math.inf if x < 0 else math.inf


# -- rational matrices ----------------------------------------------------------------------------------
#: A rational matrix as a hashable tuple of Fraction rows (the excitation toolkit's form).
QMat = tuple[tuple[Fraction, ...], ...]


def qmat(rows: Any) -> flint.fmpq_mat:
    """An exact ``fmpq_mat`` from nested rows of exact numbers (Fractions, ints, decimal strings)."""
    if isinstance(rows, flint.fmpq_mat):
        return rows
    if isinstance(rows, flint.fmpz_mat):
        return flint.fmpq_mat(rows)
    rr = [list(r) for r in rows]
    if not rr:
        raise ValueError("empty matrix")
    return flint.fmpq_mat([[to_fmpq(v) for v in r] for r in rr])


def qvec(v: Sequence[Any]) -> flint.fmpq_mat:
    """An exact column ``(n, 1)`` from a sequence of exact numbers."""
    return flint.fmpq_mat([[to_fmpq(x)] for x in v])


def qrows(A: Any) -> QMat:
    """A :data:`QMat` (tuple of Fraction rows) from an ``fmpq_mat`` or nested rows of exact numbers."""
    if isinstance(A, flint.fmpq_mat):
        return tuple(tuple(parse_exact(A[i, j]) for j in range(A.ncols())) for i in range(A.nrows()))
    return tuple(tuple(parse_exact(x) for x in r) for r in A)


def to_fractions(A: Any) -> list[list[Fraction]]:
    """Nested lists of :class:`~fractions.Fraction` (for witness inputs) of a rational matrix."""
    return [list(r) for r in qrows(A)]


def to_arb(A: Any) -> flint.arb_mat:
    """An ``arb_mat`` of a rational matrix (entries rounded to the working precision) or an
    ``arb_mat`` as it is."""
    if isinstance(A, flint.arb_mat):
        return A
    if isinstance(A, flint.fmpq_mat):
        return flint.arb_mat(A)
    return flint.arb_mat([[flint.arb(to_fmpq(x)) for x in r] for r in A])


def cayley(skew: Sequence[Any], n: int) -> flint.fmpq_mat:
    """The rational orthogonal matrix ``(I - K)(I + K)^{-1}`` (the Cayley transform), ``K`` the skew
    matrix with upper triangle ``skew`` (row by row, exact numbers)."""
    K = flint.fmpq_mat(n, n)
    it = iter(skew)
    for i in range(n):
        for j in range(i + 1, n):
            v = to_fmpq(next(it))
            K[i, j], K[j, i] = v, -v
    Id = flint.fmpq_mat(n, n)
    for i in range(n):
        Id[i, i] = 1
    return (Id - K) * (Id + K).inv()


def _exact_matrix(A: Any) -> flint.fmpq_mat | None:
    """``A`` as an ``fmpq_mat`` when it is rational, ``None`` for a ball (or mpmath) matrix."""
    if isinstance(A, flint.fmpq_mat | flint.fmpz_mat):
        return qmat(A)
    if isinstance(A, flint.arb_mat) or hasattr(A, "rows") and hasattr(A, "cols"):
        return None
    return qmat(A)


def _ball_matrix(A: Any) -> flint.arb_mat:
    """An ``arb_mat`` enclosing ``A`` (rational entries rounded outwards, mpmath entries exactly)."""
    if isinstance(A, flint.arb_mat):
        return A
    if isinstance(A, flint.fmpq_mat | flint.fmpz_mat):
        return flint.arb_mat(A)
    if hasattr(A, "rows") and hasattr(A, "cols"):  # an mpmath matrix
        return flint.arb_mat([[flint.arb(to_fmpq(A[i, j])) for j in range(A.cols)] for i in range(A.rows)])
    return to_arb(A)


def is_symmetric(A: Any) -> bool:
    """Whether ``A`` is square and symmetric: exactly for a rational matrix; for a ball matrix,
    whether it holds a symmetric matrix (every pair ``A_ij``, ``A_ji`` overlaps)."""
    Q = _exact_matrix(A)
    if Q is not None:
        return Q.nrows() == Q.ncols() and Q == Q.transpose()
    M = _ball_matrix(A)
    n = M.nrows()
    return n == M.ncols() and all(M[i, j].overlaps(M[j, i]) for i in range(n) for j in range(i))


def _signed_charpoly(Q: flint.fmpq_mat) -> list[Any]:
    """The coefficients of ``prod (x + lambda_i) = (-1)^n charpoly(-x)``, constant term first."""
    n = Q.nrows()
    c = Q.charpoly().coeffs()  # c_0 + c_1 x + ... + c_n x^n with c_n = 1
    return [((-1) ** (n - j)) * c[j] for j in range(n + 1)]


def is_psd(A: Any) -> bool:
    """Whether the symmetric matrix ``A`` is positive semidefinite (``False`` if not symmetric).

    Exact for a rational matrix (the module docstring).  A ball matrix is decided by the enclosure
    of ``lambda_min``; :class:`UndecidableError` when the ball contains 0 without being exactly 0.
    """
    if not is_symmetric(A):
        return False
    Q = _exact_matrix(A)
    if Q is not None:
        return all(c >= 0 for c in _signed_charpoly(Q))
    m = lam_min(A)
    if m >= 0:
        return True
    if m < 0:
        return False
    raise UndecidableError(f"lambda_min {m} undecided against 0")


def is_pd(A: Any) -> bool:
    """Whether the symmetric matrix ``A`` is positive definite (``False`` if not symmetric).

    Exact for a rational matrix; a ball matrix by the enclosure of ``lambda_min``
    (:class:`UndecidableError` when that ball contains 0).
    """
    if not is_symmetric(A):
        return False
    Q = _exact_matrix(A)
    if Q is not None:
        return all(c > 0 for c in _signed_charpoly(Q))
    m = lam_min(A)
    if m > 0:
        return True
    if m <= 0:
        return False
    raise UndecidableError(f"lambda_min {m} undecided")


def loewner_le(A: Any, B: Any) -> bool:
    """Exact test of ``A <= B`` in the Loewner order (``B - A`` positive semidefinite)."""
    return is_psd(qmat(B) - qmat(A))


def loewner_ge(A: Any, alpha: Any) -> bool:
    """Exact test of ``A >= alpha I`` for a rational symmetric ``A`` and a rational ``alpha``."""
    Q = qmat(A)
    a = to_fmpq(alpha)
    D = flint.fmpq_mat(Q.nrows(), Q.ncols())
    for i in range(min(Q.nrows(), Q.ncols())):
        D[i, i] = a
    return is_psd(Q - D)


# -- spectra --------------------------------------------------------------------------------------------
class NotSymmetricError(ValueError):
    """An eigenvalue (or definiteness) of a matrix that is not symmetric was asked: the thesis's
    ``P^n``/``N^n`` hypotheses are about symmetric matrices, so such an input is outside them."""


def symmetric_rows(rows: Any) -> bool:
    """Whether exact input rows (nested lists of rationals) form a square symmetric matrix, decided
    exactly -- the check a hypothesis on an input matrix makes before its definiteness."""
    try:
        n = len(rows)
        if any(len(r) != n for r in rows):
            return False
        q = [[parse_exact(x) for x in r] for r in rows]
    except (TypeError, ValueError, ArithmeticError):
        return False
    return all(q[i][j] == q[j][i] for i in range(n) for j in range(i + 1, n))


def _require_symmetric(A: Any, what: str) -> None:
    if not is_symmetric(A):
        raise NotSymmetricError(f"{what}: the matrix is not symmetric")


def eigenvalues(A: Any) -> list[Any]:
    """The eigenvalues of a rational symmetric matrix, largest first, repeated by multiplicity.

    Rational eigenvalues (linear factors of the characteristic polynomial over Q) are returned
    *exactly* as ``fmpq``; the others as Arb balls enclosing them (the simple roots of each
    irreducible factor, isolated by :func:`_factor_roots`).  Arithmetic mixing the two gives balls,
    so a relation that only meets rational eigenvalues stays exact and ties are decided.

    Raises
    ------
    ValueError
        ``A`` is not square and symmetric.
    UndecidableError
        A root ball excludes the real axis, or the exact isolation found fewer real roots than the
        degree (both impossible for a symmetric matrix; reported, not trusted).
    """
    M = qmat(A)
    _require_symmetric(M, "eigenvalues")
    out: list[Any] = []
    _, factors = M.charpoly().factor()
    for f, mult in factors:
        c = f.coeffs()
        if f.degree() == 1:
            out.extend([-c[0] / c[1]] * int(mult))
            continue
        out.extend([r for r in _factor_roots(f) for _ in range(int(mult))])

    def key(x: Any) -> Any:
        b = x if isinstance(x, flint.arb) else flint.arb(x)
        return flint.arb(b.mid())  # exact midpoints compare without overflow

    # balls of distinct roots are disjoint, so their midpoints order them
    out.sort(key=key, reverse=True)
    return out


def _factor_roots(f: Any) -> list[Any]:
    """Arb balls for the real roots of an irreducible rational polynomial ``f`` of a symmetric matrix.

    First the eigenvalues of its companion matrix certified by Rump's method (``acb_mat.eig``,
    algorithm ``"rump"``: each ball provably holds exactly one root) at twice and four times the
    working precision -- a millisecond when the roots are apart.  Roots that agree to more bits
    than that (eigenvalues of a symmetric matrix equal to thousands of bits, as after many exact forgetting
    steps; flint's ``complex_roots`` ran for more than 20 minutes on such a cubic with 5000-bit
    coefficients) are isolated exactly instead: Sturm counts and bisection on rational endpoints
    (:func:`_sturm_roots`), which always terminates.
    """
    c = f.coeffs()
    d = f.degree()
    C = flint.fmpq_mat(d, d)
    for i in range(1, d):
        C[i, i - 1] = 1
    for i in range(d):
        C[i, d - 1] = -c[i] / c[d]
    old = flint.ctx.prec
    try:
        for prec in (2 * max(64, old), 4 * max(64, old)):
            flint.ctx.prec = prec
            E = flint.acb_mat(flint.arb_mat(C)).eig(algorithm="rump", nonstop=True)
            if all(e.is_finite() for e in E):
                if not all(e.imag.contains(0) for e in E):
                    raise UndecidableError(f"eigenvalue balls {E} are not all real")
                return [e.real for e in E]
    finally:
        flint.ctx.prec = old
    return _sturm_roots(f, max(64, old))


def _sturm_roots(f: Any, prec: int) -> list[Any]:
    """The real roots of the squarefree, real-rooted ``f`` as balls of relative radius ``2**-prec``.

    Exact throughout: the Sturm sequence of ``f`` counts its roots in ``(a, b]``, the Cauchy bound
    ``1 + max |c_i / c_d|`` brackets them all, bisection isolates each root, and bisection on the
    sign of ``f`` at rational points refines it (``f`` has no rational root: it is irreducible of
    degree >= 2).  Only the final interval ``[a, b]`` becomes a ball, ``arb(a) U arb(b)``.
    """
    seq = [f, f.derivative()]
    while seq[-1].degree() > 0:
        seq.append(-(seq[-2] % seq[-1]))

    def changes(x: Any) -> int:
        signs = [v > 0 for v in (p(x) for p in seq) if v != 0]
        return sum(1 for u, w in zip(signs, signs[1:], strict=False) if u != w)

    c = f.coeffs()
    bound = 1 + max(abs(ci / c[-1]) for ci in c[:-1])
    todo, isolated = [(-bound, bound)], []
    while todo:
        a, b = todo.pop()
        k = changes(a) - changes(b)
        if k == 1:
            isolated.append((a, b))
        elif k > 1:
            m = (a + b) / 2
            todo += [(a, m), (m, b)]
    if len(isolated) != f.degree():
        raise UndecidableError(f"{len(isolated)} real roots isolated for a degree-{f.degree()} factor")
    out = []
    scale = flint.fmpq(2) ** prec
    for a, b in isolated:
        negative_at_a = f(a) < 0
        while (a < 0 < b) or (b - a) * scale > max(abs(a), abs(b)):
            m = (a + b) / 2
            if (f(m) < 0) == negative_at_a:
                a = m
            else:
                b = m
        out.append((a, b))
    old = flint.ctx.prec
    flint.ctx.prec = max(old, prec + 8)
    try:
        return [flint.arb(a).union(flint.arb(b)) for a, b in out]
    finally:
        flint.ctx.prec = old


def eigenvalue_balls(A: Any) -> list[flint.arb]:
    """Arb balls enclosing the eigenvalues of a symmetric matrix at the working precision.

    ``A`` is a ball matrix (``arb_mat``), a rational one (rounded to a ball matrix first) or an
    mpmath matrix (its entries exactly).  The eigenvalues come from ``acb_mat.eig`` with clusters
    allowed, which encloses the eigenvalues of every matrix the balls hold: fast, and rigorous for
    the symmetric matrices among them -- their eigenvalues are real, so the real part of an
    enclosure holds the eigenvalue it encloses.  ``A`` is checked symmetric first (every mirrored
    pair of balls overlaps), so that no real part of a complex eigenvalue is read as an eigenvalue.

    Raises
    ------
    ValueError
        ``A`` is not square and symmetric (it holds no symmetric matrix).
    UndecidableError
        The eigenvalues are not isolated at the working precision.
    """
    M = _ball_matrix(A)
    _require_symmetric(M, "eigenvalues")
    try:
        ev = flint.acb_mat(M).eig(multiple=True)
    except ValueError as exc:
        raise UndecidableError(f"eigenvalues not isolated at {flint.ctx.prec} bits: {exc}") from None
    return [e.real for e in ev]


def _is_exact_input(A: Any) -> bool:
    return _exact_matrix(A) is not None


def lam(A: Any, i: int) -> Any:
    """``lambda_i(A)``: the ``i``-th largest eigenvalue (``i = 1, ..., n``), as in section 4.2."""
    ev = eigenvalues(A)
    if not 1 <= i <= len(ev):
        raise IndexError(f"eigenvalue index {i} outside 1..{len(ev)}")
    return ev[i - 1]


def lam_max(A: Any, *, exact: bool = True) -> Any:
    """``lambda_max(A)`` of a symmetric matrix.

    A rational ``A`` with ``exact=True``: exact when rational, else a ball
    (:func:`eigenvalues`).  Otherwise (a ball matrix, or ``exact=False``): the Arb ``max`` of
    :func:`eigenvalue_balls`, a ball holding it; a ``1 x 1`` matrix gives its entry.
    """
    if exact and _is_exact_input(A):
        return eigenvalues(A)[0]
    return _ball_extreme(A if isinstance(A, flint.arb_mat | flint.fmpq_mat) else _ball_matrix(A), "max")


def lam_min(A: Any, *, exact: bool = True) -> Any:
    """``lambda_min(A)`` of a symmetric matrix (exact or a ball, as :func:`lam_max`)."""
    if exact and _is_exact_input(A):
        return eigenvalues(A)[-1]
    return _ball_extreme(A if isinstance(A, flint.arb_mat | flint.fmpq_mat) else _ball_matrix(A), "min")


def _ball_extreme(M: flint.arb_mat | flint.fmpq_mat, which: str) -> Any:
    """The Arb ``min`` or ``max`` of the eigenvalue balls of ``M`` (its entry when ``1 x 1``)."""
    if M.nrows() == 1 and M.ncols() == 1:
        return M[0, 0]
    ev = eigenvalue_balls(M)
    out = ev[0]
    for e in ev[1:]:
        out = out.min(e) if which == "min" else out.max(e)
    return out


def sqnorm(v: Any) -> flint.fmpq:
    """Exact squared Euclidean norm of a column (or a sequence)."""
    V = v if isinstance(v, flint.fmpq_mat) else qvec(v)
    s = flint.fmpq(0)
    for i in range(V.nrows()):
        for j in range(V.ncols()):
            s += V[i, j] * V[i, j]
    return s


def short_rational_below(x: float, bits: int = 40) -> Fraction:
    """A dyadic rational with ``bits`` significant bits, at most ``x``."""
    if x == 0:
        return Fraction(0)
    q = Fraction(x)
    m, e = np.frexp(x)
    den = Fraction(2) ** (bits - int(e))
    return Fraction(math.floor(q * den), 1) / den


def lambda_min_bounds(A: Any) -> tuple[Fraction, Fraction]:
    """Rationals ``lo <= lambda_min(A) <= hi`` of a rational symmetric ``A``, both certified exactly.

    ``hi`` is the exact Rayleigh quotient of a rational vector near the float eigenvector (every
    Rayleigh quotient is ``>= lambda_min``); ``lo`` is the float estimate rounded down and verified
    by :func:`loewner_ge`: within about ``1e-9`` relative (or ``1e-300`` absolute) of the estimate
    when that verifies, otherwise lowered until it does (0 at worst for a positive-semidefinite
    ``A``; a negative ``lo`` for an indefinite one).
    """
    R = qrows(A)
    n = len(R)
    if n == 1:
        return R[0][0], R[0][0]
    Q = qmat(R)
    F = np.array([[float(x) for x in r] for r in R], dtype=float)
    w, V = np.linalg.eigh(0.5 * (F + F.T))
    est = float(w[0])
    x = [Fraction(float(v)).limit_denominator(2**40) for v in V[:, 0]]
    if all(v == 0 for v in x):
        x = [Fraction(int(i == 0)) for i in range(n)]
    xv = qvec(x)
    hi = parse_exact((xv.transpose() * Q * xv)[0, 0]) / sum((v * v for v in x), Fraction(0))
    simple = Fraction(est).limit_denominator(10**6)  # an exact simple eigenvalue (1, 1/2, ...) verifies
    if simple <= hi and loewner_ge(Q, simple):
        return simple, hi
    scale_ = max(abs(est), float(np.max(np.abs(F))) * 1e-15, 1e-300)
    gap = scale_ * 1e-9
    lo = short_rational_below(est - gap)
    for _ in range(60):
        if loewner_ge(Q, lo):
            return min(lo, hi), hi
        gap *= 16
        lo = short_rational_below(est - gap)
    # fall back to a crude certified bound
    lo = Fraction(-1) * sum((abs(a) for r in R for a in r), Fraction(0))
    return lo, hi


# -- certified comparisons ------------------------------------------------------------------------------
def _is_ball(x: Any) -> bool:
    return isinstance(x, flint.arb | flint.arb_mat)


def less(x: Any, y: Any) -> bool:
    """``x < y`` decided: exact numbers compare exactly; with a ball on either side the difference
    must be certainly negative or certainly not (:class:`UndecidableError` otherwise, so that the
    engine raises the precision)."""
    if not (_is_ball(x) or _is_ball(y)):
        return bool(x < y)
    d = (x if _is_ball(x) else flint.arb(to_fmpq(x))) - (y if _is_ball(y) else flint.arb(to_fmpq(y)))
    if d < 0:
        return True
    if d >= 0:
        return False
    raise UndecidableError(f"{x} < {y} undecided")


def rmax(values: Iterable[Any]) -> Any:
    """The maximum of exact numbers and balls, rigorously: exact when every value is an ``fmpq``,
    else the Arb ``max`` of all (a ball holding the true maximum).  Never ``max(..., key=float)``:
    values that round to the same float (``0`` and ``1e-450``) would tie and the smaller might win."""
    vals = list(values)
    if all(isinstance(v, flint.fmpq) for v in vals):
        return max(vals)
    out = None
    for v in vals:
        a = v if isinstance(v, flint.arb) else flint.arb(v)
        out = a if out is None else out.max(a)
    return out


def rmin(values: Iterable[Any]) -> Any:
    """The minimum, rigorously, as :func:`rmax`."""
    return -rmax(-v for v in values)


def pd_certified(A: flint.arb_mat) -> bool | None:
    """Whether the symmetric ball matrix ``A`` is certainly positive definite, by an LDL^T
    factorisation at the working precision: ``True`` (every pivot certainly positive), ``False``
    (a pivot certainly not positive) or ``None`` (a pivot straddles 0)."""
    M = [[A[i, j] for j in range(A.ncols())] for i in range(A.nrows())]
    n = len(M)
    for j in range(n):
        d = M[j][j]
        if not d > 0:
            return False if d <= 0 else None
        for i in range(j + 1, n):
            f = M[i][j] / d
            for c in range(j + 1, n):
                M[i][c] = M[i][c] - f * M[j][c]
    return True


def arb_ge(A: Any, alpha: Any, *, prec: int = 128) -> bool | None:
    """Whether ``A - alpha I`` is positive definite, decided on Arb balls at ``prec`` bits (``None``
    if undecidable).  For a rational ``A`` prefer :func:`loewner_ge`, which also decides the
    semidefinite boundary."""
    with flint.ctx.workprec(prec):
        M = to_arb(A)
        n = M.nrows()
        if not all(M[i, j].is_finite() for i in range(n) for j in range(n)):
            raise ValueError("not a finite number in a ball matrix")
        a = flint.arb(to_fmpq(alpha))
        D = flint.arb_mat([[M[i, j] - (a if i == j else 0) for j in range(n)] for i in range(n)])
        return pd_certified(D)

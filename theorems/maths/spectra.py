"""Rigorous spectra and Loewner order of exact rational symmetric matrices.

The claims of chapters 2, 4 and 7 compare eigenvalues (``lambda_max``, ``lambda_min``, the
``i``-th largest ``lambda_i``) and matrices in the Loewner order (``A <= B`` iff ``B - A`` is
positive semidefinite).  For matrices with rational entries both are decided here without a
tolerance:

* :func:`is_psd` -- exactly: a real symmetric matrix is positive semidefinite iff the coefficients
  of ``(-1)^n det(-x I - A) = prod (x + lambda_i)`` are all nonnegative (all roots of the
  characteristic polynomial are real, and a polynomial with nonnegative coefficients and positive
  leading coefficient has no positive root);
* :func:`eigenvalues` -- every eigenvalue with its multiplicity, from the exact characteristic
  polynomial factored over Q: rational eigenvalues exactly (``fmpq``), the others as Arb balls
  enclosing the roots of their irreducible factors (so repeated eigenvalues are no obstacle),
  isolated at the working precision or higher: call inside ``with backend.scope():`` (the engine
  does) to get at least the precision of the backend.

Numbering follows the thesis (section 4.2): ``lambda_i(A)`` is the ``i``-th *largest* eigenvalue,
``lambda_1 = lambda_max``, ``lambda_n = lambda_min``.
"""

from __future__ import annotations

from collections.abc import Sequence
from fractions import Fraction
from typing import Any

import flint

from oracles.numerics.backends import UndecidableError, parse_exact

__all__ = [
    "qmat",
    "qvec",
    "to_fractions",
    "eigenvalues",
    "lam",
    "lam_max",
    "lam_min",
    "is_psd",
    "loewner_le",
    "sqnorm",
    "is_symmetric",
    "arb_q",
]


def _q(x: Any) -> flint.fmpq:
    if isinstance(x, flint.fmpq):
        return x
    if isinstance(x, flint.fmpz):
        return flint.fmpq(x)
    f = parse_exact(x)
    return flint.fmpq(f.numerator, f.denominator)


def qmat(rows: Any) -> flint.fmpq_mat:
    """An exact ``fmpq_mat`` from nested rows of exact numbers (Fractions, ints, decimal strings)."""
    if isinstance(rows, flint.fmpq_mat):
        return rows
    if isinstance(rows, flint.fmpz_mat):
        return flint.fmpq_mat(rows)
    rr = [list(r) for r in rows]
    if not rr:
        raise ValueError("empty matrix")
    return flint.fmpq_mat([[_q(v) for v in r] for r in rr])


def qvec(v: Sequence[Any]) -> flint.fmpq_mat:
    """An exact column ``(n, 1)`` from a sequence of exact numbers."""
    return flint.fmpq_mat([[_q(x)] for x in v])


def to_fractions(A: flint.fmpq_mat) -> list[list[Fraction]]:
    """Nested lists of :class:`fractions.Fraction` (for witness inputs)."""
    return [[Fraction(int(A[i, j].p), int(A[i, j].q)) for j in range(A.ncols())] for i in range(A.nrows())]


def arb_q(x: flint.fmpq) -> flint.arb:
    """The ball of an exact rational at the current precision."""
    return flint.arb(x)


def is_symmetric(A: flint.fmpq_mat) -> bool:
    return A.nrows() == A.ncols() and A == A.transpose()


def _check_sym(A: flint.fmpq_mat, what: str) -> None:
    if not is_symmetric(A):
        raise ValueError(f"{what}: the matrix is not symmetric")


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
    _check_sym(M, "eigenvalues")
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


def lam(A: Any, i: int) -> Any:
    """``lambda_i(A)``: the ``i``-th largest eigenvalue (``i = 1, ..., n``), as in section 4.2."""
    ev = eigenvalues(A)
    if not 1 <= i <= len(ev):
        raise IndexError(f"eigenvalue index {i} outside 1..{len(ev)}")
    return ev[i - 1]


def lam_max(A: Any) -> Any:
    return eigenvalues(A)[0]


def lam_min(A: Any) -> Any:
    return eigenvalues(A)[-1]


def is_psd(A: Any) -> bool:
    """Exact test: is the rational symmetric matrix ``A`` positive semidefinite?"""
    M = qmat(A)
    _check_sym(M, "is_psd")
    n = M.nrows()
    # prod (x + lambda_i) = (-1)^n charpoly(-x); coefficient of x^j is (-1)^(n-j) c_j
    c = M.charpoly().coeffs()  # c_0 + c_1 x + ... + c_n x^n with c_n = 1
    return all(((-1) ** (n - j)) * c[j] >= 0 for j in range(n + 1))


def loewner_le(A: Any, B: Any) -> bool:
    """Exact test of ``A <= B`` in the Loewner order (``B - A`` positive semidefinite)."""
    return is_psd(qmat(B) - qmat(A))


def sqnorm(v: Any) -> flint.fmpq:
    """Exact squared Euclidean norm of a column (or a sequence)."""
    V = v if isinstance(v, flint.fmpq_mat) else qvec(v)
    s = flint.fmpq(0)
    for i in range(V.nrows()):
        for j in range(V.ncols()):
            s += V[i, j] * V[i, j]
    return s

"""Chapter 8 in exact rationals and Arb balls: quadratic costs, error maps, interval partitions.

The claims of chapter 8 decide statements about the gradient iteration (8.5) on quadratic costs
(A4) and least-squares costs (8.13).  When ``x*`` minimises every cost the error ``x_k - x*`` obeys
``x_{k+1} - x* = (I_n - mu_k A_k)(x_k - x*)`` (:func:`oracles.numerics.recursions.error_map`), so global
asymptotic stability (GAS) is a statement about the products of the error maps.  This module
computes those products, their norms and spectral radii, and the quantities of Definitions 14-15
(weak ultimate positivity over a uniformly bounded interval partition), exactly where the data are
rational (steps ``mu_k = c_k / lambda_max(A_k)`` with a rational ``lambda_max``) and in Arb balls
otherwise.

Periodic data (decidable finite forms)
--------------------------------------
A sequence of period ``T`` (a multiple of the block length ``L`` of the partition
``U_j = {jL, ..., jL + L - 1}``) has ``limsup``/``liminf`` equal to the max/min over one period, and
its error maps repeat: ``x_{mT} - x* = M^m (x_0 - x*)`` with ``M`` the product over one period.  The
equilibrium is then GAS iff it is Lyapunov stable and the spectral radius ``rho(M) < 1``.  When every
factor is a symmetric contraction with spectrum in ``[0, 1]`` (under (8.12)), ``||M|| < 1`` iff
``rho(M) < 1``: a unit ``z`` with ``||M z|| = 1`` is left unchanged by every factor (each keeps the
norm of its input only on its eigenvalue-1 space), so ``M z = z``.  Claims use ``||M||^2 =
lambda_max(M^T M)`` there and :func:`spectral_radius` otherwise.

Inputs of relations (exact: Fractions and nested lists)
-------------------------------------------------------
Quadratic costs (Theorem 13, Lemma 13): ``As`` (one period of ``A_k``, n x n), ``cs`` (``mu_k = c_k /
lambda_max(A_k)``), ``L`` (block length).  Least-squares costs (Theorem 14): ``phis`` (one period of
``phi_k``, p x n), ``ell`` (per phase; ``l_k = min(ell[k mod T], k)``), ``Ws`` (per phase, the
weights ``W_{k,0..max ell}``), ``cs``, ``L``, ``xi``.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import flint

from oracles.numerics import recursions as R
from oracles.numerics.backends import ArbBackend, ExactBackend, UndecidableError
from oracles.numerics.exact import eigenvalue_balls, eigenvalues, is_pd, is_psd, qmat, rmax, rmin
from oracles.numerics.exact import less as below
from oracles.numerics.exact import to_fmpq as fq
from oracles.numerics.exact import to_fractions as frac_rows
from theorems.engine.claims import Hypothesis, Measure, hypothesis
from theorems.thesis.common.problems import Outside

__all__ = [
    "EXACT",
    "fq",
    "eye",
    "exact_of",
    "below",
    "lift",
    "mul",
    "add",
    "sub",
    "scal",
    "sym_eigs",
    "lmax",
    "lmin",
    "norm_sq",
    "spectral_radius",
    "attractivity",
    "reachable_attractivity",
    "is_pd",
    "nullity",
    "nullspace",
    "solution_set",
    "stack",
    "sq",
    "product",
    "emap",
    "grad_step",
    "blocks",
    "Quadratic",
    "quadratic",
    "LeastSquares",
    "least_squares",
    "H_PARTITION",
    "H_A4",
    "H_812",
    "H_WUP",
    "H_T14",
    "only",
    "frac_rows",
    "is_ball",
]

EXACT = ExactBackend()
Qn = flint.fmpq
Mq = flint.fmpq_mat


def eye(n: int) -> flint.fmpq_mat:
    return EXACT.eye(n)


def exact_of(b: Any) -> bool:
    """Whether a relation runs in the exact backend (then exact spectra decide ties)."""
    return bool(getattr(b, "exact", False))


def is_ball(x: Any) -> bool:
    return isinstance(x, flint.arb | flint.arb_mat)


def lift(X: Any) -> Any:
    """An ``arb_mat`` (or ``arb``) holding an exact matrix (number); balls are returned as they are."""
    if isinstance(X, flint.fmpq_mat):
        return flint.arb_mat(X)
    if isinstance(X, flint.fmpq):
        return flint.arb(X)
    return X


def mul(A: Any, B: Any) -> Any:
    """``A B``: exact when both are exact, else in Arb."""
    if isinstance(A, flint.fmpq_mat) and isinstance(B, flint.fmpq_mat):
        return A * B
    return lift(A) * lift(B)


def add(A: Any, B: Any) -> Any:
    if isinstance(A, flint.fmpq_mat) and isinstance(B, flint.fmpq_mat):
        return A + B
    return lift(A) + lift(B)


def sub(A: Any, B: Any) -> Any:
    if isinstance(A, flint.fmpq_mat) and isinstance(B, flint.fmpq_mat):
        return A - B
    return lift(A) - lift(B)


def scal(c: Any, A: Any) -> Any:
    """``c A`` (exact when both are)."""
    if isinstance(A, flint.fmpq_mat) and not is_ball(c):
        return A * fq(c)
    return lift(A) * lift(c if is_ball(c) else fq(c))


def sym_eigs(Sm: Any, *, exact: bool = True) -> list[Any]:
    """Eigenvalues of a symmetric matrix.

    A rational matrix with ``exact=True``: exact rationals and certified balls
    (:func:`oracles.numerics.exact.eigenvalues`, which isolates even eigenvalues equal to thousands
    of bits, at a cost).  Otherwise (a ball matrix, or ``exact=False``): Arb balls from
    ``acb_mat.eig`` at the working precision, clusters allowed -- fast, and the engine raises the
    precision when a ball cannot decide; relations pass ``exact=b.exact`` so that an exact tie
    (a norm equal to 1) is decided in the exact backend."""
    if isinstance(Sm, flint.fmpq_mat) and exact:
        return eigenvalues(Sm)
    return eigenvalue_balls(lift(Sm))


def lmax(Sm: Any, *, exact: bool = True) -> Any:
    """``lambda_max`` of a symmetric matrix (exact or a ball holding it; see :func:`sym_eigs`)."""
    return rmax(sym_eigs(Sm, exact=exact))


def lmin(Sm: Any, *, exact: bool = True) -> Any:
    """``lambda_min`` of a symmetric matrix (exact or a ball holding it; see :func:`sym_eigs`)."""
    return rmin(sym_eigs(Sm, exact=exact))


def norm_sq(Mx: Any, *, exact: bool = True) -> Any:
    """``||M||_2^2 = lambda_max(M^T M)`` (see :func:`sym_eigs` for ``exact``)."""
    return lmax(mul(Mx.transpose(), Mx), exact=exact)


def spectral_radius(Mx: Any, *, exact: bool = True) -> Any:
    """``rho(M)`` of a square matrix.  A rational matrix with ``exact=True``: exact when every
    eigenvalue is rational (linear factors of the characteristic polynomial over Q), else Arb balls of
    the certified complex roots of its factors (slow for long products with large rationals).
    Otherwise: Arb balls from ``acb_mat.eig`` at the working precision (:class:`UndecidableError`
    when the eigenvalues are not isolated, so the engine raises the precision or tries the exact
    backend)."""
    if isinstance(Mx, flint.fmpq_mat) and exact:
        _, factors = Mx.charpoly().factor()
        vals: list[Any] = []
        for f, _m in factors:
            c = f.coeffs()
            if f.degree() == 1:
                vals.append(abs(-c[0] / c[1]))
            else:
                vals.extend(abs(r) for r, _ in flint.fmpq_poly(f.coeffs()).complex_roots())
        return rmax(vals)
    try:
        ev = flint.acb_mat(lift(Mx)).eig(multiple=True)
    except ValueError as exc:
        raise UndecidableError(f"eigenvalues not isolated: {exc}") from None
    return rmax(abs(e) for e in ev)


def attractivity(Mx: Any) -> tuple[Any, str]:
    """A margin that is positive iff ``rho(M) < 1`` is certified, and what decided it.

    An eigenvalue ``1`` or ``-1`` of a rational ``M`` (a root of its exact characteristic polynomial)
    gives the exact margin 0: ``rho(M) >= 1`` and the error along that eigenvector never decays.
    Otherwise, in Arb: ``1 - ||M^m||^2`` for the first ``m = 1, 2, 4, ..., 64`` where it is
    certifiably positive (``||M^m|| < 1`` implies ``rho(M) < 1``), else ``1 - rho(M)`` from
    ``acb_mat.eig`` (:class:`UndecidableError` when a ball cannot decide, so the precision is raised)."""
    if isinstance(Mx, flint.fmpq_mat):
        cp = Mx.charpoly()
        if cp(1) == 0 or cp(-1) == 0:
            return Qn(0), "eigenvalue +-1 (exact)"
    P = lift(Mx)
    for j in range(7):
        q = norm_sq(P, exact=False)
        if q < 1:
            return 1 - q, f"||M^{2**j}||^2 < 1 (Arb)"
        P = P * P
    return 1 - spectral_radius(Mx, exact=False), "spectral radius (Arb)"


def reachable_attractivity(steady: Any, transient: Any) -> tuple[Any, str]:
    """:func:`attractivity` of an eventually periodic error recursion ``e_{k0 + mT} = M^m N e_0`` (``M`` the
    steady period's product, ``N`` the transient's): the errors reach only ``V``, the smallest
    ``M``-invariant subspace holding ``range(N)``, so ``e -> 0`` for every ``e_0`` iff ``rho(M|_V) < 1``.

    ``V`` is computed exactly when both products are rational (else all of ``R^n`` is used, which
    is sufficient, never too generous: ``rho(M|_V) <= rho(M)``); ``M|_V`` in a rational basis ``B`` of
    ``V`` is ``(B^T B)^{-1} B^T M B``.  ``N = 0`` (the transient annihilates every error) gives margin 1.
    """
    if not (isinstance(steady, flint.fmpq_mat) and isinstance(transient, flint.fmpq_mat)):
        return attractivity(steady)
    n = steady.nrows()
    cols = [transient * _unit(n, j) for j in range(n)]
    basis: list[flint.fmpq_mat] = []
    frontier = cols
    while frontier:
        new = []
        for v in frontier:
            cand = basis + [v]
            if Mq([[c[i, 0] for c in cand] for i in range(n)]).rank() > len(basis):
                basis.append(v)
                new.append(steady * v)
        frontier = new
    if not basis:
        return Qn(1), "the transient annihilates every error"
    if len(basis) == n:
        return attractivity(steady)
    B = Mq([[c[i, 0] for c in basis] for i in range(n)])
    restricted = (B.transpose() * B).solve(B.transpose() * steady * B)
    margin, how = attractivity(restricted)
    return margin, f"{how}, restricted to the {len(basis)}-dimensional subspace the transient reaches"


def _unit(n: int, j: int) -> flint.fmpq_mat:
    v = Mq(n, 1)
    v[j, 0] = 1
    return v


def nullity(A: flint.fmpq_mat) -> int:
    """``dim N(A)`` exactly."""
    return A.ncols() - A.rank()


def nullspace(A: flint.fmpq_mat) -> list[flint.fmpq_mat]:
    """A basis of ``N(A)`` (columns), exactly, from the reduced row-echelon form."""
    Rr, rank = A.rref()
    n = A.ncols()
    pivots = []
    for i in range(rank):
        j = next(j for j in range(n) if Rr[i, j] != 0)
        pivots.append(j)
    out = []
    for f in (j for j in range(n) if j not in pivots):
        v = Mq(n, 1)
        v[f, 0] = 1
        for i, j in enumerate(pivots):
            v[j, 0] = -Rr[i, f]
        out.append(v)
    return out


def solution_set(A: flint.fmpq_mat, rhs: flint.fmpq_mat) -> tuple[flint.fmpq_mat | None, list[flint.fmpq_mat]]:
    """``{x : A x = rhs}`` as ``(a particular solution or None, a basis of N(A))``, exactly."""
    n = A.ncols()
    aug = Mq([[A[i, j] for j in range(n)] + [rhs[i, 0]] for i in range(A.nrows())])
    if aug.rank() != A.rank():
        return None, nullspace(A)
    Rr, rank = aug.rref()
    x = Mq(n, 1)
    for i in range(rank):
        j = next(j for j in range(n + 1) if Rr[i, j] != 0)
        x[j, 0] = Rr[i, n]
    return x, nullspace(A)


def stack(mats: Sequence[flint.fmpq_mat]) -> flint.fmpq_mat:
    """The matrices one above the other (same number of columns)."""
    return Mq([[M[i, j] for j in range(M.ncols())] for M in mats for i in range(M.nrows())])


def sq(v: flint.fmpq_mat) -> flint.fmpq:
    """``||v||^2`` of an exact column."""
    return sum((v[i, 0] * v[i, 0] for i in range(v.nrows())), Qn(0))


def _arb_backend() -> ArbBackend:
    return ArbBackend(prec=flint.ctx.prec)


def emap(A: Any, mu: Any) -> Any:
    """``I_n - mu A`` by :func:`oracles.numerics.recursions.error_map`: exact when both are, else in Arb."""
    if not (is_ball(A) or is_ball(mu)):
        return R.error_map(EXACT, A, mu)
    return R.error_map(_arb_backend(), lift(A), lift(mu))


def grad_step(x: Any, A: Any, g: Any, mu: Any) -> Any:
    """(8.5) by :func:`oracles.numerics.recursions.gradient_step` (``grad J_k(x) = A x - g``): exact when every
    input is, else in Arb."""
    if not any(is_ball(v) for v in (x, A, g, mu)):
        return R.gradient_step(EXACT, x, A, g, mu)[0]
    return R.gradient_step(_arb_backend(), lift(x), lift(A), lift(g), lift(mu))[0]


def product(maps: Sequence[Any], n: int | None = None) -> Any:
    """``prod_{j in J} A_j = A_{j_last} ... A_{j_first}`` (the thesis's order, section 8.2.2); the
    empty product is ``I_n``."""
    P: Any = eye(n if n is not None else maps[0].nrows())
    for Mk in maps:
        P = mul(Mk, P)
    return P


def blocks(K: int, L: int) -> list[range]:
    """The complete blocks ``U_j = {jL, ..., jL + L - 1}`` of the uniform partition inside ``0..K-1``."""
    return [range(j * L, j * L + L) for j in range(K // L)]


def _int(x: Any, name: str, lo: int = 0) -> int:
    f = Fraction(x)
    if f.denominator != 1 or f < lo:
        raise Outside(f"{name} an integer >= {lo}")
    return int(f)


# ---- quadratic costs (A4) over one period ------------------------------------------------------------------------
@dataclass
class Quadratic:
    """One period of quadratic costs (A4) with their steps: ``A_k``, ``mu_k = c_k / lambda_max(A_k)``,
    the error maps ``I - mu_k A_k`` and the blocks of length ``L``."""

    n: int
    T: int
    L: int
    As: list[flint.fmpq_mat]
    cs: list[flint.fmpq]
    lmaxs: list[Any]
    mus: list[Any]
    maps: list[Any]

    def block_ranges(self) -> list[range]:
        return blocks(self.T, self.L)

    def block_sums(self) -> list[Any]:
        """``sum_{j in U} mu_j A_j`` for each block of the period (Definition 14)."""
        out = []
        for U in self.block_ranges():
            Sm: Any = Mq(self.n, self.n)
            for j in U:
                Sm = add(Sm, scal(self.mus[j], self.As[j]))
            out.append(Sm)
        return out

    def block_products(self) -> list[Any]:
        """``prod_{j in U} (I - mu_j A_j)`` for each block of the period (``q_k`` is its norm)."""
        return [product([self.maps[j] for j in U], self.n) for U in self.block_ranges()]

    def period_product(self) -> Any:
        return product(self.maps, self.n)


_CACHE: dict[Any, Any] = {}


def _cached(kind: str, inputs: Mapping[str, Any], build: Callable[[], Any]) -> Any:
    """Parsed data shared by a claim's hypotheses and relations on one input (keyed by the exact
    input and the working precision, so a precision raised by the engine recomputes)."""
    key = (kind, flint.ctx.prec, repr(sorted((k, v) for k, v in inputs.items())))
    if key not in _CACHE:
        if len(_CACHE) > 256:
            _CACHE.clear()
        try:
            _CACHE[key] = build()
        except Outside as exc:
            _CACHE[key] = exc
    out = _CACHE[key]
    if isinstance(out, Outside):
        raise out
    return out


def quadratic(inputs: Mapping[str, Any]) -> Quadratic:
    """Parse quadratic-cost inputs (``As``, ``cs``, ``L``); raise :class:`Outside` on a structural
    hypothesis: square symmetric ``A_k`` of one size, ``T`` a positive multiple of ``L``.  The
    ``lambda_max(A_k)`` are exact when rational (so the (8.12) boundary ``c_k = 1`` is exact)."""
    return _cached("quadratic", inputs, lambda: _quadratic(inputs))


def _quadratic(inputs: Mapping[str, Any]) -> Quadratic:
    As = [qmat(A) for A in inputs["As"]]
    cs = [fq(c) for c in inputs["cs"]]
    L = _int(inputs.get("L", 1), "L", 1)
    if not As or len(cs) != len(As):
        raise Outside("one c_k per A_k")
    n = As[0].nrows()
    for A in As:
        if A.nrows() != n or A.ncols() != n or A != A.transpose():
            raise Outside("A_k in S^n (symmetric, one size)")
    T = len(As)
    if T % L:
        raise Outside("the period is a multiple of the block length L (the partition (U_k) repeats)")
    lm, mus, maps = [], [], []
    for A, c in zip(As, cs):
        v = lmax(A) if any(A[i, j] != 0 for i in range(n) for j in range(n)) else Qn(0)
        lm.append(v)
        mu = (lift(c) / lift(v) if is_ball(v) else c / v) if v != 0 else Qn(0)
        mus.append(mu)
        maps.append(emap(A, mu))
    return Quadratic(n, T, L, As, cs, lm, mus, maps)


def _guard(fn: Callable[[Any, Mapping[str, Any]], Any]) -> Callable[[Any, Mapping[str, Any]], Any]:
    def wrap(b: Any, inputs: Mapping[str, Any]) -> Any:
        try:
            return fn(b, inputs)
        except Outside:
            return False

    wrap.__name__ = fn.__name__
    return wrap


@hypothesis("(U_k) a uniformly bounded interval partition of N_0", "blocks U_j = {jL, ..., jL + L - 1}, L >= 1")
@_guard
def H_PARTITION(b: Any, inputs: Mapping[str, Any]) -> bool:
    quadratic(inputs)
    return True


@hypothesis("A4: A_k in N^n \\ {0}", "every A_k symmetric positive semidefinite and nonzero (exact)")
@_guard
def H_A4(b: Any, inputs: Mapping[str, Any]) -> bool:
    pr = quadratic(inputs)
    return all(is_psd(A) and any(A[i, j] != 0 for i in range(pr.n) for j in range(pr.n)) for A in pr.As)


@hypothesis("(8.12): mu_k in [0, 1/lambda_max(A_k)]", "mu_k = c_k / lambda_max(A_k) with c_k in [0, 1]")
@_guard
def H_812(b: Any, inputs: Mapping[str, Any]) -> bool:
    return all(0 <= fq(c) <= 1 for c in inputs["cs"])


def _wup(b: Any, inputs: Mapping[str, Any]) -> Any:
    try:
        pr = quadratic(inputs)
    except Outside as exc:
        return Measure(outside=str(exc))
    ex = bool(getattr(b, "exact", False))
    return Measure(margin=rmin(lmin(Sm, exact=ex) for Sm in pr.block_sums()), test=">0")


#: Definition 14 on one period: ``liminf_k lambda_min(sum_{j in U_k} mu_j A_j) = min over the period > 0``
H_WUP = Hypothesis(
    "Definition 14: (mu_k A_k) weakly ultimately positive",
    "liminf lambda_min(sum_{j in U_k} mu_j A_j) > 0 over the uniformly bounded partition (U_k): for periodic data, "
    "the minimum over one period",
    _wup,
)


# ---- least-squares costs (8.13) ------------------------------------------------------------------------------------
@dataclass
class LeastSquares:
    """Periodic least-squares costs (8.13): ``phi_k = phis[k mod T]``, ``l_k = min(ell[k mod T], k)``,
    ``W_{k,i} = Ws[k mod T][i]``, ``mu_k = c_k / lambda_max(A_k)``, blocks of length ``L``."""

    n: int
    p: int
    T: int
    L: int
    phis: list[flint.fmpq_mat]
    ell: list[int]
    Ws: list[list[flint.fmpq_mat]]
    cs: list[flint.fmpq]
    xi: flint.fmpq
    k0: int  # first step of the periodic regime (a multiple of T, >= max ell)

    def __post_init__(self) -> None:
        self._memo: dict[tuple[str, int], Any] = {}

    def l_k(self, k: int) -> int:
        return min(self.ell[k % self.T], k)

    def phi(self, k: int) -> flint.fmpq_mat:
        return self.phis[k % self.T]

    def weights(self, k: int) -> list[flint.fmpq_mat]:
        return self.Ws[k % self.T][: self.l_k(k) + 1]

    def hessian(self, k: int) -> flint.fmpq_mat:
        """``A_k = sum_{i=0}^{l_k} phi_{k-i}^T W_{k,i} phi_{k-i}`` by :func:`oracles.numerics.recursions.ls_window`."""
        key = ("A", k)
        if key not in self._memo:
            lk = self.l_k(k)
            win = [(self.phi(k - i), Mq(self.p, 1)) for i in range(lk + 1)]
            self._memo[key] = R.ls_window(EXACT, win, self.weights(k))[0]
        return self._memo[key]

    def step(self, k: int) -> Any:
        """``mu_k = c_k / lambda_max(A_k)`` (a ball unless ``lambda_max`` is rational)."""
        key = ("mu", k)
        if key not in self._memo:
            v = lmax(self.hessian(k))
            c = self.cs[k % self.T]
            self._memo[key] = (lift(c) / lift(v) if is_ball(v) else c / v) if v != 0 else Qn(0)
        return self._memo[key]

    def error_map(self, k: int) -> Any:
        return emap(self.hessian(k), self.step(k))

    def steady_product(self) -> Any:
        return product([self.error_map(k) for k in range(self.k0, self.k0 + self.T)], self.n)

    def transient_product(self) -> Any:
        return product([self.error_map(k) for k in range(self.k0)], self.n)


def least_squares(inputs: Mapping[str, Any]) -> LeastSquares:
    """Parse least-squares inputs; :class:`Outside` on a structural hypothesis (shapes, T a multiple
    of L, one weight per window term)."""
    return _cached("least-squares", inputs, lambda: _least_squares(inputs))


def _least_squares(inputs: Mapping[str, Any]) -> LeastSquares:
    phis = [qmat(ph) for ph in inputs["phis"]]
    if not phis:
        raise Outside("at least one phi_k")
    p, n = phis[0].nrows(), phis[0].ncols()
    if any(ph.nrows() != p or ph.ncols() != n for ph in phis):
        raise Outside("phi_k in R^{p x n}, one size")
    T = len(phis)
    ell = [_int(v, "l_k", 0) for v in inputs["ell"]]
    cs = [fq(c) for c in inputs["cs"]]
    L = _int(inputs.get("L", 1), "L", 1)
    if len(ell) != T or len(cs) != T or T % L:
        raise Outside("one l_k and c_k per phase; the period a multiple of the block length L")
    Ws = [[qmat(W) for W in row] for row in inputs["Ws"]]
    if len(Ws) != T or any(len(Ws[k]) < ell[k] + 1 for k in range(T)):
        raise Outside("W_{k,i} given for 0 <= i <= l_k")
    if any(W.nrows() != p or W.ncols() != p for row in Ws for W in row):
        raise Outside("W_{k,i} p x p")
    k0 = T * ((max(ell) + T - 1) // T)
    return LeastSquares(n, p, T, L, phis, ell, Ws, cs, fq(inputs.get("xi", 1)), k0)


def _t14(which: str, printed: bool = False) -> Callable[[Any, Mapping[str, Any]], Any]:
    def fn(b: Any, inputs: Mapping[str, Any]) -> Any:
        try:
            d = least_squares(inputs)
        except Outside as exc:
            return Measure(outside=str(exc))
        steps = range(d.k0 + d.T)
        if which == "phi":
            return all(any(x != 0 for x in d.phis[k].entries()) for k in range(d.T))
        if which == "weights":
            lo = 1 if printed else 0
            if d.xi <= 0:
                return False
            for k in steps:
                for i, W in enumerate(d.weights(k)):
                    if W != W.transpose() or not is_pd(W):
                        return False
                    if i >= lo and not is_psd(W - eye(d.p) * d.xi):
                        return False
            return True
        if which == "8.14":
            return all(0 <= c <= 1 for c in d.cs)
        if which == "mu-up":
            return all(c > 0 for c in d.cs)
        if which == "phi-wup":
            sums = []
            for U in blocks(d.T, d.L):
                Sm = Mq(d.n, d.n)
                for j in U:
                    Sm = Sm + d.phis[j].transpose() * d.phis[j]
                sums.append(Sm)
            return Measure(margin=rmin(lmin(Sm, exact=bool(getattr(b, "exact", False))) for Sm in sums), test=">0")
        raise ValueError(which)

    fn.__name__ = f"h_{which}"
    return fn


def only(h: Hypothesis, *relations: Any) -> Hypothesis:
    """``h`` restricted to the named relations (the others of the claim are not about its inputs)."""
    from dataclasses import replace

    return replace(h, relations=tuple(getattr(r, "name", r) for r in relations))


def H_T14(*, printed: bool = False, relations: Iterable[str] = ()) -> list[Hypothesis]:
    """The hypotheses of Theorem 14 on periodic least-squares data: Definition 15 (phi_k != 0, l_k in
    {0..k} -- by construction --, weights positive definite), the lower bound ``W_{k,i} >= xi I``
    (for ``0 <= i <= l_k``; ``printed=True``: for ``1 <= i <= l_k`` as printed), weak ultimate
    positivity of ``(phi_k)`` over blocks of length ``L``, ``(mu_k)`` ultimately positive and (8.14)."""
    rel = tuple(relations)
    rng = "1 <= i <= l_k (as printed)" if printed else "0 <= i <= l_k"
    return [
        Hypothesis("Definition 15: phi_k != 0", "every phi_k nonzero", _t14("phi"), rel),
        Hypothesis(
            f"Theorem 14: W_{{k,i}} in P^p, W_{{k,i}} >= xi I_p for {rng}, xi > 0",
            "every weight positive definite, and bounded below by xi I_p on the range",
            _t14("weights", printed),
            rel,
        ),
        Hypothesis(
            "Theorem 14: (phi_k) weakly ultimately positive",
            "liminf lambda_min(sum_{j in U_k} phi_j^T phi_j) > 0 over blocks of length L (one period)",
            _t14("phi-wup"),
            rel,
        ),
        Hypothesis(
            "Theorem 14: (mu_k) ultimately positive", "c_k > 0 (A_k bounded on periodic data)", _t14("mu-up"), rel
        ),
        Hypothesis(
            "(8.14): mu_k <= 1/lambda_max(A_k)", "mu_k = c_k / lambda_max(A_k), c_k in [0, 1]", _t14("8.14"), rel
        ),
    ]

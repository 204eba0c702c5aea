"""Reference RLS with matrix forgetting, Theorem 7 (6.14)-(6.22) in full, and the VDF/VRDF rules.

The recursion
-------------
With ``A_{k-1} = P_k^{-1}``, ``M_k = B_k^{-T} A_{k-1} B_k^{-1}`` and ``R_{-1} = P_0^{-1}``,
``alpha_{-1} = theta_0``, each update computes, as printed,

* (6.19)  ``L_k = B_k P_k B_k^T``
* (6.17)  ``P_{k+1} = L_k - L_k phi_k^T (Q_k^{-1} + phi_k L_k phi_k^T)^{-1} phi_k L_k``
* (6.21)  ``R_k = R_{k-1} + M_k - A_{k-1}``;  ``Pi_k = R_k R_k^+`` (Moore-Penrose)
* (6.20)  ``gamma_k = R_{k-1} alpha_{k-1} + (M_k - A_{k-1}) theta_k``
* (6.22)  ``alpha_k = R_k^+ R_{k-1} alpha_{k-1} + R_k^+ (M_k - A_{k-1}) theta_k = R_k^+ gamma_k``
* (6.18)  ``theta_{k+1} = theta_k + P_{k+1} phi_k^T Q_k (y_k - phi_k theta_k) + P_{k+1} (Pi_k - I_n) gamma_k``

When ``R_k`` is nonsingular, ``Pi_k = I_n`` and this is Corollary 2 (6.23)-(6.24).  The rank of
``R_k`` is decided in the backend: exactly for rationals; for Arb only when ``R_k`` is
certifiably nonsingular or rank-deficient with exactly-zero pivots (otherwise
:class:`~oracles.backends.UndecidableError`); for mpmath with a relative pivot tolerance
``10**(-0.8 digits)`` (not rigorous).

The forgetting matrix ``B_k``
-----------------------------
``B`` is a constant ``(n, n)`` matrix, per-step matrices (a sequence or
:class:`estimators.Schedule` -- e.g. the ``"B"`` extras of a candidate's run, replayed), a
callable ``k -> B_k``, or a rule (:class:`VDF`, :class:`VRDF`, or the fast rules of
``estimators.matrix``, converted).  Given matrices are exact inputs and their nonsingularity is
decided exactly; the recursion is then rigorous (Arb) or exact given ``B_k``.

The rules (6.28)-(6.32) are defined through an eigen-decomposition ``P_k = U_k Sigma_k U_k^T``,
which is not available rigorously; the reference computes it with mpmath at the backend's
precision plus 20 digits from ``P_k``'s midpoints and builds ``B_k = U_k D_k U_k^T`` there, then
uses that ``B_k`` as an exact input.  The radii certify the recursion *given* those ``B_k`` (which
are recorded in the extras), not the eigen-decomposition.  Two cases are not decided by an
approximate eigenbasis, and the rule refuses to guess:

* a direction's test ``||psi_{k,i}|| > eps`` that is too close to call (relative margin
  ``10**(-digits/2)``): :class:`~oracles.backends.UndecidableError`;
* an eigenvalue of ``P_k`` of multiplicity ``d >= 2`` (eigenvalues closer than
  ``10**(-digits/2)`` relative count as one cluster) whose eigenspace ``E`` contains both unit
  vectors ``u`` with ``||phi_k u|| > eps`` and with ``||phi_k u|| < eps``: then ``U_k`` is not
  unique and (6.29)/(6.31) give different ``B_k`` for different orthonormal eigenbases.  This
  happens at ``P_0 = c I`` whenever ``n > p`` and some ``||phi_0 u|| > eps``.  The default
  ``on_ambiguous="raise"`` raises :class:`IllDefinedRuleError`; ``on_ambiguous="basis"`` uses
  mpmath's eigenbasis column by column (as a float implementation would with its own basis) and
  flags the step (extra ``"ambiguous"``).  When the test has the same outcome on the whole
  eigenspace, ``B_k`` is the same for every eigenbasis and is built from the eigenprojector.
"""

from __future__ import annotations

from typing import Any

from estimators.errors import InputError, NotPositiveDefiniteError, ParameterRangeError, ShapeError, SingularMatrixError
from estimators.forgetting import ForgettingLaw

from ..backends import Backend, MpmathBackend, SingularError, UndecidableError
from ..recursions import gain_update, residual
from ._base import Reference, State, StepParam, positive, to_scalar
from .forgetting import ReferenceLaw, as_reference_law

__all__ = ["MatrixForgetting", "VDF", "VRDF", "MatrixRule", "IllDefinedRuleError", "as_reference_rule"]


class IllDefinedRuleError(ArithmeticError):
    """A forgetting-matrix rule is not defined by the thesis at this step (eigenbasis not unique)."""


class MatrixRule:
    """Base class of rules computing ``B_k`` in a backend.

    ``start(b) -> state``; ``__call__(b, state, k, P, phi, e) -> (B_k, new_state, extras)`` with
    ``P`` and ``phi`` backend matrices and ``e`` the a-priori residual (a tuple of backend numbers).
    """

    def start(self, b: Backend) -> Any:
        return None

    def __call__(self, b: Backend, state: Any, k: int, P: Any, phi: Any, e: tuple) -> tuple[Any, Any, dict]:
        raise NotImplementedError


class _DirectionRule(MatrixRule):
    """(6.28)-(6.32): ``B_k = U_k D_k U_k^T`` with ``D_k(i, i) = f`` if ``||psi_{k,i}|| > eps`` else 1."""

    eps: Any
    on_ambiguous: str
    extra_digits: int

    def _factor(self, b: Backend, state: Any, k: int, e: tuple) -> tuple[Any, Any, dict]:
        raise NotImplementedError

    def __call__(self, b: Backend, state: Any, k: int, P: Any, phi: Any, e: tuple) -> tuple[Any, Any, dict]:
        f, state, ex = self._factor(b, state, k, e)
        Es, U, ctx = b.eigh_mp(P, self.extra_digits)
        n = len(Es)
        tol = ctx.mpf(10) ** (-(b.mp_digits() // 2))
        scale = max(abs(x) for x in Es)
        clusters: list[list[int]] = [[0]]
        for i in range(1, n):
            if Es[i] - Es[i - 1] <= tol * scale:
                clusters[-1].append(i)
            else:
                clusters.append([i])
        ph = ctx.matrix(
            [[ctx.mpf(b.to_fraction(x).numerator) / b.to_fraction(x).denominator for x in row] for row in b.rows(phi)]
        )
        eps = ctx.mpf(b.to_fraction(b.num(self.eps)).numerator) / b.to_fraction(b.num(self.eps)).denominator
        f_mp = ctx.mpf(b.to_fraction(f).numerator) / b.to_fraction(f).denominator
        f_mp = ctx.sqrt(f_mp) if self._sqrt else f_mp
        factors = [ctx.mpf(1)] * n
        ambiguous = False
        for c in clusters:
            Uc = ctx.matrix(n, len(c))
            for jj, j in enumerate(c):
                for r in range(n):
                    Uc[r, jj] = U[r, j]
            Psi = ph * Uc
            sv2 = ctx.eigsy(Psi.T * Psi, eigvals_only=True)
            hi = ctx.sqrt(max(max(sv2), 0))
            lo = ctx.sqrt(max(min(sv2), 0)) if len(c) <= ph.rows else ctx.mpf(0)
            if lo > eps * (1 + tol):
                for j in c:
                    factors[j] = f_mp
            elif hi < eps * (1 - tol):
                pass
            elif len(c) > 1 and lo < eps * (1 - tol) and hi > eps * (1 + tol):
                if self.on_ambiguous == "raise":
                    raise IllDefinedRuleError(
                        f"step k={k}: P_k has an eigenvalue of multiplicity {len(c)} whose eigenspace holds "
                        f"directions with ||phi_k u|| from {ctx.nstr(lo, 5)} to {ctx.nstr(hi, 5)} around eps = "
                        f"{ctx.nstr(eps, 5)}; (6.29)/(6.31) depend on the choice of eigenbasis"
                    )
                ambiguous = True
                for j in c:
                    col = ctx.matrix([[U[r, j]] for r in range(n)])
                    if ctx.norm(ph * col) > eps:
                        factors[j] = f_mp
            else:
                raise UndecidableError(
                    f"step k={k}: whether ||psi_k,i|| > eps is too close to call ({ctx.nstr(lo, 8)}, "
                    f"{ctx.nstr(hi, 8)} vs eps = {ctx.nstr(eps, 8)})"
                )
        Bm = ctx.matrix(n, n)
        for i in range(n):
            for j in range(i, n):
                s = ctx.fsum(U[i, t] * factors[t] * U[j, t] for t in range(n))
                Bm[i, j] = Bm[j, i] = s
        B = b.matrix([[Bm[i, j] for j in range(n)] for i in range(n)])
        ex.update({"forget": sum(1 for x in factors if x != 1), "ambiguous": ambiguous})
        return B, state, ex

    _sqrt = True


class VDF(_DirectionRule):
    """Variable-direction forgetting (6.28)-(6.30): ``B_k = U_k Lambda_bar_k^{-1} U_k^T``.

    ``Lambda_bar_k(i, i) = sqrt(lam)`` if ``||psi_{k,i}|| > eps`` (``psi_k = phi_k U_k``), else 1.

    Parameters
    ----------
    lam : number or string
        In (0, 1) as printed (1 is accepted: then ``B_k = I``).
    eps : number or string
        Positive threshold.
    on_ambiguous : {"raise", "basis"}
        What to do when the eigenbasis is not unique and matters (see the module docstring).
    """

    def __init__(self, lam: Any, *, eps: Any, on_ambiguous: str = "raise", extra_digits: int = 20):
        if on_ambiguous not in ("raise", "basis"):
            raise ValueError(f'on_ambiguous: expected "raise" or "basis", found {on_ambiguous!r}')
        self.lam, self.eps, self.on_ambiguous, self.extra_digits = lam, eps, on_ambiguous, int(extra_digits)

    def _factor(self, b: Backend, state: Any, k: int, e: tuple) -> tuple[Any, Any, dict]:
        return b.div(b.num(1), b.num(self.lam)), state, {}

    def __repr__(self) -> str:
        return f"VDF(lam={self.lam!r}, eps={self.eps!r})"


class VRDF(_DirectionRule):
    """Variable-rate and -direction forgetting (6.31)-(6.32): ``B_k = U_k D_bar_k U_k^T``.

    ``D_bar_k(i, i) = sqrt(beta_k)`` if ``||psi_{k,i}|| > eps``, else 1 (one rate ``beta_k`` for every
    direction; (6.31) indexes ``beta_{i,k}`` by ``i = 1, ..., p`` although the columns of ``psi_k``
    are ``n``).

    Parameters
    ----------
    beta : number, string, sequence, Schedule, callable or forgetting law
        ``beta_k > 0``; a law ((4.28), (4.29) = (6.36), (5.1)) is evaluated in the backend from the
        a-priori residual.
    eps : number or string
    on_ambiguous : {"raise", "basis"}
    """

    def __init__(self, beta: Any, *, eps: Any, on_ambiguous: str = "raise", extra_digits: int = 20):
        if on_ambiguous not in ("raise", "basis"):
            raise ValueError(f'on_ambiguous: expected "raise" or "basis", found {on_ambiguous!r}')
        self.beta, self.eps, self.on_ambiguous, self.extra_digits = beta, eps, on_ambiguous, int(extra_digits)
        self._law = as_reference_law(beta) if isinstance(beta, ForgettingLaw | ReferenceLaw) else None
        self._param: dict[int, StepParam] = {}

    def start(self, b: Backend) -> Any:
        return self._law.start(b) if self._law is not None else None

    def _factor(self, b: Backend, state: Any, k: int, e: tuple) -> tuple[Any, Any, dict]:
        if self._law is not None:
            beta, state = self._law.beta(b, state, k, e)
            positive(b, beta, "beta_k", "forgetting rate")
        else:
            key = id(b)
            if key not in self._param:
                self._param = {key: StepParam(self.beta, "beta", b, check=lambda bb, x, nm: positive(bb, x, nm))}
            beta = self._param[key].at(k)
        return beta, state, {"beta": beta}

    def __repr__(self) -> str:
        return f"VRDF(beta={self.beta!r}, eps={self.eps!r})"


def as_reference_rule(rule: Any) -> MatrixRule | None:
    """The reference rule for a rule object, or ``None`` for matrices, sequences and callables.

    Reference rules are returned as they are; the fast ``estimators.matrix.VDF`` / ``VRDF`` are
    converted from their parameters (with ``on_ambiguous="basis"``, as a float implementation picks
    its own eigenbasis).

    Raises
    ------
    TypeError
        For another rule of ``estimators.matrix`` (a ``ForgettingMatrix`` subclass) whose
        arithmetic the reference cannot reproduce in a backend.
    """
    if isinstance(rule, MatrixRule):
        return rule
    cls = type(rule)
    if cls.__module__.startswith("estimators") and cls.__name__ == "VDF":
        return VDF(rule.lam, eps=rule.eps, on_ambiguous="basis")
    if cls.__module__.startswith("estimators") and cls.__name__ == "VRDF":
        return VRDF(rule.beta, eps=rule.eps, on_ambiguous="basis")
    if any(c.__name__ == "ForgettingMatrix" and c.__module__.startswith("estimators") for c in cls.__mro__):
        raise TypeError(
            f"B: cannot evaluate the rule {cls.__name__} in a backend; pass an "
            "oracles.reference.matrix.MatrixRule or the B_k it produced"
        )
    return None


def _nonsingular(b: Backend, B: Any, name: str) -> None:
    if not b.is_nonsingular(B):
        raise SingularMatrixError(name, "a nonsingular forgetting matrix", "a singular matrix (det = 0)")


def _pd(b: Backend, Q: Any, name: str) -> None:
    if not b.is_positive_definite(b.sym(Q)):
        raise NotPositiveDefiniteError(name, "a positive-definite weight Q_k", "a matrix that is not")


class MatrixForgetting(Reference):
    """RLS with matrix forgetting, Theorem 7 (6.17)-(6.22) in full; Corollary 2 when ``R_k`` is nonsingular.

    Parameters
    ----------
    theta0, P0 : array_like
    B : matrix, sequence of matrices, Schedule, callable or rule
        The forgetting matrix ``B_k`` (nonsingular); see the module docstring.  ``B_k =
        lam^{-1/2} I`` gives CRF, ``B_k = beta_k^{1/2} I`` gives VRF (section 6.5 prints
        ``B_k = beta_k I``, which gives ``L_k = beta_k^2 P_k``, not (6.25)).
    Q : matrix, sequence, Schedule or callable, optional
        The positive-definite weight ``Q_k`` ``(p, p)``; ``None`` is ``I_p``.
    form : {"theorem7", "corollary2"}
        ``"theorem7"`` (default): (6.17)-(6.22) in full.  ``"corollary2"``: (6.19), (6.23),
        (6.24) at every step (section 6.5's definition of VRF, VDF, VRDF), no ``R_k`` tracked.
    rank_tol : float, optional
        For the mpmath backend only: the relative pivot tolerance of the rank of ``R_k`` (default
        ``10**(-0.8 digits)``).  Exact and Arb decide the rank without a tolerance.
    backend, digits
        As :class:`oracles.reference.CRF`.

    Notes
    -----
    Extras: ``"residual"``, ``"B"`` (``B_k``), and with ``form="theorem7"`` ``"R"`` (``R_k``),
    ``"rank_R"`` (the rank of ``R_k``),
    ``"Pi"`` (``Pi_k``), ``"alpha"`` (``alpha_k``), ``"gamma"`` (``gamma_k``), and a rule's own
    (``"beta"``, ``"forget"`` -- the number of forgetting directions, ``"ambiguous"``).  The names
    ``"residual"``, ``"B"``, ``"Pi"``, ``"rank_R"``, ``"beta"`` are those of
    :class:`estimators.MatrixForgetting`.
    """

    def __init__(
        self,
        theta0: Any,
        P0: Any,
        *,
        B: Any,
        Q: Any = None,
        form: str = "theorem7",
        rank_tol: float | None = None,
        backend: str | Backend = "arb",
        digits: int | None = 50,
    ):
        if form not in ("theorem7", "corollary2"):
            raise InputError("form", '"theorem7" or "corollary2"', repr(form))
        self.form = form
        super().__init__(theta0, P0, backend=backend, digits=digits)
        b = self.backend
        n = self._n
        if rank_tol is not None:
            if not rank_tol >= 0:
                raise ParameterRangeError("rank_tol", "a tolerance in [0, inf)", repr(rank_tol))
            if isinstance(b, MpmathBackend):
                b._rank_tol = b.ctx.mpf(rank_tol)
        with b.scope():
            self._rule = as_reference_rule(B)
            self._B: StepParam | None = None
            if self._rule is None:
                self._B = StepParam(B, "B", b, kind="matrix", shape=(n, n), check=_nonsingular)
            else:
                self._state["rule"] = self._rule.start(b)
            self._Q = None if Q is None else StepParam(Q, "Q", b, kind="matrix", shape=(None, None), check=_pd)
            if form == "corollary2":
                self._I = b.eye(n)
                return
            P0i = b.inv(self._state["P"])
            self._state["R"] = P0i  # R_{-1} = P_0^{-1}
            self._state["Ra"] = b.mul(P0i, self._state["theta"])  # R_{-1} alpha_{-1}, alpha_{-1} = theta_0
            self._I = b.eye(n)

    def _step(self, state: State, phi: Any, y: Any, k: int) -> tuple[State, dict[str, Any]]:
        b = self.backend
        theta, P = state["theta"], state["P"]
        p = b.shape(phi)[0]
        e = residual(b, phi, y, theta)
        new: State = {}
        extras: dict[str, Any] = {}
        if self._rule is not None:
            B, new["rule"], extras = self._rule(b, state["rule"], k, P, phi, b.vector(e))
        else:
            assert self._B is not None
            B = self._B.at(k)
        if self._Q is None:
            Q, Qinv = b.eye(p), b.eye(p)
        else:
            Q = self._Q.at(k)
            if b.shape(Q) != (p, p):
                raise ShapeError("Q", f"a ({p}, {p}) weight matching phi", f"shape {b.shape(Q)} at k={k}")
            Qinv = b.inv(Q)
        try:
            Binv = b.inv(B)
        except SingularError:
            _nonsingular(b, B, "B_k")
            raise
        L = b.sym(b.mul(b.mul(B, P), b.T(B)))  # (6.19)
        _, Pn = gain_update(b, L, phi, e, Qinv)  # (6.17)
        theta_n = b.add(theta, b.mul(Pn, b.mul(b.T(phi), b.mul(Q, e))))  # (6.18) / (6.24), data term

        def mat(X: Any) -> tuple:
            return tuple(tuple(r) for r in b.rows(X))

        if self.form == "corollary2":
            new.update({"theta": theta_n, "P": Pn})
            extras.update({"residual": b.vector(e), "B": mat(B)})
            return new, extras
        R_prev, Ra_prev = state["R"], state["Ra"]
        A_prev = b.sym(b.inv(P))  # A_{k-1} = P_k^{-1}
        M = b.sym(b.mul(b.mul(b.T(Binv), A_prev), Binv))  # B_k^{-T} A_{k-1} B_k^{-1}
        D = b.sub(M, A_prev)
        R = b.add(R_prev, D)  # (6.21)
        Rp, rank = b.pinv(R)
        n = self._n
        Pi = self._I if rank == n else b.mul(R, Rp)
        gamma = b.add(Ra_prev, b.mul(D, theta))  # (6.20)
        alpha = b.mul(Rp, gamma)  # (6.22)
        if rank < n:
            theta_n = b.add(theta_n, b.mul(Pn, b.mul(b.sub(Pi, self._I), gamma)))  # (6.18), Pi_k term
        new.update({"theta": theta_n, "P": Pn, "R": R, "Ra": b.mul(R, alpha)})

        def mat(X: Any) -> tuple:
            return tuple(tuple(r) for r in b.rows(X))

        extras.update(
            {
                "residual": b.vector(e),
                "B": mat(B),
                "R": mat(R),
                "rank_R": rank,
                "Pi": mat(Pi),
                "alpha": b.vector(alpha),
                "gamma": b.vector(gamma),
            }
        )
        return new, extras


def crf_forgetting_matrix(lam: Any, n: int, *, backend: Backend) -> Any:
    """``B = lam^{-1/2} I_n`` (section 6.4: matrix forgetting specialised to CRF)."""
    b = backend
    return b.scale(b.div(b.num(1), b.sqrt(to_scalar(b, lam, "lam"))), b.eye(n))

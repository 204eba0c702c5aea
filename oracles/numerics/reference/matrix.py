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
:class:`~oracles.numerics.backends.UndecidableError`); for mpmath with a relative pivot tolerance
``10**(-0.8 digits)`` (not rigorous).

The forgetting matrix ``B_k``
-----------------------------
``B`` is a constant ``(n, n)`` matrix, per-step matrices (a sequence or
:class:`estimators.Schedule` -- e.g. the ``"B"`` extras of a candidate's run, replayed), a
callable ``k -> B_k``, or a rule (:class:`VDF`, :class:`VRDF`, or the fast rules of
``estimators.matrix``, converted).  Given matrices are exact inputs and their nonsingularity is
decided exactly; the recursion is then rigorous (Arb) or exact given ``B_k``.

The rules (6.28)-(6.32), certified and basis-free
--------------------------------------------------
(6.28)-(6.30) define ``B_k = U_k D_k U_k^T`` from an orthonormal eigenbasis ``U_k`` of ``P_k``, with
``D_k(i, i) = f`` (``lambda^{-1/2}`` for VDF, ``sqrt(beta_k)`` for VRDF) when ``||phi_k u_i|| > eps``
and 1 otherwise.  Wherever every eigenspace of ``P_k`` is excited as a whole (``||phi_k u|| > eps``
for all its unit vectors) or not at all, this is ``B_k = I + (f - 1) sum_c Pi_c`` over the excited
eigenvalue clusters ``c``, with ``Pi_c`` their spectral projectors -- the same for every choice of
``U_k``.  The reference computes exactly that, rigorously (:func:`direction_rule_matrix`,
:func:`certified_clusters`):

* an approximate eigenbasis from mpmath (working precision + 20 digits) is orthonormalised in Arb,
  ``T = X^T P_k X`` encloses a matrix with ``P_k``'s spectrum, Gershgorin intervals of ``T`` isolate
  the clusters (each holds exactly as many eigenvalues as rows), and the Davis-Kahan ``sin theta``
  theorem bounds each cluster's projector: ``||Pi_c - X_c X_c^T||_2 <= ||T_{c',c}||_F / gap``;
* a cluster is excited (unexcited) when ``||phi_k u|| > eps`` (``<= eps``) is certified for every
  unit ``u`` of its true eigenspace, from the eigenvalues of ``(phi_k X_c)^T (phi_k X_c)`` decided by
  a ball ``LDL^T`` and the projector bound;
* nearly repeated eigenvalues that hold both kinds of directions, and tests too close to call, raise
  :class:`~oracles.numerics.backends.UndecidableError`, so :func:`~oracles.numerics.backends.certify` (or a caller)
  raises the precision until the clusters separate and the tests decide;
* an eigenvalue of multiplicity ``d >= 2`` whose eigenspace holds both kinds of directions is where
  (6.29)/(6.31) depend on the choice of ``U_k`` (at ``P_0 = c I`` whenever ``n > p`` and ``phi_0 !=
  0``): for an exactly known ``P_k`` the repetition is certified (the minimal polynomial has as many
  roots as there are clusters) and :class:`IllDefinedRuleError` is raised; ``on_ambiguous="basis"``
  uses the approximate eigenvectors column by column instead (as a float implementation uses its
  own) and flags the step (extra ``"ambiguous"``).

In the Arb backend the ``B_k`` used is the certified enclosure, so the radii certify the whole
recursion, eigen-decomposition included.  The enclosure's width feeds back into ``P_{k+1}`` through
the projectors' sensitivity ``||dP|| / gap``, so long runs with forgetting along some clusters only
need more precision (:func:`~oracles.numerics.backends.certify`).  With the exact and mpmath backends,
``B_k`` is the midpoint of the enclosure (its radius in the extra ``"B_radius"``) and the decisions
are still certified.
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from typing import Any

import flint
import mpmath

from estimators.errors import InputError, NotPositiveDefiniteError, ParameterRangeError, ShapeError, SingularMatrixError
from estimators.forgetting import ForgettingLaw
from oracles.numerics.backends import ArbBackend, Backend, ExactBackend, MpmathBackend, SingularError, UndecidableError
from oracles.numerics.exact import pd_certified, qmat
from oracles.numerics.recursions import gain_update, residual, theorem7_regularisation
from oracles.numerics.reference._base import Reference, State, StepParam, positive, to_matrix, to_scalar
from oracles.numerics.reference.forgetting import ReferenceLaw, as_reference_law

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


def _arb(x: Any) -> flint.arb:
    return x if isinstance(x, flint.arb) else flint.arb(x)


def _exact_matrix(b: Backend, A: Any) -> flint.fmpq_mat | None:
    """``A`` as an exact rational matrix when it is known exactly (rationals, or balls of radius 0)."""
    try:
        rows = b.rows(A)
        if isinstance(b, ArbBackend) and any(not x.is_exact() for r in rows for x in r):
            return None
        return qmat([[b.to_fraction(x) for x in r] for r in rows])
    except (ValueError, TypeError, AttributeError):
        return None


@dataclass(frozen=True)
class Cluster:
    """An isolated group of eigenvalues of ``P_k`` and its certified spectral projector.

    ``index`` are the positions (ascending eigenvalues) of the group, ``lo``/``hi`` an enclosure of
    its eigenvalues, ``gap`` a lower bound on the distance to the rest of the spectrum, ``angle`` the
    bound ``eta`` on ``||Proj - X_c X_c^T||_2`` (Davis-Kahan), ``projector`` the ball enclosure of the
    true projector, ``basis`` the orthonormal ball basis ``X_c``.
    """

    index: tuple[int, ...]
    lo: flint.arb
    hi: flint.arb
    gap: flint.arb
    angle: flint.arb
    projector: flint.arb_mat
    basis: flint.arb_mat


def certified_clusters(P: flint.arb_mat, digits: int) -> list[Cluster]:
    """The spectral projectors of a symmetric ball matrix ``P``, certified cluster by cluster.

    1. An approximate orthonormal eigenbasis ``U`` from mpmath at ``digits`` digits (midpoints);
    2. ``X`` = Gram-Schmidt of ``U`` in Arb (a ball around an exactly orthogonal matrix ``X*``) and
       ``T = X^T P X``, which encloses ``X*^T P X*`` -- same spectrum as every ``P`` in the balls;
    3. Gershgorin intervals of the rows of ``T``, merged where their hulls overlap: a group of ``d``
       rows whose hull meets no other interval holds exactly ``d`` eigenvalues (Gershgorin's theorem);
    4. for each group ``c``, the Davis-Kahan ``sin theta`` theorem with the coordinate basis ``E_c`` of
       ``T``: the spectrum of ``T_cc`` lies in ``[a, b]`` (its own Gershgorin hull), the other eigenvalues
       at distance ``>= delta`` from it, so the true projector ``Pi_c`` of ``T`` satisfies
       ``||Pi_c - E_c E_c^T||_2 <= ||T_{c', c}||_F / delta = eta``; the projector of ``P`` is
       ``X* Pi_c X*^T``, enclosed by ``X_c X_c^T`` with every entry widened by ``eta``.

    Raises :class:`~oracles.numerics.backends.UndecidableError` when a group is not separated (``eta >= 1/2``).
    """
    n = P.nrows()
    ctx = mpmath.MPContext()
    ctx.dps = digits
    M = ctx.matrix([[ctx.mpf(P[i, j].mid().str(digits + 5, radius=False)) for j in range(n)] for i in range(n)])
    E, Qm = ctx.eigsy(M)
    order = sorted(range(n), key=lambda i: E[i])
    cols = []
    for j in order:
        v = [_mpf_arb(Qm[r, j]) for r in range(n)]
        for u in cols:
            d = sum((u[r] * v[r] for r in range(n)), flint.arb(0))
            v = [v[r] - d * u[r] for r in range(n)]
        nv = sum((x * x for x in v), flint.arb(0)).sqrt()
        cols.append([x / nv for x in v])
    X = flint.arb_mat([[cols[j][r] for j in range(n)] for r in range(n)])
    T = X.transpose() * P * X
    T = flint.arb_mat([[(T[i, j] + T[j, i]) / 2 for j in range(n)] for i in range(n)])

    def gersh(rows: list[int], cols_: list[int]) -> list[tuple[flint.arb, flint.arb]]:
        out = []
        for i in rows:
            r = sum((abs(T[i, j]) for j in cols_ if j != i), flint.arb(0))
            out.append(((T[i, i] - r).lower(), (T[i, i] + r).upper()))
        return out

    full = gersh(list(range(n)), list(range(n)))
    idx = sorted(range(n), key=lambda i: _mid_fraction(full[i][0]))
    groups: list[list[int]] = []
    hull_hi = None
    for i in idx:
        if groups and not (full[i][0] > hull_hi):
            groups[-1].append(i)
            hull_hi = hull_hi.max(full[i][1])
        else:
            groups.append([i])
            hull_hi = full[i][1]
    hulls = []
    for g in groups:
        lo = full[g[0]][0]
        hi = full[g[0]][1]
        for i in g[1:]:
            lo, hi = lo.min(full[i][0]), hi.max(full[i][1])
        hulls.append((lo, hi))
    out = []
    for gi, g in enumerate(groups):
        own = gersh(g, g)
        a, bb = own[0]
        for lo_, hi_ in own[1:]:
            a, bb = a.min(lo_), bb.max(hi_)
        rest = [j for j in range(n) if j not in g]
        if not rest:
            delta, eta = flint.arb("inf"), flint.arb(0)
        else:
            dist = []
            for hj, (lo_, hi_) in enumerate(hulls):
                if hj == gi:
                    continue
                if hi_ < a:
                    dist.append(a - hi_)
                elif lo_ > bb:
                    dist.append(lo_ - bb)
                else:  # pragma: no cover - the groups' hulls are disjoint by construction
                    raise UndecidableError("eigenvalue clusters of P_k not separated at this precision")
            delta = dist[0]
            for d in dist[1:]:
                delta = delta.min(d)
            off = sum((abs(T[i, j]) * abs(T[i, j]) for i in rest for j in g), flint.arb(0)).upper().sqrt()
            if not delta > 0:
                raise UndecidableError("eigenvalue clusters of P_k not separated at this precision")
            eta = off / delta
            if not eta < flint.arb(1) / 2:
                raise UndecidableError(f"eigenvector angle bound {eta.mid()} too wide at this precision")
        Xc = flint.arb_mat([[X[r, j] for j in sorted(g)] for r in range(n)])
        Pr = Xc * Xc.transpose()
        w = eta.upper() if eta != 0 else flint.arb(0)
        Pr = flint.arb_mat([[Pr[i, j] + flint.arb(0, w.mid() if w != 0 else 0) for j in range(n)] for i in range(n)])
        out.append(Cluster(tuple(sorted(g)), a, bb, delta, eta, Pr, Xc))
    return out


def _rayleigh_extremes(G: flint.arb_mat) -> tuple[flint.arb, flint.arb]:
    """Rayleigh quotients of ``G`` at approximate eigenvectors of its midpoint for its largest and
    smallest eigenvalues: certified values ``v^T G v / v^T v`` (a lower bound of ``lambda_max``, an
    upper bound of ``lambda_min``)."""
    import numpy as np

    d = G.nrows()
    Gm = np.array([[float(G[i, j].mid()) for j in range(d)] for i in range(d)])
    _, V = np.linalg.eigh(0.5 * (Gm + Gm.T))
    out = []
    for j in (d - 1, 0):
        v = flint.arb_mat([[flint.arb(float(V[i, j]))] for i in range(d)])
        out.append((v.transpose() * G * v)[0, 0] / (v.transpose() * v)[0, 0])
    return out[0], out[1]


class _DirectionRule(MatrixRule):
    """(6.28)-(6.32): ``B_k = U_k D_k U_k^T`` with ``D_k(i, i) = f`` if ``||psi_{k,i}|| > eps`` else 1,
    evaluated without a choice of basis: ``B_k = I + (f - 1) sum_c Pi_c`` over the eigenvalue clusters
    ``c`` of ``P_k`` whose every direction is excited, with the spectral projectors ``Pi_c`` certified
    (:func:`certified_clusters`); see the module docstring."""

    eps: Any
    on_ambiguous: str
    extra_digits: int

    def _factor(self, b: Backend, state: Any, k: int, e: tuple) -> tuple[Any, Any, dict]:
        raise NotImplementedError

    def __call__(
        self, b: Backend, state: Any, k: int, P: Any, phi: Any, e: tuple, P_exact: Any = None
    ) -> tuple[Any, Any, dict]:
        f, state, ex = self._factor(b, state, k, e)
        B, info = direction_rule_matrix(
            b,
            P,
            phi,
            self.eps,
            f,
            sqrt=self._sqrt,
            k=k,
            on_ambiguous=self.on_ambiguous,
            extra_digits=self.extra_digits,
            P_exact=P_exact,
        )
        ex.update(info)
        return B, state, ex

    _sqrt = True


def _ball(b: Backend, x: Any) -> flint.arb:
    """A backend number as an Arb ball at the working precision (exact values converted exactly)."""
    if isinstance(x, flint.arb):
        return x
    x = b.num(x)
    if isinstance(x, flint.arb):
        return x
    f = b.to_fraction(x)
    return flint.arb(flint.fmpq(int(f.numerator), int(f.denominator)))


def _arb_backend(b: Backend) -> ArbBackend:
    if isinstance(b, ArbBackend):
        return b
    return ArbBackend(prec=max(192, int((b.mp_digits() + 10) * 3.33)))


def direction_rule_matrix(
    b: Backend,
    P: Any,
    phi: Any,
    eps: Any,
    f: Any,
    *,
    sqrt: bool = True,
    k: int = 0,
    on_ambiguous: str = "raise",
    extra_digits: int = 20,
    P_exact: flint.fmpq_mat | None = None,
) -> tuple[Any, dict[str, Any]]:
    """The forgetting matrix of (6.28)-(6.32) on ``P_k``, ``phi_k``: ``B_k = I + (f' - 1) sum_c Pi_c``
    over the excited eigenvalue clusters (``f' = sqrt(f)`` with ``sqrt``, else ``f``).

    ``P_exact`` is ``P_k`` as an exact rational matrix when the caller knows it (a ball of a
    non-dyadic rational is not exact); otherwise ``P_k`` is exact only when its entries are.

    Every decision is certified (Arb): a cluster is *excited* when ``||phi_k u|| > eps`` for every unit
    ``u`` of its (true) eigenspace, *unexcited* when ``||phi_k u|| <= eps`` for all of them, using the
    projector bound of :func:`certified_clusters`.  A cluster of ``d >= 2`` eigenvalues that holds both
    kinds of directions is ill-defined by (6.29)/(6.31) when it is one repeated eigenvalue, certified
    for an exactly known ``P_k`` (the degree of its minimal polynomial equals the number of clusters):
    :class:`IllDefinedRuleError`, or with ``on_ambiguous="basis"`` the approximate eigenvectors column
    by column (flagged ``"ambiguous"``).  Anything closer than the precision can separate raises
    :class:`~oracles.numerics.backends.UndecidableError` (so :func:`~oracles.numerics.backends.certify` raises it).

    Returns ``B_k`` in ``b`` (an enclosure in Arb; for the exact and mpmath backends the midpoint of
    the enclosure, whose radius is reported) and extras: ``"forget"`` (directions forgotten),
    ``"ambiguous"``, ``"clusters"`` (sizes), ``"rule_gap"`` (smallest certified gap between clusters of
    different factors, relative to ``||P_k||``) and ``"rule_margin"`` (smallest certified relative
    distance of ``||phi_k u||`` from ``eps``), both floats, and ``"B_radius"``.
    """
    ab = _arb_backend(b)
    with ab.scope():
        Pa = flint.arb_mat([[_ball(b, x) for x in r] for r in b.rows(P)])
        ph = flint.arb_mat([[_ball(b, x) for x in r] for r in b.rows(phi)])
        fa = _ball(b, f)
        fa = fa.sqrt() if sqrt else fa
        ea = _ball(b, b.num(eps))
        n = Pa.nrows()
        clusters = certified_clusters(Pa, ab.mp_digits() + extra_digits)
        sq = (abs(ph[i, j]) * abs(ph[i, j]) for i in range(ph.nrows()) for j in range(n))
        nphi = sum(sq, flint.arb(0)).upper().sqrt()  # ||phi_k||_F >= ||phi_k||_2
        one = flint.arb(1)
        Bm = flint.arb_mat([[1 if i == j else 0 for j in range(n)] for i in range(n)])
        factors: list[bool] = []
        margins, ambiguous, forget = [], False, 0
        for c in clusters:
            Phi = ph * c.basis
            G = Phi.transpose() * Phi
            d = G.nrows()
            G = flint.arb_mat([[(G[i, j] + G[j, i]) / 2 for j in range(d)] for i in range(d)])
            slack = nphi * c.angle
            shrink = (one - c.angle * c.angle).sqrt()
            t = (ea + slack) / shrink
            s = ea - slack
            I_d = flint.arb_mat([[1 if i == j else 0 for j in range(d)] for i in range(d)])
            if pd_certified(G - I_d * (t * t)) is True:
                factors.append(True)
                margins.append(float(((_rayleigh_extremes(G)[1].sqrt() - t) / ea).mid()))
            elif s > 0 and pd_certified(I_d * (s * s) - G) is True:
                factors.append(False)
                margins.append(float(((s - _rayleigh_extremes(G)[0].sqrt()) / ea).mid()))
            else:
                gmax, gmin = _rayleigh_extremes(G)
                lo_u = (gmin.max(flint.arb(0)).sqrt() + slack) / shrink  # some unit u has ||phi u|| <= lo_u
                mixed = d >= 2 and (gmax.sqrt() - slack > ea) and lo_u < ea
                if not mixed:
                    raise UndecidableError(
                        f"step k={k}: whether ||psi_k,i|| > eps is too close to call at this precision "
                        f"(eps = {ea.mid().str(8)})"
                    )
                Pe = P_exact if P_exact is not None else _exact_matrix(b, P)
                repeated = Pe is not None and Pe.minpoly().degree() == len(clusters)
                if not repeated:
                    raise UndecidableError(
                        f"step k={k}: a cluster of {d} eigenvalues of P_k holds excited and unexcited directions; "
                        "its eigenvalues are not separated at this precision"
                    )
                if on_ambiguous == "raise":
                    raise IllDefinedRuleError(
                        f"step k={k}: P_k has an eigenvalue of multiplicity {d} whose eigenspace holds directions "
                        f"with ||phi_k u|| from {gmin.max(flint.arb(0)).sqrt().mid().str(5)} to "
                        f"{gmax.sqrt().mid().str(5)} around eps = {ea.mid().str(5)}; (6.29)/(6.31) depend on the "
                        "choice of eigenbasis"
                    )
                ambiguous = True
                factors.append(False)
                for jj in range(d):
                    col = flint.arb_mat([[c.basis[r, jj]] for r in range(n)])
                    if float(((ph * col).transpose() * (ph * col))[0, 0].mid()) > float((ea * ea).mid()):
                        Bm = Bm + (col * col.transpose()) * (fa - 1)
                        forget += 1
                continue
            forget += d if factors[-1] else 0
        # B_k = I + (f - 1) sum_{excited} Pi_c = f I - (f - 1) sum_{unexcited} Pi_c (sum_c Pi_c = I): the
        # shorter sum, so that all-excited and all-unexcited steps give f I and I exactly
        exc = [c for c, fl in zip(clusters, factors) if fl]
        une = [c for c, fl in zip(clusters, factors) if not fl]
        if not ambiguous and len(une) < len(exc):
            Bm = Bm * fa
            for c in une:
                Bm = Bm - c.projector * (fa - 1)
        else:
            for c in exc:
                Bm = Bm + c.projector * (fa - 1)
        gaps = [float(c.gap.lower().mid()) for c in clusters] if len(set(factors)) > 1 else []
        scale = max(abs(float(c.hi.mid())) for c in clusters) or 1.0
        rad = max(float(Bm[i, j].rad()) for i in range(n) for j in range(n))
        Bm = flint.arb_mat([[(Bm[i, j] + Bm[j, i]) / 2 for j in range(n)] for i in range(n)])
    if isinstance(b, ArbBackend):
        B = b.matrix([[Bm[i, j] for j in range(n)] for i in range(n)])
    else:
        B = b.matrix([[_mid_fraction(Bm[i, j]) for j in range(n)] for i in range(n)])
    info = {
        "forget": forget,
        "ambiguous": ambiguous,
        "clusters": tuple(len(c.index) for c in clusters),
        "rule_gap": (min(gaps) / scale) if gaps else float("inf"),
        "rule_margin": min(margins) if margins else float("inf"),
        "B_radius": rad,
    }
    return B, info


def _mpf_arb(x: Any) -> flint.arb:
    """An mpmath number as a ball around its binary value (exact when it fits the working precision)."""
    sign, man, exp, _ = x._mpf_ if hasattr(x, "_mpf_") else mpmath.mpf(x)._mpf_
    v = flint.fmpq(int(man)) * (flint.fmpq(2) ** int(exp) if exp >= 0 else flint.fmpq(1, 2 ** int(-exp)))
    return flint.arb(-v if sign else v)


def _mid_fraction(x: flint.arb) -> Fraction:
    m, e = x.mid().man_exp()
    return Fraction(int(m)) * (Fraction(2) ** int(e))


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
            "oracles.numerics.reference.matrix.MatrixRule or the B_k it produced"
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
        As :class:`oracles.numerics.reference.CRF`.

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
                if isinstance(self._rule, _DirectionRule):
                    try:
                        Pq = to_matrix(ExactBackend(), P0, "P0")
                        self._state["P_exact"] = flint.fmpq_mat(
                            [[(Pq[i, j] + Pq[j, i]) / 2 for j in range(self._n)] for i in range(self._n)]
                        )
                    except (ValueError, TypeError):
                        self._state["P_exact"] = None
            self._Q = None if Q is None else StepParam(Q, "Q", b, kind="matrix", shape=(None, None), check=_pd)
            if form == "corollary2":
                self._I = b.eye(n)
                return
            self._state["R"] = b.inv(self._state["P"])  # R_{-1} = P_0^{-1}
            self._state["alpha"] = self._state["theta"]  # alpha_{-1} = theta_0
            self._I = b.eye(n)

    def _step(self, state: State, phi: Any, y: Any, k: int) -> tuple[State, dict[str, Any]]:
        b = self.backend
        theta, P = state["theta"], state["P"]
        p = b.shape(phi)[0]
        e = residual(b, phi, y, theta)
        new: State = {}
        extras: dict[str, Any] = {}
        if self._rule is not None:
            if isinstance(self._rule, _DirectionRule):
                # P_k exactly (a rational P_0, kept while phi_k = 0 leaves P unchanged): certifies a repetition
                B, new["rule"], extras = self._rule(b, state["rule"], k, P, phi, b.vector(e), state.get("P_exact"))
                zero = all(b.rad(x) == 0 and b.to_fraction(x) == 0 for r in b.rows(phi) for x in r)
                new["P_exact"] = state.get("P_exact") if zero else None
            else:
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
            b.inv(B)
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
        # (6.20)-(6.22), written once in oracles.numerics.recursions
        reg = theorem7_regularisation(b, theta, P, B, state["R"], state["alpha"])
        n = self._n
        if reg.rank < n:
            theta_n = b.add(theta_n, b.mul(Pn, b.mul(b.sub(reg.Pi, self._I), reg.gamma)))  # (6.18), Pi_k term
        new.update({"theta": theta_n, "P": Pn, "R": reg.R, "alpha": reg.alpha})
        extras.update(
            {
                "residual": b.vector(e),
                "B": mat(B),
                "R": mat(reg.R),
                "rank_R": reg.rank,
                "Pi": mat(reg.Pi),
                "alpha": b.vector(reg.alpha),
                "gamma": b.vector(reg.gamma),
            }
        )
        return new, extras


def crf_forgetting_matrix(lam: Any, n: int, *, backend: Backend) -> Any:
    """``B = lam^{-1/2} I_n`` (section 6.4: matrix forgetting specialised to CRF)."""
    b = backend
    return b.scale(b.div(b.num(1), b.sqrt(to_scalar(b, lam, "lam"))), b.eye(n))

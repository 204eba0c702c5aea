"""The online update of CRF and VRF for one output (p = 1), checked without a factorisation.

``update(phi, y)`` of :class:`~estimators.CRF` (3.3)-(3.4) and :class:`~estimators.VRF`
(4.11)-(4.13) with p = 1 runs here.  Both are the rank-one update of :mod:`estimators._rank_one`

    s = phi P phi^T,  d = c + g s,  e = y - phi theta
    P_{k+1} = a P_k - (b / d) u u^T,  u = P_k phi^T
    theta_{k+1} = theta_k + (h / d) e u

with the coefficients :class:`~estimators._rank_one.RankOne` (``(1/lam, 1/lam, lam, 1, 1)`` for
CRF, ``(beta, beta^2, 1, beta, beta)`` for VRF, ``L_k = beta_k P_k``), in which ``S_k = d`` is a
scalar: no matrix is factorised or inverted.  ``[P; theta^T]`` is kept as one ``(n+1, n)`` array
and updated by :func:`~estimators._rank_one.downdate` with ``w = [u; -e h / b]`` and ``F = b / d``.

The estimator hands each step its state, its step index and two callables -- the coefficients of
the step (``coefficients(state, k, residual) -> (RankOne or None, beta extra, law state)``) and,
for a batch, the checked update's arithmetic and test on some entries (``checked(idx, theta, P,
phi, y, coef) -> state or None``) -- and commits the state a step returns; nothing here reads or
writes the estimator.

What is checked, and how
------------------------
The checked update (what ``update`` ran before this module) tests
every new state for finite ``theta`` and ``P``, a successful Cholesky factorisation of ``P`` and a
normal smallest eigenvalue; for n = 4 these tests cost more than the update itself.  Here every
step is instead *certified* in O(n) scalar operations from a lower bound ``ell <= lambda_min(P_k)``
and an upper bound ``tau >= trace(P_k)`` carried along (with ``Theta >= max |theta_k|``):

1. In exact arithmetic the downdate of a positive-definite ``P`` with ``d > 0`` is positive
   definite: ``P_{k+1}^{-1} = lam P_k^{-1} + phi^T phi`` (CRF).  Rounding can break this when
   ``phi P phi^T`` is huge against ``c`` or ``P`` is ill-conditioned: the computed ``u`` differs
   from ``P phi^T`` by ``delta``, ``|delta| <= gamma_n |P| |phi|``, and the downdate of an almost
   singular direction can then cross zero.
2. Write ``M = a P_k - beta~ u~ u~^T`` for the matrix computed from the rounded ``u~`` and
   ``beta~ = fl(b/d~)`` in exact arithmetic, ``t = a / beta~``.  ``M`` is positive definite iff
   ``mu = t - u~^T P^{-1} u~ > 0``, and then, by Sherman-Morrison,
   ``lambda_max(M^{-1}) <= (1/ell + ||P^{-1} u~||^2 / mu) / a``.  With ``u~ = P phi^T + delta``:
   ``mu >= kappa - gamma_4 (kappa + s~) - |eps_s| - |phi delta| - ||delta||^2 / ell`` where
   ``kappa = a c / b`` (``lam``, resp. ``1/beta``) and ``|eps_s| <= gamma_n ||phi|| ||u~||`` is the
   rounding of ``s``; ``||delta|| <= gamma_n tau ||phi||`` and
   ``||P^{-1} u~|| <= ||phi|| + ||delta|| / ell``.
3. The stored ``P_{k+1}`` is ``M + E`` with ``|E_ij| <= gamma_3 (a |P_ij| + beta~ |u_i u_j|)``,
   hence ``||E||_2 <= gamma_3 (a tau + beta~ ||u~||^2)`` and, by Weyl's inequality,
   ``lambda_min(P_{k+1}) >= a m - ||E||_2 =: ell_{k+1}`` with ``m`` the bound of 2.  The trace
   bound follows from ``trace(M) = a trace(P) - beta~ ||u~||^2``; as this recursion multiplies its
   own excess by ``a`` every step, ``tau`` is recomputed from the diagonal of ``P_{k+1}`` once the
   product of the ``a``'s since the last time exceeds ``2^10``.

Every error term is doubled, and every bound rounded outwards, to cover the rounding of the
bounds' own evaluation; ``2^-1060`` is added for underflow.  A step is *certified* when

* ``ell_{k+1} >= 2^-1000``: ``P_{k+1}`` is positive definite, and its smallest eigenvalue is a
  normal number (no underflow, which the checked update flags as a divergence);
* ``ell_{k+1} >= 64 n (n+1) u tau_{k+1}``: the smallest eigenvalue of the diagonally scaled
  ``D^{-1} P_{k+1} D^{-1}`` (at least ``ell / max_i P_ii >= ell / tau``) exceeds
  ``n gamma_{n+1} / (1 - n gamma_{n+1})`` with a factor 64 to spare, so the Cholesky
  factorisation of ``P_{k+1}`` succeeds (Higham, *Accuracy and Stability of Numerical
  Algorithms*, 2nd ed., Theorem 10.7);
* every magnitude of the step stays below ``2^996`` (``tau_{k+1}``, ``Theta_{k+1}``, ``a tau +
  beta~ ||u~||^2``, ``||u~||^2``, ``|w_n| ||u~||``): nothing overflowed, every entry is finite;
* ``|phi|`` and ``|y|`` are below ``2^996`` (so NaN and infinity never reach the fast path) and
  ``(tau + sqrt(n) Theta) ||phi||`` too (no entry of ``[P; theta^T] phi^T`` overflows).

The checked update computes the same downdate with rounding errors of the same kind and size
(``gamma_3`` to ``gamma_4`` per entry, ``gamma_n`` in ``P phi^T``; VRF also rounds
``L = beta P``, a relative perturbation ``u`` of an ``ell`` above ``64 n (n+1) u tau``), all within
the doubled terms of the bound: on a state the online path certifies, the checked update would
also find ``theta`` and ``P`` finite, ``P``'s Cholesky factorisation successful and its smallest
eigenvalue normal.  So the online path accepts a step only where the checked update accepts it.

A step that is not certified is handed, unchanged, to the checked update, which then commits its
own result or raises the error it always raised (the same step, reason, argument); so does a step
the fast path does not handle (p >= 2, input that is not a real array of the right shape, a
``lam`` or ``beta_k`` the coefficients cannot take, ``d <= 0``).  Rounding can defeat the
certificate in two ways, and both hand the step over: a regressor so large against ``kappa``
that ``kappa - gamma (kappa + s)`` is not positive (the downdate may have cancelled the direction
of ``phi`` entirely; the checked update then typically finds ``P`` not positive definite), and a
``P`` so ill-conditioned that ``ell < 64 n (n+1) u tau`` (Cholesky could fail).  Nothing is
checked less often than before: every committed state has been certified or tested.

The bounds are re-seeded exactly (``eigvalsh``, whose eigenvalues are exact for a perturbation of
norm ``p(n) u ||P||``, taken as ``8 n^2 u tau``) every :data:`RESEED` steps and whenever the state
was changed by something else (:func:`estimators.run`, a checked update); after a state that
cannot be certified, attempts back off exponentially (1, 2, 4, ... up to :data:`RESEED` steps).
``ell`` is pessimistic by at most a factor of order ``n`` (it assumes every ``phi`` hits the least
excited direction); the certificate holds while ``cond(P)`` stays below about
``1 / (64 n^3 u)`` (about 1e12 for n = 4) and ``phi P phi^T / kappa`` below about ``1 / (16 u)``.

A batch of ``B`` trajectories is certified entry by entry with the same bounds, vectorised over
the batch, in the layout ``(n+1, n, B)`` (batch last: every operation on contiguous length-B
vectors) exposed as ``(B, n, n)`` and ``(B, n)`` views; ``tau`` is recomputed from the diagonal
every step.  The entries a step does not certify are computed by the checked update's own
arithmetic and tested by its own test (the estimator's ``checked``, on contiguous copies:
``gain_update`` and ``residual`` make their operands contiguous, so that their roundings depend on
the values alone and not on the strided views of this layout); if one fails (or more than half
are not certified) the whole step goes to the checked update, which raises its error with the
indices of every diverged trajectory.  For a forgetting law, ``beta_k`` is the law's value on
the residual computed here (it may differ from the checked update's in the last bits).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from operator import index, mul
from typing import Any

import numpy as np

from ._rank_one import RankOne, downdate
from ._validation import U64

__all__ = ["OnlineSingle", "OnlineBatch", "FLOOR", "RESEED", "NO_LAW", "Coefficients", "Checked"]

State = dict[str, Any]
#: ``coefficients(state, k, residual) -> (coefficients or None to hand over, beta extra, law state)``.
Coefficients = Callable[[State, int, np.ndarray], tuple[RankOne | None, Any, Any]]
#: ``checked(idx, theta, P, phi, y, coef) -> state (with "residual") or None`` if an entry diverged.
Checked = Callable[[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, RankOne], State | None]

U = U64
#: Smallest certified ``lambda_min(P)``: ``2^-1000``, far enough above the smallest normal number
#: ``2^-1022`` that underflow (at most ``2^-1074`` per operation) is negligible in the bounds.
FLOOR = 2.0**-1000
#: Absolute allowance for underflow in the operations of one step.
ETA = 2.0**-1060
#: Bound on the magnitudes of a certified step: products of two such numbers do not overflow.
BIG = 2.0**996
_ROOT_BIG = 2.0**498
#: Steps between exact re-seeds of the bounds.
RESEED = 256

_C8 = 8.0 * U  # gamma_4 and more: the rounding of t = a / fl(b/d) against s
_C16 = 1.0 + 16.0 * U
_C32 = 1.0 - 32.0 * U
_UP4, _UP8, _DOWN8 = 1.0 + 4.0 * U, 1.0 + 8.0 * U, 1.0 - 8.0 * U
_G3X2 = 2.0 * 3.0 * U / (1.0 - 3.0 * U) * (1.0 + 1e-12)  # 2 gamma_3: the rounding of the stored P

_F64 = np.dtype(np.float64)
_FLOATS = (float, np.float64)
#: The trace bound ``tau`` follows ``tau_{k+1} = a tau_k - beta~ ||u~||^2`` (rounded up), in which
#: its excess over the trace is multiplied by ``a`` every step; once the product of the ``a``'s
#: exceeds this, ``tau`` is recomputed from the diagonal of ``P``.
_AMP = 2.0**10
_INNER: dict[int, Any] = {}


def _inner(n: int) -> Any:
    """``(p, u) -> sum_i p[i] u[i]`` on lists of length ``n``, left to right.

    For n <= 32 the sum is written out (built from the integers ``0..n-1`` only): about twice as
    fast as ``sum(map(mul, p, u))``, which is used beyond.
    """
    n = index(n)  # an integer, never text: the source below is built from 0..n-1 alone
    if n > 32:
        return lambda p, u: sum(map(mul, p, u))
    if n not in _INNER:
        _INNER[n] = eval("lambda p, u: " + " + ".join(f"p[{i}] * u[{i}]" for i in range(n)))  # noqa: S307
    return _INNER[n]


#: The law state of a step that has none (the estimator keeps its state's law entry as it is).
NO_LAW = object()
_hypot = math.hypot


def _gamma(m: int) -> float:
    """``gamma_m = m u / (1 - m u)`` of Higham's error analysis, rounded up."""
    return m * U / (1.0 - m * U) * (1.0 + 1e-12)


def cholesky_margin(n: int) -> float:
    """Certified ``lambda_min / tau`` above which Cholesky succeeds: ``64 n (n+1) u``."""
    return 64.0 * n * (n + 1) * U


def _single_measurement(phi: Any, y: Any, n: int) -> tuple[np.ndarray, float] | None:
    """``(phi (n,), y)`` for a well-formed real measurement with p = 1, else ``None``."""
    if type(phi) is not np.ndarray:
        if not isinstance(phi, (list, tuple)):
            return None
        try:
            phi = np.asarray(phi)
        except (TypeError, ValueError):
            return None
    if phi.dtype is not _F64:
        if phi.dtype.kind not in "biuf":
            return None
        phi = phi.astype(np.float64)
    shape = phi.shape
    if shape == (n,):
        pv = phi
    elif shape == (1, n):
        pv = phi[0]
    else:
        return None
    if type(y) is float:
        return pv, y
    if isinstance(y, float):  # numpy float64
        return pv, float(y)
    if type(y) is np.ndarray:
        if y.dtype is _F64 and y.ndim <= 1 and y.size == 1:
            return pv, y.item()
        return None
    if isinstance(y, int) and -(2**1000) < y < 2**1000:
        return pv, float(y)
    return None


class OnlineSingle:
    """The fast p = 1 update of one trajectory (see the module docstring).

    ``bounds`` is ``(1/ell, tau, Theta, gamma_n tau, tau + sqrt(n) Theta)`` while the certificate
    holds, ``None`` while steps go to the checked update.
    """

    __slots__ = (
        "n",
        "shape",
        "sdot",
        "rpool",
        "root_n",
        "gn",
        "chol",
        "buffers",
        "S_a",
        "A",
        "seen",
        "bounds",
        "count",
        "amp",
        "trace_up",
        "wait",
        "backoff",
        "done",
        "handed_over",
    )

    def __init__(self, n: int):
        self.n = n
        self.shape = (n,)
        self.sdot = _inner(n)
        self.rpool = np.empty(RESEED)  # residuals: slot ``count`` of this, a new one at every re-seed
        self.root_n = math.sqrt(n) * (1.0 + U)
        self.gn = _gamma(n)
        self.chol = cholesky_margin(n)
        w = np.empty(n + 1)  # [P phi^T; phi theta], then [u; -e h / b]
        O = np.empty((n + 1, n))  # the correction
        S = np.ones((n + 1, n))  # row scaling: a on the P rows, 1 on the theta row
        bt0 = np.zeros(())  # b / d as a 0-d array: numpy multiplies by it faster than by a float
        self.buffers = (w, w.reshape(n + 1, 1), w[:n].reshape(1, n), O, S, bt0)
        self.S_a = 1.0
        self.A = np.empty((n + 1, n))  # [P; theta^T], set by seed() before the first step
        self.seen: Any = None
        self.bounds: tuple[float, float, float, float, float] | None = None
        self.count = 0  # steps since the last exact re-seed
        self.amp = 1.0  # product of the a's since tau was last computed from P's diagonal
        self.trace_up = 1.0 + 2.0 * n * U
        self.wait = 0  # steps before the next re-seed attempt while not certified
        self.backoff = 1
        self.done = 0  # steps certified and committed here before the current re-seed
        self.handed_over = 0  # steps computed here but not certified: run by the checked update

    @property
    def steps(self) -> int:
        """Steps certified and committed here."""
        return self.done + self.count

    def __reduce__(self) -> tuple[Any, ...]:
        # copies and pickles start afresh: the bounds are re-seeded from the estimator's state
        return (OnlineSingle, (self.n,))

    # -- bounds ----------------------------------------------------------------------------
    def seed(self, state: dict[str, Any]) -> None:
        n = self.n
        A = np.empty((n + 1, n))
        A[:n] = state["P"]
        A[n] = state["theta"]
        self.A = A
        self.seen = state
        self.wait = 0
        self.backoff = 1
        self.reseed()

    def reseed(self) -> None:
        """Exact bounds from the current state (``eigvalsh``, trace, ``max |theta|``)."""
        n = self.n
        A = self.A
        self.done += self.count
        self.count = 0
        self.rpool = np.empty(RESEED)
        self.amp = 1.0
        with np.errstate(all="ignore"):
            try:
                lmin = float(np.linalg.eigvalsh(A[:n])[0])
            except np.linalg.LinAlgError:
                lmin = math.nan
            tau = float(np.trace(A[:n])) * (1.0 + 2.0 * n * U)
            ell = lmin - 8.0 * n * n * U * tau  # eigvalsh: exact for P + E, ||E|| <= p(n) u ||P||
            Theta = float(np.max(np.abs(A[n]))) * (1.0 + U)
        if ell >= FLOOR and ell >= self.chol * tau and tau < BIG and Theta < BIG:
            self.bounds = (1.0 / ell, tau, Theta, self.gn * tau, tau + self.root_n * Theta)
        else:
            self.bounds = None

    # -- one step --------------------------------------------------------------------------
    def step(
        self, state: State, k: int, phi: Any, y: Any, coefficients: Coefficients, checked: Checked | None = None
    ) -> tuple[State, dict[str, Any]] | None:
        """Run the k-th update from ``state``: the new state and the step's extras, or ``None`` to
        hand the step to the checked update (``checked`` is not used for one trajectory)."""
        if type(phi) is np.ndarray and phi.dtype is _F64 and phi.shape == self.shape and type(y) in _FLOATS:
            pv, yf = phi, float(y)
        else:
            m = _single_measurement(phi, y, self.n)
            if m is None:
                return None
            pv, yf = m
        pl = pv.tolist()
        nphi = _hypot(*pl)
        if not (nphi < BIG and -BIG < yf < BIG):  # NaN or infinity in phi or y: the checked update decides
            return None
        st = state
        if st is not self.seen or self.bounds is None:
            if self.wait > 0:  # not certifiable lately: hand over without trying
                self.wait -= 1
                return None
            self.seed(st)
            if self.bounds is None:
                self.wait = self.backoff
                self.backoff = min(2 * self.backoff, RESEED)
                return None
            self.backoff = 1
        A = self.A
        w, w_col, u_row, O, S, bt0 = self.buffers
        inv_ell, tau, Theta, gtau, dot_bound = self.bounds
        if not dot_bound * nphi < BIG:  # an entry of A phi could overflow: the checked update decides
            return None
        A.dot(pv, out=w)  # the method: np.dot's dispatcher costs more than this product
        wl = w.tolist()
        e = yf - wl.pop()
        i = self.count
        r = self.rpool[i : i + 1]  # this step's residual: a slot handed out once, never written again
        r[0] = e
        coef, beta_extra, law_state = coefficients(st, k, r)
        if coef is None:
            return None
        a, b, c, g, h, kappa, _, _ = coef
        s = self.sdot(pl, wl)
        d = c + g * s
        if not d > 0.0:  # (a, b, kappa > 0 hold: _crf_coef and _vrf_coef return None otherwise)
            return None
        bt = b / d
        wn = -e * h / b
        nu = _hypot(*wl)
        # the certificate (module docstring); inf and NaN fail every comparison below
        corr = bt * nu * nu
        at = a * tau
        dn = gtau * nphi + ETA  # ||delta||: the rounding of P phi^T
        r1 = nphi + dn * inv_ell  # bounds ||P^{-1} u~||
        mu = kappa - 2.0 * (_C8 * (kappa + abs(s)) + nphi * nu * self.gn + dn * r1 + ETA)
        if not (mu > 0.0 and nu < _ROOT_BIG and abs(wn) * nu < BIG and at + corr < BIG):  # no overflow below
            self.hand_over()
            return None
        ell1 = a * _C32 / (inv_ell + r1 * r1 * _C16 / mu) - _G3X2 * (at + corr) - ETA
        tau1 = (at * _UP4 - corr * _DOWN8) * _UP8
        Theta1 = (Theta + abs(wn) * nu * bt * _UP4) * _UP4
        if not (ell1 >= FLOOR and ell1 >= self.chol * tau1 and tau1 < BIG and Theta1 < BIG):
            self.hand_over()
            return None
        # the certified step
        w[-1] = wn
        if a != self.S_a:
            S[:-1] = a
            self.S_a = a
        bt0[()] = bt
        w_col.dot(u_row, out=O)  # O_ij = w_i u_j: one rounded product each, so P stays symmetric
        H = downdate(A, S, O, bt0)
        new = {"theta": H[-1], "P": H[:-1]}
        if law_state is not NO_LAW:
            new["law"] = law_state
        self.A = H
        self.seen = new
        amp = self.amp * a
        if amp > _AMP:  # tau's recursion amplifies its own rounding by a each step: recompute it
            tau1 = sum(H.ravel()[:: self.n + 1].tolist()) * self.trace_up  # P_{k+1} is positive definite
            amp = 1.0
        self.amp = amp
        self.bounds = (1.0 / ell1, tau1, Theta1, self.gn * tau1, tau1 + self.root_n * Theta1)
        self.count = i + 1
        if i + 1 >= RESEED:
            self.reseed()
        if beta_extra is None:
            return new, {"residual": r}
        return new, {"residual": r, "beta": beta_extra}

    def hand_over(self) -> None:
        """A step the certificate does not cover: the checked update runs it (and re-seeds next)."""
        self.handed_over += 1


class OnlineBatch:
    """The fast p = 1 update of a batch of ``B`` trajectories, certified entry by entry.

    The state is held as ``H`` of shape ``(n+1, n, B)`` (rows ``P`` then ``theta``, batch last);
    ``bounds`` is ``(ell, tau, Theta, valid)``, arrays of shape ``(B,)``.
    """

    def __init__(self, n: int, B: int):
        self.n, self.B = n, B
        self.gn = _gamma(n)
        self.gn2 = _gamma(n + 2)
        self.chol = cholesky_margin(n)
        self.trace_up = 1.0 + 2.0 * n * U
        self.w = np.empty((n + 1, B))
        self.O = np.empty((n + 1, n, B))
        self.S = np.ones((n + 1, 1, B))  # a on the P rows, 1 on the theta row
        self.S_src: Any = None
        self.H: np.ndarray | None = None
        self.seen: Any = None
        z = np.zeros(B)
        self.bounds: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray] = (z, z, z, np.zeros(B, dtype=bool))
        self.count = 0
        self.wait = 0  # steps before re-seeding entries that were not certified
        self.backoff = 1
        self.hold = 0  # steps handed to the checked update without trying, after most were not certified
        self.hold_backoff = 1
        self.steps = 0  # batch steps committed here
        self.checked = 0  # trajectory-steps among them not certified: computed and tested as checked
        self.handed_over = 0  # batch steps handed to the checked update

    def __reduce__(self) -> tuple[Any, ...]:
        return (OnlineBatch, (self.n, self.B))

    def seed(self, state: dict[str, Any]) -> None:
        n, B = self.n, self.B
        H = np.empty((n + 1, n, B))
        H[:n] = np.moveaxis(np.asarray(state["P"]), 0, -1)
        H[n] = np.asarray(state["theta"]).T
        self.H = H
        self.seen = state
        self.wait = 0
        self.reseed(None)

    def reseed(self, idx: np.ndarray | None) -> None:
        """Exact bounds for the trajectories ``idx`` (all when ``None``)."""
        n = self.n
        H = self.H
        assert H is not None
        if idx is None:
            self.count = 0
            P = H[:n].transpose(2, 0, 1)
            theta = H[n]
        else:
            P = H[:n][:, :, idx].transpose(2, 0, 1)
            theta = H[n][:, idx]
        with np.errstate(all="ignore"):
            try:
                lmin = np.linalg.eigvalsh(P)[:, 0]
            except np.linalg.LinAlgError:
                lmin = np.full(P.shape[0], np.nan)
            tau = np.trace(P, axis1=1, axis2=2) * (1.0 + 2.0 * n * U)
            ell = lmin - 8.0 * n * n * U * tau
            Theta = np.max(np.abs(theta), axis=0) * (1.0 + U)
            valid = (ell >= FLOOR) & (ell >= self.chol * tau) & (tau < BIG) & (Theta < BIG)
        if idx is None:
            self.bounds = (ell, tau, Theta, valid)
        else:
            for full, part in zip(self.bounds, (ell, tau, Theta, valid)):
                full[idx] = part

    def step(
        self, state: State, k: int, phi: Any, y: Any, coefficients: Coefficients, checked: Checked | None = None
    ) -> tuple[State, dict[str, Any]] | None:
        """Run the k-th update of the batch from ``state``: the new state and the step's extras, or
        ``None`` to hand the step to the checked update."""
        n, B = self.n, self.B
        if not (type(phi) is np.ndarray and type(y) is np.ndarray):
            return None
        if phi.dtype is not _F64 or y.dtype is not _F64 or phi.shape != (B, 1, n) or y.shape != (B, 1):
            return None
        st = state
        if st is not self.seen:
            if self.hold > 0:  # most entries not certifiable lately: hand over without trying
                self.hold -= 1
                return None
            self.seed(st)
        H = self.H
        assert H is not None
        with np.errstate(all="ignore"):
            phiT = np.ascontiguousarray(phi[:, 0, :].T)  # (n, B)
            w = np.einsum("ijb,jb->ib", H, phiT, out=self.w)  # [P phi^T; phi theta] per trajectory
            u = w[:n]
            e = y[:, 0] - w[n]
            if not np.isfinite(e.sum()):  # NaN or infinity in phi or y (or overflow): checked update
                return None
            r = e.reshape(B, 1)  # this step's residuals (a fresh array)
            coef, beta_extra, law_state = coefficients(st, k, r)
            if coef is None:
                return None
            a, b, c, g, h, kappa, _, _ = coef
            s = np.einsum("ib,ib->b", phiT, u)
            d = g * s
            d += c
            if not (d.min() > 0.0 and np.min(b) > 0.0):
                return None
            bt = b / d
            wn = e * h
            wn /= b
            np.negative(wn, out=wn)
            # norms, rounded outwards (sums of squares: relative gamma_{n+2}, absolute ETA)
            gn2 = self.gn2
            nphi = np.sqrt(np.einsum("ib,ib->b", phiT, phiT) * ((1.0 + gn2) * _UP4) + ETA)
            nu2 = np.einsum("ib,ib->b", u, u)
            nu_sq = nu2 * ((1.0 + gn2) * _UP4) + ETA
            nu = np.sqrt(nu_sq)
            # the certificate, entry by entry (module docstring); garbage where not valid, masked
            ell, tau, Theta, valid = self.bounds
            corr = bt * nu_sq
            at = a * tau
            dn = (self.gn * tau) * nphi
            dn += ETA
            inv_ell = 1.0 / ell
            r1 = dn * inv_ell
            r1 += nphi
            err = np.abs(s)
            err += kappa
            err *= _C8
            err += (nphi * nu) * self.gn
            err += dn * r1
            err += ETA
            mu = err
            mu *= -2.0
            mu += kappa
            m1 = r1 * r1
            m1 *= _C16
            m1 /= mu
            m1 += inv_ell
            np.divide(_C32, m1, out=m1)
            ell1 = a * m1
            ell1 -= (at + corr) * _G3X2
            ell1 -= ETA
            awn = np.abs(wn) * nu  # bounds |w_n u_j|, the theta row's products
            Theta1 = awn * bt
            Theta1 *= _UP4
            Theta1 += Theta
            Theta1 *= _UP4
            # the candidate state
            w[n] = wn
            O = np.multiply(w[:, None, :], u[None, :, :], out=self.O)  # O_ijb = w_ib u_jb: symmetric
            if a is not self.S_src:
                self.S[:n] = np.reshape(a, (1, 1, -1)) if np.ndim(a) else a
                self.S_src = a
            H1 = downdate(H, self.S, O, bt)
            # tau from the new diagonal (an upper bound of the trace where P_{k+1} is certified)
            tau1 = np.einsum("iib->b", H1[:n])
            tau1 *= self.trace_up
            ok = valid & (mu > 0.0)
            ok &= ell1 >= np.maximum(self.chol * tau1, FLOOR)
            ok &= (at + corr) < BIG
            ok &= nu_sq < BIG
            ok &= awn < BIG
            ok &= Theta1 < BIG
            all_ok = bool(ok.all())
            if not all_ok:
                # the entries not certified: the checked update's arithmetic and tests, on them alone
                idx = np.flatnonzero(~ok)
                if 2 * idx.size > B:  # the checked update, for this step and (backing off) the next
                    self.handed_over += 1
                    self.hold = self.hold_backoff
                    self.hold_backoff = min(2 * self.hold_backoff, RESEED)
                    return None
                sub = None if checked is None else checked(idx, st["theta"][idx], st["P"][idx], phi[idx], y[idx], coef)
                if sub is None:  # an entry diverged: the checked update raises its error for the whole batch
                    self.handed_over += 1
                    return None
                H1[:n][:, :, idx] = sub["P"].transpose(1, 2, 0)
                H1[n][:, idx] = sub["theta"].T
                r[idx] = sub["residual"]
        new = {"theta": H1[n].T, "P": H1[:n].transpose(2, 0, 1)}
        if law_state is not NO_LAW:
            new["law"] = law_state
        self.H = H1
        self.seen = new
        self.bounds = (ell1, tau1, Theta1, ok)
        self.steps += 1
        self.count += 1
        self.hold_backoff = 1
        if not all_ok:
            self.checked += idx.size
        if self.count >= RESEED:
            self.reseed(None)
        elif not all_ok:
            if self.wait > 0:
                self.wait -= 1
            else:
                self.reseed(idx)
                if ok[idx].all():
                    self.backoff = 1
                else:
                    self.wait = self.backoff
                    self.backoff = min(2 * self.backoff, RESEED)
        if beta_extra is None:
            return new, {"residual": r}
        return new, {"residual": r, "beta": beta_extra}

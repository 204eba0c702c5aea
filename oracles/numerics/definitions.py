"""Definition oracles: the minimiser and minimum value of each cost the thesis defines.

Every function here builds the cost's quadratic form from its defining sums -- each ``J_k``
afresh from the data, with its weights (``lam^(k-i)``, ``rho_i / rho_k``) computed directly,
never from a previous ``J_{k-1}`` -- and solves the normal equations in a backend.  No recursion
of an estimator is used, so a recursion is checked against its cost, not against itself.
(Matrix forgetting is the exception the thesis builds in: its ``R_k`` (6.14) and ``alpha_k``
(6.15)-(6.16) are *defined* through ``A_{i-1}`` and the minimisers ``theta_i`` of the earlier
costs; those are taken from this module's own earlier minima, still never from (6.17)-(6.22).)

Conventions
-----------
Each cost is stored as ``J_k(theta) = theta^T A theta - 2 b^T theta + c`` (factors such as the
``1/2`` of (2.11) included in ``A, b, c``), so the minimiser is ``A^{-1} b`` and the minimum value
``c - b^T A^{-1} b`` (Lemma 9 (6.39)-(6.41) with the sign of its ``b`` flipped).  Indices follow
the equation implemented:

=====================  ==============  ===============================  =========================
function               equations       data in ``J_k``                   minimiser returned
=====================  ==============  ===============================  =========================
:func:`rls`            (2.11)-(2.13)   ``(phi_i, y_i)``, i = 0..k        ``theta_{k+1}``, k = 0..K-1
:func:`crf_ch3`        (3.1)-(3.2)     ``phi(i), y(i)``, i = 1..k        ``theta_k``, k = 0..K
:func:`crf`            (4.1)           i = 0..k                          ``theta_{k+1}``, k = 0..K-1
:func:`vrf`            (4.4)-(4.10)    i = 0..k                          ``theta_{k+1}``, k = 0..K-1
:func:`crf_corollary1` (6.10)          i = 0..k                          ``theta_{k+1}``, k = 0..K-1
:func:`matrix_forgetting` (6.1)-(6.7),  i = 0..k                          ``theta_{k+1}``, k = 0..K-1
                       (6.14)-(6.16)
:func:`sgd_costs`      (8.13)          i = k-l_k..k                      minimum-norm minimiser
=====================  ==============  ===============================  =========================

``phis[j]`` is always the ``j``-th measurement given: ``phi_j`` in chapter-4 indexing, ``phi(j+1)``
in chapter 3's.

Readings of the printed costs
-----------------------------
(4.1) and (4.5) print ``||e_k||^2`` inside ``sum_i`` with ``e_k = y_k - phi_k theta``: the summand
does not depend on ``i``.  The default ``reading="corrected"`` uses ``||e_i||^2 = ||y_i -
phi_i theta||^2``, the cost Proposition 1 and Theorem 3 are about.  ``reading="printed"``
implements the formula as printed, ``(sum_i w_i) ||y_k - phi_k theta||^2 + reg``: a well-defined,
strictly convex cost (so a claim about it can be checked and refuted), but one that forgets every
measurement except the last.

(6.10) (Corollary 1) prints the regularisation weight ``lam^k`` with ``i`` running from 0, whereas
(4.1) has ``lam^(k+1)``; :func:`crf_corollary1` implements (6.10) as printed.

(8.13) prints weights ``W_{k,i}`` for ``1 <= i <= l_k`` but sums from ``i = 0``; ``W_{k,0}`` is
taken as given like the others (``I_p`` by default).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from estimators.errors import InputError, ShapeError, SingularMatrixError
from oracles.numerics.backends import Backend, ExactBackend, is_native, resolve
from oracles.numerics.reference._base import StepParam, as_entries, positive, spd, to_matrix, to_scalar, to_vector

__all__ = [
    "Minimum",
    "Minimisers",
    "quadratic",
    "rls",
    "crf_ch3",
    "crf",
    "vrf",
    "crf_corollary1",
    "matrix_forgetting",
    "sgd_costs",
    "READINGS",
]

READINGS = ("corrected", "printed")


@dataclass(frozen=True)
class Minimum:
    """Minimiser and minimum value of one cost ``J_k(theta) = theta^T A theta - 2 b^T theta + c``.

    Attributes
    ----------
    k : int
        Index of the cost (the equation's own index).
    theta : backend matrix ``(n, 1)``
        The minimiser (for :func:`sgd_costs`, the minimum-norm one).
    value : backend number
        The minimum value ``J_k(theta)``.
    A, b, c : backend matrix, matrix, number
        The quadratic form.
    extras : dict
        Per-cost quantities (``"R"``, ``"alpha"``, ``"S"``, ``"Pi"``, ``"rank_R"``, ``"rank"``, ...).
    """

    k: int
    theta: Any
    value: Any
    A: Any
    b: Any
    c: Any
    extras: dict = field(default_factory=dict)


class Minimisers:
    """The minima of a sequence of costs ``J_k`` with float views.

    Attributes
    ----------
    backend : Backend
    equation : str
        The equations implemented.
    minima : list of Minimum
    theta : list of tuple
        The minimisers as tuples of backend numbers.
    value : list
        The minimum values (backend numbers).
    theta_float : ndarray ``(len, n)``; value_float : ndarray ``(len,)``
    """

    def __init__(
        self, backend: Backend, equation: str, minima: list[Minimum], cost: Callable[[int, Any], Any] | None = None
    ):
        self.backend, self.equation, self.minima = backend, equation, minima
        self._cost = cost

    def __len__(self) -> int:
        return len(self.minima)

    def __getitem__(self, i: int) -> Minimum:
        return self.minima[i]

    @property
    def theta(self) -> list[tuple]:
        return [self.backend.vector(m.theta) for m in self.minima]

    @property
    def value(self) -> list[Any]:
        return [m.value for m in self.minima]

    @property
    def theta_float(self) -> np.ndarray:
        return np.array([self.backend.to_numpy(m.theta)[:, 0] for m in self.minima])

    @property
    def value_float(self) -> np.ndarray:
        return np.array([self.backend.to_float(m.value) for m in self.minima])

    def cost(self, j: int, theta: Any) -> Any:
        """``J`` of the ``j``-th minimum evaluated at ``theta`` directly from its defining sum.

        An independent evaluation (residuals and regulariser, not the quadratic form), for checking
        the minimum value and that the minimiser minimises.
        """
        if self._cost is None:
            raise NotImplementedError
        b = self.backend
        with b.scope():
            th = theta if is_native(theta) else to_vector(b, theta, "theta")
            return self._cost(j, th)

    def __repr__(self) -> str:
        return f"Minimisers({self.equation}, {len(self.minima)} costs, backend={self.backend!r})"


def quadratic(A: Any, b: Any, c: Any, *, backend: str | Backend = "exact", digits: int | None = 50) -> tuple:
    """Lemma 9 (6.39)-(6.41): ``f(x) = x^T A x + 2 b^T x + c`` (``A`` positive definite).

    Returns ``(x_opt, f(x_opt)) = (-A^{-1} b, c - b^T A^{-1} b)`` as backend values.
    """
    bk = resolve(backend, digits)
    with bk.scope():
        Am = spd(bk, to_matrix(bk, A, "A"), "A")
        bm = to_vector(bk, b, "b", bk.shape(Am)[0])
        cm = to_scalar(bk, c, "c")
        x = bk.solve(Am, bm)
        return bk.scale(-1, x), cm - bk.entry(bk.mul(bk.T(bm), x), 0, 0)


# -- data -------------------------------------------------------------------------------------
def _data(b: Backend, phis: Any, ys: Any, n: int) -> list[tuple[Any, Any]]:
    P = as_entries(phis, "phis")
    Y = as_entries(ys, "ys")
    if P.ndim == 2:
        P = P[:, None, :]
    if Y.ndim == 1:
        Y = Y[:, None]
    if P.ndim != 3 or P.shape[2] != n:
        raise ShapeError("phis", f"regressors of shape (K, p, {n}) or (K, {n})", f"shape {P.shape}")
    if Y.shape != P.shape[:2]:
        raise ShapeError("ys", f"measurements of shape {P.shape[:2]} matching phis", f"shape {Y.shape}")
    return [
        (to_matrix(b, P[j], "phis"), b.column([to_scalar(b, Y[j, i], "ys") for i in range(Y.shape[1])]))
        for j in range(P.shape[0])
    ]


def _prior(b: Backend, theta0: Any, P0: Any) -> tuple[Any, Any, Any]:
    th0 = to_vector(b, theta0, "theta0")
    n = b.shape(th0)[0]
    P = spd(b, to_matrix(b, P0, "P0", (n, n)), "P0")
    return th0, P, b.inv(P)


def _dot(b: Backend, u: Any, v: Any) -> Any:
    return b.entry(b.mul(b.T(u), v), 0, 0)


def _minimum(b: Backend, k: int, A: Any, bv: Any, c: Any, extras: dict | None = None) -> Minimum:
    theta = b.solve(A, bv)
    return Minimum(k, theta, c - _dot(b, bv, theta), A, bv, c, extras or {})


def _check_reading(reading: str) -> None:
    if reading not in READINGS:
        raise InputError("reading", f"one of {READINGS}", repr(reading))


def _weighted(
    b: Backend,
    theta0: Any,
    P0i: Any,
    data: list[tuple[Any, Any]],
    k: int,
    w: Callable[[int], Any],
    w_reg: Any,
    reading: str,
) -> tuple[Any, Any, Any]:
    """``A, b, c`` of ``sum_{i=0}^k w(i) ||y_j - phi_j theta||^2 + w_reg (theta - theta0)^T P0^{-1} (...)``.

    ``j = i`` (corrected reading) or ``j = k`` (printed reading).
    """
    A = b.scale(w_reg, P0i)
    P0t = b.mul(P0i, theta0)
    bv = b.scale(w_reg, P0t)
    c = w_reg * _dot(b, theta0, P0t)
    for i in range(k + 1):
        phi, y = data[i if reading == "corrected" else k]
        wi = w(i)
        A = b.add(A, b.scale(wi, b.mul(b.T(phi), phi)))
        bv = b.add(bv, b.scale(wi, b.mul(b.T(phi), y)))
        c = c + wi * _dot(b, y, y)
    return A, bv, c


def _sq_cost(
    b: Backend,
    data: list[tuple[Any, Any]],
    theta0: Any,
    P0i: Any,
    k: int,
    w: Callable[[int], Any],
    w_reg: Any,
    reading: str,
    theta: Any,
) -> Any:
    d = b.sub(theta, theta0)
    J = w_reg * _dot(b, d, b.mul(P0i, d))
    for i in range(k + 1):
        phi, y = data[i if reading == "corrected" else k]
        r = b.sub(y, b.mul(phi, theta))
        J = J + w(i) * _dot(b, r, r)
    return J


def _lam_family(
    theta0: Any,
    P0: Any,
    phis: Any,
    ys: Any,
    backend: str | Backend,
    digits: int | None,
    equation: str,
    weights: Callable[[Backend, int], tuple[Callable[[int], Any], Any]],
    reading: str = "corrected",
) -> Minimisers:
    """Costs ``sum_{i=0}^k w_k(i) ||y_i - phi_i theta||^2 + w_reg(k) ||theta - theta_0||^2_{P_0^{-1}}``.

    ``weights(b, k) -> (w_k, w_reg(k))``, for ``k = 0..K-1``.
    """
    _check_reading(reading)
    b = resolve(backend, digits)
    with b.scope():
        th0, _, P0i = _prior(b, theta0, P0)
        data = _data(b, phis, ys, b.shape(th0)[0])
        minima = []
        for k in range(len(data)):
            w, w_reg = weights(b, k)
            A, bv, c = _weighted(b, th0, P0i, data, k, w, w_reg, reading)
            minima.append(_minimum(b, k, A, bv, c))

    def cost(k: int, theta: Any) -> Any:
        w, w_reg = weights(b, k)
        return _sq_cost(b, data, th0, P0i, k, w, w_reg, reading, theta)

    return Minimisers(b, equation, minima, cost)


def rls(
    theta0: Any, P0: Any, phis: Any, ys: Any, *, backend: str | Backend = "arb", digits: int | None = 50
) -> Minimisers:
    """(2.11)-(2.12): the RLS cost with its regulariser.

    ``J_k = 1/2 sum_{i=0}^k ||y_i - phi_i theta||^2 + 1/2 (theta - theta_0)^T P_0^{-1} (theta - theta_0)``.

    Its minimiser (2.13) is ``theta_{k+1}``; entry ``j`` of the result is ``J_j``, ``j = 0..K-1``.
    """

    def weights(b: Backend, k: int) -> tuple[Callable[[int], Any], Any]:
        half = b.num("1/2")
        return (lambda i: half), half

    return _lam_family(theta0, P0, phis, ys, backend, digits, "(2.11)-(2.13)", weights)


def crf_ch3(
    theta0: Any, P0: Any, lam: Any, phis: Any, ys: Any, *, backend: str | Backend = "arb", digits: int | None = 50
) -> Minimisers:
    """(3.1)-(3.2), the CRF cost in chapter-3 indexing.

    ``J_k = sum_{i=1}^k lam^{k-i} ||y(i) - phi(i) theta||^2 + lam^k (theta - theta_0)^T P_0^{-1} (theta - theta_0)``.

    ``phis[j]`` is ``phi(j+1)``; entry ``k`` of the result is ``J_k`` with minimiser ``theta_k``,
    ``k = 0..K`` (``J_0`` is the regulariser alone, minimised by ``theta_0``).
    """

    def weights(b: Backend, k: int) -> tuple[Callable[[int], Any], Any]:
        L = _lam(b, lam)
        return (lambda i: L ** (k - i)), L**k

    b = resolve(backend, digits)
    with b.scope():
        th0, _, P0i = _prior(b, theta0, P0)
        data = _data(b, phis, ys, b.shape(th0)[0])
        K = len(data)
        minima = []
        for k in range(K + 1):
            w, w_reg = weights(b, k)
            A = b.scale(w_reg, P0i)
            bv = b.scale(w_reg, b.mul(P0i, th0))
            c = w_reg * _dot(b, th0, b.mul(P0i, th0))
            for i in range(1, k + 1):
                phi, y = data[i - 1]
                A = b.add(A, b.scale(w(i), b.mul(b.T(phi), phi)))
                bv = b.add(bv, b.scale(w(i), b.mul(b.T(phi), y)))
                c = c + w(i) * _dot(b, y, y)
            minima.append(_minimum(b, k, A, bv, c))

    def cost(k: int, theta: Any) -> Any:
        w, w_reg = weights(b, k)
        d = b.sub(theta, th0)
        J = w_reg * _dot(b, d, b.mul(P0i, d))
        for i in range(1, k + 1):
            phi, y = data[i - 1]
            r = b.sub(y, b.mul(phi, theta))
            J = J + w(i) * _dot(b, r, r)
        return J

    return Minimisers(b, "(3.1)-(3.2)", minima, cost)


def _lam(b: Backend, lam: Any) -> Any:
    L = to_scalar(b, lam, "lam")
    if not (b.is_positive(L) and b.less_equal(L, b.num(1))):
        from estimators.errors import ParameterRangeError

        raise ParameterRangeError("lam", "a forgetting factor in (0, 1]", b.decimal(L, 17))
    return L


def crf(
    theta0: Any,
    P0: Any,
    lam: Any,
    phis: Any,
    ys: Any,
    *,
    reading: str = "corrected",
    backend: str | Backend = "arb",
    digits: int | None = 50,
) -> Minimisers:
    """(4.1): ``J_k = sum_{i=0}^k lam^{k-i} ||e_i||^2 + lam^{k+1} (theta - theta_0)^T P_0^{-1} (theta - theta_0)``.

    Entry ``k`` is ``J_k`` with minimiser ``theta_{k+1}``, ``k = 0..K-1``.  ``reading="printed"``
    uses ``||e_k||^2`` in every summand, as printed (see the module docstring).
    """

    def weights(b: Backend, k: int) -> tuple[Callable[[int], Any], Any]:
        L = _lam(b, lam)
        return (lambda i: L ** (k - i)), L ** (k + 1)

    return _lam_family(theta0, P0, phis, ys, backend, digits, "(4.1)", weights, reading)


def crf_corollary1(
    theta0: Any, P0: Any, lam: Any, phis: Any, ys: Any, *, backend: str | Backend = "arb", digits: int | None = 50
) -> Minimisers:
    """(6.10) as printed: ``sum_{i=0}^k lam^{k-i} ||y_i - phi_i theta||^2 + lam^k (theta - theta_0)^T P_0^{-1} (...)``.

    Entry ``k`` is the cost with minimiser ``theta_{k+1}`` of (6.11).  Its regularisation weight is
    ``lam^k``, not the ``lam^(k+1)`` of (4.1); for ``lam < 1`` its minimiser is not the CRF
    recursion (6.12)-(6.13) started at ``P_0`` (it is CRF started at ``lam P_0``).
    """

    def weights(b: Backend, k: int) -> tuple[Callable[[int], Any], Any]:
        L = _lam(b, lam)
        return (lambda i: L ** (k - i)), L**k

    return _lam_family(theta0, P0, phis, ys, backend, digits, "(6.10)", weights)


def vrf(
    theta0: Any,
    P0: Any,
    beta: Any,
    phis: Any,
    ys: Any,
    *,
    reading: str = "corrected",
    backend: str | Backend = "arb",
    digits: int | None = 50,
) -> Minimisers:
    """(4.5) with (4.4), the VRF cost.

    ``J_k = sum_{i=0}^k (rho_i / rho_k) ||e_i||^2 + (1 / rho_k) (theta - theta_0)^T P_0^{-1} (theta - theta_0)``.

    ``rho_k = prod_{i=0}^k beta_i``; the weights ``rho_i / rho_k = 1 / prod_{j=i+1}^k beta_j`` and
    ``1 / rho_k`` are computed directly for each ``k``.  ``beta`` is a sequence of ``K`` rates (e.g.
    a reference run's ``"beta"`` extras).  Entry ``k`` is ``J_k`` with minimiser ``theta_{k+1}``
    (the form (4.6)-(4.9), ``P_{k+1} = A_k^{-1}`` by (4.10)).
    """
    b0 = resolve(backend, digits)
    with b0.scope():
        betas = StepParam(beta, "beta", b0, check=lambda bb, x, nm: positive(bb, x, nm, "forgetting rate"))

    def weights(b: Backend, k: int) -> tuple[Callable[[int], Any], Any]:
        bs = [betas.at(j) for j in range(k + 1)]

        def w(i: int) -> Any:
            prod = b.num(1)
            for j in range(i + 1, k + 1):
                prod = prod * bs[j]
            return 1 / prod

        rho_k = b.num(1)
        for x in bs:
            rho_k = rho_k * x
        return w, 1 / rho_k

    return _lam_family(theta0, P0, phis, ys, b0, digits, "(4.4)-(4.10)", weights, reading)


def matrix_forgetting(
    theta0: Any,
    P0: Any,
    B: Any,
    phis: Any,
    ys: Any,
    Q: Any = None,
    *,
    backend: str | Backend = "arb",
    digits: int | None = 50,
) -> Minimisers:
    """(6.1) with (6.14)-(6.16): the cost Theorem 7 says matrix-forgetting RLS minimises.

    For ``k = 0..K-1`` (entry ``k`` has minimiser ``theta_{k+1}`` (6.3)):

    * (6.2)   ``A_k = sum_{i=0}^k phi_i^T Q_i phi_i + R_k``, ``A_{-1} = P_0^{-1}``
    * (6.14)  ``R_k = sum_{i=0}^k B_i^{-T} A_{i-1} B_i^{-1} - sum_{i=1}^k A_{i-1}``
    * (6.16)  ``S_k = sum_{i=0}^k Pi_{k-1}...Pi_i B_i^{-T} A_{i-1} B_i^{-1} theta_i
      - sum_{i=1}^k Pi_{k-1}...Pi_i A_{i-1} theta_i`` (the empty product for ``i = k`` is ``I``),
      ``Pi_i = R_i R_i^+``
    * (6.15)  ``alpha_k = R_k^+ S_k``
    * (6.1)   ``J_k(theta) = sum_{i=0}^k (y_i - phi_i theta)^T Q_i (y_i - phi_i theta)
      + (theta - alpha_k)^T R_k (theta - alpha_k)``
    * (6.4)-(6.7)  ``theta_{k+1} = -A_k^{-1} b_k``, minimum value (6.5) ``c_k - b_k^T A_k^{-1} b_k``
      with ``b_k = -sum phi_i^T Q_i y_i - R_k alpha_k``, ``c_k = sum y_i^T Q_i y_i + alpha_k^T R_k alpha_k``.

    ``R_k`` may be indefinite or singular and the minimum value negative.  ``theta_i`` (``i >= 1``)
    are the minimisers of the earlier costs computed here.

    Parameters
    ----------
    B : sequence of K matrices, Schedule or callable
        ``B_k`` (nonsingular), e.g. a reference run's ``"B"`` extras.
    Q : None, matrix, sequence or callable
        ``Q_k`` positive definite (``None``: ``I_p``).

    Notes
    -----
    Extras per cost: ``"R"``, ``"alpha"``, ``"S"``, ``"Pi"``, ``"rank_R"`` (of ``R_k``),
    ``"A_positive_definite"`` (decided; Theorem 7 claims it), ``"b_thesis"`` (``b_k`` of (6.6)).
    The ``A, b, c`` of the :class:`Minimum` follow this module's convention (``b = -b_k``).
    """
    b = resolve(backend, digits)
    with b.scope():
        th0, _, P0i = _prior(b, theta0, P0)
        n = b.shape(th0)[0]
        data = _data(b, phis, ys, n)
        K = len(data)

        def nonsingular(bb: Backend, M: Any, name: str) -> None:
            if not bb.is_nonsingular(M):
                raise SingularMatrixError(name, "a nonsingular forgetting matrix", "a singular matrix")

        Bs = StepParam(B, "B", b, kind="matrix", shape=(n, n), check=nonsingular)
        Qs = None if Q is None else StepParam(Q, "Q", b, kind="matrix", shape=(None, None))
        I = b.eye(n)
        Qk = [(b.eye(b.shape(data[i][0])[0]) if Qs is None else Qs.at(i)) for i in range(K)]
        PhQPh = [b.mul(b.mul(b.T(data[i][0]), Qk[i]), data[i][0]) for i in range(K)]
        PhQy = [b.mul(b.mul(b.T(data[i][0]), Qk[i]), data[i][1]) for i in range(K)]
        yQy = [_dot(b, data[i][1], b.mul(Qk[i], data[i][1])) for i in range(K)]
        A_prev = [P0i]  # A_prev[i] = A_{i-1}
        M: list[Any] = []  # M[i] = B_i^{-T} A_{i-1} B_i^{-1}
        Pi: list[Any] = []
        thetas = [th0]  # thetas[i] = theta_i
        Rs: list[Any] = []
        alphas: list[Any] = []
        minima = []
        for k in range(K):
            Binv = b.inv(Bs.at(k))
            M.append(b.sym(b.mul(b.mul(b.T(Binv), A_prev[k]), Binv)))
            R = M[0]  # (6.14)
            for i in range(1, k + 1):
                R = b.add(R, M[i])
            for i in range(1, k + 1):
                R = b.sub(R, A_prev[i])
            Rp, rank = b.pinv(R)
            Pi.append(I if rank == n else b.mul(R, Rp))
            S = b.zeros(n, 1)  # (6.16)
            T = I  # Pi_{k-1} ... Pi_i, built from i = k down
            for i in range(k, -1, -1):
                if i < k:
                    T = b.mul(T, Pi[i])
                S = b.add(S, b.mul(T, b.mul(M[i], thetas[i])))
                if i >= 1:
                    S = b.sub(S, b.mul(T, b.mul(A_prev[i], thetas[i])))
            alpha = b.mul(Rp, S)  # (6.15)
            A = R
            bv = b.mul(R, alpha)
            c = _dot(b, alpha, bv)
            for i in range(k + 1):
                A = b.add(A, PhQPh[i])
                bv = b.add(bv, PhQy[i])
                c = c + yQy[i]
            try:
                pd = b.is_positive_definite(b.sym(A))
            except ArithmeticError:
                pd = None
            m = _minimum(
                b,
                k,
                A,
                bv,
                c,
                {
                    "R": R,
                    "alpha": alpha,
                    "S": S,
                    "Pi": Pi[-1],
                    "rank_R": rank,
                    "A_positive_definite": pd,
                    "b_thesis": b.scale(-1, bv),
                },
            )
            minima.append(m)
            Rs.append(R)
            alphas.append(alpha)
            thetas.append(m.theta)
            A_prev.append(A)

    def cost(k: int, theta: Any) -> Any:
        d = b.sub(theta, alphas[k])
        J = _dot(b, d, b.mul(Rs[k], d))
        for i in range(k + 1):
            r = b.sub(data[i][1], b.mul(data[i][0], theta))
            J = J + _dot(b, r, b.mul(Qk[i], r))
        return J

    return Minimisers(b, "(6.1), (6.14)-(6.16), (6.5)", minima, cost)


def sgd_costs(
    phis: Any, ys: Any, *, window: Any = 0, weights: Any = None, backend: str | Backend = "arb", digits: int | None = 50
) -> Minimisers:
    """(8.13), the least-squares costs of sequential-cost gradient descent.

    ``J_k(x) = 1/2 sum_{i=0}^{l_k} (y_{k-i} - phi_{k-i} x)^T W_{k,i} (y_{k-i} - phi_{k-i} x)``.

    ``window`` and ``weights`` as for :class:`oracles.numerics.reference.SGD`: ``l_k = min(window, k)``
    for an integer, or per-step integers in ``[0, k]`` (sequence or callable ``k -> l_k``);
    ``W_{k,i}`` is ``I_p`` (``None``), one matrix or number for every ``k, i``, or a callable
    ``(k, i) -> W``.  Rank-deficient ``A_k = sum phi^T W phi`` give infinitely many minimisers;
    the minimum-norm one ``A_k^+ sum phi^T W y`` is returned with the minimum value (0 exactly
    when the window is consistent, ``y = phi x*``).  The rank is decided exactly from the exact
    inputs, so Arb needs only certifiably nonsingular solves.

    Extras: ``"rank"`` (of ``A_k``), ``"hessian"`` (``sum phi^T W phi``, the Hessian of ``J_k``).
    """
    b = resolve(backend, digits)
    ex = ExactBackend()
    with b.scope():
        P = as_entries(phis, "phis")
        n = P.shape[-1]
        data = _data(b, phis, ys, n)
        data_exact = data if b.exact else _data(ex, phis, ys, n)

        def W(k: int, i: int, p: int, b: Backend = b) -> Any:
            w = weights
            if w is None:
                return b.eye(p)
            if callable(w):
                w = w(k, i)
            if is_native(w) or np.ndim(np.asarray(w, dtype=object)) == 2:
                return to_matrix(b, w, "weights", (p, p))
            return b.scale(to_scalar(b, w, "weights"), b.eye(p))

        def l_k(k: int) -> int:
            if callable(window):
                return int(window(k))
            a = np.asarray(window, dtype=object)
            return min(int(a[()]), k) if a.ndim == 0 else int(a[k])

        minima = []
        half = b.num("1/2")
        for k in range(len(data)):
            lk = l_k(k)
            if not 0 <= lk <= k:
                raise InputError("window", f"l_k in [0, k] = [0, {k}]", repr(lk))
            H = b.zeros(n, n)
            g = b.zeros(n, 1)
            c = b.num(0)
            for i in range(lk + 1):
                phi, y = data[k - i]
                Wi = W(k, i, b.shape(phi)[0])
                PhW = b.mul(b.T(phi), Wi)
                H, g, c = b.add(H, b.mul(PhW, phi)), b.add(g, b.mul(PhW, y)), c + _dot(b, y, b.mul(Wi, y))
            pivots = None
            if not b.exact:  # the rank, decided exactly from the exact inputs
                He = ex.zeros(n, n)
                for i in range(lk + 1):
                    phe = data_exact[k - i][0]
                    He = ex.add(He, ex.mul(ex.mul(ex.T(phe), W(k, i, ex.shape(phe)[0], ex)), phe))
                pivots = ex.rank_factor(He)[0]
            Hp, rank = b.pinv(H, pivots)
            x = b.mul(Hp, g)
            A, bv, cc = b.scale(half, H), b.scale(half, g), half * c
            minima.append(Minimum(k, x, cc - _dot(b, bv, x), A, bv, cc, {"rank": rank, "hessian": H}))

    def cost(k: int, x: Any) -> Any:
        lk = l_k(k)
        J = b.num(0)
        for i in range(lk + 1):
            phi, y = data[k - i]
            r = b.sub(y, b.mul(phi, x))
            J = J + _dot(b, r, b.mul(W(k, i, b.shape(phi)[0]), r))
        return half * J

    return Minimisers(b, "(8.13)", minima, cost)

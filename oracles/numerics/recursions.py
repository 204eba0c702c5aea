"""The thesis's recursions as printed, written once over a number backend.

Every function takes a :class:`~oracles.numerics.backends.Backend` ``b`` first and backend-native matrices
(``theta`` ``(n, 1)``, ``P`` ``(n, n)``, ``phi`` ``(p, n)``, ``y`` ``(p, 1)``); scalars are backend
numbers.  The reference estimators of :mod:`oracles.numerics.reference` and the claims of :mod:`theorems`
that compute the same step call the same function here, so a recursion is written once.  Where
the thesis prints one step in two algebraically equal forms, both are here, named by their
equations; where the print has a typo a claim needs, the printed form is kept and says so.

================================  ===============================================================
function                          equations
================================  ===============================================================
:func:`residual`                  ``e_k = y_k - phi_k theta_k``
:func:`gain_update`               the RLS measurement update with ``S = C + phi L phi^T``
:func:`rls_covariance`            (2.15)/(2.18), ``I_n`` printed read as ``I_p``
:func:`crf_a_priori`              (3.3)-(3.4): a-priori gain ``P phi^T S^{-1}``, ``S = lam I + phi P phi^T``
:func:`crf_proposition1`          (4.2)-(4.3) as printed: ``P_{k+1}`` first, then ``P_{k+1} phi^T e``
:func:`vrf_theorem3`              (4.11)-(4.13) as printed: ``L = beta P``, ``P_{k+1}``, ``P_{k+1} phi^T e``
:func:`vrf_a_priori`              (4.11)-(4.13) with the gain ``L phi^T S^{-1}`` (equal in exact arithmetic)
:func:`gain_term`                 (3.31) ``P phi^T [eps I + phi P phi^T]^{-1} phi P``
:func:`mrls_covariance`           (3.18)
:func:`mrls_step`                 (3.17)-(3.18)
:func:`efra_step`                 (3.9)-(3.10), the outer product or the printed scalar reading
:func:`prop2_quadratic`           (6.2), (6.6), (6.7): ``A_k, b_k, c_k`` of the cost (6.1)
:func:`lemma9_minimum`            (6.40)-(6.41): ``x_opt = -A^{-1} b``, ``f(x_opt) = c - b^T A^{-1} b``
:func:`prop3_step`                (6.8)-(6.9): ``A_k`` and ``theta_{k+1}`` from ``A_{k-1}``, ``theta_k``
:func:`theorem7_regularisation`   (6.20)-(6.22): ``M_k``, ``R_k``, ``Pi_k``, ``gamma_k``, ``alpha_k``
:func:`theorem7_step`             (6.17)-(6.22): one update of matrix-forgetting RLS (Theorem 7)
:func:`corollary2_step`           (6.19), (6.23)-(6.24): the update without the ``Pi_k`` term
:func:`direction_matrix`          (6.28)-(6.32) given an orthonormal eigenbasis ``U_k`` of ``P_k``
:func:`ls_window`                 (8.13): ``A_k = sum phi^T W phi``, ``g_k = sum phi^T W y``, ``sum y^T W y``
:func:`gradient_step`             (8.5) ``x_{k+1} = x_k - mu_k grad J_k(x_k)``, ``grad J_k(x) = A_k x - g_k``
:func:`error_map`                 ``I_n - mu_k A_k``, the map of ``x_k - x*`` when ``g_k = A_k x*``
================================  ===============================================================

(6.12)-(6.13) (Corollary 1) print the same formulas as (4.2)-(4.3): :func:`crf_proposition1`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Literal

from oracles.numerics.backends import Backend, is_native

__all__ = [
    "residual",
    "gain_update",
    "rls_covariance",
    "crf_a_priori",
    "crf_proposition1",
    "vrf_theorem3",
    "vrf_a_priori",
    "gain_term",
    "mrls_covariance",
    "mrls_step",
    "efra_step",
    "prop2_quadratic",
    "lemma9_minimum",
    "prop3_step",
    "Theorem7Step",
    "theorem7_regularisation",
    "theorem7_step",
    "corollary2_step",
    "direction_matrix",
    "ls_window",
    "gradient_step",
    "error_map",
]


def residual(b: Backend, phi: Any, y: Any, theta: Any) -> Any:
    """A-priori residual ``e_k = y_k - phi_k theta_k`` as a ``(p, 1)`` matrix."""
    return b.sub(y, b.mul(phi, theta))


def gain_update(b: Backend, L: Any, phi: Any, e: Any, C: Any) -> tuple[Any, Any]:
    """The RLS measurement update: ``(L phi^T S^{-1} e, L - L phi^T S^{-1} phi L)``, ``S = C + phi L phi^T``.

    ``C`` is a backend scalar (times ``I_p``) or a ``(p, p)`` matrix.  For p = 1 the correction is
    the outer product of ``L phi^T`` with itself over the scalar ``S`` (exactly symmetric); for
    p >= 2 the result is replaced by its symmetric part (exact in rationals, an enclosure for balls).
    """
    phiT = b.T(phi)
    G = b.mul(L, phiT)  # (n, p)
    S = b.mul(phi, G)  # (p, p)
    p = b.shape(phi)[0]
    if p == 1:
        c = b.entry(C, 0, 0) if is_native(C) else C
        s = b.entry(S, 0, 0) + c
        inv_s = b.div(1, s)
        dtheta = b.smul(b.entry(e, 0, 0) * inv_s, G)
        Pn = b.sub(L, b.smul(inv_s, b.mul(G, b.T(G))))
        return dtheta, Pn
    if is_native(C):
        S = b.add(S, C)
    else:
        S = b.add(S, b.scale(C, b.eye(p)))
    X = b.solve(b.sym(S), b.T(G))  # S^{-1} phi L   (p, n)
    Se = b.solve(b.sym(S), e)
    dtheta = b.mul(G, Se)
    Pn = b.sym(b.sub(L, b.mul(G, X)))
    return dtheta, Pn


def rls_covariance(b: Backend, P: Any, phi: Any) -> Any:
    """(2.15)/(2.18) with ``I_p`` (the print has ``I_n``): ``P - P phi^T (I_p + phi P phi^T)^{-1} phi P``."""
    p = b.shape(phi)[0]
    PpT = b.mul(P, b.T(phi))
    return b.sub(P, b.mul(PpT, b.solve(b.add(b.eye(p), b.mul(phi, PpT)), b.T(PpT))))


def crf_a_priori(b: Backend, theta: Any, P: Any, phi: Any, y: Any, *, lam: Any) -> tuple[Any, Any, Any]:
    """(3.3)-(3.4): ``theta_{k+1} = theta_k + P_k phi^T S^{-1} e_k``, ``P_{k+1} = (P_k - P_k phi^T S^{-1}
    phi P_k) / lam`` with ``S = lam I_p + phi P_k phi^T``.  Returns ``(theta_{k+1}, P_{k+1}, e_k)``."""
    e = residual(b, phi, y, theta)
    dtheta, Pn = gain_update(b, P, phi, e, lam)
    return b.add(theta, dtheta), b.smul(b.div(b.num(1), lam), Pn), e


def crf_proposition1(b: Backend, theta: Any, P: Any, phi: Any, y: Any, *, lam: Any) -> tuple[Any, Any]:
    """Proposition 1 as printed: (4.3) ``P_{k+1} = P/lam - P phi^T (lam I_p + phi P phi^T)^{-1} phi P / lam``,
    then (4.2) ``theta_{k+1} = theta_k + P_{k+1} phi^T (y_k - phi theta_k)``."""
    p = b.shape(phi)[0]
    PpT = b.mul(P, b.T(phi))
    S = b.add(b.scale(lam, b.eye(p)), b.mul(phi, PpT))
    Pn = b.smul(b.div(b.num(1), lam), b.sub(P, b.mul(PpT, b.solve(S, b.T(PpT)))))
    return b.add(theta, b.mul(b.mul(Pn, b.T(phi)), residual(b, phi, y, theta))), Pn


def vrf_theorem3(b: Backend, theta: Any, P: Any, phi: Any, y: Any, *, beta: Any) -> tuple[Any, Any]:
    """Theorem 3 as printed: (4.13) ``L_k = beta_k P_k``; (4.12) ``P_{k+1} = L - L phi^T (I_p + phi L
    phi^T)^{-1} phi L``; (4.11) ``theta_{k+1} = theta_k + P_{k+1} phi^T (y_k - phi theta_k)``."""
    p = b.shape(phi)[0]
    L = b.smul(beta, P)
    LpT = b.mul(L, b.T(phi))
    Pn = b.sub(L, b.mul(LpT, b.solve(b.add(b.eye(p), b.mul(phi, LpT)), b.T(LpT))))
    return b.add(theta, b.mul(b.mul(Pn, b.T(phi)), residual(b, phi, y, theta))), Pn


def vrf_a_priori(b: Backend, theta: Any, P: Any, phi: Any, y: Any, *, beta: Any) -> tuple[Any, Any, Any]:
    """(4.11)-(4.13) with the gain ``L_k phi^T (I_p + phi L_k phi^T)^{-1}`` applied to ``e_k`` (equal to
    :func:`vrf_theorem3` in exact arithmetic, and the form the reference uses).  Returns
    ``(theta_{k+1}, P_{k+1}, e_k)``."""
    e = residual(b, phi, y, theta)
    dtheta, Pn = gain_update(b, b.smul(beta, P), phi, e, b.num(1))
    return b.add(theta, dtheta), Pn, e


def gain_term(b: Backend, P: Any, phi: Any, eps: Any) -> Any:
    """(3.31) ``G = P phi^T [eps I_p + phi P phi^T]^{-1} phi P`` (``eps`` a backend scalar)."""
    p = b.shape(phi)[0]
    PphT = b.mul(P, b.T(phi))
    S = b.add(b.scale(eps, b.eye(p)), b.mul(phi, PphT))
    return b.mul(PphT, b.solve(S, b.T(PphT)))


def mrls_covariance(b: Backend, P: Any, phi: Any, *, eps: Any, alpha: Any, gamma: Any, beta: Any, delta: Any) -> Any:
    """(3.18) ``P_{k+1} = gamma P - alpha P phi^T [eps I + phi P phi^T]^{-1} phi P + beta I - delta P^2``."""
    n = b.shape(P)[0]
    out = b.sub(b.scale(gamma, P), b.scale(alpha, gain_term(b, P, phi, eps)))
    out = b.add(out, b.scale(beta, b.eye(n)))
    return b.sub(out, b.scale(delta, b.mul(P, P)))


def mrls_step(
    b: Backend,
    theta: Any,
    P: Any,
    phi: Any,
    y: Any,
    *,
    alpha: Any,
    gamma: Any,
    beta: Any,
    delta: Any,
    eps: Any,
    eta: Any,
) -> tuple[Any, Any, Any]:
    """(3.17) ``theta_{k+1} = theta_k + eta_k P phi^T [eps_k I + phi P phi^T]^{-1} e_k`` and (3.18).

    For p = 1 the correction is the outer product over the scalar ``S``; the new covariance is
    replaced by its symmetric part (exact in rationals, an enclosure for balls).  Returns
    ``(theta_{k+1}, P_{k+1}, e_k)``.
    """
    e = residual(b, phi, y, theta)
    G = b.mul(P, b.T(phi))  # (n, p)
    p = b.shape(phi)[0]
    S = b.add(b.scale(eps, b.eye(p)), b.mul(phi, G))
    if p == 1:
        inv_s = b.div(b.num(1), b.entry(S, 0, 0))
        theta_n = b.add(theta, b.scale(eta * inv_s * b.entry(e, 0, 0), G))
        corr = b.scale(inv_s, b.mul(G, b.T(G)))
    else:
        S = b.sym(S)
        theta_n = b.add(theta, b.scale(eta, b.mul(G, b.solve(S, e))))
        corr = b.mul(G, b.solve(S, b.T(G)))
    n = b.shape(P)[0]
    Pn = b.add(
        b.sub(b.scale(gamma, P), b.scale(alpha, corr)),
        b.sub(b.scale(beta, b.eye(n)), b.scale(delta, b.mul(P, P))),
    )
    return theta_n, b.sym(Pn), e


def efra_step(
    b: Backend,
    theta: Any,
    P: Any,
    phi: Any,
    y: Any,
    *,
    alpha: Any,
    gamma: Any,
    beta: Any,
    delta: Any,
    form: Literal["outer", "printed"] = "outer",
) -> tuple[Any, Any, Any]:
    """(3.9) ``theta_{k+1} = theta_k + alpha P phi^T (1 + phi P phi^T)^{-1} e_k`` and (3.10)
    ``P_{k+1} = (1 + gamma) P - alpha P phi^T phi P / (1 + phi P phi^T) + beta I - delta P^2`` (p = 1).

    ``form="outer"`` reads (3.10)'s ``P_k phi(k) phi(k)^T P_k`` (not conformable for n >= 2 with a row
    regressor) as the outer product ``P phi^T phi P``; ``form="printed"`` as ``||phi||^2 P^2`` (the
    only conformable literal reading of the printed order).  Returns ``(theta_{k+1}, P_{k+1}, e_k)``.
    """
    e = residual(b, phi, y, theta)
    G = b.mul(P, b.T(phi))  # P_k phi_k^T
    s = 1 + b.entry(b.mul(phi, G), 0, 0)
    c = b.div(alpha, s)
    theta_n = b.add(theta, b.scale(c * b.entry(e, 0, 0), G))
    if form == "outer":
        corr = b.mul(G, b.T(G))  # P_k phi^T phi P_k
    else:
        corr = b.smul(b.entry(b.mul(phi, b.T(phi)), 0, 0), b.mul(P, P))  # ||phi||^2 P_k^2
    n = b.shape(P)[0]
    Pn = b.add(
        b.sub(b.scale(1 + gamma, P), b.scale(c, corr)),
        b.sub(b.scale(beta, b.eye(n)), b.scale(delta, b.mul(P, P))),
    )
    return theta_n, b.sym(Pn), e


# ---- chapter 6: least squares with a regularisation, matrix forgetting -----------------------------------
def prop2_quadratic(b: Backend, phis: Any, ys: Any, Qs: Any, R: Any, alpha: Any) -> tuple[Any, Any, Any]:
    """Proposition 2: ``(A_k, b_k, c_k)`` of (6.2), (6.6), (6.7) for the cost (6.1).

    ``A_k = sum_i phi_i^T Q_i phi_i + R_k``, ``b_k = -sum_i phi_i^T Q_i y_i - R_k alpha_k``,
    ``c_k = sum_i y_i^T Q_i y_i + alpha_k^T R_k alpha_k`` (so that ``J_k(theta) = theta^T A_k theta +
    2 b_k^T theta + c_k``, the form (6.39) of Lemma 9); ``phis``, ``ys``, ``Qs`` are the data
    ``i = 0..k`` as backend matrices, ``c_k`` a backend number.
    """
    A = R
    Ra = b.mul(R, alpha)
    bv = b.scale(-1, Ra)
    c = b.entry(b.mul(b.T(alpha), Ra), 0, 0)
    for phi, y, Q in zip(phis, ys, Qs):
        QP = b.mul(Q, phi)
        A = b.add(A, b.mul(b.T(phi), QP))
        bv = b.sub(bv, b.mul(b.T(QP), y))
        c = c + b.entry(b.mul(b.T(y), b.mul(Q, y)), 0, 0)
    return A, bv, c


def lemma9_minimum(b: Backend, A: Any, bv: Any, c: Any) -> tuple[Any, Any]:
    """Lemma 9: the minimiser (6.40) ``x_opt = -A^{-1} b`` and the minimum (6.41) ``c - b^T A^{-1} b``
    of ``f(x) = x^T A x + 2 b^T x + c`` (6.39)."""
    Ainv_b = b.solve(A, bv)
    return b.scale(-1, Ainv_b), c - b.entry(b.mul(b.T(bv), Ainv_b), 0, 0)


def prop3_step(
    b: Backend,
    theta: Any,
    A_prev: Any,
    phi: Any,
    y: Any,
    Q: Any,
    R: Any,
    alpha: Any,
    R_prev: Any,
    alpha_prev: Any,
) -> tuple[Any, Any]:
    """Proposition 3 as printed: (6.8) ``A_k = A_{k-1} + phi_k^T Q_k phi_k + R_k - R_{k-1}`` and (6.9)
    ``theta_{k+1} = theta_k + A_k^{-1} phi_k^T Q_k (y_k - phi_k theta_k) + A_k^{-1} [R_k (alpha_k - theta_k)
    - R_{k-1} (alpha_{k-1} - theta_k)]``.  Returns ``(A_k, theta_{k+1})``; ``A_{-1} = R_{-1}``."""
    A = b.add(b.add(A_prev, b.mul(b.T(phi), b.mul(Q, phi))), b.sub(R, R_prev))
    rhs = b.mul(b.T(phi), b.mul(Q, residual(b, phi, y, theta)))
    rhs = b.add(rhs, b.sub(b.mul(R, b.sub(alpha, theta)), b.mul(R_prev, b.sub(alpha_prev, theta))))
    return A, b.add(theta, b.solve(A, rhs))


@dataclass(frozen=True)
class Theorem7Step:
    """The quantities of one update of Theorem 7 (backend matrices; ``rank`` an int).

    ``A_prev`` is ``A_{k-1} = P_k^{-1}``, ``M`` is ``B_k^{-T} A_{k-1} B_k^{-1}``, ``R`` is ``R_k``
    (6.21), ``Rp`` its Moore-Penrose inverse, ``Pi`` ``= R_k R_k^+``, ``gamma`` (6.20), ``alpha``
    (6.22), ``L`` (6.19), ``P`` ``= P_{k+1}`` (6.17), ``theta`` ``= theta_{k+1}`` (6.18).
    """

    A_prev: Any
    M: Any
    R: Any
    Rp: Any
    rank: int
    Pi: Any
    gamma: Any
    alpha: Any
    L: Any = None
    P: Any = None
    theta: Any = None


def theorem7_regularisation(b: Backend, theta: Any, P: Any, B: Any, R_prev: Any, alpha_prev: Any) -> Theorem7Step:
    """The regularisation of Theorem 7 at step ``k`` as its proof writes it recursively:
    (6.21) ``R_k = R_{k-1} + B_k^{-T} A_{k-1} B_k^{-1} - A_{k-1}`` (``A_{k-1} = P_k^{-1}``),
    ``Pi_k = R_k R_k^+``, (6.20) ``gamma_k = R_{k-1} alpha_{k-1} + (B_k^{-T} A_{k-1} B_k^{-1} - A_{k-1})
    theta_k`` and (6.22) ``alpha_k = R_k^+ R_{k-1} alpha_{k-1} + R_k^+ (B_k^{-T} A_{k-1} B_k^{-1} -
    A_{k-1}) theta_k = R_k^+ gamma_k``.  At ``k = 0``: ``R_{-1} = P_0^{-1}``, ``alpha_{-1} = theta_0``.
    The rank of ``R_k`` is decided by :meth:`Backend.pinv` (exact, certified or raises
    :class:`~oracles.numerics.backends.UndecidableError`)."""
    n = b.shape(P)[0]
    A_prev = b.sym(b.inv(P))
    Binv = b.inv(B)
    M = b.sym(b.mul(b.mul(b.T(Binv), A_prev), Binv))
    D = b.sub(M, A_prev)
    R = b.sym(b.add(R_prev, D))
    Rp, rank = b.pinv(R)
    Pi = b.eye(n) if rank == n else b.mul(R, Rp)
    gamma = b.add(b.mul(R_prev, alpha_prev), b.mul(D, theta))
    return Theorem7Step(A_prev, M, R, Rp, rank, Pi, gamma, b.mul(Rp, gamma))


def corollary2_step(b: Backend, theta: Any, P: Any, phi: Any, y: Any, B: Any, Q: Any) -> tuple[Any, Any]:
    """Corollary 2 as printed: (6.19) ``L_k = B_k P_k B_k^T``, (6.23) ``P_{k+1} = L_k - L_k phi_k^T
    (Q_k^{-1} + phi_k L_k phi_k^T)^{-1} phi_k L_k``, (6.24) ``theta_{k+1} = theta_k + P_{k+1} phi_k^T Q_k
    (y_k - phi_k theta_k)``.  Returns ``(theta_{k+1}, P_{k+1})``."""
    L = b.sym(b.mul(b.mul(B, P), b.T(B)))
    e = residual(b, phi, y, theta)
    _, Pn = gain_update(b, L, phi, e, b.inv(Q))
    return b.add(theta, b.mul(Pn, b.mul(b.T(phi), b.mul(Q, e)))), Pn


def theorem7_step(
    b: Backend, theta: Any, P: Any, phi: Any, y: Any, B: Any, Q: Any, R_prev: Any, alpha_prev: Any
) -> Theorem7Step:
    """Theorem 7 as printed, one update: (6.19) ``L_k = B_k P_k B_k^T``; (6.17) ``P_{k+1} = L_k - L_k
    phi_k^T (Q_k^{-1} + phi_k L_k phi_k^T)^{-1} phi_k L_k``; (6.18) ``theta_{k+1} = theta_k + P_{k+1}
    phi_k^T Q_k (y_k - phi_k theta_k) + P_{k+1} (Pi_k - I_n) gamma_k`` with (6.20)-(6.22) from
    :func:`theorem7_regularisation`.  The ``Pi_k`` term is added only when ``R_k`` is singular (it is
    zero otherwise)."""
    reg = theorem7_regularisation(b, theta, P, B, R_prev, alpha_prev)
    theta_c, Pn = corollary2_step(b, theta, P, phi, y, B, Q)
    L = b.sym(b.mul(b.mul(B, P), b.T(B)))
    n = b.shape(P)[0]
    if reg.rank < n:
        theta_c = b.add(theta_c, b.mul(Pn, b.mul(b.sub(reg.Pi, b.eye(n)), reg.gamma)))
    return Theorem7Step(
        reg.A_prev, reg.M, reg.R, reg.Rp, reg.rank, reg.Pi, reg.gamma, reg.alpha, L=L, P=Pn, theta=theta_c
    )


def direction_matrix(b: Backend, U: Any, phi: Any, eps: Any, factor: Any) -> tuple[Any, list[bool]]:
    """(6.28)-(6.30) and (6.31)-(6.32) for a *given* orthonormal ``U_k`` (eigenvectors of ``P_k`` as
    columns): ``psi_k = phi_k U_k`` (6.28), ``D(i, i) = factor`` if ``||psi_{k,i}|| > eps`` else 1
    ((6.29) with ``factor = lambda^{-1/2}`` on ``Lambdabar_k^{-1}``; (6.31) with ``factor = sqrt(beta_k)``),
    and ``B_k = U_k D U_k^T`` ((6.30), (6.32)); ``i`` runs over the ``n`` columns of ``psi_k``.
    ``||psi_{k,i}|| > eps`` is decided as ``||psi_{k,i}||^2 > eps^2`` (exact for rationals).
    Returns ``B_k`` and which columns are excited."""
    n = b.shape(U)[0]
    psi = b.mul(phi, U)
    p = b.shape(psi)[0]
    excited = []
    for i in range(n):
        s = b.num(0)
        for r in range(p):
            s = s + b.entry(psi, r, i) * b.entry(psi, r, i)
        excited.append(b.less(eps * eps, s))
    d = [factor if ex else b.num(1) for ex in excited]
    rows = [
        [sum((b.entry(U, i, t) * d[t] * b.entry(U, j, t) for t in range(n)), b.num(0)) for j in range(n)]
        for i in range(n)
    ]
    return b.matrix(rows), excited


def ls_window(b: Backend, window: list[tuple[Any, Any]], weights: list[Any]) -> tuple[Any, Any, Any]:
    """(8.13) as a quadratic: ``(A_k, g_k, c_k)`` with ``J_k(x) = 1/2 x^T A_k x - g_k^T x + 1/2 c_k``.

    ``window`` is ``[(phi_k, y_k), (phi_{k-1}, y_{k-1}), ..., (phi_{k-l_k}, y_{k-l_k})]`` (newest
    first) and ``weights`` the matching ``[W_{k,0}, ..., W_{k,l_k}]`` (``(p, p)`` backend matrices):
    ``A_k = sum_i phi_{k-i}^T W_{k,i} phi_{k-i}`` (the Hessian of ``J_k``), ``g_k = sum_i
    phi_{k-i}^T W_{k,i} y_{k-i}`` and ``c_k = sum_i y_{k-i}^T W_{k,i} y_{k-i}`` (a backend scalar).
    """
    A = g = c = None
    for (phi, y), W in zip(window, weights, strict=True):
        PhW = b.mul(b.T(phi), W)
        Ai, gi, ci = b.mul(PhW, phi), b.mul(PhW, y), b.entry(b.mul(b.mul(b.T(y), W), y), 0, 0)
        A, g, c = (Ai, gi, ci) if A is None else (b.add(A, Ai), b.add(g, gi), c + ci)
    if A is None:
        raise ValueError("ls_window: an empty window (l_k >= 0 has at least the current measurement)")
    return A, g, c


def gradient_step(b: Backend, x: Any, A: Any, g: Any, mu: Any) -> tuple[Any, Any]:
    """(8.5) ``x_{k+1} = x_k - mu_k grad J_k(x_k)`` for the quadratic ``J_k`` with Hessian ``A`` and
    linear term ``-g`` (``grad J_k(x) = A x - g``; (8.13) through :func:`ls_window`, or A4 with
    ``b_k = -g``).  Returns ``(x_{k+1}, grad J_k(x_k))``."""
    grad = b.sub(b.mul(A, x), g)
    return b.sub(x, b.scale(mu, grad)), grad


def error_map(b: Backend, A: Any, mu: Any) -> Any:
    """``I_n - mu_k A_k``, the map of the error ``x_k - x*`` under (8.5) when ``x*`` minimises
    every cost (``g_k = A_k x*``): ``x_{k+1} - x* = (I_n - mu_k A_k)(x_k - x*)``."""
    n = b.shape(A)[0]
    return b.sub(b.eye(n), b.scale(mu, A))

"""The thesis's recursions as printed, written once over a number backend.

Every function takes a :class:`~oracles.backends.Backend` ``b`` first and backend-native matrices
(``theta`` ``(n, 1)``, ``P`` ``(n, n)``, ``phi`` ``(p, n)``, ``y`` ``(p, 1)``); scalars are backend
numbers.  The reference estimators of :mod:`oracles.reference` and the claims of :mod:`theorems`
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
:func:`ls_window`                 (8.13): ``A_k = sum phi^T W phi``, ``g_k = sum phi^T W y``, ``sum y^T W y``
:func:`gradient_step`             (8.5) ``x_{k+1} = x_k - mu_k grad J_k(x_k)``, ``grad J_k(x) = A_k x - g_k``
:func:`error_map`                 ``I_n - mu_k A_k``, the map of ``x_k - x*`` when ``g_k = A_k x*``
================================  ===============================================================
"""

from __future__ import annotations

from typing import Any, Literal

from .backends import Backend, is_native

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

"""Textbook formulations of the covariance-form recursions and their known numerical weaknesses.

The tolerance model of :mod:`oracles.conformance.agreement` bounds the error of a *normwise-stable*
evaluation of the recursion (the a-priori gain ``K_k = L_k phi_k^T S_k^{-1}`` of (3.3), the
covariance ``P_{k+1} = L_k - K_k phi_k L_k`` of (3.4)).  Other textbook evaluations compute the
same function with different roundings; where one of them loses digits by cancellation, a
correct implementation of it is *weaker*, not wrong (Wycheproof's "acceptable").  Each entry
here names such a formulation, the regime where it loses digits, how many, and the stable
formulation to use instead; :func:`oracles.conformance.agreement.predict` takes the name and adds the
formulation's own local errors (derived in its docstring), so a trace is held to the tolerance
of the formulation it matches and reported ``conforms-with-weaknesses``.

Notation of the Riccati family (RLS, CRF, VRF, matrix forgetting): ``L_k = B_k P_k B_k^T``
(CRF: ``P_k / lam``), ``C_k = Q_k^{-1}`` (``I_p`` unless weighted), ``S_k = C_k + phi_k L_k
phi_k^T``, ``K_k = L_k phi_k^T S_k^{-1}``, ``F_k = I - K_k phi_k``.

A leaf module (numpy only): :mod:`oracles.conformance.agreement` imports it; :func:`run` re-runs a formulation in
binary64 so a diagnosis can tell which one a trace follows.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

__all__ = ["Formulation", "FORMULATIONS", "STABLE", "formulations_for", "formulation", "run"]


@dataclass(frozen=True)
class Formulation:
    """A textbook evaluation of a recursion that is correct but numerically weaker in a regime.

    Attributes
    ----------
    name : str
        Identifier (used in reports and by :func:`oracles.conformance.agreement.predict`).
    title : str
        The formulation as a textbook prints it.
    algorithms : tuple of str
        The algorithms it applies to.
    regime : str
        Where it loses digits (the quantity whose size is the loss, see ``loss``).
    loss : str
        The number of decimal digits lost, as a formula in the step's quantities.
    stable : str
        The stable formulation to use instead.
    """

    name: str
    title: str
    algorithms: tuple[str, ...]
    regime: str
    loss: str
    stable: str


RICCATI = ("rls", "crf", "vrf", "matrix")

#: The formulation the base tolerance model assumes.
STABLE = (
    "a-priori gain: theta_{k+1} = theta_k + K_k e_k with K_k = L_k phi_k^T S_k^{-1} (a solve, not an inverse), "
    "P_{k+1} = L_k - K_k (phi_k L_k) (3.3)-(3.4), symmetrised"
)

FORMULATIONS: tuple[Formulation, ...] = (
    Formulation(
        "conventional",
        "(4.2)-(4.3) / (4.11)-(4.12) as printed: P_{k+1} first, then theta_{k+1} = theta_k + P_{k+1} phi_k^T e_k",
        RICCATI,
        "a step that contracts the covariance strongly: ||L_k|| / ||P_{k+1}|| large (for p = 1, "
        "(lam + phi_k P_k phi_k^T) / lam: a large regressor, a large P_k or a small lam); P_{k+1} is the "
        "difference of two nearly equal matrices, so its relative error is u ||L_k|| / ||P_{k+1}||, and the "
        "gain P_{k+1} phi_k^T inherits it",
        "log10(||L_k||_F ||phi_k^T e_k|| / (||P_{k+1} phi_k^T||_F ||e_k||)), about log10(||L_k|| / ||P_{k+1}||)",
        "the a-priori gain K_k = P_k phi_k^T (lam I + phi_k P_k phi_k^T)^{-1} of (3.3) for theta (equal to "
        "P_{k+1} phi_k^T in exact arithmetic), or a square-root (QR / Potter) covariance update",
    ),
    Formulation(
        "joseph",
        "Joseph (stabilised) form: P_{k+1} = F_k L_k F_k^T + K_k C_k K_k^T",
        RICCATI,
        "an oblique correction: ||F_k|| = ||I - K_k phi_k|| large (a regressor with components along both "
        "large and small eigenvalues of P_k); the products F_k L_k F_k^T round at the size ||F_k||^2 ||L_k|| "
        "of their terms, not of the result",
        "log10(||F_k||_F^2 ||L_k||_F / ||P_{k+1}||_F)",
        "P_{k+1} = L_k - K_k (phi_k L_k) symmetrised (its rounding is at the size of L_k), or a square-root update",
    ),
    Formulation(
        "information",
        "information form: R_{k+1} = B_k^{-T} R_k B_k^{-1} + phi_k^T Q_k phi_k with R = P^{-1}, "
        "P_{k+1} = R_{k+1}^{-1}, theta_{k+1} = theta_k + P_{k+1} phi_k^T Q_k e_k",
        RICCATI,
        "an ill-conditioned covariance: every inversion of R_k costs kappa(P_k) u in relative error, and the "
        "rounding of R_{k+1} is amplified by ||P_{k+1}||^2",
        "log10(kappa(P_{k+1})), plus log10(||P_{k+1}||_2 ||phi_k||^2 / lam) for a large regressor",
        "the covariance form (3.3)-(3.4); keep the information form only with a square-root (Cholesky) factor",
    ),
)


def formulations_for(algorithm: str) -> tuple[Formulation, ...]:
    """The weaker formulations known for ``algorithm`` (empty for EFRA, MRLS and SGD)."""
    return tuple(f for f in FORMULATIONS if algorithm in f.algorithms)


def formulation(name: str) -> Formulation:
    """The formulation called ``name``."""
    for f in FORMULATIONS:
        if f.name == name:
            return f
    raise KeyError(f"formulation: expected one of {[f.name for f in FORMULATIONS]}, found {name!r}")


def run(
    name: str,
    theta0: Any,
    P0: Any,
    phis: Any,
    ys: Any,
    B: Any,
    Qinv: Any = None,
    *,
    steps: int | None = None,
) -> tuple[Any, Any]:
    """``(theta, P)`` of formulation ``name`` run in binary64 (states ``0..steps``), to tell which
    formulation a trace follows; ``"stable"`` is the a-priori gain form the base model assumes.

    ``B`` holds the forgetting matrices ``B_k`` (CRF: ``lam^{-1/2} I``), ``Qinv`` the inverse
    weights (``None``: ``I``).
    """
    import numpy as np

    phis, ys, B = np.asarray(phis, float), np.asarray(ys, float), np.asarray(B, float)
    K = phis.shape[0] if steps is None else min(int(steps), phis.shape[0], B.shape[0])
    theta = np.array(theta0, dtype=float)
    P = np.array(P0, dtype=float)
    n = theta.shape[0]
    R = np.linalg.inv(P) if name == "information" else None
    ths, Ps = [theta.copy()], [P.copy() if R is None else np.linalg.inv(R)]
    with np.errstate(all="ignore"):
        for k in range(K):
            phi, y = phis[k], ys[k]
            p = phi.shape[0]
            C = np.eye(p) if Qinv is None else np.asarray(Qinv[k], float)
            W = np.eye(p) if Qinv is None else np.linalg.inv(C)
            Bk = B[k]
            e = y - phi @ theta
            if name == "information":
                Bi = np.linalg.inv(Bk)
                R = Bi.T @ R @ Bi + phi.T @ W @ phi
                P = np.linalg.inv(R)
                theta = theta + P @ (phi.T @ (W @ e))
            else:
                L = Bk @ P @ Bk.T
                G = L @ phi.T
                S = C + phi @ G
                if name == "conventional":
                    P = L - G @ np.linalg.solve(S, phi @ L)
                    theta = theta + P @ (phi.T @ (W @ e))
                else:
                    Kg = np.linalg.solve(S, G.T).T
                    theta = theta + Kg @ e
                    if name == "joseph":
                        F = np.eye(n) - Kg @ phi
                        P = F @ L @ F.T + Kg @ C @ Kg.T
                    else:
                        P = L - Kg @ G.T
                        P = 0.5 * (P + P.T)
            ths.append(theta.copy())
            Ps.append(P.copy())
    return np.array(ths), np.array(Ps)

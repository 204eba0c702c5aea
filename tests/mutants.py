"""Plausible bugs in RLS-with-forgetting implementations, as candidate factories for ``oracles.check``.

Each mutant is the project's estimator with one defect a careful implementer could make; the
mutation tests assert that ``oracles.check`` finds every one at its default budget (and passes
the correct estimators).  Not shipped in the package.

Import from a test module as ``from mutants import MUTANTS``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

import estimators as E
from estimators._base import batch_scalar, gain_update, residual, sym
from estimators.forgetting import WindowedResidual, sat
from estimators.matrix import _T, VDF, _directions


# -- CRF ------------------------------------------------------------------------------------------
class GainSign(E.CRF):
    """(3.3) with the correction subtracted: ``theta_{k+1} = theta_k - K_k e_k``."""

    def _step(self, state, phi, y, k):
        new, ex = super()._step(state, phi, y, k)
        new["theta"] = 2 * state["theta"] - new["theta"]
        return new, ex


class LamTwice(E.CRF):
    """(3.4) divided by ``lam`` twice."""

    def _step(self, state, phi, y, k):
        new, ex = super()._step(state, phi, y, k)
        new["P"] = new["P"] / self.lam
        return new, ex


class LamMissing(E.CRF):
    """(3.4) without the division by ``lam`` (forgetting dropped from the covariance)."""

    def _step(self, state, phi, y, k):
        new, ex = super()._step(state, phi, y, k)
        new["P"] = new["P"] * self.lam
        return new, ex


class RightMultipliedNoSym(E.CRF):
    """(3.4) written as ``P_{k+1} = P_k (I - phi_k^T K_k^T) / lam`` (equal for a symmetric ``P_k``)
    with ``K_k = P_k phi_k^T S_k^{-1}``, never symmetrised: the antisymmetric part of the rounding
    errors grows exponentially (the loss of symmetry of Verhaegen 1989), while the left-multiplied
    form ``(I - K phi) P`` stays near symmetric."""

    def _step(self, state, phi, y, k):
        theta, P = state["theta"], state["P"]
        lam = float(self.lam)
        e = residual(phi, y, theta)
        G = P @ phi.T
        S = lam * np.eye(phi.shape[0]) + phi @ G
        K = G @ np.linalg.inv(S)
        Pn = P @ (np.eye(self._n) - phi.T @ K.T) / lam
        return {"theta": theta + K @ e, "P": Pn}, {"residual": e}

    def _diverged(self, new):
        if not (np.all(np.isfinite(new["theta"])) and np.all(np.isfinite(new["P"]))):
            return "non-finite", True
        return None, False


class OnlyFirstRow(E.CRF):
    """p >= 2 handled as p = 1: only the first row of ``phi_k`` (and of ``y_k``) is used."""

    def _step(self, state, phi, y, k):
        new, ex = super()._step(state, phi[..., :1, :], y[..., :1], k)
        ex["residual"] = residual(phi, y, state["theta"])
        return new, ex


class ResidualAPosteriori(E.CRF):
    """Reports the a-posteriori residual ``y_k - phi_k theta_{k+1}`` as ``"residual"``."""

    def _step(self, state, phi, y, k):
        new, ex = super()._step(state, phi, y, k)
        ex["residual"] = residual(phi, y, new["theta"])
        return new, ex


class Float32Residual(E.CRF):
    """The residual ``y_k - phi_k theta_k`` computed in float32 (a stray dtype)."""

    def _step(self, state, phi, y, k):
        theta, P = state["theta"], state["P"]
        lam = batch_scalar(self.lam, self._batch)
        e = (y.astype(np.float32) - phi.astype(np.float32) @ theta.astype(np.float32)).astype(float)
        dtheta, Pn = gain_update(P, phi, e, lam)
        return {"theta": theta + dtheta, "P": Pn / lam}, {"residual": residual(phi, y, theta)}


class LamFloat32(E.CRF):
    """``lam`` stored in float32 (a stray dtype): (3.3)-(3.4) with ``lam`` off by up to 3e-8."""

    def __init__(self, theta0, P0, lam=1.0):
        super().__init__(theta0, P0, lam)
        self.lam = np.asarray(np.float32(lam), dtype=float)


# -- VRF ------------------------------------------------------------------------------------------
class BetaAfter(E.VRF):
    """``beta_k`` applied after the measurement update: ``P_{k+1} = beta_k (P_k - P_k phi^T (I +
    phi P_k phi^T)^{-1} phi P_k)`` instead of (4.12)-(4.13)."""

    def _step(self, state, phi, y, k):
        theta, P = state["theta"], state["P"]
        e = residual(phi, y, theta)
        b, law_state = self._beta_k(state, k, e)
        dtheta, Pn = gain_update(P, phi, e, 1.0)
        Pn = float(b) * Pn
        new = {"theta": theta + Pn @ phi.T @ e, "P": Pn}
        if self._law is not None:
            new["law"] = law_state
        return new, {"residual": e, "beta": np.asarray(b)}


class BetaIndexOffByOne(E.VRF):
    """Uses ``beta_{k-1}`` at step k (``beta_0`` at step 0) and reports it."""

    def _beta_k(self, state, k, e):
        if self._law is not None:
            return super()._beta_k(state, k, e)
        return np.asarray(self._beta.at(max(k - 1, 0)), dtype=float), None


class GainWithPk(E.VRF):
    """(4.11) with ``P_k`` in place of ``P_{k+1}``: ``theta_{k+1} = theta_k + P_k phi_k^T e_k``."""

    def _step(self, state, phi, y, k):
        new, ex = super()._step(state, phi, y, k)
        new["theta"] = state["theta"] + state["P"] @ phi.T @ ex["residual"]
        return new, ex


class WindowDivisor(WindowedResidual):
    """(4.29)'s ``E_tau`` averaged over the ``tau + 1`` terms it sums (divisor ``tau + 1``, not the
    printed ``tau``)."""

    def E_tau(self, window):
        return np.sqrt(window.sum(axis=-1) / (self.tau + 1))


class LawDivisor(E.VRF):
    """VRF whose windowed law divides by ``tau + 1`` (other laws unchanged)."""

    def __init__(self, theta0, P0, beta=1.0):
        if isinstance(beta, WindowedResidual):
            beta = WindowDivisor(beta.eta, beta.gamma, beta.tau, beta.threshold)
        super().__init__(theta0, P0, beta)


# -- EFRA / MRLS ----------------------------------------------------------------------------------
class EfraNoBetaI(E.EFRA):
    """(3.10) without ``+ beta I``."""

    def _step(self, state, phi, y, k):
        new, ex = super()._step(state, phi, y, k)
        new["P"] = new["P"] - float(self.beta) * np.eye(self._n)
        return new, ex


class EfraNoDeltaP2(E.EFRA):
    """(3.10) without ``- delta P_k^2``."""

    def _step(self, state, phi, y, k):
        new, ex = super()._step(state, phi, y, k)
        P = state["P"]
        new["P"] = new["P"] + float(self.delta) * sym(P @ P)
        return new, ex


class MrlsNoDeltaP2(E.MRLS):
    """(3.18) without ``- delta P_k^2``."""

    def _step(self, state, phi, y, k):
        new, ex = super()._step(state, phi, y, k)
        P = state["P"]
        new["P"] = new["P"] + float(self.delta) * sym(P @ P)
        return new, ex


class MrlsEtaSwapped(E.MRLS):
    """(3.17) with ``eps_k`` and ``eta_k`` swapped (``S_k = eta_k I + phi P phi^T``, step ``eps_k``)."""

    def __init__(self, theta0, P0, *, alpha, gamma, beta, delta, eps=1.0, eta=1.0, **kw):
        super().__init__(theta0, P0, alpha=alpha, gamma=gamma, beta=beta, delta=delta, eps=eta, eta=eps, **kw)


# -- matrix forgetting ------------------------------------------------------------------------------
class NoPiTerm(E.MatrixForgetting):
    """Theorem 7 without the ``P_{k+1} (Pi_k - I) gamma_k`` term of (6.18) (Corollary 2's update
    when ``R_k`` is singular), still reporting the rank and ``Pi_k``."""

    def _theorem7(self, state, new, extras, Bk, P):
        theta_n = new["theta"]
        new, extras = super()._theorem7(state, new, extras, Bk, P)
        new = dict(new)
        new["theta"] = theta_n
        return new, extras


class VdfNotInverted(VDF):
    """(6.30) with ``Lambdabar_k`` instead of its inverse: ``sqrt(lam)`` along excited directions."""

    def __call__(self, state, k, P, phi, e):
        U, excited = _directions(P, phi, self.eps)
        d = np.where(excited, np.sqrt(self.lam), 1.0)
        return (U * d[..., None, :]) @ _T(U), state, {}


class VdfInverted(E.MatrixForgetting):
    """Matrix forgetting whose VDF rule uses ``Lambdabar_k`` instead of its inverse."""

    def __init__(self, theta0, P0, *, B, Q=None, **kw):
        if type(B) is VDF:
            B = VdfNotInverted(B.lam, eps=B.eps)
        super().__init__(theta0, P0, B=B, Q=Q, **kw)


# -- SGD ---------------------------------------------------------------------------------------------
class WindowMissingTerm(E.SGD):
    """(8.13)'s gradient without the oldest term of the window (``i = 0..l_k - 1``)."""

    def _step(self, state, phi, y, k):
        lk = self._window_k(k)
        if lk == 0:
            return super()._step(state, phi, y, k)
        orig = self._window_k
        self._window_k = lambda kk: lk - 1  # type: ignore[method-assign]
        try:
            new, ex = super()._step(state, phi, y, k)
        finally:
            self._window_k = orig  # type: ignore[method-assign]
        ex["window"] = np.broadcast_to(float(lk), ex["window"].shape)
        return new, ex


@dataclass(frozen=True)
class Mutant:
    """A named mutant: its factory, the algorithm to check it as, and what it breaks."""

    name: str
    algorithm: str
    factory: Callable[..., Any]
    bug: str
    cause: str = ""  # the cause oracles.conformance.causes names for it (most severe group)


_MUTANTS: list[Mutant] = [
    Mutant("gain-sign", "crf", lambda th, P, lam: GainSign(th, P, lam), "wrong sign in the gain"),
    Mutant("lam-twice", "crf", lambda th, P, lam: LamTwice(th, P, lam), "lam applied twice"),
    Mutant("lam-missing", "crf", lambda th, P, lam: LamMissing(th, P, lam), "lam not applied"),
    Mutant(
        "no-symmetrisation",
        "crf",
        lambda th, P, lam: RightMultipliedNoSym(th, P, lam),
        "right-multiplied covariance update without symmetrisation (drifts)",
    ),
    Mutant("first-row-only", "crf", lambda th, P, lam: OnlyFirstRow(th, P, lam), "p >= 2 handled as p = 1"),
    Mutant(
        "a-posteriori-residual",
        "crf",
        lambda th, P, lam: ResidualAPosteriori(th, P, lam),
        "reports the a-posteriori residual",
    ),
    Mutant("float32-residual", "crf", lambda th, P, lam: Float32Residual(th, P, lam), "residual in float32"),
    Mutant("lam-float32", "crf", lambda th, P, lam: LamFloat32(th, P, lam), "lam stored in float32"),
    Mutant("beta-after", "vrf", lambda th, P, beta: BetaAfter(th, P, beta), "beta applied after the update"),
    Mutant(
        "beta-index",
        "vrf",
        lambda th, P, beta: BetaIndexOffByOne(th, P, beta),
        "off-by-one in the forgetting-rate index",
    ),
    Mutant("gain-with-Pk", "vrf", lambda th, P, beta: GainWithPk(th, P, beta), "P_k instead of P_{k+1} in (4.11)"),
    Mutant("law-divisor", "vrf", lambda th, P, beta: LawDivisor(th, P, beta), "(4.29) divided by tau + 1"),
    Mutant("efra-no-beta-I", "efra", lambda th, P, **kw: EfraNoBetaI(th, P, **kw), "EFRA's beta I omitted"),
    Mutant("efra-no-delta-P2", "efra", lambda th, P, **kw: EfraNoDeltaP2(th, P, **kw), "EFRA's delta P^2 omitted"),
    Mutant("mrls-no-delta-P2", "mrls", lambda th, P, **kw: MrlsNoDeltaP2(th, P, **kw), "MRLS's delta P^2 omitted"),
    Mutant("mrls-eps-eta", "mrls", lambda th, P, **kw: MrlsEtaSwapped(th, P, **kw), "eps_k and eta_k swapped"),
    Mutant("no-Pi-term", "matrix", lambda th, P, B, Q=None: NoPiTerm(th, P, B=B, Q=Q), "dropped Pi_k term of (6.18)"),
    Mutant(
        "vdf-not-inverted",
        "matrix",
        lambda th, P, B, Q=None: VdfInverted(th, P, B=B, Q=Q),
        "VDF with Lambda, not Lambda^-1",
    ),
    Mutant(
        "sgd-window-term",
        "sgd",
        lambda th, **kw: WindowMissingTerm(th, **kw),
        "SGD gradient missing a window term",
    ),
]

#: The cause of oracles.conformance.causes each mutant is diagnosed as.
CAUSES = {
    "gain-sign": "gain-sign",
    "lam-twice": "lambda-twice",
    "lam-missing": "missing-lambda",
    "no-symmetrisation": "asymmetric-P",
    "first-row-only": "skipped-rows",
    "a-posteriori-residual": "a-posteriori-residual",
    "float32-residual": "precision-lower-than-declared",
    "lam-float32": "parameter-rounded",
    "beta-after": "forgetting-after-update",
    "beta-index": "rate-index-shifted",
    "gain-with-Pk": "old-P-in-gain",
    "law-divisor": "window-divisor",
    "efra-no-beta-I": "missing-term",
    "efra-no-delta-P2": "missing-term",
    "mrls-no-delta-P2": "missing-term",
    "mrls-eps-eta": "swapped-parameters",
    "no-Pi-term": "missing-term",
    "vdf-not-inverted": "inverted-lambda",
    "sgd-window-term": "missing-term",
}

MUTANTS: list[Mutant] = [Mutant(m.name, m.algorithm, m.factory, m.bug, CAUSES[m.name]) for m in _MUTANTS]

CORRECT: dict[str, Callable[..., Any]] = {
    "rls": lambda th, P: E.RLS(th, P),
    "crf": lambda th, P, lam: E.CRF(th, P, lam),
    "vrf": lambda th, P, beta: E.VRF(th, P, beta),
    "efra": lambda th, P, **kw: E.EFRA(th, P, **kw),
    "mrls": lambda th, P, **kw: E.MRLS(th, P, **kw),
    "matrix": lambda th, P, B, Q=None: E.MatrixForgetting(th, P, B=B, Q=Q),
    "sgd": lambda th, **kw: E.SGD(th, **kw),
}

_ = sat  # imported for mutants that compare laws

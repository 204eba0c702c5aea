"""Chapter 8's examples as named, seeded scenarios: sequential-cost gradient descent on given regressors.

Re-exported by :mod:`estimators.scenarios` (:data:`SGD_SCENARIOS`, and ``scenario(name)``).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .errors import ParameterRangeError

__all__ = ["SGDConfig", "SGDData", "SGDScenario", "SGD_SCENARIOS"]


@dataclass(frozen=True)
class SGDConfig:
    """One step-size configuration of a chapter-8 scenario for :class:`estimators.SGD`.

    Attributes
    ----------
    key, label : str
        Short name and description (with the thesis's equations).
    mu : float, callable or tuple
        ``mu_k``: a constant, a callable ``k -> mu_k`` (vectorised over ``np.ndarray`` of steps), or
        ``("lambda_max", c)`` for :class:`estimators.sgd.InverseLambdaMax` ``(c)`` (``mu_k = c /
        lambda_max(A_k)``, the (8.14) boundary for ``c = 1``).
    window : int
        ``l_k = min(window, k)`` (the window of (8.13)).
    variant : str
        Empty for the thesis's printed configuration; otherwise what it changes (a labelled variant).
    """

    key: str
    label: str
    mu: Any
    window: int = 0
    variant: str = ""

    def build(self, theta0: Any) -> Any:
        from .sgd import SGD, InverseLambdaMax

        if isinstance(self.mu, tuple):
            mu: Any = InverseLambdaMax(float(self.mu[1]))
        else:
            mu = self.mu
        return SGD(theta0, mu=mu, window=self.window)

    def describe(self) -> str:
        return self.label + (f" [variant: {self.variant}]" if self.variant else "")


@dataclass(frozen=True)
class SGDData:
    """Data of a chapter-8 scenario: ``phis (K, p, n)``, ``ys (K, p)`` with ``y_k = phi_k theta``,
    ``theta_true (K+1, n)`` (constant), ``x0`` (the initial estimate), ``k`` (the thesis's steps from 0)
    and ``meta``."""

    phis: np.ndarray
    ys: np.ndarray
    theta_true: np.ndarray
    x0: np.ndarray
    k: np.ndarray
    meta: dict[str, Any]

    @property
    def horizon(self) -> int:
        return int(self.ys.shape[0])


@dataclass(frozen=True)
class SGDScenario:
    """A chapter-8 example: a regressor sequence ``phi_k`` (``regressors(k)`` for the array of steps
    ``k = 0..K-1``), the true parameters ``theta``, the step-size configurations and the uniformly
    bounded partition ``U_j = {jL, ..., jL + L - 1}`` (``block = L``) the thesis names.  The initial
    estimate is drawn ``x_0 ~ N(0, x0_scale^2 I)`` from the seed (GAS is about every ``x_0``)."""

    name: str
    title: str
    equations: str
    theta: tuple[float, ...]
    regressors: Callable[[np.ndarray], np.ndarray]
    horizon: int
    block: int
    configs: tuple[SGDConfig, ...]
    choices: Mapping[str, str] = field(default_factory=dict)
    notes: tuple[str, ...] = ()
    x0_scale: float = 1.0

    @property
    def n(self) -> int:
        return len(self.theta)

    def estimators(self) -> dict[str, SGDConfig]:
        return {c.key: c for c in self.configs}

    def describe(self) -> str:
        lines = [f"{self.name}: {self.title}", f"  equations: {self.equations}"]
        lines.append(
            f"  horizon {self.horizon}, theta = {list(self.theta)}, x_0 ~ N(0, {self.x0_scale:g}^2 I) (seeded)"
        )
        lines.append(f"  partition: U_j = {{{self.block}j, ..., {self.block}j + {self.block - 1}}}")
        lines.append("  step sizes: " + "; ".join(f"{c.key} = {c.describe()}" for c in self.configs))
        lines += [f"  choice ({k}): {v}" for k, v in self.choices.items()]
        lines += [f"  note: {v}" for v in self.notes]
        return "\n".join(lines)

    def generate(self, seed: int = 0, horizon: int | None = None) -> SGDData:
        """The regressors, ``y_k = phi_k theta`` (noise free, as chapter 8 assumes) and a seeded ``x_0``."""
        K = self.horizon if horizon is None else horizon
        if isinstance(K, bool) or not isinstance(K, (int, np.integer)) or K < 1:
            raise ParameterRangeError("horizon", "a positive integer number of samples", repr(horizon))
        if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
            raise ParameterRangeError("seed", "a non-negative integer", repr(seed))
        k = np.arange(int(K))
        phis = np.asarray(self.regressors(k), dtype=float)
        theta = np.asarray(self.theta, dtype=float)
        ys = phis @ theta
        x0 = np.random.default_rng(np.random.SeedSequence(int(seed))).standard_normal(self.n) * self.x0_scale
        meta = {
            "name": self.name,
            "seed": int(seed),
            "horizon": int(K),
            "choices": dict(self.choices),
            "notes": list(self.notes),
        }
        return SGDData(phis, ys, np.broadcast_to(theta, (int(K) + 1, self.n)).copy(), x0, k, meta)


def _ex2_regressors(k: np.ndarray) -> np.ndarray:
    """Example 1's costs as least squares: J_1 = x^T A x = 1/2 ||sqrt(2) A x||^2 (A a projection, A^2 = A) at
    even k, J_2 = x^T (I - A) x = 1/2 ||sqrt(2) (I - A) x||^2 at odd k."""
    A = np.array([[0.5, 0.5], [0.5, 0.5]])
    phi1, phi2 = np.sqrt(2.0) * A, np.sqrt(2.0) * (np.eye(2) - A)
    return np.where((k % 2 == 0)[:, None, None], phi1[None], phi2[None])


def _ex3_regressors(k: np.ndarray) -> np.ndarray:
    """(8.15): diag(0, 1/k) for even k, diag(1/sqrt(k), 0) for odd k; phi_0 = 0 (the printed 1/0 is undefined)."""
    out = np.zeros((k.shape[0], 2, 2))
    kk = np.maximum(k, 1).astype(float)
    even = (k % 2 == 0) & (k > 0)
    out[even, 1, 1] = 1.0 / kk[even]
    odd = k % 2 == 1
    out[odd, 0, 0] = 1.0 / np.sqrt(kk[odd])
    return out


def _ex4_regressors(k: np.ndarray) -> np.ndarray:
    """phi_0 = I/2, phi_k = I_2 (k >= 1): weakly (even) ultimately positive, beta = 1, every window aligned."""
    out = np.broadcast_to(np.eye(2), (k.shape[0], 2, 2)).copy()
    out[k == 0] = 0.5 * np.eye(2)
    return out


def _ch8_scenarios() -> tuple[SGDScenario, ...]:
    ex2 = SGDScenario(
        name="ch8-example2",
        title="Example 2 (section 8.6): Example 1's costs, mu_k = min(1, 1/lambda_max(A))",
        equations="Example 1 (J_1 = x^T A x, J_2 = x^T (I - A) x), (8.5)-(8.6), Theorem 14",
        theta=(0.0, 0.0),
        regressors=_ex2_regressors,
        horizon=60,
        block=2,
        configs=(
            SGDConfig("printed", "mu_k = min(1, 1/lambda_max(A)) = 1 on J_1 = x^T A x, J_2 = x^T (I - A) x", 1.0),
            SGDConfig(
                "a4-half",
                "mu_k = 1/2 on the printed costs, i.e. mu_k = 1 on A4's J_1 = 1/2 x^T A x, J_2 = 1/2 x^T (I - A) x",
                0.5,
                variant="A4's normalisation of Example 1's costs (the corrected claim ch8.ex2.gas.corrected)",
            ),
        ),
        choices={
            "A": "A = the orthogonal projection onto [1 1]/sqrt(2) (Example 1 leaves A in N^n \\ {0}, ||A|| <= 1, "
            "rank(A) < n open; ||A|| = 1 so that y_2 of (8.8) exists)",
            "x0": "x_0 ~ N(0, I) from the seed",
            "least squares": "J_1 = 1/2 ||phi x||^2 with phi = sqrt(2) A (phi^T phi = 2A, the Hessian of x^T A x)",
        },
        notes=(
            "with the printed costs the Hessians are 2A and 2(I - A): mu_k = 1 breaks (8.14) at every odd k (bound "
            "1/2) and, ||A|| being 1 here, at every even k too; the error along N(A) flips sign forever (spectral "
            "radius of the period product 1)",
        ),
    )
    ex3 = SGDScenario(
        name="ch8-example3",
        title="Example 3 (section 8.6): (8.15) with mu_k = k^2",
        equations="(8.15), mu_k = k^2, (8.5)-(8.6), Theorem 14",
        theta=(1.0, 2.0),
        regressors=_ex3_regressors,
        horizon=40,
        block=2,
        configs=(
            SGDConfig("printed", "mu_k = k^2 (unbounded)", lambda k: np.asarray(k, dtype=float) ** 2),
            SGDConfig(
                "lambda-max",
                "mu_k = 1/lambda_max(phi_k^T phi_k) (the (8.14) boundary)",
                ("lambda_max", 1.0),
                variant="the largest steps (8.14) allows, for comparison",
            ),
        ),
        choices={
            "phi_0": "phi_0 = 0: (8.15) prints 1/0 at k = 0; mu_0 = 0 makes the step k = 0 the identity anyway",
            "x0": "x_0 ~ N(0, I) from the seed",
        },
        notes=(
            "(8.14) fails from k = 3 on (mu_k lambda_max = k at odd k) and (phi_k) is not weakly ultimately positive, "
            "yet x_3 = theta exactly: GAS holds, not by Theorem 14",
        ),
    )
    ex4 = SGDScenario(
        name="ch8-example4",
        title="Example 4 (section 8.6): a window of N_w + 1 = 2 measurements, mu_k = 1/(N_w beta)",
        equations="J_k = 1/2 sum_{i=0}^{N_w} ||y_{k-i} - phi_{k-i} theta^||^2, mu_k in [0, 1/(N_w beta)], (8.14)",
        theta=(1.0, -1.0),
        regressors=_ex4_regressors,
        horizon=40,
        block=1,
        configs=(
            SGDConfig("printed", "N_w = 1, mu_k = 1/(N_w beta) = 1 (the top of the printed range)", 1.0, window=1),
            SGDConfig(
                "corrected",
                "N_w = 1, mu_k = 1/((N_w + 1) beta) = 1/2 (the corrected range)",
                0.5,
                window=1,
                variant="the corrected step range (ch8.ex4.step-condition.corrected)",
            ),
            SGDConfig(
                "nw3-printed",
                "N_w = 3, mu_k = 1/(N_w beta) = 1/3",
                1.0 / 3.0,
                window=3,
                variant="N_w = 3 (the printed range breaks (8.14) but GAS holds: ch8.ex4.gas.nw-2)",
            ),
        ),
        choices={
            "phi_k": "the thesis leaves (phi_k) general: phi_0 = I/2, phi_k = I_2 for k >= 1 (beta = 1), aligned "
            "windows at the top of the range, the case where the printed bound N_w beta is exceeded most; phi_0 = I/2 "
            "keeps the first single-term window from annihilating the error",
            "window": "l_k = min(N_w, k) (J_k needs phi_{k-i}, i <= N_w, undefined for k < N_w)",
            "x0": "x_0 ~ N(0, I) from the seed",
        },
        notes=(
            "lambda_max of the window sum is (N_w + 1) beta = 2, not N_w beta = 1: mu_k = 1 breaks (8.14) and the "
            "error flips sign forever from k = 2 on (|e_k| = 3/16 |e_0|)",
        ),
    )
    return ex2, ex3, ex4


#: Chapter 8's examples (sequential-cost gradient descent on given regressors), by name.
SGD_SCENARIOS: dict[str, SGDScenario] = {s.name: s for s in _ch8_scenarios()}

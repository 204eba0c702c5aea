"""The thesis's examples as named, seeded, ready-to-run scenarios (re-exported by :mod:`estimators.systems`).

:data:`SCENARIOS` maps a name to a :class:`Scenario`, a seeded, ready-to-run description of one
example of the thesis; ``scenario(name).generate(seed)`` gives the data, with the true parameter
vector at every step, and ``scenario(name).estimators()`` the thesis's estimator configurations.
Each scenario's ``choices`` (printed by ``describe()``) say what the thesis leaves unspecified and what was chosen.

Time index: the data index ``j = 0, ..., K-1`` is the estimator's step (the update with
``(phi_j, y_j)`` gives ``theta_{j+1}``, chapter 4); ``ScenarioData.k`` is the thesis's time of
each sample (chapter 3 counts from ``k = 1``, chapters 4 and 6 from ``k = 0``).

Where the thesis is silent (horizons -- the figures are missing --, initial conditions, window
lengths, the reading of a noise level, the switching convention) each scenario records the choice
made in its ``choices`` and every inconsistency noticed in its ``notes``; both are printed by
``ltf simulate`` and listed below.  A choice is never presented as the thesis's value.

Estimator configurations name their classes as strings resolved when a configuration is built
(:class:`EstimatorConfig`, in :mod:`estimators._configs`), so this module imports without the classes
it configures; chapter 8's scenarios are in :mod:`estimators._sgd_scenarios`.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ._configs import EstimatorConfig, EstimatorUnavailable, Lazy, crf_config, efra_config, mrls_config
from ._sgd_scenarios import SGD_SCENARIOS, SGDConfig, SGDData, SGDScenario
from .errors import InputError, ParameterRangeError
from .forgetting import SaturatedResidual, WindowedResidual
from .systems import NOISE_MODELS, ARXStructure, TransferFunction, common_structure, simulate_switched

__all__ = [
    "SGDConfig",
    "SGDData",
    "SGDScenario",
    "SGD_SCENARIOS",
    "EstimatorConfig",
    "EstimatorUnavailable",
    "Lazy",
    "Scenario",
    "ScenarioData",
    "SCENARIOS",
    "scenario",
]


# ---------------------------------------------------------------------------------------------
# Scenarios
# ---------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class ScenarioData:
    """One generated data set of a :class:`Scenario`.

    Attributes
    ----------
    phis : ndarray, shape (K, p, n)
        Regressors ``phi_j`` as an estimator builds them (see the scenario's noise model).
    ys : ndarray, shape (K, p)
        Measurements ``y_j``.
    theta_true : ndarray, shape (K+1, n)
        True parameters at every step, aligned with the estimates ``theta_0, ..., theta_K``:
        ``theta_true[j]`` belongs to the system that produced ``y_j``.
    changes : tuple of int
        Steps ``j`` with ``theta_true[j] != theta_true[j-1]`` (the first sample of a new system).
    u : ndarray, shape (K,)
        Input ``u_j``.
    y_clean : ndarray, shape (K, p)
        ``phi_j theta_j`` without the noise (see :func:`simulate`).
    noise : ndarray, shape (K, p)
        The noise sequence ``nu_j`` (zeros without noise).
    k : ndarray, shape (K,)
        The thesis's time index of each sample (``j + 1`` in chapter 3, ``j`` in chapters 4 and 6).
    meta : dict
        Name, equations, seed, horizon, noise model and level, the change steps in thesis time,
        the documented choices and notes.
    """

    phis: np.ndarray
    ys: np.ndarray
    theta_true: np.ndarray
    changes: tuple[int, ...]
    u: np.ndarray
    y_clean: np.ndarray
    noise: np.ndarray
    k: np.ndarray
    meta: dict[str, Any]

    @property
    def horizon(self) -> int:
        return int(self.ys.shape[0])


InputFn = Callable[[np.ndarray, np.random.Generator], np.ndarray]


@dataclass(frozen=True)
class Scenario:
    """A seeded, ready-to-run example of the thesis (see :data:`SCENARIOS`).

    Attributes
    ----------
    name, title, equations : str
    systems : tuple of TransferFunction
        ``G_k`` in order of activation.
    switch_k : tuple of int
        Thesis time ``k`` of the first sample of each later system (``G_{i+1}`` from ``switch_k[i]``).
    input : callable
        ``(k, rng) -> u``, the input at the thesis times ``k``.
    noise_std : float
        Standard deviation of ``nu_k`` (0 for a noise-free scenario).
    noise_model : str
        Key of :data:`NOISE_MODELS`.
    horizon : int
        Default number of samples ``K``.
    first_k : int
        Thesis time of the first sample (1 in chapter 3, 0 in chapters 4 and 6).
    theta0_value, P0_scale : float
        ``theta_0 = theta0_value * 1`` and ``P_0 = P0_scale * I``.
    configs : tuple of EstimatorConfig
        The thesis's estimators for this scenario.
    choices : mapping
        What the thesis leaves unspecified and what was chosen (never the thesis's own values).
    notes : tuple of str
        Inconsistencies of the thesis noticed in this example.
    events : tuple of (int, str)
        Other moments of the example at thesis time ``k`` (loss or recovery of persistency), marked
        in reports and figures.
    """

    name: str
    title: str
    equations: str
    systems: tuple[TransferFunction, ...]
    switch_k: tuple[int, ...]
    input: InputFn
    noise_std: float
    noise_model: str
    horizon: int
    first_k: int
    theta0_value: float
    P0_scale: float
    configs: tuple[EstimatorConfig, ...]
    choices: Mapping[str, str] = field(default_factory=dict)
    notes: tuple[str, ...] = ()
    events: tuple[tuple[int, str], ...] = ()

    @property
    def structure(self) -> ARXStructure:
        return common_structure(self.systems)

    @property
    def n(self) -> int:
        return self.structure.n

    @property
    def theta0(self) -> np.ndarray:
        """Initial estimate ``theta_0`` of the thesis (or of the documented choice)."""
        return np.full(self.n, float(self.theta0_value))

    @property
    def P0(self) -> np.ndarray:
        """Initial covariance ``P_0`` of the thesis (or of the documented choice)."""
        return self.P0_scale * np.eye(self.n)

    def describe(self) -> str:
        """Plain-text description: equations, initial conditions, noise, choices and notes."""
        lines = [f"{self.name}: {self.title}", f"  equations: {self.equations}"]
        noise = (
            f"Gaussian white, standard deviation {self.noise_std:.4g}, model '{self.noise_model}': "
            + NOISE_MODELS[self.noise_model]
            if self.noise_std > 0
            else "none"
        )
        lines += [
            f"  horizon {self.horizon}, first sample at thesis k = {self.first_k}, "
            f"theta_0 = {self.theta0_value:g}, P_0 = {self.P0_scale:g} I",
            f"  noise: {noise}",
            "  estimators: " + "; ".join(f"{c.key} = {c.label}" for c in self.configs),
        ]
        lines += [f"  choice ({k}): {v}" for k, v in self.choices.items()]
        lines += [f"  note: {v}" for v in self.notes]
        return "\n".join(lines)

    def estimators(self) -> dict[str, EstimatorConfig]:
        """The thesis's estimator configurations: key -> callable ``(theta0, P0) -> Estimator``."""
        return {c.key: c for c in self.configs}

    def generate(self, seed: int = 0, horizon: int | None = None, noise: bool | float = True) -> ScenarioData:
        """Generate the scenario's data.

        Parameters
        ----------
        seed : int
            Seed of the input and noise streams (independent streams: ``noise=False`` keeps the
            same input, and a shorter horizon gives a prefix of a longer one).
        horizon : int, optional
            Number of samples ``K`` (default :attr:`horizon`).
        noise : bool or float
            ``True``: the scenario's noise (standard deviation :attr:`noise_std`); ``False``: the
            noise-free data of the same input; a number: that standard deviation instead (e.g. to
            try another reading of an ambiguous noise level), same noise stream.
        """
        K = self.horizon if horizon is None else horizon
        if isinstance(K, bool) or not isinstance(K, (int, np.integer)) or K < 1:
            raise ParameterRangeError("horizon", "a positive integer number of samples", repr(horizon))
        if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
            raise ParameterRangeError("seed", "a non-negative integer", repr(seed))
        if isinstance(noise, bool):
            std = self.noise_std if noise else 0.0
        else:
            std = float(noise)
            if not (np.isfinite(std) and std >= 0):
                raise ParameterRangeError("noise", "True, False or a standard deviation >= 0", repr(noise))
        K = int(K)
        input_ss, noise_ss = np.random.SeedSequence(int(seed)).spawn(2)
        k = np.arange(self.first_k, self.first_k + K)
        u = np.asarray(self.input(k, np.random.default_rng(input_ss)), dtype=float)
        nu = np.random.default_rng(noise_ss).standard_normal((K, 1)) * std
        switch_at = [s - self.first_k for s in self.switch_k]
        sim = simulate_switched(self.systems, switch_at, u, noise=nu, noise_model=self.noise_model)
        meta = {
            "name": self.name,
            "title": self.title,
            "equations": self.equations,
            "seed": int(seed),
            "horizon": K,
            "noise": std > 0,
            "noise_std": std,
            "noise_model": self.noise_model,
            "noise_model_text": NOISE_MODELS[self.noise_model],
            "first_k": self.first_k,
            "changes_k": tuple(c + self.first_k for c in sim.changes),
            "events": [(k_ - self.first_k, k_, text) for k_, text in self.events if 0 <= k_ - self.first_k <= K],
            "theta0": self.theta0.tolist(),
            "P0": f"{self.P0_scale:g} I",
            "choices": dict(self.choices),
            "notes": list(self.notes),
        }
        return ScenarioData(sim.phis, sim.ys, sim.theta_true, sim.changes, u, sim.y_clean, nu, k, meta)


def _periodic3(k: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """(3.44) = (3.48): ``u(k) = 1 + sin(2 pi k / 10) + sin(2 pi k / 20) + sin(2 pi k / 100)``."""
    return 1 + np.sin(2 * np.pi * k / 10) + np.sin(2 * np.pi * k / 20) + np.sin(2 * np.pi * k / 100)


def _example3_input(k: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """(3.52): ``u(k) = nu(k) ~ N(0, 1)`` for ``k <= 5000``, ``sin(k / 10)`` for ``k > 5000``."""
    nu = rng.standard_normal(k.shape[0])
    return np.where(k <= 5000, nu, np.sin(k / 10))


def _gaussian(k: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """Section 4.7: ``u_k ~ N(0, 1)``."""
    return rng.standard_normal(int(k.shape[0]))


def _input_634(k: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """(6.34)-(6.35): ``u~_k = sin(0.01k) + sin(0.1k) + sin(k) + sin(10k)`` outside ``100 <= k <= 1000``."""
    ut = np.sin(0.01 * k) + np.sin(0.1 * k) + np.sin(k) + np.sin(10 * k)
    return np.where((k < 100) | (k > 1000), ut, np.sin(0.01 * k))


_CH3_CHOICES = {
    "first_k": "chapter 3 indexes data from k = 1 (phi(k), u(k), k >= 1); data index j is thesis k = j + 1",
    "initial_conditions": "system at rest: y and u are zero before the first sample (not stated in the thesis)",
    "regressor": "phi(k) = [-y(k-1) -y(k-2) u(k-1) u(k-2)], n = 4: G is strictly proper, so the known-zero "
    "coefficient of u(k) in (1.2) is not estimated",
    "P0": "'P_0 = 100' read as P_0 = 100 I",
}
_CH46_CHOICES = {
    "first_k": "chapters 4 and 6 index data from k = 0; data index j is thesis k = j",
    "initial_conditions": "system at rest: y and u are zero before the first sample (not stated in the thesis)",
    "regressor": "phi_k = [-y_{k-1} -y_{k-2} u_{k-1} u_{k-2}], n = 4 (G_k strictly proper)",
    "theta0_P0": "the thesis does not give theta_0 and P_0 here; chosen theta_0 = 0, P_0 = I",
}
_MSD_NOTE = (
    "the printed coefficients of G_k are, to their 4 digits, the zero-order-hold discretisation (T = 1 s) of "
    "1/(s^2 + (b/m) s + k/m), i.e. of the mass-spring-damper with input force/m (the numerators are m = 5 times "
    "those of 1/(m s^2 + b s + k)); the denominator coefficient 1.64 is printed with 3 significant digits "
    "(1.6405); the coefficients are used as printed"
)

_EFRA_P0_NOTE = (
    "with P_0 = 100 I, (3.10) with {eq} gives P_1 the eigenvalue (1 + gamma) 100 + beta - delta 100^2 = -398.65 in "
    "every direction orthogonal to phi(0): EFRA loses positive definiteness at its first update (reported as a "
    "divergence at j = 0), whereas the text and {fig}'s caption describe an EFRA run with bounded covariance; the "
    "variant efra@nu starts at P_0 = nu I = 5.015 I, the largest P_0 allowed by (3.8) (our choice)"
)
_MRLS_P0_NOTE = (
    "with P_0 = 100 I, (3.18) with {eq} gives P_1 the eigenvalue gamma 100 + beta - delta 100^2 = -9899.9 in every "
    "direction orthogonal to phi(0): MRLS loses positive definiteness at its first update (reported as a divergence "
    "at j = 0), whereas the text and {fig}'s caption describe an MRLS run with bounded covariance; the variant {key} "
    "starts at P_0 = sigma(0) I = 0.0321 I, the largest P_0 allowed by (3.16) (our choice)"
)

_G347_1 = TransferFunction([1.0, 0.2], [1.0, -0.6, 0.08])
_G347_2 = TransferFunction([2.0, 0.5], [1.0, 0.4, -0.05])
_G427_1 = TransferFunction([0.4606, 0.4307], [1.0, -1.64, 0.8187])
_G427_2 = TransferFunction([0.4218, 0.4215], [1.0, -0.3116, 0.998])
_G633_3 = TransferFunction([0.2834, 0.1482], [1.0, -1.127, 0.1353])


def _example1() -> Scenario:
    return Scenario(
        name="example1",
        title="Example 1 (section 3.8): MRLS approximation of RLS",
        equations="(3.43)/(3.44), RLS lambda = 0.999, MRLS (3.45) and (3.46)",
        systems=(TransferFunction([1.0, -1 / 12], [1.0, -1 / 12, -1 / 12]),),
        switch_k=(),
        input=_periodic3,
        noise_std=0.01,
        noise_model="sensor",
        horizon=20_000,
        first_k=1,
        theta0_value=0.0,
        P0_scale=100.0,
        configs=(
            crf_config("rls", 0.999, "RLS with lambda = 0.999 (CRF (3.3)-(3.4))"),
            mrls_config("mrls-3.45", "(3.45)", 0.99998, 1.001, 0.001, 1e-7, 0.999, 1.0, infeasible=False),
            mrls_config("mrls-3.46", "(3.46)", 0.999998, 1.001, 0.001, 1.0, 0.999, 1.0, infeasible=True),
            mrls_config(
                "mrls-3.46@sigma0",
                "(3.46)",
                0.999998,
                1.001,
                0.001,
                1.0,
                0.999,
                1.0,
                infeasible=True,
                P0_bound="sigma(0) (3.14)",
            ),  # fmt: skip
        ),
        choices={
            **_CH3_CHOICES,
            "horizon": "20,000 samples (the figures are missing; the text names no horizon)",
            "noise_model": "'sensor': 'the measurement of the output is corrupted by noise' with standard "
            "deviation 0.01, and the regressor is built from the measured outputs (implementation note, 2.1.2)",
        },
        notes=(
            "the text attributes both parameter sets to Figure 3.1 ('With these parameters, Figure 3.1 shows the "
            "difference'); by the captions the (3.46) run is Figure 3.2",
            "for (3.45) the text states sigma(0) = 1.011e4; (3.14) gives (0.001 + sqrt(1e-6 + 4e-10)) / 2e-7 "
            "= 1.0001e4",
            "(3.45) satisfies Theorem 3.1's hypotheses with P_0 = 100 I (alpha = 0.99998 < alpha_bar = 0.9999999 "
            "by (3.13)); (3.46) does not: alpha = 0.999998 > alpha_bar = 0.9678, and P_0 = 100 I exceeds "
            "sigma(0) = 0.0321 (3.16), so its configuration opts out with check_feasible=False",
            _MRLS_P0_NOTE.format(eq="(3.46)", fig="Figure 3.2", key="mrls-3.46@sigma0"),
        ),
    )


def _example2() -> Scenario:
    return Scenario(
        name="example2",
        title="Example 2 (section 3.9): sudden change of parameters",
        equations="(3.47)/(3.48), RLS lambda = 0.999, EFRA (3.49), MRLS (3.50)",
        systems=(_G347_1, _G347_2),
        switch_k=(50_001,),
        input=_periodic3,
        noise_std=0.0,
        noise_model="sensor",
        horizon=100_000,
        first_k=1,
        theta0_value=0.0,
        P0_scale=100.0,
        configs=(
            crf_config("rls", 0.999, "RLS with lambda = 0.999 (CRF (3.3)-(3.4))"),
            efra_config("efra", "(3.49)", 0.375, 0.001, 1.2525, 0.05),
            efra_config("efra@nu", "(3.49)", 0.375, 0.001, 1.2525, 0.05, P0_bound="nu (3.7)"),
            mrls_config("mrls", "(3.50)", 0.991, 1.001, 0.001, 0.00001, 0.999, 1.0, infeasible=False),
        ),
        choices={
            **_CH3_CHOICES,
            "switch": "(3.47): G_1 for k <= 50000, G_2 for k > 50000: the first sample of G_2 is thesis k = 50001, "
            "data index j = 50000",
            "horizon": "100,000 samples: the change at the midpoint and 50,000 samples after it (the text reports "
            "reconvergence 'after approximately 20,000 steps'; the figure is missing)",
            "noise_model": "noise free ('the output measurement is noise free'): the noise models coincide",
        },
        notes=(
            "EFRA (3.49) satisfies (3.5) narrowly ((alpha - gamma)^2 + 4 beta delta = 0.390376 < (1 - alpha)^2 = "
            "0.390625) but P_0 = 100 I violates (3.8) (P_0 <= nu I, nu = 5.015 by (3.7)): its configuration opts "
            "out with check_feasible=False; MRLS (3.50) satisfies Theorem 3.1's hypotheses with P_0 = 100 I "
            "(alpha = 0.991 < alpha_bar = 0.99999, sigma(alpha) = 0.00101 <= 100 <= sigma(0) = 101.0)",
            _EFRA_P0_NOTE.format(eq="(3.49)", fig="Figure 3.3"),
        ),
    )


def _example3() -> Scenario:
    return Scenario(
        name="example3",
        title="Example 3 (section 3.10): sudden loss of persistency with sensor noise",
        equations="(3.51)/(3.52), RLS lambda = 0.999, EFRA (3.53), MRLS (3.54)-(3.55)",
        systems=(_G347_1,),
        switch_k=(),
        input=_example3_input,
        events=((5001, "u loses persistency (3.52)"),),
        noise_std=0.01,
        noise_model="sensor",
        horizon=20_000,
        first_k=1,
        theta0_value=0.0,
        P0_scale=100.0,
        configs=(
            crf_config("rls", 0.999, "RLS with lambda = 0.999 (CRF (3.3)-(3.4))"),
            efra_config("efra", "(3.53)", 0.375, 0.001, 1.2525, 0.05),
            efra_config("efra@nu", "(3.53)", 0.375, 0.001, 1.2525, 0.05, P0_bound="nu (3.7)"),
            mrls_config("mrls", "(3.54)-(3.55)", 0.991, 1.001, 0.001, 1.0, 0.999, 1.0, infeasible=True),
            mrls_config(
                "mrls@sigma0",
                "(3.54)-(3.55)",
                0.991,
                1.001,
                0.001,
                1.0,
                0.999,
                1.0,
                infeasible=True,
                P0_bound="sigma(0) (3.14)",
            ),  # fmt: skip
        ),
        choices={
            **_CH3_CHOICES,
            "horizon": "20,000 samples, so that both the text's k = 5000 and the caption's k = 10,000 lie inside "
            "(the figure is missing)",
            "input": "u(k) ~ N(0, 1) i.i.d. for k <= 5000 (as printed in (3.52)), sin(k/10) after",
            "noise_model": "'sensor': 'the measurement of the output is corrupted by noise' with standard "
            "deviation 0.01, regressor from the measured outputs (implementation note, 2.1.2)",
        },
        notes=(
            "(3.52) and the text switch the input at k = 5000 ('u suddenly loses persistency at k = 5000'); the "
            "caption of Figure 3.4 says 'Loss of persistency at k = 10,000'; the data follow (3.52)",
            "sin(k/10) is a single sinusoid: it excites at most 2 of the 4 parameter directions of the "
            "noise-free regressor, which is the loss of persistency; with the sensor noise model the noisy "
            "outputs keep a small excitation in every direction",
            "(3.53) repeats (3.49) and (3.54)-(3.55) differ from (3.50) only in delta = 1",
            "EFRA (3.53) with P_0 = 100 I violates (3.8) (P_0 <= nu I with nu = 5.015); MRLS (3.54)-(3.55) violates "
            "alpha < alpha_bar (alpha = 0.991 > 0.9678 by (3.13)) and (3.16) (P_0 = 100 I above sigma(0) = 0.0321): "
            "both configurations opt out with check_feasible=False",
            _EFRA_P0_NOTE.format(eq="(3.53)", fig="Figure 3.4"),
            _MRLS_P0_NOTE.format(eq="(3.54)-(3.55)", fig="Figure 3.4", key="mrls@sigma0"),
        ),
    )


def _sec47(noisy: bool) -> Scenario:
    law = WindowedResidual(eta=1.0, gamma=5.0, tau=10) if noisy else SaturatedResidual(eta=1.0, gamma=1.0)
    vrf_label = (
        "VRF (4.11)-(4.13) with (4.29): eta = 1, gamma = 5, tau = 10"
        if noisy
        else "VRF (4.11)-(4.13) with (4.28): eta = gamma = 1"
    )
    choices = {
        **_CH46_CHOICES,
        "switch": "(4.27): G_1 for k < 100, G_2 for k >= 100: the first sample of G_2 is k = 100",
        "horizon": "200 samples (the text compares the estimators 'at 200 samples'; the figure is missing)",
    }
    if noisy:
        choices["noise"] = (
            "'nu_k ~ N(0, 0.05)' read as variance 0.05 (standard deviation 0.2236), the usual N(mean, variance) "
            "notation; the thesis gives standard deviations elsewhere ('standard deviation sigma = 0.01')"
        )
        choices["noise_model"] = (
            "'sensor': 'the output corrupted by additive noise', regressor from the measured outputs "
            "(implementation note, 2.1.2)"
        )
        choices["E_tau"] = (
            "(4.29)'s E_tau implemented as printed: tau + 1 terms k - tau..k divided by tau; terms before k = 0 "
            "omitted (estimators.forgetting.WindowedResidual)"
        )
    else:
        choices["noise_model"] = "noise free: the noise models coincide"
    return Scenario(
        name="sec4.7-noisy" if noisy else "sec4.7",
        title="Section 4.7: abruptly changing parameters" + (", noisy output" if noisy else ", noise free"),
        equations="(4.27) with u_k ~ N(0, 1), "
        + ("noise N(0, 0.05), VRF (4.29)" if noisy else "VRF (4.28)")
        + ", CRF lambda = 0.99",
        systems=(_G427_1, _G427_2),
        switch_k=(100,),
        input=_gaussian,
        noise_std=float(np.sqrt(0.05)) if noisy else 0.0,
        noise_model="sensor",
        horizon=200,
        first_k=0,
        theta0_value=0.0,
        P0_scale=1.0,
        configs=(
            EstimatorConfig("vrf", vrf_label, "VRF", {"beta": law}),
            crf_config("crf", 0.99, "CRF (4.2)-(4.3) with lambda = 0.99"),
        ),
        choices=choices,
        notes=(_MSD_NOTE,),
    )


def _sec66() -> Scenario:
    eps = 0.1
    return Scenario(
        name="sec6.6",
        title="Section 6.6: abrupt loss and recovery of persistency with abruptly changing parameters",
        equations="(6.33)-(6.35), noise sigma = 0.025, CRF and VDF (6.28)-(6.30) lambda = 0.99, "
        "VRDF (6.31)-(6.32) with (6.36) gamma = eta = 1",
        systems=(_G427_1, _G427_2, _G633_3),
        switch_k=(200, 1201),
        input=_input_634,
        events=((100, "u loses persistency (6.34)"), (1001, "u persistent again (6.34)")),
        noise_std=0.025,
        noise_model="sensor",
        horizon=2000,
        first_k=0,
        theta0_value=0.0,
        P0_scale=1.0,
        configs=(
            crf_config("crf", 0.99, "RLS-CRF (6.23)-(6.24) with B_k = lambda^(-1/2) I, lambda = 0.99 (as CRF)"),
            EstimatorConfig(
                "vdf",
                f"RLS-VDF: matrix forgetting (6.23)-(6.24) with B_k by (6.28)-(6.30), lambda = 0.99, eps = {eps:g}",
                "MatrixForgetting",
                {"B": Lazy("estimators.matrix:VDF", {"lam": 0.99, "eps": eps})},
            ),
            EstimatorConfig(
                "vrdf",
                "RLS-VRDF: matrix forgetting (6.23)-(6.24) with B_k by (6.31)-(6.32), beta_k by (6.36) "
                f"eta = gamma = 1, tau = 10, eps = {eps:g}",
                "MatrixForgetting",
                {
                    "B": Lazy(
                        "estimators.matrix:VRDF",
                        {"beta": WindowedResidual(eta=1.0, gamma=1.0, tau=10), "eps": eps},
                    )
                },
            ),
        ),
        choices={
            **_CH46_CHOICES,
            "switch": "(6.33): G_1 for k < 200, G_2 for 200 <= k <= 1200, G_3 for k > 1200: changes at k = 200 "
            "and k = 1201",
            "horizon": "2000 samples: 800 after the second change (the figure is missing)",
            "tau": "(6.36)'s window tau is not given for section 6.6: tau = 10, the value of section 4.7",
            "eps": f"VDF/VRDF's eps is not given ('larger than the noise-to-signal ratio'): eps = {eps:g}; the "
            "sensor noise (sigma = 0.025) enters two entries of phi_k independently, so its component along any unit "
            "direction of phi_k has standard deviation at most 0.025, and eps is four of those",
            "noise_model": "'sensor': 'the output is corrupted with additive Gaussian white noise', regressor from "
            "the measured outputs (implementation note, 2.1.2)",
            "crf": "RLS-CRF is run as CRF (3.3)-(3.4), which Corollary 2 with B_k = lambda^(-1/2) I equals",
        },
        notes=(
            _MSD_NOTE,
            "the text says the parameters change again 'at 1200 samples' but (6.33) keeps G_2 for k <= 1200; the "
            "data follow (6.33) (first sample of G_3 at k = 1201)",
            "(6.31) lets i run over 1, ..., p, but psi_k = phi_k U_k has n columns and D_k is n x n: i = 1, ..., n",
        ),
    )


SCENARIOS: dict[str, Scenario] = {
    s.name: s for s in (_example1(), _example2(), _example3(), _sec47(False), _sec47(True), _sec66())
}


def scenario(name: str) -> Any:
    """The named scenario (:data:`SCENARIOS`, or a chapter-8 :data:`SGD_SCENARIOS` one); an unknown name raises
    :class:`~estimators.errors.InputError` listing the valid ones."""
    try:
        return SCENARIOS[name]
    except (KeyError, TypeError):
        pass
    try:
        return SGD_SCENARIOS[name]
    except (KeyError, TypeError):
        raise InputError("scenario", f"one of {', '.join([*SCENARIOS, *SGD_SCENARIOS])}", repr(name)) from None


def _document_scenarios() -> str:
    text = [
        "",
        "",
        "The scenarios (generated from :data:`SCENARIOS`)",
        "-------------------------------------------------",
        "",
    ]
    every: list[Scenario | SGDScenario] = [*SCENARIOS.values(), *SGD_SCENARIOS.values()]
    for sc in every:
        text += ["::", ""] + ["    " + line for line in sc.describe().splitlines()] + [""]
    return "\n".join(text)


if __doc__ is not None:
    __doc__ += _document_scenarios()

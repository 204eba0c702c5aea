"""Hypothesis strategies of whole conformance cases (:class:`oracles.conformance.cases.Case`).

* :func:`cases` -- a whole case for an algorithm (what :func:`oracles.check` fuzzes), with labels
  naming the kinds drawn, built from the strategies of :mod:`oracles.strategies`;
* :func:`case_modes` -- the kinds of case it draws, with their weights;
* :func:`scenario_problems` -- the thesis's scenarios of ``estimators.scenarios`` as cases.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from hypothesis import strategies as st

from oracles.conformance.cases import Case
from oracles.strategies import (
    REGRESSOR_KINDS,
    efra_parameters,
    forgetting_factors,
    forgetting_laws,
    forgetting_matrices,
    forgetting_rates,
    initial_covariances,
    log_uniform,
    mrls_parameters,
    power_of_two_in,
    regressors,
    singular_R_problems,
    spd_in,
    step_sizes,
    vdf_rules,
    vrdf_rules,
    windows,
)

__all__ = ["cases", "case_modes", "scenario_problems", "LONG_ALGORITHMS"]


LONG_ALGORITHMS = ("rls", "crf", "vrf", "sgd")


def case_modes(algorithm: str, *, laws: bool = True, rules: bool = True, scenarios: bool = True) -> dict[str, int]:
    """The kinds of case :func:`cases` draws for an algorithm, with their weights: ``"generic"``
    (VRF: ``"schedule"``, matrix: ``"sequence"``), the forgetting laws ``"saturated"``,
    ``"windowed"``, ``"power"`` (VRF), the rules ``"vdf"``, ``"vrdf"`` and exactly singular
    ``"singular-R"`` (matrix), and ``"scenario"`` (the thesis's examples)."""
    out: dict[str, int] = {}
    for m in _modes(algorithm, laws, rules, scenarios):
        out[m] = out.get(m, 0) + 1
    return out


def _modes(alg: str, laws: bool, rules: bool, scenarios: bool) -> list[str]:
    """The kinds of case, drawn first (so that hypothesis explores each of them; it shrinks toward
    the first).  Repetition weights the generic kind."""
    base = {
        "vrf": ["schedule"] * 3 + (["saturated", "windowed", "windowed", "power"] if laws else []),
        "matrix": ["sequence"] * 3 + (["vdf", "vrdf"] if rules else []) + ["singular-R"],
    }.get(alg, ["generic"] * 6)
    if scenarios:
        try:
            pairs = [pr for pr in _scenario_configs(alg) if laws or not _scenario_uses_objects(pr)]
        except ImportError:
            pairs = []
        if pairs:
            base = base + ["scenario"]
    return base


def _residual_scale(phis: np.ndarray, ys: np.ndarray, theta0: np.ndarray) -> float:
    """Median size of the residuals ``y_k - phi_k theta_0`` (1 when they vanish)."""
    if not phis.shape[0]:
        return 1.0
    r = np.linalg.norm(ys - np.einsum("kpn,n->kp", phis, theta0), axis=-1)
    m = float(np.median(r))
    return m if m > 0 and np.isfinite(m) else 1.0


def _window_hessians(phis: np.ndarray, window: Any) -> np.ndarray:
    K = phis.shape[0]
    lmax = np.zeros(K)
    for k in range(K):
        lk = min(int(window), k) if np.ndim(window) == 0 else int(np.asarray(window)[k])
        Phi = phis[k - lk : k + 1]
        A = np.einsum("ipn,ipm->nm", Phi, Phi)
        lmax[k] = float(np.linalg.eigvalsh(A)[-1]) if np.any(A) else 0.0
    return lmax


@st.composite
def cases(
    draw: st.DrawFn,
    algorithm: str,
    *,
    n: tuple[int, int] = (1, 4),
    p: tuple[int, int] = (1, 3),
    length: tuple[int, int] = (1, 120),
    long_horizon: int = 10_000,
    long_every: int = 64,
    max_cond: float = 1e12,
    laws: bool = True,
    rules: bool = True,
    scenarios: bool = True,
    mode: str | None = None,
    profile: Any = None,
) -> Any:
    """A :class:`oracles.conformance.cases.Case` for ``algorithm`` reaching where implementations break.

    Regressors of every kind of :func:`regressors` (persistent, losing excitation, rank-deficient,
    tiny ``1e-8``, huge ``1e8``, zero), ``p >= 2``, ``P_0`` with ``kappa`` up to ``max_cond``,
    true parameters that may switch at a step, noise, and per algorithm: ``lam`` near 0, near 1
    and exactly 1 (CRF); ``beta_k`` sequences up to 10 and below 1, or a forgetting law (VRF);
    parameters inside, near and outside the feasible sets with ``P_0`` at the bounds (EFRA, MRLS;
    EFRA has p = 1); ``B_k`` of every kind of :func:`forgetting_matrices`, exactly singular
    ``R_k`` (:func:`singular_R_problems`), weights ``Q_k``, VDF/VRDF rules (matrix); step sizes
    within and beyond (8.14) and windows (SGD).  About one case in ``long_every`` is long,
    ``min(1000, long_horizon) .. long_horizon`` steps (RLS, CRF, VRF, SGD; n <= 3, p <= 2, mild
    forgetting so the reference can be certified).  With ``scenarios``, about one case in eight is a thesis scenario
    (:func:`scenario_problems`) for the algorithm.  Shrinks toward one parameter, one output, a
    short horizon and the first kind of each choice.

    ``mode`` fixes the kind of case (one of :func:`case_modes`); by default it is drawn first.
    A ``profile`` (:class:`oracles.conformance.profiles.Profile`) restricts ``n``, ``p``, ``P_0`` and
    ``theta_0`` (``"scaled-identity"``: ``2^j I``; ``"diagonal"``; ``"zero"``); a scenario or an
    exactly singular problem outside it is replaced by a generic case.
    """
    alg = algorithm
    labels: list[str] = []
    P0_kind = getattr(profile, "P0", "any")
    theta0_kind = getattr(profile, "theta0", "any")
    if profile is not None:
        n = (max(n[0], profile.n[0]), min(n[1], profile.n[1]))
        p = (max(p[0], profile.p[0]), min(p[1], profile.p[1]))
        if n[0] > n[1] or p[0] > p[1]:
            n, p = profile.n, profile.p
    if mode is None:
        mode = draw(st.sampled_from(_modes(alg, laws, rules, scenarios)))
    base = {"vrf": "schedule", "matrix": "sequence"}.get(alg, "generic")
    if mode == "scenario":
        c = draw(scenario_problems(alg, horizon=(max(1, length[0]), max(2, length[1])), laws=laws))
        if profile is None or not profile.contains(c):
            return c
        mode = base
    if mode == "singular-R":
        sp = draw(singular_R_problems())
        lab = ["singular-R" if min(sp["ranks"]) < sp["theta0"].shape[0] else "dyadic-R"]
        c = Case(alg, sp["theta0"], sp["P0"], sp["phis"], sp["ys"], {"B": sp["B"], "Q": None}, tuple(lab))
        if profile is None or not profile.contains(c):
            return c
        mode = base
    long = (
        bool(long_horizon)
        and alg in LONG_ALGORITHMS
        and mode in ("generic", "schedule")
        and draw(st.integers(0, long_every - 1)) == long_every - 1
    )
    nn = draw(st.integers(*n)) if not long else draw(st.integers(n[0], max(n[0], min(3, n[1]))))
    p_long = (p[0], max(p[0], min(2, p[1])))
    pp = 1 if alg == "efra" else (draw(st.integers(*p)) if not long else draw(st.integers(*p_long)))
    if long:
        K = draw(st.integers(min(long_horizon, 1000), long_horizon))
    else:  # half of the horizons in the upper half of the range, where errors have accumulated
        K = draw(st.one_of(st.integers(*length), st.integers(max(length[0], length[1] // 2), length[1])))
    kinds = REGRESSOR_KINDS if not long else ("pe", "losing-pe")
    reg = draw(regressors(nn, p=pp, length=(K, K), kinds=kinds))
    phis = reg.phis
    labels += [reg.kind] + (["p>=2"] if pp >= 2 else []) + (["long"] if long else [])
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    th_scale = draw(st.one_of(st.just(1.0), log_uniform(1e-3, 1e3)))
    truth = rng.standard_normal(nn) * th_scale
    thetas = np.broadcast_to(truth, (K, nn)).copy()
    if K > 2 and draw(st.booleans()):
        at = int(rng.integers(1, K))
        thetas[at:] = rng.standard_normal(nn) * th_scale * draw(st.floats(0.5, 10.0))
        labels.append("switch")
    sigma = draw(st.one_of(st.just(0.0), log_uniform(1e-6, 1.0)))
    ys = np.einsum("kpn,kn->kp", phis, thetas) + sigma * th_scale * rng.standard_normal((K, pp))
    if theta0_kind == "zero":
        theta0 = np.zeros(nn)
    else:
        theta0 = draw(st.one_of(st.just(np.zeros(nn)), st.just(rng.standard_normal(nn) * th_scale)))
    params: dict[str, Any] = {}
    P0: np.ndarray | None
    if alg in ("rls", "crf", "vrf", "matrix"):
        P0 = draw(initial_covariances(nn, P0_kind, max_cond=max_cond if not long else 1e6))
        cond = float(np.linalg.cond(P0))
        labels.append(f"kappa~1e{int(np.log10(max(cond, 1.0)))}")
    if alg == "crf":
        lam = draw(forgetting_factors(1e-6)) if not long else draw(st.floats(0.98, 1.0))
        params["lam"] = lam
        labels.append("lam=1" if lam == 1.0 else "lam~1" if lam > 0.99 else "lam~0" if lam < 1e-2 else "lam")
    elif alg == "vrf":
        if mode in ("saturated", "windowed", "power"):
            law = draw(forgetting_laws(_residual_scale(phis, ys, theta0), kinds=(mode,)))
            params["beta"] = law
            labels.append(type(law).__name__)
        else:
            lo = 1.0 if long or draw(st.booleans()) else 0.5
            hi = 1.05 if long else 10.0
            b = draw(forgetting_rates(K, min_beta=lo, max_beta=hi))
            params["beta"] = b
            labels.append("beta<1" if b.min() < 1 else "beta>=5" if b.max() >= 5 else "beta")
    elif alg in ("efra", "mrls"):
        ps = draw(efra_parameters() if alg == "efra" else mrls_parameters())
        params.update(ps.values)
        labels += [ps.region] + ([ps.aim] if ps.aim else [])
        if ps.violated:
            labels.append("infeasible")
        v = ps.values
        if alg == "efra":
            from estimators.efra import bounds

            lo_b, hi_b = bounds(v["alpha"], v["gamma"], v["beta"], v["delta"])
        else:
            from estimators.mrls import sigma as _sigma

            lo_b, hi_b = (
                _sigma(v["alpha"], v["gamma"], v["beta"], v["delta"]),
                _sigma(0.0, v["gamma"], v["beta"], v["delta"]),
            )
        ok_bounds = bool(np.isfinite(lo_b) and np.isfinite(hi_b) and 0 < lo_b <= hi_b < 1e150)
        if ok_bounds and draw(st.integers(0, 3)) > 0 and P0_kind == "scaled-identity":
            c = power_of_two_in(float(lo_b), float(hi_b))
            P0 = c * np.eye(nn)
            if not lo_b <= c <= hi_b:
                labels.append("P0-outside")
        elif ok_bounds and draw(st.integers(0, 3)) > 0:
            reg_p0 = "outside" if draw(st.integers(0, 4)) == 0 else "inside"
            P0 = draw(spd_in(nn, float(lo_b), float(hi_b), reg_p0, rotate=P0_kind == "any"))
            if reg_p0 == "outside":
                labels.append("P0-outside")
        else:
            P0 = draw(initial_covariances(nn, P0_kind, max_cond=1e6))
            labels.append("P0-free")
        if alg == "mrls":
            if draw(st.booleans()):
                params["eps"], params["eta"] = draw(log_uniform(1e-3, 10.0)), draw(st.floats(0.1, 2.0))
            else:
                params["eps"] = rng.uniform(1e-2, 2.0, K)
                params["eta"] = rng.uniform(0.1, 1.5, K)
                labels.append("eps_k,eta_k")
    elif alg == "matrix":
        scale = float(np.sqrt(np.mean(phis * phis))) if phis.size else 1.0
        if mode in ("vdf", "vrdf"):
            rs = _residual_scale(phis, ys, theta0)
            rule = draw(vdf_rules(max(scale, 1e-300)) if mode == "vdf" else vrdf_rules(max(scale, 1e-300), rs))
            if not laws and hasattr(rule, "beta") and not isinstance(rule.beta, float):
                rule = type(rule)(2.0, rule.eps)
            params["B"] = rule
            labels.append(type(rule).__name__)
        else:
            B, kind = draw(forgetting_matrices(nn, K))
            params["B"] = B
            labels.append(f"B:{kind}")
        params["Q"] = None
        if draw(st.integers(0, 3)) == 0:
            G = rng.standard_normal((K, pp, pp))
            params["Q"] = G @ np.swapaxes(G, 1, 2) + 0.5 * np.eye(pp)
            labels.append("Q_k")
    elif alg == "sgd":
        P0 = None
        window = draw(windows(K)) if not long else draw(st.integers(0, 3))
        lmax = _window_hessians(phis, window)
        mu, kind = draw(step_sizes(lmax))
        if long and kind == "beyond":
            mu = 0.5 / max(float(np.max(lmax)), 1e-300)
        if not rules and not isinstance(mu, float | np.ndarray):
            mu = 0.5 / max(float(np.max(lmax)), 1e-300)
        params["mu"] = mu
        params["window"] = window
        labels += [f"mu:{kind}", "window_k" if np.ndim(window) else f"window={int(window)}"]
        if draw(st.integers(0, 4)) == 0:
            G = rng.standard_normal((pp, pp))
            params["weights"] = G @ G.T + 0.5 * np.eye(pp)
            labels.append("weights")
    return Case(alg, theta0, P0, phis, ys, params, tuple(labels))


def _scenario_uses_objects(pair: tuple[str, str]) -> bool:
    from estimators import scenarios

    cfg = scenarios.scenario(pair[0]).estimators()[pair[1]]
    return any(hasattr(v, "build") or hasattr(v, "start") for v in cfg.params.values())


_SCENARIO_CLASSES = {
    "CRF": "crf",
    "RLS": "rls",
    "VRF": "vrf",
    "EFRA": "efra",
    "MRLS": "mrls",
    "MatrixForgetting": "matrix",
}


def _scenario_configs(algorithm: str | None) -> list[tuple[str, str]]:
    """``(scenario, configuration key)`` pairs of ``estimators.scenarios`` whose estimator is ``algorithm``."""
    from estimators import scenarios

    out = []
    for name, sc in scenarios.SCENARIOS.items():
        for key, cfg in sc.estimators().items():
            alg = _SCENARIO_CLASSES.get(cfg.cls.rpartition(":")[2])
            if alg is not None and (algorithm is None or alg == algorithm) and cfg.available() is None:
                out.append((name, key))
    return out


@st.composite
def scenario_problems(
    draw: st.DrawFn, algorithm: str | None = None, horizon: tuple[int, int] = (10, 400), laws: bool = True
) -> Any:
    """The thesis's scenarios (``estimators.scenarios.SCENARIOS``) as :class:`oracles.conformance.cases.Case`
    objects: one of a scenario's estimator configurations (optionally only those of
    ``algorithm``; without ``laws``, only configurations of numbers) on a seeded prefix of its
    data, with the configuration's ``P_0``.  Labels:
    ``"scenario:<name>"``, ``"config:<key>"``."""
    from estimators import scenarios

    pairs = [pr for pr in _scenario_configs(algorithm) if laws or not _scenario_uses_objects(pr)]
    if not pairs:
        raise ValueError(f"no scenario configuration for {algorithm!r}")
    name, key = draw(st.sampled_from(pairs))
    sc = scenarios.scenario(name)
    cfg = sc.estimators()[key]
    K = draw(st.integers(*horizon))
    data = sc.generate(seed=draw(st.integers(0, 1000)), horizon=max(K, 1))
    phis = np.asarray(data.phis, dtype=float)[:K]
    ys = np.asarray(data.ys, dtype=float)[:K]
    alg = _SCENARIO_CLASSES[cfg.cls.rpartition(":")[2]]
    params = {k: (v.build() if hasattr(v, "build") else v) for k, v in cfg.params.items() if k != "check_feasible"}
    if alg == "vrf" and not hasattr(params.get("beta"), "start"):
        params["beta"] = np.full(K, float(params.get("beta", 1.0)))
    if alg == "matrix":
        params.setdefault("Q", None)
    P0 = np.asarray(cfg.initial_P(sc.P0), dtype=float)
    return Case(alg, np.asarray(sc.theta0, dtype=float), P0, phis, ys, params, (f"scenario:{name}", f"config:{key}"))

"""``ltf simulate``: run a scenario of the thesis and report the parameter error and reconvergence.

``ltf simulate SCENARIO [--estimators rls,efra,...] [--seed S] [--horizon K] [--plot FILE.png]``
runs the thesis's estimator configurations of a scenario (:mod:`estimators.scenarios`) on its
data and prints, per estimator, the relative parameter error ``||theta_k - theta_k^true|| /
||theta_k^true||`` at chosen steps and the number of steps to converge initially and to reconverge
after each parameter change, under the criterion of
:class:`estimators.systems.ReconvergenceCriterion` (printed with the results).  ``--plot`` draws
``theta_k`` against the true values and the eigenvalues of ``P_k`` (log scale) per estimator, as
the thesis's figures do.

:func:`run_scenario` is the same computation as a library function (the claims engine uses it).

Chapter 8's examples (``ch8-example2`` .. ``ch8-example4``, :data:`estimators.scenarios.SGD_SCENARIOS`)
run :class:`estimators.SGD` with each step-size configuration of the example (the printed one and
labelled variants) and report the error ``||x_k - x*||`` against the bound of Propositions 8 and 10,
``prod_{j} q_j ||x_0 - x*||`` with ``q_j`` the norm of the product of the error maps ``I - mu_k A_k``
over the block ``U_j`` of the example's partition, and the step sizes ``mu_k`` against the (8.14)
bound ``1/lambda_max(A_k)``; ``--plot`` draws both (:func:`run_sgd_scenario`, :func:`plot_sgd`).

Exit codes: 0 success; 1 an estimator that was asked for is not available in this installation
(or none is); 2 bad usage (unknown scenario or estimator, bad option values, an option that does not
apply, a ``--plot`` path that cannot be written -- checked before the run), one line.  Caps:
``--horizon`` at most :data:`MAX_HORIZON` samples (twice the longest printed horizon), ``--hold`` at
most the horizon.
"""

from __future__ import annotations

import argparse
import math
import sys
import warnings
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

__all__ = [
    "add_arguments",
    "main",
    "run_scenario",
    "ScenarioRun",
    "EstimatorRun",
    "report_steps",
    "plot",
    "SGDRun",
    "SGDScenarioRun",
    "run_sgd_scenario",
    "print_sgd_report",
    "plot_sgd",
    "MAX_HORIZON",
]

#: Longest run of ``--horizon`` (twice the longest horizon of the thesis's scenarios, example 2's 100,000).
MAX_HORIZON = 200_000


@dataclass(frozen=True)
class EstimatorRun:
    """One estimator's run on a scenario's data."""

    key: str
    label: str
    trajectory: Any  # estimators.Trajectory
    errors: np.ndarray  # relative parameter error per step, (K+1,)
    convergence: tuple[Any, ...]  # estimators.systems.Convergence per segment
    bounds: list[tuple[str, float]]
    violated: list[str] | None  # hypotheses of the theorem broken by the configuration (None: unknown)
    P0: np.ndarray | None = None  # the initial covariance this run started from

    @property
    def diverged_at(self) -> int | None:
        return self.trajectory.diverged_at


@dataclass(frozen=True)
class ScenarioRun:
    """A scenario's data, the runs of its estimators, and the criterion used."""

    scenario: Any  # estimators.scenarios.Scenario
    data: Any  # estimators.scenarios.ScenarioData
    runs: list[EstimatorRun]
    skipped: dict[str, str]  # key -> why the configuration is unavailable
    criterion: Any  # estimators.systems.ReconvergenceCriterion


class UsageError(ValueError):
    """Bad command-line input (exit code 2)."""


class UnavailableError(RuntimeError):
    """An estimator that was asked for cannot be built here (exit code 1)."""


def run_scenario(
    name: str,
    keys: list[str] | None = None,
    *,
    seed: int = 0,
    horizon: int | None = None,
    noise: bool | float = True,
    criterion: Any = None,
) -> ScenarioRun:
    """Generate a scenario's data and run its estimator configurations.

    Parameters
    ----------
    name : str
        A key of :data:`estimators.scenarios.SCENARIOS`.
    keys : list of str, optional
        Estimator configurations to run (default: all of the scenario's, skipping those whose
        classes are not available and recording why in ``skipped``).  A key that is asked for but
        unavailable raises :class:`UnavailableError`.
    seed, horizon, noise
        As in :meth:`Scenario.generate`.
    criterion : ReconvergenceCriterion, optional

    Raises
    ------
    UsageError
        Unknown scenario or estimator key (the message lists the valid ones), bad seed/horizon.
    UnavailableError
        An estimator that was asked for is not importable here, or none is.
    """
    from estimators import run
    from estimators.errors import InputError
    from estimators.scenarios import SGD_SCENARIOS, scenario
    from estimators.systems import ReconvergenceCriterion, relative_error

    try:
        sc = scenario(name)
    except InputError as exc:
        raise UsageError(
            f"unknown scenario {name!r}; valid scenarios: {exc.expected.removeprefix('one of ')}"
        ) from None
    if name in SGD_SCENARIOS:
        raise UsageError(f"{name!r} is a chapter-8 (SGD) scenario: run it with run_sgd_scenario")
    configs = sc.estimators()
    explicit = keys is not None
    wanted = list(configs) if keys is None else keys
    unknown = [k for k in wanted if k not in configs]
    if unknown:
        raise UsageError(
            f"unknown estimator(s) {', '.join(map(repr, unknown))} for scenario {name!r}; valid: {', '.join(configs)}"
        )
    if not wanted:
        raise UsageError(f"no estimator given; valid for scenario {name!r}: {', '.join(configs)}")
    skipped = {}
    for k in wanted:
        why = configs[k].available()
        if why is not None:
            skipped[k] = why
    if explicit and skipped:
        raise UnavailableError("; ".join(f"{k}: {why}" for k, why in skipped.items()))
    if len(skipped) == len(wanted):
        raise UnavailableError("no estimator of this scenario is available: " + "; ".join(skipped.values()))
    crit = criterion or ReconvergenceCriterion()
    try:
        data = sc.generate(seed=seed, horizon=horizon, noise=noise)
    except InputError as exc:
        raise UsageError(str(exc)) from None
    runs = []
    for k in wanted:
        if k in skipped:
            continue
        cfg = configs[k]
        P0 = cfg.initial_P(sc.P0)  # the scenario's P_0, or a documented variant's
        est = cfg(sc.theta0, P0)
        traj = run(est, data.phis, data.ys, on_divergence="flag")
        truth = data.theta_true[: traj.theta.shape[0]]
        errors = np.full(data.theta_true.shape[0], np.nan)
        errors[: truth.shape[0]] = relative_error(traj.theta, truth)
        conv = crit(errors, data.changes)  # = reconvergence(theta, theta_true, changes, crit), NaN after a divergence
        runs.append(EstimatorRun(k, cfg.label, traj, errors, conv, cfg.covariance_bounds(), cfg.violated(P0), P0))
    return ScenarioRun(sc, data, runs, skipped, crit)


def report_steps(K: int, changes: tuple[int, ...], events: tuple[int, ...] = ()) -> list[int]:
    """Steps of the error table: per segment ``s, s+1, s+10, s+100, ...`` and its last step; likewise after events."""
    bounds = [0, *changes, K + 1]
    steps: set[int] = set()
    for s, e in zip(bounds, bounds[1:]):
        starts = [s] + [v for v in events if s < v < e]
        for a in starts:
            steps.add(a)
            d = 1 if a == s else 10
            while a + d < e:
                steps.add(a + d)
                d *= 10
        steps.add(e - 1)
    return sorted(steps)


def _scaled_identity(c: float) -> str:
    return "I" if c == 1 else f"{c:g} I"


def _fmt_err(v: float) -> str:
    if not np.isfinite(v):
        return "diverged"
    return f"{v:.3g}" if v >= 1e-3 else f"{v:.2e}"


def _fmt_conv(c: Any, diverged_at: int | None) -> str:
    if c.steps is None:
        if diverged_at is not None and c.start <= diverged_at < c.end:
            return f"diverged at j={diverged_at}"
        return f"not within {c.available}"
    s = str(c.steps)
    if c.leaves is not None:
        s += f", leaves at j={c.leaves}"
    return s


def print_report(result: ScenarioRun, *, console: Any = None) -> None:
    """Print the scenario, the criterion and the two tables with rich."""
    from rich.console import Console
    from rich.markup import escape as esc
    from rich.table import Table

    con = console or Console(width=None if sys.stdout.isatty() else 120)
    sc, data = result.scenario, result.data
    K = data.horizon
    first_k = sc.first_k
    con.print(f"[bold]{esc(sc.title)}[/bold]  ({esc(sc.name)})")
    con.print(f"equations: {esc(sc.equations)}", highlight=False)
    noise = (
        f"Gaussian white, standard deviation {data.meta['noise_std']:.4g}, model '{sc.noise_model}' "
        f"({data.meta['noise_model_text']})"
        if data.meta["noise"]
        else "none"
    )
    con.print(
        esc(
            f"seed {data.meta['seed']}, horizon K = {K} samples (data index j = 0..{K - 1}, thesis k = j + {first_k}), "
            f"theta_0 = {sc.theta0_value:g}, P_0 = {_scaled_identity(sc.P0_scale)}; noise: {noise}"
        ),
        highlight=False,
    )
    changes = ", ".join(f"j = {c} (k = {c + first_k})" for c in data.changes) or "none"
    con.print(f"parameter changes: {changes}")
    for j, k, text in data.meta.get("events", []):
        con.print(f"event: {esc(text)} from j = {j} (k = {k})", highlight=False)
    con.print("[bold]choices where the thesis is silent[/bold] (ours, not the thesis's):")
    for key, text in sc.choices.items():
        con.print(f"  - {esc(key)}: {esc(text)}", highlight=False)
    if sc.notes:
        con.print("[bold]notes on the thesis[/bold]:")
        for text in sc.notes:
            con.print(f"  - {esc(text)}", highlight=False)
    con.print("[bold]estimators[/bold]:")
    for r in result.runs:
        extra = ""
        if r.violated:
            extra = " -- run with check_feasible=False; violates " + "; ".join(r.violated)
        elif r.violated is None:
            extra = " -- feasibility unknown"
        start = ""
        if r.P0 is not None and not np.array_equal(r.P0, sc.P0):
            start = f" [P_0 = {r.P0[0, 0]:.6g} I]"
        con.print(f"  - {esc(r.key)}: {esc(r.label + start + extra)}", highlight=False)
    for k, why in result.skipped.items():
        con.print(f"  - {esc(k)}: [yellow]skipped[/yellow], {esc(why)}", highlight=False)

    con.print("[bold]relative parameter error[/bold] ||theta_j - theta_j^true|| / ||theta_j^true||:", highlight=False)
    t = Table()
    t.add_column("step j", justify="right")
    t.add_column("thesis k", justify="right")
    t.add_column("segment")
    for r in result.runs:
        t.add_column(r.key, justify="right")
    bounds = [0, *data.changes, K + 1]
    events = {j: text for j, _, text in data.meta.get("events", [])}
    for j in report_steps(K, data.changes, tuple(events)):
        seg = max(i for i, b in enumerate(bounds[:-1]) if b <= j)
        label = "initial" if seg == 0 else f"after change {seg}"
        if j in events:
            label += f"; {events[j]}"
        t.add_row(str(j), str(j + first_k), label, *(_fmt_err(r.errors[j]) for r in result.runs))
    con.print(t)

    con.print(f"[bold]criterion[/bold]: {esc(result.criterion.describe())}", highlight=False)
    con.print("[bold]steps to converge[/bold] (initial) [bold]and to reconverge[/bold] after each change:")
    t2 = Table()
    t2.add_column("segment")
    for r in result.runs:
        t2.add_column(r.key, justify="right")
    for i, (s, e) in enumerate(zip(bounds, bounds[1:])):
        name = f"initial (j 0..{e - 1})" if i == 0 else f"change {i} at j={s}, k={s + first_k} (j {s}..{e - 1})"
        t2.add_row(name, *(_fmt_conv(r.convergence[i], r.diverged_at) for r in result.runs))
    con.print(t2)

    con.print("[bold]final state[/bold]:")
    t3 = Table()
    for col in ("estimator", "final relative error", "eig P_K min", "eig P_K max", "diverged at"):
        t3.add_column(col, justify="left" if col == "estimator" else "right")
    for r in result.runs:
        ev = r.trajectory.eigvals_P()[-1]
        d = r.diverged_at
        t3.add_row(
            r.key,
            _fmt_err(r.errors[r.trajectory.steps]),
            f"{ev[0]:.3g}",
            f"{ev[-1]:.3g}",
            "-" if d is None else f"j = {d}",
        )
    con.print(t3)


def _envelope(x: np.ndarray, v: np.ndarray, points: int = 2000) -> tuple[np.ndarray, np.ndarray]:
    """Decimate a long series for drawing without aliasing: per bin, its minimum and maximum.

    ``v`` is ``(T,)`` or ``(T, m)``; returns ``x`` and ``v`` with two samples per bin (the bin's
    first abscissa twice), so oscillations faster than the bins show as a filled band, as a
    full-resolution plot would draw them.
    """
    T = v.shape[0]
    stride = math.ceil(T / points)
    if stride <= 1:
        return x, v
    nb = T // stride
    head = v[: nb * stride].reshape((nb, stride) + v.shape[1:])
    with np.errstate(all="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # all-NaN bins after a divergence
        lo, hi = np.nanmin(head, axis=1), np.nanmax(head, axis=1)
    vv = np.stack([lo, hi], axis=1).reshape((2 * nb,) + v.shape[1:])
    xx = np.repeat(x[: nb * stride : stride], 2)
    return np.concatenate([xx, x[nb * stride :]]), np.concatenate([vv, v[nb * stride :]])


def persistency_spans(result: ScenarioRun) -> list[tuple[float, float, bool]]:
    """``(start, end, persistent)`` intervals of thesis time from the scenario's events that say where the input
    loses persistency and where it is persistent again (Figure 6.1 shades them green and red); empty when the
    scenario has no such events."""
    data, sc = result.data, result.scenario
    k0, k1 = sc.first_k, sc.first_k + data.horizon
    marks = []
    for _, k_, text in data.meta.get("events", []):
        t = text.lower()
        if "loses persistency" in t:
            marks.append((k_, False))
        elif "persistent again" in t:
            marks.append((k_, True))
    if not marks:
        return []
    spans, start, state = [], k0, not marks[0][1]
    for k_, persistent in sorted(marks):
        spans.append((start, k_, state))
        start, state = k_, persistent
    spans.append((start, k1, state))
    return [(a, b, p) for a, b, p in spans if b > a]


def plot(result: ScenarioRun, path: str | Path) -> Path:
    """Draw ``theta_k`` against the true values and the eigenvalues of ``P_k`` (and ``B_k``) per estimator.

    Long runs are drawn through a min/max envelope per bin (:func:`_envelope`), so fast
    oscillations are not aliased away.  Changes are grey dotted lines, events (loss or recovery of
    persistency) red dotted lines; EFRA/MRLS covariance bounds are dashed horizontal lines.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    data, sc = result.data, result.scenario
    runs = result.runs
    has_B = any("B" in r.trajectory.extras for r in runs)
    ncols = 3 if has_B else 2
    spans = persistency_spans(result)
    rows = len(runs) + (1 if spans else 0)  # with persistency events: a last row with the input and output (Figure 6.1)
    fig, axes = plt.subplots(rows, ncols, figsize=(5.2 * ncols, 3.0 * rows + 0.6), squeeze=False)
    K = data.horizon
    kk = np.arange(K + 1) + sc.first_k
    n = data.theta_true.shape[1]
    colors = [f"C{i}" for i in range(n)]
    xt, vt = _envelope(kk, data.theta_true)
    if spans:
        io = axes[-1]
        for ax_ in io:
            ax_.axis("off")
        mid = io[len(io) // 2]
        mid.axis("on")
        xs = np.arange(data.horizon) + sc.first_k
        xu, vu = _envelope(xs, np.asarray(data.u, dtype=float))
        xy, vy = _envelope(xs, np.asarray(data.ys, dtype=float)[:, 0])
        mid.plot(xu, vu, lw=0.6, color="C0", label="u_k")
        mid.plot(xy, vy, lw=0.6, color="C1", label="y_k")
        mid.legend(fontsize=7, loc="upper right")
        mid.set_title("input u_k and output y_k", fontsize=9)
    for row, r in zip(axes, runs):
        th = r.trajectory.theta
        steps = th.shape[0]
        ax = row[0]
        xe, ve = _envelope(kk[:steps], th)
        for i in range(n):
            ax.plot(xe, ve[:, i], color=colors[i], lw=1.0)
            ax.plot(xt, vt[:, i], color=colors[i], lw=1.0, ls="--")
        ax.set_title(f"{r.key}: theta_k (dashed: true)", fontsize=9)
        ax2 = row[1]
        ev = np.maximum(r.trajectory.eigvals_P(), np.finfo(float).tiny)
        xe, ve = _envelope(kk[:steps], ev)
        for i in range(ev.shape[1]):
            ax2.semilogy(xe, ve[:, i], lw=1.0)
        for label, value in r.bounds:
            ax2.axhline(value, color="k", ls="--", lw=0.8)
            ax2.annotate(label, (kk[0], value), fontsize=7, va="bottom")
        ax2.set_title(f"{r.key}: eigenvalues of P_k", fontsize=9)
        if has_B:
            ax3 = row[2]
            if "B" in r.trajectory.extras:
                B = np.asarray(r.trajectory.extras["B"])
                eb = np.sort(np.linalg.eigvals(B).real, axis=-1) if B.ndim == 3 else B.reshape(B.shape[0], -1)
                xe, ve = _envelope(kk[: eb.shape[0]], eb)
                ax3.plot(xe, ve, lw=1.0)
                ax3.set_title(f"{r.key}: eigenvalues of B_k", fontsize=9)
            else:
                ax3.axis("off")
        if r.diverged_at is not None:
            for ax_ in row[:2]:
                ax_.annotate(
                    f"diverged at j = {r.diverged_at}",
                    (0.5, 0.5),
                    xycoords="axes fraction",
                    ha="center",
                    color="C3",
                    fontsize=9,
                )
    for row in axes:
        for ax_ in row:
            if not ax_.axison:
                continue
            for a, b, persistent in spans:  # Figure 6.1: persistently exciting in light green, lost in light red
                ax_.axvspan(a, b, color="#d8f0d0" if persistent else "#f6d6d6", zorder=0, lw=0)
            ax_.set_xlim(kk[0], kk[-1])
            ax_.set_xlabel("k")
            for c in data.changes:
                ax_.axvline(c + sc.first_k, color="0.5", ls=":", lw=0.8)
            for _, k_, _text in data.meta.get("events", []):
                ax_.axvline(k_, color="C3", ls=":", lw=0.8)
    marks = "grey dotted: parameter changes" + (
        "; red dotted: " + ", ".join(t for _, _, t in data.meta["events"]) if data.meta.get("events") else ""
    )
    if spans:
        marks += "; shaded: input persistently exciting (green) or not (red)"
    fig.suptitle(f"{sc.title} (seed {data.meta['seed']}, {K} samples)\n{marks}", fontsize=9)
    fig.tight_layout()
    return save_figure(fig, path)


# ---- chapter 8: sequential-cost gradient descent ------------------------------------------------------------------
@dataclass(frozen=True)
class SGDRun:
    """One step-size configuration's run on a chapter-8 scenario."""

    key: str
    label: str
    variant: str
    trajectory: Any  # estimators.Trajectory
    errors: np.ndarray  # ||x_k - x*||, (K+1,)
    mu: np.ndarray  # mu_k, (K,)
    bound: np.ndarray  # 1/lambda_max(A_k) of (8.14), (K,) (inf where A_k = 0)
    q: np.ndarray  # ||prod_{j in U_m} (I - mu_j A_j)|| per complete block m
    prop8: np.ndarray  # prod_{i <= m} q_i ||x_0 - x*|| at the end of each block

    @property
    def ratio(self) -> np.ndarray:
        """``mu_k lambda_max(A_k)``: (8.14) holds where it is <= 1."""
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(np.isfinite(self.bound), self.mu / self.bound, 0.0)


@dataclass(frozen=True)
class SGDScenarioRun:
    scenario: Any  # estimators.scenarios.SGDScenario
    data: Any  # estimators.scenarios.SGDData
    runs: list[SGDRun]


def _window_hessians(phis: np.ndarray, window: int) -> np.ndarray:
    """``A_k = sum_{i=0}^{l_k} phi_{k-i}^T phi_{k-i}``, ``l_k = min(window, k)`` (unit weights)."""
    G = np.einsum("kpn,kpm->knm", phis, phis)
    out = np.zeros_like(G)
    for k in range(G.shape[0]):
        out[k] = G[max(0, k - window) : k + 1].sum(axis=0)
    return out


def run_sgd_scenario(
    name: str, keys: list[str] | None = None, *, seed: int = 0, horizon: int | None = None
) -> SGDScenarioRun:
    """Generate a chapter-8 scenario's data and run its step-size configurations (see the module docstring).

    Raises
    ------
    UsageError
        Unknown scenario or configuration key, bad seed/horizon.
    """
    from estimators import run
    from estimators.errors import InputError
    from estimators.scenarios import SGD_SCENARIOS

    if name not in SGD_SCENARIOS:
        raise UsageError(f"unknown chapter-8 scenario {name!r}; valid: {', '.join(SGD_SCENARIOS)}")
    sc = SGD_SCENARIOS[name]
    configs = sc.estimators()
    wanted = list(configs) if keys is None else keys
    unknown = [k for k in wanted if k not in configs]
    if unknown or not wanted:
        raise UsageError(
            f"unknown estimator(s) {', '.join(map(repr, unknown)) or '(none given)'} for scenario {name!r}; "
            f"valid: {', '.join(configs)}"
        )
    try:
        data = sc.generate(seed=seed, horizon=horizon)
    except InputError as exc:
        raise UsageError(str(exc)) from None
    K, n, L = data.horizon, sc.n, sc.block
    runs = []
    for key in wanted:
        cfg = configs[key]
        traj = run(cfg.build(data.x0), data.phis, data.ys, on_divergence="flag")
        err = np.full(K + 1, np.nan)
        err[: traj.theta.shape[0]] = np.linalg.norm(traj.theta - data.theta_true[: traj.theta.shape[0]], axis=-1)
        mu = np.asarray(traj.extras["mu"], dtype=float).reshape(-1)
        A = _window_hessians(data.phis, cfg.window)[: mu.shape[0]]
        lmax = np.linalg.eigvalsh(A)[:, -1]
        with np.errstate(divide="ignore"):
            bound = np.where(lmax > 0, 1.0 / np.where(lmax > 0, lmax, 1.0), np.inf)
        maps = np.eye(n)[None] - mu[:, None, None] * A
        q = []
        for m in range(mu.shape[0] // L):
            P = np.eye(n)
            for k in range(m * L, m * L + L):
                P = maps[k] @ P
            q.append(float(np.linalg.norm(P, 2)))
        prop8 = err[0] * np.cumprod(np.asarray(q)) if q else np.zeros(0)
        runs.append(SGDRun(key, cfg.label, cfg.variant, traj, err, mu, bound, np.asarray(q), prop8))
    return SGDScenarioRun(sc, data, runs)


def print_sgd_report(result: SGDScenarioRun, *, console: Any = None) -> None:
    """Print a chapter-8 scenario: its data, choices, notes, the errors and the step sizes against (8.14)."""
    from rich.console import Console
    from rich.markup import escape as esc
    from rich.table import Table

    con = console or Console(width=None if sys.stdout.isatty() else 120)
    sc, data = result.scenario, result.data
    K = data.horizon
    con.print(f"[bold]{esc(sc.title)}[/bold]  ({esc(sc.name)})")
    con.print(f"equations: {esc(sc.equations)}", highlight=False)
    con.print(
        esc(
            f"seed {data.meta['seed']}, horizon K = {K} steps (k = 0..{K - 1}), theta = {list(sc.theta)}, "
            f"x_0 = {np.round(data.x0, 6).tolist()}, noise: none (chapter 8: y_k = phi_k theta); "
            f"partition U_j = {{{sc.block}j, ..., {sc.block}j + {sc.block - 1}}}"
        ),
        highlight=False,
    )
    con.print("[bold]choices where the thesis is silent[/bold] (ours, not the thesis's):")
    for key, text in sc.choices.items():
        con.print(f"  - {esc(key)}: {esc(text)}", highlight=False)
    if sc.notes:
        con.print("[bold]notes on the thesis[/bold]:")
        for text in sc.notes:
            con.print(f"  - {esc(text)}", highlight=False)
    con.print("[bold]step sizes[/bold]:")
    for r in result.runs:
        tag = "printed" if not r.variant else f"variant: {r.variant}"
        con.print(f"  - {esc(r.key)} ({esc(tag)}): {esc(r.label)}", highlight=False)
    con.print(
        "[bold]error[/bold] ||x_k - x*|| and the bound prod q_j ||x_0 - x*|| of Propositions 8, 10:", highlight=False
    )
    t = Table()
    t.add_column("step k", justify="right")
    for r in result.runs:
        t.add_column(r.key, justify="right")
    for k in report_steps(K, ()):
        t.add_row(str(k), *(_fmt_err(r.errors[k]) if np.isfinite(r.errors[k]) else "diverged" for r in result.runs))
    con.print(t)
    con.print("[bold](8.14)[/bold] mu_k <= 1/lambda_max(A_k) and the contraction per block:", highlight=False)
    t2 = Table()
    for col in ("step sizes", "max mu_k lambda_max(A_k)", "(8.14) first broken", "max q_j", "final error", "bound"):
        t2.add_column(col, justify="left" if col == "step sizes" else "right")
    for r in result.runs:
        ratio = r.ratio
        broken = np.nonzero(ratio > 1 + 1e-12)[0]
        t2.add_row(
            r.key,
            f"{float(np.max(ratio)) if ratio.size else 0.0:.4g}",
            f"k = {int(broken[0])}" if broken.size else "never",
            f"{float(np.max(r.q)):.4g}" if r.q.size else "-",
            _fmt_err(float(r.errors[r.trajectory.steps])),
            _fmt_err(float(r.prop8[-1])) if r.prop8.size else "-",
        )
    con.print(t2)


def plot_sgd(result: SGDScenarioRun, path: str | Path) -> Path:
    """Per configuration: the error against the bound of Propositions 8/10 (log scale), and the step sizes
    against the (8.14) bound 1/lambda_max(A_k)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    runs, sc, data = result.runs, result.scenario, result.data
    fig, axes = plt.subplots(len(runs), 2, figsize=(10.4, 3.0 * len(runs) + 0.6), squeeze=False)
    tiny = np.finfo(float).tiny
    for row, r in zip(axes, runs):
        k = np.arange(r.errors.shape[0])
        ax = row[0]
        e0 = float(r.errors[0]) if np.isfinite(r.errors[0]) and r.errors[0] > 0 else 1.0
        floor = max(tiny, 1e-20 * e0)  # errors below (exact zeros included) are drawn on the floor
        ax.semilogy(k, np.maximum(r.errors, floor), lw=1.2, label="||x_k - x*||")
        if r.prop8.size:
            ends = (np.arange(r.prop8.shape[0]) + 1) * sc.block
            ax.semilogy(ends, np.maximum(r.prop8, floor), "k--", lw=0.9, label="prod q_j ||x_0 - x*||")
        ax.axhline(floor, color="0.6", ls=":", lw=0.8)
        ax.annotate("1e-20 ||x_0 - x*|| (smaller values, 0 included, drawn here)", (0, floor), fontsize=6, va="bottom")
        ax.set_title(f"{r.key}: error" + (" (variant)" if r.variant else " (printed)"), fontsize=9)
        ax.legend(fontsize=7)
        ax2 = row[1]
        kk = np.arange(r.mu.shape[0])
        ax2.semilogy(kk, np.maximum(r.mu, tiny), lw=1.2, label="mu_k")
        ax2.semilogy(
            kk, np.where(np.isfinite(r.bound), r.bound, np.nan), "k--", lw=0.9, label="1/lambda_max(A_k) (8.14)"
        )
        ax2.set_title(f"{r.key}: step sizes", fontsize=9)
        ax2.legend(fontsize=7)
        for a in row:
            a.set_xlabel("k")
    fig.suptitle(f"{sc.title} (seed {data.meta['seed']}, {data.horizon} steps)", fontsize=9)
    fig.tight_layout()
    return save_figure(fig, path)


def save_figure(fig: Any, path: str | Path, *, what: str = "--plot") -> Path:
    """Render a matplotlib figure (the format from the suffix) and write it by the output rules of
    :mod:`oracles.outputs` (atomically; a device or FIFO written through); close the figure."""
    import io

    import matplotlib.pyplot as plt

    from oracles.outputs import write_output

    buf = io.BytesIO()
    try:
        fig.savefig(buf, dpi=110, format=Path(path).suffix.lower().lstrip(".") or "png")
    finally:
        plt.close(fig)
    return write_output(path, buf.getvalue(), what=what)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    from theorems.app.args import MAX_SEED, integer, real

    parser.epilog = (
        "Exit status: 0 done, 1 an estimator asked for is not available here, 2 bad usage (one line). "
        f"Caps: --horizon 1..{MAX_HORIZON}, --hold 1..horizon, --seed 0..2^63-1."
    )
    parser.add_argument("scenario", nargs="?", help="scenario name (see --list)")
    parser.add_argument(
        "--estimators",
        metavar="KEYS",
        help="comma-separated estimator keys of the scenario (default: all of its configurations)",
    )
    parser.add_argument(
        "--seed", type=integer(0, MAX_SEED, what="a seed"), default=0, help="seed of the input and noise (default 0)"
    )
    parser.add_argument(
        "--horizon",
        type=integer(1, MAX_HORIZON, what="a number of samples"),
        metavar="K",
        help=f"number of samples (default: the scenario's; at most {MAX_HORIZON})",
    )
    parser.add_argument("--plot", metavar="FILE.png", help="draw theta_k and the eigenvalues of P_k to this file")
    parser.add_argument(
        "--threshold",
        type=real(0.0, 1e6, lo_open=True, what="a relative error"),
        help="relative-error threshold of the reconvergence criterion (default 0.05; not for chapter-8 scenarios)",
    )
    parser.add_argument(
        "--hold",
        type=integer(1, MAX_HORIZON, what="a number of steps"),
        help="steps the error must stay below it (default 10; not for chapter-8 scenarios)",
    )
    parser.add_argument(
        "--noise-std",
        type=real(0.0, 1e6, what="a standard deviation"),
        metavar="SIGMA",
        help="override the noise standard deviation",
    )
    parser.add_argument("--no-noise", action="store_true", help="run the noise-free data of the same input")
    parser.add_argument("--list", action="store_true", help="list the scenarios and their estimators, then exit")


def _list(console: Any) -> None:
    from estimators.scenarios import SCENARIOS, SGD_SCENARIOS

    for sc in [*SCENARIOS.values(), *SGD_SCENARIOS.values()]:
        console.print(sc.describe(), highlight=False)
        console.print()


def check_figure_path(path: str | Path, *, what: str = "--plot") -> None:
    """Before the run: a figure file type matplotlib writes, and a path :mod:`oracles.outputs` may
    write (raises :class:`UsageError` with one line)."""
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    from oracles.outputs import OutputError, check_output

    p = Path(path)
    supported = Figure().canvas.get_supported_filetypes()
    suffix = p.suffix.lower().lstrip(".")
    if suffix not in supported:
        raise UsageError(f"{what} {path}: unsupported file type {p.suffix or '(none)'!r}; use e.g. FILE.png")
    try:
        check_output(p, what=what)
    except OutputError as exc:
        raise UsageError(str(exc)) from None


def main(args: argparse.Namespace) -> int:
    from rich.console import Console

    from estimators.errors import InputError
    from estimators.scenarios import SCENARIOS, SGD_SCENARIOS
    from estimators.systems import ReconvergenceCriterion

    out = Console(width=None if sys.stdout.isatty() else 120)
    from theorems.app.args import not_applicable

    try:
        if args.list:
            not_applicable(
                args, ["scenario", "estimators", "horizon", "plot", "threshold", "hold", "noise_std", "no_noise"],
                "with --list",
            )  # fmt: skip
            _list(out)
            return 0
        if not args.scenario:
            raise UsageError(f"missing SCENARIO; valid scenarios: {', '.join([*SCENARIOS, *SGD_SCENARIOS])}")
        if args.scenario in SGD_SCENARIOS:
            not_applicable(args, ["threshold", "hold"], f"to {args.scenario} (no reconvergence criterion in chapter 8)")
        try:
            crit = ReconvergenceCriterion(
                threshold=0.05 if args.threshold is None else args.threshold,
                hold=10 if args.hold is None else args.hold,
            )
        except InputError as exc:
            raise UsageError(f"--{exc.argument}: expected {exc.expected}, found {exc.found}") from None
        if args.plot:
            check_figure_path(args.plot)
        if args.noise_std is not None and args.no_noise:
            raise UsageError("--noise-std and --no-noise exclude each other")
        noise: bool | float = False if args.no_noise else True if args.noise_std is None else args.noise_std
        sc = (SGD_SCENARIOS.get(args.scenario) or SCENARIOS.get(args.scenario)) if args.scenario else None
        if sc is not None and crit.hold > (args.horizon or sc.horizon):
            raise UsageError(f"--hold {crit.hold}: longer than the horizon of {args.horizon or sc.horizon} samples")
        keys = None
        if args.estimators is not None:
            keys = [k.strip() for k in args.estimators.split(",") if k.strip()]
        if args.scenario in SGD_SCENARIOS:
            if args.no_noise or args.noise_std is not None:
                raise UsageError(
                    f"{args.scenario} has no noise (chapter 8: y_k = phi_k theta); drop --noise-std/--no-noise"
                )
            sgd = run_sgd_scenario(args.scenario, keys, seed=args.seed, horizon=args.horizon)
        else:
            sgd = None
            result = run_scenario(
                args.scenario, keys, seed=args.seed, horizon=args.horizon, noise=noise, criterion=crit
            )
    except (UsageError, ValueError) as exc:
        print(f"ltf simulate: error: {' '.join(str(exc).split())}", file=sys.stderr)
        return 2
    except UnavailableError as exc:
        print(f"ltf simulate: not available: {' '.join(str(exc).split())}", file=sys.stderr)
        return 1
    if sgd is not None:
        print_sgd_report(sgd, console=out)
        if args.plot:
            out.print(f"figure written to {plot_sgd(sgd, args.plot)}", highlight=False)
        return 0
    print_report(result, console=out)
    if args.plot:
        path = plot(result, args.plot)
        out.print(f"figure written to {path}", highlight=False)
    return 0

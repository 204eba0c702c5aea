"""Behaviours an example describes, measured by simulation: seeded runs of the thesis's scenarios,
per-seed relations, the fraction of seeds with a Wilson interval, and replayable witnesses.

A sentence such as "RLS and MRLS ... reconverge to the new values after approximately 20,000
steps" or "the RLS covariance diverges" is a claim about runs of an estimator on an example's
data.  This module turns it into a :class:`~theorems.engine.claims.Relation` that *re-runs the
simulation* from numbers alone, so a refutation is a witness that ``ltf replay`` recomputes:

* the scenario and the estimator configurations are bound to the relation by name when the
  claim is declared (:func:`estimators.scenarios.scenario` and ``Scenario.estimators()``, plus the
  few recursions the text names that are not a scenario configuration, :data:`EXTRA_CONFIGS`);
  a witness file carries numbers only -- the seeds, the horizon, the criterion's threshold and
  hold, the band or level of the statement, the confidence -- and no module or name in it is
  imported or evaluated;
* :func:`simulate` generates the scenario's data for each seed (``Scenario.generate``: numpy's
  seeded PCG64 streams, deterministic) and runs the configuration on all seeds as one batch
  through :func:`estimators.run` (the fused float64 kernels for CRF, MRLS and EFRA with p = 1);
  runs are cached by ``(scenario, configuration, seeds, horizon)`` and a shorter horizon is
  served as the prefix of a longer cached run (the data and the recursion of a prefix are the
  same), so the claims of one example share their runs;
* a per-seed relation maps the runs of one seed to a signed margin (it holds iff the margin
  passes the relation's test); over ``N`` seeds the statement is read as *what a run typically
  shows*: the fraction ``p`` of seeds satisfying it has a Wilson score interval ``[lo, hi]`` at
  confidence ``c`` (95 % unless stated), computed in Arb balls; the statement **holds** when
  ``lo > 1/2``, **fails** when ``hi < 1/2`` and is **inconclusive** otherwise.  A noise-free
  example with a deterministic input (Example 2) has one run, and the margin is the run's own.

The float64 simulation is the trust base: evidence is ``method="simulation"`` (``supported``
when it holds, never ``proved``), and a witness says that replay re-runs the float64 simulation
and decides the relation on its numbers (step counts are integers; margins near a threshold are
reported with the quantities, so their distance to float64 rounding can be read off).

:func:`wilson` is a minimal Wilson interval; ``theorems.engine.stochastic`` (branch ``ch24``, not yet
on main) provides the float version of the same formula with more Monte Carlo helpers.
"""

from __future__ import annotations

import functools
import math
import time
from collections import OrderedDict
from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

import flint
import numpy as np

from oracles.numerics.backends import Backend, ExactBackend
from theorems.engine.budget import Context
from theorems.engine.claims import Measure, Relation, Test
from theorems.engine.evidence import Evidence, Witness
from theorems.engine.numeric import decide, input_strings, to_str
from theorems.engine.stochastic import wilson_balls as wilson

__all__ = [
    "CONFIDENCE",
    "EXTRA_CONFIGS",
    "SimRun",
    "simulate",
    "config",
    "deterministic",
    "seeds_for",
    "wilson",
    "SeedRelation",
    "seed_relation",
    "evidence",
    "printed_configuration",
    "clear_cache",
    "rounding_allowance",
    "reference_errors",
    "cross_check_steps",
]

#: Default confidence of the Wilson interval over seeds.
CONFIDENCE = Fraction(95, 100)


def _extra_configs() -> dict[str, dict[str, Any]]:
    from estimators.scenarios import EstimatorConfig

    lam = 0.999
    rec_338 = EstimatorConfig(
        "rec-3.38",
        "(3.38)-(3.39) with lambda = 0.999, run as MRLS (3.17)-(3.18) with alpha = 1, gamma = 1/lambda, "
        "beta = delta = 0, eps_k = lambda, eta_k = 1 (which is (3.38)-(3.39) term by term), P_0 = 100 I",
        "MRLS",
        {"alpha": 1.0, "gamma": 1.0 / lam, "beta": 0.0, "delta": 0.0, "eps": lam, "eta": 1.0, "check_feasible": False},
    )
    return {"example1": {"rec-3.38": rec_338}, "example2": {"rec-3.38": rec_338}}


#: Recursions the text names that are not configurations of a scenario: scenario -> key -> config.
EXTRA_CONFIGS: dict[str, dict[str, Any]] = {}


def config(name: str, key: str) -> Any:
    """The estimator configuration ``key`` of scenario ``name`` (scenario's own, or :data:`EXTRA_CONFIGS`)."""
    from estimators.scenarios import scenario

    if not EXTRA_CONFIGS:
        EXTRA_CONFIGS.update(_extra_configs())
    sc = scenario(name)
    cfgs = {**sc.estimators(), **EXTRA_CONFIGS.get(name, {})}
    if key not in cfgs:
        raise KeyError(f"scenario {name!r} has no estimator configuration {key!r} (has {sorted(cfgs)})")
    return cfgs[key]


@dataclass(frozen=True)
class SimRun:
    """One configuration run on the data of each seed (a batch): the reductions the claims use.

    ``theta`` ``(K+1, B, n)``, ``errors`` ``(K+1, B)`` relative errors ``||theta_j - theta_j^true||
    / ||theta_j^true||``, ``eig_min``/``eig_max`` ``(K+1, B)`` extreme eigenvalues of ``P_j``;
    ``diverged_at`` ``(B,)`` (``-1``: no divergence), NaN after a divergence.
    """

    scenario: str
    key: str
    label: str
    seeds: tuple[int, ...]
    horizon: int
    theta: np.ndarray
    theta_true: np.ndarray
    errors: np.ndarray
    eig_min: np.ndarray
    eig_max: np.ndarray
    diverged_at: np.ndarray
    P0: np.ndarray
    violated: tuple[str, ...]
    bounds: Mapping[str, float]
    changes: tuple[int, ...]
    events: tuple[tuple[int, int, str], ...]
    elapsed: float

    def prefix(self, horizon: int) -> SimRun:
        """The same run cut to ``horizon`` samples (estimates ``0..horizon``)."""
        if horizon == self.horizon:
            return self
        s = slice(0, horizon + 1)
        div = np.where(self.diverged_at < horizon, self.diverged_at, -1)
        return SimRun(
            self.scenario,
            self.key,
            self.label,
            self.seeds,
            horizon,
            self.theta[s],
            self.theta_true[s],
            self.errors[s],
            self.eig_min[s],
            self.eig_max[s],
            div,
            self.P0,
            self.violated,
            self.bounds,
            tuple(c for c in self.changes if c <= horizon),
            tuple(e for e in self.events if e[0] <= horizon),
            0.0,
        )


_DATA: OrderedDict[tuple, Any] = OrderedDict()
_RUNS: OrderedDict[tuple, SimRun] = OrderedDict()
_MAX_CACHED = 24
_P_FLOATS = 2_000_000  # recorded covariance entries per chunk of a run (16 MB)


def clear_cache() -> None:
    """Forget every cached data set and run."""
    _DATA.clear()
    _RUNS.clear()


def _remember(cache: OrderedDict, key: tuple, value: Any) -> Any:
    cache[key] = value
    cache.move_to_end(key)
    while len(cache) > _MAX_CACHED:
        cache.popitem(last=False)
    return value


def _data(name: str, seeds: tuple[int, ...], horizon: int) -> tuple[np.ndarray, np.ndarray, Any]:
    from estimators.scenarios import scenario

    for (n_, s_, K_), v in reversed(_DATA.items()):
        if n_ == name and s_ == seeds and K_ >= horizon:
            phis, ys, d0 = v
            return phis[:horizon], ys[:horizon], d0
    sc = scenario(name)
    ds = [sc.generate(seed=int(s), horizon=int(horizon)) for s in seeds]
    phis = np.stack([d.phis for d in ds], axis=1)  # (K, B, p, n)
    ys = np.stack([d.ys for d in ds], axis=1)
    for d in ds[1:]:
        if not np.array_equal(d.theta_true, ds[0].theta_true):  # pragma: no cover - scenarios switch by step
            raise ValueError(f"scenario {name}: true parameters depend on the seed")
    return _remember(_DATA, (name, seeds, horizon), (phis, ys, ds[0]))


def simulate(name: str, key: str, seeds: Sequence[int], horizon: int) -> SimRun:
    """Run configuration ``key`` of scenario ``name`` on the data of each seed (cached, see module docstring)."""
    from estimators import run
    from estimators.scenarios import scenario
    from estimators.systems import relative_error

    seeds = tuple(int(s) for s in seeds)
    horizon = int(horizon)
    for (n_, k_, s_, K_), r in reversed(_RUNS.items()):
        if n_ == name and k_ == key and s_ == seeds and K_ >= horizon:
            return r.prefix(horizon)
    t0 = time.perf_counter()
    sc = scenario(name)
    cfg = config(name, key)
    phis, ys, d0 = _data(name, seeds, horizon)
    B, n = len(seeds), sc.n
    P0 = cfg.initial_P(sc.P0)
    single = B == 1  # one trajectory runs the single-trajectory kernels (faster than a batch of one)
    if single:
        est = cfg(sc.theta0.copy(), P0.copy())
    else:
        est = cfg(np.broadcast_to(sc.theta0, (B, n)).copy(), np.broadcast_to(P0, (B, n, n)).copy())
    # in chunks of time, so that the recorded P_k of a chunk stay small; the estimator carries on
    # from chunk to chunk (estimators.run advances it), so the steps are those of one run
    chunk = max(1, _P_FLOATS // (B * n * n))
    theta = np.empty((horizon + 1, B, n))
    eig_min = np.empty((horizon + 1, B))
    eig_max = np.empty((horizon + 1, B))
    theta[0] = est.theta
    e0 = np.linalg.eigvalsh(est.P).reshape(B, n)
    eig_min[0], eig_max[0] = e0[:, 0], e0[:, -1]
    diverged = np.full(B, -1, dtype=int)
    for a in range(0, horizon, chunk):
        e = min(horizon, a + chunk)
        if diverged[0] >= 0 and single:  # a single run stops at its divergence: the rest is NaN
            theta[a + 1 : e + 1] = np.nan
            eig_min[a + 1 : e + 1] = eig_max[a + 1 : e + 1] = np.nan
            continue
        tr = run(est, phis[a:e, 0] if single else phis[a:e], ys[a:e, 0] if single else ys[a:e], on_divergence="flag")
        th = np.full((e - a, B, n), np.nan)
        P = np.full((e - a, B, n, n), np.nan)
        steps = tr.theta.shape[0] - 1  # a single run that diverges stops early
        assert tr.P is not None  # run records P by default
        th[:steps] = tr.theta[1:].reshape(steps, B, n)
        P[:steps] = tr.P[1:].reshape(steps, B, n, n)
        if single:
            at = np.array([-1 if tr.diverged_at is None else int(tr.diverged_at)])
        else:  # the fast path of a batch reports None
            at = np.full(B, -1) if tr.diverged_at is None else np.asarray(tr.diverged_at, dtype=int)
        new = (at >= 0) & (diverged < 0)
        diverged[new] = at[new]
        dead = diverged >= 0
        after = np.arange(a + 1, e + 1)[:, None] > diverged[None, :]  # (steps, B): estimates past a divergence
        after &= dead[None, :]
        th[after] = np.nan
        P[after] = np.nan
        theta[a + 1 : e + 1] = th
        bad = ~np.all(np.isfinite(P), axis=(-2, -1))
        with np.errstate(invalid="ignore"):
            ev = np.linalg.eigvalsh(np.nan_to_num(P, nan=0.0))
        eig_min[a + 1 : e + 1] = np.where(bad, np.nan, ev[..., 0])
        eig_max[a + 1 : e + 1] = np.where(bad, np.nan, ev[..., -1])
    errors = relative_error(theta, d0.theta_true[: horizon + 1])
    r = SimRun(
        name,
        key,
        cfg.label,
        seeds,
        horizon,
        theta,
        d0.theta_true,
        errors,
        eig_min,
        eig_max,
        diverged,
        P0,
        tuple(cfg.violated(P0) or ()),
        dict(cfg.covariance_bounds()),
        tuple(d0.changes),
        tuple(tuple(e) for e in d0.meta.get("events", [])),
        time.perf_counter() - t0,
    )
    return _remember(_RUNS, (name, key, seeds, horizon), r)


_DETERMINISTIC: dict[str, bool] = {}


def deterministic(name: str) -> bool:
    """Whether a scenario's data do not depend on the seed (noise free and a deterministic input).

    Decided by generating 200 samples with two seeds and comparing them.
    """
    if name not in _DETERMINISTIC:
        from estimators.scenarios import scenario

        sc = scenario(name)
        a, b = sc.generate(seed=0, horizon=200), sc.generate(seed=1, horizon=200)
        _DETERMINISTIC[name] = bool(np.array_equal(a.phis, b.phis) and np.array_equal(a.ys, b.ys))
    return _DETERMINISTIC[name]


def seeds_for(ctx: Context, name: str) -> tuple[int, ...]:
    """Seeds of a scenario's runs under the context's budget: 8 (quick), 32 (standard), 64 (deep).

    They start at a base derived from the run's ``--seed`` and the scenario name (not the claim),
    so the claims of one example share their runs.  A deterministic scenario has the single seed 0.
    """
    if deterministic(name):
        return (0,)
    n = ctx.budget.seeds
    base = ctx.seed_for(f"scenario:{name}") % (1 << 20)
    return tuple(range(base, base + n))


def rounding_allowance(n: int) -> float:
    """Relative allowance for float64 rounding in the eigenvalues of a simulated ``P_k``: ``64 n u``.

    ``numpy.linalg.eigvalsh`` is backward stable (eigenvalue error of order ``n u ||P_k||``) and each
    step of the recursions adds a few roundings of relative size ``u = 2^-53``; a bound that the
    exact recursion attains (``P_0`` started on it, or unexcited directions at their fixed point)
    is then met to within a few ulps.  The allowance ``64 n u`` (``2.8e-14`` for n = 4) is far
    below any margin the statements are about and far above the excess observed (a few ulps).
    """
    return 64.0 * n * 2.0**-53


# ---- the Wilson interval --------------------------------------------------------------------
# ---- per-seed relations ---------------------------------------------------------------------
#: per_seed(runs, inputs) -> (margins (B,), quantities): ``runs`` maps configuration key -> SimRun
PerSeed = Callable[[Mapping[str, SimRun], Mapping[str, Any]], tuple[np.ndarray, dict[str, Any]]]


@dataclass(frozen=True)
class SeedRelation:
    """A per-seed relation on the runs of named configurations of one scenario, and its relation
    over seeds (:attr:`relation`, what a witness names)."""

    name: str
    text: str
    scenario: str
    keys: tuple[str, ...]
    per_seed: PerSeed
    test: Test = ">0"  # the per-seed test
    #: the most seeds the claim's largest budget uses (default: the deep budget's ``seeds``)
    max_seeds: int | None = None
    relation: Relation = field(init=False)

    def __post_init__(self) -> None:
        trust = (
            f"float64 simulation of scenario {self.scenario!r} ({', '.join(self.keys)}), re-run from the seeds; "
            "Wilson interval in Arb balls"
        )
        object.__setattr__(
            self,
            "relation",
            Relation(self.name, self.text, self._measure, trust=trust, numeric="float", limits=self._limits),
        )

    def _limits(self, inputs: Mapping[str, Any]) -> str | None:
        """A witness read from a file stays within the largest budget and the relation's domain: an
        integer horizon up to the longest horizon of the thesis's scenarios (a long run of one example
        may reach another's horizon), 1 to the deep budget's number of seeds, each a nonnegative
        integer, a confidence in (0, 1), a positive threshold, a positive integer hold, and every
        other input one number (never a list)."""
        from estimators.scenarios import SCENARIOS
        from theorems.engine.budget import BUDGETS

        def integer(v: Any) -> int | None:
            return int(v) if isinstance(v, int | Fraction) and Fraction(v).denominator == 1 else None

        if "horizon" not in inputs or "seeds" not in inputs:
            return "horizon and seeds are required"
        K = integer(inputs["horizon"])
        top = max(sc.horizon for sc in SCENARIOS.values())
        if K is None or not 1 <= K <= top:
            return f"horizon {str(inputs['horizon'])[:40]} is not an integer in 1..{top} (scenario {self.scenario!r})"
        seeds = inputs["seeds"]
        if not isinstance(seeds, list):
            return "seeds: expected a list of nonnegative integers"
        most = self.max_seeds or BUDGETS["deep"].seeds
        if not 1 <= len(seeds) <= most:
            return f"{len(seeds)} seeds outside 1..{most} (the claim's largest budget)"
        for i, s in enumerate(seeds):
            v = integer(s)
            if v is None or not 0 <= v < 2**63:
                return f"seeds[{i}] = {str(s)[:40]} is not a nonnegative integer below 2^63"
        for k, v in inputs.items():
            if k != "seeds" and isinstance(v, list):
                return f"{k}: expected one number, found a list"
        if "confidence" in inputs and not 0 < Fraction(inputs["confidence"]) < 1:
            return f"confidence {str(inputs['confidence'])[:40]} outside (0, 1)"
        if "threshold" in inputs and not Fraction(inputs["threshold"]) > 0:
            return f"threshold {str(inputs['threshold'])[:40]}: expected a positive relative error"
        if "hold" in inputs:
            h = integer(inputs["hold"])
            if h is None or not 1 <= h <= K:
                return f"hold {str(inputs['hold'])[:40]} is not an integer in 1..horizon"
        return None

    def runs(self, inputs: Mapping[str, Any]) -> dict[str, SimRun]:
        seeds = tuple(int(s) for s in inputs["seeds"])
        K = int(inputs["horizon"])
        return {k: simulate(self.scenario, k, seeds, K) for k in self.keys}

    def margins(self, inputs: Mapping[str, Any]) -> tuple[np.ndarray, np.ndarray, dict[str, Any]]:
        """Per-seed margins, whether each seed satisfies the relation, and quantities."""
        m, q = self.per_seed(self.runs(inputs), inputs)
        m = np.asarray(m, dtype=float)
        ok = m > 0 if self.test == ">0" else m >= 0  # NaN (a diverged run) satisfies nothing
        return m, ok, q

    def _measure(self, b: Backend, inputs: Mapping[str, Any]) -> Measure:
        m, ok, q = self.margins(inputs)
        quantities: dict[str, Any] = {"scenario": self.scenario, "configurations": ", ".join(self.keys)}
        quantities.update(q)
        if m.size == 1:  # one run (a deterministic scenario): its own margin decides
            quantities["margin of the run"] = float(m[0])
            return Measure(margin=float(m[0]), test=self.test, quantities=quantities, scale=1.0)
        n, s = int(m.size), int(ok.sum())
        conf = inputs.get("confidence", CONFIDENCE)
        lo, hi = wilson(s, n, conf)
        quantities.update(
            {
                "seeds satisfying the relation": f"{s} of {n}",
                "Wilson interval lo": lo,
                "Wilson interval hi": hi,
                "smallest per-seed margin": float(np.nanmin(m)) if np.any(np.isfinite(m)) else float("nan"),
                "median per-seed margin": float(np.nanmedian(m)) if np.any(np.isfinite(m)) else float("nan"),
                "largest per-seed margin": float(np.nanmax(m)) if np.any(np.isfinite(m)) else float("nan"),
            }
        )
        half = flint.arb(1) / 2
        if lo > half:
            return Measure(margin=lo - half, test=">0", quantities=quantities)
        if hi < half:
            return Measure(margin=hi - half, test=">0", quantities=quantities)
        return Measure(
            outside=f"inconclusive: {s} of {n} seeds, Wilson interval [{to_str(lo, 4)}, {to_str(hi, 4)}] contains 1/2",
            quantities=quantities,
        )


def seed_relation(
    name: str,
    text: str,
    scenario: str,
    keys: Sequence[str],
    per_seed: PerSeed,
    *,
    test: Test = ">0",
    max_seeds: int | None = None,
) -> SeedRelation:
    """Declare a :class:`SeedRelation` (use its ``.relation`` in ``@claim(relations=...)``);
    ``max_seeds``: the most seeds the claim uses at its largest budget (a witness asking for more is
    refused by replay), by default the deep budget's ``seeds``."""
    return SeedRelation(name, text, scenario, tuple(keys), per_seed, test, max_seeds)


# ---- the evidence source ---------------------------------------------------------------------
@dataclass(frozen=True)
class ScenarioRuns:
    """Evidence source: behaviour relations measured on simulated runs of a scenario.

    ``runs`` are ``(seed relation, inputs(ctx))`` pairs.  ``printed = (scenario, keys, refer)``: the
    claim is about the thesis's printed configuration; configurations that break their theorem's
    hypotheses give ``inapplicable`` evidence and the relations are then not evaluated.  ``note(ctx,
    scenario, horizon)`` adds details to each evidence (a criterion, a shortened horizon).
    """

    runs: Sequence[tuple[SeedRelation, Any]]
    printed: tuple[str, Sequence[str], Sequence[str]] | None = None
    note: Callable[[Any, str, int], Mapping[str, Any]] | None = None

    @property
    def relations(self) -> tuple[Relation, ...]:
        return tuple(sr.relation for sr, _ in self.runs)

    def describe(self) -> tuple[str, str]:
        texts = "; ".join(sr.text for sr, _ in self.runs)
        what = f"{texts}: measured on seeded simulations"
        if self.printed is not None:
            what += f" of the printed configuration of {self.printed[0]!r}, once its hypotheses hold"
        trusts = "; ".join(dict.fromkeys(sr.relation.trust for sr, _ in self.runs))
        return what, trusts

    def evidence(self, ctx: Context) -> Iterator[Evidence]:
        if self.printed is not None:
            evs = list(printed_configuration(ctx, self.printed[0], self.printed[1], refer=self.printed[2]))
            if evs:
                yield from evs
                return
        for sr, make_inputs in self.runs:
            inputs = make_inputs(ctx)
            details = self.note(ctx, sr.scenario, int(inputs["horizon"])) if self.note else None
            yield evidence(ctx, sr, inputs, details=details)


# ---- evidence -------------------------------------------------------------------------------
def _trusts(sr: SeedRelation, seeds: tuple[int, ...], horizon: int, conf: Any) -> tuple[str, ...]:
    out = [
        f"float64 simulation: scenario {sr.scenario!r} (estimators.systems), configurations "
        f"{', '.join(sr.keys)}, horizon {horizon}, run with estimators.run (fused kernels)",
    ]
    if len(seeds) == 1 and deterministic(sr.scenario):
        out.append("noise-free data with a deterministic input: one run decides (no seeds involved)")
    else:
        out.append(
            f"{len(seeds)} seeded noise realisations (seeds {seeds[0]}..{seeds[-1]}); the statement is read as what a "
            f"run typically shows: Wilson interval at {float(Fraction(conf)):.0%} confidence of the fraction of seeds "
            "satisfying it, holds if it lies above 1/2 (a sampled statement is supported, never proved)"
        )
    return tuple(out)


def evidence(
    ctx: Context,
    sr: SeedRelation,
    inputs: Mapping[str, Any],
    *,
    statement: str | None = None,
    what: str = "",
    details: Mapping[str, Any] | None = None,
) -> Evidence:
    """Decide ``sr`` on ``inputs`` (which must hold ``seeds`` and ``horizon``): simulation evidence,
    with a replayable witness when the statement fails."""
    t0 = time.perf_counter()
    seeds = tuple(int(s) for s in inputs["seeds"])
    horizon = int(inputs["horizon"])
    conf = inputs.get("confidence", CONFIDENCE)
    full = {"confidence": conf, **inputs}
    d = decide(ctx.guarded(sr.relation), full, start_prec=128, max_prec=128, try_exact=False)
    m, ok, _ = sr.margins(full)
    quantities = dict(d.quantities)
    if not quantities:  # an inconclusive decision carries none: take them from the measure itself
        # the measure of runs ignores the backend: any one will do
        quantities = {str(k): to_str(v) for k, v in sr.relation(ExactBackend(), full).quantities.items()}
    trusts = _trusts(sr, seeds, horizon, conf)
    info: dict[str, Any] = {
        "seeds": [int(s) for s in seeds],
        "horizon": horizon,
        "per_seed_margins": [None if not math.isfinite(v) else float(f"{v:.6g}") for v in m.tolist()],
        "quantities": quantities,
        **(details or {}),
    }
    key = statement or sr.name
    label = f"{what}: " if what else ""
    el = time.perf_counter() - t0
    n = len(seeds)
    conf_f = None if n == 1 else float(Fraction(conf))
    summary_q = (
        f"margin {d.margin}"
        if n == 1
        else f"{int(ok.sum())} of {n} seeds satisfy it, Wilson {float(Fraction(conf)):.0%} interval "
        f"[{_f(quantities.get('Wilson interval lo'))}, {_f(quantities.get('Wilson interval hi'))}]"
    )
    if d.status == "holds":
        return Evidence(
            "simulation",
            "holds",
            f"{label}{sr.text}: holds, {summary_q}",
            trusts=trusts,
            statement=key,
            cases=n,
            confidence=conf_f,
            details=info,
            elapsed=el,
        )
    if d.status == "fails":
        w = Witness(
            claim=ctx.claim_id,
            relation=sr.name,
            text=sr.text,
            inputs=input_strings(full),
            test=d.test,
            margin=d.margin,
            radius=d.radius,
            quantities=dict(d.quantities),
            backend="float64 simulation" + ("" if n == 1 else " + Arb (Wilson interval)"),
            precision_bits=53,
            found_by=(
                f"simulation of scenario {sr.scenario!r} ({', '.join(sr.keys)}); ltf replay re-runs the float64 "
                "(53-bit) simulation from these seeds and this horizon (scenario and configurations bound to the "
                "claim's relation by name, nothing imported from this file) and decides the relation on its "
                "numbers: step counts are integers, per-seed margins float64, the Wilson bound an Arb ball; "
                "the quantities show how far the decisive numbers are from the float64 rounding of the run"
            ),
        )
        return Evidence(
            "simulation",
            "fails",
            f"{label}{sr.text}: fails, {summary_q}",
            trusts=trusts,
            statement=key,
            witness=w,
            cases=n,
            confidence=conf_f,
            details=info,
            elapsed=el,
        )
    return Evidence(
        "simulation",
        "inconclusive",
        f"{label}{sr.text}: {d.outside or d.status}",
        trusts=trusts,
        statement=key,
        cases=n,
        confidence=conf_f,
        details=info,
        elapsed=el,
    )


def _f(x: Any) -> str:
    try:
        return f"{float(x):.3g}"
    except (TypeError, ValueError):
        return str(x)


def printed_configuration(
    ctx: Context, name: str, keys: Sequence[str], *, refer: Sequence[str] = (), horizon: int = 20
) -> Iterator[Evidence]:
    """For each configuration of the thesis as printed whose parameters and ``P_0`` break the
    hypotheses of its theorem: ``inapplicable`` evidence naming them (computed by the estimator's
    feasibility function), with what a short float64 run of it does (the step it diverges at).

    Yields nothing for a configuration that satisfies its hypotheses (the caller then checks the
    behaviour itself).  ``refer`` names the claims that certify what the first update does.
    """
    for key in keys:
        r = simulate(name, key, (0,), horizon)
        if not r.violated:
            continue
        div = int(r.diverged_at[0])
        ran = (
            f"the float64 run stops at its first update (P_1 not positive definite: diverged at j = {div})"
            if div == 0
            else (f"the float64 run diverges at j = {div}" if div >= 0 else f"the float64 run of {horizon} steps")
        )
        yield Evidence(
            "simulation",
            "inapplicable",
            f"{key} = {r.label}: P_0 = {r.P0[0, 0]:g} I with these parameters breaks "
            + "; ".join(r.violated)
            + f"; {ran}"
            + (f" (certified in {', '.join(refer)})" if refer else ""),
            scope="given",
            trusts=(
                "the hypotheses decided by the estimator's feasibility function (exact rationals on the float "
                "parameters; (3.8)/(3.16) from the eigenvalues of P_0)",
                f"float64 simulation of scenario {name!r}, seed 0, {horizon} steps",
            ),
            statement=f"printed configuration {key}",
            hypothesis="; ".join(v.split(":")[0] for v in r.violated),
            details={"violated": list(r.violated), "diverged_at": div, "refer": list(refer)},
        )


# ---- high-precision cross-check of a float64 run ----------------------------------------------
@functools.lru_cache(maxsize=8)
def reference_errors(name: str, key: str, seed: int, horizon: int, *, digits: int = 30) -> np.ndarray:
    """Relative errors ``(K+1,)`` of configuration ``key`` re-run with :mod:`oracles.numerics.reference` in
    mpmath at ``digits`` decimal digits on the same (float64, exactly converted) data of one seed.

    The high-precision twin of :func:`simulate` for one trajectory (about 0.5 ms per step for CRF,
    1 ms for MRLS and EFRA): it shows whether the float64 rounding of a run moves a step count.
    """
    from estimators.scenarios import scenario
    from estimators.systems import relative_error
    from oracles.numerics import reference

    sc = scenario(name)
    cfg = config(name, key)
    d = sc.generate(seed=int(seed), horizon=int(horizon))
    cls = getattr(reference, cfg.cls.rpartition(":")[2])
    params = dict(cfg.params)
    if "check_feasible" in params:  # the recursion is cross-checked, not the hypotheses: a variant's
        params["check_feasible"] = False  # P_0 = fl(nu) I may lie an ulp above the exact nu
    ref = cls(sc.theta0, cfg.initial_P(sc.P0), **params, backend="mpmath", digits=digits)
    tr = reference.run(ref, d.phis, d.ys, record_P=False)
    out = relative_error(np.asarray(tr.theta_float, dtype=float), d.theta_true[: int(horizon) + 1])
    out.flags.writeable = False  # cached
    return out


def cross_check_steps(name: str, keys: Sequence[str], horizon: int, criterion: Any, *, digits: int = 30) -> Evidence:
    """Simulation evidence that the float64 step counts of ``criterion`` (one or a list; every
    segment, seed 0) are those of the same runs in mpmath at ``digits`` digits (``holds``), else
    ``inconclusive``."""
    t0 = time.perf_counter()
    rows, same = {}, True
    crits = criterion if isinstance(criterion, (list, tuple)) else [criterion]
    for key in keys:
        r = simulate(name, key, (0,), horizon)
        ref = reference_errors(name, key, 0, horizon, digits=digits)
        for crit in crits:
            fl = [c.steps for c in crit(r.errors[:, 0], r.changes)]
            mp = [c.steps for c in crit(ref, r.changes)]
            rows[f"{key}, threshold {crit.threshold:g}"] = {"float64": fl, f"mpmath {digits} digits": mp}
            same = same and fl == mp
    return Evidence(
        "simulation",
        "holds" if same else "inconclusive",
        f"{name}: the steps to (re)converge of {', '.join(keys)} in float64 "
        + ("equal" if same else "differ from")
        + f" those of the same runs in mpmath at {digits} digits ({horizon} steps)",
        trusts=(
            f"oracles.numerics.reference (mpmath, {digits} digits) on the float64 data converted exactly",
            "float64 simulation (estimators.run)",
        ),
        statement="float64 cross-check",
        cases=1,
        details={"steps": rows, "criterion": crits[0].describe()},
        elapsed=time.perf_counter() - t0,
    )

"""Chapter 3's examples (sections 3.6 and 3.8-3.10): the printed parameter sets and the simulation inputs
shared by the claims of ``ch3.ex1``-``ch3.ex3`` and ``ch3.approx``, and how their behaviour claims read the text.

Each sentence of the examples that describes a run ("Figure 3.1 shows the similarity ...",
"RLS and MRLS quickly converge ... reconverge after approximately 20,000 steps", "the RLS
covariance diverges", ...) is a claim whose vague words are read as explicit relations on the
runs of the scenarios of :mod:`estimators.scenarios` (see :mod:`theorems.engine.simulation` for how runs
are made, shared, decided over seeds and replayed).  The readings, stated in each claim:

* **converged** -- the thesis prints no criterion: a printed statement is decided over the family
  :data:`theorems.thesis.common.reconvergence.CRITERIA` of :class:`estimators.systems.ReconvergenceCriterion`
  (relative error ``r_j = ||theta_j - theta_j^true|| / ||theta_j^true||`` at most 1 %, 2 %, 5 % or
  10 % for 1, 10 or 100 consecutive estimates before the next change; steps counted from the
  segment's start) and holds if it holds under one of them; the scenarios' default (5 %, hold 10)
  alone is used by labelled variants only;
* **quickly** -- within the memory length ``1 / (1 - lambda) = 1000`` steps of RLS with the
  examples' ``lambda = 0.999``;
* **approximately N** -- within N at the precision printed (one significant digit for
  "20,000": ``[15,000, 25,000]``, the engine's rule for printed numbers);
* **similar / different responses** -- ``rho = RMS_j ||theta^A_j - theta^RLS_j|| / RMS_j
  ||theta^RLS_j - theta_j^true||`` (both over the whole run) below / above 1: the two estimates
  differ by less / more than RLS differs from the true parameters;
* **diverges** -- after the loss of persistency the covariance grows beyond the initial
  covariance (``lambda_max(P_j) > lambda_max(P_0) = 100``, the prior uncertainty), and the
  estimate gets farther from the truth than the initial guess ``theta_0 = 0`` (``r_j > r_0 = 1``),
  within the horizon;
* **close to zero** -- at least two orders of magnitude below the printed initial covariance:
  ``lambda_max(P_j) <= 10^-2 lambda_max(P_0)``;
* **close to the converged values** -- ``||theta_j - theta_loss|| / ||theta^true|| <= 5 %`` (the
  criterion's threshold) for every estimate after the loss, ``theta_loss`` the estimate when
  persistency is lost;
* **covariance bounds observed** -- every eigenvalue of every simulated ``P_k`` inside the bounds
  ((3.14) for MRLS, (3.6)-(3.7) for EFRA) up to float64 rounding
  (:func:`theorems.engine.simulation.rounding_allowance`).

The printed ``P_0 = 100 I`` breaks (3.8) for EFRA (3.49)=(3.53) and (3.16) for MRLS (3.46) and
(3.54)-(3.55): their first update already makes ``P_1`` indefinite (certified by the claims
``ch3.ex*.{efra,mrls}-covariance``).  A sentence about such a run is declared twice: as printed
(``inapplicable``: the hypothesis it breaks, and the divergence at the first update) and for the
scenarios' labelled variant that starts at the largest ``P_0`` its theorem allows (``efra@nu``:
``P_0 = nu I``; ``mrls-3.46@sigma0``, ``mrls@sigma0``: ``P_0 = sigma(0) I``), the variant stated in
the claim's reading.

``uses`` links a claim only to what it rests on: the printed EFRA runs to the ill-formed (3.10)
(``ch3.efra.update-well-formed``: the run is defined by it), ``ch3.approx.examples-3-38`` to the
identity that MRLS with those coefficients is (3.38)-(3.39); the certificates of the first update and
the parameter checks are referred to (``about=``), not rested on.  Runs from a ``P_0``, a criterion,
a band or a horizon we chose are labelled variants (``variant=``), never findings.  An observation of a run does not rest
on a theorem's proof, so a refuted proof step of Theorem 3.1 (MRLS) is no gap in it; the readings
name the related claims instead.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from fractions import Fraction
from typing import Any

import numpy as np

from theorems.engine import simulation as bh

Q = Fraction

LAMBDA = Q("0.999")  # "Let lambda = 0.999" in all three examples


def default_criterion() -> dict[str, Fraction]:
    from estimators.systems import ReconvergenceCriterion

    c = ReconvergenceCriterion()
    return {"threshold": Q(str(c.threshold)), "hold": Q(int(c.hold))}


CRIT = default_criterion()

#: the family of convergence criteria a printed statement is decided over: the thesis prints no criterion, so
#: a printed statement about convergence is refuted only if it fails under every one of them (rule 5), and the
#: default criterion (5 %, hold 10) alone is a labelled variant
CRITERIA = {
    "thresholds": [Q(1, 100), Q(2, 100), Q(5, 100), Q(10, 100)],
    "holds": [Q(1), Q(10), Q(100)],
}
CRITERIA_TEXT = "relative error <= 1 %, 2 %, 5 % or 10 % for 1, 10 or 100 consecutive estimates (12 readings)"


def over_criteria(per_seed: Any) -> Any:
    """``per_seed`` decided under every criterion of ``inputs["thresholds"] x inputs["holds"]``: the margin of a seed
    is the largest over the readings (the statement holds under some reading; it fails only if it fails under all of
    them), and the quantities give each reading's margins."""

    def fn(runs: Any, inputs: Mapping[str, Any]) -> Any:
        best, q = None, {}
        for t in inputs["thresholds"]:
            for h in inputs["holds"]:
                m, _ = per_seed(runs, {**inputs, "threshold": t, "hold": h})
                m = np.asarray(m, dtype=float)
                q[f"margin per seed, criterion {float(t):g} hold {int(h)}"] = [round(float(v), 6) for v in m]
                best = m if best is None else np.fmax(best, m)
        q["readings with margin >= 0 (seed 0)"] = [
            k.removeprefix("margin per seed, ") for k, v in q.items() if isinstance(v, list) and v and v[0] >= 0
        ]
        return best, q

    return fn


EX2_CHANGE_PLUS_BAND = 50_000 + 25_000 + 100  # quick horizon of Example 2: the band's upper end plus the longest hold


def criterion_of(inputs: Mapping[str, Any]) -> Any:
    from estimators.systems import ReconvergenceCriterion

    return ReconvergenceCriterion(threshold=float(inputs["threshold"]), hold=int(inputs["hold"]))


def criterion_text() -> str:
    from estimators.systems import ReconvergenceCriterion

    return ReconvergenceCriterion(float(CRIT["threshold"]), int(CRIT["hold"])).describe()


def segments_of(run: bh.SimRun, crit: Any) -> list[tuple[Any, ...]]:
    """Per seed: the criterion's Convergence of each segment (initial, then after each change)."""
    return [crit(run.errors[:, b], run.changes) for b in range(len(run.seeds))]


def steps_of(c: Any, cap: int) -> int:
    return cap if c.steps is None else int(c.steps)


def norm_true(run: bh.SimRun) -> np.ndarray:
    return np.linalg.norm(run.theta_true, axis=-1)[:, None]  # (K+1, 1)


def scenario_horizon(ctx: Any, name: str, quick: int | None = None, full: int | None = None) -> int:
    from estimators.scenarios import scenario

    K = full if full is not None else scenario(name).horizon
    return quick if (quick is not None and ctx.budget.short_horizons) else K


def scenario_inputs(ctx: Any, name: str, horizon: int, **params: Any) -> dict[str, Any]:
    return {"seeds": list(bh.seeds_for(ctx, name)), "horizon": horizon, **params}


def budget_note(ctx: Any, name: str, horizon: int) -> dict[str, Any]:
    from estimators.scenarios import scenario

    full = scenario(name).horizon
    out: dict[str, Any] = {"criterion": criterion_text()}
    if horizon < full:
        out["budget_note"] = (
            f"quick budget: horizon shortened from the scenario's {full} to {horizon} samples; standard and "
            "deep run the full horizon"
        )
    return out


# ---- relations -------------------------------------------------------------------------------
def rho_ratio(runs: Mapping[str, bh.SimRun], a: str, ref: str = "rls") -> np.ndarray:
    A, R = runs[a], runs[ref]
    nt = norm_true(R)
    d = np.linalg.norm(A.theta - R.theta, axis=-1) / nt
    e = R.errors
    return np.sqrt(np.mean(d**2, axis=0)) / np.sqrt(np.mean(e**2, axis=0))


def similar_to_rls(a: str):
    def per_seed(runs, inputs):
        rho = rho_ratio(runs, a)
        return 1.0 - rho, {f"rho ({a} vs rls), per seed": [round(float(v), 4) for v in rho]}

    return per_seed


def within_bounds(key: str, lo_label: str, hi_label: str, k_from: int):
    """Every eigenvalue of P_k (k >= k_from) within [lo, hi], relative margin plus rounding allowance."""

    def per_seed(runs, inputs):
        r = runs[key]
        lo, hi = r.bounds[lo_label], r.bounds[hi_label]
        tol = bh.rounding_allowance(r.P0.shape[0])
        mn = np.min(r.eig_min[k_from:], axis=0)
        mx = np.max(r.eig_max[k_from:], axis=0)
        m = np.minimum(mn / lo - 1.0, 1.0 - mx / hi) + tol
        return m, {
            f"{lo_label}": lo,
            f"{hi_label}": hi,
            "smallest eigenvalue observed": float(np.min(mn)),
            "largest eigenvalue observed": float(np.max(mx)),
            "rounding allowance (relative)": tol,
            "P_0": f"{r.P0[0, 0]:.17g} I",
        }

    return per_seed


# ---- declarations ----------------------------------------------------------------------------
def ScenarioRuns(  # noqa: N802 -- the source of the engine, with this module's criterion note
    runs: Sequence[tuple[bh.SeedRelation, Any]], printed: tuple[str, Sequence[str], Sequence[str]] | None = None
) -> bh.ScenarioRuns:
    """:class:`theorems.engine.simulation.ScenarioRuns` whose evidence notes the reconvergence criterion
    and the quick budget's shortened horizons (:func:`budget_note`)."""
    return bh.ScenarioRuns(tuple(runs), printed, note=budget_note)


def std_inputs(name: str, **params: Any):
    """inputs(ctx) for scenario ``name`` at its horizon with the default criterion and ``params``."""

    def make(ctx: Any) -> dict[str, Any]:
        return scenario_inputs(ctx, name, scenario_horizon(ctx, name), **CRIT, **params)

    return make


def ex2_inputs(**params: Any):
    """inputs(ctx) for Example 2: its horizon, shortened in the quick budget (see EX2_CHANGE_PLUS_BAND)."""

    def make(ctx: Any) -> dict[str, Any]:
        return scenario_inputs(
            ctx, "example2", scenario_horizon(ctx, "example2", quick=EX2_CHANGE_PLUS_BAND), **CRIT, **params
        )

    return make


RHO = "rho = RMS_j ||theta^{A}_j - theta^RLS_j|| / RMS_j ||theta^RLS_j - theta^true_j|| over the whole run (j = 0..K)"

SEEDS_TEXT = (
    "Over seeded noise realisations (8 quick, 32 standard, 64 deep) the statement holds when the 95% Wilson "
    "interval of the fraction of seeds satisfying it lies above 1/2 (what a run typically shows), fails when it "
    "lies below."
)

"""Sections 3.6 and 3.8-3.10: the behaviours Examples 1-3 describe, measured by simulation.

Each sentence of the examples that describes a run ("Figure 3.1 shows the similarity ...",
"RLS and MRLS quickly converge ... reconverge after approximately 20,000 steps", "the RLS
covariance diverges", ...) is a claim whose vague words are read as explicit relations on the
runs of the scenarios of :mod:`estimators.scenarios` (see :mod:`theorems.thesis.common.behaviour` for how runs
are made, shared, decided over seeds and replayed).  The readings, stated in each claim:

* **converged** -- the criterion of :class:`estimators.systems.ReconvergenceCriterion`, the
  scenarios' default: relative error ``r_j = ||theta_j - theta_j^true|| / ||theta_j^true|| <= 5 %``
  for 10 consecutive estimates before the next change; steps counted from the segment's start;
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
  (:func:`theorems.thesis.common.behaviour.rounding_allowance`).

The printed ``P_0 = 100 I`` breaks (3.8) for EFRA (3.49)=(3.53) and (3.16) for MRLS (3.46) and
(3.54)-(3.55): their first update already makes ``P_1`` indefinite (certified by the claims
``ch3.ex*.{efra,mrls}-covariance``).  A sentence about such a run is declared twice: as printed
(``inapplicable``: the hypothesis it breaks, and the divergence at the first update) and for the
scenarios' labelled variant that starts at the largest ``P_0`` its theorem allows (``efra@nu``:
``P_0 = nu I``; ``mrls-3.46@sigma0``, ``mrls@sigma0``: ``P_0 = sigma(0) I``), the variant stated in
the claim's reading.

``uses`` links a claim only to what it rests on: the printed-configuration claims to the
certificate of the first update and the parameter checks, ``ch3.approx.examples-3-38`` to the
identity that MRLS with those coefficients is (3.38)-(3.39).  An observation of a run does not rest
on a theorem's proof, so a refuted proof step of Theorem 3.1 (MRLS) is no gap in it; the readings
name the related claims instead.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from fractions import Fraction
from typing import Any

import numpy as np

from theorems.engine.claims import claim
from theorems.thesis.common import behaviour as bh

Q = Fraction
LAMBDA = Q("0.999")  # "Let lambda = 0.999" in all three examples
MEMORY = 1 / (1 - LAMBDA)  # 1000 steps
P0_PRINTED = Q(100)  # "P_0 = 100" (read as P_0 = 100 I)


def _defaults() -> dict[str, Fraction]:
    from estimators.systems import ReconvergenceCriterion

    c = ReconvergenceCriterion()
    return {"threshold": Q(str(c.threshold)), "hold": Q(int(c.hold))}


CRIT = _defaults()
EX2_CHANGE_PLUS_BAND = 50_000 + 25_000 + 10  # quick horizon of Example 2: the band's upper end plus the hold
EX3_LONG = 100_000  # the longest horizon the chapter's examples use (Example 2)
EX3_LONG_QUICK = 60_000


def _criterion(inputs: Mapping[str, Any]) -> Any:
    from estimators.systems import ReconvergenceCriterion

    return ReconvergenceCriterion(threshold=float(inputs["threshold"]), hold=int(inputs["hold"]))


def _criterion_text() -> str:
    from estimators.systems import ReconvergenceCriterion

    return ReconvergenceCriterion(float(CRIT["threshold"]), int(CRIT["hold"])).describe()


def _segments(run: bh.SimRun, crit: Any) -> list[tuple[Any, ...]]:
    """Per seed: the criterion's Convergence of each segment (initial, then after each change)."""
    return [crit(run.errors[:, b], run.changes) for b in range(len(run.seeds))]


def _steps(c: Any, cap: int) -> int:
    return cap if c.steps is None else int(c.steps)


def _norm_true(run: bh.SimRun) -> np.ndarray:
    return np.linalg.norm(run.theta_true, axis=-1)[:, None]  # (K+1, 1)


def _loss(run: bh.SimRun) -> int:
    """Data index of the first sample without persistency (the scenario's event)."""
    return int(run.events[0][0])


def _horizon(ctx: Any, name: str, quick: int | None = None, full: int | None = None) -> int:
    from estimators.scenarios import scenario

    K = full if full is not None else scenario(name).horizon
    return quick if (quick is not None and ctx.budget.name == "quick") else K


def _inputs(ctx: Any, name: str, horizon: int, **params: Any) -> dict[str, Any]:
    return {"seeds": list(bh.seeds_for(ctx, name)), "horizon": horizon, **params}


def _note(ctx: Any, name: str, horizon: int) -> dict[str, Any]:
    from estimators.scenarios import scenario

    full = scenario(name).horizon
    out: dict[str, Any] = {"criterion": _criterion_text()}
    if horizon < full:
        out["budget_note"] = (
            f"quick budget: horizon shortened from the scenario's {full} to {horizon} samples; standard and "
            "deep run the full horizon"
        )
    return out


# ---- relations -------------------------------------------------------------------------------
def _rho(runs: Mapping[str, bh.SimRun], a: str, ref: str = "rls") -> np.ndarray:
    A, R = runs[a], runs[ref]
    nt = _norm_true(R)
    d = np.linalg.norm(A.theta - R.theta, axis=-1) / nt
    e = R.errors
    return np.sqrt(np.mean(d**2, axis=0)) / np.sqrt(np.mean(e**2, axis=0))


def _similar(a: str):
    def per_seed(runs, inputs):
        rho = _rho(runs, a)
        return 1.0 - rho, {f"rho ({a} vs rls), per seed": [round(float(v), 4) for v in rho]}

    return per_seed


def _different(a: str):
    def per_seed(runs, inputs):
        rho = _rho(runs, a)
        return rho - 1.0, {f"rho ({a} vs rls), per seed": [round(float(v), 4) for v in rho]}

    return per_seed


def _bounds(key: str, lo_label: str, hi_label: str, k_from: int):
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


def _quick(keys: Sequence[str]):
    def per_seed(runs, inputs):
        crit = _criterion(inputs)
        memory = float(inputs["memory"])
        worst, q = None, {}
        for k in keys:
            r = runs[k]
            st = np.array([_steps(s[0], r.horizon + 1) for s in _segments(r, crit)], dtype=float)
            q[f"{k}: steps to converge initially"] = st.tolist()
            worst = st if worst is None else np.maximum(worst, st)
        return memory - worst, q

    return per_seed


def _band(keys: Sequence[str]):
    def per_seed(runs, inputs):
        crit = _criterion(inputs)
        lo, hi = float(inputs["band_lo"]), float(inputs["band_hi"])
        m, q = None, {}
        for k in keys:
            r = runs[k]
            st = np.array([_steps(s[1], r.horizon + 1) for s in _segments(r, crit)], dtype=float)
            q[f"{k}: steps to reconverge after the change"] = st.tolist()
            q.update(_crossing(r, crit, k))
            mk = np.minimum(st - lo, hi - st)
            m = mk if m is None else np.minimum(m, mk)
        return m, q

    return per_seed


def _crossing(r: bh.SimRun, crit: Any, k: str) -> dict[str, Any]:
    """How far from the threshold the errors are where the criterion first holds after the change
    (seed 0): a float64 rounding of the run (relative 1e-13 or so) cannot move the step count
    unless one of these distances is of that order."""
    c = crit(r.errors[:, 0], r.changes)[1]
    if c.steps is None:
        return {}
    j = c.start + c.steps
    t = crit.threshold
    before = float(r.errors[j - 1, 0])
    window = r.errors[j : j + crit.hold, 0]
    return {
        f"{k}: relative error at the step before (re)convergence minus threshold": before - t,
        f"{k}: threshold minus largest relative error in the hold window": float(t - np.max(window)),
    }


def _within_all_thresholds(keys: Sequence[str]):
    from estimators.systems import ReconvergenceCriterion

    def per_seed(runs, inputs):
        hi, hold = float(inputs["band_hi"]), int(inputs["hold"])
        m, q = None, {}
        for t in inputs["thresholds"]:
            crit = ReconvergenceCriterion(float(t), hold)
            for k in keys:
                r = runs[k]
                st = np.array([_steps(s[1], r.horizon + 1) for s in _segments(r, crit)], dtype=float)
                q[f"{k}: steps to reconverge, threshold {float(t):g}"] = st.tolist()
                mk = hi - st
                m = mk if m is None else np.minimum(m, mk)
        return m, q

    return per_seed


def _never_converges(key: str):
    """In no segment do `hold` consecutive errors all lie at or below the threshold: margin = the
    smallest, over windows of `hold` estimates inside a segment, of (largest error in it - threshold)."""

    def per_seed(runs, inputs):
        r = runs[key]
        t, h = float(inputs["threshold"]), int(inputs["hold"])
        bounds = [0, *r.changes, r.horizon + 1]
        m = np.full(len(r.seeds), np.inf)
        q = {}
        for i, (s, e) in enumerate(zip(bounds, bounds[1:])):
            seg = r.errors[s:e]
            win = np.lib.stride_tricks.sliding_window_view(seg, h, axis=0).max(axis=-1)  # (windows, B)
            mm = win.min(axis=0) - t
            m = np.minimum(m, mm)
            q[f"segment {i} (j {s}..{e - 1}): smallest windowed error"] = [round(float(v), 5) for v in win.min(axis=0)]
        return m, q

    return per_seed


def _cov_exceeds_P0(key: str):
    def per_seed(runs, inputs):
        r = runs[key]
        jl = _loss(r)
        p0 = float(np.max(np.linalg.eigvalsh(r.P0)))
        mx = np.max(r.eig_max[jl:], axis=0)
        first = [
            int(np.argmax(r.eig_max[jl:, b] > p0)) if np.any(r.eig_max[jl:, b] > p0) else None
            for b in range(len(r.seeds))
        ]
        rate = (np.log(mx) - np.log(r.eig_max[jl])) / max(1, r.horizon - jl)
        return np.log10(mx / p0), {
            "lambda_max(P_0)": p0,
            "lambda_max(P_j) at the loss, per seed": [float(f"{v:.4g}") for v in r.eig_max[jl]],
            "largest lambda_max(P_j) after the loss, per seed": [float(f"{v:.4g}") for v in mx],
            "steps after the loss until lambda_max(P_j) > lambda_max(P_0)": first,
            "mean growth rate of log lambda_max per step after the loss": [float(f"{v:.3g}") for v in rate],
            "ln(1/lambda) (open-loop growth rate of unexcited directions)": float(np.log(1 / float(LAMBDA))),
        }

    return per_seed


def _estimate_exceeds_theta0(key: str):
    def per_seed(runs, inputs):
        r = runs[key]
        jl = _loss(r)
        mx = np.max(r.errors[jl:], axis=0)
        first = [
            int(np.argmax(r.errors[jl:, b] > 1.0)) if np.any(r.errors[jl:, b] > 1.0) else None
            for b in range(len(r.seeds))
        ]
        return mx - r.errors[0], {
            "relative error of theta_0": float(r.errors[0, 0]),
            "largest relative error after the loss, per seed": [float(f"{v:.4g}") for v in mx],
            "steps after the loss until the error exceeds that of theta_0": first,
        }

    return per_seed


def _no_divergence(keys: Sequence[str]):
    def per_seed(runs, inputs):
        m, q = None, {}
        p0 = float(inputs["P0_printed"])
        for k in keys:
            r = runs[k]
            jl = _loss(r)
            mx = np.max(r.eig_max[jl:], axis=0)
            me = np.max(r.errors[jl:], axis=0)
            mk = np.minimum(np.log10(p0 / mx), 1.0 - me)
            m = mk if m is None else np.minimum(m, mk)
            q[f"{k}: largest lambda_max(P_j) after the loss"] = float(np.max(mx))
            q[f"{k}: largest relative error after the loss"] = float(np.max(me))
        return m, q

    return per_seed


def _close_to_zero(key: str):
    def per_seed(runs, inputs):
        r = runs[key]
        level = float(inputs["factor"]) * float(inputs["P0_printed"])
        mx = np.max(r.eig_max[1:], axis=0)
        return np.log10(level / mx), {
            "largest lambda_max(P_k), k >= 1": float(np.max(mx)),
            "level 10^-2 lambda_max(P_0 printed)": level,
            "ratio to lambda_max(P_0 printed)": float(np.max(mx)) / float(inputs["P0_printed"]),
        }

    return per_seed


def _lag(key: str, others: Sequence[str]):
    def per_seed(runs, inputs):
        crit = _criterion(inputs)
        r = runs[key]
        st = np.array([_steps(s[0], r.horizon + 1) for s in _segments(r, crit)], dtype=float)
        q = {f"{key}: steps to converge initially": st.tolist()}
        best = None
        for o in others:
            ro = runs[o]
            so = np.array([_steps(s[0], ro.horizon + 1) for s in _segments(ro, crit)], dtype=float)
            q[f"{o}: steps to converge initially"] = so.tolist()
            best = so if best is None else np.maximum(best, so)
        return st - best, q

    return per_seed


def _holds_estimates(key: str):
    def per_seed(runs, inputs):
        r = runs[key]
        jl = _loss(r)
        t = float(inputs["threshold"])
        drift = np.linalg.norm(r.theta[jl:] - r.theta[jl][None], axis=-1) / _norm_true(r)[jl:]
        md = np.max(drift, axis=0)
        first = [int(np.argmax(drift[:, b] > t)) if np.any(drift[:, b] > t) else None for b in range(len(r.seeds))]
        return t - md, {
            "largest drift ||theta_j - theta_loss|| / ||theta^true|| after the loss, per seed": [
                float(f"{v:.4g}") for v in md
            ],
            "steps after the loss until the drift exceeds the threshold": first,
            "largest relative error after the loss": float(np.max(r.errors[jl:])),
        }

    return per_seed


# ---- declarations ----------------------------------------------------------------------------
def _declare(
    cid: str,
    *,
    chapter: int = 3,
    section: str,
    label: str,
    equations: Sequence[str],
    statement: str,
    reading: str,
    relations: Sequence[tuple[bh.SeedRelation, Any]],
    uses: Sequence[str] = (),
    doc: str,
    printed: tuple[str, Sequence[str], Sequence[str]] | None = None,
    corrects: str | None = None,
    extra: Any = None,
) -> None:
    """Declare a behaviour claim checked by ``relations`` (each with an ``inputs(ctx)`` function).

    ``printed = (scenario, keys, refer)``: the claim is about the thesis's printed configuration;
    configurations that break their theorem's hypotheses give ``inapplicable`` evidence and the
    relations are then not evaluated.  ``extra(ctx)`` yields further evidence (a cross-check).
    """

    def check(ctx: Any):
        if printed is not None:
            evs = list(bh.printed_configuration(ctx, printed[0], printed[1], refer=printed[2]))
            if evs:
                yield from evs
                return
        for sr, make_inputs in relations:
            inputs = make_inputs(ctx)
            yield bh.evidence(ctx, sr, inputs, details=_note(ctx, sr.scenario, int(inputs["horizon"])))
        if extra is not None:
            yield from extra(ctx)

    check.__doc__ = doc + "\n\n" + TRUST
    check.__name__ = check.__qualname__ = "check_" + cid.replace(".", "_").replace("-", "_")
    claim(
        cid,
        chapter=chapter,
        section=section,
        label=label,
        equations=tuple(equations),
        kind="example",
        form="behaviour",
        statement=statement,
        reading=reading,
        uses=tuple(uses),
        corrects=corrects,
        relations=tuple(sr.relation for sr, _ in relations),
    )(check)


TRUST = """Trust
-----
float64 simulation of the scenario (estimators.run, fused kernels), seeded and re-run by replay;
over noise realisations a 95% Wilson interval in Arb balls; supported at best, never proved."""


def _std(name: str, **params: Any):
    """inputs(ctx) for scenario ``name`` at its horizon with the default criterion and ``params``."""

    def make(ctx: Any) -> dict[str, Any]:
        return _inputs(ctx, name, _horizon(ctx, name), **CRIT, **params)

    return make


def _ex2(**params: Any):
    """inputs(ctx) for Example 2: its horizon, shortened in the quick budget (see EX2_CHANGE_PLUS_BAND)."""

    def make(ctx: Any) -> dict[str, Any]:
        return _inputs(ctx, "example2", _horizon(ctx, "example2", quick=EX2_CHANGE_PLUS_BAND), **CRIT, **params)

    return make


RHO = "rho = RMS_j ||theta^{A}_j - theta^RLS_j|| / RMS_j ||theta^RLS_j - theta^true_j|| over the whole run (j = 0..K)"
SEEDS_TEXT = (
    "Over seeded noise realisations (8 quick, 32 standard, 64 deep) the statement holds when the 95% Wilson "
    "interval of the fraction of seeds satisfying it lies above 1/2 (what a run typically shows), fails when it "
    "lies below."
)

# ---- Example 1 (section 3.8) -----------------------------------------------------------------
EX1 = {"chapter": 3, "section": "3.8", "label": "Example 1"}
SIM_345 = bh.seed_relation(
    "similar-3-45",
    "example1: MRLS (3.45) and RLS (lambda = 0.999) estimates similar: rho < 1",
    "example1",
    ("rls", "mrls-3.45"),
    _similar("mrls-3.45"),
)
_declare(
    "ch3.ex1.sim.similarity-3-45",
    **EX1,
    equations=("(3.43)", "(3.44)", "(3.45)"),
    statement="Figure 3.1 shows the similarity between the responses for RLS and MRLS (3.45) (lambda = 0.999, P_0 = 100, theta_0 = 0).",
    reading=f"Printed configuration (RLS lambda = 0.999 and MRLS (3.45), both from P_0 = 100 I; (3.45) satisfies Theorem 3.1 (MRLS) with it). 'Similarity of the responses' (the parameter estimates of Figure 3.1(a)): {RHO} with A = MRLS (3.45) is below 1, i.e. MRLS differs from RLS by less than RLS differs from the true parameters. "
    + SEEDS_TEXT,
    relations=((SIM_345, _std("example1")),),
    doc="Example 1, (3.45): RLS and MRLS estimates compared.\n\nChecks\n------\nSimulation over seeds (theorems.thesis.common.behaviour).",
)
SIM_346 = bh.seed_relation(
    "different-3-46",
    "example1: MRLS (3.46) and RLS estimates differ: rho > 1",
    "example1",
    ("rls", "mrls-3.46"),
    _different("mrls-3.46"),
)
_declare(
    "ch3.ex1.sim.difference-3-46",
    **EX1,
    equations=("(3.46)",),
    statement="Now consider the MRLS parameters (3.46). With these parameters, Figure 3.1 shows the difference between the responses for RLS and MRLS.",
    reading=f"Printed configuration (MRLS (3.46) from P_0 = 100 I). 'The difference': {RHO} with A = MRLS (3.46) is above 1. The text names Figure 3.1; by the captions the (3.46) run is Figure 3.2.",
    relations=((SIM_346, _std("example1")),),
    uses=("ch3.ex1.params-3-46", "ch3.ex1.mrls-3-46-covariance"),
    printed=("example1", ("mrls-3.46",), ("ch3.ex1.mrls-3-46-covariance",)),
    doc="Example 1, (3.46) as printed.\n\nChecks\n------\nThe hypotheses of the printed run; simulation if they hold.",
)
SIM_346S = bh.seed_relation(
    "different-3-46-at-sigma0",
    "example1: MRLS (3.46) started at P_0 = sigma(0) I and RLS estimates differ: rho > 1",
    "example1",
    ("rls", "mrls-3.46@sigma0"),
    _different("mrls-3.46@sigma0"),
)
_declare(
    "ch3.ex1.sim.difference-3-46-at-sigma0",
    **EX1,
    equations=("(3.46)", "(3.14)"),
    statement="With the parameters (3.46), Figure 3.1 [3.2] shows the difference between the responses for RLS and MRLS -- for the variant started at P_0 = sigma(0) I.",
    reading=f"Variant mrls-3.46@sigma0 (ours): MRLS (3.46) started at P_0 = sigma(0) I = 0.0321 I, the largest P_0 that (3.16) allows, since the printed P_0 = 100 I makes P_1 indefinite (ch3.ex1.sim.difference-3-46); RLS from the printed P_0 = 100 I. 'The difference': {RHO} with A = this MRLS run is above 1. "
    + SEEDS_TEXT,
    relations=((SIM_346S, _std("example1")),),
    doc="Example 1, (3.46) from P_0 = sigma(0) I.\n\nChecks\n------\nSimulation over seeds.",
)
B_345 = bh.seed_relation(
    "bounds-3-45",
    "example1: sigma(alpha) I <= P_k <= sigma(0) I (3.14) along the MRLS (3.45) runs, k >= 1",
    "example1",
    ("mrls-3.45",),
    _bounds("mrls-3.45", "sigma(alpha) (3.14)", "sigma(0) (3.14)", 1),
    test=">=0",
)
_declare(
    "ch3.ex1.sim.bounds-3-45",
    **EX1,
    equations=("(3.45)", "(3.14)", "(3.19)"),
    statement="The covariance bounds corresponding to (3.45) are sigma(alpha) = 0.001 and sigma(0) = 1.011 x 10^4 [Figure 3.1(b): the eigenvalues of the covariance with the MRLS covariance bounds] -- observed along the run.",
    reading="Printed configuration (P_0 = 100 I). Measured fact about the run: every eigenvalue of every P_k, k >= 1, lies in [sigma(alpha), sigma(0)] with the bounds computed by (3.14) (0.001001 and 1.0001e4; the printed 1.011e4 is refuted in ch3.ex1.sigma0-3-45), up to a relative float64 rounding allowance of 64 n u. "
    + SEEDS_TEXT,
    relations=((B_345, _std("example1")),),
    doc="Example 1, (3.45): the MRLS covariance bounds observed along the runs.\n\nChecks\n------\nEigenvalues of the simulated P_k.",
)
B_346 = bh.seed_relation(
    "bounds-3-46-at-sigma0",
    "example1: sigma(alpha) I <= P_k <= sigma(0) I (3.14) along the MRLS (3.46) runs from P_0 = sigma(0) I, k >= 1",
    "example1",
    ("mrls-3.46@sigma0",),
    _bounds("mrls-3.46@sigma0", "sigma(alpha) (3.14)", "sigma(0) (3.14)", 1),
    test=">=0",
)
_declare(
    "ch3.ex1.sim.bounds-3-46-at-sigma0",
    **EX1,
    equations=("(3.46)", "(3.14)"),
    statement="The covariance bounds corresponding to (3.46) are sigma(alpha) = 0.001 and sigma(0) = 0.0321 [Figure 3.2(b)] -- observed along the run of the variant started at P_0 = sigma(0) I.",
    reading="Variant mrls-3.46@sigma0 (ours, P_0 = sigma(0) I: the printed P_0 = 100 I makes P_1 indefinite, ch3.ex1.mrls-3-46-covariance). Measured fact: every eigenvalue of every P_k, k >= 1, lies in [sigma(alpha), sigma(0)] by (3.14), up to a relative rounding allowance of 64 n u. (3.46) breaks alpha < alpha_bar, so Theorem 3.1 (MRLS) does not guarantee this: it is an observation only. "
    + SEEDS_TEXT,
    relations=((B_346, _std("example1")),),
    doc="Example 1, (3.46) from P_0 = sigma(0) I: the bounds observed.\n\nChecks\n------\nEigenvalues of the simulated P_k.",
)

# ---- Section 3.6: (3.38)-(3.39) against (3.3)-(3.4) on the examples' data --------------------
APPROX_1 = bh.seed_relation(
    "approx-example1",
    "example1: (3.38)-(3.39) and (3.3)-(3.4) (lambda = 0.999) estimates similar: rho < 1",
    "example1",
    ("rls", "rec-3.38"),
    _similar("rec-3.38"),
)
APPROX_2 = bh.seed_relation(
    "approx-example2",
    "example2: (3.38)-(3.39) and (3.3)-(3.4) (lambda = 0.999) estimates similar: rho < 1",
    "example2",
    ("rls", "rec-3.38"),
    _similar("rec-3.38"),
)
_declare(
    "ch3.approx.examples-3-38",
    section="3.6",
    label="Section 3.6 (approximation of RLS by MRLS)",
    equations=("(3.3)", "(3.4)", "(3.38)", "(3.39)"),
    statement="For lambda ~ 1, this difference is small, and the examples in Section VIII show that (3.38), (3.39) numerically approximate (3.3), (3.4).",
    reading=f"(3.38)-(3.39) with lambda = 0.999 (run as MRLS with alpha = 1, gamma = 1/lambda, beta = delta = 0, eps_k = lambda, eta_k = 1, which is (3.38)-(3.39) term by term) and RLS (3.3)-(3.4) with lambda = 0.999, both from P_0 = 100 I, on the data of Example 1 (section 3.8, the example of MRLS approximating RLS) and of Example 2 (section 3.9: 'Section VIII' in the paper's numbering, where Sections VII-IX are the three examples): {RHO} with A = (3.38)-(3.39) is below 1 on each. Example 2 is noise free with a deterministic input (one run); on Example 1: "
    + SEEDS_TEXT,
    relations=((APPROX_1, _std("example1")), (APPROX_2, _ex2())),
    uses=("ch3.approx.eps-eta-choice.corrected",),
    doc="(3.38)-(3.39) against (3.3)-(3.4) on the examples' data.\n\nChecks\n------\nSimulation on Examples 1 and 2.\n\nNotes\n-----\nNo example of the thesis runs (3.38)-(3.39): the examples run MRLS (3.45), (3.46), (3.50), (3.54); 'Section VIII' is Example 2 in the paper's numbering while the conclusions cite 'Section VII' for the approximation.",
)

# ---- Example 2 (section 3.9) -----------------------------------------------------------------
EX2 = {"chapter": 3, "section": "3.9", "label": "Example 2"}


QUICK = bh.seed_relation(
    "quick-convergence",
    "example2: RLS and MRLS (3.50) converge initially within 1/(1 - lambda) = 1000 steps",
    "example2",
    ("rls", "mrls"),
    _quick(("rls", "mrls")),
    test=">=0",
)
_declare(
    "ch3.ex2.sim.quick-convergence",
    **EX2,
    equations=("(3.47)", "(3.48)", "(3.50)"),
    statement="In contrast, RLS and MRLS quickly converge to the true parameter values.",
    reading="Printed configuration (RLS lambda = 0.999, MRLS (3.50), P_0 = 100 I, which (3.50) satisfies). 'Converge': the criterion of estimators.systems.ReconvergenceCriterion (relative error <= 5% for 10 consecutive estimates); 'quickly': within the memory length 1/(1 - lambda) = 1000 steps of RLS with lambda = 0.999. Noise free with a deterministic input: one run.",
    relations=((QUICK, _ex2(memory=MEMORY)),),
    doc="Example 2: initial convergence of RLS and MRLS.\n\nChecks\n------\nOne deterministic simulation.",
)
BAND = bh.seed_relation(
    "reconvergence-band",
    "example2: RLS and MRLS (3.50) reconverge after the change in [15000, 25000] steps (approximately 20,000)",
    "example2",
    ("rls", "mrls"),
    _band(("rls", "mrls")),
    test=">=0",
)


def _sensitivity(ctx: Any) -> dict[str, Any]:
    from estimators.systems import ReconvergenceCriterion

    K = _horizon(ctx, "example2", quick=EX2_CHANGE_PLUS_BAND)
    out = {}
    for t in (0.01, 0.02, 0.05, 0.1, 0.2):
        crit = ReconvergenceCriterion(t, int(CRIT["hold"]))
        row = {}
        for k in ("rls", "mrls"):
            r = bh.simulate("example2", k, (0,), K)
            c = crit(r.errors[:, 0], r.changes)
            row[k] = [None if s.steps is None else s.steps for s in c]
        out[f"threshold {t:g}"] = row
    return out


def _check_band(ctx: Any):
    """Example 2: 'reconverge to the new values after approximately 20,000 steps'.

    Checks
    ------
    One deterministic simulation; the steps to reconverge under the default criterion, their
    distance to the band of one significant digit, and their sensitivity to the threshold.  In the
    deep budget, the float64 step counts are cross-checked against the same runs in mpmath at 30
    digits (:func:`theorems.thesis.common.behaviour.cross_check_steps`).

    Trust
    -----
    float64 simulation, re-run by replay; the mpmath re-run in the deep budget.

    Notes
    -----
    The quick-convergence half of the sentence is ch3.ex2.sim.quick-convergence.
    """
    inputs = _ex2(band_lo=Q(15_000), band_hi=Q(25_000))(ctx)
    details = {
        **_note(ctx, "example2", int(inputs["horizon"])),
        "steps (initial, after the change) by threshold, hold 10": _sensitivity(ctx),
    }
    yield bh.evidence(ctx, BAND, inputs, details=details)
    if ctx.budget.long:  # deep: the float64 step counts against the same runs in mpmath (about 2 minutes)
        yield bh.cross_check_steps("example2", ("rls", "mrls"), EX2_CHANGE_PLUS_BAND, _criterion(inputs))


claim(
    "ch3.ex2.sim.reconvergence-20000",
    **EX2,
    equations=("(3.47)", "(3.48)", "(3.50)"),
    kind="example",
    form="behaviour",
    statement="In contrast, RLS and MRLS quickly converge to the true parameter values, and then reconverge to the new values after approximately 20,000 steps.",
    reading="Printed configuration (RLS lambda = 0.999, MRLS (3.50), P_0 = 100 I). 'Reconverge': the criterion of estimators.systems.ReconvergenceCriterion (5%, hold 10), steps counted from the change (data index j = 50,000, thesis k = 50,001); 'approximately 20,000': within the number at its printed precision, one significant digit: [15,000, 25,000], for both RLS and MRLS. Noise free with a deterministic input: one run. The evidence lists the steps for thresholds 1%-20%.",
    relations=(BAND.relation,),
)(_check_band)


def _cross_check_thresholds(ctx: Any):
    """Deep budget: the float64 step counts at every threshold against the same runs in mpmath."""
    from estimators.systems import ReconvergenceCriterion

    if ctx.budget.long:
        crits = [ReconvergenceCriterion(t, int(CRIT["hold"])) for t in (0.01, 0.02, 0.05, 0.1)]
        yield bh.cross_check_steps("example2", ("rls", "mrls"), EX2_CHANGE_PLUS_BAND, crits)


WITHIN = bh.seed_relation(
    "reconvergence-within",
    "example2: RLS and MRLS (3.50) reconverge within 25,000 steps of the change for thresholds 1%, 2%, 5%, 10%",
    "example2",
    ("rls", "mrls"),
    _within_all_thresholds(("rls", "mrls")),
    test=">=0",
)
_declare(
    "ch3.ex2.sim.reconvergence-20000.corrected",
    **EX2,
    equations=("(3.47)", "(3.48)", "(3.50)"),
    statement="Corrected: RLS and MRLS reconverge to the new values within approximately 20,000 steps (RLS after about 15,000, MRLS after about 16,000 under the 5% criterion).",
    reading="Printed configuration. 'Within approximately 20,000': at most 25,000 steps (20,000 at its printed precision) after the change, for both RLS and MRLS and for every threshold 1%, 2%, 5%, 10% of the criterion (hold 10), so that the corrected statement does not rest on the choice of threshold. One deterministic run.",
    relations=((WITHIN, _ex2(band_hi=Q(25_000), thresholds=[Q(1, 100), Q(2, 100), Q(5, 100), Q(10, 100)])),),
    corrects="ch3.ex2.sim.reconvergence-20000",
    extra=_cross_check_thresholds,
    doc="Example 2: reconvergence within 20,000 steps at the printed precision.\n\nChecks\n------\nOne deterministic simulation, four thresholds.",
)
NOCONV = bh.seed_relation(
    "efra-no-convergence",
    "example2: EFRA (3.49) meets the convergence criterion in neither segment",
    "example2",
    ("efra",),
    _never_converges("efra"),
)
_declare(
    "ch3.ex2.sim.efra-no-convergence",
    **EX2,
    equations=("(3.49)",),
    statement="The choice of constraint on the covariance prevents convergence of EFRA to the true value both before and after the parameter change.",
    reading="Printed configuration (EFRA (3.49) from P_0 = 100 I).",
    relations=((NOCONV, _ex2()),),
    uses=("ch3.ex2.params-3-49", "ch3.ex2.efra-covariance"),
    printed=("example2", ("efra",), ("ch3.ex2.efra-covariance",)),
    doc="Example 2, EFRA as printed.\n\nChecks\n------\nThe hypotheses of the printed run; simulation if they hold.",
)
NOCONV_NU = bh.seed_relation(
    "efra-no-convergence-at-nu",
    "example2: EFRA (3.49) started at P_0 = nu I meets the convergence criterion in neither segment",
    "example2",
    ("efra@nu",),
    _never_converges("efra@nu"),
)
_declare(
    "ch3.ex2.sim.efra-no-convergence-at-nu",
    **EX2,
    equations=("(3.49)", "(3.7)"),
    statement="The choice of constraint on the covariance prevents convergence of EFRA to the true value both before and after the parameter change -- for the variant started at P_0 = nu I.",
    reading="Variant efra@nu (ours): EFRA (3.49) started at P_0 = nu I = 5.015 I, the largest P_0 that (3.8) allows (the printed P_0 = 100 I makes P_1 indefinite, ch3.ex2.efra-covariance). 'Prevents convergence before and after the change': in neither segment (before j = 50,000; after it, to the horizon) do 10 consecutive estimates have relative error <= 5% (the criterion of estimators.systems.ReconvergenceCriterion); the margin is the smallest, over windows of 10 estimates, of the largest error in the window minus 5%. One deterministic run.",
    relations=((NOCONV_NU, _ex2()),),
    doc="Example 2, EFRA from P_0 = nu I.\n\nChecks\n------\nOne deterministic simulation.",
)
B_350 = bh.seed_relation(
    "bounds-3-50",
    "example2: sigma(alpha) I <= P_k <= sigma(0) I (3.14) along the MRLS (3.50) run, k >= 1",
    "example2",
    ("mrls",),
    _bounds("mrls", "sigma(alpha) (3.14)", "sigma(0) (3.14)", 1),
    test=">=0",
)
_declare(
    "ch3.ex2.sim.bounds-3-50",
    **EX2,
    equations=("(3.50)", "(3.14)", "(3.19)"),
    statement="Figure 3.3 shows the parameter estimates and covariance eigenvalues for RLS, EFRA, and MRLS, along with the EFRA and MRLS covariance bounds -- the MRLS (3.50) eigenvalues inside its bounds.",
    reading="Printed configuration (MRLS (3.50), P_0 = 100 I, which satisfies (3.16)). Measured fact: every eigenvalue of every P_k, k >= 1, in [sigma(alpha), sigma(0)] by (3.14) (0.00101 and 101.0), up to a relative float64 rounding allowance of 64 n u. One deterministic run.",
    relations=((B_350, _ex2()),),
    doc="Example 2: the MRLS covariance bounds observed.\n\nChecks\n------\nEigenvalues of the simulated P_k.",
)
B_349 = bh.seed_relation(
    "bounds-3-49-at-nu",
    "example2: sigma I <= P_k <= nu I (3.6)-(3.7) along the EFRA (3.49) run from P_0 = nu I, k >= 0",
    "example2",
    ("efra@nu",),
    _bounds("efra@nu", "sigma (3.6)", "nu (3.7)", 0),
    test=">=0",
)
_declare(
    "ch3.ex2.sim.bounds-3-49-at-nu",
    **EX2,
    equations=("(3.49)", "(3.6)", "(3.7)"),
    statement="Figure 3.3 shows ... the EFRA and MRLS covariance bounds -- the EFRA (3.49) eigenvalues inside [sigma, nu], for the variant started at P_0 = nu I.",
    reading="Variant efra@nu (ours, P_0 = nu I: the printed P_0 = 100 I makes P_1 indefinite, ch3.ex2.efra-covariance). Measured fact: every eigenvalue of every P_k, k >= 0, in [sigma, nu] by (3.6)-(3.7) (2.508 and 5.015), up to a relative rounding allowance of 64 n u. One deterministic run.",
    relations=((B_349, _ex2()),),
    doc="Example 2: the EFRA covariance bounds observed (variant).\n\nChecks\n------\nEigenvalues of the simulated P_k.",
)

# ---- Example 3 (section 3.10) ----------------------------------------------------------------
EX3 = {"chapter": 3, "section": "3.10", "label": "Example 3"}
LOSS = "after the loss of persistency (data index j >= 5000, thesis k > 5000 by (3.52))"


def _ex3_long(ctx: Any) -> dict[str, Any]:
    K = EX3_LONG_QUICK if ctx.budget.name == "quick" else EX3_LONG
    return _inputs(ctx, "example3", K, **CRIT)


HOLD_LONG = bh.seed_relation(
    "mrls-holds-estimates-long",
    f"example3: MRLS (3.54)-(3.55) from P_0 = sigma(0) I: ||theta_j - theta_loss|| / ||theta^true|| <= 5% for all j {LOSS}, to a long horizon",
    "example3",
    ("mrls@sigma0",),
    _holds_estimates("mrls@sigma0"),
)


def _check_long(ctx: Any):
    """Example 3, MRLS variant: the estimates kept near their converged values, long horizon.

    Checks
    ------
    Simulation over seeds to 100,000 samples (60,000 in the quick budget).

    Trust
    -----
    float64 simulation, re-run by replay; Wilson interval in Arb balls.
    """
    inputs = _ex3_long(ctx)
    details = {"criterion": _criterion_text()}
    if int(inputs["horizon"]) < EX3_LONG:
        details["budget_note"] = (
            f"quick budget: horizon {inputs['horizon']} instead of {EX3_LONG}; standard and deep run {EX3_LONG}"
        )
    yield bh.evidence(ctx, HOLD_LONG, inputs, details=details)


# declared before the other Example 3 claims so that its long run is made first and the
# scenario-horizon claims use its prefix (theorems.thesis.common.behaviour caches runs and serves prefixes)
claim(
    "ch3.ex3.sim.mrls-holds-estimates-long-at-sigma0",
    **EX3,
    equations=("(3.52)", "(3.54)", "(3.55)"),
    kind="example",
    form="behaviour",
    statement="The MRLS covariance is bounded to be close to zero, ... but also maintaining the estimates close to the converged values, even when persistency is lost -- for as long as it stays lost.",
    reading=f"Variant mrls@sigma0 (ours, P_0 = sigma(0) I = 0.0321 I). 'Even when persistency is lost' read for as long as (3.52) keeps it lost: to a horizon of {EX3_LONG} samples (the longest horizon the chapter's examples use, Example 2's; {EX3_LONG_QUICK} in the quick budget). 'Close to the converged values': ||theta_j - theta_loss|| / ||theta^true|| <= 5% (the criterion's threshold) for every j {LOSS}, theta_loss = theta_5000. "
    + SEEDS_TEXT,
    relations=(HOLD_LONG.relation,),
)(_check_long)

RLS_COV = bh.seed_relation(
    "rls-covariance-diverges",
    f"example3: RLS lambda_max(P_j) exceeds lambda_max(P_0) = 100 for some j {LOSS}, within the horizon",
    "example3",
    ("rls",),
    _cov_exceeds_P0("rls"),
)
_declare(
    "ch3.ex3.sim.rls-covariance-diverges",
    **EX3,
    equations=("(3.51)", "(3.52)"),
    statement="When the driving signal loses persistency at k = 5000, the RLS covariance diverges.",
    reading=f"Printed configuration (RLS lambda = 0.999 from P_0 = 100 I). 'Diverges' within the scenario's horizon (20,000 samples, our choice: the figure is missing): the largest eigenvalue of P_j exceeds that of the initial covariance P_0 (the prior uncertainty, 100) for some j {LOSS}, i.e. the estimator becomes less certain than before any data; the margin is log10 of the largest ratio; the growth rate of log lambda_max is reported against ln(1/lambda). "
    + SEEDS_TEXT,
    relations=((RLS_COV, _std("example3")),),
    doc="Example 3: the RLS covariance after the loss of persistency.\n\nChecks\n------\nSimulation over seeds.",
)
RLS_EST = bh.seed_relation(
    "rls-estimates-diverge",
    f"example3: RLS relative error exceeds that of theta_0 = 0 (which is 1) for some j {LOSS}, within the horizon",
    "example3",
    ("rls",),
    _estimate_exceeds_theta0("rls"),
)
_declare(
    "ch3.ex3.sim.rls-estimates-diverge",
    **EX3,
    equations=("(3.51)", "(3.52)"),
    statement="When the driving signal loses persistency at k = 5000, ... the RLS parameter estimates diverge from the true parameter values.",
    reading=f"Printed configuration (RLS lambda = 0.999, theta_0 = 0, P_0 = 100 I). 'Diverge from the true values' within the scenario's horizon (20,000): for some j {LOSS} the estimate is farther from the true parameters than the initial guess theta_0 = 0, relative error > 1; margin = largest relative error after the loss minus 1. "
    + SEEDS_TEXT,
    relations=((RLS_EST, _std("example3")),),
    doc="Example 3: the RLS estimates after the loss of persistency.\n\nChecks\n------\nSimulation over seeds.",
)
NODIV = bh.seed_relation(
    "no-divergence",
    f"example3: EFRA (3.53) and MRLS (3.54)-(3.55): lambda_max(P_j) <= lambda_max(P_0) = 100 and relative error <= 1 for all j {LOSS}",
    "example3",
    ("efra", "mrls"),
    _no_divergence(("efra", "mrls")),
)
_declare(
    "ch3.ex3.sim.no-divergence",
    **EX3,
    equations=("(3.53)", "(3.54)", "(3.55)"),
    statement="Since EFRA and MRLS both have bounded covariance, neither can diverge.",
    reading="Printed configuration (EFRA (3.53) and MRLS (3.54)-(3.55), both from P_0 = 100 I).",
    relations=((NODIV, _std("example3", P0_printed=P0_PRINTED)),),
    uses=("ch3.ex3.params-3-53", "ch3.ex3.params-3-54", "ch3.ex3.efra-covariance", "ch3.ex3.mrls-covariance"),
    printed=("example3", ("efra", "mrls"), ("ch3.ex3.efra-covariance", "ch3.ex3.mrls-covariance")),
    doc="Example 3, EFRA and MRLS as printed.\n\nChecks\n------\nThe hypotheses of the printed runs; simulation if they hold.",
)
NODIV_V = bh.seed_relation(
    "no-divergence-variants",
    f"example3: EFRA (3.53) from P_0 = nu I and MRLS (3.54)-(3.55) from P_0 = sigma(0) I: lambda_max(P_j) <= 100 and relative error <= 1 for all j {LOSS}",
    "example3",
    ("efra@nu", "mrls@sigma0"),
    _no_divergence(("efra@nu", "mrls@sigma0")),
)
_declare(
    "ch3.ex3.sim.no-divergence-variants",
    **EX3,
    equations=("(3.53)", "(3.54)", "(3.55)"),
    statement="Since EFRA and MRLS both have bounded covariance, neither can diverge -- for the variants started at P_0 = nu I and P_0 = sigma(0) I.",
    reading=f"Variants efra@nu (P_0 = nu I = 5.015 I) and mrls@sigma0 (P_0 = sigma(0) I = 0.0321 I), ours: the printed P_0 = 100 I makes P_1 indefinite for both (ch3.ex3.sim.no-divergence). 'Neither can diverge', in the sense of the RLS claims ch3.ex3.sim.rls-covariance-diverges and ch3.ex3.sim.rls-estimates-diverge: for all j {LOSS} within the scenario's horizon (20,000), lambda_max(P_j) <= lambda_max(P_0 printed) = 100 and relative error <= 1 (no worse than theta_0 = 0). "
    + SEEDS_TEXT,
    relations=((NODIV_V, _std("example3", P0_printed=P0_PRINTED)),),
    doc="Example 3, EFRA and MRLS variants after the loss of persistency.\n\nChecks\n------\nSimulation over seeds.",
)
MRLS_PRINTED = ("example3", ("mrls",), ("ch3.ex3.mrls-covariance",))
ZERO = bh.seed_relation(
    "mrls-close-to-zero",
    "example3: MRLS (3.54)-(3.55): lambda_max(P_k) <= 10^-2 lambda_max(P_0 printed) = 1 for all k >= 1",
    "example3",
    ("mrls",),
    _close_to_zero("mrls"),
)
_declare(
    "ch3.ex3.sim.mrls-close-to-zero",
    **EX3,
    equations=("(3.54)", "(3.55)"),
    statement="The MRLS covariance is bounded to be close to zero, causing a lag in the initial estimate convergence, but also maintaining the estimates close to the converged values, even when persistency is lost.",
    reading="Printed configuration (MRLS (3.54)-(3.55) from P_0 = 100 I); the three parts are checked for the variant by ch3.ex3.sim.mrls-close-to-zero-at-sigma0, ch3.ex3.sim.mrls-lag-at-sigma0, ch3.ex3.sim.mrls-holds-estimates-at-sigma0.",
    relations=((ZERO, _std("example3", P0_printed=P0_PRINTED, factor=Q(1, 100))),),
    uses=("ch3.ex3.params-3-54", "ch3.ex3.mrls-covariance"),
    printed=MRLS_PRINTED,
    doc="Example 3, MRLS as printed.\n\nChecks\n------\nThe hypotheses of the printed run; simulation if they hold.",
)
ZERO_V = bh.seed_relation(
    "mrls-close-to-zero-at-sigma0",
    "example3: MRLS (3.54)-(3.55) from P_0 = sigma(0) I: lambda_max(P_k) <= 10^-2 lambda_max(P_0 printed) = 1 for all k >= 1",
    "example3",
    ("mrls@sigma0",),
    _close_to_zero("mrls@sigma0"),
)
_declare(
    "ch3.ex3.sim.mrls-close-to-zero-at-sigma0",
    **EX3,
    equations=("(3.54)", "(3.55)", "(3.14)"),
    statement="The MRLS covariance is bounded to be close to zero -- for the variant started at P_0 = sigma(0) I.",
    reading="Variant mrls@sigma0 (ours, P_0 = sigma(0) I = 0.0321 I). 'Close to zero': at least two orders of magnitude below the printed initial covariance that RLS and EFRA start from, lambda_max(P_k) <= 10^-2 lambda_max(P_0) = 1 for every k >= 1 (the ratio itself is reported); margin log10(1 / largest lambda_max). "
    + SEEDS_TEXT,
    relations=((ZERO_V, _std("example3", P0_printed=P0_PRINTED, factor=Q(1, 100))),),
    doc="Example 3, MRLS variant: the size of the covariance.\n\nChecks\n------\nSimulation over seeds.",
)
LAG = bh.seed_relation(
    "mrls-lag-at-sigma0",
    "example3: MRLS (3.54)-(3.55) from P_0 = sigma(0) I converges initially later than RLS and EFRA (from P_0 = nu I)",
    "example3",
    ("mrls@sigma0", "rls", "efra@nu"),
    _lag("mrls@sigma0", ("rls", "efra@nu")),
)
_declare(
    "ch3.ex3.sim.mrls-lag-at-sigma0",
    **EX3,
    equations=("(3.54)", "(3.55)"),
    statement="The MRLS covariance is bounded to be close to zero, causing a lag in the initial estimate convergence -- for the variant started at P_0 = sigma(0) I.",
    reading="Variants mrls@sigma0 (P_0 = sigma(0) I) and efra@nu (P_0 = nu I), ours; RLS as printed. 'A lag in the initial estimate convergence': MRLS meets the convergence criterion (5%, hold 10) strictly later than both RLS and EFRA; margin = MRLS's steps minus the larger of theirs. (Whether the small covariance causes it is not checked: only the order of the convergence times.) "
    + SEEDS_TEXT,
    relations=((LAG, _std("example3")),),
    doc="Example 3, MRLS variant: the initial convergence lags.\n\nChecks\n------\nSimulation over seeds.",
)
HOLD = bh.seed_relation(
    "mrls-holds-estimates-at-sigma0",
    f"example3: MRLS (3.54)-(3.55) from P_0 = sigma(0) I: ||theta_j - theta_loss|| / ||theta^true|| <= 5% for all j {LOSS}, within the horizon",
    "example3",
    ("mrls@sigma0",),
    _holds_estimates("mrls@sigma0"),
)
_declare(
    "ch3.ex3.sim.mrls-holds-estimates-at-sigma0",
    **EX3,
    equations=("(3.52)", "(3.54)", "(3.55)"),
    statement="... but also maintaining the estimates close to the converged values, even when persistency is lost -- for the variant started at P_0 = sigma(0) I, within the scenario's horizon.",
    reading=f"Variant mrls@sigma0 (ours, P_0 = sigma(0) I). Within the scenario's horizon (20,000 samples, our choice: the figure is missing; the long-horizon reading is ch3.ex3.sim.mrls-holds-estimates-long-at-sigma0): ||theta_j - theta_loss|| / ||theta^true|| <= 5% (the criterion's threshold) for every j {LOSS}, theta_loss = theta_5000. "
    + SEEDS_TEXT,
    relations=((HOLD, _std("example3")),),
    doc="Example 3, MRLS variant: the estimates kept near their converged values.\n\nChecks\n------\nSimulation over seeds.",
)
B_353 = bh.seed_relation(
    "bounds-3-53-at-nu",
    "example3: sigma I <= P_k <= nu I (3.6)-(3.7) along the EFRA (3.53) runs from P_0 = nu I, k >= 0",
    "example3",
    ("efra@nu",),
    _bounds("efra@nu", "sigma (3.6)", "nu (3.7)", 0),
    test=">=0",
)
_declare(
    "ch3.ex3.sim.bounds-3-53-at-nu",
    **EX3,
    equations=("(3.53)", "(3.6)", "(3.7)"),
    statement="Figure 3.4(b) shows the eigenvalues of the covariance matrix with EFRA covariance bounds -- the EFRA (3.53) eigenvalues inside [sigma, nu], for the variant started at P_0 = nu I.",
    reading="Variant efra@nu (ours, P_0 = nu I: the printed P_0 = 100 I makes P_1 indefinite, ch3.ex3.efra-covariance). Measured fact: every eigenvalue of every P_k, k >= 0, in [sigma, nu] by (3.6)-(3.7), up to a relative rounding allowance of 64 n u. "
    + SEEDS_TEXT,
    relations=((B_353, _std("example3")),),
    doc="Example 3: the EFRA covariance bounds observed (variant).\n\nChecks\n------\nEigenvalues of the simulated P_k.",
)
B_354 = bh.seed_relation(
    "bounds-3-54-at-sigma0",
    "example3: sigma(alpha) I <= P_k <= sigma(0) I (3.14) along the MRLS (3.54)-(3.55) runs from P_0 = sigma(0) I, k >= 1",
    "example3",
    ("mrls@sigma0",),
    _bounds("mrls@sigma0", "sigma(alpha) (3.14)", "sigma(0) (3.14)", 1),
    test=">=0",
)
_declare(
    "ch3.ex3.sim.bounds-3-54-at-sigma0",
    **EX3,
    equations=("(3.54)", "(3.55)", "(3.14)"),
    statement="Figure 3.4(b) shows the eigenvalues of the covariance matrix with ... MRLS covariance bounds -- the MRLS (3.54)-(3.55) eigenvalues inside [sigma(alpha), sigma(0)], for the variant started at P_0 = sigma(0) I.",
    reading="Variant mrls@sigma0 (ours, P_0 = sigma(0) I: the printed P_0 = 100 I makes P_1 indefinite, ch3.ex3.mrls-covariance). Measured fact: every eigenvalue of every P_k, k >= 1, in [sigma(alpha), sigma(0)] by (3.14) (0.001009 and 0.0321), up to a relative rounding allowance of 64 n u. (3.54) breaks alpha < alpha_bar (0.991 > 0.9678), so Theorem 3.1 (MRLS) does not guarantee this: an observation only. "
    + SEEDS_TEXT,
    relations=((B_354, _std("example3")),),
    doc="Example 3: the MRLS covariance bounds observed (variant).\n\nChecks\n------\nEigenvalues of the simulated P_k.",
)

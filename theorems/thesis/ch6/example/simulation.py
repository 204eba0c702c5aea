"""Section 6.6 and Figure 6.1: the behaviours the text describes, measured by simulation over seeds.

The runs are those of the scenario ``sec6.6`` (:mod:`estimators.scenarios`: (6.33)-(6.35), sensor noise
sigma = 0.025, theta_0 = 0, P_0 = I, tau = 10, eps = 0.1 -- the thesis gives neither of the last four),
made, shared and decided over seeds by :mod:`theorems.engine.simulation` (8 seeds quick, 32
standard, 64 deep; the input is deterministic, so the seeds are noise realisations).  The readings:

* **reconverges more quickly** -- fewer steps to reconverge after the change under the scenarios'
  criterion (:class:`estimators.systems.ReconvergenceCriterion`: relative error <= 5 % for 10
  consecutive estimates), than both RLS-CRF and RLS-VDF; the steps under a 10 % threshold are reported
  beside the verdict (not deciding it);
* **begins to diverge** -- over the loss of persistency the largest eigenvalue of P_k exceeds that of
  P_0 = I (the prior uncertainty) and keeps growing at the open-loop rate of unexcited directions;
* **remain bounded** -- once the change at k = 200 is absorbed (from k = 300) the largest eigenvalue of
  P_k does not grow: its mean log-growth rate over k = 300..1000 is below a tenth of CRF's open-loop
  rate ln(1/lambda), the rate at which an unexcited covariance diverges;
* **Corollary 2 applies** -- the specialisations of section 6.5 are of Corollary 2, which assumes R_k
  nonsingular: every R_k of the VDF/VRDF runs is nonsingular at the estimator's rank tolerance;
* **beta_k increases when the parameters change** -- (6.36) activates (beta_k > 1) within 2 tau steps of
  each change and of the start, and stays 1 elsewhere (the noise alone never activates it).
"""

from __future__ import annotations

import functools
import math
from collections.abc import Mapping
from typing import Any

import numpy as np

from theorems.engine.claims import claim
from theorems.engine import simulation as bh
from theorems.thesis.common.reconvergence import (
    CRIT,
    SEEDS_TEXT,
    ScenarioRuns,
    criterion_of,
    segments_of,
    std_inputs,
    steps_of,
)

SEC = {"chapter": 6, "section": "6.6", "label": "Figure 6.1"}
NAME = "sec6.6"
LAMBDA = 0.99
LOSS = (100, 1000)  # (6.34): the input is sin(0.01 k) for 100 <= k <= 1000 (data index j = k)


def _steps(run: bh.SimRun, crit: Any, seg: int) -> np.ndarray:
    return np.array([steps_of(s[seg], run.horizon + 1) for s in segments_of(run, crit)], dtype=float)


def _faster(seg: int):
    def per_seed(runs: Mapping[str, bh.SimRun], inputs: Mapping[str, Any]) -> tuple[np.ndarray, dict[str, Any]]:
        crit = criterion_of(inputs)
        from estimators.systems import ReconvergenceCriterion

        loose = ReconvergenceCriterion(threshold=0.1, hold=int(inputs["hold"]))
        st = {k: _steps(r, crit, seg) for k, r in runs.items()}
        lo = {k: _steps(r, loose, seg) for k, r in runs.items()}
        margin = np.minimum(st["crf"], st["vdf"]) - st["vrdf"]
        q = {f"{k}: steps to reconverge": [int(v) for v in s] for k, s in st.items()}
        q.update({f"{k}: with a 10% threshold (not the verdict)": [int(v) for v in s] for k, s in lo.items()})
        return margin, q

    return per_seed


FASTER = {
    seg: bh.seed_relation(
        f"vrdf-reconverges-faster-after-change-{seg}",
        f"sec6.6: after the change at k = {(200, 1201)[seg - 1]}, RLS-VRDF reconverges in fewer steps than both RLS-CRF and "
        "RLS-VDF (5% criterion)",
        NAME,
        ("crf", "vdf", "vrdf"),
        _faster(seg),
    )
    for seg in (1, 2)
}


def _faster_claim(seg: int) -> None:
    k = (200, 1201)[seg - 1]

    def check(ctx: Any) -> Any:
        """Figure 6.1: RLS-VRDF reconverges after a change more quickly than RLS-CRF and RLS-VDF.

        Statement
        ---------
        As printed (the claim's statement quotes it).

        Checks
        ------
        Simulation over seeds: the steps to reconverge of each estimator after the change, per seed; the steps under a 10% threshold reported.

        Trust
        -----
        float64 simulation of the scenario, seeded and re-run by replay; Wilson interval in Arb balls.
        """

    check.__name__ = f"check_vrdf_faster_after_change_{seg}"
    claim(
        f"ch6.example.sim.vrdf-faster-change-{seg}",
        **SEC,
        equations=("(6.23)", "(6.24)", "(6.29)", "(6.32)", "(6.33)", "(6.36)"),
        kind="example",
        form="behaviour",
        statement="Note that, after both parameter changes, RLS-VRDF reconverges to the modified parameters more quickly "
        f"than RLS-CRF and RLS-VDF -- the change at k = {k}"
        + (" (during the loss of persistency)" if seg == 1 else " (persistent input)")
        + ".",
        reading="'Reconverges': the scenarios' criterion (relative error <= 5% for 10 consecutive estimates, steps counted "
        "from the change); 'more quickly than RLS-CRF and RLS-VDF': fewer steps than each, per seed; scenario sec6.6 "
        "(theta_0 = 0, P_0 = I, tau = 10, eps = 0.1: not given by the thesis). " + SEEDS_TEXT,
        checks=[ScenarioRuns(((FASTER[seg], std_inputs(NAME)),))],
    )(check)


for _seg in (1, 2):
    _faster_claim(_seg)


def _crf_diverges(runs: Mapping[str, bh.SimRun], inputs: Mapping[str, Any]) -> tuple[np.ndarray, dict[str, Any]]:
    r = runs["crf"]
    a, b = LOSS
    p0 = float(np.max(np.linalg.eigvalsh(r.P0)))
    end = r.eig_max[b]
    rate = (np.log(r.eig_max[b]) - np.log(r.eig_max[300])) / (b - 300)
    return np.minimum(np.log10(end / p0), rate / math.log(1 / LAMBDA) - 0.5), {
        "lambda_max(P_0)": p0,
        "lambda_max(P_k) at k = 100, per seed": [float(f"{v:.4g}") for v in r.eig_max[a]],
        "lambda_max(P_k) at k = 1000, per seed": [float(f"{v:.4g}") for v in end],
        "mean log-growth rate over 300..1000": [float(f"{v:.3g}") for v in rate],
        "ln(1/lambda)": math.log(1 / LAMBDA),
    }


def _bounded(runs: Mapping[str, bh.SimRun], inputs: Mapping[str, Any]) -> tuple[np.ndarray, dict[str, Any]]:
    m, q = None, {}
    b = LOSS[1]
    for key in ("vdf", "vrdf"):
        r = runs[key]
        rate = (np.log(r.eig_max[b]) - np.log(r.eig_max[300])) / (b - 300)
        mk = 0.1 * math.log(1 / LAMBDA) - rate
        m = mk if m is None else np.minimum(m, mk)
        q[f"{key}: mean log-growth rate of lambda_max(P_k), 300..1000"] = [float(f"{v:.3g}") for v in rate]
        q[f"{key}: largest lambda_max(P_k), 100..1000"] = float(np.max(r.eig_max[LOSS[0] : b + 1]))
    q["a tenth of ln(1/lambda)"] = 0.1 * math.log(1 / LAMBDA)
    return m, q


CRF_DIV = bh.seed_relation(
    "crf-covariance-diverges",
    "sec6.6: over the loss of persistency (100 <= k <= 1000) lambda_max(P_k) of RLS-CRF exceeds lambda_max(P_0) = 1 and "
    "grows at least at half the open-loop rate ln(1/lambda) over 300..1000",
    NAME,
    ("crf",),
    _crf_diverges,
)
BOUNDED = bh.seed_relation(
    "vdf-vrdf-covariance-bounded",
    "sec6.6: over 300..1000 (the loss of persistency, after the change at 200) the mean log-growth rate of lambda_max(P_k) "
    "of RLS-VDF and RLS-VRDF is below a tenth of ln(1/lambda)",
    NAME,
    ("vdf", "vrdf"),
    _bounded,
)


@claim(
    "ch6.example.sim.crf-diverges",
    **SEC,
    equations=("(6.23)", "(6.24)", "(6.34)"),
    kind="example",
    form="behaviour",
    statement="During the loss of persistency between k = 100 and k = 1000 samples, the covariance of RLS-CRF begins to "
    "diverge ...",
    reading="'Begins to diverge': lambda_max(P_k) at k = 1000 exceeds that of P_0 = I (the margin is log10 of the ratio) "
    "and grows over 300..1000 at least at half the rate ln(1/lambda) of an unexcited direction. " + SEEDS_TEXT,
    checks=[ScenarioRuns(((CRF_DIV, std_inputs(NAME)),))],
)
def check_crf_diverges(ctx: Any) -> Any:
    """Figure 6.1: the RLS-CRF covariance during the loss of persistency.

    Statement
    ---------
    As printed (the claim's statement quotes it).

    Checks
    ------
    Simulation over seeds.

    Trust
    -----
    float64 simulation of the scenario, seeded and re-run by replay; Wilson interval in Arb balls.
    """


@claim(
    "ch6.example.sim.vdf-vrdf-bounded",
    **SEC,
    equations=("(6.23)", "(6.24)", "(6.29)", "(6.30)", "(6.31)", "(6.32)", "(6.34)"),
    kind="example",
    form="behaviour",
    statement="... while the covariances of RLS-VDF and RLS-VRDF remain bounded.",
    reading="'Remain bounded' (against CRF's divergence): from k = 300 (after the change at 200, where VRDF forgets on "
    "purpose) to k = 1000 the mean log-growth rate of lambda_max(P_k) is below a tenth of ln(1/lambda). " + SEEDS_TEXT,
    about=("ch6.spec.vdf-unity",),
    checks=[ScenarioRuns(((BOUNDED, std_inputs(NAME)),))],
)
def check_vdf_vrdf_bounded(ctx: Any) -> Any:
    """Figure 6.1: the RLS-VDF and RLS-VRDF covariances during the loss of persistency.

    Statement
    ---------
    As printed (the claim's statement quotes it).

    Checks
    ------
    Simulation over seeds.

    Trust
    -----
    float64 simulation of the scenario, seeded and re-run by replay; Wilson interval in Arb balls.

    Notes
    -----
    The runs start from P_0 = I: at the first excited steps the VDF/VRDF rule meets a repeated eigenvalue with mixed excitation, where (6.29)-(6.32) depend on the eigenbasis (ch6.spec.vdf-definition); the float runs use numpy's.
    """


# ---- runs with the estimators' extras (rank of R_k, beta_k) ---------------------------------------------------------
@functools.lru_cache(maxsize=4)
def _extras(key: str, seeds: tuple[int, ...], horizon: int) -> dict[str, np.ndarray]:
    import estimators as E
    from estimators.scenarios import scenario

    sc = scenario(NAME)
    cfg = bh.config(NAME, key)
    ds = [sc.generate(seed=s, horizon=horizon) for s in seeds]
    phis = np.stack([d.phis for d in ds], axis=1)
    ys = np.stack([d.ys for d in ds], axis=1)
    B, n = len(seeds), sc.n
    est = cfg(np.broadcast_to(sc.theta0, (B, n)).copy(), np.broadcast_to(sc.P0, (B, n, n)).copy())
    tr = E.run(est, phis, ys, record_P=False)
    out = {"rank_R": np.asarray(tr.extras["rank_R"]).reshape(horizon, B)}
    if "beta" in tr.extras:
        out["beta"] = np.asarray(tr.extras["beta"]).reshape(horizon, B)
    return out


def _cor2(runs: Mapping[str, bh.SimRun], inputs: Mapping[str, Any]) -> tuple[np.ndarray, dict[str, Any]]:
    seeds, K = tuple(int(s) for s in inputs["seeds"]), int(inputs["horizon"])
    m, q = None, {}
    for key in ("vdf", "vrdf"):
        rk = _extras(key, seeds, K)["rank_R"]
        n = runs[key].P0.shape[0]
        mk = np.min(rk, axis=0) - n + 0.5  # > 0 iff R_k has full rank at every step
        m = mk if m is None else np.minimum(m, mk)
        q[f"{key}: steps with a singular R_k, per seed"] = [int(v) for v in np.sum(rk < n, axis=0)]
    return m, q


COR2 = bh.seed_relation(
    "r-nonsingular",
    "sec6.6: every R_k of the RLS-VDF and RLS-VRDF runs is nonsingular (rank decided by estimators.MatrixForgetting at its "
    "rank tolerance)",
    NAME,
    ("vdf", "vrdf"),
    _cor2,
)


@claim(
    "ch6.example.sim.corollary2-applies",
    **SEC,
    equations=("(6.14)", "(6.23)", "(6.24)"),
    kind="example",
    form="behaviour",
    statement="Note that the nonsingular matrix B_k in (6.19), (6.23), (6.24) can be chosen arbitrarily. In particular, "
    "the following specializations of Corollary 2 choose B_k ... (Corollary 2: assume that R_k is nonsingular) -- on the "
    "runs of Figure 6.1.",
    reading="The specialisations minimise (6.1) only where Corollary 2's hypothesis holds: R_k nonsingular at every step "
    "of the example's runs. " + SEEDS_TEXT,
    about=("ch6.cor2.theorem",),
    checks=[ScenarioRuns(((COR2, std_inputs(NAME)),))],
)
def check_corollary2_applies(ctx: Any) -> Any:
    """Section 6.6: R_k stays nonsingular along the VDF and VRDF runs, so they minimise (6.1).

    Statement
    ---------
    As printed (the claim's statement quotes it).

    Checks
    ------
    The rank of R_k tracked by the fast MatrixForgetting (Theorem 7 form) on every step, every seed.

    Trust
    -----
    float64 simulation (the rank decided at the estimator's tolerance n eps times the summed sizes of (6.14)'s terms)
    """


def _beta(runs: Mapping[str, bh.SimRun], inputs: Mapping[str, Any]) -> tuple[np.ndarray, dict[str, Any]]:
    seeds, K = tuple(int(s) for s in inputs["seeds"]), int(inputs["horizon"])
    be = _extras("vrdf", seeds, K)["beta"]
    tau = 10
    starts = [0, *runs["vrdf"].changes]
    near = np.zeros(K, dtype=bool)
    m = None
    for s in starts:
        near[s : s + 2 * tau + 1] = True
        act = np.max(be[s : s + 2 * tau + 1], axis=0) - 1.0  # > 0: activated near the change
        m = act if m is None else np.minimum(m, act)
    far = be[~near]
    quiet = -np.max(far - 1.0, axis=0) if far.size else np.zeros(len(seeds))  # 0 when beta = 1 away from the changes
    off = np.sum(far > 1.0, axis=0)
    m = np.minimum(m, np.where(off == 0, 1.0, -off.astype(float)))
    return m, {
        "largest beta_k within 2 tau of each change": [float(f"{np.max(be[s : s + 2 * tau + 1]):.4g}") for s in starts],
        "steps with beta_k > 1 away from the changes, per seed": [int(v) for v in off],
        "largest beta_k - 1 away from the changes": float(-np.min(quiet)) if quiet.size else 0.0,
    }


BETA = bh.seed_relation(
    "beta-activates-at-changes",
    "sec6.6: beta_k of (6.36) exceeds 1 within 2 tau = 20 steps of the start and of each change, and equals 1 at every "
    "other step",
    NAME,
    ("vrdf",),
    _beta,
)


@claim(
    "ch6.example.sim.beta-at-changes",
    **SEC,
    equations=("(6.36)", "(6.37)"),
    kind="example",
    form="behaviour",
    statement="The forgetting factor produced by (6.36) increases when output measurements differ significantly from the "
    "predicted output, which occurs when the parameters change. To reduce sensitivity to noise, ... forgetting is only "
    "activated when the average output error exceeds unity.",
    reading="beta_k > 1 within 2 tau steps of the start (theta_0 = 0 predicts badly) and of each change, and beta_k = 1 at "
    "every other step (the noise, sigma = 0.025, never activates it). " + SEEDS_TEXT,
    checks=[ScenarioRuns(((BETA, std_inputs(NAME)),))],
)
def check_beta_at_changes(ctx: Any) -> Any:
    """Section 6.6: the forgetting law (6.36) acts at the changes only.

    Statement
    ---------
    As printed (the claim's statement quotes it).

    Checks
    ------
    The rates beta_k reported by the VRDF runs, every seed.

    Trust
    -----
    float64 simulation of the scenario, seeded; Wilson interval in Arb balls.
    """


_ = CRIT

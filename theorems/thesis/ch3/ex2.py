"""Example 2 (section 3.9, sudden change of parameters): the parameter sets (3.49)-(3.50) against
their theorems' hypotheses, the first update from the printed P_0 = 100 I, and the behaviours it
describes, measured by simulation (readings, variants and uses as in
:mod:`theorems.thesis.common.reconvergence`).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from theorems.engine import simulation as bh
from theorems.engine.claims import claim
from theorems.engine.sources import Computed, Given
from theorems.thesis.ch3._examples import P0_VALUE, R_FIRST_E, SETS, printed_hypotheses
from theorems.thesis.common.reconvergence import (
    CRIT,
    CRITERIA,
    CRITERIA_TEXT,
    EX2_CHANGE_PLUS_BAND,
    LAMBDA,
    Q,
    ScenarioRuns,
    budget_note,
    criterion_of,
    ex2_inputs,
    over_criteria,
    scenario_horizon,
    segments_of,
    steps_of,
    within_bounds,
)


# ---- from parameters.py -----------------------------------------------------------------------------------
def check_params_3_49(ctx: Any) -> Any:
    """Each hypothesis decided on the printed numbers (exact rationals or Arb)."""
    yield from printed_hypotheses(ctx, "EFRA", "3.49", "Example 2")


claim(
    "ch3.ex2.params-3-49", chapter=3, section="3.9", label="Example 2", equations=("(3.49)",), kind="example",
    form="parameters",
    statement="EFRA parameters alpha = 0.375, gamma = 0.001, delta = 0.05, beta = 1.2525 (3.49), P_0 = 100.",
    about=("ch3.efra.bounds-i",),
    checks=[Computed(check_params_3_49, trust="Exact rational arithmetic, or Arb balls where a square root enters, on the printed numbers.")],
    title="The EFRA parameters (3.49) of Example 2 against the hypotheses of Theorem 3.1 (EFRA).",
)


def check_params_3_50(ctx: Any) -> Any:
    """Each hypothesis decided on the printed numbers (exact rationals or Arb)."""
    yield from printed_hypotheses(ctx, "MRLS", "3.50", "Example 2")


claim(
    "ch3.ex2.params-3-50", chapter=3, section="3.9", label="Example 2", equations=("(3.50)",), kind="example",
    form="parameters",
    statement="MRLS parameters alpha = 0.991, gamma = 1.001, delta = 0.00001, beta = 0.001, eta = 1, eps = 0.999 (3.50), P_0 = 100.",
    about=("ch3.mrls.covariance-bounds",),
    checks=[Computed(check_params_3_50, trust="Exact rational arithmetic, or Arb balls where a square root enters, on the printed numbers.")],
    title="The MRLS parameters (3.50) of Example 2 against the hypotheses of Theorem 3.1 (MRLS).",
)


claim(
    "ch3.ex2.efra-covariance", chapter=3, section="3.9", label="Example 2", equations=("(3.10)", "(3.49)"),
    kind="example", form="behaviour",
    statement="Let lambda = 0.999, P_0 = 100, and theta_0 = 0. Consider the EFRA parameters (3.49) ... Figure 3.3 shows the "
    "parameter estimates and covariance eigenvalues for RLS, EFRA, and MRLS, along with the EFRA and MRLS covariance bounds.",
    reading="The EFRA (3.49) run of the figure starts from the one initial covariance the example prints, P_0 = 100 I, and "
    "its P_k is a covariance matrix: positive semidefinite. (3.10) is read with the outer product P phi^T phi P: as "
    "printed it does not typecheck for this example's n = 4 (ch3.efra.update-well-formed), so the claim rests on it. "
    "Decided at k = 1 on a unit v orthogonal to phi(0), where v^T P_1 v = (1 + gamma) P_0 + beta - delta P_0^2 whatever "
    "the data -- an upper bound of lambda_min(P_1).",
    uses=("ch3.efra.update-well-formed",), about=("ch3.ex2.params-3-49",),
    checks=[Given(R_FIRST_E, {**SETS["3.49"], "P0": P0_VALUE}, "(3.49), P_0 = 100 I, n = 4", instance=False)],
    title="The first covariance update of Example 2 from the printed P_0 = 100 I with (3.49).",
    notes="""On a unit vector v orthogonal to phi(0) (the regressor has n = 4 entries), v^T P_1 v is exactly
    (1 + gamma) P_0 + beta - delta P_0^2 whatever the data; a negative value means P_1 is not positive semidefinite.

    v^T P_1 v = 100.1 + 1.2525 - 500 = -398.65.  (3.49) with P_0 = 100 I also breaks (3.8) (ch3.ex2.params-3-49).""",
)


# ---- from simulation.py -----------------------------------------------------------------------------------
MEMORY = 1 / (1 - LAMBDA)  # 1000 steps


def _quick(keys: Sequence[str]):
    def per_seed(runs, inputs):
        crit = criterion_of(inputs)
        memory = float(inputs["memory"])
        worst, q = None, {}
        for k in keys:
            r = runs[k]
            st = np.array([steps_of(s[0], r.horizon + 1) for s in segments_of(r, crit)], dtype=float)
            q[f"{k}: steps to converge initially"] = st.tolist()
            worst = st if worst is None else np.maximum(worst, st)
        return memory - worst, q

    return per_seed


def _band(keys: Sequence[str]):
    def per_seed(runs, inputs):
        crit = criterion_of(inputs)
        lo, hi = float(inputs["band_lo"]), float(inputs["band_hi"])
        m, q = None, {}
        for k in keys:
            r = runs[k]
            st = np.array([steps_of(s[1], r.horizon + 1) for s in segments_of(r, crit)], dtype=float)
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


# ---- Example 2 (section 3.9) -----------------------------------------------------------------
EX2 = {"chapter": 3, "section": "3.9", "label": "Example 2"}

QUICK = bh.seed_relation(
    "quick-convergence",
    "example2: RLS and MRLS (3.50) converge initially within 1/(1 - lambda) = 1000 steps, under some criterion of the family",
    "example2",
    ("rls", "mrls"),
    over_criteria(_quick(("rls", "mrls"))),
    test=">=0",
)


claim(
    "ch3.ex2.sim.quick-convergence", kind="example", form="behaviour", **EX2,
    equations=("(3.47)", "(3.48)", "(3.50)"),
    statement="In contrast, RLS and MRLS quickly converge to the true parameter values.",
    reading="Printed configuration (RLS lambda = 0.999, MRLS (3.50), P_0 = 100 I, which (3.50) satisfies). 'Converge': the "
    "thesis prints no criterion, so the statement is decided over the family "
    + CRITERIA_TEXT
    + " and holds if it holds "
    "under one of them (it would be refuted only under all); 'quickly': within the memory length 1/(1 - lambda) = 1000 "
    "steps of RLS with lambda = 0.999. Noise free with a deterministic input: one run.",
    checks=[ScenarioRuns(((QUICK, ex2_inputs(memory=MEMORY, **CRITERIA)),))],
    title="Example 2: initial convergence of RLS and MRLS.",
)


BAND = bh.seed_relation(
    "reconvergence-band",
    "example2: RLS and MRLS (3.50) reconverge after the change in [15000, 25000] steps (approximately 20,000), under "
    "some criterion of the family",
    "example2",
    ("rls", "mrls"),
    over_criteria(_band(("rls", "mrls"))),
    test=">=0",
)
BAND_5 = bh.seed_relation(
    "reconvergence-band-5pct",
    "example2: RLS and MRLS (3.50) reconverge after the change in [15000, 25000] steps (approximately 20,000), "
    "criterion 5 %, hold 10",
    "example2",
    ("rls", "mrls"),
    _band(("rls", "mrls")),
    test=">=0",
)


def _sensitivity(ctx: Any) -> dict[str, Any]:
    from estimators.systems import ReconvergenceCriterion

    K = scenario_horizon(ctx, "example2", quick=EX2_CHANGE_PLUS_BAND)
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


def check_sim_reconvergence_20000(ctx: Any):
    """One deterministic simulation; the steps to reconverge under each criterion of the family, their distance to the
    band of one significant digit.  In the deep budget, the float64 step counts at thresholds 1-10 % are cross-checked
    against the same runs in mpmath at 30 digits (:func:`theorems.engine.simulation.cross_check_steps`).
    """
    from estimators.systems import ReconvergenceCriterion

    inputs = ex2_inputs(band_lo=Q(15_000), band_hi=Q(25_000), **CRITERIA)(ctx)
    details = {
        **budget_note(ctx, "example2", int(inputs["horizon"])),
        "steps (initial, after the change) by threshold, hold 10": _sensitivity(ctx),
    }
    yield bh.evidence(ctx, BAND, inputs, details=details)
    if ctx.budget.cross_checks:  # deep: the float64 step counts against the same runs in mpmath (about 2 minutes)
        crits = [ReconvergenceCriterion(t, int(CRIT["hold"])) for t in (0.01, 0.02, 0.05, 0.1)]
        yield bh.cross_check_steps("example2", ("rls", "mrls"), EX2_CHANGE_PLUS_BAND, crits)


claim(
    "ch3.ex2.sim.reconvergence-20000", **EX2, equations=("(3.47)", "(3.48)", "(3.50)"), kind="example",
    form="behaviour",
    statement="In contrast, RLS and MRLS quickly converge to the true parameter values, and then reconverge to the new values after approximately 20,000 steps.",
    reading="Printed configuration (RLS lambda = 0.999, MRLS (3.50), P_0 = 100 I). 'Reconverge': the thesis prints no "
    "criterion, so the statement is decided over the family " + CRITERIA_TEXT + ", steps counted from the change (data "
    "index j = 50,000, thesis k = 50,001); it holds if, under one criterion, both RLS and MRLS reconverge within "
    "'approximately 20,000' read at its printed precision, one significant digit: [15,000, 25,000] (it would be refuted "
    "only under every criterion). Noise free with a deterministic input: one run. The evidence lists the margin under "
    "each reading; the 5 %, hold 10 reading alone is the labelled variant ch3.ex2.sim.reconvergence-20000-at-5pct.",
    relations=(BAND.relation,),
    checks=[Computed(check_sim_reconvergence_20000, trust="float64 simulation, re-run by replay; the mpmath re-run in the deep budget.")],
    title="Example 2: 'reconverge to the new values after approximately 20,000 steps'.",
    notes="""An earlier version refuted the sentence under the 5 % criterion alone (RLS 14,894 steps, 106 below the band);
    under 1 % and 2 % (hold 10) both RLS and MRLS reconverge inside [15,000, 25,000], so the refutation depended on
    our criterion (rule 5) and is now the variant ch3.ex2.sim.reconvergence-20000-at-5pct.  The quick-convergence half
    of the sentence is ch3.ex2.sim.quick-convergence.""",
)


def check_sim_reconvergence_20000_at_5pct(ctx: Any):
    """One deterministic simulation; the steps to reconverge under the default criterion, their distance to the band of
    one significant digit, and their sensitivity to the threshold.
    """
    inputs = ex2_inputs(band_lo=Q(15_000), band_hi=Q(25_000))(ctx)
    details = {
        **budget_note(ctx, "example2", int(inputs["horizon"])),
        "steps (initial, after the change) by threshold, hold 10": _sensitivity(ctx),
    }
    yield bh.evidence(ctx, BAND_5, inputs, details=details)
    if ctx.budget.cross_checks:
        yield bh.cross_check_steps("example2", ("rls", "mrls"), EX2_CHANGE_PLUS_BAND, criterion_of(inputs))


claim(
    "ch3.ex2.sim.reconvergence-20000-at-5pct", **EX2, equations=("(3.47)", "(3.48)", "(3.50)"), kind="example",
    form="behaviour", variant="convergence criterion 5 %, hold 10 (ours: the thesis prints none)",
    about=("ch3.ex2.sim.reconvergence-20000",),
    statement="RLS and MRLS ... reconverge to the new values after approximately 20,000 steps -- under the criterion "
    "relative error <= 5 % for 10 consecutive estimates.",
    reading="Printed configuration; the scenarios' default criterion (estimators.systems.ReconvergenceCriterion: 5 %, "
    "hold 10), steps counted from the change; 'approximately 20,000' at one significant digit, [15,000, 25,000], for "
    "both RLS and MRLS. One deterministic run.",
    relations=(BAND_5.relation,),
    checks=[Computed(check_sim_reconvergence_20000_at_5pct, trust="float64 simulation, re-run by replay.")],
    title="Example 2's reconvergence under the 5 % criterion alone (a labelled variant).",
    notes="""RLS reconverges in 14,894 steps under this criterion, 106 below the band; MRLS in 16,262.  Under 1 % and 2 % both
    are inside the band.  A variant's failure is never a finding.""",
)


NOCONV = bh.seed_relation(
    "efra-no-convergence",
    "example2: EFRA (3.49) meets the convergence criterion in neither segment",
    "example2",
    ("efra",),
    _never_converges("efra"),
)


claim(
    "ch3.ex2.sim.efra-no-convergence", kind="example", form="behaviour", **EX2, equations=("(3.49)",),
    statement="The choice of constraint on the covariance prevents convergence of EFRA to the true value both before and after the parameter change.",
    reading="Printed configuration (EFRA (3.49) from P_0 = 100 I). The EFRA run is defined by (3.10), which as printed "
    "does not typecheck for this example's n = 4 (ch3.efra.update-well-formed): the claim rests on it.",
    uses=("ch3.efra.update-well-formed",), about=("ch3.ex2.params-3-49", "ch3.ex2.efra-covariance"),
    checks=[ScenarioRuns(((NOCONV, ex2_inputs()),), printed=("example2", ("efra",), ("ch3.ex2.efra-covariance",)))],
    title="Example 2, EFRA as printed.",
)


NOCONV_NU = bh.seed_relation(
    "efra-no-convergence-at-nu",
    "example2: EFRA (3.49) started at P_0 = nu I meets the convergence criterion in neither segment",
    "example2",
    ("efra@nu",),
    _never_converges("efra@nu"),
)


claim(
    "ch3.ex2.sim.efra-no-convergence-at-nu",
    variant="P_0 = nu I = 5.015 I (ours: the printed P_0 = 100 I makes P_1 indefinite); convergence criterion 5 %, hold 10 (ours)",
    kind="example", form="behaviour", **EX2, equations=("(3.49)", "(3.7)"),
    statement="The choice of constraint on the covariance prevents convergence of EFRA to the true value both before and after the parameter change -- for the variant started at P_0 = nu I.",
    reading="Variant efra@nu (ours): EFRA (3.49) started at P_0 = nu I = 5.015 I, the largest P_0 that (3.8) allows (the printed P_0 = 100 I makes P_1 indefinite, ch3.ex2.efra-covariance). 'Prevents convergence before and after the change': in neither segment (before j = 50,000; after it, to the horizon) do 10 consecutive estimates have relative error <= 5% (the criterion of estimators.systems.ReconvergenceCriterion); the margin is the smallest, over windows of 10 estimates, of the largest error in the window minus 5%. One deterministic run.",
    checks=[ScenarioRuns(((NOCONV_NU, ex2_inputs()),))], title="Example 2, EFRA from P_0 = nu I.",
)


B_350 = bh.seed_relation(
    "bounds-3-50",
    "example2: sigma(alpha) I <= P_k <= sigma(0) I (3.14) along the MRLS (3.50) run, k >= 1",
    "example2",
    ("mrls",),
    within_bounds("mrls", "sigma(alpha) (3.14)", "sigma(0) (3.14)", 1),
    test=">=0",
)


claim(
    "ch3.ex2.sim.bounds-3-50", kind="example", form="behaviour", **EX2, equations=("(3.50)", "(3.14)", "(3.19)"),
    statement="Figure 3.3 shows the parameter estimates and covariance eigenvalues for RLS, EFRA, and MRLS, along with the EFRA and MRLS covariance bounds -- the MRLS (3.50) eigenvalues inside its bounds.",
    reading="Printed configuration (MRLS (3.50), P_0 = 100 I, which satisfies (3.16)). Measured fact: every eigenvalue of every P_k, k >= 1, in [sigma(alpha), sigma(0)] by (3.14) (0.00101 and 101.0), up to a relative float64 rounding allowance of 64 n u. One deterministic run.",
    checks=[ScenarioRuns(((B_350, ex2_inputs()),))], title="Example 2: the MRLS covariance bounds observed.",
)


B_349 = bh.seed_relation(
    "bounds-3-49-at-nu",
    "example2: sigma I <= P_k <= nu I (3.6)-(3.7) along the EFRA (3.49) run from P_0 = nu I, k >= 0",
    "example2",
    ("efra@nu",),
    within_bounds("efra@nu", "sigma (3.6)", "nu (3.7)", 0),
    test=">=0",
)


claim(
    "ch3.ex2.sim.bounds-3-49-at-nu",
    variant="P_0 = nu I = 5.015 I (ours: the printed P_0 = 100 I makes P_1 indefinite)", kind="example",
    form="behaviour", **EX2, equations=("(3.49)", "(3.6)", "(3.7)"),
    statement="Figure 3.3 shows ... the EFRA and MRLS covariance bounds -- the EFRA (3.49) eigenvalues inside [sigma, nu], for the variant started at P_0 = nu I.",
    reading="Variant efra@nu (ours, P_0 = nu I: the printed P_0 = 100 I makes P_1 indefinite, ch3.ex2.efra-covariance). Measured fact: every eigenvalue of every P_k, k >= 0, in [sigma, nu] by (3.6)-(3.7) (2.508 and 5.015), up to a relative rounding allowance of 64 n u. One deterministic run.",
    checks=[ScenarioRuns(((B_349, ex2_inputs()),))],
    title="Example 2: the EFRA covariance bounds observed (variant).",
)

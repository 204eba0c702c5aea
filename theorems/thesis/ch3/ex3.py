"""Example 3 (section 3.10, loss of persistency with sensor noise): the parameter sets (3.53)-(3.55)
against their theorems' hypotheses, the step of the loss of persistency, the first update from the
printed P_0 = 100 I, and the behaviours it describes, measured by simulation (readings, variants
and uses as in :mod:`theorems.thesis.common.reconvergence`).
"""

from __future__ import annotations

from collections.abc import Sequence
from fractions import Fraction
from typing import Any

import numpy as np

from theorems.engine import simulation as bh
from theorems.engine.claims import Measure, Relation, claim
from theorems.engine.fuzz import check_given
from theorems.engine.sources import Computed, Given
from theorems.thesis.ch3._examples import P0_VALUE, R_FIRST_E, R_FIRST_M, SETS, printed_hypotheses
from theorems.thesis.common.reconvergence import (
    CRIT,
    LAMBDA,
    SEEDS_TEXT,
    Q,
    ScenarioRuns,
    criterion_of,
    criterion_text,
    norm_true,
    scenario_inputs,
    segments_of,
    std_inputs,
    steps_of,
    within_bounds,
)


# ---- from parameters.py -----------------------------------------------------------------------------------
def check_params_3_53(ctx: Any) -> Any:
    """Each hypothesis decided on the printed numbers (exact rationals or Arb)."""
    yield from printed_hypotheses(ctx, "EFRA", "3.53", "Example 3")


claim(
    "ch3.ex3.params-3-53", chapter=3, section="3.10", label="Example 3", equations=("(3.53)",), kind="example",
    form="parameters",
    statement="EFRA parameters alpha = 0.375, gamma = 0.001, delta = 0.05, beta = 1.2525 (3.53), P_0 = 100.",
    about=("ch3.efra.bounds-i",),
    checks=[Computed(check_params_3_53, trust="Exact rational arithmetic, or Arb balls where a square root enters, on the printed numbers.")],
    title="The EFRA parameters (3.53) of Example 3 against the hypotheses of Theorem 3.1 (EFRA).",
)


def check_params_3_54(ctx: Any) -> Any:
    """Each hypothesis decided on the printed numbers (exact rationals or Arb)."""
    yield from printed_hypotheses(ctx, "MRLS", "3.54", "Example 3")


claim(
    "ch3.ex3.params-3-54", chapter=3, section="3.10", label="Example 3", equations=("(3.54)",), kind="example",
    form="parameters",
    statement="MRLS parameters alpha = 0.991, gamma = 1.001, delta = 1 (3.54), beta = 0.001, eta = 1, eps = 0.999 (3.55), P_0 = 100.",
    about=("ch3.mrls.covariance-bounds",),
    checks=[Computed(check_params_3_54, trust="Exact rational arithmetic, or Arb balls where a square root enters, on the printed numbers.")],
    title="The MRLS parameters (3.54) of Example 3 against the hypotheses of Theorem 3.1 (MRLS).",
)


claim(
    "ch3.ex3.efra-covariance", chapter=3, section="3.10", label="Example 3", equations=("(3.10)", "(3.53)"),
    kind="example", form="behaviour",
    statement="Let lambda = 0.999, P_0 = 100, and theta_0 = 0. Consider the EFRA parameters (3.53) ... Since EFRA and MRLS "
    "both have bounded covariance, neither can diverge.",
    reading="The EFRA (3.53) run starts from the one initial covariance the example prints, P_0 = 100 I, and 'bounded "
    "covariance' presupposes that its P_k is a covariance matrix: positive semidefinite. (3.10) is read with the outer "
    "product P phi^T phi P: as printed it does not typecheck for this example's n = 4 (ch3.efra.update-well-formed), so "
    "the claim rests on it. Decided at k = 1 on a unit v orthogonal to phi(0), where v^T P_1 v = (1 + gamma) P_0 + beta "
    "- delta P_0^2 whatever the data -- an upper bound of lambda_min(P_1).",
    uses=("ch3.efra.update-well-formed",), about=("ch3.ex3.params-3-53",),
    checks=[Given(R_FIRST_E, {**SETS["3.53"], "P0": P0_VALUE}, "(3.53), P_0 = 100 I, n = 4", instance=False)],
    title="The first covariance update of Example 3 from the printed P_0 = 100 I with (3.53).",
    notes="""On a unit vector v orthogonal to phi(0) (the regressor has n = 4 entries), v^T P_1 v is exactly
    (1 + gamma) P_0 + beta - delta P_0^2 whatever the data; a negative value means P_1 is not positive semidefinite.""",
)


claim(
    "ch3.ex3.mrls-covariance", chapter=3, section="3.10", label="Example 3",
    equations=("(3.18)", "(3.54)", "(3.55)"), kind="example", form="behaviour",
    statement="Let lambda = 0.999, P_0 = 100, and theta_0 = 0. ... the MRLS parameters (3.54)-(3.55) ... Since EFRA and MRLS "
    "both have bounded covariance, neither can diverge. The MRLS covariance is bounded to be close to zero.",
    reading="The MRLS (3.54)-(3.55) run starts from the one initial covariance the example prints, P_0 = 100 I, and "
    "'bounded covariance' presupposes that its P_k is a covariance matrix: positive semidefinite. Decided at k = 1 on a "
    "unit v orthogonal to phi(0) (n = 4), where v^T P_1 v = gamma P_0 + beta - delta P_0^2 whatever the data -- an upper "
    "bound of lambda_min(P_1).",
    about=("ch3.ex3.params-3-54",),
    checks=[Given(R_FIRST_M, {**SETS["3.54"], "P0": P0_VALUE}, "(3.54), P_0 = 100 I, n = 4", instance=False)],
    title="The first covariance update of Example 3 from the printed P_0 = 100 I with (3.54).",
    notes="""On a unit vector v orthogonal to phi(0) (the regressor has n = 4 entries), v^T P_1 v is exactly
    gamma P_0 + beta - delta P_0^2 whatever the data; a negative value means P_1 is not positive semidefinite.

    v^T P_1 v = 100.1 + 0.001 - 10^4 = -9899.9.""",
)


def _switch(b: Any, inp: Any) -> Measure:
    # (3.52): u(k) = nu(k) for k <= 5000 and sin(k/10) for k > 5000: the deterministic branch starts at
    k = 1
    while k <= int(inp["horizon"]) and not k > 5000:
        k += 1
    return Measure(
        margin=b.num(int(inp["caption_step"]) - (k - 1)),
        test="==0",
        quantities={
            "last step of the random input by (3.52)": b.num(k - 1),
            "step in the caption": b.num(int(inp["caption_step"])),
        },
    )


R_SWITCH = Relation(
    "loss-step",
    "the loss of persistency in Figure 3.4's caption (k = 10,000) is the step where (3.52) switches",
    _switch,
    trust="integer arithmetic on the definition (3.52)",
)


def check_loss_step(ctx: Any):
    """The switch step of the input (3.52), computed from its definition."""
    yield check_given(ctx, R_SWITCH, {"horizon": Fraction(20000), "caption_step": Fraction(10000)}, what="(3.52)")


claim(
    "ch3.ex3.loss-step", chapter=3, section="3.10", label="Example 3", equations=("(3.52)",), kind="example",
    form="number", statement="Figure 3.4: Example 3: Loss of persistency at k = 10,000.", relations=(R_SWITCH,),
    checks=[Computed(check_loss_step, trust="Exact rational arithmetic, or Arb balls where a square root enters, on the printed numbers.")],
    title="Figure 3.4's caption against (3.52) and the text ('u suddenly loses persistency at k = 5000').",
)


# ---- from simulation.py -----------------------------------------------------------------------------------
P0_PRINTED = Q(100)  # "P_0 = 100" (read as P_0 = 100 I)

EX3_LONG = 100_000  # the longest horizon the chapter's examples use (Example 2)

EX3_LONG_QUICK = 60_000


def _loss(run: bh.SimRun) -> int:
    """Data index of the first sample without persistency (the scenario's event)."""
    return int(run.events[0][0])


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
        crit = criterion_of(inputs)
        r = runs[key]
        st = np.array([steps_of(s[0], r.horizon + 1) for s in segments_of(r, crit)], dtype=float)
        q = {f"{key}: steps to converge initially": st.tolist()}
        best = None
        for o in others:
            ro = runs[o]
            so = np.array([steps_of(s[0], ro.horizon + 1) for s in segments_of(ro, crit)], dtype=float)
            q[f"{o}: steps to converge initially"] = so.tolist()
            best = so if best is None else np.maximum(best, so)
        return st - best, q

    return per_seed


def _holds_estimates(key: str):
    def per_seed(runs, inputs):
        r = runs[key]
        jl = _loss(r)
        t = float(inputs["threshold"])
        drift = np.linalg.norm(r.theta[jl:] - r.theta[jl][None], axis=-1) / norm_true(r)[jl:]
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


# ---- Example 3 (section 3.10) ----------------------------------------------------------------
EX3 = {"chapter": 3, "section": "3.10", "label": "Example 3"}

LOSS = "after the loss of persistency (data index j >= 5000, thesis k > 5000 by (3.52))"


def _ex3_long(ctx: Any) -> dict[str, Any]:
    K = EX3_LONG_QUICK if ctx.budget.short_horizons else EX3_LONG
    return scenario_inputs(ctx, "example3", K, **CRIT)


HOLD_LONG = bh.seed_relation(
    "mrls-holds-estimates-long",
    f"example3: MRLS (3.54)-(3.55) from P_0 = sigma(0) I: ||theta_j - theta_loss|| / ||theta^true|| <= 5% for all j {LOSS}, to a long horizon",
    "example3",
    ("mrls@sigma0",),
    _holds_estimates("mrls@sigma0"),
)


def check_sim_mrls_holds_estimates_long_at_sigma0(ctx: Any):
    """Simulation over seeds to 100,000 samples (60,000 in the quick budget)."""
    inputs = _ex3_long(ctx)
    details = {"criterion": criterion_text()}
    if int(inputs["horizon"]) < EX3_LONG:
        details["budget_note"] = (
            f"quick budget: horizon {inputs['horizon']} instead of {EX3_LONG}; standard and deep run {EX3_LONG}"
        )
    yield bh.evidence(ctx, HOLD_LONG, inputs, details=details)


claim(
    "ch3.ex3.sim.mrls-holds-estimates-long-at-sigma0",
    variant="P_0 = sigma(0) I = 0.0321 I (ours: the printed P_0 = 100 I makes P_1 indefinite); band 5 % and horizon 100,000 (60,000 quick) (ours)",
    **EX3, equations=("(3.52)", "(3.54)", "(3.55)"), kind="example", form="behaviour",
    statement="The MRLS covariance is bounded to be close to zero, ... but also maintaining the estimates close to the converged values, even when persistency is lost -- for as long as it stays lost.",
    reading=f"Variant mrls@sigma0 (ours, P_0 = sigma(0) I = 0.0321 I). 'Even when persistency is lost' read for as long as (3.52) keeps it lost: to a horizon of {EX3_LONG} samples (the longest horizon the chapter's examples use, Example 2's; {EX3_LONG_QUICK} in the quick budget). 'Close to the converged values': ||theta_j - theta_loss|| / ||theta^true|| <= 5% (the criterion's threshold) for every j {LOSS}, theta_loss = theta_5000. "
    + SEEDS_TEXT,
    relations=(HOLD_LONG.relation,),
    checks=[Computed(check_sim_mrls_holds_estimates_long_at_sigma0, trust="float64 simulation, re-run by replay; Wilson interval in Arb balls.")],
    title="Example 3, MRLS variant: the estimates kept near their converged values, long horizon.",
)


# declared before the other Example 3 claims so that its long run is made first and the
# scenario-horizon claims use its prefix (theorems.engine.simulation caches runs and serves prefixes)
RLS_COV = bh.seed_relation(
    "rls-covariance-diverges",
    f"example3: RLS lambda_max(P_j) exceeds lambda_max(P_0) = 100 for some j {LOSS}, within the horizon",
    "example3",
    ("rls",),
    _cov_exceeds_P0("rls"),
)


claim(
    "ch3.ex3.sim.rls-covariance-diverges", kind="example", form="behaviour", **EX3, equations=("(3.51)", "(3.52)"),
    statement="When the driving signal loses persistency at k = 5000, the RLS covariance diverges.",
    reading=f"Printed configuration (RLS lambda = 0.999 from P_0 = 100 I). 'Diverges' within the scenario's horizon (20,000 samples, our choice: the figure is missing): the largest eigenvalue of P_j exceeds that of the initial covariance P_0 (the prior uncertainty, 100) for some j {LOSS}, i.e. the estimator becomes less certain than before any data; the margin is log10 of the largest ratio; the growth rate of log lambda_max is reported against ln(1/lambda). "
    + SEEDS_TEXT,
    checks=[ScenarioRuns(((RLS_COV, std_inputs("example3")),))],
    title="Example 3: the RLS covariance after the loss of persistency.",
)


RLS_EST = bh.seed_relation(
    "rls-estimates-diverge",
    f"example3: RLS relative error exceeds that of theta_0 = 0 (which is 1) for some j {LOSS}, within the horizon",
    "example3",
    ("rls",),
    _estimate_exceeds_theta0("rls"),
)


claim(
    "ch3.ex3.sim.rls-estimates-diverge", kind="example", form="behaviour", **EX3, equations=("(3.51)", "(3.52)"),
    statement="When the driving signal loses persistency at k = 5000, ... the RLS parameter estimates diverge from the true parameter values.",
    reading=f"Printed configuration (RLS lambda = 0.999, theta_0 = 0, P_0 = 100 I). 'Diverge from the true values' within the scenario's horizon (20,000): for some j {LOSS} the estimate is farther from the true parameters than the initial guess theta_0 = 0, relative error > 1; margin = largest relative error after the loss minus 1. "
    + SEEDS_TEXT,
    checks=[ScenarioRuns(((RLS_EST, std_inputs("example3")),))],
    title="Example 3: the RLS estimates after the loss of persistency.",
)


NODIV = bh.seed_relation(
    "no-divergence",
    f"example3: EFRA (3.53) and MRLS (3.54)-(3.55): lambda_max(P_j) <= lambda_max(P_0) = 100 and relative error <= 1 for all j {LOSS}",
    "example3",
    ("efra", "mrls"),
    _no_divergence(("efra", "mrls")),
)


claim(
    "ch3.ex3.sim.no-divergence", kind="example", form="behaviour", **EX3, equations=("(3.53)", "(3.54)", "(3.55)"),
    statement="Since EFRA and MRLS both have bounded covariance, neither can diverge.",
    reading="Printed configuration (EFRA (3.53) and MRLS (3.54)-(3.55), both from P_0 = 100 I). The EFRA run is defined "
    "by (3.10), which as printed does not typecheck for this example's n = 4 (ch3.efra.update-well-formed): the claim "
    "rests on it.",
    uses=("ch3.efra.update-well-formed",),
    about=("ch3.ex3.params-3-53", "ch3.ex3.params-3-54", "ch3.ex3.efra-covariance", "ch3.ex3.mrls-covariance"),
    checks=[
        ScenarioRuns(
            ((NODIV, std_inputs("example3", P0_printed=P0_PRINTED)),),
            printed=("example3", ("efra", "mrls"), ("ch3.ex3.efra-covariance", "ch3.ex3.mrls-covariance")),
        )
    ],
    title="Example 3, EFRA and MRLS as printed.",
    notes="The hypotheses of the printed runs; simulation if they hold.",
)


NODIV_V = bh.seed_relation(
    "no-divergence-variants",
    f"example3: EFRA (3.53) from P_0 = nu I and MRLS (3.54)-(3.55) from P_0 = sigma(0) I: lambda_max(P_j) <= 100 and relative error <= 1 for all j {LOSS}",
    "example3",
    ("efra@nu", "mrls@sigma0"),
    _no_divergence(("efra@nu", "mrls@sigma0")),
)


claim(
    "ch3.ex3.sim.no-divergence-variants",
    variant="EFRA from P_0 = nu I, MRLS from P_0 = sigma(0) I (ours: the printed P_0 = 100 I makes P_1 indefinite for both); horizon 20,000 (ours)",
    kind="example", form="behaviour", **EX3, equations=("(3.53)", "(3.54)", "(3.55)"),
    statement="Since EFRA and MRLS both have bounded covariance, neither can diverge -- for the variants started at P_0 = nu I and P_0 = sigma(0) I.",
    reading=f"Variants efra@nu (P_0 = nu I = 5.015 I) and mrls@sigma0 (P_0 = sigma(0) I = 0.0321 I), ours: the printed P_0 = 100 I makes P_1 indefinite for both (ch3.ex3.sim.no-divergence). 'Neither can diverge', in the sense of the RLS claims ch3.ex3.sim.rls-covariance-diverges and ch3.ex3.sim.rls-estimates-diverge: for all j {LOSS} within the scenario's horizon (20,000), lambda_max(P_j) <= lambda_max(P_0 printed) = 100 and relative error <= 1 (no worse than theta_0 = 0). "
    + SEEDS_TEXT,
    checks=[ScenarioRuns(((NODIV_V, std_inputs("example3", P0_printed=P0_PRINTED)),))],
    title="Example 3, EFRA and MRLS variants after the loss of persistency.",
)


MRLS_PRINTED = ("example3", ("mrls",), ("ch3.ex3.mrls-covariance",))

ZERO = bh.seed_relation(
    "mrls-close-to-zero",
    "example3: MRLS (3.54)-(3.55): lambda_max(P_k) <= 10^-2 lambda_max(P_0 printed) = 1 for all k >= 1",
    "example3",
    ("mrls",),
    _close_to_zero("mrls"),
)


claim(
    "ch3.ex3.sim.mrls-close-to-zero", kind="example", form="behaviour", **EX3, equations=("(3.54)", "(3.55)"),
    statement="The MRLS covariance is bounded to be close to zero, causing a lag in the initial estimate convergence, but also maintaining the estimates close to the converged values, even when persistency is lost.",
    reading="Printed configuration (MRLS (3.54)-(3.55) from P_0 = 100 I); the three parts are checked for the variant by ch3.ex3.sim.mrls-close-to-zero-at-sigma0, ch3.ex3.sim.mrls-lag-at-sigma0, ch3.ex3.sim.mrls-holds-estimates-at-sigma0.",
    about=("ch3.ex3.params-3-54", "ch3.ex3.mrls-covariance"),
    checks=[
        ScenarioRuns(((ZERO, std_inputs("example3", P0_printed=P0_PRINTED, factor=Q(1, 100))),), printed=MRLS_PRINTED)
    ],
    title="Example 3, MRLS as printed.",
)


ZERO_V = bh.seed_relation(
    "mrls-close-to-zero-at-sigma0",
    "example3: MRLS (3.54)-(3.55) from P_0 = sigma(0) I: lambda_max(P_k) <= 10^-2 lambda_max(P_0 printed) = 1 for all k >= 1",
    "example3",
    ("mrls@sigma0",),
    _close_to_zero("mrls@sigma0"),
)


claim(
    "ch3.ex3.sim.mrls-close-to-zero-at-sigma0",
    variant="P_0 = sigma(0) I = 0.0321 I (ours: the printed P_0 = 100 I makes P_1 indefinite); 'close to zero' read as <= 10^-2 lambda_max(P_0 printed) (ours)",
    kind="example", form="behaviour", **EX3, equations=("(3.54)", "(3.55)", "(3.14)"),
    statement="The MRLS covariance is bounded to be close to zero -- for the variant started at P_0 = sigma(0) I.",
    reading="Variant mrls@sigma0 (ours, P_0 = sigma(0) I = 0.0321 I). 'Close to zero': at least two orders of magnitude below the printed initial covariance that RLS and EFRA start from, lambda_max(P_k) <= 10^-2 lambda_max(P_0) = 1 for every k >= 1 (the ratio itself is reported); margin log10(1 / largest lambda_max). "
    + SEEDS_TEXT,
    checks=[ScenarioRuns(((ZERO_V, std_inputs("example3", P0_printed=P0_PRINTED, factor=Q(1, 100))),))],
    title="Example 3, MRLS variant: the size of the covariance.",
)


LAG = bh.seed_relation(
    "mrls-lag-at-sigma0",
    "example3: MRLS (3.54)-(3.55) from P_0 = sigma(0) I converges initially later than RLS and EFRA (from P_0 = nu I)",
    "example3",
    ("mrls@sigma0", "rls", "efra@nu"),
    _lag("mrls@sigma0", ("rls", "efra@nu")),
)


claim(
    "ch3.ex3.sim.mrls-lag-at-sigma0",
    variant="MRLS from P_0 = sigma(0) I, EFRA from P_0 = nu I (ours); convergence criterion 5 %, hold 10 (ours)",
    kind="example", form="behaviour", **EX3, equations=("(3.54)", "(3.55)"),
    statement="The MRLS covariance is bounded to be close to zero, causing a lag in the initial estimate convergence -- for the variant started at P_0 = sigma(0) I.",
    reading="Variants mrls@sigma0 (P_0 = sigma(0) I) and efra@nu (P_0 = nu I), ours; RLS as printed. 'A lag in the initial estimate convergence': MRLS meets the convergence criterion (5%, hold 10) strictly later than both RLS and EFRA; margin = MRLS's steps minus the larger of theirs. (Whether the small covariance causes it is not checked: only the order of the convergence times.) "
    + SEEDS_TEXT,
    checks=[ScenarioRuns(((LAG, std_inputs("example3")),))],
    title="Example 3, MRLS variant: the initial convergence lags.",
)


HOLD = bh.seed_relation(
    "mrls-holds-estimates-at-sigma0",
    f"example3: MRLS (3.54)-(3.55) from P_0 = sigma(0) I: ||theta_j - theta_loss|| / ||theta^true|| <= 5% for all j {LOSS}, within the horizon",
    "example3",
    ("mrls@sigma0",),
    _holds_estimates("mrls@sigma0"),
)


claim(
    "ch3.ex3.sim.mrls-holds-estimates-at-sigma0",
    variant="P_0 = sigma(0) I = 0.0321 I (ours: the printed P_0 = 100 I makes P_1 indefinite); band 5 % and horizon 20,000 (ours)",
    kind="example", form="behaviour", **EX3, equations=("(3.52)", "(3.54)", "(3.55)"),
    statement="... but also maintaining the estimates close to the converged values, even when persistency is lost -- for the variant started at P_0 = sigma(0) I, within the scenario's horizon.",
    reading=f"Variant mrls@sigma0 (ours, P_0 = sigma(0) I). Within the scenario's horizon (20,000 samples, our choice: the figure is missing; the long-horizon reading is ch3.ex3.sim.mrls-holds-estimates-long-at-sigma0): ||theta_j - theta_loss|| / ||theta^true|| <= 5% (the criterion's threshold) for every j {LOSS}, theta_loss = theta_5000. "
    + SEEDS_TEXT,
    checks=[ScenarioRuns(((HOLD, std_inputs("example3")),))],
    title="Example 3, MRLS variant: the estimates kept near their converged values.",
)


B_353 = bh.seed_relation(
    "bounds-3-53-at-nu",
    "example3: sigma I <= P_k <= nu I (3.6)-(3.7) along the EFRA (3.53) runs from P_0 = nu I, k >= 0",
    "example3",
    ("efra@nu",),
    within_bounds("efra@nu", "sigma (3.6)", "nu (3.7)", 0),
    test=">=0",
)


claim(
    "ch3.ex3.sim.bounds-3-53-at-nu",
    variant="P_0 = nu I = 5.015 I (ours: the printed P_0 = 100 I makes P_1 indefinite)", kind="example",
    form="behaviour", **EX3, equations=("(3.53)", "(3.6)", "(3.7)"),
    statement="Figure 3.4(b) shows the eigenvalues of the covariance matrix with EFRA covariance bounds -- the EFRA (3.53) eigenvalues inside [sigma, nu], for the variant started at P_0 = nu I.",
    reading="Variant efra@nu (ours, P_0 = nu I: the printed P_0 = 100 I makes P_1 indefinite, ch3.ex3.efra-covariance). Measured fact: every eigenvalue of every P_k, k >= 0, in [sigma, nu] by (3.6)-(3.7), up to a relative rounding allowance of 64 n u. "
    + SEEDS_TEXT,
    checks=[ScenarioRuns(((B_353, std_inputs("example3")),))],
    title="Example 3: the EFRA covariance bounds observed (variant).",
)


B_354 = bh.seed_relation(
    "bounds-3-54-at-sigma0",
    "example3: sigma(alpha) I <= P_k <= sigma(0) I (3.14) along the MRLS (3.54)-(3.55) runs from P_0 = sigma(0) I, k >= 1",
    "example3",
    ("mrls@sigma0",),
    within_bounds("mrls@sigma0", "sigma(alpha) (3.14)", "sigma(0) (3.14)", 1),
    test=">=0",
)


claim(
    "ch3.ex3.sim.bounds-3-54-at-sigma0",
    variant="P_0 = sigma(0) I = 0.0321 I (ours: the printed P_0 = 100 I makes P_1 indefinite)", kind="example",
    form="behaviour", **EX3, equations=("(3.54)", "(3.55)", "(3.14)"),
    statement="Figure 3.4(b) shows the eigenvalues of the covariance matrix with ... MRLS covariance bounds -- the MRLS (3.54)-(3.55) eigenvalues inside [sigma(alpha), sigma(0)], for the variant started at P_0 = sigma(0) I.",
    reading="Variant mrls@sigma0 (ours, P_0 = sigma(0) I: the printed P_0 = 100 I makes P_1 indefinite, ch3.ex3.mrls-covariance). Measured fact: every eigenvalue of every P_k, k >= 1, in [sigma(alpha), sigma(0)] by (3.14) (0.001009 and 0.0321), up to a relative rounding allowance of 64 n u. (3.54) breaks alpha < alpha_bar (0.991 > 0.9678), so Theorem 3.1 (MRLS) does not guarantee this: an observation only. "
    + SEEDS_TEXT,
    checks=[ScenarioRuns(((B_354, std_inputs("example3")),))],
    title="Example 3: the MRLS covariance bounds observed (variant).",
)

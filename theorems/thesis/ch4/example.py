"""Chapter 4, section 4.7: the model (4.27) of the mass-spring-damper and the behaviour the section
describes (VRF reconverges in about 10 / roughly 30 samples, CRF has not reconverged at 200).

(4.27) is compared coefficient by coefficient, at the precision printed, with the zero-order-hold
discretisation at T = 1 s of ``m x'' + b x' + k x = u`` computed with Arb (matrix exponential of
the state matrix, certified).  The behaviour is measured by simulation with the scenarios
``sec4.7`` and ``sec4.7-noisy`` of :mod:`estimators.systems` over many seeds, under that module's
reconvergence criterion, through :mod:`theorems.thesis.common.behaviour` (cached batch runs, per-seed relations,
the fraction of seeds with a 95% Wilson interval, replayable witnesses); 60/300/1000 seeds per
budget, since the fractions here are far from 0 and 1.
"""

from __future__ import annotations

from collections.abc import Mapping
from fractions import Fraction
from typing import Any

import flint
import numpy as np

from theorems.engine.claims import Relation, claim
from theorems.thesis.common.checks import Given, given, printed_relation

SEC = {"chapter": 4, "section": "4.7"}


# ---- (4.27): zero-order hold of the mass-spring-damper ---------------------------------------------------------------
def zoh(inputs: Mapping[str, Any], per_unit_mass: bool) -> dict[str, flint.arb]:
    """ZOH at period T of m x'' + b x' + k x = u (u the force; or, ``per_unit_mass``, u = force/m),
    output x: G(q) = (b0 q + b1) / (q^2 + a1 q + a2), all with Arb at the working precision."""

    def a(v: Any) -> flint.arb:
        f = Fraction(v)
        return flint.arb(flint.fmpq(f.numerator, f.denominator))

    m, k, bb, T = a(inputs["m"]), a(inputs["k"]), a(inputs["b"]), a(inputs["T"])
    A = flint.arb_mat([[0, 1], [-k / m, -bb / m]])
    Bv = flint.arb_mat([[0], [1 if per_unit_mass else 1 / m]])
    Ad = (A * T).exp()
    Bd = A.solve((Ad - flint.arb_mat([[1, 0], [0, 1]])) * Bv)
    return {
        "b0": Bd[0, 0],
        "b1": Ad[0, 1] * Bd[1, 0] - Ad[1, 1] * Bd[0, 0],
        "a1": -(Ad[0, 0] + Ad[1, 1]),
        "a2": Ad[0, 0] * Ad[1, 1] - Ad[0, 1] * Ad[1, 0],
    }


G1 = {"m": 5, "k": 1, "b": 1, "T": 1}
G2 = {"m": 5, "k": 10, "b": Fraction(1, 100), "T": 1}
PRINTED = {  # (4.27): (b0 q + b1)/(q^2 + a1 q + a2)
    "G1": {"b0": "0.4606", "b1": "0.4307", "a1": "-1.64", "a2": "0.8187"},
    "G2": {"b0": "0.4218", "b1": "0.4215", "a1": "-0.3116", "a2": "0.998"},
}


def _rels(per_unit_mass: bool) -> list[tuple[Relation, dict[str, Any], str]]:
    out = []
    for gname, params in (("G1", G1), ("G2", G2)):
        for coef, printed in PRINTED[gname].items():
            r = printed_relation(
                f"4.27-{gname}-{coef}" + ("-per-unit-mass" if per_unit_mass else ""),
                printed,
                (lambda c, pu: lambda b, inp: zoh(inp, pu)[c])(coef, per_unit_mass),
                what=f"{coef} of the ZOH of "
                + ("x'' + (b/m) x' + (k/m) x = u" if per_unit_mass else "m x'' + b x' + k x = u"),
            )
            what = f"{gname}: m = 5, k = {params['k']}, b = {params['b']}, T = 1 s"
            out.append((r, params, what))
    return out


@claim(
    "ch4.example.model-4-27",
    **SEC,
    label="(4.27)",
    equations=("(4.27)",),
    kind="example",
    form="number",
    statement="Consider a mass-spring-damper system with m = 5 kg, k = 1 N/m and b = 1 N s/m sampled at 1 sample/s, "
    "and suppose that at 100 samples the parameters change to k = 10 N/m and b = 0.01 N s/m. This process is modeled "
    "by (4.27): G_k(q) = (0.4606 q + 0.4307)/(q^2 - 1.64 q + 0.8187) for k < 100, (0.4218 q + 0.4215)/(q^2 - 0.3116 q "
    "+ 0.998) for k >= 100.",
    reading="m x'' + b x' + k x = u with u the force and x the position; 'sampled' is the zero-order hold "
    "(input held between samples), T = 1 s.  Each coefficient is compared at the precision printed (0.4606: four "
    "digits; 1.64 and 0.998: three).",
    checks=[*Given.each(_rels(False), instance=False)],
)
def check_model_4_27(ctx: Any) -> Any:
    """(4.27) as the ZOH discretisation of the mass-spring-damper.

    Statement
    ---------
    As read.

    Checks
    ------
    ZOH by the Arb matrix exponential (certified), each of the 8 coefficients within half a unit of its last printed digit.

    Trust
    -----
    Arb balls (matrix exponential)

    Notes
    -----
    The denominators match to the printed digits; the numerators are m = 5 times those of 1/(m s^2 + b s + k): (4.27) is the ZOH of x'' + (b/m) x' + (k/m) x = u, i.e. with the input force divided by the mass.
    """


@claim(
    "ch4.example.model-4-27.corrected",
    **SEC,
    label="(4.27)",
    equations=("(4.27)",),
    kind="example",
    form="number",
    statement="Corrected: (4.27) is the ZOH discretisation (T = 1 s) of x'' + (b/m) x' + (k/m) x = u (input force per "
    "unit mass), with m = 5, k = 1, b = 1 and then k = 10, b = 0.01.",
    corrects="ch4.example.model-4-27",
    checks=[*Given.each(_rels(True), instance=False)],
)
def check_model_4_27_corrected(ctx: Any) -> Any:
    """(4.27) with the input per unit mass.

    Statement
    ---------
    As stated.

    Checks
    ------
    The 8 coefficients at the printed precision, Arb.

    Trust
    -----
    Arb balls (matrix exponential)
    """


# ---- the behaviour: simulation over seeds (theorems.thesis.common.behaviour) ------------------------------------------------------
def _segment_steps(run: Any, b: int, seg: int) -> tuple[int | None, float]:
    """(Re)convergence steps of seed ``b`` in segment ``seg`` under the scenarios' criterion, and the
    relative error at the segment's last estimate."""
    from estimators.systems import ReconvergenceCriterion

    cv = ReconvergenceCriterion()(run.errors[:, b], run.changes)
    return cv[seg].steps, cv[seg].error_end


def _per_seed(key: str, statement: str, lo: int = 0, hi: int = 0):
    def fn(runs: Mapping[str, Any], inputs: Mapping[str, Any]) -> tuple[np.ndarray, dict[str, Any]]:
        from estimators.systems import ReconvergenceCriterion

        r = runs[key]
        thr = ReconvergenceCriterion().threshold
        out, steps = [], []
        for b in range(r.errors.shape[1]):
            if statement == "converges":
                st_, _ = _segment_steps(r, b, 0)
                out.append(1.0 if st_ is not None else -1.0)
            elif statement == "reconverges-in":
                st_, _ = _segment_steps(r, b, 1)
                out.append(min(st_ - lo, hi - st_) + 0.5 if st_ is not None else -float(hi + 1))
            else:  # not reconverged at 200: no reconvergence by the criterion and the last error above it
                st_, err = _segment_steps(r, b, 1)
                out.append(err - thr if st_ is None else -1.0)
            steps.append(st_)
        got = np.array([x for x in steps if x is not None], dtype=float)
        q = {"(re)converged seeds": f"{got.size} of {len(steps)}"}
        if got.size:
            q.update(
                {
                    "steps median": float(np.median(got)),
                    "steps quartiles": f"{np.percentile(got, 25):.0f}-{np.percentile(got, 75):.0f}",
                    "steps range": f"{got.min():.0f}-{got.max():.0f}",
                }
            )
        return np.array(out), q

    return fn


def _sr(scen: str, key: str, statement: str, lo: int = 0, hi: int = 0, text: str = "") -> Any:
    from theorems.thesis.common.behaviour import seed_relation

    return seed_relation(f"{scen}:{key}:{statement}", text, scen, (key,), _per_seed(key, statement, lo, hi))


def _sensitivity(scen: str, key: str, seg: int, seeds: tuple[int, ...], horizon: int) -> str:
    """Not used for the verdict: the median (re)convergence steps under a looser criterion (10%)."""
    from estimators.systems import ReconvergenceCriterion
    from theorems.thesis.common.behaviour import simulate

    r = simulate(scen, key, seeds, horizon)
    loose = ReconvergenceCriterion(threshold=0.1)
    got = [loose(r.errors[:, b], r.changes)[seg].steps for b in range(r.errors.shape[1])]
    ok = [g for g in got if g is not None]
    return (
        f"with a 10% threshold {len(ok)}/{len(got)} (re)converge, median {np.median(ok):.0f} steps"
        if ok
        else f"with a 10% threshold none of {len(got)} (re)converge"
    )


def seeds(ctx: Any, scen: str) -> tuple[int, ...]:
    """60 (quick), 300 (standard) or 1000 (deep) seeds: enough for a Wilson interval to separate a
    fraction of a third from 1/2 (theorems.thesis.common.behaviour's 8/32/64 are for fractions near 0 or 1)."""
    n = ctx.budget.scaled(60, 300, 1000)
    base = ctx.seed_for(f"scenario:{scen}:ch4") % (1 << 20)
    return tuple(range(base, base + n))


def _behaviour(sr: Any, what: str, seg: int | None):
    def check(ctx: Any):
        from estimators.systems import ReconvergenceCriterion
        from theorems.thesis.common.behaviour import evidence

        sd = seeds(ctx, sr.scenario)
        inputs = {"seeds": list(sd), "horizon": 200}
        details = {"criterion": ReconvergenceCriterion().describe()}
        if seg is not None:
            details["sensitivity (not the verdict)"] = _sensitivity(sr.scenario, sr.keys[0], seg, sd, 200)
        yield evidence(ctx, sr, inputs, what=what, details=details)

    return check


TOL = (
    "'about 10' and 'roughly 30' are read at the precision printed (one significant digit): 10 +/- 5 and 30 +/- 5 "
    "samples, i.e. reconvergence in 5..15 and 25..35 samples"
)


SR = {
    "vrf-428-conv": _sr("sec4.7", "vrf", "converges", text="converged to the initial parameters before k = 100"),
    "vrf-428-reconv": _sr("sec4.7", "vrf", "reconverges-in", 5, 15, text="reconverged after k = 100 in 5..15 samples"),
    "crf-conv": _sr("sec4.7", "crf", "converges", text="converged to the initial parameters before k = 100"),
    "crf-not": _sr("sec4.7", "crf", "not-reconverged-at-200", text="not reconverged at k = 200"),
    "vrf-429-conv": _sr("sec4.7-noisy", "vrf", "converges", text="converged to the initial parameters before k = 100"),
    "vrf-429-reconv": _sr(
        "sec4.7-noisy", "vrf", "reconverges-in", 25, 35, text="reconverged after k = 100 in 25..35 samples"
    ),
    "crf-noisy-conv": _sr(
        "sec4.7-noisy", "crf", "converges", text="converged to the initial parameters before k = 100"
    ),
    "crf-noisy-not": _sr("sec4.7-noisy", "crf", "not-reconverged-at-200", text="not reconverged at k = 200"),
}


def _chain_checks(*checks: Any):
    def run_all(ctx: Any):
        for c in checks:
            yield from c(ctx)

    return run_all


@claim(
    "ch4.example.vrf-4-28",
    **SEC,
    label="section 4.7 (Figure 4.1)",
    equations=("(4.27)", "(4.28)"),
    kind="example",
    form="behaviour",
    statement="VRF with (4.28), gamma = eta = 1, converges to the initial system parameters and reconverges to the "
    "modified parameters in about 10 samples, illustrating Theorem 4.",
    reading=TOL + "; the statement describes one run (Figure 4.1, not in the text), read as a typical seeded run.",
    relations=[SR["vrf-428-conv"].relation, SR["vrf-428-reconv"].relation],
)
def check_vrf_4_28(ctx: Any) -> Any:
    """Section 4.7, noise free: VRF reconverges in about 10 samples.

    Statement
    ---------
    As read.

    Checks
    ------
    Scenario sec4.7 over seeded inputs u_k ~ N(0, 1); fraction of seeds meeting each part, Wilson 95%; the distribution of (re)convergence steps is reported.

    Trust
    -----
    float64 simulation; Wilson interval

    Notes
    -----
    The count depends on the criterion (estimators.systems: 5% relative error held 10 samples), which the thesis does not state.
    """
    yield from (
        _chain_checks(
            _behaviour(SR["vrf-428-conv"], "VRF (4.28) converges to the initial parameters", 0),
            _behaviour(SR["vrf-428-reconv"], "VRF (4.28) reconverges after k = 100 in 5..15 samples", 1),
        )
    )(ctx)


@claim(
    "ch4.example.crf-noise-free",
    **SEC,
    label="section 4.7 (Figure 4.1)",
    equations=("(4.2)", "(4.3)", "(4.27)"),
    kind="example",
    form="behaviour",
    statement="In contrast, while CRF (lambda = 0.99) converges to the initial parameters, reconvergence to the "
    "modified parameters is still not achieved at 200 samples.",
    reading="'Not achieved at 200 samples': no reconvergence by the criterion before the end of the 200 samples and "
    "the relative error at k = 200 above the threshold.",
    relations=[SR["crf-conv"].relation, SR["crf-not"].relation],
)
def check_crf_noise_free(ctx: Any) -> Any:
    """Section 4.7, noise free: CRF.

    Statement
    ---------
    As read.

    Checks
    ------
    As for VRF.

    Trust
    -----
    float64 simulation; Wilson interval
    """
    yield from (
        _chain_checks(
            _behaviour(SR["crf-conv"], "CRF converges to the initial parameters", 0),
            _behaviour(SR["crf-not"], "CRF has not reconverged at 200 samples", None),
        )
    )(ctx)


@claim(
    "ch4.example.vrf-4-29",
    **SEC,
    label="section 4.7 (Figure 4.2)",
    equations=("(4.27)", "(4.29)"),
    kind="example",
    form="behaviour",
    statement="With the output corrupted by additive noise nu_k ~ N(0, 0.05), VRF with (4.29), eta = 1, gamma = 5, "
    "tau = 10, converges to the initial parameters and then reconverges to the new parameters in roughly 30 samples.",
    reading=TOL + "; the noise and E_tau as chosen in scenario sec4.7-noisy (variance 0.05, sensor noise, E_tau as "
    "printed).",
    relations=[SR["vrf-429-conv"].relation, SR["vrf-429-reconv"].relation],
)
def check_vrf_4_29(ctx: Any) -> Any:
    """Section 4.7, noisy: VRF (4.29).

    Statement
    ---------
    As read.

    Checks
    ------
    As above, scenario sec4.7-noisy.

    Trust
    -----
    float64 simulation; Wilson interval
    """
    yield from (
        _chain_checks(
            _behaviour(SR["vrf-429-conv"], "VRF (4.29) converges to the initial parameters", 0),
            _behaviour(SR["vrf-429-reconv"], "VRF (4.29) reconverges after k = 100 in 25..35 samples", 1),
        )
    )(ctx)


@claim(
    "ch4.example.crf-noisy",
    **SEC,
    label="section 4.7 (Figure 4.2)",
    equations=("(4.2)", "(4.3)", "(4.27)"),
    kind="example",
    form="behaviour",
    statement="As in the previous case, CRF converges to the initial parameters, but at 200 samples has still not "
    "reconverged to the modified parameters.",
    reading="As for the noise-free CRF claim, scenario sec4.7-noisy.",
    relations=[SR["crf-noisy-conv"].relation, SR["crf-noisy-not"].relation],
)
def check_crf_noisy(ctx: Any) -> Any:
    """Section 4.7, noisy: CRF.

    Statement
    ---------
    As read.

    Checks
    ------
    As above.

    Trust
    -----
    float64 simulation; Wilson interval
    """
    yield from (
        _chain_checks(
            _behaviour(SR["crf-noisy-conv"], "CRF converges to the initial parameters (noisy)", 0),
            _behaviour(SR["crf-noisy-not"], "CRF has not reconverged at 200 samples (noisy)", None),
        )
    )(ctx)


_ = given

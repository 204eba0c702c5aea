"""Chapter 4, section 4.7: the model (4.27) of the mass-spring-damper and the behaviour the section
describes (VRF reconverges in about 10 / roughly 30 samples, CRF has not reconverged at 200).

(4.27) is compared coefficient by coefficient, at the precision printed, with the zero-order-hold
discretisation at T = 1 s of ``m x'' + b x' + k x = u`` computed with Arb (matrix exponential of
the state matrix, certified).  The behaviour is measured by simulation with the scenarios
``sec4.7`` and ``sec4.7-noisy`` of :mod:`estimators.systems` over many seeds, under that module's
reconvergence criterion, through :mod:`theorems.engine.simulation` (cached batch runs, per-seed relations,
the fraction of seeds with a 95% Wilson interval, replayable witnesses); 60/300/1000 seeds per
budget, since the fractions here are far from 0 and 1.
"""

from __future__ import annotations

from collections.abc import Mapping
from fractions import Fraction
from typing import Any

import flint
import numpy as np

from oracles.numerics.exact import to_fmpq
from theorems.engine.claims import Measure, Relation, claim
from theorems.engine.sources import Computed, Given, given, printed_relation

SEC = {"chapter": 4, "section": "4.7"}


# ---- (4.27): zero-order hold of the mass-spring-damper ---------------------------------------------------------------
def zoh(inputs: Mapping[str, Any], per_unit_mass: bool) -> dict[str, flint.arb]:
    """ZOH at period T of m x'' + b x' + k x = u (u the force; or, ``per_unit_mass``, u = force/m),
    output x: G(q) = (b0 q + b1) / (q^2 + a1 q + a2), all with Arb at the working precision."""

    def a(v: Any) -> flint.arb:
        f = Fraction(v)
        return flint.arb(to_fmpq(f))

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


MODEL_STATEMENT = (
    "Consider a mass-spring-damper system with m = 5 kg, k = 1 N/m and b = 1 N s/m sampled at 1 sample/s, and "
    "suppose that at 100 samples the parameters change to k = 10 N/m and b = 0.01 N s/m. This process is modeled by "
    "(4.27): G_k(q) = (0.4606 q + 0.4307)/(q^2 - 1.64 q + 0.8187) for k < 100, (0.4218 q + 0.4215)/(q^2 - 0.3116 q + "
    "0.998) for k >= 100."
)
MODEL_READING = (
    "'sampled' is the zero-order hold (input held between samples), T = 1 s, output the position x.  The thesis does "
    "not say what the input u is: read as the force per unit mass, x'' + (b/m) x' + (k/m) x = u, all 8 coefficients "
    "agree with (4.27) at the precision printed; read as the force, m x'' + b x' + k x = u, the numerators are m = 5 "
    "times too large.  A refutation would rest on our choice of input, so the printed claim is read per unit mass and "
    "the force reading is a labelled variant (ch4.example.model-4-27.force-input).  Each coefficient is compared at "
    "the precision printed (0.4606: four digits; 1.64 and 0.998: three)."
)


claim(
    "ch4.example.model-4-27", **SEC, label="(4.27)", equations=("(4.27)",), kind="example", form="number",
    statement=MODEL_STATEMENT, reading=MODEL_READING, checks=[*Given.each(_rels(True), instance=False)],
    title="(4.27) as the ZOH discretisation of the mass-spring-damper.",
    notes="""ZOH at T = 1 s, input per unit mass (the thesis does not name the input; see the claim's reading).

    ZOH by the Arb matrix exponential (certified), each of the 8 coefficients within half a unit of its last printed digit.

    The denominators do not depend on the input's scaling; the numerators are those of 1/(s^2 + (b/m) s + k/m).  With the force as input they are 5 times smaller (the variant ch4.example.model-4-27.force-input).""",
)


claim(
    "ch4.example.model-4-27.force-input", **SEC, label="(4.27)", equations=("(4.27)",), kind="example",
    form="number",
    statement="Variant: (4.27) is the ZOH discretisation (T = 1 s) of m x'' + b x' + k x = u with u the force on the "
    "mass (m = 5, k = 1, b = 1, then k = 10, b = 0.01).",
    reading="As ch4.example.model-4-27 with the input read as the force, which the thesis does not say.",
    variant="the input u of the mass-spring-damper read as the force (the thesis does not name the input)",
    about=("ch4.example.model-4-27",), checks=[*Given.each(_rels(False), instance=False)],
    title="(4.27) against the ZOH with the force as input (a variant).",
    notes="""The 8 coefficients at the printed precision, Arb.

    The numerators are m = 5 times those printed (b0 of G_1: 0.0921 against 0.4606).""",
)


SEEDS_DEEP = 1000  # the seeds of the deep budget (60 quick, 300 standard)


# ---- the behaviour: simulation over seeds (theorems.engine.simulation) ------------------------------------------
#: the scenarios' criterion (estimators.systems.ReconvergenceCriterion), used by the labelled variants
DEFAULT = {"threshold": Fraction(5, 100), "hold": 10}
#: the family of readings of the unprinted criterion the printed claims are decided over: relative-error thresholds
#: 1 %, 2 %, 5 %, 10 %, 20 % held for 1, 5 or 10 estimates
THRESHOLDS = [Fraction(1, 100), Fraction(2, 100), Fraction(5, 100), Fraction(10, 100), Fraction(20, 100)]
HOLDS = [1, 5, 10]


def _criterion(inputs: Mapping[str, Any]) -> Any:
    from estimators.systems import ReconvergenceCriterion

    t = float(Fraction(inputs.get("threshold", DEFAULT["threshold"])))
    h = int(Fraction(inputs.get("hold", DEFAULT["hold"])))
    return ReconvergenceCriterion(threshold=t, hold=h)


def _band(inputs: Mapping[str, Any], lo: int, hi: int) -> tuple[int, int]:
    return int(Fraction(inputs.get("band_lo", lo))), int(Fraction(inputs.get("band_hi", hi)))


def _per_seed(key: str, statement: str, lo: int = 0, hi: int = 0):
    """Per-seed margins of one part of a statement under the criterion of ``inputs`` (threshold, hold; the scenarios'
    default when absent): ``converges``, ``reconverges-in`` (the band ``band_lo..band_hi``), ``not-reconverged-at-200``,
    and the conjunctions ``converges+reconverges-in``, ``converges+not-reconverged``."""

    def fn(runs: Mapping[str, Any], inputs: Mapping[str, Any]) -> tuple[np.ndarray, dict[str, Any]]:
        r = runs[key]
        crit = _criterion(inputs)
        blo, bhi = _band(inputs, lo, hi)
        out, steps = [], []
        for b in range(r.errors.shape[1]):
            cv = crit(r.errors[:, b], r.changes)
            conv = 1.0 if cv[0].steps is not None else -1.0
            st_ = cv[1].steps
            reconv = min(st_ - blo, bhi - st_) + 0.5 if st_ is not None else -float(bhi + 1)
            not_re = cv[1].error_end - crit.threshold if st_ is None else -1.0
            m = {
                "converges": conv,
                "reconverges-in": reconv,
                "not-reconverged-at-200": not_re,
                "converges+reconverges-in": min(conv, reconv),
                "converges+not-reconverged": min(conv, not_re),
            }[statement]
            out.append(m)
            steps.append(cv[0].steps if statement == "converges" else st_)
        got = np.array([x for x in steps if x is not None], dtype=float)
        q: dict[str, Any] = {"(re)converged seeds": f"{got.size} of {len(steps)}"}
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
    from theorems.engine.simulation import seed_relation

    return seed_relation(
        f"{scen}:{key}:{statement}", text, scen, (key,), _per_seed(key, statement, lo, hi), max_seeds=SEEDS_DEEP
    )


def _readings(inputs: Mapping[str, Any]) -> list[dict[str, Any]]:
    return [
        {"threshold": t, "hold": h, "band_lo": blo, "band_hi": bhi}
        for t in inputs["thresholds"]
        for h in inputs["holds"]
        for blo, bhi in inputs["bands"]
    ]


def _reading_label(r: Mapping[str, Any]) -> str:
    band = "" if r["band_lo"] == r["band_hi"] == 0 else f"/[{r['band_lo']},{r['band_hi']}]"
    return f"{float(Fraction(r['threshold'])):.0%}/{int(Fraction(r['hold']))}{band}"


def _family_relation(scen: str, key: str, statement: str, text: str) -> Any:
    """A seed relation over the family of readings in its inputs (thresholds x holds x bands): it holds when the
    statement holds (Wilson lower bound > 1/2) under at least one reading, fails when it fails (upper bound < 1/2)
    under every one, and is inconclusive otherwise."""
    from dataclasses import dataclass

    from theorems.engine.simulation import CONFIDENCE, SeedRelation, wilson

    @dataclass(frozen=True)
    class FamilyRelation(SeedRelation):
        def outcomes(self, inputs: Mapping[str, Any]) -> list[tuple[dict[str, Any], np.ndarray, np.ndarray]]:
            runs = self.runs(inputs)
            out = []
            for rd in _readings(inputs):
                m, _ = self.per_seed(runs, {**inputs, **rd})
                m = np.asarray(m, dtype=float)
                out.append((rd, m, m > 0))
            return out

        def margins(self, inputs: Mapping[str, Any]) -> tuple[np.ndarray, np.ndarray, dict[str, Any]]:
            best = max(self.outcomes(inputs), key=lambda o: int(o[2].sum()))
            return best[1], best[2], {"reading": _reading_label(best[0])}

        def _measure(self, b: Any, inputs: Mapping[str, Any]) -> Measure:
            conf = inputs.get("confidence", CONFIDENCE)
            half = flint.arb(1) / 2
            rows, los, his = {}, [], []
            for rd, _, ok in self.outcomes(inputs):
                lo, hi = wilson(int(ok.sum()), int(ok.size), conf)
                rows[_reading_label(rd)] = f"{int(ok.sum())}/{ok.size}"
                los.append(lo)
                his.append(hi)
            q: dict[str, Any] = {"scenario": self.scenario, "configurations": ", ".join(self.keys)}
            q["seeds satisfying it, by reading (threshold/hold/band)"] = str(rows)
            holding = [lab for lab, lo in zip(rows, los) if lo > half]
            q["readings under which it holds"] = ", ".join(holding) or "none"
            best_lo, best_hi = los[0], his[0]
            for lo, hi in zip(los[1:], his[1:]):
                best_lo, best_hi = best_lo.max(lo), best_hi.max(hi)
            top = max(range(len(los)), key=lambda i: float(los[i].mid()))  # the reading reported (most seeds)
            q["Wilson interval lo"], q["Wilson interval hi"] = los[top], his[top]
            q["largest Wilson lower bound"], q["largest Wilson upper bound"] = best_lo, best_hi
            if holding:
                return Measure(margin=best_lo - half, test=">0", quantities=q)
            if best_hi < half:
                return Measure(margin=best_hi - half, test=">0", quantities=q)
            return Measure(outside="inconclusive: no reading holds and not every reading fails", quantities=q)

    return FamilyRelation(
        f"{scen}:{key}:{statement}:readings", text, scen, (key,), _per_seed(key, statement), max_seeds=SEEDS_DEEP
    )


def _sensitivity(scen: str, key: str, seg: int, seeds: tuple[int, ...], horizon: int) -> str:
    """Not used for the verdict: the median (re)convergence steps under a looser criterion (10%)."""
    from estimators.systems import ReconvergenceCriterion
    from theorems.engine.simulation import simulate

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
    fraction of a third from 1/2 (theorems.engine.simulation's 8/32/64 are for fractions near 0 or 1)."""
    n = ctx.budget.scaled(60, 300, SEEDS_DEEP)
    base = ctx.seed_for(f"scenario:{scen}:ch4") % (1 << 20)
    return tuple(range(base, base + n))


def _behaviour(sr: Any, what: str, seg: int | None, *, criterion: Mapping[str, Any] | None = None):
    """Evidence for ``sr`` under the scenarios' criterion (the labelled variants): the criterion and band are numbers
    in the witness."""

    def check(ctx: Any):
        from theorems.engine.simulation import evidence

        sd = seeds(ctx, sr.scenario)
        inputs = {"seeds": list(sd), "horizon": 200, **(criterion or {})}
        details = {"criterion": _criterion(inputs).describe()}
        if seg is not None:
            details["sensitivity (not the verdict)"] = _sensitivity(sr.scenario, sr.keys[0], seg, sd, 200)
        yield evidence(ctx, sr, inputs, what=what, details=details)

    return check


def _family(fr: Any, what: str, bands: list[tuple[int, int]]):
    """Evidence for a printed behaviour over the family of readings (thresholds x holds x bands)."""

    def check(ctx: Any):
        from theorems.engine.simulation import evidence

        sd = seeds(ctx, fr.scenario)
        inputs = {
            "seeds": list(sd),
            "horizon": 200,
            "thresholds": THRESHOLDS,
            "holds": HOLDS,
            "bands": [list(b) for b in bands],
        }
        details = {
            "readings": "relative-error thresholds 1%, 2%, 5%, 10%, 20%, held 1, 5 or 10 estimates, bands "
            + ", ".join(f"{a}..{b}" for a, b in bands)
            + "; the statement holds if it holds (Wilson 95% lower bound above 1/2) under at least one reading"
        }
        yield evidence(ctx, fr, inputs, what=what, details=details)

    return check


TOL = (
    "'about 10' and 'roughly 30' are read at the precision printed (one significant digit): 10 +/- 5 and 30 +/- 5 "
    "samples, i.e. reconvergence in 5..15 and 25..35 samples"
)
FAMILY_READING = (
    "The thesis states no reconvergence criterion (Figures 4.1-4.2 are not in the text) and describes one run, read as "
    "a typical seeded run (more than half of the seeds, Wilson 95%).  A failure under one criterion would rest on our "
    "choice, so the claim is decided over a family of readings: relative error ||theta_k - theta_k^true|| / "
    "||theta_k^true|| at most 1 %, 2 %, 5 %, 10 % or 20 %, held for 1, 5 or 10 estimates"
)
BANDS_10 = [(5, 15)]
BANDS_30 = [(25, 35), (20, 40)]
VARIANT = "reconvergence criterion of estimators.systems (relative error <= 5 % held for 10 estimates), " + TOL


SR = {
    "vrf-428-conv": _sr("sec4.7", "vrf", "converges", text="converged to the initial parameters before k = 100"),
    "vrf-428-reconv": _sr("sec4.7", "vrf", "reconverges-in", 5, 15, text="reconverged after k = 100 in 5..15 samples"),
    "vrf-429-conv": _sr("sec4.7-noisy", "vrf", "converges", text="converged to the initial parameters before k = 100"),
    "vrf-429-reconv": _sr(
        "sec4.7-noisy", "vrf", "reconverges-in", 25, 35, text="reconverged after k = 100 in 25..35 samples"
    ),
    "crf-noisy-conv": _sr(
        "sec4.7-noisy", "crf", "converges", text="converged to the initial parameters before k = 100"
    ),
    "crf-noisy-not": _sr("sec4.7-noisy", "crf", "not-reconverged-at-200", text="not reconverged at k = 200"),
}
FR = {
    "vrf-428": _family_relation(
        "sec4.7",
        "vrf",
        "converges+reconverges-in",
        "converged to the initial parameters before k = 100 and reconverged after it within the band, under some "
        "reading of the family",
    ),
    "crf": _family_relation(
        "sec4.7",
        "crf",
        "converges+not-reconverged",
        "converged before k = 100 and not reconverged at k = 200, under some reading of the family",
    ),
    "vrf-429": _family_relation(
        "sec4.7-noisy",
        "vrf",
        "converges+reconverges-in",
        "converged to the initial parameters before k = 100 and reconverged after it within the band, under some "
        "reading of the family",
    ),
    "crf-noisy": _family_relation(
        "sec4.7-noisy",
        "crf",
        "converges+not-reconverged",
        "converged before k = 100 and not reconverged at k = 200, under some reading of the family",
    ),
}


def _chain_checks(*checks: Any):
    def run_all(ctx: Any):
        for c in checks:
            yield from c(ctx)

    return run_all


VRF428 = "VRF with (4.28), gamma = eta = 1, converges to the initial system parameters and reconverges to the "
VRF429 = (
    "With the output corrupted by additive noise nu_k ~ N(0, 0.05), VRF with (4.29), eta = 1, gamma = 5, tau = 10, "
    "converges to the initial parameters and then reconverges to the new parameters in roughly 30 samples."
)
CRF_NOISY = (
    "As in the previous case, CRF converges to the initial parameters, but at 200 samples has still not reconverged "
    "to the modified parameters."
)
NOISY_CHOICES = (
    "the noise and E_tau as chosen in scenario sec4.7-noisy (variance 0.05, sensor noise, E_tau as printed); theta_0 = 0, "
    "P_0 = I (not printed)"
)


def check_vrf_4_28(ctx: Any) -> Any:
    """Scenario sec4.7 over seeded inputs u_k ~ N(0, 1), 60/300/1000 seeds; per reading (threshold 1-20 %, hold 1-10) the fraction of seeds that converge before k = 100 and reconverge in 5..15 samples, Wilson 95%; the evidence lists every reading's count."""
    yield from _family(FR["vrf-428"], "VRF (4.28): converges, then reconverges in about 10 samples", BANDS_10)(ctx)


claim(
    "ch4.example.vrf-4-28", **SEC, label="section 4.7 (Figure 4.1)", equations=("(4.27)", "(4.28)"), kind="example",
    form="behaviour", statement=VRF428 + "modified parameters in about 10 samples, illustrating Theorem 4.",
    reading=FAMILY_READING + ", with 'about 10' at the precision printed, 5..15 samples; theta_0 = 0, P_0 = I (not "
    "printed).",
    about=("ch4.convergence.thm4",), relations=[FR["vrf-428"].relation],
    checks=[Computed(check_vrf_4_28, trust="float64 simulation; Wilson interval")],
    title="Section 4.7, noise free: VRF reconverges in about 10 samples.",
    notes="""Over a family of reconvergence criteria (the thesis states none); see the claim's reading.

    Under the scenarios' 5 %/10 criterion the median reconvergence is 16 samples and the statement fails (the labelled variant ch4.example.vrf-4-28.criterion-5pc); under 10 % and 20 % thresholds the median is 13-14 and most seeds reconverge within 15.""",
)


def check_vrf_4_28_criterion_5pc(ctx: Any) -> Any:
    """Scenario sec4.7 over seeded inputs u_k ~ N(0, 1); fraction of seeds meeting each part, Wilson 95%; the distribution of (re)convergence steps is reported."""
    yield from (
        _chain_checks(
            _behaviour(SR["vrf-428-conv"], "VRF (4.28) converges to the initial parameters", 0, criterion=DEFAULT),
            _behaviour(
                SR["vrf-428-reconv"],
                "VRF (4.28) reconverges after k = 100 in 5..15 samples",
                1,
                criterion={**DEFAULT, "band_lo": 5, "band_hi": 15},
            ),
        )
    )(ctx)


claim(
    "ch4.example.vrf-4-28.criterion-5pc", **SEC, label="section 4.7 (Figure 4.1)", equations=("(4.27)", "(4.28)"),
    kind="example", form="behaviour",
    statement="Variant: " + VRF428 + "modified parameters in 5..15 samples, under the criterion 5 % held 10 samples.",
    reading=TOL + "; the statement describes one run (Figure 4.1, not in the text), read as a typical seeded run.",
    variant=VARIANT, about=("ch4.example.vrf-4-28",),
    relations=[SR["vrf-428-conv"].relation, SR["vrf-428-reconv"].relation],
    checks=[Computed(check_vrf_4_28_criterion_5pc, trust="float64 simulation; Wilson interval")],
    title="Section 4.7, noise free, under the scenarios' criterion (a variant).",
)


def check_crf_noise_free(ctx: Any) -> Any:
    """As for VRF: per reading of the family, the fraction of seeds that converge before k = 100 and have not reconverged at k = 200."""
    yield from _family(FR["crf"], "CRF converges, and has not reconverged at 200 samples", [(0, 0)])(ctx)


claim(
    "ch4.example.crf-noise-free", **SEC, label="section 4.7 (Figure 4.1)", equations=("(4.2)", "(4.3)", "(4.27)"),
    kind="example", form="behaviour",
    statement="In contrast, while CRF (lambda = 0.99) converges to the initial parameters, reconvergence to the "
    "modified parameters is still not achieved at 200 samples.",
    reading=FAMILY_READING + "; 'not achieved at 200 samples': no reconvergence by the criterion before the end of "
    "the 200 samples and the relative error at k = 200 above the threshold.",
    relations=[FR["crf"].relation],
    checks=[Computed(check_crf_noise_free, trust="float64 simulation; Wilson interval")],
    title="Section 4.7, noise free: CRF.",
)


def check_vrf_4_29(ctx: Any) -> Any:
    """As above, scenario sec4.7-noisy."""
    yield from _family(FR["vrf-429"], "VRF (4.29): converges, then reconverges in roughly 30 samples", BANDS_30)(ctx)


claim(
    "ch4.example.vrf-4-29", **SEC, label="section 4.7 (Figure 4.2)", equations=("(4.27)", "(4.29)"), kind="example",
    form="behaviour", statement=VRF429,
    reading=FAMILY_READING
    + ", with 'roughly 30' at the precision printed, 25..35 samples, or within a third, 20..40; "
    + NOISY_CHOICES
    + ".",
    relations=[FR["vrf-429"].relation],
    checks=[Computed(check_vrf_4_29, trust="float64 simulation; Wilson interval")],
    title="Section 4.7, noisy: VRF (4.29).",
    notes="""Over a family of reconvergence criteria and two readings of 'roughly 30'; see the claim's reading.

    Under the scenarios' 5 %/10 criterion VRF converges before k = 100 in a third of the seeds and reconverges in a median of about 55 samples (the labelled variant ch4.example.vrf-4-29.criterion-5pc fails); the reconvergence time is spread (quartiles 21-30 at 20 %), so no reading with the band 25..35 holds, while with 20..40 and a 20 % threshold most seeds do.""",
)


def check_vrf_4_29_criterion_5pc(ctx: Any) -> Any:
    """Scenario sec4.7-noisy; fraction of seeds meeting each part, Wilson 95%."""
    yield from (
        _chain_checks(
            _behaviour(SR["vrf-429-conv"], "VRF (4.29) converges to the initial parameters", 0, criterion=DEFAULT),
            _behaviour(
                SR["vrf-429-reconv"],
                "VRF (4.29) reconverges after k = 100 in 25..35 samples",
                1,
                criterion={**DEFAULT, "band_lo": 25, "band_hi": 35},
            ),
        )
    )(ctx)


claim(
    "ch4.example.vrf-4-29.criterion-5pc", **SEC, label="section 4.7 (Figure 4.2)", equations=("(4.27)", "(4.29)"),
    kind="example", form="behaviour",
    statement="Variant: " + VRF429[:-1] + " (25..35 samples), under the criterion 5 % held 10 samples.",
    reading=TOL + "; " + NOISY_CHOICES + ".", variant=VARIANT, about=("ch4.example.vrf-4-29",),
    relations=[SR["vrf-429-conv"].relation, SR["vrf-429-reconv"].relation],
    checks=[Computed(check_vrf_4_29_criterion_5pc, trust="float64 simulation; Wilson interval")],
    title="Section 4.7, noisy, under the scenarios' criterion (a variant).",
)


def check_crf_noisy(ctx: Any) -> Any:
    """As above: per reading of the family, the fraction of seeds that converge before k = 100 and have not reconverged at k = 200."""
    yield from _family(FR["crf-noisy"], "CRF (noisy) converges, and has not reconverged at 200 samples", [(0, 0)])(ctx)


claim(
    "ch4.example.crf-noisy", **SEC, label="section 4.7 (Figure 4.2)", equations=("(4.2)", "(4.3)", "(4.27)"),
    kind="example", form="behaviour", statement=CRF_NOISY,
    reading=FAMILY_READING + "; as for the noise-free CRF claim, scenario sec4.7-noisy; " + NOISY_CHOICES + ".",
    relations=[FR["crf-noisy"].relation],
    checks=[Computed(check_crf_noisy, trust="float64 simulation; Wilson interval")],
    title="Section 4.7, noisy: CRF.",
    notes="Under the scenarios' 5 %/10 criterion CRF converges before k = 100 in only a quarter of the seeds (the labelled variant ch4.example.crf-noisy.criterion-5pc fails); with a 10 % threshold it converges in about 90 %.",
)


def check_crf_noisy_criterion_5pc(ctx: Any) -> Any:
    """Scenario sec4.7-noisy; fraction of seeds meeting each part, Wilson 95%."""
    yield from (
        _chain_checks(
            _behaviour(SR["crf-noisy-conv"], "CRF converges to the initial parameters (noisy)", 0, criterion=DEFAULT),
            _behaviour(SR["crf-noisy-not"], "CRF has not reconverged at 200 samples (noisy)", None, criterion=DEFAULT),
        )
    )(ctx)


claim(
    "ch4.example.crf-noisy.criterion-5pc", **SEC, label="section 4.7 (Figure 4.2)",
    equations=("(4.2)", "(4.3)", "(4.27)"), kind="example", form="behaviour",
    statement="Variant: " + CRF_NOISY[:-1] + ", under the criterion 5 % held 10 samples.",
    reading="'Not achieved at 200 samples': no reconvergence by the criterion before the end of the 200 samples and the "
    "relative error at k = 200 above the threshold; " + NOISY_CHOICES + ".",
    variant=VARIANT.split(", 'about")[0], about=("ch4.example.crf-noisy",),
    relations=[SR["crf-noisy-conv"].relation, SR["crf-noisy-not"].relation],
    checks=[Computed(check_crf_noisy_criterion_5pc, trust="float64 simulation; Wilson interval")],
    title="Section 4.7, noisy, CRF under the scenarios' criterion (a variant).",
)


_ = given

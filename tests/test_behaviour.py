"""theorems.engine.simulation: simulated behaviours decided over seeds, and their replayable witnesses.

The engine feature under test: a per-seed relation on runs of a scenario, the Wilson interval over
seeds, the runs shared through the cache (prefixes, batches, chunks equal to one run), and a
refutation whose witness ``ltf replay`` recomputes by re-running the simulation.
"""

from __future__ import annotations

import json
import math
from fractions import Fraction

import numpy as np
import pytest

from estimators import run
from estimators.scenarios import scenario
from estimators.systems import ReconvergenceCriterion
from theorems.engine import BUDGETS, Context, run_registry
from theorems.engine import simulation as bh
from theorems.engine.claims import Registry, claim
from theorems.engine.sources import Computed
from theorems.engine.witness import replay


def wilson_float(s, n, z=1.959963984540054):
    p = s / n
    den = 1 + z * z / n
    c = (p + z * z / (2 * n)) / den
    h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / den
    return max(0.0, c - h), min(1.0, c + h)


@pytest.mark.parametrize("s,n", [(0, 8), (3, 8), (8, 8), (50, 100), (1, 1)])
def test_wilson_interval_is_the_score_interval(s, n):
    lo, hi = bh.wilson(s, n)
    flo, fhi = wilson_float(s, n)
    assert abs(float(lo) - flo) < 1e-12 and abs(float(hi) - fhi) < 1e-12
    lo2, hi2 = bh.wilson(n - s, n)  # symmetry
    assert abs(float(lo) - (1 - float(hi2))) < 1e-12


def test_wilson_rejects_bad_input():
    for args in ((3, 2), (-1, 4), (0, 0)):
        with pytest.raises(ValueError):
            bh.wilson(*args)
    with pytest.raises(ValueError):
        bh.wilson(1, 2, Fraction(1))


def test_seeds_follow_the_budget_and_deterministic_scenarios_have_one():
    assert bh.deterministic("example2") and not bh.deterministic("example3")
    for name, n in (("quick", 8), ("standard", 32), ("deep", 64)):
        ctx = Context(BUDGETS[name], seed=3, claim_id="ch3.x.y")
        seeds = bh.seeds_for(ctx, "example3")
        assert len(seeds) == n and seeds == tuple(range(seeds[0], seeds[0] + n))
        assert bh.seeds_for(ctx, "example2") == (0,)
    other = bh.seeds_for(Context(BUDGETS["quick"], seed=4), "example3")
    assert other != bh.seeds_for(Context(BUDGETS["quick"], seed=3), "example3")


def test_a_batch_of_seeds_is_the_separate_runs_and_a_prefix_is_the_shorter_run():
    bh.clear_cache()
    r = bh.simulate("example3", "mrls@sigma0", (5, 6), 400)
    sc = scenario("example3")
    cfg = sc.estimators()["mrls@sigma0"]
    for b, seed in enumerate((5, 6)):
        d = sc.generate(seed, horizon=400)
        tr = run(cfg(sc.theta0, cfg.initial_P(sc.P0)), d.phis, d.ys)
        assert np.max(np.abs(r.theta[:, b] - tr.theta)) <= 1e-13
        ev = np.linalg.eigvalsh(tr.P)
        assert np.allclose(r.eig_max[:, b], ev[:, -1], rtol=1e-13, atol=0)
    short = bh.simulate("example3", "mrls@sigma0", (5, 6), 150)  # served from the cached longer run
    assert short.horizon == 150 and short.theta.shape[0] == 151
    bh.clear_cache()
    fresh = bh.simulate("example3", "mrls@sigma0", (5, 6), 150)
    assert np.array_equal(short.theta, fresh.theta) and np.array_equal(short.eig_min, fresh.eig_min)


def test_a_run_in_chunks_is_one_run(monkeypatch):
    bh.clear_cache()
    whole = bh.simulate("example1", "rls", (1, 2, 3), 500)
    bh.clear_cache()
    monkeypatch.setattr(bh, "_P_FLOATS", 3 * 16 * 70)  # 70 steps per chunk
    chunked = bh.simulate("example1", "rls", (1, 2, 3), 500)
    assert np.array_equal(whole.theta, chunked.theta)
    assert np.array_equal(whole.eig_max, chunked.eig_max)
    bh.clear_cache()


@pytest.mark.parametrize("seeds", [(0,), (0, 1)])
def test_a_divergence_is_flagged_and_later_estimates_are_nan(seeds, monkeypatch):
    # the printed MRLS (3.46) from P_0 = 100 I: P_1 is indefinite (ch3.ex1.mrls-3-46-covariance)
    bh.clear_cache()
    monkeypatch.setattr(bh, "_P_FLOATS", len(seeds) * 16 * 7)  # chunks of 7 steps: later chunks stay NaN
    r = bh.simulate("example1", "mrls-3.46", seeds, 30)
    assert r.diverged_at.tolist() == [0] * len(seeds)
    assert np.all(np.isnan(r.theta[1:])) and np.all(np.isnan(r.eig_max[1:])) and np.all(np.isnan(r.errors[1:]))
    assert np.all(np.isfinite(r.theta[0]))
    assert r.violated, "the configuration names the hypotheses it breaks"
    bh.clear_cache()


def test_printed_configuration_is_inapplicable_only_when_it_breaks_its_hypotheses():
    ctx = Context(BUDGETS["quick"], claim_id="ch3.ex2.sim.test")
    evs = list(bh.printed_configuration(ctx, "example2", ("rls", "efra", "mrls")))
    assert [e.outcome for e in evs] == ["inapplicable"]
    assert evs[0].hypothesis.startswith("(3.8)") and evs[0].details["diverged_at"] == 0


# ---- relations over runs: a false claim is refuted and replays, a true one is supported --------
def _initial_steps(runs, inputs):
    crit = ReconvergenceCriterion(float(inputs["threshold"]), int(inputs["hold"]))
    r = runs["rls"]
    steps = np.array([crit(r.errors[:, b], r.changes)[0].steps for b in range(len(r.seeds))], dtype=float)
    return float(inputs["within"]) - steps, {"steps": steps.tolist()}


FAST = bh.seed_relation(
    "rls-converges-within",
    "example2: RLS converges initially within `within` steps",
    "example2",
    ("rls",),
    _initial_steps,
    test=">=0",
)


def _registry(within: int, horizon: int = 2000) -> Registry:
    reg = Registry()

    def check(ctx):
        """RLS on Example 2, seed 0."""
        inputs = {"seeds": [0], "horizon": horizon, "threshold": Fraction(1, 20), "hold": 10, "within": within}
        yield bh.evidence(ctx, FAST, inputs)

    claim(
        "ch3.test.rls-within",
        chapter=3,
        section="3.9",
        label="test",
        kind="example",
        form="behaviour",
        statement=f"RLS converges within {within} steps",
        relations=(FAST.relation,),
        checks=[Computed(check)],
        registry=reg,
    )

    return reg


def test_false_behaviour_is_refuted_with_a_witness_that_replays(tmp_path):
    reg = _registry(within=5)  # RLS needs 8 steps on Example 2 (5%, hold 10)
    rep = run_registry(reg, budget="quick", witness_dir=tmp_path)
    r = rep.results[0]
    assert r.verdict == "refuted", r.errors
    (path,) = r.witnesses
    w = json.loads(open(path).read())
    assert w["inputs"]["horizon"] == "2000" and w["margin"] == "-3.0"
    assert w["backend"].startswith("float64")
    res = replay(path, reg)
    assert res.stands, res.message
    # replay recomputes: the same file with a weaker statement no longer stands
    w["inputs"]["within"] = "8"
    p2 = tmp_path / "edited.json"
    p2.write_text(json.dumps(w))
    assert not replay(p2, reg).stands


def test_true_behaviour_is_supported_never_proved(tmp_path):
    reg = _registry(within=1000)
    r = run_registry(reg, budget="quick", witness_dir=tmp_path).results[0]
    assert r.verdict == "supported"
    (ev,) = r.evidence
    assert ev.method == "simulation" and ev.outcome == "holds" and ev.cases == 1
    assert any("deterministic" in t for t in ev.trusts)


def _margins(values):
    def per_seed(runs, inputs):
        return np.asarray(values, dtype=float), {}

    return per_seed


@pytest.mark.parametrize(
    "values,outcome",
    [
        ([1.0] * 8, "holds"),
        ([-1.0] * 8, "fails"),
        ([1.0] * 4 + [-1.0] * 4, "inconclusive"),
        ([1.0] * 7 + [-1.0], "holds"),
    ],
)
def test_over_seeds_the_wilson_interval_against_one_half_decides(values, outcome):
    sr = bh.seed_relation("toy", "toy relation", "example3", ("rls",), _margins(values))
    ctx = Context(BUDGETS["quick"], claim_id="ch3.test.toy")
    ev = bh.evidence(ctx, sr, {"seeds": list(range(8)), "horizon": 20})
    assert ev.outcome == outcome
    assert ev.method == "simulation" and ev.cases == 8 and ev.confidence == 0.95
    if outcome == "fails":
        assert ev.witness is not None and ev.witness.inputs["seeds"] == [str(s) for s in range(8)]
    lo, hi = (float(ev.details["quantities"][k]) for k in ("Wilson interval lo", "Wilson interval hi"))
    assert (lo, hi) == pytest.approx(wilson_float(int(sum(v > 0 for v in values)), 8), abs=1e-12)


def test_the_float64_run_agrees_with_the_same_run_in_mpmath():
    # the high-precision twin of a run (the deep budget cross-checks Example 2's step counts with it)
    bh.clear_cache()
    for key in ("rls", "mrls", "efra@nu"):
        ref = bh.reference_errors("example2", key, 0, 300)
        r = bh.simulate("example2", key, (0,), 300)
        assert np.max(np.abs(ref - r.errors[:, 0])) < 1e-12
    crits = [ReconvergenceCriterion(t, 10) for t in (0.05, 0.1)]
    ev = bh.cross_check_steps("example2", ("rls",), 300, crits)
    assert ev.outcome == "holds" and ev.method == "simulation"
    assert set(ev.details["steps"]) == {"rls, threshold 0.05", "rls, threshold 0.1"}

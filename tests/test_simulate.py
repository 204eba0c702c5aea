"""``ltf simulate`` and the reconvergence criterion it reports."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from estimators.errors import InputError, ParameterRangeError
from estimators.scenarios import SCENARIOS, scenario
from estimators.systems import ReconvergenceCriterion, reconvergence
from theorems.app import cli
from theorems.app import cmd_simulate as simulate

SHORT = {"example1": 300, "example2": 300, "example3": 300, "sec4.7": 200, "sec4.7-noisy": 200, "sec6.6": 1300}


# -- the criterion on hand-made error sequences --------------------------------------------------
def test_converges_at_the_first_step_of_a_held_run():
    crit = ReconvergenceCriterion(threshold=0.1, hold=3)
    e = np.array([1.0, 0.5, 0.09, 0.2, 0.05, 0.1, 0.01, 0.0])  # 0.1 counts (<=)
    (c,) = crit(e, [])
    assert (c.start, c.end, c.steps, c.leaves) == (0, 8, 4, None)
    assert c.converged and c.error_start == 1.0 and c.error_end == 0.0


def test_each_change_starts_a_segment_and_steps_count_from_the_change():
    crit = ReconvergenceCriterion(threshold=0.1, hold=2)
    e = np.array([1, 0.05, 0.05, 0.05, 2, 2, 0.01, 0.01, 0.01, 3, 0.0, 0.0])
    segs = crit(e, [4, 9])
    assert [(s.start, s.end, s.steps) for s in segs] == [(0, 4, 1), (4, 9, 2), (9, 12, 1)]


def test_never_converging_before_the_next_change_is_censored():
    crit = ReconvergenceCriterion(threshold=0.1, hold=3)
    # below threshold for only 2 steps before the change at 5: the hold window may not cross it
    e = np.array([1.0, 1.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0])
    first, second = crit(e, [5])
    assert first.steps is None and first.available == 5 and first.describe() == "not within 5"
    assert second.steps == 0
    # a segment shorter than the hold can never be declared converged
    assert crit(np.zeros(4), [2])[0].steps is None


def test_leaving_after_convergence_and_nan_are_reported():
    crit = ReconvergenceCriterion(threshold=0.1, hold=2)
    e = np.array([1.0, 0.0, 0.0, 0.0, 0.5, np.nan, np.nan])
    (c,) = crit(e, [])
    assert c.steps == 1 and c.leaves == 4 and "leaves at 4" in c.describe()
    (d,) = crit(np.array([1.0, np.nan, 0.0, np.nan, 0.0, 0.0]), [])
    assert d.steps == 4  # NaN never counts as converged


def test_reconvergence_from_estimates_single_and_batch():
    truth = np.repeat([[1.0, 0.0], [0.0, 2.0]], [5, 6], axis=0)
    est = truth.copy()
    est[:2] = 0.0
    est[5:8] = [1.0, 0.0]
    (a, b) = reconvergence(est, truth, [5], ReconvergenceCriterion(0.05, hold=2))
    assert (a.steps, b.steps) == (2, 3)
    batch = np.stack([est, truth], axis=1)
    out = reconvergence(batch, truth, [5], ReconvergenceCriterion(0.05, hold=2))
    assert [[c.steps for c in segs] for segs in out] == [[2, 3], [0, 0]]


def test_criterion_rejects_bad_parameters_and_changes():
    with pytest.raises(ParameterRangeError):
        ReconvergenceCriterion(threshold=0.0)
    with pytest.raises(ParameterRangeError):
        ReconvergenceCriterion(hold=0)
    with pytest.raises(InputError):
        ReconvergenceCriterion()(np.zeros(5), [0])
    with pytest.raises(InputError):
        ReconvergenceCriterion()(np.zeros(5), [3, 2])
    text = ReconvergenceCriterion(0.02, 7).describe()
    assert "0.02" in text and "7 estimates" in text and "not within N" in text


# -- the command line ----------------------------------------------------------------------------
@pytest.mark.parametrize("name", list(SCENARIOS))
def test_cli_runs_every_scenario_on_a_short_horizon(name, capsys):
    rc = cli.main(["simulate", name, "--horizon", str(SHORT[name])])
    out = capsys.readouterr().out
    assert rc == 0
    assert "criterion" in out and "relative parameter error" in out and "reconverge" in out
    sc = scenario(name)
    for key, cfg in sc.estimators().items():
        assert key in out
        if cfg.available() is not None:
            assert "skipped" in out
    for text in sc.choices.values():
        assert text[:40] in out.replace("\n", " ") or text[:20] in out


def test_run_scenario_matches_the_library_criterion():
    res = simulate.run_scenario("sec4.7", seed=3)
    d = res.data
    for r in res.runs:
        assert r.convergence == reconvergence(r.trajectory.theta, d.theta_true, d.changes, res.criterion)
    # VRF with (4.28) reconverges after the change at k = 100 within the 100 remaining samples
    vrf = next(r for r in res.runs if r.key == "vrf")
    assert vrf.convergence[1].converged


def test_report_steps_cover_every_segment():
    assert simulate.report_steps(200, (100,)) == [0, 1, 10, 99, 100, 101, 110, 200]
    assert simulate.report_steps(5, ()) == [0, 1, 5]
    assert simulate.report_steps(300, (100,), (150,)) == [0, 1, 10, 99, 100, 101, 110, 150, 160, 200, 250, 300]


def test_plot_writes_a_png(tmp_path, capsys):
    path = tmp_path / "fig.png"
    rc = cli.main(["simulate", "sec4.7", "--horizon", "150", "--plot", str(path)])
    assert rc == 0 and path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "figure written" in capsys.readouterr().out


@pytest.mark.parametrize(
    "argv, expect",
    [
        (["simulate", "example4"], list(SCENARIOS)),
        (["simulate", "sec4.7", "--estimators", "vrf,efra"], ["'efra'", "vrf", "crf"]),
        (["simulate"], ["missing SCENARIO", "example1"]),
        (["simulate", "sec4.7", "--horizon", "0"], ["--horizon"]),
        (["simulate", "sec4.7", "--seed", "-1"], ["--seed"]),
        (["simulate", "sec4.7", "--threshold", "-1"], ["--threshold"]),
        (["simulate", "sec4.7", "--plot", "fig.unknown"], ["unsupported file type"]),
        (["simulate", "sec4.7", "--plot", "/no/such/dir/fig.png"], ["does not exist"]),
        (["simulate", "sec4.7", "--noise-std", "-1"], ["--noise-std"]),
    ],
)
def test_bad_names_and_values_exit_2_with_the_valid_choices(argv, expect, capsys):
    assert cli.main(argv) == 2
    err = capsys.readouterr().err.replace("\n", " ")
    for text in expect:
        assert text in err


def test_an_estimator_asked_for_but_unavailable_exits_1(monkeypatch, capsys):
    cfg = scenario("sec4.7").estimators()["crf"]
    monkeypatch.setattr(
        type(cfg), "available", lambda self: "estimators.X is not available" if self.key == "crf" else None
    )
    assert cli.main(["simulate", "sec4.7", "--estimators", "crf"]) == 1
    assert "estimators.X is not available" in capsys.readouterr().err
    # by default an unavailable configuration is skipped and the others run
    assert cli.main(["simulate", "sec4.7"]) == 0
    assert "skipped" in capsys.readouterr().out


def test_list_and_noise_options(capsys):
    assert cli.main(["simulate", "--list"]) == 0
    out = capsys.readouterr().out
    assert all(name in out for name in SCENARIOS)
    assert cli.main(["simulate", "sec4.7-noisy", "--no-noise", "--estimators", "vrf"]) == 0
    assert "noise: none" in capsys.readouterr().out.replace("\n", " ")
    assert cli.main(["simulate", "sec4.7-noisy", "--noise-std", "0.05", "--estimators", "crf"]) == 0
    assert "standard deviation 0.05" in capsys.readouterr().out


def _brute_force(errors, start, end, threshold, hold):
    for j in range(start, end - hold + 1):
        if all(errors[i] <= threshold for i in range(j, j + hold)):  # NaN <= x is False
            return j - start
    return None


@given(
    errors=st.lists(st.one_of(st.floats(0, 1), st.just(float("nan"))), min_size=1, max_size=60),
    cuts=st.sets(st.integers(1, 59), max_size=4),
    threshold=st.sampled_from([0.05, 0.3, 0.5]),
    hold=st.integers(1, 6),
)
def test_criterion_is_its_definition(errors, cuts, threshold, hold):
    e = np.array(errors)
    changes = sorted(c for c in cuts if c < e.size)
    segs = ReconvergenceCriterion(threshold, hold)(e, changes)
    bounds = [0, *changes, e.size]
    assert [(s.start, s.end) for s in segs] == list(zip(bounds, bounds[1:]))
    for s in segs:
        assert s.steps == _brute_force(e, s.start, s.end, threshold, hold)
        if s.steps is not None and s.leaves is not None:
            later = e[s.start + s.steps : s.leaves]
            assert np.all(later <= threshold) and not e[s.leaves] <= threshold


@pytest.mark.deep
@pytest.mark.parametrize("name", list(SCENARIOS))
def test_cli_runs_every_scenario_at_its_default_horizon(name, capsys, tmp_path):
    assert cli.main(["simulate", name, "--plot", str(tmp_path / "f.png")]) == 0
    assert "figure written" in capsys.readouterr().out


def test_section_6_6_figure_shades_the_persistency_intervals_and_draws_the_input(tmp_path):
    """Figure 6.1's caption: persistently exciting intervals green, the loss red, input and output in a last row."""
    from theorems.app.cmd_simulate import persistency_spans, plot, run_scenario

    res = run_scenario("sec6.6", horizon=1200)
    assert persistency_spans(res) == [(0, 100, True), (100, 1001, False), (1001, 1200, True)]
    out = plot(res, tmp_path / "fig61.png")
    assert out.stat().st_size > 10_000

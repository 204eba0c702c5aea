"""Chapter 8: the exact machinery of the claims (theorems.thesis.ch8._sgd, oracles.numerics.recursions), the
numbers behind the findings, and the chapter-8 scenarios of ``ltf simulate``."""

from __future__ import annotations

from fractions import Fraction

import flint
import numpy as np
import pytest

import estimators as E
from estimators.scenarios import SCENARIOS, SGD_SCENARIOS, scenario
from oracles.numerics import recursions as R
from oracles.numerics.backends import ArbBackend, ExactBackend
from theorems.app import cli
from theorems.app import cmd_simulate as simulate
from theorems.thesis.ch8 import _sgd as G
from theorems.thesis.ch8 import _sgd_strategies as GS

EX = ExactBackend()


def q(rows):
    from oracles.numerics.exact import qmat

    return qmat(rows)


# -- the recursions of chapter 8, written once -----------------------------------------------------------------------
def test_the_gradient_step_on_8_13_is_the_error_map_on_the_error():
    # y_k = phi_k x*: x_{k+1} - x* = (I - mu A_k)(x_k - x*) exactly, with A_k and g_k from ls_window
    phis = [q([[1, 2, 0]]), q([[0, 1, -1]]), q([[3, 0, 1]])]
    Ws = [q([[2]]), q([[Fraction(1, 3)]]), q([[1]])]
    xs, x = q([[1], [-2], [Fraction(1, 2)]]), q([[0], [5], [7]])
    A, g, c = R.ls_window(EX, [(ph, ph * xs) for ph in phis], Ws)
    mu = flint.fmpq(1, 7)
    x1, grad = R.gradient_step(EX, x, A, g, mu)
    assert grad == A * x - g and g == A * xs
    assert x1 - xs == R.error_map(EX, A, mu) * (x - xs)
    assert c == sum(((ph * xs).transpose() * W * (ph * xs))[0, 0] for ph, W in zip(phis, Ws))


def test_the_reference_sgd_runs_the_same_recursion():
    from oracles.numerics import reference as RF
    rng = np.random.default_rng(2)
    phis = np.round(rng.standard_normal((12, 1, 3)) * 4) / 4
    ys = np.round(rng.standard_normal((12, 1)) * 4) / 4
    ref = RF.run(RF.SGD(np.zeros(3), "1/8", window=2, backend="exact"), phis, ys)
    x = q([[0], [0], [0]])
    for k in range(12):
        win = [(EX.matrix(phis[k - i]), EX.column(ys[k - i])) for i in range(min(2, k) + 1)]
        A, g, _ = R.ls_window(EX, win, [EX.eye(1)] * len(win))
        x, _ = R.gradient_step(EX, x, A, g, flint.fmpq(1, 8))
    assert EX.vector(x) == tuple(ref.theta[-1])


# -- products, norms and attractivity ----------------------------------------------------------------------------------
def test_products_are_in_the_thesis_order():
    A, B = q([[1, 1], [0, 1]]), q([[1, 0], [1, 1]])
    assert G.product([A, B]) == B * A  # prod_{j in (1, 2)} A_j = A_2 A_1 (section 8.2.2)
    assert G.product([], 2) == G.eye(2)


def test_attractivity_decides_unit_eigenvalues_exactly_and_contractions_in_arb():
    with ArbBackend(prec=128).scope():
        flip = q([[-1, 0], [0, Fraction(1, 2)]])  # Example 2's eigenvalue -1
        m, how = G.attractivity(flip)
        assert m == 0 and "exact" in how
        rot = q([[0, -1], [1, 0]]) * flint.fmpq(9, 10)  # a rotation: rho = 9/10, not symmetric
        m, how = G.attractivity(rot)
        assert m > 0 and abs(float((1 - m).mid()) - 0.81) < 1e-12
        nonnormal = q([[Fraction(1, 2), 10], [0, Fraction(1, 2)]])  # ||M|| > 1 but rho = 1/2: powers decide
        m, how = G.attractivity(nonnormal)
        assert m > 0 and "M^" in how and "M^1|" not in how


def test_errors_the_transient_annihilates_do_not_count_against_gas():
    # Example 4's relation on phi_k = 1, N_w = 1, mu_k = 1: the first (single-term) window gives x_1 = theta, so
    # the steady map -1 never acts on a nonzero error -- GAS holds (a steady-only test would call it refuted)
    from theorems.thesis.ch8 import ex4

    with ArbBackend(prec=128).scope():
        m = ex4.R_GAS.fn(None, {"phis": [[[1]]], "T0": 0, "Nw": 1, "c": 1})
        assert m.margin > 0 and "annihilates" in m.quantities["decided by"]
        m = ex4.R_GAS.fn(None, ex4.WITNESS)  # phi_0 = 1/2: the flip is reached
        assert m.margin == 0


def test_a_barely_exciting_block_contracts_but_only_just():
    # two rank-one costs 1e-6 apart: weakly ultimately positive with lambda_min of the block sum ~ 1e-12
    eps = Fraction(1, 10**6)
    inputs = {"As": [GS.rank_one([1, 0]), GS.rank_one([1, eps])], "cs": [1, 1], "L": 2}
    with ArbBackend(prec=128).scope():
        pr = G.quadratic(inputs)
        q2 = G.norm_sq(pr.block_products()[0], exact=False)
        assert 0 < float((1 - q2).mid()) < 1e-10
        assert G.H_WUP.fn(None, inputs).margin > 0


# -- the findings' numbers ---------------------------------------------------------------------------------------------
def test_example_4_bound_is_n_w_plus_one_beta_and_its_steps_flip_the_error():
    # phi_k = 1, N_w = 1: lambda_max(phi^2 + phi^2) = 2 = (N_w + 1) beta > N_w beta; mu = 1/(N_w beta) = 1
    phis, ys = np.array([[[0.5]]] + [[[1.0]]] * 9), np.array([[1.5]] + [[3.0]] * 9)
    traj = E.run(E.SGD(np.zeros(1), mu=1.0, window=1), phis, ys)
    e = traj.theta[:, 0] - 3.0
    assert np.allclose(np.abs(e[2:]), 3 / 16 * 3.0) and np.all(np.sign(e[3:]) == -np.sign(e[2:-1]))


def test_theorem_14_decaying_weight_keeps_69_percent_of_the_error():
    from theorems.thesis.ch8.gas import theorem14 as T14

    with ArbBackend(prec=128).scope():
        m = T14.R_LIT.fn(None, T14.DECAY)
    assert m.test == "==0" and abs(float(m.margin.mid()) - 0.688537537) < 1e-8 and float(m.margin.rad()) < 1e-30
    x, e = 1.0, 1.0  # the float recursion agrees: e_{k+1} = (1 - 4^-(k+1)) e_k
    for k in range(200):
        e *= 1 - 0.25 ** (k + 1)
    assert abs(e - 0.688537537) < 1e-8 and x == 1.0


def test_lemma_13s_identity_holds_for_lambda_min_not_lambda_max():
    from theorems.thesis.ch8 import lemmas as L

    with ArbBackend(prec=128).scope():
        assert L.R_EIG.fn(None, L.DIAG).margin == 1  # mu A x = x for x = e_1, (1 - ||I - A||) x = 0
        assert L.R_EIG_C.fn(None, L.DIAG).margin == 0


# -- ltf simulate: the chapter-8 examples ------------------------------------------------------------------------------
def test_the_chapter_8_scenarios_are_separate_from_the_arx_ones():
    assert list(SGD_SCENARIOS) == ["ch8-example2", "ch8-example3", "ch8-example4"]
    assert not set(SGD_SCENARIOS) & set(SCENARIOS)
    assert scenario("ch8-example4") is SGD_SCENARIOS["ch8-example4"]
    for sc in SGD_SCENARIOS.values():
        printed = [c for c in sc.configs if not c.variant]
        assert len(printed) == 1 and printed[0].key == "printed"  # the thesis's numbers, once; the rest labelled


@pytest.mark.parametrize("name", list(SGD_SCENARIOS))
def test_cli_runs_each_chapter_8_example_and_plots(name, capsys, tmp_path):
    path = tmp_path / "f.png"
    assert cli.main(["simulate", name, "--plot", str(path)]) == 0
    out = capsys.readouterr().out
    assert "(8.14)" in out and "Propositions 8, 10" in out and "figure written" in out
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    for key in SGD_SCENARIOS[name].estimators():
        assert key in out


def test_the_printed_examples_behave_as_the_claims_decide():
    ex2 = simulate.run_sgd_scenario("ch8-example2", seed=3)
    printed, half = ex2.runs
    assert np.allclose(printed.errors, printed.errors[0]) and printed.errors[0] > 0  # the N(A) part never decays
    assert half.errors[-1] <= 1e-12 * half.errors[0]
    ex3 = simulate.run_sgd_scenario("ch8-example3", seed=4)
    assert ex3.runs[0].errors[3] == 0 and ex3.runs[0].ratio.max() > 30  # x_3 = theta with mu_k lambda_max = k
    ex4 = simulate.run_sgd_scenario("ch8-example4", seed=5)
    e = ex4.runs[0].errors
    assert np.allclose(e[2:], 3 / 16 * e[0]) and ex4.runs[0].ratio.max() == pytest.approx(2.0)
    for r in (*ex2.runs[1:], *ex4.runs[1:]):  # the variants converge, within the bound of Propositions 8 and 10
        assert r.errors[-1] <= 1e-12 * r.errors[0]
    data = ex4.data
    for r in ex4.runs[1:]:
        ends = (np.arange(r.prop8.shape[0]) + 1) * ex4.scenario.block
        # the float64 trajectory follows the exact bound down to its own rounding: per step a few units of
        # roundoff of the iterate's size (||theta|| + ||x_0||), accumulated over the horizon
        floor = 8 * 2.0**-53 * ends * (np.linalg.norm(data.theta_true[0]) + np.linalg.norm(data.x0))
        assert np.all(r.errors[ends] <= r.prop8 * (1 + 1e-12) + floor)


@pytest.mark.parametrize(
    "argv, expect",
    [
        (["simulate", "ch8-example4", "--estimators", "printed,nope"], ["'nope'", "corrected"]),
        (["simulate", "ch8-example2", "--no-noise"], ["no noise"]),
        (["simulate", "ch8-example3", "--horizon", "0"], ["--horizon"]),
        (["simulate", "example9"], ["ch8-example2", "example1"]),
    ],
)
def test_bad_chapter_8_usage_exits_2_naming_the_choices(argv, expect, capsys):
    assert cli.main(argv) == 2
    err = capsys.readouterr().err
    assert all(x in err for x in expect), err


def test_list_includes_the_chapter_8_examples(capsys):
    assert cli.main(["simulate", "--list"]) == 0
    out = capsys.readouterr().out
    assert all(name in out for name in SGD_SCENARIOS)

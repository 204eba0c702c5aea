"""ARX regressors (1.2)/(2.9), switched transfer functions, noise models and the thesis's scenarios."""

from __future__ import annotations

import doctest

import numpy as np
import pytest

import estimators as E
import estimators.scenarios
import estimators.systems
from estimators.errors import InputError, ParameterRangeError, ShapeError
from estimators.scenarios import SCENARIOS, scenario
from estimators.systems import (
    NOISE_MODELS,
    ARXStructure,
    TransferFunction,
    arx_regressors,
    mimo_regressor,
    simulate,
    simulate_switched,
    switched_parameters,
    unvec,
    vec,
)

EPS = np.finfo(float).eps


def regression_residual(phis, ys, theta_true):
    """``y_k - phi_k theta_k`` and the rounding scale ``eps * sum_i |phi_k,i theta_k,i|`` per sample."""
    terms = phis * theta_true[: phis.shape[0], None, :]
    return ys - terms.sum(-1), 8 * EPS * (np.abs(terms).sum(-1) + np.abs(ys))


def state_space_output(G: TransferFunction, u: np.ndarray) -> np.ndarray:
    """Output of G(q) from rest by an observable canonical realisation: independent of the ARX code."""
    s = G.structure
    a = np.array(G.den[1:])
    b = np.zeros(s.na)
    b[s.delay - 1 : s.delay - 1 + s.nb] = G.num  # coefficients of q^(na-1), ..., q^0
    A = np.zeros((s.na, s.na))
    A[:, 0] = -a
    A[:-1, 1:] = np.eye(s.na - 1)
    x = np.zeros(s.na)
    y = np.empty(u.size)
    for k, uk in enumerate(u):
        y[k] = x[0]
        x = A @ x + b * uk
    return y


# -- the regressor and the transfer function -----------------------------------------------------
def test_regressor_is_1_2_with_zero_initial_conditions():
    y = np.array([1.0, 2.0, 3.0, 4.0])
    u = np.array([10.0, 20.0, 30.0, 40.0])
    phis = arx_regressors(y, u, na=2, nb=2, delay=1)
    assert phis.shape == (4, 1, 4)
    assert phis[0, 0].tolist() == [0, 0, 0, 0]
    assert phis[1, 0].tolist() == [-1, 0, 10, 0]
    assert phis[3, 0].tolist() == [-3, -2, 30, 20]
    # (1.2) literally: phi_k = [-y_{k-1} ... -y_{k-n}  u_k ... u_{k-m}]
    assert arx_regressors(y, u, na=2, nb=2, delay=0)[3, 0].tolist() == [-3, -2, 40, 30]


@pytest.mark.parametrize(
    "num, den",
    [([1.0, 0.2], [1.0, -0.6, 0.08]), ([1.0, -1 / 12], [1.0, -1 / 12, -1 / 12]), ([0.5], [2.0, -1.0, 0.3, 0.1])],
)
def test_simulation_is_the_transfer_function_and_y_equals_phi_theta(num, den):
    rng = np.random.default_rng(1)
    G = TransferFunction(num, den)
    u = rng.standard_normal(300)
    sim = simulate_switched([G], [], u)
    np.testing.assert_allclose(sim.ys[:, 0], state_space_output(G, u), rtol=1e-12, atol=1e-12)
    res, tol = regression_residual(sim.phis, sim.ys, sim.theta_true)
    assert np.all(np.abs(res) <= tol)


def test_first_outputs_of_3_51_by_hand():
    # y_k = 0.6 y_{k-1} - 0.08 y_{k-2} + u_{k-1} + 0.2 u_{k-2}
    sim = simulate_switched([TransferFunction([1.0, 0.2], [1.0, -0.6, 0.08])], [], np.array([1.0, 0.0, 0.0, 0.0]))
    assert np.allclose(sim.ys[:, 0], [0.0, 1.0, 0.6 + 0.2, 0.6 * 0.8 - 0.08])


def test_switching_happens_at_the_given_steps_and_regression_holds_across_it():
    G1, G2, G3 = (TransferFunction([1.0, c], [1.0, -0.5, c]) for c in (0.1, 0.2, 0.3))
    u = np.random.default_rng(2).standard_normal(60)
    sim = simulate_switched([G1, G2, G3], [20, 45], u)
    assert sim.changes == (20, 45)
    assert np.all(sim.theta_true[:20] == G1.theta) and np.all(sim.theta_true[20:45] == G2.theta)
    assert np.all(sim.theta_true[45:] == G3.theta) and sim.theta_true.shape == (61, 4)
    res, tol = regression_residual(sim.phis, sim.ys, sim.theta_true)
    assert np.all(np.abs(res) <= tol)
    # before the first switch the output is G1's alone
    np.testing.assert_allclose(sim.ys[:20, 0], state_space_output(G1, u)[:20], rtol=1e-12, atol=1e-12)


def test_switched_parameters_and_common_structure():
    T = switched_parameters([[1.0], [2.0]], [3], 5)
    assert T[:, 0].tolist() == [1, 1, 1, 2, 2]
    assert switched_parameters([[1.0], [2.0]], [9], 5)[:, 0].tolist() == [1] * 5
    with pytest.raises(InputError):
        switched_parameters([[1.0], [2.0], [3.0]], [3, 3], 5)
    # systems of different orders share one padded structure
    G1, G2 = TransferFunction([1.0], [1.0, -0.5]), TransferFunction([1.0, 0.3], [1.0, 0.1, 0.2])
    sim = simulate_switched([G1, G2], [10], np.ones(20))
    assert sim.structure == ARXStructure(na=2, nb=2, delay=1)
    assert sim.theta_true[0].tolist() == [-0.5, 0.0, 1.0, 0.0]
    res, tol = regression_residual(sim.phis, sim.ys, sim.theta_true)
    assert np.all(np.abs(res) <= tol)


# -- MIMO ----------------------------------------------------------------------------------------
@pytest.mark.parametrize("p, q", [(1, 3), (2, 5), (3, 2)])
def test_mimo_regression_identity_with_row_stacking_vec(p, q):
    rng = np.random.default_rng(p * 10 + q)
    Theta, x = rng.standard_normal((p, q)), rng.standard_normal(q)
    phi = mimo_regressor(x, p)
    assert phi.shape == (p, p * q)
    np.testing.assert_allclose(phi @ vec(Theta), Theta @ x, rtol=1e-14, atol=1e-14)
    np.testing.assert_array_equal(phi, np.kron(np.eye(p), x[None, :]))
    np.testing.assert_array_equal(unvec(vec(Theta), p), Theta)
    if p > 1 and q > 1:  # with the column-stacking vec the identity needs x^T kron I_p instead
        col = Theta.reshape(-1, order="F")
        assert not np.allclose(phi @ col, Theta @ x)
        np.testing.assert_allclose(np.kron(x[None, :], np.eye(p)) @ col, Theta @ x, rtol=1e-14)


def test_mimo_arx_simulation_and_estimation():
    rng = np.random.default_rng(3)
    s = ARXStructure(na=1, nb=2, delay=1, p=2, m=2)
    A1 = np.array([[-0.5, 0.1], [0.0, 0.3]])
    B = [np.array([[1.0, 0.0], [0.5, 1.0]]), np.array([[0.2, -0.1], [0.0, 0.4]])]
    theta = s.theta([A1], B)
    assert s.n == 2 * (1 * 2 + 2 * 2) == theta.size
    A_back, B_back = s.coefficients(theta)
    assert np.array_equal(A_back[0], A1) and all(np.array_equal(b, c) for b, c in zip(B_back, B))
    K = 400
    u = rng.standard_normal((K, 2))
    phis, ys, _ = simulate(s, np.tile(theta, (K, 1)), u)
    assert phis.shape == (K, 2, 12) and ys.shape == (K, 2)
    res, tol = regression_residual(phis, ys, np.tile(theta, (K + 1, 1)))
    assert np.all(np.abs(res) <= tol)
    # an independent check of the difference equation at one step
    k = 17
    expect = -A1 @ ys[k - 1] + B[0] @ u[k - 1] + B[1] @ u[k - 2]
    np.testing.assert_allclose(ys[k], expect, rtol=1e-13)
    # p = 2 RLS on exact MIMO regression data: theta_K - theta = P_K P_0^{-1} (theta_0 - theta) (proof of Theorem 1)
    traj = E.run(E.RLS(np.zeros(12), 100 * np.eye(12)), phis, ys)
    np.testing.assert_allclose(traj.theta[-1] - theta, traj.P[-1] @ (-theta) / 100, atol=1e-12)


# -- noise models --------------------------------------------------------------------------------
def test_noise_models_as_documented():
    rng = np.random.default_rng(4)
    G = TransferFunction([1.0, 0.2], [1.0, -0.6, 0.08])
    a1, a2 = G.den[1:]
    u, nu = rng.standard_normal(500), 0.1 * rng.standard_normal(500)
    eq = simulate_switched([G], [], u, noise=nu, noise_model="equation")
    res, tol = regression_residual(eq.phis, eq.ys, eq.theta_true)
    assert np.all(np.abs(res[:, 0] - nu) <= tol[:, 0] + 8 * EPS)  # (2.9): y = phi theta + nu
    an = simulate_switched([G], [], u, noise=nu, noise_model="analysis")
    res, tol = regression_residual(an.phis, an.ys, an.theta_true)
    assert np.all(np.abs(res[:, 0] - nu) <= tol[:, 0] + 8 * EPS)  # (2.10): noiseless regressor
    clean = simulate_switched([G], [], u)
    np.testing.assert_array_equal(an.phis, clean.phis)
    se = simulate_switched([G], [], u, noise=nu, noise_model="sensor")
    np.testing.assert_array_equal(se.ys[:, 0], clean.ys[:, 0] + nu)
    np.testing.assert_array_equal(se.phis[1:, 0, 0], -se.ys[:-1, 0])  # regressor from measured outputs
    # so the equation error is coloured: nu_k + a_1 nu_{k-1} + a_2 nu_{k-2}
    res, tol = regression_residual(se.phis, se.ys, se.theta_true)
    coloured = nu + a1 * np.r_[0.0, nu[:-1]] + a2 * np.r_[0.0, 0.0, nu[:-2]]
    assert np.allclose(res[:, 0], coloured, atol=1e-13)
    with pytest.raises(InputError) as info:
        simulate_switched([G], [], u, noise=nu, noise_model="output")
    assert info.value.argument == "noise_model" and "sensor" in str(info.value)
    assert set(NOISE_MODELS) == {"sensor", "equation", "analysis"}


# -- the scenarios -------------------------------------------------------------------------------
SHORT = {"example1": 400, "example2": 300, "example3": 400, "sec4.7": 200, "sec4.7-noisy": 200, "sec6.6": 1300}
DOCUMENTED = {
    "example1": ((), ("rls", "mrls-3.45", "mrls-3.46", "mrls-3.46@sigma0"), 0.01),
    "example2": ((50_001,), ("rls", "efra", "efra@nu", "mrls"), 0.0),
    "example3": ((), ("rls", "efra", "efra@nu", "mrls", "mrls@sigma0"), 0.01),
    "sec4.7": ((100,), ("vrf", "crf"), 0.0),
    "sec4.7-noisy": ((100,), ("vrf", "crf"), np.sqrt(0.05)),
    "sec6.6": ((200, 1201), ("crf", "vdf", "vrdf"), 0.025),
}


def test_the_six_scenarios_are_named():
    assert list(SCENARIOS) == list(DOCUMENTED)


@pytest.mark.parametrize("name", list(DOCUMENTED))
def test_every_scenario_generates_with_documented_shapes(name):
    sc = scenario(name)
    K = SHORT[name]
    d = sc.generate(seed=0, horizon=K)
    n = 4
    assert d.phis.shape == (K, 1, n) and d.ys.shape == (K, 1) and d.theta_true.shape == (K + 1, n)
    assert d.u.shape == (K,) and d.k.shape == (K,) and d.y_clean.shape == (K, 1) and d.noise.shape == (K, 1)
    assert d.k[0] == sc.first_k and d.horizon == K
    assert sc.theta0.shape == (n,) and sc.P0.shape == (n, n)
    switch_k, keys, std = DOCUMENTED[name]
    assert tuple(sc.estimators()) == keys
    assert np.isclose(sc.noise_std, std)
    assert d.meta["changes_k"] == tuple(k for k in switch_k if k < sc.first_k + K + 1)
    assert d.changes == tuple(k - sc.first_k for k in d.meta["changes_k"])
    for c in d.changes:
        assert not np.array_equal(d.theta_true[c], d.theta_true[c - 1])
    assert np.all(np.diff(d.theta_true, axis=0)[[i for i in range(K) if i + 1 not in d.changes]] == 0)
    assert {"choices", "notes", "seed", "horizon", "noise_model", "noise_std"} <= set(d.meta)
    assert d.meta["choices"]["horizon"] and sc.describe().startswith(name)
    # without noise the regressor reproduces the output exactly: y_k = phi_k theta_k
    clean = sc.generate(seed=0, horizon=K, noise=False)
    res, tol = regression_residual(clean.phis, clean.ys, clean.theta_true)
    assert np.all(np.abs(res) <= tol)
    np.testing.assert_array_equal(clean.u, d.u)
    if std > 0:
        np.testing.assert_allclose(d.ys - d.y_clean, d.noise)
        assert 0.8 * std < d.noise.std() < 1.2 * std


def test_default_horizons_and_switch_positions():
    d = scenario("example2").generate(seed=0)
    assert d.horizon == 100_000 and d.changes == (50_000,)
    assert d.k[50_000] == 50_001  # first sample with k > 50000, as in (3.47)
    np.testing.assert_array_equal(d.theta_true[50_000], [0.4, -0.05, 2.0, 0.5])
    np.testing.assert_array_equal(d.theta_true[49_999], [-0.6, 0.08, 1.0, 0.2])
    s66 = scenario("sec6.6").generate(seed=0)
    assert s66.changes == (200, 1201)
    assert [e[:2] for e in s66.meta["events"]] == [(100, 100), (1001, 1001)]  # (6.34): PE lost, then back
    assert [e[:2] for e in scenario("example3").generate(seed=0).meta["events"]] == [(5000, 5001)]
    assert scenario("sec4.7").generate(seed=0).changes == (100,)


def test_inputs_follow_the_printed_formulas():
    d = scenario("example3").generate(seed=5, horizon=6000)
    i = int(np.flatnonzero(d.k == 5001)[0])
    assert np.isclose(d.u[i], np.sin(500.1)) and np.isclose(d.u[i - 1], d.u[i - 1]) and d.k[i - 1] == 5000
    assert abs(d.u[:i].std() - 1.0) < 0.05  # N(0, 1) up to k = 5000
    e = scenario("example2").generate(seed=0, horizon=200)
    assert np.isclose(e.u[0], 1 + np.sin(2 * np.pi / 10) + np.sin(2 * np.pi / 20) + np.sin(2 * np.pi / 100))
    s = scenario("sec6.6").generate(seed=0, horizon=1100)
    assert np.isclose(s.u[100], np.sin(1.0)) and np.isclose(s.u[1000], np.sin(10.0))
    assert np.isclose(s.u[99], np.sin(0.99) + np.sin(9.9) + np.sin(99.0) + np.sin(990.0))
    assert np.isclose(s.u[1001], np.sin(10.01) + np.sin(100.1) + np.sin(1001.0) + np.sin(10010.0))


def test_seeds_reproduce_and_horizons_give_prefixes():
    sc = scenario("example3")
    a, b = sc.generate(seed=7, horizon=500), sc.generate(seed=7, horizon=500)
    np.testing.assert_array_equal(a.ys, b.ys)
    np.testing.assert_array_equal(a.phis, b.phis)
    c = sc.generate(seed=8, horizon=500)
    assert not np.array_equal(a.u, c.u) and not np.array_equal(a.noise, c.noise)
    long = sc.generate(seed=7, horizon=900)
    np.testing.assert_array_equal(long.ys[:500], a.ys)
    np.testing.assert_array_equal(long.theta_true[:501], a.theta_true)
    other = sc.generate(seed=7, horizon=500, noise=0.05)  # another reading of the noise level
    np.testing.assert_allclose(other.noise, a.noise * 5)


def test_thesis_configurations_as_printed():
    cfg = scenario("example2").estimators()
    assert cfg["rls"].params == {"lam": 0.999}
    assert cfg["efra"].params == {
        "alpha": 0.375,
        "gamma": 0.001,
        "beta": 1.2525,
        "delta": 0.05,
        "check_feasible": False,
    }
    assert cfg["mrls"].params == {
        "alpha": 0.991, "gamma": 1.001, "beta": 0.001, "delta": 0.00001, "eps": 0.999, "eta": 1.0,
    }  # fmt: skip
    ex1 = scenario("example1").estimators()
    assert ex1["mrls-3.45"].params["alpha"] == 0.99998 and ex1["mrls-3.45"].params["delta"] == 1e-7
    assert ex1["mrls-3.46"].params["alpha"] == 0.999998 and ex1["mrls-3.46"].params["delta"] == 1.0
    assert scenario("example3").estimators()["mrls"].params["delta"] == 1.0
    for name in ("example1", "example2", "example3"):
        sc = scenario(name)
        assert np.array_equal(sc.P0, 100 * np.eye(4)) and np.array_equal(sc.theta0, np.zeros(4))
    v = scenario("sec4.7").estimators()["vrf"](np.zeros(4), np.eye(4))
    assert isinstance(v, E.VRF) and v.beta == E.forgetting.SaturatedResidual(eta=1.0, gamma=1.0)
    vn = scenario("sec4.7-noisy").estimators()["vrf"](np.zeros(4), np.eye(4))
    assert vn.beta == E.forgetting.WindowedResidual(eta=1.0, gamma=5.0, tau=10)
    c = scenario("sec6.6").estimators()["crf"](np.zeros(4), np.eye(4))
    assert isinstance(c, E.CRF) and float(c.lam) == 0.99


def test_configurations_resolve_their_classes_lazily():
    for sc in SCENARIOS.values():
        for cfg in sc.estimators().values():
            why = cfg.available()
            if why is None:
                est = cfg(sc.theta0, cfg.initial_P(sc.P0))
                assert est.n == 4 and np.array_equal(est.theta, sc.theta0)
            else:
                assert "not available" in why
                with pytest.raises(estimators.scenarios.EstimatorUnavailable):
                    cfg(sc.theta0, sc.P0)


OPTED_OUT = {
    ("example1", "mrls-3.46"),
    ("example1", "mrls-3.46@sigma0"),  # alpha > alpha_bar whatever P_0
    ("example2", "efra"),
    ("example3", "efra"),
    ("example3", "mrls"),
    ("example3", "mrls@sigma0"),
}
VARIANTS = {
    ("example1", "mrls-3.46@sigma0"),
    ("example2", "efra@nu"),
    ("example3", "efra@nu"),
    ("example3", "mrls@sigma0"),
}


def _efra_mrls_configs():
    cfgs = {(sc.name, c.key): (sc, c) for sc in SCENARIOS.values() for c in sc.estimators().values()}
    return {k: v for k, v in cfgs.items() if v[1].cls in ("EFRA", "MRLS")}


def test_efra_and_mrls_opt_out_exactly_where_the_thesis_breaks_the_hypotheses():
    cfgs = _efra_mrls_configs()
    assert len(cfgs) == 10
    assert {k for k, (_, c) in cfgs.items() if c.params.get("check_feasible", True) is False} == OPTED_OUT
    assert {k for k, (_, c) in cfgs.items() if c.P0_bound is not None} == VARIANTS
    if any(c.available() for _, c in cfgs.values()):
        pytest.skip("EFRA/MRLS not on this branch yet")
    for key, (sc, c) in cfgs.items():
        P0 = c.initial_P(sc.P0)
        violated = c.violated(P0)
        assert bool(violated) == (key in OPTED_OUT), f"{key}: {violated}"
        est = c(sc.theta0, P0)  # the feasible ones pass the check, the others opt out
        assert type(est).__name__ == c.cls
        assert c.covariance_bounds()


def test_printed_P0_breaks_efra_and_mrls_at_the_first_step_and_the_variants_run():
    """The scenarios' notes: with P_0 = 100 I, (3.10)/(3.18) give an indefinite P_1 for (3.49), (3.46), (3.54)."""
    cfgs = _efra_mrls_configs()
    if any(c.available() for _, c in cfgs.values()):
        pytest.skip("EFRA/MRLS not on this branch yet")
    for (name, key), (sc, c) in cfgs.items():
        d = sc.generate(seed=0, horizon=300)
        P0 = c.initial_P(sc.P0)
        traj = E.run(c(sc.theta0, P0), d.phis, d.ys, on_divergence="flag")
        breaks = key in {"efra", "mrls-3.46"} or (name, key) == ("example3", "mrls")
        assert (traj.diverged_at == 0) == breaks, (name, key, traj.diverged_at)
        if (name, key) in VARIANTS:
            bounds = [v for _, v in c.covariance_bounds()]
            assert np.allclose(np.linalg.eigvalsh(P0), max(bounds))
            ev = traj.eigvals_P()
            assert ev.min() >= min(bounds) * (1 - 1e-9) and ev.max() <= max(bounds) * (1 + 1e-9)  # (i), (3.19)


def test_coefficients_of_4_27_and_6_33_are_the_zoh_discretisation_of_the_mass_spring_damper():
    """Checks the note in the scenarios: ZOH (T = 1) of 1/(s^2 + (b/m) s + k/m), m = 5, to 4 digits."""

    def expm(M):
        A, E_, T = M / 2**10, np.eye(len(M)), np.eye(len(M))
        for i in range(1, 25):
            T = T @ A / i
            E_ = E_ + T
        for _ in range(10):
            E_ = E_ @ E_
        return E_

    systems = estimators.scenarios._sec66().systems
    for G, (k, b) in zip(systems, [(1.0, 1.0), (10.0, 0.01), (0.1, 10.0)]):
        m = 5.0
        M = np.zeros((3, 3))
        M[:2, :2] = [[0, 1], [-k / m, -b / m]]
        M[1, 2] = 1.0  # input u = force / m
        Ed = expm(M)
        Ad, Bd = Ed[:2, :2], Ed[:2, 2:]
        den = np.poly(Ad)
        num = np.poly(Ad - Bd @ np.array([[1.0, 0.0]])) - den
        np.testing.assert_allclose(G.den, den, atol=6e-4)  # 1.64 is printed with 3 digits
        np.testing.assert_allclose(G.num, num[1:], atol=1e-4)


# -- bad input -----------------------------------------------------------------------------------
def test_bad_input_gives_clear_errors():
    with pytest.raises(InputError) as info:
        scenario("example4")
    assert all(name in str(info.value) for name in SCENARIOS)
    with pytest.raises(ParameterRangeError):
        scenario("sec4.7").generate(horizon=0)
    with pytest.raises(ParameterRangeError):
        scenario("sec4.7").generate(seed=-1)
    with pytest.raises(ParameterRangeError):
        scenario("sec4.7").generate(noise=-0.1)
    with pytest.raises(InputError):
        TransferFunction([1.0, 0.0, 0.0], [1.0, 0.5])  # improper
    with pytest.raises(ShapeError):
        arx_regressors(np.ones(5), np.ones(4), 2, 2)
    with pytest.raises(ShapeError):
        simulate(ARXStructure(2, 2), np.zeros((5, 3)), np.ones(5))


def test_the_documented_example_runs_and_prints_what_it_says(capsys):
    from pathlib import Path

    doc = (Path(__file__).resolve().parents[1] / "docs" / "estimators.md").read_text()
    block = doc.split("```python\n", 1)[1].split("```", 1)[0]
    assert len(block.strip().splitlines()) <= 10
    exec(compile(block, "docs/estimators.md", "exec"), {})  # our own docs, not user input
    assert capsys.readouterr().out.strip().endswith("[16, 15]")


def test_docstring_examples():
    for mod in (estimators.systems, estimators.scenarios):
        failures, _ = doctest.testmod(mod)
        assert failures == 0

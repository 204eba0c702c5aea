"""EFRA, section 3.4: the recursion (3.9)-(3.10), its bounds (3.6)-(3.7) and statement i)."""

from __future__ import annotations

import mpmath as mp
import numpy as np
import pytest
from hypothesis import assume, given, target
from hypothesis import strategies as st
from references import EPS, near_edges, spd_between

import estimators as E
from estimators.efra import bounds, feasibility
from estimators.errors import (
    InfeasibleParametersError,
    NonFiniteError,
    NotPositiveDefiniteError,
    ShapeError,
)
from oracles import strategies as S


def coefficients(params):
    """(alpha, gamma, beta, delta) as the keyword arguments of the constructor."""
    return dict(zip(("alpha", "gamma", "beta", "delta"), params))


FEASIBLE = {"alpha": 0.5, "gamma": 0.1, "beta": 0.2, "delta": 0.1}  # sigma = 0.4495, nu = 2


def printed_bounds_mp(alpha, gamma, beta, delta, dps=60):
    """(3.6), (3.7) exactly as printed, at ``dps`` digits."""
    with mp.workdps(dps):
        a, g, b, d = (mp.mpf(v) for v in (alpha, gamma, beta, delta))
        s = (a - g) / (2 * d) * (mp.sqrt(1 + 4 * b * d / (a - g) ** 2) - 1)
        nu = g / (2 * d) * (1 + mp.sqrt(1 + 4 * b * d / g**2))
        return s, nu


def efra_step(theta, P, phi, y, alpha, gamma, beta, delta, form="outer"):
    """(3.9)-(3.10) written out plainly for one row phi (n,)."""
    n = len(theta)
    s = 1.0 + phi @ P @ phi
    Pphi = P @ phi
    theta_new = theta + alpha / s * Pphi * (y - phi @ theta)
    corr = np.outer(Pphi, Pphi) if form == "outer" else (phi @ phi) * (P @ P)
    P_new = (1 + gamma) * P - alpha / s * corr + beta * np.eye(n) - delta * P @ P
    return theta_new, P_new


@pytest.mark.parametrize(
    "params",
    [
        (0.5, 0.25, 0.01, 1.0),
        (0.375, 0.001, 1.2525, 0.05),  # (3.49)
        (0.9, 1e-6, 1e-13, 1e-3),  # 4 beta delta tiny against (alpha - gamma)^2
        (0.999, 0.998, 1e-9, 1e5),
    ],
)
def test_bounds_agree_with_3_6_and_3_7_as_printed(params):
    sigma, nu = bounds(*params)
    s_mp, nu_mp = printed_bounds_mp(*params)
    assert abs(sigma - s_mp) <= 8 * EPS * abs(s_mp)
    assert abs(nu - nu_mp) <= 8 * EPS * abs(nu_mp)


def test_printed_3_6_loses_all_digits_in_float_the_conjugate_form_does_not():
    alpha, gamma, beta, delta = 0.9, 1e-6, 1e-17, 1e-3  # 4 beta delta / (alpha - gamma)^2 ~ 5e-20
    a = alpha - gamma
    printed_float = a / (2 * delta) * (np.sqrt(1 + 4 * beta * delta / a**2) - 1)
    s_mp, _ = printed_bounds_mp(alpha, gamma, beta, delta)
    assert printed_float == 0.0
    assert abs(bounds(alpha, gamma, beta, delta)[0] - s_mp) <= 8 * EPS * s_mp


def test_feasibility_names_every_violated_hypothesis():
    assert feasibility(**FEASIBLE, P0=np.eye(2)) == []
    cases = {
        "alpha in (0, 1)": dict(FEASIBLE, alpha=1.0),
        "gamma in (0, alpha)": dict(FEASIBLE, gamma=0.5),
        "beta > 0": dict(FEASIBLE, beta=0.0),
        "delta > 0": dict(FEASIBLE, delta=-0.1),
        "(3.5)": dict(FEASIBLE, beta=2.0),
    }
    for hyp, kw in cases.items():
        assert any(v.startswith(hyp) for v in feasibility(**kw)), (hyp, feasibility(**kw))
    assert [v[:5] for v in feasibility(**FEASIBLE, P0=0.1 * np.eye(2))] == ["(3.8)"]
    assert [v[:5] for v in feasibility(**FEASIBLE, P0=np.diag([1.0, 3.0]))] == ["(3.8)"]
    # P0 on the bounds is feasible (<= in (3.8))
    sigma, nu = bounds(**FEASIBLE)
    assert feasibility(**FEASIBLE, P0=np.diag([sigma, nu])) == []
    # the thesis's Example 2: (3.5) holds (0.390376 < 0.390625) but P0 = 100 breaks (3.8)
    v = feasibility(0.375, 0.001, 1.2525, 0.05, P0=[[100.0]])
    assert len(v) == 1 and v[0].startswith("(3.8)")


@given(st.floats(0.01, 0.99), st.floats(0.001, 0.999), st.integers(-40, 40))
def test_3_5_is_decided_exactly_at_its_boundary(alpha, frac, ulps):
    # beta on the boundary of (3.5) up to a few ulps, with delta = 1: compare with 80-digit arithmetic.
    gamma = alpha * frac
    cmax = (1 - alpha) ** 2 - (alpha - gamma) ** 2
    assume(cmax > 0)
    beta = cmax / 4
    beta = float(np.nextafter(beta, np.inf if ulps > 0 else -np.inf)) if ulps else beta
    for _ in range(abs(ulps) - 1):
        beta = float(np.nextafter(beta, np.inf if ulps > 0 else -np.inf))
    with mp.workdps(80):
        a, g, b = mp.mpf(alpha), mp.mpf(gamma), mp.mpf(beta)
        holds = (a - g) ** 2 + 4 * b < (1 - a) ** 2
    flagged = any(v.startswith("(3.5)") for v in feasibility(alpha, gamma, beta, 1.0))
    assert flagged == (not holds)


@pytest.mark.parametrize(
    "kw, argument, hypothesis",
    [
        (dict(FEASIBLE, alpha=1.2), "alpha", "alpha in (0, 1)"),
        (dict(FEASIBLE, gamma=0.0), "gamma", "gamma in (0, alpha)"),
        (dict(FEASIBLE, beta=-1.0), "beta", "beta > 0"),
        (dict(FEASIBLE, beta=2.0), "beta*delta", "(3.5)"),
        (dict(FEASIBLE, P0=100 * np.eye(2)), "P0", "(3.8)"),
    ],
)
def test_infeasible_parameters_raise_unless_opted_out(kw, argument, hypothesis):
    kw = dict(kw)
    P0 = kw.pop("P0", np.eye(2))
    with pytest.raises(InfeasibleParametersError) as info:
        E.EFRA(np.zeros(2), P0, **kw)
    assert info.value.argument == argument and info.value.hypothesis.startswith(hypothesis)
    assert isinstance(info.value, ValueError)
    est = E.EFRA(np.zeros(2), P0, **kw, check_feasible=False)
    assert est.k == 0


@pytest.mark.parametrize(
    "kw, error, argument",
    [
        (dict(FEASIBLE, alpha=np.nan), NonFiniteError, "alpha"),
        (dict(FEASIBLE, delta=[0.1, 0.2]), ShapeError, "delta"),
        (dict(FEASIBLE, P0=-np.eye(2)), NotPositiveDefiniteError, "P0"),
        (dict(FEASIBLE, P0=np.full((2, 2), np.inf)), NonFiniteError, "P0"),
    ],
)
def test_the_opt_out_still_rejects_meaningless_input(kw, error, argument):
    kw = dict(kw)
    P0 = kw.pop("P0", np.eye(2))
    with pytest.raises(error) as info:
        E.EFRA(np.zeros(2), P0, **kw, check_feasible=False)
    assert info.value.argument == argument


def test_efra_is_single_output_and_keeps_state_on_bad_input():
    est = E.EFRA(np.zeros(2), np.eye(2), **FEASIBLE)
    for phi, y, error in [([[1.0, 0.0], [0.0, 1.0]], [1.0, 1.0], ShapeError), ([np.nan, 1.0], 1.0, NonFiniteError)]:
        with pytest.raises(error) as info:
            est.update(phi, y)
        assert info.value.argument == "phi"
    assert est.k == 0 and np.array_equal(est.P, np.eye(2)) and np.array_equal(est.theta, np.zeros(2))


@pytest.mark.parametrize("form", ["outer", "printed"])
def test_recursion_is_3_9_3_10(form):
    rng = np.random.default_rng(1)
    n, K = 3, 30
    params = (0.6, 0.05, 0.3, 0.02)
    sigma, nu = bounds(*params)
    est = E.EFRA(np.zeros(n), 0.5 * (sigma + nu) * np.eye(n), **coefficients(params), form=form, check_feasible=False)
    theta, P = est.theta.copy(), est.P.copy()
    for _ in range(K):
        phi, y = rng.standard_normal(n), rng.standard_normal()
        est.update(phi, y)
        theta, P = efra_step(theta, P, phi, y, *params, form=form)
        assert np.allclose(est.theta, theta, rtol=1e-12, atol=1e-12) and np.allclose(est.P, P, rtol=1e-12, atol=1e-12)
        assert np.array_equal(est.P, est.P.T)


def test_the_two_readings_of_3_10_agree_for_n_1_only():
    rng = np.random.default_rng(2)
    for n, same in [(1, True), (3, False)]:
        phis, ys = rng.standard_normal((20, 1, n)), rng.standard_normal(20)
        P0 = np.eye(n)
        a = E.run(E.EFRA(np.zeros(n), P0, **FEASIBLE), phis, ys)
        b = E.run(E.EFRA(np.zeros(n), P0, **FEASIBLE, form="printed", check_feasible=False), phis, ys)
        assert np.allclose(a.P, b.P, rtol=1e-13, atol=0) == same


def test_the_printed_reading_leaves_the_bounds_of_i():
    # A large regressor along one eigenvector of P_k: the printed correction ||phi||^2 P_k^2 / s_k
    # removes ~ nu^2 / sigma from the other eigenvalue, far below sigma.
    sigma, nu = bounds(**FEASIBLE)
    P0 = np.diag([sigma, nu])
    est = E.EFRA(np.zeros(2), P0, **FEASIBLE, form="printed")
    with pytest.raises(E.errors.DivergenceError):
        est.update([100.0, 0.0], 0.0)
    est = E.EFRA(np.zeros(2), P0, **FEASIBLE, form="printed")
    est.update([1.2, 0.0], 0.0)  # nu-eigenvalue: nu - alpha 1.44 nu^2 / (1 + 1.44 sigma) = 0.25 < sigma
    assert 0 < np.linalg.eigvalsh(est.P)[0] < sigma * (1 - 1e-3)
    outer = E.EFRA(np.zeros(2), P0, **FEASIBLE)
    outer.update([100.0, 0.0], 0.0)
    assert np.linalg.eigvalsh(outer.P)[0] >= sigma * (1 - 1e-12)


@st.composite
def feasible_efra(draw):
    alpha = draw(near_edges(0.0, 1.0))
    gamma = draw(near_edges(0.0, alpha))
    cmax = (1 - alpha) ** 2 - (alpha - gamma) ** 2
    assume(cmax > 0)
    c = cmax * 10.0 ** -draw(st.floats(0.0, 6.0)) if draw(st.booleans()) else draw(near_edges(0.0, cmax))
    delta = 10.0 ** draw(st.floats(-6.0, 6.0))
    beta = c / (4 * delta)
    assume(feasibility(alpha, gamma, beta, delta) == [])
    return alpha, gamma, beta, delta


def check_statement_i(data, K_max):
    params = data.draw(feasible_efra())
    sigma, nu = bounds(*params)
    n = data.draw(st.integers(1, 4))
    phis = data.draw(S.regressors(n, length=(1, K_max), scale=(1e-6, 1e6))).phis
    K = len(phis)
    rng = np.random.default_rng(data.draw(st.integers(0, 2**32 - 1)))
    tol = 16 * (n + 1) * EPS * nu * K  # rounding of (3.10): terms of size ~nu, K steps
    assume(sigma > 100 * tol)  # a bound below the rounding level of P_k is not resolvable in float64
    P0 = data.draw(spd_between(n, sigma, nu, rng))
    assume(feasibility(*params, P0=P0) == [])
    traj = E.run(E.EFRA(np.zeros(n), P0, **coefficients(params)), phis, rng.standard_normal(K))
    ev = np.linalg.eigvalsh(traj.P[1:])  # P_0 is given (and rounded when built); i) is about the recursion
    lo, hi = ev[:, 0].min(), ev[:, -1].max()
    target(-min((lo - sigma) / sigma, (nu - hi) / nu), label="relative slack of statement i)")
    assert lo >= sigma - tol and hi <= nu + tol
    # statement ii): beta I + gamma P_k - delta P_k^2 >= 0, i.e. every eigenvalue at most nu
    _, gamma, beta, delta = params
    assert np.all(beta + gamma * ev - delta * ev**2 >= -tol * (gamma + 2 * delta * nu))


@given(st.data())
def test_statement_i_holds_on_fuzzed_data(data):
    check_statement_i(data, 40)


@pytest.mark.deep
@given(st.data())
def test_statement_i_holds_on_fuzzed_data_long_horizons(data):
    check_statement_i(data, 2000)


def test_statement_iii_no_excitation_gives_nu():
    sigma, nu = bounds(**FEASIBLE)
    est = E.EFRA(np.zeros(2), np.diag([sigma, 1.0]), **FEASIBLE)
    traj = E.run(est, np.zeros((400, 2)), np.zeros(400))
    assert np.allclose(traj.P[-1], nu * np.eye(2), rtol=1e-12, atol=0)


def test_batch_equals_separate_objects():
    rng = np.random.default_rng(3)
    Bt, n, K = 4, 3, 40
    alpha = np.linspace(0.3, 0.5, Bt)
    gamma, beta, delta = 0.1, 0.05, np.linspace(0.05, 0.1, Bt)
    sig, nu = bounds(alpha, gamma, beta, delta)
    P0 = np.stack([np.diag(np.linspace(s, v, n)) for s, v in zip(sig, nu)])
    phis, ys = rng.standard_normal((K, Bt, 1, n)), rng.standard_normal((K, Bt, 1))
    batch = E.run(E.EFRA(np.zeros((Bt, n)), P0, alpha=alpha, gamma=gamma, beta=beta, delta=delta), phis, ys)
    for b in range(Bt):
        one = E.run(
            E.EFRA(np.zeros(n), P0[b], alpha=alpha[b], gamma=gamma, beta=beta, delta=delta[b]), phis[:, b], ys[:, b]
        )
        assert np.allclose(one.theta, batch.theta[:, b], rtol=1e-13, atol=1e-13)
        assert np.allclose(one.P, batch.P[:, b], rtol=1e-13, atol=1e-13)
    with pytest.raises(InfeasibleParametersError) as info:
        E.EFRA(np.zeros((Bt, n)), P0, alpha=alpha, gamma=gamma, beta=np.array([0.05, 0.05, 9.0, 0.05]), delta=delta)
    assert "batch entry 2" in str(info.value)

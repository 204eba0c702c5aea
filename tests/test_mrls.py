"""MRLS, sections 3.5-3.7: (3.13), (3.14), the recursion (3.17)-(3.18), the bounds (3.19), the
RLS limit of section 3.6 and the coefficient procedure of section 3.7."""

from __future__ import annotations

from fractions import Fraction

import mpmath as mp
import numpy as np
import pytest
from hypothesis import assume, given, target
from hypothesis import strategies as st
from references import EPS, near_edges, spd_between, tolerance

import estimators as E
from estimators.errors import (
    InfeasibleParametersError,
    NonFiniteError,
    NotPositiveDefiniteError,
    ParameterRangeError,
    ShapeError,
)
from estimators.mrls import alpha_bar, feasibility, sigma
from estimators.mrls_coefficients import select_coefficients
from oracles import strategies as S


def coefficients(params):
    """(alpha, gamma, beta, delta) as the keyword arguments of the constructor."""
    return dict(zip(("alpha", "gamma", "beta", "delta"), params))


FEASIBLE = {"alpha": 0.991, "gamma": 1.001, "beta": 0.001, "delta": 1e-5}  # (3.50)
EXAMPLES = {  # (alpha, gamma, beta, delta) of the thesis, with eps = 0.999, eta = 1, P0 = 100
    "(3.45)": (0.99998, 1.001, 0.001, 1e-7),
    "(3.46)": (0.999998, 1.001, 0.001, 1.0),
    "(3.50)": (0.991, 1.001, 0.001, 1e-5),
    "(3.54)": (0.991, 1.001, 0.001, 1.0),
}


def printed_alpha_bar(gamma, beta, delta, dps=60):
    with mp.workdps(dps):
        g, b, d = mp.mpf(gamma), mp.mpf(beta), mp.mpf(delta)
        f = mp.sqrt((g - 1) ** 2 + 4 * b * d)
        return 2 * (f * (2 - g - f) + g - 1) / (1 - (2 - g - f) ** 2)


def printed_sigma(alpha, gamma, beta, delta, dps=60):
    with mp.workdps(dps):
        a, g, b, d = (mp.mpf(v) for v in (alpha, gamma, beta, delta))
        c = g - 1 - a
        return (c + mp.sqrt(c**2 + 4 * b * d)) / (2 * d)


@st.composite
def theorem_parameters(draw):
    """(gamma, beta, delta) with gamma in [1, 3/2), beta, delta > 0 and (3.12), near the edges."""
    gamma = 1.0 if draw(st.booleans()) and draw(st.booleans()) else draw(near_edges(1.0, 1.5))
    cmax = (1.5 - gamma) / 2  # beta delta < cmax by (3.12)
    bd = cmax * 10.0 ** -draw(st.floats(0.0, 8.0)) if draw(st.booleans()) else draw(near_edges(0.0, cmax))
    delta = 10.0 ** draw(st.floats(-7.0, 3.0))
    beta = bd / delta
    assume(beta > 0 and np.isfinite(beta))
    assume(not [v for v in feasibility(1e-300, gamma, beta, delta) if not v.startswith("alpha")])
    return gamma, beta, delta


@given(theorem_parameters())
def test_alpha_bar_is_3_13_and_lies_in_0_1(params):
    gamma, beta, delta = params
    exact = printed_alpha_bar(*params)
    with mp.workdps(60):  # condition number of (1 - b^2) - 4 beta delta, the one subtraction
        b, c = mp.mpf(gamma) - 1, 4 * mp.mpf(beta) * mp.mpf(delta)
        cond = float(1 + (1 - b * b + c) / abs(1 - b * b - c))
    assert abs(alpha_bar(*params) - exact) <= 16 * EPS * cond * abs(exact)
    assert 0 < exact < 1


def test_printed_3_13_cancels_in_float_the_simplified_form_does_not():
    gamma, beta, delta = 1 + 1e-12, 1e-20, 1e-10
    b, f = gamma - 1, np.sqrt((gamma - 1) ** 2 + 4 * beta * delta)
    printed_float = 2 * (f * (2 - gamma - f) + b) / (1 - (2 - gamma - f) ** 2)
    exact = float(printed_alpha_bar(gamma, beta, delta))
    assert abs(printed_float - exact) > 1e-7 * exact  # about 1e-6: cancellation in 1 - (g - f)^2
    assert abs(alpha_bar(gamma, beta, delta) - exact) <= 4 * EPS * exact


@given(theorem_parameters(), st.floats(0.0, 1.0))
def test_sigma_is_3_14_and_satisfies_3_15(params, t):
    gamma, beta, delta = params
    ab = alpha_bar(*params)
    alpha = t * ab
    for a in (0.0, alpha):
        exact = printed_sigma(a, *params)
        assert abs(sigma(a, *params) - exact) <= 8 * EPS * abs(exact)
    if 0 < alpha and not feasibility(alpha, *params):  # (3.15)
        s0, sa = sigma(0.0, *params), sigma(alpha, *params)
        assert 0 < sa <= (1 - alpha) * s0 * (1 + 8 * EPS) and (1 - alpha) * s0 <= s0


def test_printed_3_14_cancels_in_float_the_conjugate_form_does_not():
    alpha, gamma, beta, delta = 0.99998, 1.001, 1e-12, 1e-9
    c = gamma - 1 - alpha
    printed_float = (c + np.sqrt(c * c + 4 * beta * delta)) / (2 * delta)
    exact = float(printed_sigma(alpha, gamma, beta, delta))
    assert printed_float == 0.0
    assert abs(sigma(alpha, gamma, beta, delta) - exact) <= 4 * EPS * exact


def test_feasibility_of_the_thesis_examples():
    hyps = {name: [v.split(":")[0] for v in feasibility(*p, P0=[[100.0]])] for name, p in EXAMPLES.items()}
    alpha_h = "alpha in (0, alpha_bar) with alpha_bar from (3.13)"
    p0_h = "(3.16) sigma(alpha) I <= P0 <= sigma(0) I"
    assert hyps == {"(3.45)": [], "(3.46)": [alpha_h, p0_h], "(3.50)": [], "(3.54)": [alpha_h, p0_h]}
    # the bounds quoted in section 3.8: sigma(alpha) = 0.001 for both, sigma(0) = 1.011e4 and 0.0321
    assert abs(sigma(*EXAMPLES["(3.45)"]) - 0.001) < 1.1e-6 and abs(sigma(*EXAMPLES["(3.46)"]) - 0.001) < 1e-8
    s0_45 = sigma(0.0, *EXAMPLES["(3.45)"][1:])
    assert abs(s0_45 - 1.0001e4) < 1.0 and abs(s0_45 - 1.011e4) > 100  # the printed 1.011e4 is not sigma(0)
    assert abs(sigma(0.0, *EXAMPLES["(3.46)"][1:]) - 0.0321) < 5e-5


def test_feasibility_names_every_violated_hypothesis():
    assert feasibility(**FEASIBLE, P0=100 * np.eye(2)) == []
    cases = {
        "beta > 0": dict(FEASIBLE, beta=0.0),
        "delta > 0": dict(FEASIBLE, delta=-1e-5),
        "gamma in [1, 3/2)": dict(FEASIBLE, gamma=0.999),
        "(3.12)": dict(FEASIBLE, beta=300.0, delta=0.001),
        "alpha in (0, alpha_bar)": dict(FEASIBLE, alpha=0.9999999),
    }
    for hyp, kw in cases.items():
        assert any(v.startswith(hyp) for v in feasibility(**kw)), (hyp, feasibility(**kw))
    assert any(v.startswith("alpha in") for v in feasibility(**dict(FEASIBLE, alpha=0.0)))
    lo, hi = sigma(**FEASIBLE), sigma(0.0, FEASIBLE["gamma"], FEASIBLE["beta"], FEASIBLE["delta"])
    assert feasibility(**FEASIBLE, P0=np.diag([lo, hi])) == []  # (3.16) allows equality
    assert [v[:6] for v in feasibility(**FEASIBLE, P0=np.diag([lo, 1.001 * hi]))] == ["(3.16)"]


@given(theorem_parameters(), st.integers(-30, 30))
def test_alpha_below_alpha_bar_is_decided_exactly(params, ulps):
    alpha = alpha_bar(*params)
    for _ in range(abs(ulps)):
        alpha = float(np.nextafter(alpha, np.inf if ulps > 0 else -np.inf))
    assume(0 < alpha < 1)
    with mp.workdps(80):
        below = mp.mpf(alpha) < printed_alpha_bar(*params, dps=80)
    flagged = any(v.startswith("alpha in") for v in feasibility(alpha, *params))
    assert flagged == (not below)


@pytest.mark.parametrize(
    "kw, argument, hypothesis",
    [
        (dict(FEASIBLE, beta=-1.0), "beta", "beta > 0"),
        (dict(FEASIBLE, gamma=1.6), "gamma", "gamma in [1, 3/2)"),
        (dict(FEASIBLE, beta=300.0, delta=0.001), "beta*delta", "(3.12)"),
        (dict(FEASIBLE, alpha=0.9999999), "alpha", "alpha in (0, alpha_bar)"),
        (dict(FEASIBLE, P0=1000 * np.eye(2)), "P0", "(3.16)"),
    ],
)
def test_infeasible_parameters_raise_unless_opted_out(kw, argument, hypothesis):
    kw = dict(kw)
    P0 = kw.pop("P0", np.eye(2))
    with pytest.raises(InfeasibleParametersError) as info:
        E.MRLS(np.zeros(2), P0, **kw)
    assert info.value.argument == argument and info.value.hypothesis.startswith(hypothesis)
    assert E.MRLS(np.zeros(2), P0, **kw, check_feasible=False).k == 0


@pytest.mark.parametrize(
    "kw, error, argument",
    [
        (dict(FEASIBLE, eps=0.0), ParameterRangeError, "eps"),
        (dict(FEASIBLE, eta=-1.0), ParameterRangeError, "eta"),
        (dict(FEASIBLE, gamma=np.inf), NonFiniteError, "gamma"),
        (dict(FEASIBLE, alpha=[0.9, 0.9]), ShapeError, "alpha"),
        (dict(FEASIBLE, P0=np.array([[1.0, 2.0], [2.0, 1.0]])), NotPositiveDefiniteError, "P0"),
    ],
)
def test_the_opt_out_still_rejects_meaningless_input(kw, error, argument):
    kw = dict(kw)
    P0 = kw.pop("P0", np.eye(2))
    with pytest.raises(error) as info:
        E.MRLS(np.zeros(2), P0, **kw, check_feasible=False)
    assert info.value.argument == argument


def test_a_bad_eps_k_is_rejected_and_state_kept():
    est = E.MRLS(np.zeros(2), np.eye(2), **FEASIBLE, eps=lambda k: 1.0 if k == 0 else -1.0, check_feasible=False)
    est.update([1.0, 0.0], 1.0)
    theta, P = est.theta.copy(), est.P.copy()
    with pytest.raises(ParameterRangeError) as info:
        est.update([0.0, 1.0], 1.0)
    assert info.value.argument == "eps_k"
    assert est.k == 1 and np.array_equal(est.theta, theta) and np.array_equal(est.P, P)


def mrls_step(theta, P, phi, y, alpha, gamma, beta, delta, eps, eta):
    """(3.17)-(3.18) written out plainly."""
    n, p = P.shape[0], phi.shape[0]
    Sinv = np.linalg.inv(eps * np.eye(p) + phi @ P @ phi.T)
    theta = theta + eta * P @ phi.T @ Sinv @ (y - phi @ theta)
    P = gamma * P - alpha * P @ phi.T @ Sinv @ phi @ P + beta * np.eye(n) - delta * P @ P
    return theta, P


@pytest.mark.parametrize("p", [1, 2, 3])
def test_recursion_is_3_17_3_18_with_per_step_eps_and_eta(p):
    rng = np.random.default_rng(p)
    n, K = 4, 30
    eps, eta = rng.uniform(0.5, 2.0, K), rng.uniform(0.5, 1.5, K)
    params = (0.6, 1.2, 0.3, 0.1)
    assert feasibility(*params) == []
    P0 = np.diag(np.linspace(sigma(*params), sigma(0.0, *params[1:]), n))
    est = E.MRLS(np.zeros(n), P0, **coefficients(params), eps=eps, eta=E.Schedule(eta))
    theta, P = np.zeros(n), P0
    for k in range(K):
        phi, y = rng.standard_normal((p, n)), rng.standard_normal(p)
        ex = est.update(phi, y)
        theta, P = mrls_step(theta, P, phi, y, *params, eps[k], eta[k])
        assert np.allclose(est.theta, theta, rtol=1e-12, atol=1e-12) and np.allclose(est.P, P, rtol=1e-12, atol=1e-12)
        assert np.array_equal(est.P, est.P.T) and ex["eps"] == eps[k] and ex["eta"] == eta[k]


def check_3_19(data, K_max):
    gamma, beta, delta = data.draw(theorem_parameters())
    ab = alpha_bar(gamma, beta, delta)
    assume(0 < ab < 1)
    alpha = data.draw(near_edges(0.0, ab))
    params = (alpha, gamma, beta, delta)
    assume(feasibility(*params) == [])
    lo, hi = sigma(*params), sigma(0.0, gamma, beta, delta)
    n, p = data.draw(st.integers(1, 4)), data.draw(st.integers(1, 3))
    phis = data.draw(S.regressors(n, p=p, length=(1, K_max), scale=(1e-6, 1e6))).phis
    K = len(phis)
    rng = np.random.default_rng(data.draw(st.integers(0, 2**32 - 1)))
    tol = 16 * (n + p) * EPS * hi * K  # rounding of (3.18): terms of size ~sigma(0), K steps
    assume(lo > 100 * tol)  # a bound below the rounding level of P_k is not resolvable in float64
    P0 = data.draw(spd_between(n, lo, hi, rng))
    assume(feasibility(*params, P0=P0) == [])
    eps = 10.0 ** data.draw(st.floats(-3.0, 3.0))
    traj = E.run(E.MRLS(np.zeros(n), P0, **coefficients(params), eps=eps, eta=1.0), phis, rng.standard_normal((K, p)))
    ev = np.linalg.eigvalsh(traj.P[1:])
    target(-min((ev[:, 0].min() - lo) / lo, (hi - ev[:, -1].max()) / hi), label="relative slack of (3.19)")
    assert ev[:, 0].min() >= lo - tol and ev[:, -1].max() <= hi + tol


@given(st.data())
def test_bounds_3_19_hold_on_fuzzed_data(data):
    check_3_19(data, 30)


@pytest.mark.deep
@given(st.data())
def test_bounds_3_19_hold_on_fuzzed_data_long_horizons(data):
    check_3_19(data, 2000)


def test_repeated_huge_rows_whose_S_is_singular_in_float64():
    # S = eps I + phi P phi^T = [[1 + a, a], [a, 1 + a]] with a = 1.2e16: 1 + a rounds to a.
    params = (0.08, 1.0, 0.25 * (1 - 1e-9), 0.1)
    assert feasibility(*params) == []
    lo, hi = sigma(*params), sigma(0.0, *params[1:])
    for P0 in (lo, hi):
        est = E.MRLS(np.zeros(1), [[P0]], **coefficients(params))
        traj = E.run(est, np.full((5, 2, 1), 1e8), np.ones((5, 2)))
        assert np.all((traj.P >= lo * (1 - 1e-12)) & (traj.P <= hi * (1 + 1e-12)))
    mf = E.MatrixForgetting(np.zeros(1), [[1.0]], B=[[2.0]])
    t = E.run(mf, np.full((5, 2, 1), 1e8), np.ones((5, 2)))
    assert np.all(t.P > 0) and np.allclose(t.theta[-1], 1e-8)


# -- section 3.6 --------------------------------------------------------------------------------------
def data_for_limits(seed=21, n=3, K=200):
    rng = np.random.default_rng(seed)
    theta = rng.standard_normal(n)
    phis = rng.standard_normal((K, 1, n))
    return phis, phis[:, 0] @ theta + 0.01 * rng.standard_normal(K)


def test_mrls_approaches_rls_as_beta_delta_to_0_alpha_gamma_to_1():
    phis, ys = data_for_limits()
    n, P0 = phis.shape[-1], 0.5 * np.eye(phis.shape[-1])
    rls = E.run(E.RLS(np.zeros(n), P0), phis, ys)
    errors = []
    for t in [1e-1, 1e-2, 1e-3, 1e-4, 1e-5]:
        params = (1 - t, 1 + t, t * t, t)  # alpha, gamma, beta, delta; eps = eta = 1
        assert feasibility(*params, P0=P0) == []
        mrls = E.run(E.MRLS(np.zeros(n), P0, **coefficients(params)), phis, ys)
        errors.append(np.max(np.linalg.norm(mrls.theta - rls.theta, axis=-1)))
    ratios = np.array(errors[1:]) / np.array(errors[:-1])
    assert np.all(ratios < 0.2) and np.all(ratios > 0.05), errors  # error ~ t
    # and in the limit itself (outside the theorem: alpha = gamma = 1, beta = delta = 0) it is RLS
    limit = E.run(E.MRLS(np.zeros(n), P0, alpha=1.0, gamma=1.0, beta=0.0, delta=0.0, check_feasible=False), phis, ys)
    tol = tolerance(len(ys), np.linalg.inv(rls.P[-1]))
    assert np.allclose(limit.theta, rls.theta, rtol=tol, atol=tol) and np.allclose(limit.P, rls.P, rtol=tol, atol=tol)


def rls_3_38_3_39(theta, P, phis, ys, lam):
    """(3.38)-(3.39) written out plainly (p = 1)."""
    out = [theta]
    for phi, y in zip(phis, ys):
        s = lam + phi @ P @ phi.T
        theta = theta + (P @ phi.T @ np.linalg.inv(s) @ (y - phi @ theta))
        P = P / lam - P @ phi.T @ np.linalg.inv(s) @ phi @ P
        out.append(theta)
    return np.array(out), P


def test_which_eps_and_eta_reduce_3_17_3_18_to_3_38_3_39():
    lam = 0.9
    gamma = 1 / lam
    # For p = 1 and beta = delta = 0, (3.17) has gain eta / (eps + s) and (3.38) 1 / (lam + s), with
    # s = phi P phi^T.  Equal for all s >= 0: eta (lam + s) - eps = s at two values of s.
    s1, s2 = 0.3, 2.0
    eta, eps = np.linalg.solve([[lam + s1, -1.0], [lam + s2, -1.0]], [s1, s2])
    assert np.isclose(eta, 1.0) and np.isclose(eps, lam)  # not the printed eps = 1, eta = 1/gamma
    # (3.18) with that eps is (3.39) when alpha = 1: gamma P - alpha G(lam) = P/lam - G(lam).
    phis, ys = data_for_limits(K=60)
    n, P0 = phis.shape[-1], np.eye(phis.shape[-1])
    ref_theta, ref_P = rls_3_38_3_39(np.zeros(n), P0, phis, ys[:, None], lam)
    ours = E.run(
        E.MRLS(np.zeros(n), P0, alpha=1.0, gamma=gamma, beta=0.0, delta=0.0, eps=eps, eta=eta, check_feasible=False),
        phis,
        ys,
    )
    printed = E.run(
        E.MRLS(
            np.zeros(n), P0, alpha=1.0, gamma=gamma, beta=0.0, delta=0.0, eps=1.0, eta=1 / gamma, check_feasible=False
        ),
        phis,
        ys,
    )
    tol = tolerance(len(ys), np.linalg.inv(ref_P))
    assert np.allclose(ours.theta, ref_theta, rtol=tol, atol=tol) and np.allclose(ours.P[-1], ref_P, rtol=tol, atol=tol)
    assert np.linalg.norm(printed.theta - ref_theta) > 1e-3 * np.linalg.norm(ref_theta)
    # and with alpha = gamma = 1/lam (outside alpha < 1) MRLS is CRF (3.3)-(3.4) exactly
    crf = E.run(E.CRF(np.zeros(n), P0, lam), phis, ys)
    as_crf = E.run(
        E.MRLS(np.zeros(n), P0, alpha=gamma, gamma=gamma, beta=0.0, delta=0.0, eps=lam, check_feasible=False), phis, ys
    )
    tol = tolerance(len(ys), np.linalg.inv(crf.P[-1]))
    assert np.allclose(as_crf.theta, crf.theta, rtol=tol, atol=tol) and np.allclose(as_crf.P, crf.P, rtol=tol, atol=tol)


def test_batch_equals_separate_objects():
    rng = np.random.default_rng(5)
    Bt, n, p, K = 3, 3, 2, 30
    alpha, gamma = np.array([0.5, 0.6, 0.7]), np.array([1.0, 1.1, 1.2])
    beta, delta = 0.2, np.array([0.1, 0.2, 0.3])
    lo, hi = sigma(alpha, gamma, beta, delta), sigma(0.0, gamma, beta, delta)
    P0 = np.stack([np.diag(np.linspace(a, b, n)) for a, b in zip(lo, hi)])
    eps = E.Schedule(rng.uniform(0.5, 2.0, (K, Bt)))
    phis, ys = rng.standard_normal((K, Bt, p, n)), rng.standard_normal((K, Bt, p))
    batch = E.run(E.MRLS(np.zeros((Bt, n)), P0, alpha=alpha, gamma=gamma, beta=beta, delta=delta, eps=eps), phis, ys)
    for b in range(Bt):
        one = E.MRLS(
            np.zeros(n), P0[b], alpha=alpha[b], gamma=gamma[b], beta=beta, delta=delta[b], eps=eps.values[:, b]
        )
        t = E.run(one, phis[:, b], ys[:, b])
        assert np.allclose(t.theta, batch.theta[:, b], rtol=1e-12, atol=1e-12)
        assert np.allclose(t.P, batch.P[:, b], rtol=1e-12, atol=1e-12)


# -- section 3.7 --------------------------------------------------------------------------------------
def exact_coefficients(gamma, alpha, x, y):
    g, a, X, Y = (Fraction(v) for v in (gamma, alpha, x, y))
    den = X * X - Y * Y
    return ((g - 1) * (X - Y) + a * Y) / den, X * Y * (a * X - (g - 1) * (X - Y)) / den  # (3.41), (3.42)


def test_coefficients_from_the_printed_procedure():
    r = select_coefficients(0.999, x=100.0, y=0.001)
    assert r.ok and r.failures == [] and r.gamma == 1 / 0.999
    d, b = exact_coefficients(r.gamma, r.alpha, 100.0, 0.001)
    assert r.delta == float(d) and r.beta == float(b)  # (3.41)-(3.42), correctly rounded
    assert abs(r.sigma_upper - 100.0) <= 16 * EPS * 100 and abs(r.sigma_lower - 0.001) <= 16 * EPS * 0.001
    assert r.alpha < r.gamma - 1  # the printed (3.40) forces alpha below gamma - 1 = 0.001
    est = r.estimator(np.zeros(2), 100.0 * np.eye(2))  # P0 = x I: on the bound (3.16)
    traj = E.run(est, *data_for_limits(n=2, K=100))
    ev = np.linalg.eigvalsh(traj.P)
    assert ev.min() >= 0.001 * (1 - 1e-9) and ev.max() <= 100 * (1 + 1e-12)


def test_3_40_fails_for_alpha_near_1_although_the_coefficients_work():
    r = select_coefficients(0.999, x=1e4, y=0.001, alpha=0.99998)  # the alpha of (3.45)
    assert r.ok and [s.equations for s in r.failures] == ["(3.40)"]
    step_ii = r.steps[1]
    assert step_ii.computed["(3.40)"] is False and "beta > 0" in step_ii.note
    assert r.beta > 0 and r.delta > 0 and r.alpha < r.alpha_bar


def test_printed_3_40_is_unsatisfiable_without_forgetting():
    r = select_coefficients(1.0, x=1e4, y=0.001)
    assert not r.ok and r.alpha is None and r.steps[1].ok is False and r.steps[2].ok is None
    c = select_coefficients(1.0, x=1e4, y=0.001, condition="corrected")
    assert c.ok and c.steps[1].equations == "alpha>alpha_0"


def test_step_v_decreases_alpha_until_below_alpha_bar():
    r = select_coefficients(0.7, x=10.0, y=1.0, alpha=0.99, condition="corrected")
    alphas = [it["alpha"] for it in r.iterations]
    assert r.ok and len(alphas) >= 2 and all(a > b for a, b in zip(alphas, alphas[1:]))
    assert [it["alpha < alpha_bar"] for it in r.iterations] == [False] * (len(alphas) - 1) + [True]
    assert r.termination == "alpha < alpha_bar reached" and r.alpha == alphas[-1] < r.alpha_bar


def test_a_failing_step_is_reported_with_its_consequences():
    # alpha below alpha_0 = (gamma - 1)(x - y)/x: beta < 0, and sigma(alpha) is then not y
    r = select_coefficients(0.9, x=10.0, y=1.0, alpha=0.05)
    assert not r.ok and r.beta < 0
    assert {s.label for s in r.failures} >= {"ii)", "iii)", "v)"}
    v = r.steps[4].computed
    d, b = exact_coefficients(r.gamma, 0.05, 10.0, 1.0)
    with mp.workdps(50):
        s0 = printed_sigma(0.0, r.gamma, mp.mpf(b.numerator) / b.denominator, mp.mpf(d.numerator) / d.denominator)
        sa = printed_sigma(0.05, r.gamma, mp.mpf(b.numerator) / b.denominator, mp.mpf(d.numerator) / d.denominator)
    assert v["sigma(0) = x"] == (abs(s0 - 10) < 1e-30) and v["sigma(alpha) = y"] == (abs(sa - 1) < 1e-30)
    assert v["sigma(alpha) = y"] is False
    assert "cannot give beta > 0" in r.termination
    g = select_coefficients(0.5, x=10.0, y=1.0, alpha=0.9)  # gamma = 2: outside [1, 3/2)
    assert not g.ok and g.steps[0].ok is False and len(g.iterations) == 1


@pytest.mark.parametrize(
    "kw, argument",
    [
        ({"lam": 0.0, "x": 1.0, "y": 0.5}, "lam"),
        ({"lam": 0.9, "x": 1.0, "y": 1.0}, "x, y"),
        ({"lam": 0.9, "x": 1.0, "y": -1.0}, "x, y"),
        ({"lam": 0.9, "x": np.nan, "y": 0.5}, "x"),
        ({"lam": 0.9, "x": 1.0, "y": 0.5, "shrink": 1.0}, "shrink"),
    ],
)
def test_select_coefficients_rejects_bad_input(kw, argument):
    with pytest.raises(ParameterRangeError) as info:
        select_coefficients(**kw)
    assert info.value.argument == argument

"""CRF (3.3)-(3.4), RLS (2.17)-(2.18) and VRF (4.11)-(4.13) against the minimisers of their costs."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from references import EPS, tolerance, vrf_minimiser

import estimators as E
from estimators.errors import (
    DivergenceError,
    NonFiniteError,
    NotPositiveDefiniteError,
    NotRealError,
    ParameterRangeError,
    ShapeError,
)
from estimators.forgetting import ResidualPower, SaturatedResidual, WindowedResidual


@pytest.mark.parametrize("p", [1, 2, 3])
@pytest.mark.parametrize("lam", [1.0, 0.97, 0.5])
def test_crf_is_the_minimiser_of_its_cost(p, lam):
    rng = np.random.default_rng(p * 100 + int(lam * 100))
    n, K = 4, 40
    theta0 = rng.standard_normal(n)
    P0 = np.diag(rng.uniform(0.5, 3.0, n))
    phis = rng.standard_normal((K, p, n))
    ys = rng.standard_normal((K, p))
    est = E.CRF(theta0, P0, lam)
    for k in range(K):
        est.update(phis[k], ys[k])
        th, P = vrf_minimiser(theta0, P0, phis[: k + 1], ys[: k + 1], np.full(k + 1, 1 / lam))
        tol = tolerance(k + 1, np.linalg.inv(P))
        assert np.linalg.norm(est.theta - th) <= tol * max(1.0, np.linalg.norm(th))
        assert np.linalg.norm(est.P - P) <= tol * np.linalg.norm(P)


def test_vrf_with_a_beta_sequence_is_the_minimiser_of_4_5():
    rng = np.random.default_rng(3)
    n, K = 3, 30
    betas = rng.uniform(0.8, 3.0, K)
    phis, ys = rng.standard_normal((K, 2, n)), rng.standard_normal((K, 2))
    est = E.VRF(np.zeros(n), np.eye(n), beta=betas)
    traj = E.run(est, phis, ys)
    th, P = vrf_minimiser(np.zeros(n), np.eye(n), phis, ys, betas)
    tol = tolerance(K, np.linalg.inv(P))
    assert np.allclose(traj.theta[-1], th, rtol=tol, atol=tol)
    assert np.allclose(traj.beta, betas)


def test_crf_equals_vrf_with_beta_one_over_lambda():
    rng = np.random.default_rng(4)
    phis, ys = rng.standard_normal((200, 4)), rng.standard_normal(200)
    a = E.run(E.CRF(np.zeros(4), np.eye(4), 0.95), phis, ys)
    b = E.run(E.VRF(np.zeros(4), np.eye(4), beta=1 / 0.95), phis, ys)
    tol = tolerance(200, np.linalg.inv(a.P[-1]))
    assert np.allclose(a.theta, b.theta, rtol=tol, atol=tol)
    assert np.allclose(a.P, b.P, rtol=tol, atol=tol * np.abs(a.P).max())


def test_fused_kernel_equals_checked_update():
    rng = np.random.default_rng(5)
    phis, ys = rng.standard_normal((500, 4)), rng.standard_normal(500)
    fast = E.run(E.CRF(np.zeros(4), 10 * np.eye(4), 0.99), phis, ys)
    est = E.CRF(np.zeros(4), 10 * np.eye(4), 0.99)
    for k in range(500):
        est.update(phis[k], ys[k])
    tol = tolerance(500, np.linalg.inv(est.P))
    assert np.allclose(fast.theta[-1], est.theta, rtol=tol, atol=tol)
    assert np.array_equal(fast.P[-1], fast.P[-1].T), "P must stay exactly symmetric"


@pytest.mark.parametrize("p", [1, 2])
@pytest.mark.parametrize(
    "make",
    [
        lambda B: E.CRF(np.zeros((B, 3)), np.broadcast_to(np.eye(3), (B, 3, 3)), np.linspace(0.9, 1.0, B)),
        lambda B: E.VRF(np.zeros((B, 3)), np.broadcast_to(np.eye(3), (B, 3, 3)), beta=np.linspace(1.0, 1.2, B)),
        lambda B: E.VRF(np.zeros((B, 3)), np.broadcast_to(np.eye(3), (B, 3, 3)), beta=WindowedResidual(1, 5, 3)),
    ],
)
def test_batch_equals_separate_objects(make, p):
    rng = np.random.default_rng(6)
    B, K = 4, 60
    phis = rng.standard_normal((K, B, p, 3))
    ys = rng.standard_normal((K, B, p)) * 3
    batch = E.run(make(B), phis, ys)
    one = make(B)
    for b in range(B):
        single_params = {}
        if isinstance(one, E.CRF):
            single = E.CRF(np.zeros(3), np.eye(3), float(one.lam[b]))
        elif isinstance(one.beta, WindowedResidual):
            single = E.VRF(np.zeros(3), np.eye(3), beta=one.beta)
        else:
            single = E.VRF(np.zeros(3), np.eye(3), beta=float(one.beta.constant[b]))
        del single_params
        t = E.run(single, phis[:, b], ys[:, b])
        tol = tolerance(K, np.linalg.inv(t.P[-1]))
        assert np.allclose(t.theta, batch.theta[:, b], rtol=tol, atol=tol)
        assert np.allclose(t.P, batch.P[:, b], rtol=tol, atol=tol * np.abs(t.P).max())


def test_forgetting_laws_as_printed():
    e = np.array([3.0, 4.0])  # ||e|| = 5
    assert SaturatedResidual(eta=2.0, gamma=1.5)(None, 0, e)[0] == 1.0 + 2.0 * 1.5
    assert ResidualPower(eta=0.5, alpha=2.0)(None, 0, e)[0] == 1.0 + 0.5 * 25.0
    law = WindowedResidual(eta=1.0, gamma=5.0, tau=2)
    s = law.start(None)
    b0, s = law(s, 0, np.array([2.0]))  # E = sqrt(4/2) = 1.414 > 1
    assert np.isclose(b0, 1.0 + np.sqrt(2.0))
    b1, s = law(s, 1, np.array([0.0]))  # E = sqrt((4 + 0)/2)
    assert np.isclose(b1, 1.0 + np.sqrt(2.0))
    b2, s = law(s, 2, np.array([0.0]))  # window of tau+1 = 3 terms: (4 + 0 + 0)/2
    assert np.isclose(b2, 1.0 + np.sqrt(2.0))
    b3, s = law(s, 3, np.array([0.0]))  # the 4 has left the window
    assert b3 == 1.0


def test_vrf_with_residual_forgetting_converges_faster_than_rls():
    # Theorem 4 (convergence for beta_k >= 1) and the remark after Corollary 4.1 (faster than RLS).
    rng = np.random.default_rng(7)
    theta = np.array([1.0, -2.0])
    phis = rng.standard_normal((300, 2))
    vrf = E.run(E.VRF(np.zeros(2), np.eye(2), beta=SaturatedResidual(1.0, 1.0)), phis, phis @ theta)
    rls = E.run(E.RLS(np.zeros(2), np.eye(2)), phis, phis @ theta)
    err_vrf = np.linalg.norm(vrf.theta - theta, axis=1)
    err_rls = np.linalg.norm(rls.theta - theta, axis=1)
    assert np.all(vrf.beta >= 1.0) and np.any(vrf.beta > 1.0)
    assert err_vrf[-1] < err_rls[-1] and err_vrf[-1] < 1e-3 * err_vrf[0]


@pytest.mark.parametrize(
    "kwargs, error, argument",
    [
        ({"theta0": [0.0, np.nan], "P0": np.eye(2), "lam": 0.9}, NonFiniteError, "theta0"),
        ({"theta0": [0.0, 0.0], "P0": np.eye(3), "lam": 0.9}, ShapeError, "P0"),
        ({"theta0": [0.0, 0.0], "P0": -np.eye(2), "lam": 0.9}, NotPositiveDefiniteError, "P0"),
        ({"theta0": [0.0, 0.0], "P0": [[1.0, 2.0], [0.0, 1.0]], "lam": 0.9}, NotPositiveDefiniteError, "P0"),
        ({"theta0": [0.0, 0.0], "P0": np.eye(2), "lam": 1.5}, ParameterRangeError, "lam"),
        ({"theta0": [0.0, 0.0], "P0": np.eye(2), "lam": 0.0}, ParameterRangeError, "lam"),
        ({"theta0": [0.0, 0.0], "P0": np.eye(2), "lam": np.inf}, NonFiniteError, "lam"),
    ],
)
def test_bad_construction_names_the_argument(kwargs, error, argument):
    with pytest.raises(error) as info:
        E.CRF(**kwargs)
    assert info.value.argument == argument
    assert isinstance(info.value, ValueError)


def test_beta_k_not_positive_is_rejected_and_state_kept():
    est = E.VRF(np.zeros(2), np.eye(2), beta=lambda k: 1.0 if k == 0 else -1.0)
    est.update([1.0, 0.0], 1.0)
    theta, P = est.theta.copy(), est.P.copy()
    with pytest.raises(ParameterRangeError) as info:
        est.update([0.0, 1.0], 1.0)
    assert info.value.argument == "beta_k"
    assert est.k == 1 and np.array_equal(est.theta, theta) and np.array_equal(est.P, P)


@pytest.mark.parametrize(
    "phi, y, error",
    [([1.0, np.inf], 1.0, NonFiniteError), ([1.0, 2.0, 3.0], 1.0, ShapeError), ([[1.0, 0.0]], [1.0, 2.0], ShapeError)],
)
def test_rejected_update_leaves_state(phi, y, error):
    est = E.CRF(np.zeros(2), np.eye(2), 0.9)
    with pytest.raises(error):
        est.update(phi, y)
    assert est.k == 0 and np.array_equal(est.theta, np.zeros(2)) and np.array_equal(est.P, np.eye(2))


def test_divergence_without_excitation_raises_or_is_flagged():
    # CRF with lam = 1/2 and a regressor that never excites the second direction: P_22 = 2^k.
    phis = np.tile([1.0, 0.0], (3000, 1))
    est = E.CRF(np.zeros(2), np.eye(2), 0.5)
    with pytest.raises(DivergenceError) as info:
        E.run(est, phis, np.ones(3000))
    k = info.value.step
    assert np.isfinite(est.P).all() and est.k == k
    assert info.value.trajectory.steps == k
    flagged = E.run(E.CRF(np.zeros(2), np.eye(2), 0.5), phis, np.ones(3000), on_divergence="flag")
    assert flagged.diverged_at == k and flagged.steps == k


def test_batch_flag_freezes_only_the_diverged_trajectory():
    B = 3
    phis = np.zeros((2000, B, 2))
    phis[:, 0, 0] = 1.0  # trajectory 0 never excites its second direction
    phis[0::2, 1:, 0] = 1.0  # trajectories 1, 2 alternate e_1, e_2: persistently exciting
    phis[1::2, 1:, 1] = 1.0
    lam = np.array([0.5, 0.5, 0.5])
    est = E.CRF(np.zeros((B, 2)), np.broadcast_to(np.eye(2), (B, 2, 2)), lam)
    t = E.run(est, phis, np.ones((2000, B)), on_divergence="flag")
    assert t.diverged_at[0] > 0 and list(t.diverged_at[1:]) == [-1, -1]
    assert np.isnan(t.theta[-1, 0]).all() and np.isfinite(t.theta[-1, 1:]).all()
    assert np.isfinite(est.P).all()


def test_repeated_large_rows_keep_the_p2_update_accurate():
    # Two equal rows of size 1e7: S = lam I + phi P phi^T has condition ~1e14; the SVD form of the
    # update (estimators._gain) never inverts it.  Compared with the exact minimiser of (4.1) in
    # rational arithmetic (a float64 normal-equation solve is itself wrong here by ~1e-3).  The SVD
    # form is accurate to a small multiple of n p eps whatever cond(S); 1e3 eps allows that.
    from oracles.numerics.backends import ExactBackend

    lam = 0.99
    phi = np.array([[1e7, 1e7, 0.0], [1e7, 1e7, 0.0]])
    y = np.array([2e7, 2e7])
    est = E.CRF(np.zeros(3), np.eye(3), lam)
    est.update(phi, y)
    X = ExactBackend()
    F = X.matrix(phi)
    A = X.add(X.mul(X.T(F), F), X.scale(lam, X.eye(3)))  # phi^T phi + lam P0^{-1}, P0 = I
    P_exact = X.to_numpy(X.inv(A))
    th_exact = X.to_numpy(X.solve(A, X.mul(X.T(F), X.column(y)))).ravel()
    assert np.all(np.linalg.eigvalsh(est.P) > 0)
    assert np.linalg.norm(est.theta - th_exact) <= 1e3 * EPS * np.linalg.norm(th_exact)
    assert np.linalg.norm(est.P - P_exact) <= 1e3 * EPS * np.linalg.norm(P_exact)


# -- issue 15 item 6: complex and non-numeric input; underflow of P -------------------------------
def test_P0_with_an_underflowed_eigenvalue_is_refused():
    with pytest.raises(NotPositiveDefiniteError) as info:
        E.CRF(np.zeros(2), np.diag([1.0, 1e-310]), 0.9)
    assert info.value.argument == "P0" and "underflow" in str(info.value)
    E.CRF(np.zeros(2), np.diag([1.0, 1e-300]), 0.9)  # small but normal: fine


def test_complex_and_non_numeric_construction_is_refused():
    for kwargs, argument in [
        ({"theta0": np.zeros(2, dtype=complex), "P0": np.eye(2), "lam": 0.9}, "theta0"),
        ({"theta0": np.zeros(2), "P0": np.eye(2) * (1 + 0j), "lam": 0.9}, "P0"),
        ({"theta0": np.zeros(2), "P0": np.eye(2), "lam": 0.9 + 0j}, "lam"),
        ({"theta0": ["a", "b"], "P0": np.eye(2), "lam": 0.9}, "theta0"),
    ]:
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            with pytest.raises(NotRealError) as info:
                E.CRF(**kwargs)
        assert info.value.argument == argument and isinstance(info.value, TypeError)
    with pytest.raises(NotRealError) as info:
        E.VRF(np.zeros(2), np.eye(2), beta=SaturatedResidual(eta=1.0 + 1j))
    assert info.value.argument == "eta"


@pytest.mark.parametrize("B", [None, 3])
def test_underflow_of_P_is_a_divergence_of_the_checked_update_and_of_run(B):
    # beta_k = 1e-10 without excitation: P_k = 1e-10k I has its eigenvalues below 2.2e-308 from k = 31
    K = 40
    theta0 = np.zeros(2) if B is None else np.zeros((B, 2))
    P0 = np.eye(2) if B is None else np.broadcast_to(np.eye(2), (B, 2, 2))
    phis = np.zeros((K, 2)) if B is None else np.zeros((K, B, 2))
    ys = np.zeros(K) if B is None else np.zeros((K, B))
    est = E.VRF(theta0, P0, beta=1e-10)
    est._online = None  # the checked update alone
    with pytest.raises(DivergenceError) as info:
        for k in range(K):
            est.update(phis[k][..., None, :] if B else phis[k], ys[k][..., None] if B else ys[k])
    assert info.value.step == 30 and info.value.reason.startswith("P underflow")
    assert est.k == 30 and np.all(np.linalg.eigvalsh(est.P) >= 2.2e-308)
    flagged = E.run(E.VRF(theta0, P0, beta=1e-10), phis, ys, on_divergence="flag")
    assert np.all(flagged.diverged_at == 30)
    with pytest.raises(DivergenceError) as info:
        E.run(E.VRF(theta0, P0, beta=1e-10), phis, ys)
    assert info.value.step == 30

"""Matrix forgetting, Theorem 7 (6.14)-(6.20) and Corollary 2 (6.23)-(6.24), VDF and VRDF."""

from __future__ import annotations

import numpy as np
import pytest
from references import MatrixForgettingCost, crf_minimiser, forgetting_matrix_for, tolerance, vrf_minimiser

import estimators as E
from estimators.errors import (
    InputError,
    NonFiniteError,
    NotPositiveDefiniteError,
    ParameterRangeError,
    ShapeError,
    SingularMatrixError,
)
from estimators.forgetting import WindowedResidual
from estimators.matrix import VDF, VRDF


def random_orthogonal_scaled(rng, n, lo=0.8, hi=1.25):
    U, _ = np.linalg.qr(rng.standard_normal((n, n)))
    return U * rng.uniform(lo, hi, n)


def scenario(seed, n=4, p=1, K=40, singular=(), weighted=False):
    """Data, forgetting matrices and the cost minimisers; at the steps in ``singular`` ``B_k`` is
    built so that ``R_k`` is a PSD matrix of rank n-1 or n-2 (``R_k = T`` needs
    ``B_k^{-T} A_{k-1} B_k^{-1} = sum_{i<k} phi_i^T Q_i phi_i + T``)."""
    rng = np.random.default_rng(seed)
    theta0, P0 = rng.standard_normal(n), np.diag(rng.uniform(0.5, 2.0, n))
    phis, ys = rng.standard_normal((K, p, n)), rng.standard_normal((K, p))
    Qs = None
    if weighted:
        G = rng.standard_normal((K, p, p))
        Qs = G @ np.swapaxes(G, 1, 2) + 0.5 * np.eye(p)
    ref = MatrixForgettingCost(theta0, P0)
    Bs = []
    for k in range(K):
        if k in singular:
            G = rng.standard_normal((n, n - 1 - k % 2))
            B = forgetting_matrix_for(ref.A[k - 1], ref.D + G @ G.T)
        else:
            B = random_orthogonal_scaled(rng, n)
        Bs.append(B)
        ref.step(phis[k], ys[k], B, None if Qs is None else Qs[k])
    return theta0, P0, phis, ys, np.array(Bs), Qs, ref


def mf_tolerance(ref, Bs, k):
    """``50 eps k cond(A_k)`` times the largest ``cond(B_i)^2`` (the inversions of ``B_i``)."""
    return tolerance(k + 1, ref.A[k]) * max(np.linalg.cond(B) ** 2 for B in Bs[: k + 1])


@pytest.mark.parametrize("p, weighted", [(1, False), (2, False), (2, True), (3, True)])
def test_theorem_7_is_the_minimiser_of_6_1_also_when_R_k_is_singular(p, weighted):
    singular = (6, 7, 12, 20, 21, 30)
    theta0, P0, phis, ys, Bs, Qs, ref = scenario(10 + p, p=p, singular=singular, weighted=weighted)
    assert [r < 4 for r in ref.ranks] == [k in singular for k in range(len(Bs))]
    t7 = E.run(E.MatrixForgetting(theta0, P0, B=Bs, Q=Qs), phis, ys)
    c2 = E.run(E.MatrixForgetting(theta0, P0, B=Bs, Q=Qs, form="corollary2"), phis, ys)
    assert t7.rank_R.tolist() == ref.ranks
    for k in range(len(Bs)):
        tol = mf_tolerance(ref, Bs, k)
        th = ref.thetas[k + 1]
        P = np.linalg.inv(ref.A[k])
        assert np.linalg.norm(t7.theta[k + 1] - th) <= tol * max(1.0, np.linalg.norm(th))
        assert np.linalg.norm(t7.P[k + 1] - P) <= tol * np.linalg.norm(P)
        assert np.array_equal(t7.P[k + 1], t7.P[k + 1].T)
        assert np.allclose(t7.Pi[k] @ t7.Pi[k], t7.Pi[k]) and np.isclose(np.trace(t7.Pi[k]), ref.ranks[k])
    # The Pi_k term matters: Corollary 2's recursion leaves the minimiser at the first singular step.
    k0 = singular[0]
    assert np.allclose(c2.theta[: k0 + 1], t7.theta[: k0 + 1], rtol=0, atol=1e-12)
    gap = np.linalg.norm(c2.theta[k0 + 1] - ref.thetas[k0 + 1])
    assert gap > 1e6 * mf_tolerance(ref, Bs, k0)
    assert np.allclose(c2.P, t7.P, rtol=1e-12, atol=0)  # (6.17) = (6.23): the covariance is the same


def test_corollary_2_when_R_k_is_nonsingular():
    theta0, P0, phis, ys, Bs, _, ref = scenario(3, p=2)
    assert min(ref.ranks) == 4
    t7 = E.run(E.MatrixForgetting(theta0, P0, B=Bs), phis, ys)
    c2 = E.run(E.MatrixForgetting(theta0, P0, B=Bs, form="corollary2"), phis, ys)
    assert np.array_equal(t7.theta, c2.theta) and np.array_equal(t7.P, c2.P)  # Pi_k = I: no term at all
    tol = mf_tolerance(ref, Bs, len(Bs) - 1)
    assert np.allclose(t7.theta[1:], np.array(ref.thetas[1:]), rtol=tol, atol=tol)


@pytest.mark.parametrize("p", [1, 2])
@pytest.mark.parametrize("lam", [1.0, 0.95, 0.6])
def test_crf_equals_vrf_equals_matrix_forgetting_and_minimises_3_1(p, lam):
    rng = np.random.default_rng(int(100 * lam) + p)
    n, K = 3, 60
    theta0, P0 = rng.standard_normal(n), np.diag(rng.uniform(0.5, 2.0, n))
    phis, ys = rng.standard_normal((K, p, n)), rng.standard_normal((K, p))
    crf = E.run(E.CRF(theta0, P0, lam), phis, ys)
    vrf = E.run(E.VRF(theta0, P0, beta=1 / lam), phis, ys)
    mf = E.run(E.MatrixForgetting(theta0, P0, B=lam**-0.5 * np.eye(n)), phis, ys)
    th, P = crf_minimiser(theta0, P0, phis, ys, lam)
    tol = tolerance(K, np.linalg.inv(P))
    for t in (crf, vrf, mf):
        assert np.allclose(t.theta[-1], th, rtol=tol, atol=tol)
        assert np.allclose(t.P[-1], P, rtol=tol, atol=tol * np.abs(P).max())
    assert np.allclose(mf.theta, crf.theta, rtol=tol, atol=tol)
    assert np.allclose(mf.P, crf.P, rtol=tol, atol=tol * np.abs(crf.P).max())
    assert np.all(mf.rank_R == n)  # R_k = lam^{k+1} A_{-1} - ...: nonsingular on these data


def test_vrf_specialisation_needs_sqrt_beta():
    # Section 6.5 prints B_k = beta_k I; by (6.19) that is L_k = beta_k^2 P_k, VRF with beta_k^2.
    rng = np.random.default_rng(8)
    n, K = 3, 50
    betas = rng.uniform(0.9, 1.6, K)
    phis, ys = rng.standard_normal((K, 1, n)), rng.standard_normal((K, 1))
    vrf = E.run(E.VRF(np.zeros(n), np.eye(n), beta=betas), phis, ys)
    vrf_sq = E.run(E.VRF(np.zeros(n), np.eye(n), beta=betas**2), phis, ys)
    root = E.run(E.MatrixForgetting(np.zeros(n), np.eye(n), B=np.sqrt(betas)[:, None, None] * np.eye(n)), phis, ys)
    printed = E.run(E.MatrixForgetting(np.zeros(n), np.eye(n), B=betas[:, None, None] * np.eye(n)), phis, ys)
    tol = tolerance(K, np.linalg.inv(vrf_sq.P[-1]))
    th, P = vrf_minimiser(np.zeros(n), np.eye(n), phis, ys, betas)  # (4.5)
    assert np.allclose(root.theta[-1], th, rtol=tol, atol=tol) and np.allclose(root.P[-1], P, rtol=tol, atol=tol)
    assert np.allclose(root.theta, vrf.theta, rtol=tol, atol=tol)
    assert np.allclose(printed.theta, vrf_sq.theta, rtol=tol, atol=tol)
    assert np.linalg.norm(printed.theta[-1] - vrf.theta[-1]) > 1e6 * tol


def test_vdf_forgets_only_excited_directions():
    lam, K = 0.9, 40
    phis = np.zeros((K, 1, 2))
    phis[:, 0, 0] = 1.0  # only e_1 is ever excited
    ys = np.ones((K, 1))
    vdf = E.run(E.MatrixForgetting(np.zeros(2), np.eye(2), B=VDF(lam, eps=1e-8)), phis, ys)
    crf = E.run(E.CRF(np.zeros(2), np.eye(2), lam), phis, ys)
    assert np.allclose(vdf.P[:, 1, 1], 1.0) and np.allclose(crf.P[-1, 1, 1], lam**-K)
    assert np.allclose(vdf.theta, crf.theta)  # the excited direction is CRF's
    ev = np.linalg.eigvalsh(vdf.B)
    assert np.allclose(np.sort(ev, axis=-1), [1.0, lam**-0.5])
    # every direction excited: VDF is CRF, and VRDF with beta = 1/lam is VDF
    rng = np.random.default_rng(9)
    phis, ys = rng.standard_normal((K, 2, 3)), rng.standard_normal((K, 2))
    a = E.run(E.MatrixForgetting(np.zeros(3), np.eye(3), B=VDF(lam, eps=1e-8)), phis, ys)
    b = E.run(E.CRF(np.zeros(3), np.eye(3), lam), phis, ys)
    c = E.run(E.MatrixForgetting(np.zeros(3), np.eye(3), B=VRDF(1 / lam, eps=1e-8)), phis, ys)
    tol = tolerance(K, np.linalg.inv(b.P[-1]))
    assert np.allclose(a.theta, b.theta, rtol=tol, atol=tol) and np.allclose(c.theta, a.theta, rtol=tol, atol=tol)


def test_vrdf_with_a_forgetting_law_reports_beta():
    rng = np.random.default_rng(11)
    K, law = 80, WindowedResidual(eta=1.0, gamma=1.0, tau=5)
    phis, ys = rng.standard_normal((K, 1, 2)), 3.0 * rng.standard_normal((K, 1))
    t = E.run(E.MatrixForgetting(np.zeros(2), np.eye(2), B=VRDF(law, eps=1e-8)), phis, ys)
    s, betas = law.start(None), []
    for k in range(K):  # replay the law on the recorded residuals
        b, s = law(s, k, t.residual[k])
        betas.append(float(b))
    assert np.allclose(t.beta, betas) and np.any(t.beta > 1.0)
    ev = np.sort(np.linalg.eigvalsh(t.B), axis=-1)
    assert np.allclose(ev[np.arange(K), -1], np.sqrt(t.beta))


@pytest.mark.parametrize("form", ["theorem7", "corollary2"])
def test_batch_equals_separate_objects(form):
    rng = np.random.default_rng(12)
    Bt, n, K, p = 3, 3, 30, 2
    theta0 = rng.standard_normal((Bt, n))
    P0 = np.stack([np.diag(rng.uniform(0.5, 2.0, n)) for _ in range(Bt)])
    Bs = np.stack([[random_orthogonal_scaled(rng, n) for _ in range(Bt)] for _ in range(K)])  # (K, Bt, n, n)
    phis, ys = rng.standard_normal((K, Bt, p, n)), rng.standard_normal((K, Bt, p))
    batch = E.run(E.MatrixForgetting(theta0, P0, B=Bs, form=form), phis, ys)
    rule = E.run(E.MatrixForgetting(theta0, P0, B=VDF(0.9, eps=0.5), form=form), phis, ys)
    for b in range(Bt):
        one = E.run(E.MatrixForgetting(theta0[b], P0[b], B=Bs[:, b], form=form), phis[:, b], ys[:, b])
        one_rule = E.run(E.MatrixForgetting(theta0[b], P0[b], B=VDF(0.9, eps=0.5), form=form), phis[:, b], ys[:, b])
        tol = tolerance(K, np.linalg.inv(one.P[-1]))
        assert np.allclose(one.theta, batch.theta[:, b], rtol=tol, atol=tol)
        assert np.allclose(one.P, batch.P[:, b], rtol=tol, atol=tol * np.abs(one.P).max())
        assert np.allclose(one_rule.theta, rule.theta[:, b], rtol=tol, atol=tol)
        if form == "theorem7":
            assert np.array_equal(one.rank_R, batch.rank_R[:, b])


def test_per_step_weights_as_a_callable():
    rng = np.random.default_rng(13)
    theta0, P0, phis, ys, Bs, Qs, ref = scenario(13, p=2, K=20, singular=(8,), weighted=True)
    t = E.run(E.MatrixForgetting(theta0, P0, B=lambda k: Bs[k], Q=lambda k: Qs[k]), phis, ys)
    tol = mf_tolerance(ref, Bs, 19)
    assert np.allclose(t.theta[1:], np.array(ref.thetas[1:]), rtol=tol, atol=tol)
    del rng


def test_singular_B_k_is_rejected_and_state_kept():
    with pytest.raises(SingularMatrixError) as info:
        E.MatrixForgetting(np.zeros(2), np.eye(2), B=np.diag([1.0, 0.0]))
    assert info.value.argument == "B"
    Bs = np.stack([np.eye(2), np.eye(2), [[1.0, 2.0], [0.5, 1.0]]])  # det = 0 at k = 2
    est = E.MatrixForgetting(np.zeros(2), np.eye(2), B=Bs)
    est.update([1.0, 0.0], 1.0)
    est.update([0.0, 1.0], 1.0)
    theta, P, R = est.theta.copy(), est.P.copy(), est.R
    with pytest.raises(SingularMatrixError) as info:
        est.update([1.0, 1.0], 1.0)
    assert info.value.argument == "B_k" and "k=2" in str(info.value)
    assert est.k == 2 and np.array_equal(est.theta, theta) and np.array_equal(est.P, P)
    assert np.array_equal(est.R, R)


@pytest.mark.parametrize(
    "kwargs, error, argument",
    [
        ({"B": np.full((2, 2), np.nan)}, NonFiniteError, "B"),
        ({"B": np.eye(3)}, ShapeError, "B"),
        ({"B": np.eye(2), "Q": [[1.0, 0.0], [0.0, -1.0]]}, NotPositiveDefiniteError, "Q"),
        ({"B": np.eye(2), "Q": [[1.0, 2.0]]}, ShapeError, "Q"),
        ({"B": np.eye(2), "form": "lemma"}, InputError, "form"),
        ({"B": np.eye(2), "rank_tol": -1.0}, ParameterRangeError, "rank_tol"),
    ],
)
def test_bad_construction_names_the_argument(kwargs, error, argument):
    with pytest.raises(error) as info:
        E.MatrixForgetting(np.zeros(2), np.eye(2), **kwargs)
    assert info.value.argument == argument and isinstance(info.value, ValueError)


@pytest.mark.parametrize(
    "make, error, argument",
    [
        (lambda: VDF(1.5, eps=1e-8), ParameterRangeError, "lam"),
        (lambda: VDF(0.9, eps=0.0), ParameterRangeError, "eps"),
        (lambda: VRDF(-1.0, eps=1e-8), ParameterRangeError, "beta"),
    ],
)
def test_bad_rules_name_the_argument(make, error, argument):
    with pytest.raises(error) as info:
        make()
    assert info.value.argument == argument


@pytest.mark.parametrize(
    "B, Q, phi, error, argument",
    [
        (lambda k: np.full((2, 2), np.inf), None, [1.0, 0.0], NonFiniteError, "B_k"),
        (VRDF(lambda k: -1.0, eps=1e-8), None, [1.0, 0.0], ParameterRangeError, "beta_k"),
        (np.eye(2), lambda k: -np.eye(1), [1.0, 0.0], NotPositiveDefiniteError, "Q_k"),
        (np.eye(2), np.eye(2), [1.0, 0.0], ShapeError, "Q"),  # Q for p = 2, phi with p = 1
    ],
)
def test_bad_per_step_values_are_rejected_and_state_kept(B, Q, phi, error, argument):
    est = E.MatrixForgetting(np.zeros(2), np.eye(2), B=B, Q=Q)
    with pytest.raises(error) as info:
        est.update(phi, 1.0)
    assert info.value.argument == argument
    assert est.k == 0 and np.array_equal(est.theta, np.zeros(2)) and np.array_equal(est.P, np.eye(2))

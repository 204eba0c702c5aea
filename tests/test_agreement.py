"""The agreement model: predicted tolerances hold for correct code, catch injected errors at the
step they occur, follow the working precision and the conditioning, and decide laws and rules
with their thresholds."""

from __future__ import annotations

import math

import numpy as np
import pytest

import estimators as E
from estimators.forgetting import SaturatedResidual, WindowedResidual
from estimators.matrix import VDF
from oracles.conformance import agreement as A
from oracles.conformance.cases import Case, solve_reference
from oracles.numerics import reference as R
from oracles.numerics.backends import ArbBackend

U64, U32 = 2.0**-53, 2.0**-24


def crf_case(seed=0, n=3, p=1, K=40, lam=0.95, cond=1e4, scale=1.0):
    rng = np.random.default_rng(seed)
    Q, _ = np.linalg.qr(rng.standard_normal((n, n)))
    P0 = (Q * np.logspace(-math.log10(cond), 0, n)) @ Q.T
    P0 = 0.5 * (P0 + P0.T)
    phis = scale * rng.standard_normal((K, p, n))
    ys = phis @ rng.standard_normal(n) + 0.1 * rng.standard_normal((K, p))
    return Case("crf", rng.standard_normal(n), P0, phis, ys, {"lam": lam})


def fast(case):
    return E.run(E.CRF(case.theta0, case.P0, case.params["lam"]), case.phis, case.ys)


class Float32CRF:
    """(3.3)-(3.4) transcribed in float32."""

    def __init__(self, theta0, P0, lam):
        self.theta = np.asarray(theta0, np.float32)
        self.P = np.asarray(P0, np.float32)
        self.lam = np.float32(lam)

    def update(self, phi, y):
        phi, y = np.asarray(phi, np.float32), np.asarray(y, np.float32)
        e = y - phi @ self.theta
        G = self.P @ phi.T
        S = self.lam * np.eye(phi.shape[0], dtype=np.float32) + phi @ G
        K = G @ np.linalg.inv(S)
        self.theta = self.theta + K @ e
        P = (self.P - K @ G.T) / self.lam
        self.P = (0.5 * (P + P.T)).astype(np.float32)
        return {"residual": e}


def test_unit_roundoff_of_the_ieee_formats():
    assert A.unit_roundoff(np.zeros(2)) == U64
    assert A.unit_roundoff(np.zeros(2, np.float32)) == U32
    assert A.unit_roundoff(np.float16) == 2.0**-11
    assert A.unit_roundoff("binary32") == U32 and A.precision_name(U32) == "binary32"
    assert A.unit_roundoff(np.zeros(2, int)) == U64  # integers and objects count as binary64


def test_the_reference_is_held_to_about_106_bits_in_double_double():
    case = crf_case(K=8)
    exact = R.run(R.CRF(case.theta0, case.P0, case.params["lam"], backend="exact"), case.phis, case.ys)
    arb = R.run(R.CRF(case.theta0, case.P0, case.params["lam"], backend=ArbBackend(prec=200)), case.phis, case.ys)
    for tr in (A.exact_trajectory(exact), A.exact_trajectory(arb)):
        for k in range(9):
            q = [exact.backend.to_fraction(x) for x in exact.theta[k]]
            got = [tr.theta[k, i] + tr.theta_lo[k, i] for i in range(3)]
            assert max(abs(float(a - b)) for a, b in zip(q, got)) <= 2.0**-100 * max(1.0, max(abs(float(x)) for x in q))
    assert A.exact_trajectory(exact).theta_rad.max() == 0 and A.exact_trajectory(arb).theta_rad.max() > 0


@pytest.mark.parametrize("p", [1, 2])
def test_float64_crf_is_within_tolerance_and_an_injected_error_is_caught_at_its_step(p):
    case = crf_case(p=p)
    rr = solve_reference(case, U64)
    assert rr.status == "ok"
    f = fast(case)
    ag = A.compare(f.theta, f.P, rr.exact, rr.prediction)
    assert ag.verdict == "pass" and ag.checked == case.steps + 1 and 0 < ag.max_ratio < 1
    assert np.all(ag.lre_theta >= 9)
    theta = f.theta.copy()
    k = 17
    theta[k] += 3 * rr.prediction.tol_theta[k] * np.eye(case.n)[0]  # three tolerances at one step
    bad = A.compare(theta, f.P, rr.exact, rr.prediction)
    assert bad.verdict == "fail" and bad.first_failure == k and bad.failed_part == "theta"
    assert 2.5 < bad.ratio[k] < 4.0
    P = f.P.copy()
    P[k] += 2 * rr.prediction.tol_P[k] * np.eye(case.n)  # Frobenius error 2 sqrt(n) tolerances
    bad = A.compare(f.theta, P, rr.exact, rr.prediction)
    assert bad.first_failure == k and bad.failed_part == "P"


def test_the_tolerance_follows_the_working_precision():
    case = crf_case(seed=3, p=2, K=30, cond=1e2)
    cand = Float32CRF(case.theta0, case.P0, case.params["lam"])
    th, Ps = [cand.theta.astype(float)], [cand.P.astype(float)]
    for phi, y in zip(case.phis, case.ys):
        cand.update(phi, y)
        th.append(cand.theta.astype(float))
        Ps.append(cand.P.astype(float))
    th, Ps = np.array(th), np.array(Ps)
    r32, r64 = solve_reference(case, U32), solve_reference(case, U64)
    ok = A.compare(th, Ps, r32.exact, r32.prediction)
    assert ok.verdict == "pass" and ok.checked == case.steps + 1
    assert A.compare(th, Ps, r64.exact, r64.prediction).verdict == "fail"  # held to binary64, it fails
    ratio = r32.prediction.tol_theta[5:] / r64.prediction.tol_theta[5:]
    assert np.all(ratio > 2.0**29 * 0.9)  # u grows by 2^29 (and inputs are rounded)


def test_forgetting_contracts_the_accumulated_error_and_conditioning_enlarges_it():
    long = crf_case(seed=4, n=2, K=800, lam=0.9, cond=1.0)
    pred = solve_reference(long, U64).prediction
    rel = pred.tol_theta / np.maximum(1e-300, np.abs(solve_reference(long, U64).exact.theta).max())
    assert rel[800] < 3 * rel[100]  # lam = 0.9: geometric, not linear, accumulation
    well = solve_reference(crf_case(seed=5, cond=1.0), U64).prediction
    ill = solve_reference(crf_case(seed=5, cond=1e8), U64).prediction
    # the same absolute rounding is a 1e8 times larger relative error along the small eigenvalues
    assert ill.loewner[1] > 1e5 * well.loewner[1] and ill.kappa_P[0] > 1e7


def test_huge_regressors_put_the_covariance_beyond_working_precision_not_in_error():
    # n = 1, phi = 1e8: P_1 = P_0 lam / (lam + 1e16 P_0) loses every digit in covariance form; the
    # estimator reports P_1 not positive definite, which the model says is legitimate there
    from oracles.conformance.trace import evaluate

    case = crf_case(seed=6, n=1, K=5, lam=0.99, cond=1.0, scale=1e8)
    rr = solve_reference(case, U64)
    assert rr.prediction.verifiable_steps <= 2 and "beyond working precision" in rr.prediction.reason
    out = evaluate(lambda th, P, lam: E.CRF(th, P, lam), case)
    assert out.status == "beyond-precision", out.message


def test_lre_is_digits_of_agreement_capped_at_the_precision():
    assert A.lre(np.array([1e-10]), np.array([1.0]), U64)[0] == pytest.approx(10.0)
    assert A.lre(np.array([0.0]), np.array([1.0]), U64)[0] == pytest.approx(-math.log10(U64))
    assert A.lre(np.array([2.0]), np.array([1.0]), U64)[0] == 0.0


# -- laws and rules -----------------------------------------------------------------------------------
def test_a_windowed_law_at_its_threshold_accepts_either_branch():
    # tau = 1, residual 1 at step 0: E_tau^2 = 1 = threshold^2 exactly, so E_tau > 1 is a tie
    law = WindowedResidual(eta=0.5, gamma=2.0, tau=1, threshold=1.0)
    theta = np.zeros((1, 1))
    phis, ys = np.ones((1, 1, 1)), np.ones((1, 1))
    for beta in (1.0, 1.5):
        lc = A.check_law(law, theta, phis, ys, np.array([beta]), U64)
        assert lc.ok and lc.ambiguous[0]
    lc = A.check_law(law, theta, phis, ys, np.array([1.25]), U64)
    assert not lc.ok and lc.first_bad == 0
    clear = WindowedResidual(eta=0.5, gamma=2.0, tau=1, threshold=0.5)  # E = 1 > 0.5: active
    assert A.check_law(clear, theta, phis, ys, np.array([1.5]), U64).ok
    assert not A.check_law(clear, theta, phis, ys, np.array([1.0]), U64).ok


def test_the_law_check_uses_the_candidates_own_residuals():
    rng = np.random.default_rng(7)
    phis, ys = rng.standard_normal((30, 1, 3)), rng.standard_normal((30, 1))
    law = SaturatedResidual(eta=1.0, gamma=0.7)
    f = E.run(E.VRF(np.zeros(3), np.eye(3), law), phis, ys)
    assert A.check_law(law, f.theta, phis, ys, f.beta, U64).ok
    wrong = f.beta * (1 + 1e-12)
    assert not A.check_law(law, f.theta, phis, ys, wrong, U64).ok


def test_vdf_matrices_are_checked_against_the_rule_on_the_candidates_covariance():
    rng = np.random.default_rng(8)
    phis = rng.standard_normal((25, 1, 3))
    phis[10:] *= np.array([1.0, 1.0, 0.0])  # loss of excitation along e_3
    ys = rng.standard_normal((25, 1))
    rule = VDF(lam=0.9, eps=1e-3)
    P0 = np.diag([1.0, 2.0, 3.0])
    f = E.run(E.MatrixForgetting(np.zeros(3), P0, B=rule), phis, ys)
    assert A.check_rule(rule, f.P, phis, f.B, U64).ok
    inverted = np.array([np.linalg.inv(B) for B in f.B])
    rc = A.check_rule(rule, f.P, phis, inverted, U64)
    assert not rc.ok and rc.first_bad == 0 and "excited" in rc.detail


def test_a_repeated_eigenvalue_with_mixed_excitation_is_ambiguous_not_an_error():
    # P = I: every orthonormal basis is an eigenbasis; phi = e_1 excites one direction of it
    rule = VDF(lam=0.81, eps=0.5)
    P, phi = np.eye(2)[None], np.array([[[1.0, 0.0]]])
    f = 1 / 0.9
    for B in (np.diag([f, 1.0]), np.eye(2), np.diag([f, f])):  # some basis's choice, or none
        rc = A.check_rule(rule, P, phi, B[None], U64)
        assert rc.ok and rc.ambiguous[0]
    rc = A.check_rule(rule, P, phi, np.diag([f, 2.0])[None], U64)
    assert not rc.ok  # 2 is neither 1 nor 1/sqrt(lam)

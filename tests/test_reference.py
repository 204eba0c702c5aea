"""The reference estimators: enclosure of the exact recursion, agreement with float64, specialisations,
forgetting laws in a backend, matrix-forgetting rules, certification, and bad input."""

from __future__ import annotations

import math
from fractions import Fraction as F

import numpy as np
import pytest

import estimators as E
from estimators.errors import (
    InfeasibleParametersError,
    InputError,
    NonFiniteError,
    NotPositiveDefiniteError,
    ParameterRangeError,
    ShapeError,
    SingularMatrixError,
)
from estimators.forgetting import ResidualPower, SaturatedResidual, WindowedResidual
from oracles.numerics import reference as R
from oracles.numerics.backends import ArbBackend, PrecisionNotReached, UndecidableError

EPS = np.finfo(float).eps
ARB = ArbBackend(prec=53)


def problem(seed: int, n: int = 3, K: int = 10, p: int = 1):
    rng = np.random.default_rng(seed)
    return (
        rng.standard_normal(n),
        np.diag(rng.uniform(0.5, 2.0, n)),
        rng.standard_normal((K, p, n)),
        rng.standard_normal((K, p)),
    )


def float_tolerance(P_float: np.ndarray, steps: int) -> float:
    """Forward-error scale of a float64 recursion: 50 eps * steps * max_k cond(P_k)."""
    return 50 * EPS * max(steps, 1) * max(np.linalg.cond(P) for P in P_float)


def close(ref_traj, theta, P=None, tol=None):
    tol = float_tolerance(ref_traj.P_float, ref_traj.steps) if tol is None else tol
    scale = max(1.0, np.abs(ref_traj.theta_float).max())
    assert np.abs(ref_traj.theta_float - theta).max() <= tol * scale
    if P is not None:
        assert np.abs(ref_traj.P_float - P).max() <= tol * np.abs(ref_traj.P_float).max()


# -- enclosure and agreement across backends -----------------------------------------------------
REFS = {
    "crf": lambda th, P, bk: R.CRF(th, P, "0.9", backend=bk),
    "vrf": lambda th, P, bk: R.VRF(th, P, ["1.5", "1", "2", "0.8", "1.25", "3", "1", "1.1"], backend=bk),
    "rls": lambda th, P, bk: R.RLS(th, P, backend=bk),
    "mrls": lambda th, P, bk: R.MRLS(
        th, P, alpha="1/2", gamma="1.01", beta="0.01", delta="0.01", eps="0.99", check_feasible=False, backend=bk
    ),
    "efra": lambda th, P, bk: R.EFRA(
        th, P, alpha="1/2", gamma="1/4", beta="1/100", delta="1/10", check_feasible=False, backend=bk
    ),
    "matrix": lambda th, P, bk: R.MatrixForgetting(
        th, P, B=[[F(5, 4), F(1, 8), 0], [0, F(9, 8), 0], [0, 0, 1]], backend=bk
    ),
    "sgd": lambda th, P, bk: R.SGD(th, "1/4", window=1, backend=bk),
}


@pytest.mark.parametrize("name", sorted(REFS))
def test_arb_encloses_and_mpmath_approximates_the_exact_recursion(name):
    th0, P0, phis, ys = problem(1, K=5 if name in ("mrls", "efra") else 8)
    phis = phis[:, 0]
    ys = ys[:, 0]
    exact = R.run(REFS[name](th0, P0, "exact"), phis, ys)
    arb = R.run(REFS[name](th0, P0, ArbBackend(prec=200)), phis, ys)
    mp = R.run(REFS[name](th0, P0, "mpmath"), phis, ys)  # 50 digits
    for k in range(exact.steps + 1):
        assert all(ARB.encloses(a, q) for a, q in zip(arb.theta[k], exact.theta[k]))
        ex = [exact.backend.to_fraction(q) for q in exact.theta[k]]
        mpv = [mp.backend.to_fraction(q) for q in mp.theta[k]]
        assert max(abs(a - b) for a, b in zip(ex, mpv)) <= F(1, 10**40) * max(1, max(abs(q) for q in ex))
        if exact.P is not None:
            assert all(ARB.encloses(a, q) for ra, rq in zip(arb.P[k], exact.P[k]) for a, q in zip(ra, rq))
    assert arb.rel_radius() < 1e-40


def test_decimal_strings_and_rationals_are_exact_and_floats_are_their_binary_value():
    th0, P0, phis, ys = problem(2)
    dec = R.CRF(th0, P0, "0.99", backend="exact")
    rat = R.CRF(th0, P0, F(99, 100), backend="exact")
    flt = R.CRF(th0, P0, 0.99, backend="exact")
    assert dec.lam == rat.lam and flt.lam != rat.lam and ARB.encloses(ARB.num(0.99), F(0.99))
    for est in (dec, rat, flt):
        R.run(est, phis, ys)
    assert dec.theta == rat.theta != flt.theta


@pytest.mark.parametrize("p", [1, 2])
def test_reference_agrees_with_the_fast_estimators_within_the_float_error_model(p):
    # The reference runs are certified (relative radius <= 1e-20 at every step): at a fixed
    # precision, ball arithmetic loses ~1-3 bits per step of a forgetting recursion (wrapping),
    # so an uncertified 50-digit midpoint can be far less accurate than it looks.
    th0, P0, phis, ys = problem(3, n=4, K=60, p=p)
    laws = [
        np.linspace(0.9, 1.3, 60),
        SaturatedResidual(1.0, 1.0),
        WindowedResidual(1.0, 5.0, 3),
        ResidualPower(0.1, 2.0),
    ]
    cases = [
        (lambda b: R.CRF(th0, P0, 0.95, backend=b), E.CRF(th0, P0, 0.95)),
        (lambda b: R.RLS(th0, P0, backend=b), E.RLS(th0, P0)),
    ] + [((lambda b, law=law: R.VRF(th0, P0, law, backend=b)), E.VRF(th0, P0, law)) for law in laws]
    for make, fast in cases:
        r = R.certify_run(make, phis, ys, target=1e-20).trajectory
        f = E.run(fast, phis, ys)
        close(r, f.theta, f.P)
        for key in set(r.extras) & set(f.extras):
            assert np.allclose(r.extra_float(key), f.extras[key], rtol=1e-9, atol=1e-12)


def test_an_uncertified_run_says_how_wide_it_is():
    th0, P0, phis, ys = problem(3, n=4, K=60)
    r = R.run(R.VRF(th0, P0, SaturatedResidual(1.0, 1.0)), phis, ys)  # 177 bits, beta_k up to 2
    c = R.certify_run(lambda b: R.VRF(th0, P0, SaturatedResidual(1.0, 1.0), backend=b), phis, ys, target=1e-20)
    err = np.abs(r.theta_float - c.trajectory.theta_float).max(axis=1)
    assert np.all(err <= np.abs(r.theta_rad).max(axis=1) + 1e-20)  # the midpoint is off by at most the radius
    assert r.rel_radius() > 1e-20 and c.prec > r.backend.prec


def efra_float(th, P, phis, ys, alpha, gamma, beta, delta):
    """(3.9)-(3.10) transcribed in float64 (with P phi^T phi P), independent of both implementations."""
    out = [th]
    for phi, y in zip(phis, ys):
        g = P @ phi
        s = 1 + phi @ g
        th = th + alpha / s * g * (y - phi @ th)
        P = (1 + gamma) * P - alpha / s * np.outer(g, g) + beta * np.eye(len(th)) - delta * P @ P
        out.append(th)
    return np.array(out)


def mrls_float(th, P, phis, ys, alpha, gamma, beta, delta, eps, eta):
    out = [th]
    for phi, y in zip(phis, ys):
        phi = np.atleast_2d(phi)
        S = eps * np.eye(phi.shape[0]) + phi @ P @ phi.T
        G = P @ phi.T
        th = th + eta * G @ np.linalg.solve(S, np.atleast_1d(y) - phi @ th)
        P = gamma * P - alpha * G @ np.linalg.solve(S, G.T) + beta * np.eye(len(th)) - delta * P @ P
        out.append(th)
    return np.array(out)


def test_efra_and_mrls_against_float_transcriptions_of_the_printed_equations():
    th0, P0, phis, ys = problem(4, n=3, K=80)
    sig, nu = (float(ARB.to_float(v)) for v in R.efra.bounds(0.5, 0.25, 0.01, 0.1))
    P0e = np.eye(3) * (sig + nu) / 2
    r = R.run(R.EFRA(th0, P0e, alpha=0.5, gamma=0.25, beta=0.01, delta=0.1), phis[:, 0], ys[:, 0])
    close(r, efra_float(th0, P0e, phis[:, 0], ys[:, 0], 0.5, 0.25, 0.01, 0.1))
    lo, hi = R.mrls.sigma(0.5, 1.01, 0.01, 0.01), R.mrls.sigma(0, 1.01, 0.01, 0.01)
    P0m = np.eye(3) * (ARB.to_float(lo) + ARB.to_float(hi)) / 2
    r = R.run(R.MRLS(th0, P0m, alpha=0.5, gamma=1.01, beta=0.01, delta=0.01, eps=0.9, eta=1.1), phis, ys)
    close(r, mrls_float(th0, P0m, phis, ys, 0.5, 1.01, 0.01, 0.01, 0.9, 1.1))
    for fast_name in ("EFRA", "MRLS"):
        if not hasattr(E, fast_name):
            continue
        fast = (
            E.EFRA(th0, P0e, alpha=0.5, gamma=0.25, beta=0.01, delta=0.1)
            if fast_name == "EFRA"
            else E.MRLS(th0, P0m, alpha=0.5, gamma=1.01, beta=0.01, delta=0.01, eps=0.9, eta=1.1)
        )
        ref = (
            R.EFRA(th0, P0e, alpha=0.5, gamma=0.25, beta=0.01, delta=0.1)
            if fast_name == "EFRA"
            else R.MRLS(th0, P0m, alpha=0.5, gamma=1.01, beta=0.01, delta=0.01, eps=0.9, eta=1.1)
        )
        data = (phis[:, 0], ys[:, 0]) if fast_name == "EFRA" else (phis, ys)
        close(R.run(ref, *data), E.run(fast, *data).theta)


def test_efra_covariance_stays_within_its_bounds_when_feasible():
    # EFRA theorem (i): sigma I <= P_k <= nu I, decided on the certified balls.
    th0, P0, phis, ys = problem(5, n=2, K=40)
    b = ArbBackend(prec=200)
    with b.scope():
        sig, nu = R.efra.bounds("1/2", "1/4", "1/100", "1/10", backend=b)
        ref = R.EFRA(th0, np.eye(2) * 0.5, alpha="1/2", gamma="1/4", beta="1/100", delta="1/10", backend=b)
        traj = R.run(ref, phis[:, 0] * 10, ys[:, 0])
        for P in traj.P_matrices:
            assert b.is_positive_definite(b.sub(P, b.scale(sig, b.eye(2))))
            assert b.is_positive_definite(b.sub(b.scale(nu, b.eye(2)), P))


# -- specialisations (exact equalities) ----------------------------------------------------------
def test_crf_equals_vrf_with_inverse_rate_equals_matrix_forgetting_with_scalar_B_exactly():
    th0, P0, phis, ys = problem(6, K=8, p=2)
    lam = F(9, 16)
    B = [[F(4, 3) if i == j else 0 for j in range(3)] for i in range(3)]  # lam^(-1/2) I
    crf = R.run(R.CRF(th0, P0, lam, backend="exact"), phis, ys)
    vrf = R.run(R.VRF(th0, P0, 1 / lam, backend="exact"), phis, ys)
    mat = R.run(R.MatrixForgetting(th0, P0, B=B, backend="exact"), phis, ys)
    assert crf.theta == vrf.theta == mat.theta and crf.P == vrf.P == mat.P
    assert set(mat.extras["rank_R"]) == {3}


def test_vrf_is_matrix_forgetting_with_sqrt_beta_not_beta():
    # Section 6.5 prints B_k = beta_k I for VRF; (6.19) then gives L_k = beta_k^2 P_k, not (6.25).
    th0, P0, phis, ys = problem(7, K=6)
    vrf = R.run(R.VRF(th0, P0, 4, backend="exact"), phis, ys)
    root = R.run(R.MatrixForgetting(th0, P0, B=2 * np.eye(3), backend="exact"), phis, ys)
    printed = R.run(R.MatrixForgetting(th0, P0, B=4 * np.eye(3), backend="exact"), phis, ys)
    assert vrf.theta == root.theta and vrf.theta[1:] != printed.theta[1:]


def test_mrls_and_efra_reduce_to_rls_at_their_degenerate_parameters():
    th0, P0, phis, ys = problem(8, K=5)
    rls = R.run(R.RLS(th0, P0, backend="exact"), phis, ys)
    mrls = R.run(R.MRLS(th0, P0, alpha=1, gamma=1, beta=0, delta=0, check_feasible=False, backend="exact"), phis, ys)
    efra = R.run(
        R.EFRA(th0, P0, alpha=1, gamma=0, beta=0, delta=0, check_feasible=False, backend="exact"), phis[:, 0], ys[:, 0]
    )
    assert rls.theta == mrls.theta == efra.theta and rls.P == mrls.P == efra.P


# -- forgetting laws in the backend --------------------------------------------------------------
def test_forgetting_laws_are_evaluated_in_the_backend():
    e = ("3", "4")  # ||e|| = 5 exactly
    b = ArbBackend(prec=100)
    ex = R.Reference  # noqa: F841 (documentation: laws take tuples of backend numbers)
    with b.scope():
        en = tuple(b.num(x) for x in e)
        law = R.forgetting.as_reference_law(SaturatedResidual(2.0, 1.5))
        assert b.encloses(law.beta(b, None, 0, en)[0], 4)
        law = R.forgetting.as_reference_law(ResidualPower(0.5, 2.0))
        assert b.encloses(law.beta(b, None, 0, en)[0], F(27, 2))
        law = R.forgetting.as_reference_law(WindowedResidual(1.0, 5.0, 2))
        st = law.start(b)
        beta, st = law.beta(b, st, 0, (b.num(2),))  # E = sqrt(4/2)
        assert b.encloses(beta * 0 + (beta - 1) ** 2, 2)
        for _ in range(3):
            beta, st = law.beta(b, st, 1, (b.num(0),))
        assert b.encloses(beta, 1)


def test_an_activation_threshold_too_close_to_call_is_undecidable_not_guessed():
    # (4.29) with E_tau exactly at the threshold, given as decimals: exact decides (beta = 1),
    # Arb cannot, and certification reports it instead of guessing.
    law = WindowedResidual(eta=1.0, gamma=5.0, tau=1, threshold=0.1)
    phis, ys = [[1.0]], ["0.1"]
    ref = R.VRF([0], [[1]], beta=R.forgetting.WindowedResidual(1, 5, 1, "0.1"), backend="exact")
    assert R.run(ref, phis, ys).extras["beta"] == [1]
    with pytest.raises(UndecidableError):
        R.run(R.VRF([0], [[1]], beta=R.forgetting.WindowedResidual(1, 5, 1, "0.1")), phis, ys)
    with pytest.raises(PrecisionNotReached) as info:
        R.certify_run(
            lambda b: R.VRF([0], [[1]], beta=R.forgetting.WindowedResidual(1, 5, 1, "0.1"), backend=b),
            phis,
            ys,
            max_prec=512,
        )
    assert "UndecidableError" in info.value.reason
    del law


def test_a_law_the_reference_cannot_reproduce_is_refused():
    class Odd(E.forgetting.ForgettingLaw):
        def __call__(self, state, k, e):
            return 1.0, state

    with pytest.raises(TypeError):
        R.VRF(np.zeros(2), np.eye(2), Odd())


# -- matrix forgetting rules ---------------------------------------------------------------------
def vdf_float(th, P, phis, ys, lam, eps):
    """(6.28)-(6.30) with (6.19), (6.23)-(6.24), transcribed in float64 with numpy's eigh."""
    out = [th]
    for phi, y in zip(phis, ys):
        phi = np.atleast_2d(phi)
        w, U = np.linalg.eigh(P)
        psi = phi @ U
        d = np.where(np.linalg.norm(psi, axis=0) > eps, 1 / np.sqrt(lam), 1.0)
        B = U @ np.diag(d) @ U.T
        L = B @ P @ B.T
        P = L - L @ phi.T @ np.linalg.solve(np.eye(phi.shape[0]) + phi @ L @ phi.T, phi @ L)
        th = th + P @ phi.T @ (np.atleast_1d(y) - phi @ th)
        out.append(th)
    return np.array(out)


def test_vdf_reference_against_a_float_transcription_and_its_replay():
    rng = np.random.default_rng(9)
    n, K = 3, 30
    phis = np.zeros((K, n))
    phis[:, 0] = rng.standard_normal(K)  # only the first direction is excited: VDF forgets only there
    phis[::3, 1] = rng.standard_normal(len(phis[::3]))
    ys = rng.standard_normal(K)
    P0 = np.diag([1.0, 2.0, 3.0])
    traj = R.run(R.MatrixForgetting(np.zeros(n), P0, B=R.VDF(0.9, eps=1e-6)), phis, ys)
    close(traj, vdf_float(np.zeros(n), P0, phis, ys, 0.9, 1e-6), tol=1e-9)
    assert min(traj.extras["forget"]) < n  # some directions are not forgotten
    # replaying the recorded B_k gives the same trajectory, rigorously given those B_k
    replay = R.run(R.MatrixForgetting(np.zeros(n), P0, B=traj.extras["B"]), phis, ys)
    for a, b in zip(traj.theta_matrices, replay.theta_matrices):
        assert a.overlaps(b)


def test_vdf_at_a_repeated_eigenvalue_is_ill_defined_unless_the_basis_is_chosen():
    phis, ys = [[1.0, 1.0, 0.0]], [1.0]
    with pytest.raises(R.IllDefinedRuleError, match="eigenbasis"):
        R.run(R.MatrixForgetting(np.zeros(3), np.eye(3), B=R.VDF(0.9, eps=0.5)), phis, ys)
    traj = R.run(R.MatrixForgetting(np.zeros(3), np.eye(3), B=R.VDF(0.9, eps=0.5, on_ambiguous="basis")), phis, ys)
    assert traj.extras["ambiguous"] == [True]
    # when the test has one outcome on the whole eigenspace, B_k is basis-free
    traj = R.run(R.MatrixForgetting(np.zeros(3), np.eye(3), B=R.VDF(0.9, eps=5.0)), phis, ys)
    assert traj.extras["ambiguous"] == [False] and traj.extras["forget"] == [0]


def test_vrdf_with_a_forgetting_law():
    th0, P0, phis, ys = problem(10, K=20)
    P0 = np.diag([1.0, 2.0, 3.0])
    traj = R.run(R.MatrixForgetting(th0, P0, B=R.VRDF(SaturatedResidual(1.0, 1.0), eps=1e-8)), phis, ys * 3)
    beta = traj.extra_float("beta")
    assert np.all(beta >= 1) and np.all(beta <= 2)
    vrf = R.run(R.VRF(th0, P0, SaturatedResidual(1.0, 1.0)), phis, ys * 3)  # every direction excited
    assert np.allclose(traj.theta_float, vrf.theta_float, rtol=1e-30, atol=1e-30)


def test_matrix_forgetting_tracks_a_singular_R_k():
    # n = 1: R_0 = 3, R_1 = R_0 + A_0 / 4 - A_0 = 0 with A_0 = 4 (P0 = 1/3, phi_0 = 1, B_1 = 2)
    traj = R.run(
        R.MatrixForgetting([F(1, 2)], [[F(1, 3)]], B=[[[1]], [[2]], [[1]]], backend="exact"), [[1], [2], [1]], [1, 2, 3]
    )
    assert traj.extras["rank_R"] == [1, 0, 0] and traj.extras["Pi"][1] == ((0,),)
    # P_0 = 1/3 is not a dyadic number, so Arb's R_1 is a ball around 0: its rank is undecidable
    with pytest.raises(UndecidableError):
        R.run(R.MatrixForgetting([F(1, 2)], [[F(1, 3)]], B=[[[1]], [[2]], [[1]]]), [[1], [2], [1]], [1, 2, 3])
    mp = R.run(
        R.MatrixForgetting([F(1, 2)], [[F(1, 3)]], B=[[[1]], [[2]], [[1]]], backend="mpmath"),
        [[1], [2], [1]],
        [1, 2, 3],
    )  # rank by a relative pivot tolerance
    assert mp.extras["rank_R"] == [1, 0, 0]
    assert np.allclose(mp.theta_float, traj.theta_float, rtol=1e-30)


# -- SGD ------------------------------------------------------------------------------------------
def test_sgd_reference_against_the_printed_gradient_iteration():
    rng = np.random.default_rng(11)
    n, K = 3, 40
    x_star = np.array([1.0, -2.0, 0.5])
    phis = rng.standard_normal((K, 1, n))
    ys = phis @ x_star
    ref = R.run(R.SGD(np.zeros(n), R.InverseLambdaMax(1.0), window=2, weights=lambda k, i: [1, 2, 1][i]), phis, ys)
    x = np.zeros(n)
    xs = [x]
    for k in range(K):
        idx = range(k, max(k - 2, 0) - 1, -1)
        w = [1, 2, 1]
        A = sum(w[k - j] * phis[j].T @ phis[j] for j in idx)
        g = sum(w[k - j] * phis[j].T @ (ys[j] - phis[j] @ x) for j in idx)
        x = x + g / np.linalg.eigvalsh(A).max()
        xs.append(x)
    assert np.allclose(ref.theta_float, np.array(xs), rtol=1e-10, atol=1e-12)
    assert np.linalg.norm(ref.theta_float[-1] - x_star) < np.linalg.norm(x_star)
    exact = R.run(R.SGD(np.zeros(n), R.InverseLambdaMax(1), backend="exact"), phis[:5], ys[:5])  # rank 1: exact
    arb = R.run(R.SGD(np.zeros(n), R.InverseLambdaMax(1)), phis[:5], ys[:5])
    assert all(ARB.encloses(a, q) for ta, tq in zip(arb.theta, exact.theta) for a, q in zip(ta, tq))
    assert ref.extras["window"][:4] == [0, 1, 2, 2]
    if hasattr(E, "SGD"):
        fast = E.run(E.SGD(np.zeros(n), 0.05, window=2), phis, ys)
        close(R.run(R.SGD(np.zeros(n), 0.05, window=2), phis, ys), fast.theta, tol=1e-10)
    seq = R.run(
        R.SGD(np.zeros(n), "1/8", window=[0, 1, 1, 3, 0]),
        phis[:5],
        ys[:5],
    )
    assert seq.extras["window"] == [0, 1, 1, 3, 0]
    with pytest.raises(ParameterRangeError):
        R.run(R.SGD(np.zeros(n), "1/8", window=[0, 2]), phis[:2], ys[:2])  # l_1 = 2 > k


# -- certification -------------------------------------------------------------------------------
def test_certify_run_certifies_every_step():
    th0, P0, phis, ys = problem(12, n=3, K=200)
    c = R.certify_run(lambda b: R.CRF(th0, P0, 0.97, backend=b), phis, ys, target=1e-30)
    assert c.rel_radius <= 1e-30 and c.trajectory.rel_radius() <= 1e-30
    assert c.attempts[-1] == (c.prec, c.rel_radius) and c.trajectory.steps == 200


def test_certify_run_reports_the_widest_output_when_the_cap_is_too_low():
    th0, P0, phis, ys = problem(12, n=3, K=200)
    with pytest.raises(PrecisionNotReached) as info:
        R.certify_run(lambda b: R.VRF(th0, P0, 8.0, backend=b), phis, ys, target=1e-30, max_prec=160)
    assert info.value.prec == 160 and info.value.attempts


# -- bad input ------------------------------------------------------------------------------------
@pytest.mark.parametrize(
    "make, error, argument",
    [
        (lambda: R.CRF([0.0, math.nan], np.eye(2), 0.9), NonFiniteError, "theta0"),
        (lambda: R.CRF([0.0, "1+1"], np.eye(2), 0.9), InputError, "theta0"),
        (lambda: R.CRF([0.0, 0.0], np.eye(3), 0.9), ShapeError, "P0"),
        (lambda: R.CRF([0.0, 0.0], -np.eye(2), 0.9), NotPositiveDefiniteError, "P0"),
        (lambda: R.CRF([0.0, 0.0], [[1, 2], [0, 1]], 0.9), NotPositiveDefiniteError, "P0"),
        (lambda: R.CRF([0.0, 0.0], np.eye(2), "1.5"), ParameterRangeError, "lam"),
        (lambda: R.CRF([0.0, 0.0], np.eye(2), 0), ParameterRangeError, "lam"),
        (lambda: R.VRF([0.0, 0.0], np.eye(2), [1.0, -1.0]), ParameterRangeError, "beta"),
        (lambda: R.MatrixForgetting([0.0, 0.0], np.eye(2), B=[[1, 2], [2, 4]]), SingularMatrixError, "B"),
        (
            lambda: R.EFRA([0.0, 0.0], np.eye(2), alpha=0.5, gamma=0.25, beta=1.0, delta=1.0),
            InfeasibleParametersError,
            "alpha",
        ),
        (
            lambda: R.EFRA([0.0, 0.0], 10 * np.eye(2), alpha=0.5, gamma=0.25, beta=0.01, delta=0.1),
            InfeasibleParametersError,
            "P0",
        ),
        (
            lambda: R.MRLS([0.0, 0.0], np.eye(2), alpha=0.5, gamma=1.4, beta=1.0, delta=1.0),
            InfeasibleParametersError,
            "gamma",
        ),
        (lambda: R.SGD([0.0, 0.0], -1.0), ParameterRangeError, "mu"),
        (lambda: R.SGD([0.0, 0.0], 1.0, window=-1), ParameterRangeError, "window"),
    ],
)
def test_bad_input_raises_a_typed_error_naming_the_argument(make, error, argument):
    with pytest.raises(error) as info:
        make()
    assert info.value.argument == argument and isinstance(info.value, ValueError)


def test_infeasible_parameters_name_the_hypothesis():
    with pytest.raises(InfeasibleParametersError) as info:
        R.MRLS([0.0], [[1.0]], alpha=0.5, gamma=1.4, beta=1.0, delta=1.0)
    assert info.value.hypothesis.startswith("(3.12)")
    assert R.mrls.feasibility(0.5, 1.01, 0.01, 0.01, backend="exact") == []
    assert R.efra.feasibility(0.5, 0.25, 1.0, 1.0) == ["(3.5) (alpha - gamma)^2 + 4*beta*delta < (1 - alpha)^2"]


@pytest.mark.parametrize(
    "phi, y, error",
    [
        ([1.0, np.inf], 1.0, NonFiniteError),
        ([1.0, 2.0, 3.0], 1.0, ShapeError),
        ([[1.0, 0.0]], [1.0, 2.0], ShapeError),
        ([1.0, "x"], 1.0, InputError),
    ],
)
def test_a_rejected_update_leaves_the_state(phi, y, error):
    ref = R.CRF([0, 0], np.eye(2), "0.9", backend="exact")
    with pytest.raises(error):
        ref.update(phi, y)
    assert ref.k == 0 and ref.theta == (0, 0)


def test_beta_k_not_positive_from_a_callable_is_rejected_and_state_kept():
    ref = R.VRF([0, 0], np.eye(2), beta=lambda k: 1 if k == 0 else -1, backend="exact")
    ref.update([1, 0], 1)
    state = (ref.theta, ref.P)
    with pytest.raises(ParameterRangeError) as info:
        ref.update([0, 1], 1)
    assert info.value.argument == "beta_k" and (ref.theta, ref.P) == state and ref.k == 1


def test_single_output_efra_refuses_p_2():
    ref = R.EFRA([0, 0], np.eye(2) * 0.5, alpha=0.5, gamma=0.25, beta=0.01, delta=0.1)
    with pytest.raises(ShapeError):
        ref.update([[1, 0], [0, 1]], [1, 1])


def test_float_views_and_radii():
    ref = R.CRF([0, 0], np.eye(2), "0.9")
    ref.update([1, 2], "0.3")
    assert ref.theta_float().shape == (2,) and ref.P_float().shape == (2, 2)
    assert np.all(ref.theta_rad() > 0) and ref.rel_radius() < 1e-45
    assert isinstance(ref.theta, tuple) and len(ref.P) == 2
    assert R.CRF([0, 0], np.eye(2), "0.9", backend="exact").theta_rad().tolist() == [0.0, 0.0]


def test_efra_printed_reading_and_matrix_forgetting_corollary2_form():
    # (3.10) as printed, ||phi||^2 P_k^2, against the outer-product reading; equal for n = 1
    th0, P0, phis, ys = problem(13, n=2, K=5)
    kw = dict(check_feasible=False, backend="exact")
    outer = R.run(R.EFRA(th0, P0, alpha="1/2", gamma="1/4", beta="1/100", delta="1/10", **kw), phis[:, 0], ys[:, 0])
    printed = R.run(
        R.EFRA(th0, P0, alpha="1/2", gamma="1/4", beta="1/100", delta="1/10", form="printed", **kw),
        phis[:, 0],
        ys[:, 0],
    )
    assert outer.theta[1] == printed.theta[1] and outer.P[1] != printed.P[1]
    one = [
        R.run(
            R.EFRA([1], [[F(1, 2)]], alpha="1/2", gamma="1/4", beta="1/100", delta="1/10", form=f, **kw),
            [[2], [1]],
            [1, 3],
        ).P
        for f in ("outer", "printed")
    ]
    assert one[0] == one[1]
    # Corollary 2's update equals Theorem 7's while R_k is nonsingular, and not after it turns singular
    theta0, P0, B = [F(1, 2)], [[F(1, 3)]], [[[1]], [[2]], [[1]]]
    full = R.run(R.MatrixForgetting(theta0, P0, B=B, backend="exact"), [[1], [2], [1]], [1, 2, 3])
    cor2 = R.run(R.MatrixForgetting(theta0, P0, B=B, form="corollary2", backend="exact"), [[1], [2], [1]], [1, 2, 3])
    assert full.theta[1] == cor2.theta[1] and full.theta[2] != cor2.theta[2] and full.P == cor2.P
    assert "rank_R" not in cor2.extras and "B" in cor2.extras


from hypothesis import given, settings  # noqa: E402

from oracles import strategies as S  # noqa: E402


@settings(max_examples=20)
@given(S.problems(n=(1, 3), p=(1, 2), length=(1, 6), max_cond=1e10), S.forgetting_factors())
def test_fuzzed_certified_crf_encloses_the_exact_recursion(prob, lam):
    exact = R.run(R.CRF(prob.theta0, prob.P0, lam, backend="exact"), prob.phis, prob.ys)
    cert = R.certify_run(
        lambda b: R.CRF(prob.theta0, prob.P0, lam, backend=b), prob.phis, prob.ys, target=1e-25, outputs=("theta",)
    )
    for a, q in zip(cert.trajectory.theta, exact.theta):
        assert all(ARB.encloses(x, v) for x, v in zip(a, q))


@pytest.mark.deep
def test_deep_certified_crf_over_ten_thousand_steps():
    rng = np.random.default_rng(14)
    K, n = 10_000, 4
    phis, ys = rng.standard_normal((K, n)), rng.standard_normal(K)
    c = R.certify_run(lambda b: R.CRF(np.zeros(n), np.eye(n), 0.99, backend=b), phis, ys, target=1e-30, steps=[K])
    f = E.run(E.CRF(np.zeros(n), np.eye(n), 0.99), phis, ys)
    close(c.trajectory, f.theta, f.P)
    assert c.rel_radius <= 1e-30

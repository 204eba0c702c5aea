"""The online update of CRF and VRF with p = 1 (``estimators._online``): the same recursion as the
checked update, the same decisions on every state, and the same errors.

Every divergence the checked update catches -- ``P`` overflowing (``lam`` small, ``phi = 0``),
``P`` losing positive definiteness by rounding (huge ``phi``, tiny ``lam``), a covariance whose
downdate is indefinite from an ill-conditioned ``P_0``, ``P`` underflowing, NaN or infinity in
``phi`` or ``y``, complex or non-numeric input -- is fed to the online update, which must raise
the checked update's error at the same step, leave the state unchanged, and otherwise commit a
state that the certificate proves finite, positive definite and free of underflow.  No test here
is timed (the benchmark script measures speed).
"""

from __future__ import annotations

import copy
import warnings

import mpmath
import numpy as np
import pytest
from hypothesis import given, target
from hypothesis import strategies as st

import estimators as E
from estimators import _online
from estimators._validation import TINY
from estimators.errors import (
    DivergenceError,
    InputError,
    NonFiniteError,
    NotPositiveDefiniteError,
    NotRealError,
    ParameterRangeError,
)
from estimators.forgetting import SaturatedResidual, WindowedResidual


# -- helpers --------------------------------------------------------------------------------------
def checked_twin(est):
    """A copy of ``est`` in its current state whose updates run the checked update only."""
    twin = copy.copy(est)
    twin._online = None
    twin._state = dict(est._state)
    return twin


def outcome(est, phi, y):
    """``("ok", extras)`` or ``("error", (type, argument or reason, step, batch indices))``."""
    try:
        return "ok", est.update(phi, y)
    except (InputError, DivergenceError) as exc:
        key = exc.argument if isinstance(exc, InputError) else exc.reason
        return "error", (type(exc), key, getattr(exc, "step", None), getattr(exc, "batch_index", None))


def lockstep(est, phis, ys):
    """Run ``est`` and, at every step, the checked update on a copy of the same state.

    Asserts both take the same decision; where both commit, the states agree within the forward
    error of one step (:func:`one_step_tolerance`).  Returns the step of the first error (or
    ``None``) and the error's description.
    """
    for k in range(len(phis)):
        twin = checked_twin(est)
        before = (est.theta.copy(), est.P.copy(), est.k)
        got, ref = outcome(est, phis[k], ys[k]), outcome(twin, phis[k], ys[k])
        assert got[0] == ref[0], (k, got, ref)
        if got[0] == "error":
            assert got[1] == ref[1], (k, got, ref)
            assert np.array_equal(est.theta, before[0]) and np.array_equal(est.P, before[1]) and est.k == before[2]
            return k, got[1]
        assert sorted(got[1]) == sorted(ref[1])
        assert np.array_equal(est.P, np.swapaxes(est.P, -1, -2)), "P stays exactly symmetric"
        one = est.batch_size is None
        for b in [None] if one else range(est.batch_size):
            pick = (lambda a: a) if one else (lambda a, b=b: a[b])
            tol_theta, tol_P = one_step_tolerance(
                est,
                pick(before[0]),
                pick(before[1]),
                np.asarray(pick(phis[k]), dtype=float).reshape(-1),
                float(np.asarray(pick(ys[k])).reshape(-1)[0]),
                pick(twin.theta),
                pick(twin.P),
                beta_of(got[1], b),
                beta_of(ref[1], b),
                b,
            )
            assert norm(pick(est.theta) - pick(twin.theta)) <= tol_theta, (k, b)
            assert norm(pick(est.P) - pick(twin.P)) <= tol_P, (k, b)
    return None, None


def norm(x):
    """2-norm (Frobenius for a matrix) that does not overflow for huge entries."""
    x = np.asarray(x, dtype=float)
    m = float(np.max(np.abs(x), initial=0.0))
    return m * float(np.linalg.norm(x / m)) if m > 0 else 0.0


def beta_of(extras, b):
    v = np.asarray(extras.get("beta", 1.0), dtype=float)
    return float(v if v.ndim == 0 else v[b])


def one_step_tolerance(est, theta, P, phi, y, theta1, P1, beta_online, beta_checked, b):
    """Forward-error bound of one step between two evaluations of (3.3)-(3.4) / (4.11)-(4.13).

    Both round the same downdate (``|dP| <= 16 u (a ||P|| + beta~ ||u||^2) <= 32 u a ||P||``, as
    ``beta~ u u^T <= a P``) and the gain step; the residual ``e`` differs by its own rounding
    (``2 gamma_n (|y| + |phi| |theta|)``) and, for a forgetting law, so does ``beta_k``, which
    scales the new state (relative ``|d beta| / beta``).
    """
    u = 2.0**-53
    n = phi.size
    gamma = 2 * n * u
    lam = np.asarray(getattr(est, "lam", 1.0), dtype=float)
    lam = float(lam if lam.ndim == 0 else lam[b])
    a = max(1.0 / lam, beta_checked)
    rel_beta = abs(beta_online - beta_checked) / beta_checked
    K = P1 @ phi  # the gain P_{k+1} phi^T of (3.3) and (4.11)
    e = y - phi @ theta
    de = 2 * gamma * (abs(y) + np.abs(phi) @ np.abs(theta))
    step = norm(K) * abs(e)
    # the computed gain: P phi^T to gamma_n |P| |phi| (cancellation), over d = lam + s or 1 + beta s
    s = float(phi @ P @ phi)
    h_over_d = 1.0 / (lam + s) if isinstance(est, E.CRF) else beta_checked / (1.0 + beta_checked * s)
    dK = 2 * gamma * norm(P) * norm(phi) * h_over_d
    tol_theta = 16 * u * (norm(theta) + step) + (norm(K) + dK) * de + dK * abs(e) + (2 * rel_beta) * step
    tol_P = 32 * u * a * norm(P) + (2 * rel_beta) * norm(P1)
    return tol_theta + 1e-300, tol_P + 1e-300


def lambda_min(P):
    """Smallest eigenvalue of a float64 symmetric matrix, to 200 bits (of the float matrix itself)."""
    with mpmath.workprec(200):
        ev = mpmath.eigsy(mpmath.matrix(P.tolist()), eigvals_only=True)
        return min(ev)


def data(seed, K, n=4, B=None, scale=1.0):
    rng = np.random.default_rng(seed)
    shape = (K, n) if B is None else (K, B, 1, n)
    phis = scale * rng.standard_normal(shape)
    ys = rng.standard_normal((K,) if B is None else (K, B, 1))
    return phis, ys


CASES = {
    "crf": lambda n: E.CRF(np.zeros(n), 10.0 * np.eye(n), 0.97),
    "rls": lambda n: E.RLS(np.zeros(n), np.eye(n)),
    "vrf-constant": lambda n: E.VRF(np.zeros(n), np.eye(n), beta=1.05),
    "vrf-schedule": lambda n: E.VRF(np.zeros(n), np.eye(n), beta=E.Schedule(np.linspace(1.0, 1.3, 400))),
    "vrf-callable": lambda n: E.VRF(np.zeros(n), np.eye(n), beta=lambda k: 1.0 + 0.1 * (k % 3)),
    "vrf-law-4.28": lambda n: E.VRF(np.zeros(n), np.eye(n), beta=SaturatedResidual(eta=1.0, gamma=1.0)),
    "vrf-law-4.29": lambda n: E.VRF(np.zeros(n), np.eye(n), beta=WindowedResidual(eta=1.0, gamma=5.0, tau=10)),
}


# -- the same recursion, certified ------------------------------------------------------------------
@pytest.mark.parametrize("case", sorted(CASES))
def test_online_update_is_the_checked_update(case):
    phis, ys = data(1, 400)
    est = CASES[case](4)
    assert est._online is not None
    assert lockstep(est, phis, ys) == (None, None)
    assert est._online.steps == 400 and est._online.handed_over == 0, "every step certified on this data"


@pytest.mark.parametrize("case", ["crf", "vrf-constant", "vrf-law-4.28"])
def test_online_batch_update_is_the_checked_update(case):
    B = 5
    est = {
        "crf": E.CRF(np.zeros((B, 3)), np.broadcast_to(np.eye(3), (B, 3, 3)), np.linspace(0.9, 1.0, B)),
        "vrf-constant": E.VRF(np.zeros((B, 3)), np.broadcast_to(np.eye(3), (B, 3, 3)), beta=np.linspace(1, 1.2, B)),
        "vrf-law-4.28": E.VRF(np.zeros((B, 3)), np.broadcast_to(np.eye(3), (B, 3, 3)), beta=SaturatedResidual()),
    }[case]
    phis, ys = data(2, 200, n=3, B=B)
    assert lockstep(est, phis, ys) == (None, None)
    assert est._online.steps == 200 and est._online.checked == 0


def test_p_stays_symmetric_and_extras_keep_their_shapes():
    est = E.VRF(np.zeros(4), np.eye(4), beta=SaturatedResidual())
    phis, ys = data(3, 50)
    for k in range(50):
        ex = est.update(phis[k], ys[k])
        assert ex["residual"].shape == (1,) and ex["beta"].shape == ()
        assert np.array_equal(est.P, est.P.T)
    assert est.k == 50


def test_accepted_input_forms():
    # phi (n,), (1, n), a list, float32; y a float, numpy float, int, (1,), () arrays
    ref = E.CRF(np.zeros(2), np.eye(2), 0.9)
    ref._online = None
    forms = [
        (np.array([1.0, 2.0]), 3.0),
        (np.array([[1.0, 2.0]]), np.float64(3.0)),
        ([1.0, 2.0], 3),
        (np.array([1.0, 2.0], dtype=np.float32), np.array([3.0])),
        (np.array([1, 2]), np.array(3.0)),
    ]
    for phi, y in forms:
        est = E.CRF(np.zeros(2), np.eye(2), 0.9)
        est.update(phi, y)
        assert est._online.steps == 1, (phi, y)
        r = copy.copy(ref)
        r._state = dict(ref._state)
        r.update(phi, y)
        assert np.allclose(est.theta, r.theta, rtol=1e-15, atol=1e-15)


def test_states_are_snapshots_and_residuals_fresh_arrays():
    # the state is never written in place: a P read at step k keeps its value; the residual of
    # each step is its own slot, also across the re-seeds that start a new pool
    est = E.CRF(np.zeros(4), np.eye(4), 0.99)
    phis, ys = data(4, 3 * _online.RESEED + 10)
    P3 = None
    residuals = []
    for k in range(len(phis)):
        residuals.append(est.update(phis[k], ys[k])["residual"])
        if k == 3:
            P3, P3_copy = est.P, est.P.copy()
    assert np.array_equal(P3, P3_copy)
    r = np.concatenate(residuals)
    ref = E.run(E.CRF(np.zeros(4), np.eye(4), 0.99), phis, ys)
    assert np.allclose(r, ref.residual[:, 0], rtol=1e-9, atol=1e-12)
    assert len({id(x) for x in residuals}) == len(residuals)


def test_lam_reassigned_between_updates_takes_effect():
    phis, ys = data(5, 40)
    est = E.CRF(np.zeros(4), np.eye(4), 0.99)
    for k in range(20):
        est.update(phis[k], ys[k])
    est.lam = 0.5
    assert lockstep(est, phis[20:], ys[20:]) == (None, None)
    with pytest.raises(ValueError):
        est.lam[...] = 0.7  # read-only: a value is changed by assignment, never in place


@pytest.mark.parametrize("B", [None, 2])
def test_copies_and_pickles_continue_the_same_recursion(B):
    import pickle

    theta0 = np.zeros(3) if B is None else np.zeros((B, 3))
    P0 = np.eye(3) if B is None else np.broadcast_to(np.eye(3), (B, 3, 3))
    phis, ys = data(14, 40, n=3, B=B)
    est = E.VRF(theta0, P0, beta=SaturatedResidual())
    for k in range(20):
        est.update(phis[k], ys[k])
    copies = [copy.deepcopy(est), pickle.loads(pickle.dumps(est)), copy.copy(est)]
    for k in range(20, 40):
        est.update(phis[k], ys[k])
        for c in copies:
            c.update(phis[k], ys[k])
    for c in copies:
        assert np.array_equal(c.theta, est.theta) and np.array_equal(c.P, est.P)
        assert c._online.steps > 0


def test_subclasses_that_change_the_update_run_the_checked_update():
    class GainSign(E.CRF):
        def _step(self, state, phi, y, k):
            new, ex = super()._step(state, phi, y, k)
            new["theta"] = 2 * state["theta"] - new["theta"]
            return new, ex

    class Offset(E.VRF):
        def _beta_k(self, state, k, e):
            return super()._beta_k(state, max(k - 1, 0), e)

    assert GainSign(np.zeros(2), np.eye(2), 0.9)._online is None
    assert Offset(np.zeros(2), np.eye(2), beta=[1.0, 2.0])._online is None
    assert E.RLS(np.zeros(2), np.eye(2))._online is not None


def test_mixing_run_p2_updates_and_online_updates():
    rng = np.random.default_rng(6)
    est = E.CRF(np.zeros(3), np.eye(3), 0.95)
    ref = E.CRF(np.zeros(3), np.eye(3), 0.95)
    ref._online = None
    for part in range(4):
        phis = rng.standard_normal((30, 3))
        ys = rng.standard_normal(30)
        if part == 1:
            E.run(est, phis, ys)
            E.run(ref, phis, ys)
        else:
            for k in range(30):
                est.update(phis[k], ys[k])
                ref.update(phis[k], ys[k])
        two = rng.standard_normal((2, 3))
        est.update(two, np.ones(2))  # p = 2: the checked update; the online path re-seeds after it
        ref.update(two, np.ones(2))
    assert est.k == ref.k == 4 * 31
    assert np.allclose(est.theta, ref.theta, rtol=1e-10, atol=1e-12)
    assert np.allclose(est.P, ref.P, rtol=1e-10, atol=1e-12 * np.abs(ref.P).max())
    assert est._online.steps == 90


# -- the certificate: sound on states a trajectory reaches, up to its boundary -----------------------
@st.composite
def hard_runs(draw):
    n = draw(st.integers(1, 5))
    cond = 10.0 ** draw(st.floats(0.0, 14.0))
    scale = 10.0 ** draw(st.floats(-150.0, 150.0))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    Q, _ = np.linalg.qr(rng.standard_normal((n, n)))
    P0 = scale * (Q * np.geomspace(1.0, 1.0 / cond, n)) @ Q.T
    P0 = 0.5 * (P0 + P0.T)
    kind = draw(st.sampled_from(["crf", "vrf"]))
    rate = draw(st.floats(1e-12, 1.0)) if kind == "crf" else 10.0 ** draw(st.floats(-2.0, 2.0))
    K = draw(st.integers(1, 25))
    phi_scale = 10.0 ** draw(st.floats(-60.0, 60.0, allow_nan=False)) / np.sqrt(scale)
    phis = phi_scale * rng.standard_normal((K, n)) * 10.0 ** rng.uniform(-4, 4, (K, 1))
    if draw(st.booleans()):  # poorly exciting: every regressor near one direction
        phis = phi_scale * np.outer(10.0 ** rng.uniform(-2, 2, K), rng.standard_normal(n)) + 1e-9 * phis
    ys = phis @ rng.standard_normal(n) + rng.standard_normal(K)
    return kind, rate, P0, phis, ys


@given(hard_runs())
def test_certified_states_are_positive_definite_normal_and_pass_cholesky(run):
    kind, rate, P0, phis, ys = run
    n = P0.shape[0]
    try:
        est = E.CRF(np.zeros(n), P0, rate) if kind == "crf" else E.VRF(np.zeros(n), P0, beta=rate)
    except NotPositiveDefiniteError:
        return  # an ill-conditioned P0 that is not numerically positive definite is refused
    online = est._online
    slack = []
    for k in range(len(phis)):
        twin = checked_twin(est)
        before = online.steps
        got, ref = outcome(est, phis[k], ys[k]), outcome(twin, phis[k], ys[k])
        assert got[0] == ref[0] and (got[0] == "ok" or got[1] == ref[1]), (k, got, ref)
        if got[0] == "error":
            break
        if online.steps == before:
            continue  # not certified: the checked update ran this step
        inv_ell, tau, Theta, _, _ = online.bounds
        ell = 1.0 / inv_ell
        lmin = lambda_min(est.P)
        assert lmin >= ell, f"certified ell {ell!r} above lambda_min {lmin}"
        assert ell >= max(_online.FLOOR, _online.cholesky_margin(n) * tau) and float(lmin) >= TINY
        np.linalg.cholesky(est.P)  # the checked update's test passes
        assert np.trace(est.P) <= tau and np.max(np.abs(est.theta)) <= Theta
        assert np.all(np.isfinite(est.theta)) and np.all(np.isfinite(est.P))
        slack.append(float(lmin) / ell)
    if slack:
        target(-float(np.log10(min(slack))), label="tightness of ell (-log10 lambda_min/ell)")


@given(hard_runs(), st.floats(-30.0, 30.0))
def test_batch_certificates_are_sound_entry_by_entry(run, shift):
    # two trajectories: the drawn one and one with P_0 scaled by 10^shift, same data
    kind, rate, P0, phis, ys = run
    n = P0.shape[0]
    P0s = np.stack([P0, P0 * 10.0**shift])
    try:
        est = (
            E.CRF(np.zeros((2, n)), P0s, rate)
            if kind == "crf"
            else E.VRF(np.zeros((2, n)), P0s, beta=np.array([rate, 1.0 / rate]))
        )
    except NotPositiveDefiniteError:
        return
    bphis, bys = np.stack([phis, phis], 1)[:, :, None, :], np.stack([ys, ys], 1)[:, :, None]
    online = est._online
    for k in range(len(phis)):
        twin = checked_twin(est)
        before = online.steps
        got, ref = outcome(est, bphis[k], bys[k]), outcome(twin, bphis[k], bys[k])
        assert got[0] == ref[0] and (got[0] == "ok" or got[1] == ref[1]), (k, got, ref)
        if got[0] == "error" or online.steps == before:
            break
        ell, tau, Theta, ok = online.bounds
        for b in np.flatnonzero(ok):
            assert lambda_min(est.P[b]) >= ell[b]
            assert ell[b] >= max(_online.FLOOR, _online.cholesky_margin(n) * tau[b])
            assert np.trace(est.P[b]) <= tau[b] and np.max(np.abs(est.theta[b])) <= Theta[b]
        np.linalg.cholesky(est.P)


def test_certificate_hands_over_where_it_cannot_decide():
    # cond(P0) = 1e15: no certificate (cholesky margin), every step runs the checked update
    n = 3
    P0 = np.diag([1.0, 1.0, 1e-15])
    est = E.CRF(np.zeros(n), P0, 0.99)
    phis, ys = data(7, 30, n=n)
    assert lockstep(est, phis, ys) == (None, None)
    assert est._online.steps == 0
    # a regressor of size 1e9 against lam = 1e-9: s / kappa ~ 1e27, beyond the certificate; the
    # checked update decides (here: the downdate lost the direction of phi to rounding)
    est = E.CRF(np.zeros(n), np.eye(n), 1e-9)
    step, what = lockstep(est, np.array([[1e9, 1.0, 0.0]]), np.ones(1))
    assert est._online.steps == 0 and est._online.handed_over == 1
    assert step == 0 and what[:2] == (DivergenceError, "P not positive definite")


def test_bounds_are_reseeded_and_stay_sound_over_long_runs():
    est = E.CRF(np.zeros(4), np.eye(4), 0.999)
    phis, ys = data(8, 3 * _online.RESEED + 7)
    for k in range(len(phis)):
        est.update(phis[k], ys[k])
    inv_ell, tau, Theta, _, _ = est._online.bounds
    assert 1.0 / inv_ell <= lambda_min(est.P) and np.trace(est.P) <= tau
    assert est._online.count == 7  # re-seeded at steps RESEED, 2 RESEED, 3 RESEED


# -- divergences: caught at the same step, with the checked update's error ----------------------------
def test_P_overflows_without_excitation():
    # lam = 1/2 and phi = 0: P_k = 2^k P_0 overflows at k = 1023 (P_0 = I)
    K = 1100
    est = E.CRF(np.zeros(2), np.eye(2), 0.5)
    step, what = lockstep(est, np.zeros((K, 2)), np.zeros(K))
    assert step == 1023 and what == (DivergenceError, "non-finite P", 1023, None)
    assert np.array_equal(est.P, 2.0**1023 * np.eye(2)), "state left at the last good step"
    assert est._online.steps >= 990  # certified while tau < 2^996, then handed over


def test_P_loses_definiteness_by_rounding():
    # huge regressors against tiny forgetting factors: the downdate cancels catastrophically and
    # the checked update finds P not positive definite; on the same state the online path must
    # decide the same (certify only what the checked update accepts, raise its error otherwise)
    rng = np.random.default_rng(9)
    diverged = certified = 0
    for _ in range(150):
        n = 3
        lam = 10.0 ** rng.uniform(-12, 0)
        A = rng.standard_normal((n, n))
        est = E.CRF(np.zeros(n), A @ A.T + 10.0 ** rng.uniform(-8, 0) * np.eye(n), lam)
        phis = rng.standard_normal((20, n)) * 10.0 ** rng.uniform(-3, 8, (20, 1))
        step, what = lockstep(est, phis, np.ones(20))
        diverged += step is not None and what[1] == "P not positive definite"
        certified += est._online.steps
    assert diverged >= 50 and certified >= 200, (diverged, certified)


def test_downdate_indefinite_from_an_ill_conditioned_P0():
    # P0 with eigenvalues 1 and 1e-13 passes Cholesky; a regressor along its large direction
    # makes the computed downdate indefinite
    Q, _ = np.linalg.qr(np.array([[1.0, 1.0], [1.0, -1.0]]))
    P0 = (Q * [1.0, 1e-13]) @ Q.T
    P0 = 0.5 * (P0 + P0.T)
    est = E.CRF(np.zeros(2), P0, 1e-6)
    phis = np.tile(1e4 * Q[:, 0], (5, 1))
    step, what = lockstep(est, phis, np.ones(5))
    assert step is not None and what[0] is DivergenceError


@pytest.mark.parametrize("kind", ["single", "batch"])
def test_P_underflow_is_flagged(kind):
    # beta_k = 1e-10: P_k = 1e-10k P_0 has its smallest eigenvalue below 2.2e-308 from k = 31
    K = 40
    if kind == "single":
        est = E.VRF(np.zeros(2), np.eye(2), beta=1e-10)
        phis, ys = np.zeros((K, 2)), np.zeros(K)
    else:
        est = E.VRF(np.zeros((3, 2)), np.broadcast_to(np.eye(2), (3, 2, 2)), beta=np.array([1.0, 1e-10, 1.0]))
        rng = np.random.default_rng(10)
        phis, ys = rng.standard_normal((K, 3, 1, 2)), np.zeros((K, 3, 1))
        phis[:, 1] = 0.0
    step, what = lockstep(est, phis, ys)
    assert step == 30 and what[1].startswith("P underflow")
    assert what[3] == (None if kind == "single" else (1,))
    flagged = E.run(E.VRF(np.zeros(2), np.eye(2), beta=1e-10), np.zeros((K, 2)), np.zeros(K), on_divergence="flag")
    assert flagged.diverged_at == 30, "run's fused kernel, replayed, flags it at the same step"


@pytest.mark.parametrize(
    "phi, y, error, argument",
    [
        ([1.0, np.nan], 1.0, NonFiniteError, "phi"),
        ([1.0, np.inf], 1.0, NonFiniteError, "phi"),
        ([1.0, 0.0], np.nan, NonFiniteError, "y"),
        ([1.0, 0.0], -np.inf, NonFiniteError, "y"),
        (np.array([1.0, 2.0j]), 1.0, NotRealError, "phi"),
        (np.array([1.0, 2.0 + 0j]), 1.0, NotRealError, "phi"),
        ([1.0, 0.0], 1.0 + 1.0j, NotRealError, "y"),
        (["1.0", "2.0"], 1.0, NotRealError, "phi"),
        ([1.0, 0.0], None, NotRealError, "y"),
        ([1.0, None], 1.0, NotRealError, "phi"),
        ([1.0, 0.0], "1.5", NotRealError, "y"),
    ],
)
def test_bad_measurements_are_refused_and_the_state_kept(phi, y, error, argument):
    est = E.CRF(np.zeros(2), np.eye(2), 0.9)
    est.update([0.5, 0.5], 1.0)
    theta, P = est.theta.copy(), est.P.copy()
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no ComplexWarning, no RuntimeWarning from the fast path
        with pytest.raises(error) as info:
            est.update(phi, y)
    assert info.value.argument == argument and isinstance(info.value, ValueError)
    assert est.k == 1 and np.array_equal(est.theta, theta) and np.array_equal(est.P, P)


def test_batch_divergence_names_the_trajectory_and_keeps_every_state():
    B, K = 4, 1100
    rng = np.random.default_rng(11)
    phis = rng.standard_normal((K, B, 1, 2))
    phis[:, 2] = 0.0  # trajectory 2 is never excited: its P doubles every step
    est = E.CRF(np.zeros((B, 2)), np.broadcast_to(np.eye(2), (B, 2, 2)), np.array([0.9, 0.9, 0.5, 0.9]))
    step, what = lockstep(est, phis, np.zeros((K, B, 1)))
    assert step == 1023 and what == (DivergenceError, "non-finite P", 1023, (2,))


def test_batch_entries_not_certified_run_the_checked_arithmetic():
    # trajectory 1 starts with cond(P0) = 1e15 (no certificate): it is computed and tested as in
    # the checked update while the others stay on the certificate
    B = 3
    P0 = np.broadcast_to(np.eye(3), (B, 3, 3)).copy()
    P0[1] = np.diag([1.0, 1.0, 1e-15])
    est = E.CRF(np.zeros((B, 3)), P0, 0.99)
    phis, ys = data(12, 60, n=3, B=B)
    assert lockstep(est, phis, ys) == (None, None)
    assert est._online.checked >= 1 and est._online.steps == 60


def test_checked_arithmetic_depends_on_values_not_memory_layout():
    # the batch online path recomputes entries it cannot certify with the checked update's own
    # arithmetic on contiguous copies; the checked update runs on the batch-last state's strided
    # views: numpy's products take other kernels (other roundings) for strided operands, so the
    # shared functions work on contiguous copies and agree to the last bit
    from estimators._base import gain_update, residual

    rng = np.random.default_rng(16)
    B, n = 64, 4
    A = rng.standard_normal((B, n, n))
    P = np.ascontiguousarray(np.moveaxis(np.moveaxis(A @ np.swapaxes(A, 1, 2), 0, -1), -1, 0))
    P_strided = np.moveaxis(np.ascontiguousarray(np.moveaxis(P, 0, -1)), -1, 0)
    assert not P_strided.flags.c_contiguous and np.array_equal(P, P_strided)
    phi = rng.standard_normal((B, 1, n)) * 1e3
    theta = rng.standard_normal((B, n))
    theta_strided = np.ascontiguousarray(theta.T).T
    y = rng.standard_normal((B, 1))
    e, e_s = residual(phi, y, theta), residual(phi, y, theta_strided)
    assert np.array_equal(e, e_s)
    for lam in (0.9, 1e-9):
        full = gain_update(P_strided, phi, e, lam)
        idx = np.array([3, 17, 40])
        sub = gain_update(P_strided[idx], phi[idx], e[idx], lam)
        assert all(np.array_equal(f[idx], g) for f, g in zip(full, sub))
        assert all(np.array_equal(f, g) for f, g in zip(full, gain_update(P, phi, e, lam)))


def test_batch_mostly_not_certified_goes_to_the_checked_update():
    B = 3
    P0 = np.broadcast_to(np.diag([1.0, 1.0, 1e-15]), (B, 3, 3)).copy()
    P0[0] = np.eye(3)
    est = E.CRF(np.zeros((B, 3)), P0, 0.99)
    phis, ys = data(15, 40, n=3, B=B)
    assert lockstep(est, phis, ys) == (None, None)
    assert est._online.handed_over >= 1 and est._online.hold_backoff > 1


def test_beta_k_errors_are_the_checked_updates():
    est = E.VRF(np.zeros(2), np.eye(2), beta=lambda k: 1.0 if k < 3 else -1.0)
    phis, ys = data(13, 5, n=2)
    step, what = lockstep(est, phis, ys)
    assert step == 3 and what[:2] == (ParameterRangeError, "beta_k")
    est = E.VRF(np.zeros(2), np.eye(2), beta=E.Schedule([1.0, 1.1]))
    step, what = lockstep(est, phis, ys)
    assert step == 2 and what[:2] == (InputError, "beta")

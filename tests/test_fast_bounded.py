"""The fused p = 1 kernel of the bounded-covariance recursions (MRLS (3.17)-(3.18), EFRA (3.9)-(3.10)).

``estimators.run`` takes the fused kernel for MRLS with constant ``eps``/``eta`` and for EFRA
(``form="outer"``); it must compute the checked update of the classes up to rounding, keep ``P``
exactly symmetric, place a divergence at the same step, and fall back where it does not apply.
"""

from __future__ import annotations

import numpy as np
import pytest

from estimators import EFRA, MRLS, Schedule, run
from estimators import _base as T
from estimators.scenarios import scenario


def checked(est, phis, ys):
    P, Y = T._as_data(est, phis, ys)
    return T._run_checked(est, P, Y, True, "flag")


def data(seed=0, K=3000, B=None):
    sc = scenario("example3")
    if B is None:
        d = sc.generate(seed, horizon=K)
        return d.phis, d.ys
    ds = [sc.generate(seed + b, horizon=K) for b in range(B)]
    return np.stack([d.phis for d in ds], 1), np.stack([d.ys for d in ds], 1)


MRLS_KW = {"alpha": 0.991, "gamma": 1.001, "beta": 0.001, "delta": 1.0, "eps": 0.999, "eta": 1.0}
EFRA_KW = {"alpha": 0.375, "gamma": 0.001, "beta": 1.2525, "delta": 0.05}


def make(kind, P0, B=None, **kw):
    n = 4
    theta0 = np.zeros(n) if B is None else np.zeros((B, n))
    P = P0 * np.eye(n) if B is None else np.broadcast_to(P0 * np.eye(n), (B, n, n)).copy()
    if kind == "mrls":
        return MRLS(theta0, P, **{**MRLS_KW, **kw}, check_feasible=False)
    return EFRA(theta0, P, **{**EFRA_KW, **kw}, check_feasible=False)


@pytest.mark.parametrize("kind,P0", [("mrls", 0.0321), ("efra", 5.015)])
def test_fused_kernel_is_the_checked_update(kind, P0):
    phis, ys = data()
    fast = run(make(kind, P0), phis, ys, on_divergence="flag")
    ref = checked(make(kind, P0), phis, ys)
    assert fast.diverged_at is None and ref.diverged_at is None
    scale = np.max(np.abs(ref.P))
    # a few roundings per step on a contracting recursion: the differences stay at rounding level
    assert np.max(np.abs(fast.P - ref.P)) <= 1e-12 * scale
    assert np.max(np.abs(fast.theta - ref.theta)) <= 1e-12 * max(1.0, np.max(np.abs(ref.theta)))
    assert np.array_equal(fast.P, np.swapaxes(fast.P, -1, -2)), "P stays exactly symmetric"
    assert sorted(fast.extras) == sorted(ref.extras)
    for key in fast.extras:
        assert np.allclose(fast.extras[key], ref.extras[key], rtol=1e-12, atol=1e-15)


@pytest.mark.parametrize("kind,P0", [("mrls", 0.0321), ("efra", 5.015)])
def test_fused_batch_kernel_equals_separate_checked_runs(kind, P0):
    B = 3
    phis, ys = data(B=B, K=2000)
    fast = run(make(kind, P0, B=B), phis, ys, on_divergence="flag")
    for b in range(B):
        ref = checked(make(kind, P0), phis[:, b], ys[:, b])
        assert np.max(np.abs(fast.theta[:, b] - ref.theta)) <= 1e-12
        assert np.max(np.abs(fast.P[:, b] - ref.P)) <= 1e-12 * np.max(np.abs(ref.P))


def test_fused_batch_kernel_with_per_trajectory_parameters():
    phis, ys = data(B=2, K=1500)
    est = MRLS(
        np.zeros((2, 4)),
        np.broadcast_to(0.0321 * np.eye(4), (2, 4, 4)).copy(),
        alpha=np.array([0.991, 0.5]),
        gamma=1.001,
        beta=0.001,
        delta=np.array([1.0, 2.0]),
        eps=0.999,
        eta=1.0,
        check_feasible=False,
    )
    fast = run(est, phis, ys)
    for b, (a, d) in enumerate([(0.991, 1.0), (0.5, 2.0)]):
        ref = checked(make("mrls", 0.0321, alpha=a, delta=d), phis[:, b], ys[:, b])
        assert np.max(np.abs(fast.P[:, b] - ref.P)) <= 1e-12 * np.max(np.abs(ref.P))


@pytest.mark.parametrize("kind", ["mrls", "efra"])
def test_printed_P0_diverges_at_the_first_update_either_way(kind):
    # P_0 = 100 I makes P_1 indefinite (claims ch3.ex*.{mrls,efra}-covariance): the fused run is
    # replayed by the checked update, which places the divergence at step 0
    phis, ys = data(K=50)
    fast = run(make(kind, 100.0), phis, ys, on_divergence="flag")
    assert fast.diverged_at == 0 and fast.steps == 0
    with pytest.raises(Exception) as exc:
        run(make(kind, 100.0), phis, ys)
    assert type(exc.value).__name__ == "DivergenceError"


def test_kernel_only_where_it_applies():
    assert make("mrls", 0.0321)._fused_coefficients() is not None
    assert make("mrls", 0.0321, eps=Schedule(np.full(10, 0.999)))._fused_coefficients() is None
    assert make("efra", 5.015)._fused_coefficients() is not None
    assert make("efra", 5.015, form="printed")._fused_coefficients() is None
    phis, ys = data(K=10)
    est = make("mrls", 0.0321, eta=Schedule(np.linspace(0.5, 1.0, 10)))
    tr = run(est, phis, ys)
    assert np.allclose(tr.eta, np.linspace(0.5, 1.0, 10))

"""The rank-one update written once (``estimators._rank_one``): the same floats, bit for bit.

The p = 1 update used to be written three times (the checked ``_step``, the online path, the fused
kernels of ``estimators.run``) with coefficients travelling as tuples in two orders.  Every path now
shares :func:`estimators._rank_one.downdate` and one :class:`~estimators._rank_one.RankOne` record;
each must give exactly the floats it gave before.  The estimators as they were before the change
are read from git (commit :data:`BEFORE`) and run beside today's on the same random and edge
cases: every ``theta_k``, ``P_k``, extra, divergence step and error must agree to the last bit
(compared as bytes, so even the sign of a zero counts).
"""

from __future__ import annotations

import dataclasses
import importlib
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import estimators as E
from estimators import _rank_one as R1
from estimators.forgetting import SaturatedResidual, WindowedResidual

#: The last commit before the rank-one update was written once.
BEFORE = "6ea96655e9579ec8ab72964e31200707817ba767"
ROOT = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def old(tmp_path_factory):
    """The ``estimators`` package at :data:`BEFORE`, importable as ``estimators_before``."""
    try:
        names = subprocess.run(
            ["git", "-C", str(ROOT), "ls-tree", "--name-only", BEFORE, "estimators/"],
            check=True,
            capture_output=True,
            text=True,
        ).stdout.split()
    except (OSError, subprocess.CalledProcessError):
        pytest.skip(f"commit {BEFORE[:12]} (the estimators before the change) is not in this clone")
    pkg = tmp_path_factory.mktemp("before") / "estimators_before"
    pkg.mkdir()
    for name in names:
        text = subprocess.run(
            ["git", "-C", str(ROOT), "show", f"{BEFORE}:{name}"], check=True, capture_output=True, text=True
        ).stdout
        (pkg / Path(name).name).write_text(text)
    sys.path.insert(0, str(pkg.parent))
    try:
        yield importlib.import_module("estimators_before")
    finally:
        sys.path.remove(str(pkg.parent))


#: The errors an update or a run raises (the package before the change has its own classes, with the
#: same names: compared by name and message).
ERRORS = (ArithmeticError, ValueError, TypeError)


def same(a, b) -> bool:
    a, b = np.asarray(a), np.asarray(b)
    return a.shape == b.shape and a.dtype == b.dtype and a.tobytes() == b.tobytes()


# -- cases ----------------------------------------------------------------------------------------
def spd(rng: np.random.Generator, n: int, cond: float) -> np.ndarray:
    Q, _ = np.linalg.qr(rng.standard_normal((n, n)))
    w = np.geomspace(1.0, cond, n) * 10.0 ** rng.uniform(-3, 3)
    P = (Q * w) @ Q.T
    return 0.5 * (P + P.T)  # exactly symmetric


def cases(seed: int, count: int):
    """``(kind, kwargs, theta0, P0, phis, ys)``: random well-posed runs and runs at the edges
    (ill-conditioned ``P_0``, tiny ``lam``, huge regressors, divergence)."""
    rng = np.random.default_rng(seed)
    for t in range(count):
        n = 1 + t % 4
        K = int(rng.integers(20, 120))
        edge = (t // 6) % 6
        cond = 1e12 if edge == 1 else 10.0 ** rng.uniform(0, 4)
        P0 = spd(rng, n, cond)
        theta0 = rng.standard_normal(n)
        phis = rng.standard_normal((K, n)) * (1e150 if edge == 2 else 1.0)
        if edge == 3:
            phis[K // 2 :] = 0.0  # no excitation: P grows under forgetting
        ys = phis @ rng.standard_normal(n) + 0.1 * rng.standard_normal(K)
        kind = ("crf", "vrf", "vrf-law", "vrf-window", "mrls", "efra")[t % 6]
        if kind == "crf":
            kw = {"lam": 1e-9 if edge == 4 else float(rng.uniform(0.5, 1.0))}
        elif kind == "vrf":
            kw = {"beta": float(10.0 ** rng.uniform(-0.5, 1.0))}
        elif kind == "vrf-law":
            kw = {"beta": SaturatedResidual(eta=float(rng.uniform(0.1, 2)), gamma=float(rng.uniform(0.1, 2)))}
        elif kind == "vrf-window":
            kw = {"beta": WindowedResidual(eta=1.0, gamma=1.0, tau=3)}
        elif kind == "mrls":
            kw = {"alpha": 0.991, "gamma": 1.001, "beta": 0.001, "delta": 1.0, "eps": 0.999, "eta": 1.0}
            P0 = P0 / np.max(np.linalg.eigvalsh(P0)) * 0.05
        else:
            kw = {"alpha": 0.375, "gamma": 0.001, "beta": 1.2525, "delta": 0.05}
            P0 = P0 / np.max(np.linalg.eigvalsh(P0)) * 3.0
        yield kind, kw, theta0, P0, phis, ys


def make(mod, kind, kw, theta0, P0):
    if kind == "crf":
        return mod.CRF(theta0, P0, kw["lam"])
    if kind.startswith("vrf"):
        beta = kw["beta"]
        if not isinstance(beta, float):  # a law: the same law in the package it belongs to
            law = getattr(mod.forgetting, type(beta).__name__)
            beta = law(**{f.name: getattr(beta, f.name) for f in dataclasses.fields(beta)})
        return mod.VRF(theta0, P0, beta=beta)
    if kind == "mrls":
        return mod.MRLS(theta0, P0, **kw, check_feasible=False)
    return mod.EFRA(theta0, P0, **kw, check_feasible=False)


def batch(theta0, P0, phis, ys, B, rng):
    """``B`` trajectories: the case's own and perturbed copies (some uncertifiable by scale)."""
    th = np.stack([theta0 + 0.1 * b * rng.standard_normal(theta0.shape) for b in range(B)])
    Ps = np.stack([P0 * (1.0 + 0.5 * b) for b in range(B)])
    scale = np.where(np.arange(B) % 3 == 2, 1e140, 1.0)
    ph = np.stack([phis * scale[b] for b in range(B)], 1)
    y = np.stack([ys * scale[b] for b in range(B)], 1)
    return th, Ps, ph, y


def outcome_run(mod, est, phis, ys, **kw):
    try:
        tr = mod.run(est, phis, ys, **kw)
    except ERRORS as exc:
        return ("error", type(exc).__name__, str(exc)), est
    return ("ok", tr), est


def outcome_updates(est, phis, ys):
    """Every step's extras and state, up to the first error (its type and message)."""
    out = []
    for k in range(len(phis)):
        try:
            ex = est.update(phis[k], ys[k])
        except ERRORS as exc:
            out.append(("error", type(exc).__name__, str(exc)))
            break
        out.append(("ok", {key: np.array(v) for key, v in ex.items()}, est.theta.copy(), est.P.copy()))
    return out


def assert_same_runs(a, b):
    assert a[0][0] == b[0][0], (a[0], b[0])
    if a[0][0] == "error":
        assert a[0][1:] == b[0][1:]
    else:
        ta, tb = a[0][1], b[0][1]
        assert same(ta.theta, tb.theta)
        assert (ta.P is None and tb.P is None) or same(ta.P, tb.P)
        assert sorted(ta.extras) == sorted(tb.extras) and all(same(ta.extras[k], tb.extras[k]) for k in ta.extras)
        assert same(np.asarray(ta.diverged_at, dtype=object), np.asarray(tb.diverged_at, dtype=object))
    assert same(a[1].theta, b[1].theta) and same(a[1].P, b[1].P) and a[1].k == b[1].k


def assert_same_updates(a, b):
    assert len(a) == len(b)
    for x, y in zip(a, b):
        assert x[0] == y[0], (x, y)
        if x[0] == "error":
            assert x[1:] == y[1:]
            continue
        assert sorted(x[1]) == sorted(y[1]) and all(same(x[1][k], y[1][k]) for k in x[1])
        assert same(x[2], y[2]) and same(x[3], y[3])


# -- the paths, before and now ------------------------------------------------------------------------
@pytest.mark.parametrize("seed", [0, 1])
def test_run_single_trajectory_is_bit_for_bit_unchanged(old, seed):
    for kind, kw, theta0, P0, phis, ys in cases(seed, 36):
        for flag in ("raise", "flag"):
            a = outcome_run(old, make(old, kind, kw, theta0, P0), phis, ys, on_divergence=flag)
            b = outcome_run(E, make(E, kind, kw, theta0, P0), phis, ys, on_divergence=flag)
            assert_same_runs(a, b)


@pytest.mark.parametrize("seed", [2])
def test_run_batch_is_bit_for_bit_unchanged(old, seed):
    rng = np.random.default_rng(seed)
    for kind, kw, theta0, P0, phis, ys in cases(seed, 24):
        th, Ps, ph, y = batch(theta0, P0, phis, ys, 5, rng)
        if kind == "crf":
            kw = {"lam": np.full(5, kw["lam"])}
        for record_P in (True, False):
            a = outcome_run(old, make(old, kind, kw, th, Ps), ph, y, record_P=record_P, on_divergence="flag")
            b = outcome_run(E, make(E, kind, kw, th, Ps), ph, y, record_P=record_P, on_divergence="flag")
            assert_same_runs(a, b)


@pytest.mark.parametrize("seed", [3, 4])
def test_online_update_is_bit_for_bit_unchanged(old, seed):
    for kind, kw, theta0, P0, phis, ys in cases(seed, 36):
        if kind not in ("crf", "vrf", "vrf-law", "vrf-window"):
            continue
        a = outcome_updates(make(old, kind, kw, theta0, P0), phis, ys)
        b = outcome_updates(make(E, kind, kw, theta0, P0), phis, ys)
        assert_same_updates(a, b)


@pytest.mark.parametrize("seed", [5])
def test_batched_online_update_is_bit_for_bit_unchanged(old, seed):
    """Batches in which some trajectories are not certified (huge regressors): those entries take
    the checked update's arithmetic and test (the estimator's ``_checked_entries``)."""
    rng = np.random.default_rng(seed)
    for kind, kw, theta0, P0, phis, ys in cases(seed, 24):
        if kind not in ("crf", "vrf", "vrf-law"):
            continue
        th, Ps, ph, y = batch(theta0, P0, phis, ys, 7, rng)
        if kind == "crf":
            kw = {"lam": np.full(7, kw["lam"])}
        ph4, y3 = ph[:, :, None, :], y[:, :, None]
        ea, eb = make(old, kind, kw, th, Ps), make(E, kind, kw, th, Ps)
        assert_same_updates(outcome_updates(ea, ph4, y3), outcome_updates(eb, ph4, y3))
        assert (ea._online.steps, ea._online.checked) == (eb._online.steps, eb._online.checked)


# -- one record, one update ---------------------------------------------------------------------------
def test_one_coefficient_record_for_the_online_and_fused_paths():
    crf = R1.crf(0.9, None)
    assert crf == R1.RankOne(1 / 0.9, 1 / 0.9, 0.9, 1.0, 1.0, 0.9) and not crf.bounded
    vrf = R1.vrf(2.0, None)
    assert (vrf.a, vrf.b, vrf.c, vrf.g, vrf.h, vrf.kappa) == (2.0, 4.0, 1.0, 2.0, 2.0, 0.5)
    assert R1.crf(0.0, None) is None and R1.crf(np.ones(3), None) is None and R1.vrf(1e200, None) is None
    est = E.CRF(np.zeros(2), np.eye(2), 0.9)
    assert est._fused_coefficients() == est._online_coefficients(est._state, 0, np.zeros(1))[0] == crf
    m = E.MRLS(
        np.zeros(2),
        0.01 * np.eye(2),
        alpha=0.991,
        gamma=1.001,
        beta=0.001,
        delta=1.0,
        eps=0.999,
        eta=1.0,
        check_feasible=False,
    )
    mc = m._fused_coefficients()
    assert mc.bounded and (mc.a, mc.b, mc.c, mc.h, mc.beta, mc.delta) == (1.001, 0.991, 0.999, 1.0, 0.001, 1.0)


def test_downdate_is_the_rank_one_update_and_keeps_P_symmetric():
    rng = np.random.default_rng(7)
    for n in range(1, 6):
        P = spd(rng, n, 100.0)
        theta, phi, y = rng.standard_normal(n), rng.standard_normal(n), float(rng.standard_normal())
        c = R1.crf(0.95, None)
        A = np.vstack([P, theta])
        u = P @ phi
        e = y - phi @ theta
        d = c.c + c.g * (phi @ u)
        w = np.append(u, -e * c.h / c.b)
        S = np.full((n + 1, n), c.a)
        S[n] = 1.0
        H = R1.downdate(A, S, np.outer(w, u), c.b / d)
        assert np.array_equal(H[:n], H[:n].T)
        K = P @ phi / (c.c + phi @ P @ phi)
        assert np.allclose(H[n], theta + K * e, rtol=1e-12, atol=1e-12)
        assert np.allclose(H[:n], (P - np.outer(K, phi @ P)) / 0.95, rtol=1e-12, atol=1e-12 * np.abs(P).max())

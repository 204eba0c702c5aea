"""Benchmark: our CRF/VRF against padasip's FilterRLS, same data, same run (issue 2 item 8, issue 16 item 1).

Run from the repository root::

    python benchmarks/estimators.py [--repeats 7] [--steps 20000] [--batch 10000]

n = 4 parameters, p = 1 output.  Measured, on the same data in the same process:

* single trajectory, whole data set: ``estimators.run(CRF(...), phis, ys)`` (the public entry point,
  which validates the data, runs the fused kernel, checks finiteness, the Cholesky factorisation
  and the smallest eigenvalue of every recorded ``P_k``, and records ``theta_k`` and ``P_k``),
  against padasip's ``FilterRLS(n, mu=lam, eps=eps, w="zeros").run(d, x)`` (``P_0 = I / eps``,
  zero initial weights; it records the weights).  Steps per second.
* batched, whole data set: ``estimators.run`` on ``CRF`` and on ``VRF`` with a constant ``beta``
  (``B = 10^4`` trajectories, ``record_P=False`` because recording ``P_k`` for 10^4 trajectories
  would take gigabytes; ``theta_k`` is recorded and the periodic divergence checks stay on), in
  trajectory-steps per second, against padasip's single-trajectory ``run`` steps per second.  VRF
  with a forgetting law (4.28), which runs the generic checked update, is measured for information.
* online, one measurement per call (what a controller does): ``est.update(phi_k, y_k)`` of ``CRF``
  and of ``VRF`` (constant ``beta``) in a Python loop over the rows of the data, against padasip's
  per-step ``f.adapt(d_k, x_k)`` in the same loop over the same rows (issue 16, item 1); and the
  batched ``update`` with ``B = 10^4`` (``phi_k`` of shape ``(B, 1, n)``), in trajectory-steps per
  second, against the same padasip per-step rate.  Every state committed by ``update`` is certified
  finite, positive definite (its Cholesky factorisation would succeed) and free of underflow, or
  tested as the checked update tests it (``estimators._online``); the script prints how many
  steps the certificate covered.

Agreement is checked before timing: padasip's weights (``run`` and the ``adapt`` loop) against
our ``theta_k`` on the same data, the online ``update`` against ``run``, and a batched trajectory
against the single-trajectory run (tolerance ``50 eps K``: the recursion with ``lam < 1`` forgets
its rounding errors, so ``K`` steps bound their accumulation generously).

Timings are repeated, interleaving the contenders so that load on this noisy 2-core machine hits
them alike (the per-step loops take turns every ``--chunk`` measurements); they are CPU times of
this process (``--clock wall`` for wall time).  The median and the spread (min-max) are printed,
and the ratios are the ratios of the medians, with the range of the per-repeat ratios.  Targets:
``run`` single >= 1.5x padasip ``run``, batched >= 50x; ``update`` single >= 1.5x padasip
``adapt``, batched ``update`` >= 50x.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

# This file is named like the package it measures: when it runs as a script its own directory is
# sys.path[0] and would shadow the package.  Put the repository root there instead.
_HERE = Path(__file__).resolve().parent
sys.path[:] = [p for p in sys.path if Path(p or ".").resolve() != _HERE]
sys.path.insert(0, str(_HERE.parent))

import estimators as E  # noqa: E402
from estimators.forgetting import SaturatedResidual  # noqa: E402

N, LAM, EPS_PADASIP = 4, 0.99, 0.01  # P_0 = I / eps = 100 I
TARGET_SINGLE, TARGET_BATCH = 1.5, 50.0


def padasip_run(phis: np.ndarray, ys: np.ndarray) -> np.ndarray:
    import padasip as pa

    f = pa.filters.FilterRLS(N, mu=LAM, eps=EPS_PADASIP, w="zeros")
    _, _, w = f.run(ys, phis)
    return w  # w[k] = theta_k, the weights before the k-th update


def ours_single(phis: np.ndarray, ys: np.ndarray) -> E.Trajectory:
    return E.run(E.CRF(np.zeros(N), np.eye(N) / EPS_PADASIP, LAM), phis, ys)


def padasip_adapt(phis: np.ndarray, ys: np.ndarray) -> np.ndarray:
    """padasip's per-step path: one ``adapt(d_k, x_k)`` per measurement."""
    import padasip as pa

    f = pa.filters.FilterRLS(N, mu=LAM, eps=EPS_PADASIP, w="zeros")
    adapt = f.adapt
    for x, d in zip(phis, ys):
        adapt(d, x)
    return f.w


def make_single(kind: str) -> E.Estimator:
    if kind == "CRF":
        return E.CRF(np.zeros(N), np.eye(N) / EPS_PADASIP, LAM)
    return E.VRF(np.zeros(N), np.eye(N) / EPS_PADASIP, beta=1 / LAM)


def ours_update(kind: str, phis: np.ndarray, ys: np.ndarray) -> E.Estimator:
    """Our per-step path: one ``update(phi_k, y_k)`` per measurement, the same loop as padasip's."""
    est = make_single(kind)
    update = est.update
    for x, d in zip(phis, ys):
        update(x, d)
    return est


def ours_update_batch(phis: np.ndarray, ys: np.ndarray) -> E.Estimator:
    """Batched ``update``: ``phis`` ``(K, B, 1, n)``, ``ys`` ``(K, B, 1)``."""
    B = phis.shape[1]
    est = E.CRF(np.zeros((B, N)), np.broadcast_to(np.eye(N) / EPS_PADASIP, (B, N, N)).copy(), np.full(B, LAM))
    update = est.update
    for k in range(phis.shape[0]):
        update(phis[k], ys[k])
    return est


def ours_batch(kind: str, phis: np.ndarray, ys: np.ndarray) -> E.Trajectory:
    B = phis.shape[1]
    theta0, P0 = np.zeros((B, N)), np.broadcast_to(np.eye(N) / EPS_PADASIP, (B, N, N)).copy()
    if kind == "CRF":
        est = E.CRF(theta0, P0, np.full(B, LAM))
    elif kind == "VRF":
        est = E.VRF(theta0, P0, beta=np.full(B, 1 / LAM))
    else:
        est = E.VRF(theta0, P0, beta=SaturatedResidual(eta=1.0, gamma=1.0))
    return E.run(est, phis, ys, record_P=False)


#: CPU time of this process: time the scheduler gives to other processes on this shared machine
#: is not counted (``--clock wall`` measures wall time instead).
CLOCKS = {"cpu": time.process_time, "wall": time.perf_counter}
clock = CLOCKS["cpu"]


def timed(fn: Callable[[], object]) -> float:
    t = clock()
    fn()
    return clock() - t


def per_step_rates(phis: np.ndarray, ys: np.ndarray, chunk: int) -> tuple[float, float, float]:
    """Steps/s of padasip's ``adapt``, our CRF ``update`` and VRF ``update`` on the same rows.

    The three take turns every ``chunk`` measurements (their states carried over, the order
    rotated), so that a change of load on the machine hits all three alike.
    """
    import padasip as pa

    f = pa.filters.FilterRLS(N, mu=LAM, eps=EPS_PADASIP, w="zeros")
    loops = (f.adapt, make_single("CRF").update, make_single("VRF").update)
    spent = [0.0, 0.0, 0.0]
    for j, c0 in enumerate(range(0, phis.shape[0], chunk)):
        X, D = phis[c0 : c0 + chunk], ys[c0 : c0 + chunk]
        for i in (j % 3, (j + 1) % 3, (j + 2) % 3):
            step = loops[i]
            t = clock()
            if i == 0:
                for x, d in zip(X, D):
                    step(d, x)
            else:
                for x, d in zip(X, D):
                    step(x, d)
            spent[i] += clock() - t
    K = phis.shape[0]
    return K / spent[0], K / spent[1], K / spent[2]


def summary(rates: list[float]) -> str:
    return f"median {statistics.median(rates):12,.0f}   (min {min(rates):12,.0f}, max {max(rates):12,.0f})"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--steps", type=int, default=20_000, help="steps of the single-trajectory runs")
    ap.add_argument("--batch", type=int, default=10_000, help="B, trajectories of the batched runs")
    ap.add_argument("--batch-steps", type=int, default=100, help="steps of the batched runs")
    ap.add_argument("--law-steps", type=int, default=20, help="steps of the batched VRF-with-law run")
    ap.add_argument("--chunk", type=int, default=1000, help="measurements per turn in the per-step comparison")
    ap.add_argument("--clock", choices=sorted(CLOCKS), default="cpu", help="CPU time of this process or wall time")
    args = ap.parse_args(argv)
    global clock
    clock = CLOCKS[args.clock]

    rng = np.random.default_rng(0)
    theta = rng.standard_normal(N)
    K, B, Kb = args.steps, args.batch, args.batch_steps
    phis = rng.standard_normal((K, N))
    ys = phis @ theta + 0.1 * rng.standard_normal(K)
    bphis = rng.standard_normal((Kb, B, N))
    bys = bphis @ theta + 0.1 * rng.standard_normal((Kb, B))
    bphis[:, 0] = phis[:Kb]  # trajectory 0 of the batch sees the single-trajectory data
    bys[:, 0] = ys[:Kb]

    # -- agreement -------------------------------------------------------------------------
    tol = 50 * np.finfo(float).eps * K
    w = padasip_run(phis, ys)
    ours = ours_single(phis, ys)
    d_pad = np.max(np.abs(w - ours.theta[:K])) / np.max(np.abs(ours.theta))
    tb = ours_batch("CRF", bphis, bys)
    d_bat = np.max(np.abs(tb.theta[:, 0] - ours.theta[: Kb + 1])) / np.max(np.abs(ours.theta))
    tv = ours_batch("VRF", bphis, bys)
    d_vrf = np.max(np.abs(tv.theta - tb.theta)) / np.max(np.abs(tb.theta))
    sym = bool(np.array_equal(ours.P, np.swapaxes(ours.P, -1, -2)))
    scale = np.max(np.abs(ours.theta))
    w_adapt = padasip_adapt(phis, ys)
    d_adapt = np.max(np.abs(w_adapt - ours.theta[-1])) / scale
    online = {kind: ours_update(kind, phis, ys) for kind in ("CRF", "VRF")}
    d_upd = max(np.max(np.abs(est.theta - ours.theta[-1])) / scale for est in online.values())
    d_updP = max(np.max(np.abs(est.P - ours.P[-1])) / np.max(np.abs(ours.P[-1])) for est in online.values())
    sym_upd = all(np.array_equal(est.P, est.P.T) for est in online.values())
    certified = min(est._online.steps for est in online.values())
    bphis4, bys3 = bphis[:, :, None, :], bys[:, :, None]
    ob = ours_update_batch(bphis4, bys3)
    d_ubat = np.max(np.abs(ob.theta - tb.theta[-1])) / np.max(np.abs(tb.theta))
    ob_checked = ob._online.checked
    print(f"n = {N}, p = 1, lambda = {LAM}, P_0 = I/{EPS_PADASIP} = {1 / EPS_PADASIP:g} I, theta_0 = 0")
    print(f"agreement (max |difference| / max |theta|, tolerance 50 eps K = {tol:.1e}):")
    print(f"  padasip FilterRLS vs CRF, {K} steps:          {d_pad:.2e}")
    print(f"  batched CRF (trajectory 0) vs single CRF:     {d_bat:.2e}")
    print(f"  batched VRF(beta = 1/lambda) vs batched CRF:  {d_vrf:.2e}")
    print(f"  P_k exactly symmetric at every step (single): {sym}")
    print(f"  padasip adapt() loop vs CRF, theta_K:         {d_adapt:.2e}")
    print(f"  update() loop (CRF, VRF) vs run(), theta_K:   {d_upd:.2e} (P_K: {d_updP:.2e})")
    print(f"  batched update() vs batched run(), theta_K:   {d_ubat:.2e}")
    print(f"  update(): P_K exactly symmetric:              {sym_upd}")
    print(
        f"  update() steps on the certificate: single {certified}/{K}, batched "
        f"{B * Kb - ob_checked}/{B * Kb} trajectory-steps (the rest: the checked update's arithmetic and tests)"
    )
    agree = max(d_pad, d_bat, d_vrf, d_adapt, d_upd, d_updP, d_ubat) <= tol and sym and sym_upd
    if not agree:
        print("AGREEMENT FAILED: timings below compare different computations", file=sys.stderr)

    # -- timings, interleaved --------------------------------------------------------------
    t_pad, t_one, t_crf, t_vrf, t_law = [], [], [], [], []
    t_adapt, t_ucrf, t_uvrf, t_ubat = [], [], [], []
    law_phis, law_ys = bphis[: args.law_steps], bys[: args.law_steps]
    for _ in range(args.repeats):
        t_pad.append(K / timed(lambda: padasip_run(phis, ys)))
        t_one.append(K / timed(lambda: ours_single(phis, ys)))
        a, c, v = per_step_rates(phis, ys, args.chunk)
        t_adapt.append(a)
        t_ucrf.append(c)
        t_uvrf.append(v)
        t_crf.append(B * Kb / timed(lambda: ours_batch("CRF", bphis, bys)))
        t_vrf.append(B * Kb / timed(lambda: ours_batch("VRF", bphis, bys)))
        t_ubat.append(B * Kb / timed(lambda: ours_update_batch(bphis4, bys3)))
        t_law.append(B * args.law_steps / timed(lambda: ours_batch("law", law_phis, law_ys)))
    print(f"\nrates over {args.repeats} interleaved repeats (steps/s; batched: trajectory-steps/s, B = {B}):")
    print(f"  padasip FilterRLS.run, single         {summary(t_pad)}")
    print(f"  padasip FilterRLS.adapt per step      {summary(t_adapt)}")
    print(f"  CRF via estimators.run, single        {summary(t_one)}")
    print(f"  CRF batched run                       {summary(t_crf)}")
    print(f"  VRF batched run, constant beta        {summary(t_vrf)}")
    print(f"  VRF batched run, law (4.28) [info]    {summary(t_law)}")
    print(f"  CRF update() per step                 {summary(t_ucrf)}")
    print(f"  VRF update() per step, constant beta  {summary(t_uvrf)}")
    print(f"  CRF batched update() per step         {summary(t_ubat)}")

    med = statistics.median

    def ratio(ours: list[float], peer: list[float], target: float | None) -> tuple[list[float], float, float | None]:
        return [a / b for a, b in zip(ours, peer)], med(ours) / med(peer), target

    ratios = {
        "single CRF run / padasip run": ratio(t_one, t_pad, TARGET_SINGLE),
        "batched CRF run / padasip run": ratio(t_crf, t_pad, TARGET_BATCH),
        "batched VRF run / padasip run": ratio(t_vrf, t_pad, TARGET_BATCH),
        "batched VRF law run / padasip [info]": ratio(t_law, t_pad, None),
        "CRF update() / padasip adapt()": ratio(t_ucrf, t_adapt, TARGET_SINGLE),
        "VRF update() / padasip adapt()": ratio(t_uvrf, t_adapt, TARGET_SINGLE),
        "batched CRF update() / padasip adapt()": ratio(t_ubat, t_adapt, TARGET_BATCH),
    }
    print("\nratios (of medians; range of per-repeat ratios):")
    ok = agree
    for name, (per, r, target) in ratios.items():
        verdict = "" if target is None else ("  meets" if r >= target else "  MISSES") + f" target >= {target:g}x"
        print(f"  {name:38s} {r:8.1f}x   ({min(per):.1f}x .. {max(per):.1f}x){verdict}")
        if target is not None:
            ok = ok and r >= target
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())

"""Benchmark of the reference oracles (a script, not a test).  Run: ``PYTHONPATH=. python benchmarks/oracles.py``.

1. The reference CRF (:class:`oracles.numerics.reference.CRF`, Arb backend at 50 digits, the default) against a
   naive mpmath-matrix CRF at 50 digits (``mpmath.matrix`` arithmetic, ``mpmath.inverse`` of the
   innovation matrix every step), same data, same run, n = 4, p = 1.  Target: >= 20x.  The
   reference's mpmath backend is timed too, for information.
2. An Arb-certified run of 10^3 CRF steps, n = 4, lam = 0.99: every theta_k and P_k (all 1001 steps)
   with relative radius <= 1e-30.  Reports the precision that achieved it and the time.

Timings are the best of ``--repeat`` runs (the machine has 2 noisy cores).
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import mpmath
import numpy as np

# This script is named like the package it measures: drop its own folder from the import path
# (python puts it first) and make sure the repository root is there.
_HERE = Path(__file__).resolve().parent
sys.path[:] = [p for p in sys.path if Path(p or ".").resolve() != _HERE]
sys.path.insert(0, str(_HERE.parent))

from oracles import reference as R  # noqa: E402

N, LAM = 4, 0.99


def naive_crf(phis: np.ndarray, ys: np.ndarray, digits: int = 50) -> list:
    """(3.3)-(3.4) written directly with mpmath matrices, as one would without a reference library."""
    mp = mpmath.MPContext()
    mp.dps = digits
    lam = mp.mpf(LAM)
    P = mp.eye(N)
    theta = mp.zeros(N, 1)
    for phi_row, y in zip(phis.tolist(), ys.tolist()):
        phi = mp.matrix([phi_row])
        S = lam * mp.eye(1) + phi * P * phi.T
        K = P * phi.T * mp.inverse(S)
        theta = theta + K * (mp.matrix([[y]]) - phi * theta)
        P = (P - K * phi * P) / lam
    return [theta[i, 0] for i in range(N)]


def best(fn, repeat: int) -> tuple[float, object]:
    t_best, out = float("inf"), None
    for _ in range(repeat):
        t = time.perf_counter()
        out = fn()
        t_best = min(t_best, time.perf_counter() - t)
    return t_best, out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=300, help="steps of the speed comparison")
    ap.add_argument("--repeat", type=int, default=7)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    rng = np.random.default_rng(args.seed)
    phis, ys = rng.standard_normal((args.steps, N)), rng.standard_normal(args.steps)
    theta0, P0 = np.zeros(N), np.eye(N)

    runs = {
        "naive": lambda: naive_crf(phis, ys),
        "arb": lambda: R.run(R.CRF(theta0, P0, LAM, digits=50), phis, ys),
        "mpmath": lambda: R.run(R.CRF(theta0, P0, LAM, backend="mpmath", digits=50), phis, ys),
    }
    times = {k: float("inf") for k in runs}
    outs: dict = {}
    for _ in range(args.repeat):  # interleaved, best of each: robust to load that comes and goes
        for k, fn in runs.items():
            t, outs[k] = best(fn, 1)
            times[k] = min(times[k], t)
    t_naive, t_arb, t_mp = times["naive"], times["arb"], times["mpmath"]
    th_naive, traj, traj_mp = outs["naive"], outs["arb"], outs["mpmath"]
    agree = max(
        abs(float(traj.backend.to_fraction(a) - traj_mp.backend.to_fraction(b)))
        for a, b in zip(traj.theta[-1], th_naive)
    )
    ratio = t_naive / t_arb
    print(f"1. CRF, n = {N}, p = 1, lam = {LAM}, {args.steps} steps, 50 digits (best of {args.repeat})")
    print(f"   naive mpmath-matrix CRF        {t_naive * 1e3 / args.steps:8.3f} ms/step")
    print(
        f"   reference CRF, arb (default)   {t_arb * 1e3 / args.steps:8.3f} ms/step   ratio {ratio:6.1f}x  "
        f"(target >= 20x: {'met' if ratio >= 20 else f'MISSED by {20 / ratio:.1f}x'})"
    )
    print(
        f"   reference CRF, mpmath backend  {t_mp * 1e3 / args.steps:8.3f} ms/step   ratio {t_naive / t_mp:6.1f}x  "
        "(information: the same mpmath matrices as the naive code)"
    )
    print(f"   |theta_K(reference) - theta_K(naive)| = {agree:.1e}; reference relative radius {traj.rel_radius():.1e}")

    K = 1000
    phis, ys = rng.standard_normal((K, N)), rng.standard_normal(K)
    t0 = time.perf_counter()
    cert = R.certify_run(lambda b: R.CRF(theta0, P0, LAM, backend=b), phis, ys, target=1e-30)
    t_cert = time.perf_counter() - t0
    traj = cert.trajectory
    print(
        f"2. Arb-certified CRF, n = {N}, lam = {LAM}, {K} steps: every theta_k and P_k (k = 0..{K}) with relative "
        "radius <= 1e-30"
    )
    print(
        f"   achieved {cert.rel_radius:.2e} at {cert.prec} bits in {t_cert:.2f} s "
        f"(attempts: {', '.join(f'{p} bits -> {r:.1e}' for p, r in cert.attempts)})"
    )
    print(
        f"   worst output: {traj.worst()[0]} at step {traj.worst()[1]}; target "
        f"{'met' if cert.rel_radius <= 1e-30 else 'MISSED'}"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

"""Evidence for the agreement model of ``oracles.check``: neither loose nor tight.

    PYTHONPATH=. python benchmarks/check_evidence.py                 # mutants + 300 cases per algorithm
    PYTHONPATH=. python benchmarks/check_evidence.py --cases 1500    # the deep campaign's size

1. Not loose: every mutant of ``tests/mutants.py`` is found by ``oracles.check`` at its default
   budget; on its minimal case the table gives the *escape factor*, the smallest power of 10 by
   which every tolerance must be inflated for the mutant to pass there, and which common fixed
   tolerances (relative 1e-6 and 1e-9 on theta and P) would have let it through.
2. Not tight: the project's estimators over ``--cases`` fuzzed cases per algorithm: no failure, and
   the distribution of the largest error/tolerance ratio per case.

Timings are of this machine (2 cores, shared); the ratios, not the seconds, are the result.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

_ROOT = Path(__file__).resolve().parents[1]
sys.path[:] = [p for p in sys.path if Path(p or ".").resolve() != _ROOT / "benchmarks"]  # benchmarks/estimators.py
sys.path[:0] = [str(_ROOT), str(_ROOT / "tests")]

from mutants import CORRECT, MUTANTS  # noqa: E402

import oracles  # noqa: E402
from oracles.conformance.campaign import replay  # noqa: E402


def fixed_tolerance_passes(m, f, rtol: float) -> bool:
    """Whether the mutant's minimal case passes ``||x_hat - x|| <= rtol ||x||`` on theta and P."""
    out = replay(m.factory, f.to_json(), tolerance_scale=1e30)  # run it; read the errors
    ag = out.agreement
    if ag is None:
        return False
    ok = bool(np.all(ag.rel_theta[: ag.checked] <= rtol))
    if ag.rel_P is not None:
        ok &= bool(np.all(ag.rel_P[: ag.checked] <= rtol))
    return ok and f.kind in ("theta", "P", "no-update")


def mutants() -> list[dict]:
    rows = []
    print(f"{'mutant':22} {'bug':58} {'found':>5} {'s':>5}  {'kind':9} {'escape':>7}  slips past rtol 1e-6 / 1e-9")
    for m in MUTANTS:
        t0 = time.perf_counter()
        r = oracles.check(m.factory, m.algorithm)
        dt = time.perf_counter() - t0
        if r.passed:
            print(f"{m.name:22} {m.bug:58} SURVIVED")
            rows.append({"mutant": m.name, "survived": True})
            continue
        f = r.failures[0]
        data = f.to_json()
        escape = next(
            (10.0**j for j in range(0, 80) if not replay(m.factory, data, tolerance_scale=10.0**j).failed), None
        )
        s6, s9 = fixed_tolerance_passes(m, f, 1e-6), fixed_tolerance_passes(m, f, 1e-9)
        good = not replay(CORRECT[m.algorithm], data).failed
        print(
            f"{m.name:22} {m.bug[:58]:58} {r.cases:5d} {dt:5.1f}  {f.kind:9} {escape:7.0e}  "
            f"{'yes' if s6 else 'no':>3} / {'yes' if s9 else 'no':>3}{'' if good else '  (correct code fails too!)'}"
        )
        rows.append(
            {
                "mutant": m.name,
                "bug": m.bug,
                "cases": r.cases,
                "seconds": round(dt, 1),
                "kind": f.kind,
                "escape_factor": escape,
                "slips_rtol_1e-6": s6,
                "slips_rtol_1e-9": s9,
                "case": f.case.describe(),
            }
        )
    return rows


def campaign(cases: int, seed: int) -> dict:
    out = {}
    total, t_all = 0, time.perf_counter()
    print(f"\n{'algorithm':9} {'cases':>6} {'s':>6}  {'statuses':48}  error/tolerance p50 p90 p99 max")
    for i, (alg, fac) in enumerate(CORRECT.items()):
        r = oracles.check(fac, alg, cases=cases, seed=seed + i)
        q = r.ratio_quantiles()
        st = ", ".join(f"{k} {v}" for k, v in sorted(r.statuses.items()))
        print(
            f"{alg:9} {r.cases:6d} {r.elapsed:6.1f}  {st:48}  "
            + " ".join(f"{q.get(k, float('nan')):.2g}" for k in ("p50", "p90", "p99", "max"))
            + ("" if r.passed else f"  FAILED: {r.failures[0]}")
        )
        total += r.cases
        out[alg] = {
            "passed": r.passed,
            "cases": r.cases,
            "statuses": dict(r.statuses),
            "ratios": q,
            "seconds": r.elapsed,
        }
    print(f"total {total} cases in {time.perf_counter() - t_all:.0f} s")
    return out


class Conventional:
    """(4.2)-(4.3) exactly as printed: P_{k+1} first, then theta_{k+1} = theta_k + P_{k+1} phi^T e."""

    def __init__(self, theta0, P0, lam, dtype=np.float64):
        self.dtype = dtype
        self.theta, self.P, self.lam = np.array(theta0, dtype), np.array(P0, dtype), dtype(lam)

    def update(self, phi, y):
        phi, y = np.asarray(phi, self.dtype), np.asarray(y, self.dtype)
        P, lam = self.P, self.lam
        S = lam * np.eye(phi.shape[0], dtype=self.dtype) + phi @ P @ phi.T
        self.P = (P - P @ phi.T @ np.linalg.solve(S, phi @ P)) / lam
        self.theta = self.theta + self.P @ phi.T @ (y - phi @ self.theta)
        return {}


def textbook(cases: int, seed: int) -> dict:
    """The conventional (4.2)-(4.3) CRF in binary64 and in binary32 (declared): no case fails."""
    out = {}
    print(f"\n{'textbook CRF':22} {'cases':>6} {'s':>6}  verdicts; weakness groups (digits lost)")
    for name, dt, prec in (
        ("conventional binary64", np.float64, None),
        ("conventional binary32", np.float32, "binary32"),
    ):
        fac = lambda th, P, lam, dt=dt: Conventional(th, P, lam, dt)  # noqa: E731
        r = oracles.check(fac, "crf", cases=cases, seed=seed, precision=prec)
        v = ", ".join(f"{k} {n}" for k, n in r.verdicts.items())
        w = "; ".join(f"{g.cause} [{g.regime}] {g.digits_lost:.1f}" for g in r.groups[:8])
        print(f"{name:22} {r.cases:6d} {r.elapsed:6.1f}  {v}; {w}", flush=True)
        out[name] = {"passed": r.passed, "cases": r.cases, "verdicts": dict(r.verdicts), "groups": w}
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--cases", type=int, default=300, help="cases per algorithm for the false-alarm campaign")
    ap.add_argument("--seed", type=int, default=2000)
    ap.add_argument("--json", type=Path, help="also write the results here")
    ap.add_argument("--skip-mutants", action="store_true")
    ap.add_argument("--skip-campaign", action="store_true")
    ap.add_argument("--textbook", type=int, default=0, help="cases for each textbook CRF (0: skip)")
    a = ap.parse_args()
    res = {
        "textbook": textbook(a.textbook, a.seed) if a.textbook else {},
        "mutants": [] if a.skip_mutants else mutants(),
        "campaign": {} if a.skip_campaign else campaign(a.cases, a.seed),
    }
    if a.json:
        a.json.write_text(json.dumps(res, indent=1))


if __name__ == "__main__":
    main()

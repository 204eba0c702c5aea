"""Public RLS implementations through ``oracles.check``, with adapters written as a user would.

    pip install -e '.[peers]'            # padasip, statsmodels, sysidentpy (not in CI)
    python benchmarks/peers.py [--cases 100] [--seed 0] [--json out.json]

Each adapter uses the library's public API only and declares the profile the library supports
(``p = 1``; ``P_0 = I / delta`` is a scaled identity; ``theta_0 = 0`` where the library starts
there).  The table gives the verdict, the groups' causes and the digits lost; the README's
conformance section holds the table of a run.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import oracles  # noqa: E402


class Padasip:
    """``padasip.filters.FilterRLS(n, mu=lam, eps=delta, w=theta0)``: ``mu`` is the forgetting factor,
    ``R = I / eps`` the covariance; one ``adapt(d, x)`` per measurement."""

    def __init__(self, theta0, P0, lam):
        import padasip as pa

        self.f = pa.filters.FilterRLS(len(theta0), mu=lam, eps=1.0 / P0[0, 0], w=np.array(theta0, float))

    @property
    def theta(self):
        return self.f.w

    @property
    def P(self):
        return self.f.R

    def update(self, phi, y):
        self.f.adapt(float(y[0]), np.asarray(phi[0], float))
        return {}


class StatsmodelsRLS:
    """``statsmodels.api.RecursiveLS(endog, exog)`` initialised with ``initialize_known(theta0, P0)``
    and re-filtered on the data so far at each update (its filter is not incremental);
    ``recursive_coefficients.filtered`` is theta, and the covariance is the filtered state
    covariance ``filter_results.filtered_state_cov`` the results expose."""

    def __init__(self, theta0, P0):
        self.theta0, self.P0 = np.array(theta0, float), np.array(P0, float)
        self.X, self.y = [], []
        self.theta, self.P = self.theta0.copy(), self.P0.copy()

    def update(self, phi, y):
        import statsmodels.api as sm

        self.X.append(np.asarray(phi[0], float))
        self.y.append(float(y[0]))
        mod = sm.RecursiveLS(np.array(self.y), np.array(self.X))
        mod.initialize_known(self.theta0, self.P0)
        res = mod.fit()
        self.theta = np.asarray(res.recursive_coefficients.filtered)[:, -1]
        self.P = np.asarray(res.filter_results.filtered_state_cov)[:, :, -1]
        return {}


class Sysidentpy:
    """``sysidentpy.parameter_estimation.RecursiveLeastSquares(lam=lam, delta=1/c).optimize(psi, y)``
    on the data so far (a batch API); ``theta_evolution`` holds the estimates.  It starts from
    ``theta_0 = 0``, ``P_0 = I / delta`` and exposes no covariance (theta is checked alone)."""

    def __init__(self, theta0, P0, lam):
        self.lam, self.delta = float(lam), 1.0 / float(P0[0, 0])
        self.theta = np.zeros(len(theta0))
        self.X, self.y = [], []

    P = None

    def update(self, phi, y):
        from sysidentpy.parameter_estimation import RecursiveLeastSquares

        self.X.append(np.asarray(phi[0], float))
        self.y.append(float(y[0]))
        est = RecursiveLeastSquares(lam=self.lam, delta=self.delta)
        est.optimize(np.array(self.X), np.array(self.y)[:, None])
        self.theta = np.asarray(est.theta_evolution)[:, -1]
        return {}


PEERS = {
    "padasip FilterRLS": ("crf", lambda th, P, lam: Padasip(th, P, lam), {"theta0": "any"}),
    "statsmodels RecursiveLS": ("rls", lambda th, P: StatsmodelsRLS(th, P), {"theta0": "any", "P0": "any"}),
    "sysidentpy RecursiveLeastSquares": ("crf", lambda th, P, lam: Sysidentpy(th, P, lam), {"theta0": "zero"}),
}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--cases", type=int, default=100)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--json", type=Path)
    a = ap.parse_args()
    rows = []
    print(
        "| implementation | algorithm, profile | verdict | cases (fails / weak) | groups: cause [regime] digits lost |"
    )
    print("|---|---|---|---|---|")
    for name, (alg, fac, prof) in PEERS.items():
        kw = {"n": (1, 4), "p": 1, "P0": prof.get("P0", "scaled-identity"), "theta0": prof["theta0"]}
        r = oracles.check(fac, alg, cases=a.cases, seed=a.seed, long_horizon=0, laws=False, rules=False, **kw)
        groups = "; ".join(f"{g.cause} [{g.regime}] {g.digits_lost:.1f}" for g in r.groups[:6])
        more = f" (+{len(r.groups) - 6} more)" if len(r.groups) > 6 else ""
        prof_txt = f"{alg}, p = 1, P0 {kw['P0']}, theta0 {kw['theta0']}"
        print(
            f"| {name} | {prof_txt} | {r.verdict} | {r.cases} ({r.verdicts['fails']} / "
            f"{r.verdicts['conforms-with-weaknesses']}) | {groups}{more} |",
            flush=True,
        )
        rows.append({"implementation": name, "report": r.to_json()})
    if a.json:
        a.json.write_text(json.dumps(rows, indent=1, default=str))


if __name__ == "__main__":
    main()

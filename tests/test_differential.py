"""Differential tests: every fast estimator against the cost minimisers of the definition oracle
(independent of every recursion), with the tolerance the agreement model predicts; and, behind
``--deep``, the zero-false-alarm campaign of more than 10^4 fuzzed cases against the reference and
the mutants' kill rates over several seeds.

EFRA and MRLS are modified recursions and SGD descends a sequence of costs: the thesis defines no
cost they minimise, so they are checked against their reference only (tests/test_check.py and the
deep campaign here).
"""

from __future__ import annotations

import json
import os
import time
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from mutants import CORRECT, MUTANTS

import oracles
from oracles import agreement as A
from oracles import definitions as D
from oracles import strategies as S
from oracles.backends import ExactBackend
from oracles.cases import Case, solve_reference
from oracles.trace import evaluate, run_candidate

EX = ExactBackend()


def _dd(M) -> tuple[np.ndarray, np.ndarray]:
    rows = EX.rows(M)
    q = [[EX.to_fraction(x) for x in r] for r in rows]
    hi = np.array([[float(x) for x in r] for r in q])
    lo = np.array([[float(x - Fraction(float(x))) for x in r] for r in q])
    return hi, lo


def definition_trajectory(case: Case, steps: int) -> A.ExactTrajectory:
    """``theta_{k+1}`` = argmin of the k-th cost and ``P_{k+1}`` = the inverse of its Hessian, in
    rationals, from :mod:`oracles.definitions`; state 0 is the input."""
    th0, P0, phis, ys = case.theta0, case.P0, case.phis[:steps], case.ys[:steps]
    prm = case.params
    c = 1
    if case.algorithm == "rls":
        mins, c = D.rls(th0, P0, phis, ys, backend="exact"), 2  # (2.11) carries a factor 1/2
    elif case.algorithm == "crf":
        mins = D.crf(th0, P0, prm["lam"], phis, ys, backend="exact")
    elif case.algorithm == "vrf":
        mins = D.vrf(th0, P0, np.asarray(prm["beta"])[:steps], phis, ys, backend="exact")
    else:
        Q = None if prm.get("Q") is None else np.asarray(prm["Q"])[:steps]
        mins = D.matrix_forgetting(th0, P0, np.asarray(prm["B"])[:steps], phis, ys, Q, backend="exact")
    th = [(th0, np.zeros_like(th0))] + [tuple(a[:, 0] for a in _dd(m.theta)) for m in mins.minima]
    Ps = [(P0, np.zeros_like(P0))] + [_dd(EX.inv(EX.scale(c, m.A))) for m in mins.minima]
    z = np.zeros(len(th))
    return A.ExactTrajectory(
        np.array([t[0] for t in th]),
        np.array([t[1] for t in th]),
        np.array([p[0] for p in Ps]),
        np.array([p[1] for p in Ps]),
        z,
        z.copy(),
        {},
        "exact",
        None,
    )


@pytest.mark.parametrize("algorithm", ["rls", "crf", "vrf", "matrix"])
def test_fast_estimators_agree_with_the_minimisers_of_their_costs(algorithm):
    """(2.13), (4.1), (4.5) and (6.1) with (6.14)-(6.16), including exactly singular R_k."""
    compared = []

    @settings(max_examples=16, deadline=None, database=None, suppress_health_check=list(HealthCheck))
    @given(
        S.cases(algorithm, n=(1, 3), p=(1, 2), length=(1, 8), long_horizon=0, laws=False, rules=False, scenarios=False)
    )
    def run(case):
        out = evaluate(CORRECT[algorithm], case)
        if out.status in ("ill-posed", "undecidable", "refused") or out.checked < 2:
            return
        assert out.status in ("pass", "beyond-precision"), out.message
        steps = out.checked - 1
        tr = run_candidate(CORRECT[algorithm], case)
        defn = definition_trajectory(case, steps)
        pred = solve_reference(case.truncated(steps), 2.0**-53).prediction
        ag = A.compare(tr.theta, tr.P, defn, pred)
        assert ag.verdict in ("pass", "beyond-precision"), f"{case.describe()}: {ag.summary()}"
        compared.append(ag.checked)
        if "singular-R" in case.labels:
            compared.append(0)

    run()
    assert compared and sum(compared) >= 10
    if algorithm == "matrix":
        assert 0 in compared  # an exactly singular R_k was among them


# -- deep: the campaign of more than 10^4 cases -------------------------------------------------------
DEEP_CASES = {"rls": 1500, "crf": 1600, "vrf": 1600, "efra": 1300, "mrls": 1300, "matrix": 1500, "sgd": 1400}


@pytest.mark.deep
def test_deep_campaign_raises_no_false_alarm_on_more_than_ten_thousand_cases():
    summary = {}
    total = 0
    t0 = time.perf_counter()
    for i, (alg, n_cases) in enumerate(DEEP_CASES.items()):
        r = oracles.check(CORRECT[alg], alg, cases=n_cases, seed=1000 + i)
        assert r.passed, r.summary()
        total += r.cases
        q = r.ratio_quantiles()
        summary[alg] = {
            "cases": r.cases,
            "statuses": dict(r.statuses),
            "error_over_tolerance": q,
            "states_checked": r.states_checked,
            "states_total": r.states_total,
            "elapsed": round(r.elapsed, 1),
            "histogram_log10": np.histogram(np.log10(np.maximum(r.ratios, 1e-12)), bins=range(-12, 2))[0].tolist(),
        }
        print(f"\n{r.summary()}")
    assert total >= 10_000
    summary["total"] = {"cases": total, "elapsed": round(time.perf_counter() - t0, 1)}
    print(json.dumps(summary["total"]))
    out = os.environ.get("LTF_DEEP_REPORT")
    if out:
        with open(out, "w") as fh:
            json.dump(summary, fh, indent=1)


@pytest.mark.deep
@pytest.mark.parametrize("mutant", MUTANTS, ids=[m.name for m in MUTANTS])
def test_deep_every_mutant_is_found_with_several_seeds(mutant):
    found = [not oracles.check(mutant.factory, mutant.algorithm, seed=s).passed for s in (1, 2, 3, 4, 5)]
    assert all(found), f"{mutant.name}: found with {sum(found)} of 5 seeds"

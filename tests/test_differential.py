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
from oracles import strategies as S
from oracles.conformance import agreement as A
from oracles.conformance import case_strategies as CS
from oracles.conformance.cases import Case, solve_reference
from oracles.conformance.trace import evaluate, run_candidate
from oracles.numerics import definitions as D
from oracles.numerics.backends import ExactBackend

EX = ExactBackend()


def _dd(M) -> tuple[np.ndarray, np.ndarray]:
    rows = EX.rows(M)
    q = [[EX.to_fraction(x) for x in r] for r in rows]
    hi = np.array([[float(x) for x in r] for r in q])
    lo = np.array([[float(x - Fraction(float(x))) for x in r] for r in q])
    return hi, lo


def definition_trajectory(case: Case, steps: int) -> A.ExactTrajectory:
    """``theta_{k+1}`` = argmin of the k-th cost and ``P_{k+1}`` = the inverse of its Hessian, in
    rationals, from :mod:`oracles.numerics.definitions`; state 0 is the input."""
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
        CS.cases(algorithm, n=(1, 3), p=(1, 2), length=(1, 8), long_horizon=0, laws=False, rules=False, scenarios=False)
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
DEEP_CASES = {"rls": 2000, "crf": 2100, "vrf": 2100, "efra": 1800, "mrls": 1800, "matrix": 2000, "sgd": 1900}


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


# -- matrix forgetting against the certified reference: VDF/VRDF rules, repeated eigenvalues, singular R_k -------
def _rule_case(draw, kind: str):
    """A VDF or VRDF case whose P_0 has distinct, nearly repeated (gap 1e-4 .. 1e-12) or exactly repeated
    eigenvalues; regressors of every size around eps, so that excited and unexcited directions both occur."""
    from hypothesis import strategies as st

    from estimators.matrix import VDF, VRDF

    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    n = draw(st.integers(2, 3))
    p = draw(st.integers(1, 2))
    K = draw(st.integers(2, 8))
    spectrum = draw(st.sampled_from(["distinct", "nearly-repeated", "repeated"]))
    d = rng.uniform(0.5, 3.0, n)
    if spectrum == "nearly-repeated":
        d[1] = d[0] * (1 + 10.0 ** -draw(st.integers(4, 12)))
    elif spectrum == "repeated":
        d[:] = d[0]
    Qm, _ = np.linalg.qr(rng.standard_normal((n, n)))
    P0 = (Qm * d) @ Qm.T if spectrum == "distinct" else np.diag(d)  # diagonal: exactly repeated in float
    P0 = 0.5 * (P0 + P0.T)
    phis = rng.standard_normal((K, p, n)) * 10.0 ** rng.uniform(-1, 1, (K, 1, 1))
    ys = rng.standard_normal((K, p))
    eps = float(10.0 ** rng.uniform(-1, 0.5))
    rule = (
        VDF(float(draw(st.sampled_from([0.5, 0.9, 0.99]))), eps=eps)
        if kind == "vdf"
        else VRDF(float(rng.uniform(1, 4)), eps=eps)
    )
    return Case("matrix", rng.standard_normal(n), P0, phis, ys, {"B": rule}, (kind, spectrum))


def _certified_rule_check(case, tr, u: float) -> tuple[int, int]:
    """Each reported B_k against the certified rule (oracles.numerics.reference.matrix.direction_rule_matrix) on the
    candidate's own P_k (exact binary values), within the float eigensolver's error: the projector of a
    cluster moves by gamma ||P_k|| / gap, so ||B_hat - B|| <= 8 |f - 1| gamma (1 + ||P_k|| / gap) + 8 gamma f.
    Steps where the rule is ill-defined (a repeated eigenvalue with mixed excitation) or the excitation test
    is closer to eps than the eigensolver can resolve are skipped.  Returns (steps compared, steps skipped)."""
    from estimators.matrix import VDF
    from oracles.numerics.backends import PrecisionNotReached, certify
    from oracles.numerics.reference.matrix import IllDefinedRuleError, direction_rule_matrix

    rule = case.params["B"]
    n = case.n
    g = (4 * n + 4) * u / (1 - (4 * n + 4) * u)
    Bs = np.asarray(tr.extras["B"]).reshape(-1, n, n)
    betas = None if isinstance(rule, VDF) else np.asarray(tr.extras["beta"]).reshape(-1)
    compared = skipped = 0
    for k in range(min(len(Bs), tr.P.shape[0] - 1)):
        Pk = 0.5 * (tr.P[k] + tr.P[k].T)
        if isinstance(rule, VDF):
            f_in, f = Fraction(1) / Fraction(rule.lam), 1 / np.sqrt(rule.lam)
        else:
            f_in, f = Fraction(float(betas[k])), np.sqrt(float(betas[k]))
        try:
            res = certify(
                lambda b, P=Pk, k=k, f_in=f_in: direction_rule_matrix(
                    b, b.from_floats(P.tolist()), b.from_floats(case.phis[k].tolist()), Fraction(rule.eps), f_in, k=k
                ),
                outputs=lambda r: [r[0]],
                target=1e-12,
                max_prec=1024,
            )
        except (IllDefinedRuleError, PrecisionNotReached):
            skipped += 1
            continue
        B_cert, info = res.value
        nP = float(np.max(np.abs(np.linalg.eigvalsh(Pk))))
        gap = info["rule_gap"]
        resolve = g * (1 + 1 / gap) if np.isfinite(gap) else g
        if info["rule_margin"] * float(rule.eps) <= 4 * resolve * float(np.linalg.norm(case.phis[k])):
            skipped += 1  # the excitation test is within the float eigenvectors' error of eps
            continue
        tol = 8 * abs(f - 1) * resolve + 8 * g * f
        err = float(np.linalg.norm(Bs[k] - ARB_TO_NP(B_cert), 2))
        assert err <= tol, (
            f"{case.describe()}: B_{k} off the certified rule by {err:.3g} > {tol:.3g} (gap {gap:.3g}, ||P|| {nP:.3g})"
        )
        compared += 1
    return compared, skipped


def ARB_TO_NP(B) -> np.ndarray:
    return np.array([[float(B[i, j].mid()) for j in range(B.ncols())] for i in range(B.nrows())])


@pytest.mark.parametrize("kind", ["vdf", "vrdf"])
def test_fast_vdf_vrdf_agree_with_the_certified_rule_and_recursion(kind):
    """The fast MatrixForgetting with VDF/VRDF: every B_k is the certified, basis-free rule's on its own P_k (within
    the eigensolver's error), and its trajectory is the certified Arb recursion's given those B_k (the tolerance
    model); distinct, nearly repeated and exactly repeated eigenvalues."""
    from hypothesis import strategies as st

    seen = {"compared": 0, "skipped": 0, "nearly-repeated": 0, "repeated": 0}

    @settings(max_examples=12, deadline=None, database=None, suppress_health_check=list(HealthCheck))
    @given(st.data())
    def run(data):
        case = data.draw(st.composite(lambda draw: _rule_case(draw, kind))())
        out = evaluate(CORRECT["matrix"], case)
        assert out.status in ("pass", "beyond-precision", "undecidable"), f"{case.describe()}: {out.message}"
        tr = run_candidate(CORRECT["matrix"], case)
        c, s = _certified_rule_check(case, tr, 2.0**-53)
        seen["compared"] += c
        seen["skipped"] += s
        for lab in ("nearly-repeated", "repeated"):
            seen[lab] += lab in case.labels

    run()
    assert seen["compared"] >= 20 and seen["nearly-repeated"] and seen["repeated"], seen


def test_fast_matrix_forgetting_agrees_with_the_certified_reference_at_singular_R_k():
    """Exactly singular R_k (the Pi_k term of (6.18)): the fast estimator against the Arb reference, which
    decides the rank exactly on these dyadic data, with the tolerance model."""
    from hypothesis import strategies as st

    singular = []

    @settings(max_examples=10, deadline=None, database=None, suppress_health_check=list(HealthCheck))
    @given(S.singular_R_problems())
    def run(sp):
        case = Case("matrix", sp["theta0"], sp["P0"], sp["phis"], sp["ys"], {"B": sp["B"]}, ("singular-R",))
        out = evaluate(CORRECT["matrix"], case)
        assert out.status in ("pass", "beyond-precision"), f"{case.describe()}: {out.message}"
        singular.append(min(sp["ranks"]) < case.n)

    _ = st
    run()
    assert any(singular)


def test_the_certified_rule_check_finds_a_vdf_that_does_not_invert_lambdabar():
    from hypothesis import strategies as st
    from mutants import VdfInverted

    found = []

    @settings(max_examples=8, deadline=None, database=None, suppress_health_check=list(HealthCheck))
    @given(st.data())
    def run(data):
        case = data.draw(st.composite(lambda draw: _rule_case(draw, "vdf"))())
        tr = run_candidate(lambda th, P, B, Q=None: VdfInverted(th, P, B=B, Q=Q), case)
        try:
            _certified_rule_check(case, tr, 2.0**-53)
        except AssertionError:
            found.append(True)

    run()
    assert found

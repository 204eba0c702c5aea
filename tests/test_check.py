"""``oracles.check``: the project's estimators pass, every mutant is found (and its minimal case
replays, and slips past a tolerance looser by its margin), misbehaving candidates are reported
without crashing the campaign, and ill-posed rank decisions are recognised."""

from __future__ import annotations

import json

import numpy as np
import pytest
from mutants import CORRECT, MUTANTS
from references import MatrixForgettingCost, forgetting_matrix_for

import estimators as E
import oracles
from estimators.errors import InputError
from oracles.conformance.agreement import ALGORITHMS
from oracles.conformance.campaign import load_failure, replay
from oracles.conformance.cases import Case, case_from_json, case_to_json
from oracles.conformance.trace import evaluate

ESCAPE: dict[str, float] = {}


@pytest.mark.parametrize("algorithm", ALGORITHMS)
def test_the_projects_estimators_pass(algorithm):
    report = oracles.check(CORRECT[algorithm], algorithm, cases=40, seed=11, long_horizon=1000)
    assert report.passed and report.verdict == "conforms", report.summary()
    assert 25 <= report.cases <= 40 and sum(report.statuses.values()) == report.cases  # distinct cases
    assert report.statuses["pass"] >= 10
    assert report.ratios.size and float(report.ratios.max()) < 1.0
    json.dumps(report.to_json())  # the report serialises


@pytest.mark.parametrize("mutant", MUTANTS, ids=[m.name for m in MUTANTS])
def test_every_mutant_is_found_at_the_default_budget(mutant):
    report = oracles.check(mutant.factory, mutant.algorithm)  # default cases, seed, reach
    assert not report.passed and report.verdict == "fails", f"{mutant.name} ({mutant.bug}) survived: {report.summary()}"
    # the most severe group names the defect (a catalogued cause, never 'unknown')
    g = report.groups[0]
    assert g.verdict == "fails" and g.cause == mutant.cause, report.summary()
    unknown = sum(x.cases for x in report.groups if x.verdict == "fails" and x.cause == "unknown")
    assert unknown <= report.verdicts["fails"] // 2, report.summary()  # most failing cases are diagnosed
    f = g.failure
    assert f.case.steps <= max(1, (f.step or 0) + 1) or f.kind in ("residual", "law", "rule", "beta")
    # the minimal case replays from its JSON: the mutant still fails, the correct estimator passes
    data = json.loads(json.dumps(f.to_json()))
    again = replay(mutant.factory, data)
    assert again.failed and again.kind == f.kind
    good = replay(CORRECT[mutant.algorithm], data)
    assert not good.failed, good.message
    # the tolerance is what catches it: on this case a tolerance looser by some factor lets it pass
    escape = next(
        (10.0**j for j in range(0, 80, 2) if not replay(mutant.factory, data, tolerance_scale=10.0**j).failed), None
    )
    assert escape is not None and escape > 1.0
    ESCAPE[mutant.name] = escape


# -- candidates that misbehave --------------------------------------------------------------------------
class Raises(E.CRF):
    def update(self, phi, y):
        if self.k == 2:
            raise RuntimeError("boom")
        return super().update(phi, y)


class NaNTheta(E.CRF):
    @property
    def theta(self):
        return np.full(self.n, np.nan) if self.k >= 1 else super().theta


class ColumnTheta(E.CRF):
    @property
    def theta(self):
        return super().theta[:, None]


class NeverUpdates:
    def __init__(self, theta0, P0, lam):
        self.theta, self.P = np.array(theta0, float), np.array(P0, float)

    def update(self, phi, y):
        return {}


class MutatesPhi(E.CRF):
    def update(self, phi, y):
        out = super().update(phi, y)
        phi *= 2.0
        return out


class ReturnsList(E.CRF):
    def update(self, phi, y):
        super().update(phi, y)
        return [1, 2, 3]


class InfBeta(E.VRF):
    """Reports beta_k = inf from step 2 on (its state stays that of a correct VRF)."""

    def _step(self, state, phi, y, k):
        new, extra = super()._step(state, phi, y, k)
        if k >= 2:
            extra = {**extra, "beta": np.asarray(np.inf)}
        return new, extra


def always_raises(theta0, P0, lam):
    raise InputError("lam", "nothing", "anything")


@pytest.mark.parametrize(
    "factory, kind",
    [
        (lambda th, P, lam: Raises(th, P, lam), "exception"),
        (lambda th, P, lam: NaNTheta(th, P, lam), "non-finite"),
        (lambda th, P, lam: ColumnTheta(th, P, lam), "shape"),
        (lambda th, P, lam: NeverUpdates(th, P, lam), "no-update"),
        (lambda th, P, lam: MutatesPhi(th, P, lam), "mutated-input"),
        (lambda th, P, lam: ReturnsList(th, P, lam), "protocol"),
        (always_raises, "construction"),
    ],
    ids=["raises", "nan", "shape", "no-update", "mutates-input", "returns-list", "factory-raises"],
)
def test_a_misbehaving_candidate_is_reported_clearly_without_crashing(factory, kind):
    report = oracles.check(factory, "crf", cases=30, seed=2, long_horizon=0)
    assert not report.passed
    kinds = {f.kind for f in report.failures}
    assert kind in kinds, report.summary()
    assert all(f.message for f in report.failures)


def test_a_rate_that_is_not_finite_is_judged_not_replayed():
    # a reported beta_k = inf fails at its step; a stopped candidate whose law gives no finite rate on
    # its last state (the beta-after mutant, seed 2) is judged without the reference crashing
    report = oracles.check(lambda th, P, beta: InfBeta(th, P, beta), "vrf", cases=30, seed=2, long_horizon=0)
    assert not report.passed and "beta" in {f.kind for f in report.failures}, report.summary()
    beta_after = next(m for m in MUTANTS if m.name == "beta-after")
    assert not oracles.check(beta_after.factory, "vrf", seed=2).passed


def test_efra_refusing_infeasible_parameters_passes_refusing_feasible_ones_fails():
    report = oracles.check(CORRECT["efra"], "efra", cases=40, seed=5, long_horizon=0)
    assert report.passed and report.statuses["refused"] >= 5

    def refuses_all(theta0, P0, **kw):
        raise ValueError("no")

    bad = oracles.check(refuses_all, "efra", cases=40, seed=5, long_horizon=0)
    assert not bad.passed and bad.failures[0].kind == "refused"


class Conventional:
    """(4.2)-(4.3) exactly as printed: P_{k+1} first, then theta_{k+1} = theta_k + P_{k+1} phi^T e."""

    def __init__(self, theta0, P0, lam, dtype=np.float64):
        self.dtype = dtype
        self.theta = np.array(theta0, dtype=dtype)
        self.P = np.array(P0, dtype=dtype)
        self.lam = dtype(lam)

    def update(self, phi, y):
        phi, y = np.asarray(phi, self.dtype), np.asarray(y, self.dtype)
        P, lam = self.P, self.lam
        S = lam * np.eye(phi.shape[0], dtype=self.dtype) + phi @ P @ phi.T
        Pn = (P - P @ phi.T @ np.linalg.solve(S, phi @ P)) / lam
        self.theta = self.theta + Pn @ phi.T @ (y - phi @ self.theta)
        self.P = Pn
        return {}


def test_the_conventional_form_is_a_weakness_not_a_failure():
    # seed 1 drew phi = 2.5e7, P_0 = 7.5e-6, lam = 1: (4.3) cancels there and loses ~4 digits
    report = oracles.check(lambda th, P, lam: Conventional(th, P, lam), "crf", cases=100, seed=1)
    assert report.passed and report.verdict == "conforms-with-weaknesses", report.summary()
    weak = {g.cause for g in report.weaknesses}
    assert "conventional" in weak
    g = next(g for g in report.weaknesses if g.cause == "conventional" and g.digits_lost >= 2)
    w = g.failure.outcome.weakness
    assert "contracts" in w.regime and "a-priori gain" in w.stable and w.predicted_digits >= w.digits_lost
    # held to the stable tolerance only, the same implementation fails: the weakness is real
    strict = oracles.check(lambda th, P, lam: Conventional(th, P, lam), "crf", cases=100, seed=1, weaknesses=False)
    assert not strict.passed


def test_the_conventional_form_in_float32_conforms_and_its_overflow_is_out_of_range():
    fac = lambda th, P, lam: Conventional(th, P, lam, np.float32)  # noqa: E731
    report = oracles.check(fac, "crf", cases=100, seed=1)
    assert report.passed, report.summary()
    # lam = 0.5 and phi = 0: P_k = 2^k P_0 leaves the binary32 range at k ~ 128
    case = Case("crf", np.zeros(1), np.eye(1), np.zeros((140, 1, 1)), np.zeros((140, 1)), {"lam": 0.5})
    out = evaluate(fac, case)
    assert out.status == "out-of-range" and out.verdict == "out-of-range", out.message


def test_a_mixed_precision_candidate_is_held_to_its_least_precise_state():
    class Mixed(Conventional):
        def update(self, phi, y):
            super().update(phi, y)
            self.P = self.P.astype(np.float32)
            return {}

    fac = lambda th, P, lam: Mixed(th, P, lam)  # noqa: E731
    case = Case("crf", np.ones(2), np.eye(2), np.ones((3, 1, 2)), np.ones((3, 1)), {"lam": 0.9})
    from oracles.conformance.trace import run_candidate

    tr = run_candidate(fac, case)
    assert tr.u == 2.0**-53 and not tr.mixed_precision  # P_0 as given (float64)
    bad = oracles.check(fac, "crf", cases=30, seed=3, precision="binary64", long_horizon=0)
    assert not bad.passed
    assert "precision-lower-than-declared" in {g.cause for g in bad.groups}, bad.summary()


def test_failures_are_grouped_by_cause_and_regime_with_severity():
    m = next(m for m in MUTANTS if m.name == "lam-missing")
    report = oracles.check(m.factory, "crf", cases=40, seed=4, shrink=False)
    assert len(report.groups) >= 2 and all(g.cases >= 1 for g in report.groups)
    assert sum(g.cases for g in report.groups if g.verdict == "fails") == report.verdicts["fails"]
    keys = [(g.verdict, g.cause, g.regime) for g in report.groups]
    assert len(keys) == len(set(keys))
    sev = [g.severity for g in report.groups if g.verdict == "fails"]
    assert sev == sorted(sev, reverse=True)  # most severe first
    data = json.loads(json.dumps(report.to_json()))
    assert data["groups"][0]["cause"] == report.groups[0].cause and data["verdict"] == "fails"


def test_profiles_restrict_the_cases():
    seen = []

    def factory(theta0, P0, lam):
        seen.append((theta0.copy(), P0.copy()))
        return E.CRF(theta0, P0, lam)

    report = oracles.check(factory, "crf", cases=30, seed=2, n=2, p=1, P0="scaled-identity", theta0="zero")
    assert report.passed, report.summary()
    for th, P in seen:
        assert th.shape == (2,) and not th.any()
        c = P[0, 0]
        assert np.array_equal(P, c * np.eye(2)) and np.frexp(c)[0] == 0.5  # 2^j: c and 1/c exact
    with pytest.raises(InputError) as e:
        oracles.check(factory, "crf", P0="lower-triangular")
    assert e.value.argument == "P0"


def test_a_float32_implementation_is_held_to_binary32_and_fails_as_binary64():
    from test_agreement import Float32CRF

    fac = lambda th, P, lam: Float32CRF(th, P, lam)  # noqa: E731
    ok = oracles.check(fac, "crf", cases=30, seed=4, long_horizon=0, max_cond=1e4, p=(1, 2))
    assert ok.passed, ok.summary()
    bad = oracles.check(fac, "crf", cases=30, seed=4, long_horizon=0, max_cond=1e4, p=(1, 2), precision="binary64")
    assert not bad.passed


def test_the_campaign_is_reproducible_from_its_seed():
    m = next(m for m in MUTANTS if m.name == "beta-index")
    a = oracles.check(m.factory, "vrf", cases=50, seed=9)
    b = oracles.check(m.factory, "vrf", cases=50, seed=9)
    assert a.cases == b.cases and [f.case.key for f in a.failures] == [f.case.key for f in b.failures]
    assert [(g.cause, g.regime, g.cases) for g in a.groups] == [(g.cause, g.regime, g.cases) for g in b.groups]


def test_a_failure_is_saved_and_replayed_from_its_file(tmp_path):
    m = next(m for m in MUTANTS if m.name == "lam-twice")
    f = oracles.check(m.factory, "crf", cases=20).failures[0]
    path = f.save(tmp_path / "failure.json")
    case, info = load_failure(path)
    assert info["kind"] == f.kind and info["step"] == f.step and info["precision"] == "binary64"
    assert info["cause"] == "lambda-twice" and info["verdict"] == "fails"
    assert np.array_equal(case.phis, f.case.phis) and np.array_equal(case.P0, f.case.P0)
    assert case.params["lam"] == f.case.params["lam"]
    assert replay(m.factory, path).failed and not replay(CORRECT["crf"], path).failed


def test_case_json_is_exact():
    rng = np.random.default_rng(0)
    case = Case(
        "vrf",
        rng.standard_normal(3),
        np.eye(3) * 0.1,
        rng.standard_normal((4, 2, 3)) * 1e-7,
        rng.standard_normal((4, 2)),
        {"beta": rng.uniform(0.5, 3.0, 4)},
        ("x",),
    )
    back = case_from_json(json.loads(json.dumps(case_to_json(case))))
    for a, b in [
        (case.theta0, back.theta0),
        (case.P0, back.P0),
        (case.phis, back.phis),
        (case.ys, back.ys),
        (case.params["beta"], back.params["beta"]),
    ]:
        assert np.array_equal(a, b)
    assert case.key == back.key


# -- Theorem 7: rank decisions within rounding -------------------------------------------------------------
def near_singular_case():
    """B_6 built in float64 so that R_6 is singular up to rounding (tests/test_matrix_forgetting.py)."""
    rng = np.random.default_rng(13)
    n, K = 3, 9
    theta0, P0 = rng.standard_normal(n), np.diag(rng.uniform(0.5, 2.0, n))
    phis, ys = rng.standard_normal((K, 1, n)), rng.standard_normal((K, 1))
    ref = MatrixForgettingCost(theta0, P0)
    Bs = []
    for k in range(K):
        if k == 6:
            G = rng.standard_normal((n, n - 1))
            B = forgetting_matrix_for(ref.A[k - 1], ref.D + G @ G.T)
        else:
            U, _ = np.linalg.qr(rng.standard_normal((n, n)))
            B = U * rng.uniform(0.8, 1.25, n)
        Bs.append(B)
        ref.step(phis[k], ys[k], B)
    return Case("matrix", theta0, P0, phis, ys, {"B": np.array(Bs), "Q": None})


def test_a_rank_decision_within_rounding_of_singular_is_ill_posed_not_a_failure():
    case = near_singular_case()
    out = evaluate(CORRECT["matrix"], case)
    # float64 calls R_6 singular (its tiny eigenvalue is rounding); the exact R_6 is not: both are right
    assert out.status == "ill-posed" and "rank(R_k)" in out.message and out.checked == 7


def test_exactly_singular_R_k_holds_a_candidate_to_its_reported_rank():
    from hypothesis import given, settings

    from oracles import strategies as S

    seen = []

    @settings(max_examples=8, deadline=None, database=None)
    @given(S.singular_R_problems())
    def run(sp):
        if min(sp["ranks"]) == sp["theta0"].shape[0]:
            return
        case = Case("matrix", sp["theta0"], sp["P0"], sp["phis"], sp["ys"], {"B": sp["B"], "Q": None})
        good = evaluate(CORRECT["matrix"], case)
        assert good.status == "pass", good.message
        bad = evaluate(next(m for m in MUTANTS if m.name == "no-Pi-term").factory, case)
        seen.append(bad.status)

    run()
    assert "fail" in seen


def test_bad_arguments_raise_typed_errors_naming_them():
    with pytest.raises(InputError) as e:
        oracles.check(CORRECT["crf"], "kalman")
    assert e.value.argument == "algorithm"
    with pytest.raises(InputError) as e:
        oracles.check("not callable", "crf")
    assert e.value.argument == "factory"

"""Chapter 8: the fast SGD (estimators.SGD) agrees with its reference (oracles.numerics.reference.SGD) over the
same data, within the tolerance the agreement model of oracles.conformance.agreement predicts -- on fuzzed
least-squares data at the edges of Theorem 14: windows l_k > 1 (constant and per step), weights
W_{k,i} (ill-conditioned), the rule mu_k = c / lambda_max(A_k) at c = 1, rank-deficient and barely
exciting regressors with entries from 1e-3 to 1e3, long horizons; and a wrong gradient is caught."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from mutants import CORRECT, WindowMissingTerm

from estimators.sgd import InverseLambdaMax
from oracles.conformance.cases import Case
from oracles.conformance.trace import evaluate

OK = ("pass", "beyond-precision")


def _hessians(phis: np.ndarray, window: np.ndarray, W: np.ndarray | None) -> np.ndarray:
    K, p, n = phis.shape
    Wm = np.eye(p) if W is None else W
    G = np.einsum("kpn,pq,kqm->knm", phis, Wm, phis)
    return np.array([G[k - int(window[k]) : k + 1].sum(axis=0) for k in range(K)])


@st.composite
def sgd_cases(draw, *, K=(8, 40), windows="long", weights="any", rule="any"):
    """SGD cases: rank-deficient regressors along a few directions (nearly parallel ones included),
    windows with l_k > 1, weights, and step rules up to the (8.14) boundary."""
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    n, p = draw(st.integers(2, 4)), draw(st.integers(1, 2))
    steps = draw(st.integers(*K))
    basis = np.linalg.qr(rng.standard_normal((n, n)))[0]
    if draw(st.booleans()):  # barely exciting: two directions nearly parallel
        basis[:, 1] = basis[:, 0] + 10.0 ** -draw(st.integers(3, 8)) * basis[:, 1]
    scales = 10.0 ** rng.uniform(-3, 3, (steps, p))
    dirs = rng.integers(0, n, (steps, p))
    phis = (basis.T[dirs] * scales[..., None]).reshape(steps, p, n)
    theta = rng.standard_normal(n)
    ys = phis @ theta
    if draw(st.booleans()):
        ys = ys + 1e-3 * rng.standard_normal(ys.shape)  # inconsistent windows: no common minimiser
    if windows == "long" or draw(st.booleans()):
        top = draw(st.integers(2, 6))
        window = (
            np.minimum(np.arange(steps), top)
            if draw(st.booleans())
            else np.array([int(rng.integers(min(k, 2), min(k, top) + 1)) for k in range(steps)])
        )
    else:
        window = np.zeros(steps, dtype=int)
    W = None
    if weights == "always" or (weights == "any" and draw(st.booleans())):
        Q = np.linalg.qr(rng.standard_normal((p, p)))[0]
        W = (Q * 10.0 ** rng.uniform(-3, 3, p)) @ Q.T
        W = 0.5 * (W + W.T)
    lmax = np.linalg.eigvalsh(_hessians(phis, window, W))[:, -1]
    kind = draw(st.sampled_from(["rule", "rule", "constant", "sequence"])) if rule == "any" else rule
    if kind == "rule":
        mu = InverseLambdaMax(draw(st.one_of(st.just(1.0), st.floats(0.05, 1.0))))
    elif kind == "constant":
        mu = draw(st.floats(0.05, 1.0)) / float(lmax.max())
    else:
        mu = rng.uniform(0.05, 1.0, steps) / np.where(lmax > 0, lmax, 1.0)
    const = np.ndim(window) == 0 or bool(np.all(window == np.minimum(np.arange(steps), window.max())))
    win = int(window.max()) if const else window.astype(float)
    params = {"mu": mu, "window": win}
    if W is not None:
        params["weights"] = W
    labels = ("window=const" if const else "window_k", f"mu:{kind}", "weights" if W is not None else "unweighted")
    return Case("sgd", rng.standard_normal(n), None, phis, ys, params, labels)


@settings(max_examples=24, deadline=None, database=None)
@given(sgd_cases())
def test_fast_sgd_agrees_with_the_reference_within_the_predicted_tolerance(case):
    out = evaluate(CORRECT["sgd"], case)
    assert out.status in OK, f"{case.describe()}: {out.message}"
    assert out.checked >= 2 and out.max_ratio < 1.0


@settings(max_examples=8, deadline=None, database=None)
@given(sgd_cases(K=(20, 40), weights="always", rule="rule"))
def test_weighted_windows_with_the_lambda_max_rule_at_its_boundary(case):
    out = evaluate(CORRECT["sgd"], case)
    assert out.status in OK, f"{case.describe()}: {out.message}"
    assert isinstance(case.params["mu"], InverseLambdaMax) and "weights" in case.params


def test_a_long_horizon_with_a_window_of_five_agrees():
    rng = np.random.default_rng(7)
    n, K = 3, 400
    phis = np.zeros((K, 1, n))
    phis[np.arange(K), 0, np.arange(K) % n] = rng.uniform(0.5, 2.0, K)  # rank-one rows cycling the axes
    theta = rng.standard_normal(n)
    case = Case("sgd", np.zeros(n), None, phis, phis @ theta, {"mu": InverseLambdaMax(1.0), "window": 5}, ("long",))
    out = evaluate(CORRECT["sgd"], case)
    assert out.status in OK and out.checked == K + 1, out.message


@settings(max_examples=10, deadline=None, database=None)
@given(sgd_cases(K=(10, 20), rule="constant"))
def test_a_gradient_missing_the_oldest_window_term_is_caught(case):
    # WindowMissingTerm drops i = l_k from (8.13): caught unless every window is of one term or the dropped
    # terms vanish at the estimate
    out = evaluate(lambda th, **kw: WindowMissingTerm(th, **kw), case)
    w = case.params["window"]
    if np.max(w) >= 1:
        assert out.status == "fail", f"{case.describe()}: {out.status} {out.message}"


@pytest.mark.deep
@settings(max_examples=400, deadline=None, database=None)
@given(sgd_cases(K=(50, 300)))
def test_deep_fast_sgd_agreement(case):
    out = evaluate(CORRECT["sgd"], case)
    assert out.status in OK, f"{case.describe()}: {out.message}"

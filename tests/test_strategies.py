"""The shared strategies produce what they promise, including the edges."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from oracles import strategies as S
from oracles.conformance import case_strategies as CS


@given(S.pd_matrices(4, max_cond=1e12))
def test_pd_matrices_are_symmetric_positive_definite_with_bounded_condition(P):
    assert np.array_equal(P, P.T)
    ev = np.linalg.eigvalsh(P)
    assert ev[0] > 0
    assert ev[-1] / ev[0] <= 1e12 * (1 + 1e-3)


@given(S.regressors(3, p=2, length=(5, 60), kinds=("pe",)))
def test_pe_regressors_have_the_measured_lower_bound(reg):
    alpha, beta = S.pe_bounds(reg.phis, reg.window)
    assert reg.phis.shape[1:] == (2, 3)
    assert alpha == reg.alpha
    if reg.phis.shape[0] >= reg.window + 1:
        assert alpha > 0 and beta >= alpha


@given(S.regressors(4, kinds=("rank-deficient",), length=(10, 40)))
def test_rank_deficient_regressors_never_span(reg):
    S_sum = np.einsum("kpi,kpj->ij", reg.phis, reg.phis)
    assert np.linalg.matrix_rank(S_sum, tol=1e-9 * max(1.0, np.abs(S_sum).max())) < 4


@given(S.regressors(3, kinds=("losing-pe", "zero"), length=(10, 40)))
def test_losing_pe_is_confined_after_the_loss(reg):
    tail = reg.phis[reg.lost_at :]
    if tail.size:
        S_tail = np.einsum("kpi,kpj->ij", tail, tail)
        assert np.linalg.matrix_rank(S_tail, tol=1e-9 * max(1.0, np.abs(S_tail).max())) < 3


@settings(max_examples=100)
@given(st.integers(1, 50).flatmap(lambda K: st.tuples(st.just(K), S.forgetting_rates(K))))
def test_forgetting_rates_lie_in_range(args):
    K, beta = args
    assert beta.shape == (K,) and np.all(beta >= 1.0) and np.all(beta <= 10.0)


@given(S.forgetting_factors())
def test_forgetting_factors_lie_in_the_unit_interval(lam):
    assert 0.0 < lam <= 1.0


@given(S.problems(length=(1, 20)))
def test_problems_are_consistent(pb):
    K, p, n = pb.phis.shape
    assert pb.ys.shape == (K, p) and pb.theta0.shape == (n,) and pb.P0.shape == (n, n)


# -- the edges of chapter 3, matrix forgetting, SGD, whole cases -------------------------------------
@given(S.efra_parameters())
def test_efra_parameters_land_where_aimed_as_decided_by_the_exact_feasibility_test(ps):
    from estimators.efra import feasibility

    assert list(ps.violated) == feasibility(**ps.values)
    if ps.region in ("inside", "boundary") and ps.aim not in ("gamma near 2 alpha - 1",):
        assert not ps.violated or ps.region == "boundary"
    if ps.region == "outside":
        assert ps.violated


@given(S.mrls_parameters())
def test_mrls_parameters_land_where_aimed_as_decided_by_the_exact_feasibility_test(ps):
    from estimators.mrls import feasibility

    assert list(ps.violated) == feasibility(**ps.values)
    if ps.region == "inside":
        assert not ps.violated
    if ps.region == "outside":
        assert ps.violated


@given(st.data())
def test_initial_covariances_lie_within_or_just_outside_the_bounds(data):
    from estimators.efra import bounds
    from estimators.efra import feasibility as efra_feasibility

    ps = data.draw(S.efra_parameters("inside"))
    sigma, nu = bounds(**ps.values)
    P0 = data.draw(S.efra_initial(3, sigma, nu))
    ev = np.linalg.eigvalsh(P0)
    slack = 1e-13 * ev[-1]  # rounding of the rotated matrix, relative to its norm
    assert ev[0] >= sigma - slack and ev[-1] <= nu + slack
    assert not [v for v in efra_feasibility(**ps.values, P0=P0) if v.startswith("(3.8)")]


@settings(max_examples=20)
@given(S.singular_R_problems())
def test_singular_R_problems_are_exact_and_mostly_singular(sp):
    n = sp["theta0"].shape[0]
    for a in (sp["theta0"], sp["P0"], sp["phis"], sp["ys"], sp["B"]):
        assert np.all(a * 64 == np.round(a * 64))  # dyadic: exact in float64 and small rationals
    if sp["phis"].shape[0] >= 2:
        assert sp["ranks"][1] < n  # the construction makes R_1 singular, decided exactly


@given(st.integers(1, 4), st.integers(1, 30).flatmap(lambda K: st.tuples(st.just(K), st.data())))
def test_forgetting_matrices_are_nonsingular(n, kd):
    K, data = kd
    B, kind = data.draw(S.forgetting_matrices(n, K))
    assert B.shape == (K, n, n) and kind in S.MATRIX_KINDS
    s = np.linalg.svd(B, compute_uv=False)
    assert np.all(s[:, -1] > 1e-9 * s[:, 0])


@given(st.integers(1, 40).flatmap(lambda K: st.tuples(st.just(K), S.windows(K))))
def test_windows_are_integers_within_0_k(kw):
    K, w = kw
    if np.ndim(w) == 0:
        assert int(w) == w >= 0
    else:
        assert w.shape == (K,) and np.all((0 <= w) & (w <= np.arange(K))) and np.all(w == np.round(w))


@given(st.lists(st.floats(0.0, 100.0), min_size=1, max_size=20).flatmap(lambda lm: S.step_sizes(np.array(lm))))
def test_step_sizes_within_and_beyond_8_14(mk):
    mu, kind = mk
    assert kind in ("constant", "rule", "sequence", "beyond")


@pytest.mark.parametrize("algorithm", ["rls", "crf", "vrf", "efra", "mrls", "matrix", "sgd"])
def test_every_kind_of_case_is_drawn_and_consistent(algorithm):
    for mode in CS.case_modes(algorithm):

        @settings(max_examples=5, deadline=None)
        @given(CS.cases(algorithm, mode=mode, long_horizon=0, length=(1, 12)))
        def run(case):
            K, p, n = case.phis.shape
            assert case.algorithm == algorithm and case.ys.shape == (K, p) and case.theta0.shape == (n,)
            assert (case.P0 is None) == (algorithm == "sgd")
            assert np.all(np.isfinite(case.phis)) and np.all(np.isfinite(case.ys))
            if algorithm == "efra":
                assert p == 1

        run()


def test_scenario_problems_run_the_thesis_configurations():
    pytest.importorskip("estimators.systems")
    seen = set()

    @settings(max_examples=15, deadline=None)
    @given(CS.scenario_problems(horizon=(5, 30)))
    def run(case):
        seen.add(case.algorithm)
        assert any(lab.startswith("scenario:") for lab in case.labels)

    run()
    assert len(seen) >= 3  # configurations of several estimators

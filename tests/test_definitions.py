"""The definition oracles: each cost's minimiser by its normal equations, against the recursions
(exactly, in rationals), against each other, and against direct evaluation of the cost."""

from __future__ import annotations

from fractions import Fraction as F

import numpy as np
import pytest

from estimators.errors import InputError, SingularMatrixError
from oracles.numerics import definitions as D
from oracles.numerics import reference as R
from oracles.numerics.backends import ArbBackend, ExactBackend

EX = ExactBackend()
ARB = ArbBackend(prec=53)


def rational_problem(seed: int, n: int = 3, K: int = 6, p: int = 1):
    """Small problem with rational data (floats with few bits, so the rationals stay small)."""
    rng = np.random.default_rng(seed)
    q = lambda a: np.round(a * 8) / 8  # noqa: E731
    return (
        q(rng.standard_normal(n)),
        np.diag(q(rng.uniform(0.5, 2.0, n))),
        q(rng.standard_normal((K, p, n))),
        q(rng.standard_normal((K, p))),
    )


def inv_rows(b, A):
    return tuple(tuple(r) for r in b.rows(b.inv(A)))


# -- recursions equal their costs' minimisers, exactly --------------------------------------------
@pytest.mark.parametrize("p", [1, 2])
def test_rls_crf_vrf_recursions_are_the_exact_minimisers_of_their_costs(p):
    th0, P0, phis, ys = rational_problem(p, p=p)
    K = len(ys)
    lam = F(7, 8)
    betas = [F(3, 2), F(1), F(5, 4), F(2, 3), F(3), F(1, 2)]
    rls = R.run(R.RLS(th0, P0, backend="exact"), phis, ys)
    crf = R.run(R.CRF(th0, P0, lam, backend="exact"), phis, ys)
    vrf = R.run(R.VRF(th0, P0, betas, backend="exact"), phis, ys)
    d_rls = D.rls(th0, P0, phis, ys, backend="exact")
    d_crf = D.crf(th0, P0, lam, phis, ys, backend="exact")
    d_ch3 = D.crf_ch3(th0, P0, lam, phis, ys, backend="exact")
    d_vrf = D.vrf(th0, P0, betas, phis, ys, backend="exact")
    for k in range(K):
        assert rls.theta[k + 1] == d_rls.theta[k]  # (2.13) = (2.17)-(2.18)
        assert crf.theta[k + 1] == d_crf.theta[k] and crf.P[k + 1] == inv_rows(EX, d_crf[k].A)  # Prop. 1
        assert vrf.theta[k + 1] == d_vrf.theta[k] and vrf.P[k + 1] == inv_rows(EX, d_vrf[k].A)  # Thm 3, (4.10)
        assert crf.theta[k + 1] == d_ch3.theta[k + 1]  # Theorem 3.1: (3.3)-(3.4) minimise (3.1)
    assert d_ch3.theta[0] == tuple(EX.num(x) for x in th0)  # J_0 is the regulariser alone


def test_matrix_forgetting_recursion_is_the_exact_minimiser_of_6_1_for_a_general_B():
    th0, P0, phis, ys = rational_problem(3, K=6, p=2)
    rng = np.random.default_rng(3)
    Bs = [np.eye(3) + np.round(rng.standard_normal((3, 3)) * 4) / 16 for _ in range(6)]  # not symmetric
    Q = [[F(2), F(1, 2)], [F(1, 2), F(1)]]
    rec = R.run(R.MatrixForgetting(th0, P0, B=Bs, Q=Q, backend="exact"), phis, ys)
    d = D.matrix_forgetting(th0, P0, Bs, phis, ys, Q, backend="exact")
    for k in range(6):
        assert rec.theta[k + 1] == d.theta[k]  # (6.17)-(6.20) minimise (6.1) with (6.14)-(6.16)
        assert rec.P[k + 1] == inv_rows(EX, d[k].A)  # P_{k+1} = A_k^{-1}
        assert rec.extras["R"][k] == tuple(tuple(r) for r in EX.rows(d[k].extras["R"]))  # (6.21) = (6.14)
        assert d[k].extras["A_positive_definite"] is True  # Theorem 7: A_k is positive definite


def singular_problem():
    """n = 2 block-diagonal: the first block makes R_1 singular (rank 1), as in the n = 1 example
    R_0 = 3, A_0 = 4, B_1 = 2 -> R_1 = 3 + 4/4 - 4 = 0."""
    th0 = [F(1, 2), F(-1)]
    P0 = [[F(1, 3), 0], [0, F(1)]]
    phis = [[[1, 0], [0, 1]], [[2, 0], [0, 1]], [[1, 1], [1, -1]], [[3, 1], [0, 2]]]
    ys = [[1, 0], [2, 1], [3, -1], [0, 1]]
    Bs = [np.eye(2), [[2, 0], [0, 1]], [[1, 0], [0, F(3, 2)]], [[1, F(1, 2)], [0, 1]]]
    return th0, P0, Bs, phis, ys


def test_theorem_7_with_a_singular_R_k_uses_Pi_k_and_still_minimises_6_1():
    th0, P0, Bs, phis, ys = singular_problem()
    rec = R.run(R.MatrixForgetting(th0, P0, B=Bs, backend="exact"), phis, ys)
    d = D.matrix_forgetting(th0, P0, Bs, phis, ys, backend="exact")
    assert [m.extras["rank_R"] for m in d.minima] == rec.extras["rank_R"] and min(rec.extras["rank_R"]) < 2
    assert all(rec.theta[k + 1] == d.theta[k] for k in range(len(ys)))
    k = rec.extras["rank_R"].index(1)
    Pi = d[k].extras["Pi"]
    assert EX.mul(Pi, Pi) == Pi and Pi != EX.eye(2)  # an orthogonal projector, not I


def test_dropping_the_Pi_term_breaks_the_minimiser_when_R_k_is_singular():
    # Corollary 2's update (6.24) alone is the minimiser only when R_k is nonsingular.
    th0, P0, Bs, phis, ys = singular_problem()
    d = D.matrix_forgetting(th0, P0, Bs, phis, ys, backend="exact")
    rec = R.run(R.MatrixForgetting(th0, P0, B=Bs, backend="exact"), phis, ys)
    k = rec.extras["rank_R"].index(1)
    gamma = EX.column(rec.extras["gamma"][k])
    Pn = EX.matrix(rec.P[k + 1])
    Pi = EX.matrix(rec.extras["Pi"][k])
    corr = EX.mul(Pn, EX.mul(EX.sub(Pi, EX.eye(2)), gamma))
    assert any(x != 0 for x in EX.vector(corr))  # the (Pi_k - I) gamma_k term is not zero here
    assert tuple(a - c for a, c in zip(rec.theta[k + 1], EX.vector(corr))) != d.theta[k]


def test_the_minimum_value_6_5_can_be_negative():
    # CRF as matrix forgetting, B = lam^(-1/2) I: R_k = lam^(k+1) P0^{-1} - (1 - lam) sum A_{i-1} turns
    # indefinite, and with it the minimum of (6.1).
    th0, P0, phis, ys = rational_problem(0, K=8)
    lam = F(9, 16)
    B = [[F(4, 3), 0, 0], [0, F(4, 3), 0], [0, 0, F(4, 3)]]
    d = D.matrix_forgetting(th0, P0, [B] * 8, phis, ys, backend="exact")
    values = d.value
    assert min(values) < 0
    k = values.index(min(values))
    assert not EX.is_positive_semidefinite(d[k].extras["R"])  # R_k indefinite
    assert d.cost(k, d[k].theta) == values[k]  # (6.5) = the cost (6.1) evaluated directly
    assert d[k].extras["A_positive_definite"]
    # ... while the minimiser is CRF's, and (4.1)'s minimum is positive
    crf = D.crf(th0, P0, lam, phis, ys, backend="exact")
    assert d.theta == crf.theta and min(crf.value) > 0


# -- the definitions against each other -----------------------------------------------------------
def test_the_costs_agree_where_the_thesis_says_they_coincide():
    th0, P0, phis, ys = rational_problem(5, K=6, p=2)
    rls = D.rls(th0, P0, phis, ys, backend="exact")
    crf1 = D.crf(th0, P0, 1, phis, ys, backend="exact")
    assert rls.theta == crf1.theta and all(2 * a == b for a, b in zip(rls.value, crf1.value))  # (2.11) = (4.1)/2
    lam = F(3, 4)
    crf = D.crf(th0, P0, lam, phis, ys, backend="exact")
    vrf = D.vrf(th0, P0, [1 / lam] * 6, phis, ys, backend="exact")
    assert crf.theta == vrf.theta and crf.value == vrf.value  # (4.5) with beta = 1/lam is (4.1)
    ch3 = D.crf_ch3(th0, P0, lam, phis, ys, backend="exact")
    assert ch3.theta[1:] == crf.theta and ch3.value[1:] == [v for v in crf.value]  # (3.1) = (4.1) shifted


def test_corollary_1_cost_as_printed_is_not_minimised_by_crf():
    # (6.10) weighs the regulariser by lam^k where (4.1) has lam^(k+1).
    th0, P0, phis, ys = rational_problem(6, K=5)
    crf = D.crf(th0, P0, F(3, 4), phis, ys, backend="exact")
    cor = D.crf_corollary1(th0, P0, F(3, 4), phis, ys, backend="exact")
    assert all(a != b for a, b in zip(crf.theta, cor.theta))
    assert (
        D.crf_corollary1(th0, P0, 1, phis, ys, backend="exact").theta
        == D.crf(th0, P0, 1, phis, ys, backend="exact").theta
    )
    # it is minimised by CRF started from lam P0
    shifted = R.run(R.CRF(th0, [[F(x) * F(3, 4) for x in r] for r in P0], F(3, 4), backend="exact"), phis, ys)
    assert shifted.theta[1:] == cor.theta


def test_printed_index_reading_of_4_1_forgets_all_but_the_last_measurement():
    th0, P0, phis, ys = rational_problem(7, K=5)
    corrected = D.crf(th0, P0, F(1, 2), phis, ys, backend="exact")
    printed = D.crf(th0, P0, F(1, 2), phis, ys, reading="printed", backend="exact")
    assert printed.theta[0] == corrected.theta[0] and all(
        a != b for a, b in zip(printed.theta[1:], corrected.theta[1:])
    )
    vp = D.vrf(th0, P0, [2] * 5, phis, ys, reading="printed", backend="exact")
    assert vp.theta == printed.theta


# -- the minimiser minimises -----------------------------------------------------------------------
@pytest.mark.parametrize("name", ["rls", "crf", "vrf", "matrix"])
def test_minimum_value_is_the_cost_at_the_minimiser_and_perturbations_raise_it(name):
    th0, P0, phis, ys = rational_problem(8, K=4)
    make = {
        "rls": lambda: D.rls(th0, P0, phis, ys, backend="exact"),
        "crf": lambda: D.crf(th0, P0, F(1, 2), phis, ys, backend="exact"),
        "vrf": lambda: D.vrf(th0, P0, [2, 1, F(1, 2), 3], phis, ys, backend="exact"),
        "matrix": lambda: D.matrix_forgetting(
            th0,
            P0,
            [np.eye(3) * 2, np.eye(3), [[1, 1, 0], [0, 1, 0], [0, 0, 1]], np.eye(3) / 2],
            phis,
            ys,
            backend="exact",
        ),
    }
    d = make[name]()
    for k, m in enumerate(d.minima):
        assert d.cost(k, m.theta) == m.value
        for e in np.eye(3):
            for s in (F(1, 1000), F(-1, 7)):
                th = [EX.to_fraction(x) + s * F(c) for x, c in zip(EX.vector(m.theta), e)]
                assert d.cost(k, th) > m.value


def test_arb_definitions_enclose_the_exact_ones():
    th0, P0, phis, ys = rational_problem(9, K=5, p=2)
    ex = D.crf(th0, P0, "0.9", phis, ys, backend="exact")
    arb = D.crf(th0, P0, "0.9", phis, ys, backend=ArbBackend(prec=150))
    for a, e in zip(arb.minima, ex.minima):
        assert all(ARB.encloses(x, q) for x, q in zip(ARB.vector(a.theta), EX.vector(e.theta)))
        assert ARB.encloses(a.value, e.value)


def test_quadratic_is_lemma_9():
    x, v = D.quadratic([[2, 0], [0, 4]], [2, -4], 5, backend="exact")
    assert EX.vector(x) == (-1, 1) and v == 5 - 2 - 4


# -- (8.13) ------------------------------------------------------------------------------------------
def test_sgd_costs_have_zero_minimum_on_consistent_data_and_many_minimisers_when_rank_deficient():
    rng = np.random.default_rng(10)
    x_star = np.array([1.0, -0.5, 2.0])
    phis = np.round(rng.standard_normal((6, 1, 3)) * 4) / 4
    ys = phis @ x_star
    d = D.sgd_costs(phis, ys, window=1, weights=lambda k, i: [1, 2][i], backend="exact")
    assert [m.extras["rank"] for m in d.minima] == [1, 2, 2, 2, 2, 2]
    assert all(m.value == 0 for m in d.minima)
    for k, m in enumerate(d.minima):  # x* is a minimiser of every J_k; the minimum-norm one is returned
        assert d.cost(k, x_star) == 0
        assert EX.mul(m.extras["hessian"], m.theta) == EX.mul(m.extras["hessian"], EX.column(x_star))
    arb = D.sgd_costs(phis, ys, window=1, weights=lambda k, i: [1, 2][i])  # rank decided from the exact inputs
    assert all(
        ARB.encloses(x, q)
        for a, e in zip(arb.minima, d.minima)
        for x, q in zip(ARB.vector(a.theta), EX.vector(e.theta))
    )


# -- bad input ----------------------------------------------------------------------------------------
def test_definition_oracles_reject_bad_input():
    th0, P0, phis, ys = rational_problem(11)
    with pytest.raises(InputError):
        D.crf(th0, P0, F(1, 2), phis, ys, reading="typo")
    with pytest.raises(SingularMatrixError):
        D.matrix_forgetting(th0, P0, [[[1, 1, 0], [1, 1, 0], [0, 0, 1]]] * len(ys), phis, ys)
    with pytest.raises(InputError):
        D.crf(th0, P0, 2, phis, ys)
    with pytest.raises(InputError):
        D.rls(th0, P0, phis[:, :, :2], ys)


# -- fuzzed: the recursions against their costs over the project's strategies ----------------------
from hypothesis import given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

from oracles import strategies as S  # noqa: E402


@settings(max_examples=25)
@given(S.problems(n=(1, 3), p=(1, 2), length=(1, 5), max_cond=1e8), S.forgetting_factors(), st.data())
def test_fuzzed_crf_and_vrf_recursions_equal_their_minimisers_exactly(prob, lam, data):
    K = len(prob.ys)
    betas = data.draw(S.forgetting_rates(K))
    crf = R.run(R.CRF(prob.theta0, prob.P0, lam, backend="exact"), prob.phis, prob.ys)
    vrf = R.run(R.VRF(prob.theta0, prob.P0, betas, backend="exact"), prob.phis, prob.ys)
    assert crf.theta[1:] == D.crf(prob.theta0, prob.P0, lam, prob.phis, prob.ys, backend="exact").theta
    assert vrf.theta[1:] == D.vrf(prob.theta0, prob.P0, betas, prob.phis, prob.ys, backend="exact").theta


@settings(max_examples=15)
@given(S.problems(n=(1, 3), p=(1, 2), length=(1, 4), max_cond=1e6), st.data())
def test_fuzzed_matrix_forgetting_equals_the_minimiser_of_6_1_exactly(prob, data):
    n, K = prob.theta0.shape[0], len(prob.ys)
    entries = st.integers(-4, 4).map(lambda v: F(v, 8))
    Bs = []
    for _ in range(K):
        M = np.eye(n, dtype=object) + np.array(
            data.draw(st.lists(entries, min_size=n * n, max_size=n * n)), dtype=object
        ).reshape(n, n)
        if EX.matrix(M.tolist()).det() == 0:
            M = np.eye(n, dtype=object)
        Bs.append(M.tolist())
    rec = R.run(R.MatrixForgetting(prob.theta0, prob.P0, B=Bs, backend="exact"), prob.phis, prob.ys)
    d = D.matrix_forgetting(prob.theta0, prob.P0, Bs, prob.phis, prob.ys, backend="exact")
    assert rec.theta[1:] == d.theta and rec.extras["rank_R"] == [m.extras["rank_R"] for m in d.minima]
    assert all(m.extras["A_positive_definite"] for m in d.minima)  # Theorem 7's claim


@pytest.mark.deep
@settings(max_examples=300)
@given(S.problems(n=(1, 4), p=(1, 3), length=(1, 8), max_cond=1e12), S.forgetting_factors())
def test_deep_fuzzed_crf_equals_the_minimiser_of_4_1_exactly(prob, lam):
    crf = R.run(R.CRF(prob.theta0, prob.P0, lam, backend="exact"), prob.phis, prob.ys)
    assert crf.theta[1:] == D.crf(prob.theta0, prob.P0, lam, prob.phis, prob.ys, backend="exact").theta

"""Chapters 5 and 6: the printed recursions of oracles.numerics.recursions against the reference and the definition
oracle, and the numbers behind the findings, recomputed independently (the verdicts themselves are pinned
by tests/test_verdicts.py)."""

from __future__ import annotations

from fractions import Fraction as F

import flint
import numpy as np
import pytest

from oracles.numerics import definitions as D
from oracles.numerics import recursions as RC
from oracles.numerics import reference as R
from oracles.numerics.backends import ExactBackend
from oracles.strategies import singular_R_problems

EX = ExactBackend()


def q(rows) -> flint.fmpq_mat:
    return flint.fmpq_mat([[flint.fmpq(F(x).numerator, F(x).denominator) for x in r] for r in rows])


def test_theorem7_step_is_the_reference_and_the_minimiser_at_a_singular_R_k():
    from hypothesis import HealthCheck, given, settings

    @settings(max_examples=5, deadline=None, database=None, suppress_health_check=list(HealthCheck))
    @given(singular_R_problems())
    def run(sp):
        th, P = EX.column([F(float(x)) for x in sp["theta0"]]), EX.matrix(sp["P0"].tolist())
        Rm, al = EX.inv(P), th
        ref = R.run(R.MatrixForgetting(sp["theta0"], sp["P0"], B=sp["B"], backend="exact"), sp["phis"], sp["ys"])
        mins = D.matrix_forgetting(sp["theta0"], sp["P0"], sp["B"], sp["phis"], sp["ys"], backend="exact")
        for k in range(len(sp["ys"])):
            phi, y = EX.matrix(sp["phis"][k].tolist()), EX.column([F(float(sp["ys"][k][0]))])
            st = RC.theorem7_step(EX, th, P, phi, y, EX.matrix(sp["B"][k].tolist()), EX.eye(1), Rm, al)
            assert EX.vector(st.theta) == ref.theta[k + 1] == EX.vector(mins[k].theta)
            assert st.rank == ref.extras["rank_R"][k] == mins[k].extras["rank_R"]
            th, P, Rm, al = st.theta, st.P, st.R, st.alpha
        assert min(sp["ranks"]) <= len(sp["theta0"])

    run()


def test_corollary_1_as_printed_against_its_cost():
    # (6.10), k = 0, lambda = 1/2, P_0 = 1, theta_0 = 0, phi_0 = y_0 = 1: argmin = 1/2, (6.12)-(6.13) give 2/3
    th, P = RC.crf_proposition1(
        EX, EX.column([0]), EX.matrix([[1]]), EX.matrix([[1]]), EX.column([1]), lam=EX.num(F(1, 2))
    )
    assert EX.vector(th) == (flint.fmpq(2, 3),)
    mins = D.crf_corollary1([0], [[1]], F(1, 2), [[[1]]], [[1]], backend="exact")
    assert mins.theta[0] == (flint.fmpq(1, 2),)


def test_crf_as_matrix_forgetting_has_a_negative_minimum_on_noise_free_data():
    mins = D.matrix_forgetting([0], [[1]], [[[2]], [[2]]], [[[1]], [[1]]], [[1], [1]], backend="exact")
    assert mins.value == [mins.value[0], flint.fmpq(-2, 231)] and mins.value[0] > 0
    assert mins[1].extras["R"] == q([[F(-11, 16)]])


def test_printed_vrf_forgetting_matrix_squares_beta():
    P = q([[2, 1], [1, 3]])
    B = q([[3, 0], [0, 3]])  # B_k = beta_k I with beta_k = 3
    assert B * P * B.transpose() == P * 9 != P * 3  # (6.19) gives beta^2 P_k, (6.25) prints beta P_k


def test_vdf_depends_on_the_eigenbasis_at_a_repeated_eigenvalue():
    phi, eps, f = q([[1, 0]]), EX.num(F(1, 2)), EX.num(2)
    B1, _ = RC.direction_matrix(EX, q([[1, 0], [0, 1]]), phi, eps, f)
    B2, _ = RC.direction_matrix(EX, q([[F(3, 5), F(-4, 5)], [F(4, 5), F(3, 5)]]), phi, eps, f)
    assert B1 == q([[2, 0], [0, 1]]) and B2 == q([[2, 0], [0, 2]])


def test_prop3_holds_with_a_singular_R_minus_1():
    # R_{-1} = diag(1, 0), alpha_{-1} = theta_0 + e_2: R_{-1}(alpha_{-1} - theta_0) = 0 although alpha_{-1} != theta_0
    th0 = q([[1], [2]])
    Rm1, am1 = q([[1, 0], [0, 0]]), q([[1], [3]])
    phi, y, Qk = q([[1, 1]]), q([[1]]), q([[1]])
    R0, a0 = q([[2, 0], [0, 1]]), q([[0], [1]])
    A, th1 = RC.prop3_step(EX, th0, Rm1, phi, y, Qk, R0, a0, Rm1, am1)
    A0, b0, _ = RC.prop2_quadratic(EX, [phi], [y], [Qk], R0, a0)
    assert A == A0 and th1 == -(A0.solve(b0))


def test_the_gaussian_integral_constant_of_5_13():
    from theorems.thesis.common.sym import quad_real_line

    flint.ctx.prec = 96
    try:
        v = quad_real_line(lambda t: (-(t * t) / 2).exp() * flint.acb(1), flint.arb(1), flint.arb(0)).real
        assert (2 * flint.arb.pi()).sqrt().overlaps(v) and not flint.arb.pi().sqrt().overlaps(v)
    finally:
        flint.ctx.prec = 53


@pytest.mark.parametrize("beta0, expected", [(F(2), F(1, 2)), (F(1), F(1, 2))])
def test_5_18_with_5_19_against_vrf_at_k_0(beta0, expected):
    # n = p = 1, P_0 = 1, theta_0 = 0, phi_0 = y_0 = 1: (5.18)+(5.19) (sigma_{0,0} = 1) has minimiser 1/2; VRF's is
    # beta_0 / (1 + beta_0): equal only when beta_0 = 1
    th, _ = RC.vrf_theorem3(EX, EX.column([0]), EX.matrix([[1]]), EX.matrix([[1]]), EX.column([1]), beta=EX.num(beta0))
    vrf = EX.vector(th)[0]
    assert (vrf == flint.fmpq(expected.numerator, expected.denominator)) == (beta0 == 1)


def test_the_reference_vdf_is_basis_free_and_the_fast_vdf_follows_it_on_distinct_spectra():
    rng = np.random.default_rng(5)
    n, K = 3, 10
    phis = rng.standard_normal((K, 1, n))
    ys = rng.standard_normal((K, 1))
    P0 = np.diag([1.0, 2.0, 4.0])
    import estimators as E

    fast = E.run(E.MatrixForgetting(np.zeros(n), P0, B=E.matrix.VDF(0.9, eps=0.7)), phis, ys)
    ref = R.run(R.MatrixForgetting(np.zeros(n), P0, B=R.VDF("0.9", eps="0.7"), digits=40), phis, ys)
    assert np.allclose(fast.theta, ref.theta_float, rtol=1e-10, atol=1e-12)

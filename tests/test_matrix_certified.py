"""The certified VDF/VRDF rule of the reference (oracles.numerics.reference.matrix.direction_rule_matrix):
enclosure of the exact B_k, basis independence, repeated and nearly repeated eigenvalues, and the
printed rule (6.28)-(6.30) of oracles.numerics.recursions against it."""

from __future__ import annotations

import flint
import numpy as np
import pytest

from oracles.numerics import recursions as RC
from oracles.numerics import reference as R
from oracles.numerics.backends import ArbBackend, ExactBackend, UndecidableError, certify
from oracles.numerics.reference.matrix import IllDefinedRuleError, certified_clusters, direction_rule_matrix

EX = ExactBackend()


def F(a: int, b: int = 1) -> flint.fmpq:
    return flint.fmpq(a, b)


def householder(v: list) -> flint.fmpq_mat:
    """The rational orthogonal matrix ``I - 2 v v^T / v^T v``."""
    n = len(v)
    vv = sum(x * x for x in v)
    return flint.fmpq_mat([[F(int(i == j)) - 2 * v[i] * v[j] / vv for j in range(n)] for i in range(n)])


def q(M) -> flint.fmpq_mat:
    return flint.fmpq_mat([[x if isinstance(x, flint.fmpq) else F(x) for x in r] for r in M])


def spectral(H: flint.fmpq_mat, d: list) -> flint.fmpq_mat:
    n = len(d)
    D = flint.fmpq_mat([[d[i] if i == j else 0 for j in range(n)] for i in range(n)])
    return H * D * H.transpose()


def exact_B(H: flint.fmpq_mat, phi: flint.fmpq_mat, eps, f) -> flint.fmpq_mat:
    """(6.28)-(6.30) with the exact eigenbasis H (columns), factor f = lambda^{-1/2} rational."""
    B, _ = RC.direction_matrix(EX, H, phi, EX.num(eps), EX.num(f))
    return B


def encloses(Ball, Q, prec: int = 128) -> bool:
    with ArbBackend(prec=prec).scope():  # an fmpq is converted at the working precision
        return all(Ball[i, j].contains(Q[i, j]) for i in range(Q.nrows()) for j in range(Q.ncols()))


H3 = householder([F(1), F(2), F(-2)])


@pytest.mark.parametrize("gap", [F(1), F(1, 10**6), F(1, 10**20)])
def test_the_certified_rule_encloses_the_exact_forgetting_matrix(gap):
    # P = H diag(1, 1 + gap, 3) H^T: phi excites the first eigenvector only; lambda = 1/4, f = 2
    P = spectral(H3, [F(1), 1 + gap, F(3)])
    u = [H3[i, 0] for i in range(3)]
    phi = flint.fmpq_mat([[u[0] * 2, u[1] * 2, u[2] * 2]])  # ||phi u_1|| = 2, phi u_2 = phi u_3 = 0
    truth = exact_B(H3, phi, F(1, 2), F(2))
    out = certify(
        lambda b: direction_rule_matrix(b, b.matrix(P.tolist()), b.matrix(phi.tolist()), F(1, 2), F(4))[0],
        target=1e-20,
    )
    assert encloses(out.value, truth, out.prec)
    assert truth != flint.fmpq_mat([[2 * int(i == j) for j in range(3)] for i in range(3)])  # a genuinely mixed B


def test_nearly_repeated_eigenvalues_are_separated_by_raising_the_precision():
    gap = F(1, 10**60)
    P = spectral(H3, [F(1), 1 + gap, F(3)])
    u = [H3[i, 0] for i in range(3)]
    phi = flint.fmpq_mat([[x * 2 for x in u]])
    with pytest.raises(UndecidableError):  # 128 bits cannot separate 1 from 1 + 1e-60
        b = ArbBackend(prec=128)
        with b.scope():
            direction_rule_matrix(b, b.matrix(P.tolist()), b.matrix(phi.tolist()), F(1, 2), F(4))
    out = certify(
        lambda b: direction_rule_matrix(b, b.matrix(P.tolist()), b.matrix(phi.tolist()), F(1, 2), F(4))[0],
        target=1e-20,
    )
    assert out.prec > 200 and encloses(out.value, exact_B(H3, phi, F(1, 2), F(2)), out.prec)


def test_an_exactly_repeated_mixed_eigenvalue_is_ill_defined_and_two_bases_disagree():
    P = q([[1, 0], [0, 1]])
    phi = q([[1, 0]])
    b = ArbBackend(prec=128)
    with b.scope(), pytest.raises(IllDefinedRuleError, match="eigenbasis"):
        direction_rule_matrix(b, b.matrix(P.tolist()), b.matrix(phi.tolist()), F(1, 2), F(4))
    # the printed rule with two orthonormal eigenbases of P = I: different B_k
    U1 = q([[1, 0], [0, 1]])
    U2 = q([[F(3, 5), F(-4, 5)], [F(4, 5), F(3, 5)]])
    assert exact_B(U1, phi, F(1, 2), F(2)) != exact_B(U2, phi, F(1, 2), F(2))
    with b.scope():
        B, info = direction_rule_matrix(
            b, b.matrix(P.tolist()), b.matrix(phi.tolist()), F(1, 2), F(4), on_ambiguous="basis"
        )
    assert info["ambiguous"]


@pytest.mark.parametrize("eps, forget", [(F(1, 20), 2), (F(5), 0)])
def test_a_uniformly_excited_repeated_eigenvalue_gives_one_b_for_every_basis(eps, forget):
    P = spectral(H3, [F(2), F(2), F(5)])
    phi = q([[1, 1, 1], [1, -1, 2]])
    b = ArbBackend(prec=128)
    with b.scope():
        B, info = direction_rule_matrix(b, b.matrix(P.tolist()), b.matrix(phi.tolist()), eps, F(4), P_exact=P)
    assert info["clusters"] == (2, 1) and not info["ambiguous"]
    # any orthonormal eigenbasis: H3, and H3 with its repeated block rotated by (3/5, 4/5)
    G = q([[F(3, 5), F(-4, 5), 0], [F(4, 5), F(3, 5), 0], [0, 0, 1]])
    for U in (H3, H3 * G):
        assert encloses(B, exact_B(U, phi, eps, F(2)))


def test_the_reference_vdf_run_is_certified_and_its_replay_agrees():
    rng = np.random.default_rng(3)
    n, K = 3, 12
    phis = rng.standard_normal((K, 1, n))
    ys = rng.standard_normal((K, 1))
    P0 = np.diag([1.0, 2.0, 4.0])
    out = R.certify_run(
        lambda b: R.MatrixForgetting(np.zeros(n), P0, B=R.VDF("0.81", eps="0.5"), backend=b), phis, ys, target=1e-25
    )
    traj = out.trajectory
    assert out.rel_radius <= 1e-25
    replay = R.run(R.MatrixForgetting(np.zeros(n), P0, B=traj.extras["B"]), phis, ys)
    for a, c in zip(traj.theta_matrices, replay.theta_matrices):
        assert a.overlaps(c)


def test_clusters_hold_the_spectrum():
    P = spectral(H3, [F(1), F(1), F(7)])
    b = ArbBackend(prec=128)
    with b.scope():
        cl = certified_clusters(flint.arb_mat(P.tolist()), 60)
    assert [len(c.index) for c in cl] == [2, 1]
    assert cl[0].lo <= 1 <= cl[0].hi and cl[1].lo <= 7 <= cl[1].hi
    total = cl[0].projector + cl[1].projector
    assert all(total[i, j].contains(int(i == j)) for i in range(3) for j in range(3))

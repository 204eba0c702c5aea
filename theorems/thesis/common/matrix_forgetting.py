"""Chapter 6 in exact rational arithmetic: the data of Propositions 2-3, Theorem 7 and section 6.5,
their hypotheses, and exact strategies that reach the edges of those hypotheses.

Everything is computed over flint ``fmpq_mat`` from the printed formulas written once in
:mod:`oracles.numerics.recursions` (run in :class:`~oracles.numerics.backends.ExactBackend`) and the cost (6.1) with
(6.14)-(6.16) built from its defining sums by :func:`oracles.numerics.definitions.matrix_forgetting`, never
through :mod:`estimators`.

Inputs of relations are dicts of exact numbers and nested lists: ``phis`` (K x p x n), ``ys``
(K x p), ``Qs`` (K x p x p), ``R``/``Rs``, ``alpha``/``alphas``, ``theta``, ``theta0``, ``P0``,
``Bs`` (K x n x n), ``lam``, ``betas``, ``eps``.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from fractions import Fraction
from typing import Any

import flint
import numpy as np
from hypothesis import strategies as st

from oracles.numerics import recursions as RC
from oracles.numerics.backends import ExactBackend
from oracles.numerics.exact import is_pd, is_psd, qmat, qvec, to_fractions
from oracles.numerics.exact import to_fmpq as fq
from theorems.engine.claims import hypothesis
from theorems.maths import sequences as SQ

__all__ = [
    "EX",
    "Q",
    "fq",
    "eye",
    "zeros",
    "fro2",
    "quad",
    "rational",
    "vector",
    "spd",
    "symmetric",
    "sym_with_spectrum",
    "psd_weights",
    "pd_weights",
    "prop2_cases",
    "prop3_cases",
    "thm7_cases",
    "nonsingular",
    "cost61",
    "prop2_parts",
    "thm7_run",
    "thm7_minima",
    "H_PROP2",
    "H_PROP3",
    "H_THM7",
    "EXACT",
    "few",
]

EX = ExactBackend()
Q = flint.fmpq
M = flint.fmpq_mat
EXACT = "hypothesis cases, each decided in exact rational arithmetic (flint fmpq_mat)"


def few(ctx: Any) -> int:
    """Cases per relation for the heavier exact relations: 20 (quick), 400 (standard), 4000 (deep)."""
    return ctx.budget.scaled(20, 400, 4000)


def eye(n: int) -> flint.fmpq_mat:
    return M([[1 if i == j else 0 for j in range(n)] for i in range(n)])


def zeros(r: int, c: int) -> flint.fmpq_mat:
    return M(r, c)


def fro2(A: flint.fmpq_mat) -> flint.fmpq:
    s = Q(0)
    for i in range(A.nrows()):
        for j in range(A.ncols()):
            s += A[i, j] * A[i, j]
    return s


def quad(v: flint.fmpq_mat, A: flint.fmpq_mat) -> flint.fmpq:
    return (v.transpose() * A * v)[0, 0]


# ---- exact strategies -------------------------------------------------------------------------------
# hypothesis draws the structure (sizes, kinds) and one seed; the numbers come from a seeded numpy
# generator as exact rationals: far fewer draws per case (the exact relations are cheap, generation is
# not), and a case is still a function of the claim and the run's seed alone.
def _rng(draw: Any) -> np.random.Generator:
    return np.random.default_rng(draw(st.integers(0, 2**32 - 1)))


_DEN = (1, 2, 3, 4, 5, 7, 8, 10, 16)


def rational(rng: np.random.Generator, scale_exp: int = 3) -> Fraction:
    """A rational of one of the kinds the strategies need: small integers, simple fractions, values
    spread over ``10^-scale_exp .. 10^scale_exp``, and zero."""
    k = int(rng.integers(0, 5))
    if k == 0:
        return Fraction(int(rng.integers(-3, 4)))
    if k == 1:
        return Fraction(int(rng.integers(-9, 10)), int(rng.choice(_DEN)))
    if k == 2:
        e = int(rng.integers(-scale_exp, scale_exp + 1))
        return (1 if rng.random() < 0.5 else -1) * Fraction(10) ** e * Fraction(int(rng.integers(4, 13)), 8)
    if k == 3:
        return Fraction(int(rng.integers(-1000, 1001)), 1000)
    return Fraction(0)


def vector(rng: np.random.Generator, n: int, scale_exp: int = 3) -> list[Fraction]:
    """Dense, sparse (one entry) or zero vectors."""
    u = rng.random()
    if u < 0.08:
        return [Fraction(0)] * n
    if u < 0.3:
        i = int(rng.integers(0, n))
        return [rational(rng, scale_exp) if j == i else Fraction(0) for j in range(n)]
    return [rational(rng, scale_exp) for _ in range(n)]


def _eigs(rng: np.random.Generator, n: int, decades: int = 3) -> list[Fraction]:
    u = rng.random()
    if u < 0.1:
        return [Fraction(1)] * n
    d = []
    for _ in range(n):
        e = int(rng.integers(-decades, decades + 1))
        d.append(Fraction(10) ** e * Fraction(int(rng.integers(1, 17)), 8))
    if u < 0.3 and n >= 2:
        d[1] = d[0]  # a repeated eigenvalue
    return d


def sym_with_spectrum(n: int, eigs: Sequence[Fraction], skew: Sequence[int]) -> list[list[Fraction]]:
    """``Q diag(eigs) Q^T`` for the rational orthogonal Cayley transform ``Q`` of ``skew``."""
    Qm = SQ.rational_orthogonal(list(skew), n)
    return [[sum((Qm[i][m] * eigs[m] * Qm[j][m] for m in range(n)), Fraction(0)) for j in range(n)] for i in range(n)]


def _skew(rng: np.random.Generator, n: int) -> list[int]:
    return [int(x) for x in rng.integers(-2, 3, n * (n - 1) // 2)]


def spd(rng: np.random.Generator, n: int, decades: int = 3) -> list[list[Fraction]]:
    """Positive definite: spectra over ``2 decades``, ``I``, repeated eigenvalues, rotated rationally."""
    return sym_with_spectrum(n, _eigs(rng, n, decades), _skew(rng, n))


SYM_KINDS = ("pd", "psd-singular", "indefinite", "indefinite-singular", "nsd", "zero")


def symmetric(rng: np.random.Generator, n: int, kind: str) -> list[list[Fraction]]:
    """Exact symmetric matrices by kind: positive definite, singular PSD, indefinite (nonsingular or
    singular), negative semidefinite, zero."""
    e = _eigs(rng, n)
    if kind == "zero":
        e = [Fraction(0)] * n
    elif kind == "psd-singular":
        e[int(rng.integers(0, n))] = Fraction(0)
    elif kind == "indefinite":
        e[int(rng.integers(0, n))] *= -1
    elif kind == "indefinite-singular" and n >= 2:
        i, j = (int(x) for x in rng.permutation(n)[:2])
        e[i], e[j] = Fraction(0), -e[j]
    elif kind == "nsd":
        e = [-x for x in e]
        e[int(rng.integers(0, n))] = Fraction(0)
    return sym_with_spectrum(n, e, _skew(rng, n))


def psd_weights(rng: np.random.Generator, p: int) -> list[list[Fraction]]:
    """``Q_i`` positive semidefinite (Proposition 2): positive definite, singular, or zero."""
    return symmetric(rng, p, str(rng.choice(["pd", "pd", "psd-singular", "zero"])))


def pd_weights(rng: np.random.Generator, p: int) -> list[list[Fraction]]:
    """``Q_k`` positive definite (Theorem 7): the identity or spread spectra."""
    if rng.random() < 0.5:
        return [[Fraction(int(i == j)) for j in range(p)] for i in range(p)]
    return spd(rng, p)


def _data(rng: np.random.Generator, n: int, p: int, K: int) -> tuple[list[Any], list[Any]]:
    phis = []
    for _ in range(K):
        if p >= 2 and rng.random() < 0.2:  # repeated rows: a rank-deficient phi_k
            r = vector(rng, n)
            phis.append([list(r) for _ in range(p)])
        else:
            phis.append([vector(rng, n) for _ in range(p)])
    ys = [vector(rng, p) for _ in range(K)]
    return phis, ys


@st.composite
def prop2_cases(draw: Any, *, n: tuple[int, int] = (1, 3), p: tuple[int, int] = (1, 2), K: tuple[int, int] = (1, 4)):
    """One cost (6.1) of Proposition 2: data ``i = 0..k``, ``Q_i`` PSD, ``R_k`` symmetric of every kind
    (``"from-A"``: ``R_k = A - sum phi_i^T Q_i phi_i`` for a drawn positive-definite ``A``, so every
    admissible ``R_k`` can occur, indefinite ones included), ``alpha_k`` and a point ``theta``."""
    nn, pp, KK = draw(st.integers(*n)), draw(st.integers(*p)), draw(st.integers(*K))
    how = draw(st.sampled_from(["from-A", "from-A", *SYM_KINDS]))
    rng = _rng(draw)
    phis, ys = _data(rng, nn, pp, KK)
    Qs = [psd_weights(rng, pp) for _ in range(KK)]
    if how == "from-A":
        A = qmat(spd(rng, nn))
        for ph, Qi in zip(phis, Qs):
            A = A - qmat(ph).transpose() * qmat(Qi) * qmat(ph)
        R = to_fractions(A)
    else:
        R = symmetric(rng, nn, how)
    return {"phis": phis, "ys": ys, "Qs": Qs, "R": R, "alpha": vector(rng, nn), "theta": vector(rng, nn)}


@st.composite
def prop3_cases(draw: Any, *, n: tuple[int, int] = (1, 3), p: tuple[int, int] = (1, 2), K: tuple[int, int] = (1, 4)):
    """Proposition 3: ``R_{-1}, ..., R_{K-1}`` and ``alpha_{-1}, ...`` with ``R_{-1} (alpha_{-1} -
    theta_0) = 0`` (``R_{-1}`` singular with ``alpha_{-1} - theta_0`` in its kernel included), each
    ``R_k`` drawn so that ``A_k`` is positive definite (or of a singular / indefinite kind, kept when it is)."""
    nn, pp, KK = draw(st.integers(*n)), draw(st.integers(*p)), draw(st.integers(*K))
    singular_m1 = draw(st.booleans())
    kinds = [draw(st.sampled_from(["from-A", *SYM_KINDS])) for _ in range(KK)]
    rng = _rng(draw)
    phis, ys = _data(rng, nn, pp, KK)
    Qs = [psd_weights(rng, pp) for _ in range(KK)]
    theta0 = vector(rng, nn)
    Qm = SQ.rational_orthogonal(_skew(rng, nn), nn)
    e = _eigs(rng, nn)
    shift = [Fraction(0)] * nn
    if singular_m1:  # R_{-1} singular, alpha_{-1} - theta_0 in its kernel
        j = int(rng.integers(0, nn))
        e[j] = Fraction(0)
        c = rational(rng, 1)
        shift = [c * Qm[i][j] for i in range(nn)]
    Rm1 = [[sum((Qm[i][m] * e[m] * Qm[j][m] for m in range(nn)), Fraction(0)) for j in range(nn)] for i in range(nn)]
    Rs, alphas = [Rm1], [[theta0[i] + shift[i] for i in range(nn)]]
    D = M(nn, nn)
    for k in range(KK):
        D = D + qmat(phis[k]).transpose() * qmat(Qs[k]) * qmat(phis[k])
        Rs.append(to_fractions(qmat(spd(rng, nn)) - D) if kinds[k] == "from-A" else symmetric(rng, nn, kinds[k]))
        alphas.append(vector(rng, nn))
    return {"phis": phis, "ys": ys, "Qs": Qs, "theta0": theta0, "Rs": Rs, "alphas": alphas}


B_KINDS = ("scalar", "orthogonal", "permutation", "triangular", "general", "identity")


def nonsingular(rng: np.random.Generator, n: int, kind: str) -> list[list[Fraction]]:
    """Rational nonsingular ``B_k``: ``c I`` (``c = lambda^{-1/2}``, ``lambda`` a rational square, near 0
    and 1), ``c Q`` (``Q`` rational orthogonal), signed scaled permutations, triangular and general
    matrices (condition numbers up to about 1e6)."""
    c = [Fraction(10, 9), Fraction(1, 10), Fraction(100), Fraction(int(rng.integers(4, 25)), 8)][
        int(rng.integers(0, 4))
    ]
    if kind == "identity":
        return [[Fraction(int(i == j)) for j in range(n)] for i in range(n)]
    if kind == "scalar":
        return [[c if i == j else Fraction(0) for j in range(n)] for i in range(n)]
    if kind == "orthogonal":
        Qm = SQ.rational_orthogonal(_skew(rng, n), n)
        return [[c * Qm[i][j] for j in range(n)] for i in range(n)]
    if kind == "permutation":
        perm = rng.permutation(n)
        sc = [Fraction(x) for x in rng.choice([1, -1, 2, Fraction(1, 2)], n)]
        return [[sc[i] if perm[i] == j else Fraction(0) for j in range(n)] for i in range(n)]
    while True:
        B = [
            [
                Fraction(int(rng.integers(-16, 17)), 8) if (kind == "general" or j <= i) else Fraction(0)
                for j in range(n)
            ]
            for i in range(n)
        ]
        if kind == "triangular":
            for i in range(n):
                B[i][i] = [Fraction(1), Fraction(-3, 2), Fraction(1, 1000), Fraction(1000)][int(rng.integers(0, 4))]
        if qmat(B).det() != 0:
            return B


@st.composite
def thm7_cases(
    draw: Any,
    *,
    n: tuple[int, int] = (1, 3),
    p: tuple[int, int] = (1, 2),
    K: tuple[int, int] = (1, 5),
    singular: bool = True,
    weights: bool = True,
):
    """Theorem 7's data: ``P_0`` positive definite (spread spectra, ``c I``), ``B_k`` rational and
    nonsingular of every kind of :func:`nonsingular`, ``Q_k`` positive definite, and -- with
    ``singular`` -- the dyadic problems of :func:`oracles.strategies.singular_R_problems` whose
    ``R_k`` is exactly singular (about a third of the cases)."""
    if singular and draw(st.integers(0, 2)) == 0:
        from oracles.strategies import singular_R_problems

        sp = draw(singular_R_problems(length=(2, K[1] + 1)))

        def fr(a: Any) -> Any:
            return [fr(x) for x in a] if hasattr(a, "__len__") else Fraction(float(a))

        return {
            "P0": fr(sp["P0"]),
            "theta0": fr(sp["theta0"]),
            "phis": fr(sp["phis"]),
            "ys": fr(sp["ys"]),
            "Bs": fr(sp["B"]),
            "Qs": [[[Fraction(1)]] for _ in range(len(sp["ys"]))],
        }
    nn, pp, KK = draw(st.integers(*n)), draw(st.integers(*p)), draw(st.integers(*K))
    kinds = [draw(st.sampled_from(B_KINDS)) for _ in range(KK)]
    rng = _rng(draw)
    phis, ys = _data(rng, nn, pp, KK)
    eye_p = [[Fraction(int(i == j)) for j in range(pp)] for i in range(pp)]
    return {
        "P0": spd(rng, nn),
        "theta0": vector(rng, nn),
        "phis": phis,
        "ys": ys,
        "Bs": [nonsingular(rng, nn, kd) for kd in kinds],
        "Qs": [pd_weights(rng, pp) if weights else eye_p for _ in range(KK)],
    }


# ---- the costs and the recursions, exactly ---------------------------------------------------------
def cost61(phis: Sequence[Any], ys: Sequence[Any], Qs: Sequence[Any], R: Any, alpha: Any, theta: Any) -> flint.fmpq:
    """(6.1) as printed: ``sum_i (y_i - phi_i theta)^T Q_i (y_i - phi_i theta) + (theta - alpha)^T R (theta - alpha)``."""
    th = theta if isinstance(theta, flint.fmpq_mat) else qvec(theta)
    al = alpha if isinstance(alpha, flint.fmpq_mat) else qvec(alpha)
    s = quad(th - al, qmat(R))
    for ph, y, Qi in zip(phis, ys, Qs):
        r = qvec(y) - qmat(ph) * th
        s += quad(r, qmat(Qi))
    return s


def prop2_parts(inputs: Mapping[str, Any], k: int | None = None) -> tuple[Any, Any, Any]:
    """``(A_k, b_k, c_k)`` of (6.2), (6.6), (6.7) (:func:`oracles.numerics.recursions.prop2_quadratic`) for the
    data ``0..k`` (all given data by default) with ``R_k = inputs["R"]``, ``alpha_k = inputs["alpha"]``."""
    K = len(inputs["phis"]) if k is None else k + 1
    return RC.prop2_quadratic(
        EX,
        [qmat(x) for x in inputs["phis"][:K]],
        [qvec(x) for x in inputs["ys"][:K]],
        [qmat(x) for x in inputs["Qs"][:K]],
        qmat(inputs["R"]),
        qvec(inputs["alpha"]),
    )


def thm7_run(inputs: Mapping[str, Any], *, form: str = "theorem7") -> list[RC.Theorem7Step]:
    """Theorem 7 (6.17)-(6.22) as printed (:func:`oracles.numerics.recursions.theorem7_step`), exactly, from
    ``theta_0, P_0``: entry ``k`` holds ``R_k, Pi_k, gamma_k, alpha_k, L_k, P_{k+1}, theta_{k+1}``.
    ``form="corollary2"``: (6.19), (6.23)-(6.24) without the ``Pi_k`` term (entries with ``theta``,
    ``P``, ``L`` and the regularisation)."""
    th, P = qvec(inputs["theta0"]), qmat(inputs["P0"])
    R, al = P.inv(), th
    out = []
    for k in range(len(inputs["ys"])):
        phi, y, B = qmat(inputs["phis"][k]), qvec(inputs["ys"][k]), qmat(inputs["Bs"][k])
        Qk = qmat(inputs["Qs"][k]) if inputs.get("Qs") else eye(phi.nrows())
        st_ = RC.theorem7_step(EX, th, P, phi, y, B, Qk, R, al)
        if form == "corollary2":
            th_c, P_c = RC.corollary2_step(EX, th, P, phi, y, B, Qk)
            st_ = RC.Theorem7Step(
                st_.A_prev, st_.M, st_.R, st_.Rp, st_.rank, st_.Pi, st_.gamma, st_.alpha, L=st_.L, P=P_c, theta=th_c
            )
        out.append(st_)
        th, P, R, al = st_.theta, st_.P, st_.R, st_.alpha
    return out


def thm7_minima(inputs: Mapping[str, Any]) -> Any:
    """The minimisers of (6.1) with (6.14)-(6.16), built from the sums (:func:`oracles.numerics.definitions.matrix_forgetting`,
    exact backend): entry ``k`` has ``theta`` (= ``theta_{k+1}``), ``A`` and extras ``R``, ``alpha``,
    ``Pi``, ``rank_R``, ``b_thesis``."""
    from oracles.numerics import definitions as D
    Qs = inputs.get("Qs")
    return D.matrix_forgetting(
        inputs["theta0"],
        inputs["P0"],
        inputs["Bs"],
        inputs["phis"],
        inputs["ys"],
        Qs if Qs else None,
        backend="exact",
    )


# ---- hypotheses ------------------------------------------------------------------------------------
def _sym(A: flint.fmpq_mat) -> bool:
    return A == A.transpose()


@hypothesis("Q_i positive semidefinite", "Proposition 2: for all i, Q_i in R^{p x p} is positive semidefinite")
def h_q_psd(b: Any, inputs: Mapping[str, Any]) -> bool:
    return all(_sym(qmat(x)) and is_psd(qmat(x)) for x in inputs["Qs"])


@hypothesis("R_k symmetric", "Proposition 2: R_k in R^{n x n} is symmetric")
def h_r_sym(b: Any, inputs: Mapping[str, Any]) -> bool:
    return all(_sym(qmat(R)) for R in (inputs["Rs"] if "Rs" in inputs else [inputs["R"]]))


@hypothesis(
    "(6.2) A_k positive definite", "Proposition 2: A_k = sum_i phi_i^T Q_i phi_i + R_k (6.2) is positive definite"
)
def h_a_pd(b: Any, inputs: Mapping[str, Any]) -> bool:
    if "Rs" in inputs:
        D = M(len(inputs["theta0"]), len(inputs["theta0"]))
        for k in range(len(inputs["ys"])):
            D = D + qmat(inputs["phis"][k]).transpose() * qmat(inputs["Qs"][k]) * qmat(inputs["phis"][k])
            if not is_pd(D + qmat(inputs["Rs"][k + 1])):
                return False
        return True
    return is_pd(prop2_parts(inputs)[0])


@hypothesis(
    "R_{-1}(alpha_{-1} - theta_0) = 0", "Proposition 3: R_{-1} and alpha_{-1} with R_{-1}(alpha_{-1} - theta_0) = 0"
)
def h_r_minus1(b: Any, inputs: Mapping[str, Any]) -> bool:
    v = qmat(inputs["Rs"][0]) * (qvec(inputs["alphas"][0]) - qvec(inputs["theta0"]))
    return fro2(v) == 0


@hypothesis("P_0 positive definite", "Theorem 7: P_0 in R^{n x n} is positive definite")
def h_p0_pd(b: Any, inputs: Mapping[str, Any]) -> bool:
    return is_pd(qmat(inputs["P0"]))


@hypothesis("Q_k positive definite", "Theorem 7: for all k, Q_k in R^{p x p} is positive definite")
def h_q_pd(b: Any, inputs: Mapping[str, Any]) -> bool:
    return all(is_pd(qmat(x)) for x in (inputs.get("Qs") or []))


@hypothesis("B_k nonsingular", "Theorem 7: for all k, B_k in R^{n x n} is nonsingular")
def h_b_nonsingular(b: Any, inputs: Mapping[str, Any]) -> bool:
    return all(qmat(B).det() != 0 for B in inputs["Bs"])


H_PROP2 = (h_q_psd, h_r_sym, h_a_pd)
H_PROP3 = (h_q_psd, h_r_sym, h_a_pd, h_r_minus1)
H_THM7 = (h_p0_pd, h_q_pd, h_b_nonsingular)

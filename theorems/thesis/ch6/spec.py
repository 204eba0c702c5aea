"""Chapter 6, section 6.5: the specialisations of Corollary 2 -- VRF ((6.25)-(6.27)), VDF
((6.28)-(6.30)), VRDF ((6.31)-(6.32)) -- with their stated equivalences, and the preface's remark that
one iteration minimises several costs.

The rules are evaluated as printed by :func:`oracles.numerics.recursions.direction_matrix` for a *given*
orthonormal eigenbasis ``U_k`` of ``P_k``, exactly: ``P_k = U diag(d) U^T`` with ``U`` rational
orthogonal (Cayley transforms), eigenvalues with repetitions, and a second eigenbasis ``U G`` that
rotates a repeated eigenvalue's eigenspace by a rational (Pythagorean) rotation; ``lambda = 1/c^2``
and ``beta = c^2`` for rational ``c`` so that the factors ``lambda^{-1/2}``, ``sqrt(beta)`` are rational.
"""

from __future__ import annotations

from collections.abc import Mapping
from fractions import Fraction
from typing import Any

import flint
from hypothesis import strategies as st

from oracles.exact_strategies import interval
from oracles.numerics import recursions as RC
from oracles.numerics.exact import is_pd, is_psd, qmat, qvec, to_fractions
from oracles.numerics.exact import to_fmpq as _fq
from theorems.engine.claims import Measure, Relation, claim, hypothesis
from theorems.engine.sources import Fuzzed, Given
from theorems.maths import sequences as SQ
from theorems.thesis.common.matrix_forgetting import EX, H_THM7, eye, fro2, thm7_cases, thm7_minima
from theorems.thesis.common.problems import Q, guarded, problem, problems, rho_seq, stationarity, vrf_step

SEC = {"chapter": 6, "section": "6.5"}
EXACT = "exact rational arithmetic"


def _scalar_B(n: int, c: Any) -> list[list[Fraction]]:
    """``c I_n`` as nested Fractions (an exact input of the definition oracle)."""
    f = Fraction(c)
    return [[f if i == j else Fraction(0) for j in range(n)] for i in range(n)]


# ---- VRF -------------------------------------------------------------------------------------------------------------
@hypothesis("beta_k in (0, oo)", "VRF: for all k, beta_k in (0, oo)")
def h_beta(b: Any, inputs: Mapping[str, Any]) -> bool:
    return all(Fraction(x) > 0 for x in inputs["betas"])


@hypothesis("P_k positive definite", "P_k = A_{k-1}^{-1} is positive definite (Theorem 7)")
def h_p(b: Any, inputs: Mapping[str, Any]) -> bool:
    return is_pd(qmat(inputs["P0"]))


def _rel_625(b: Any, inputs: Mapping[str, Any]) -> Measure:
    P = qmat(inputs["P0"])
    n = P.nrows()
    tot = flint.fmpq(0)
    for beta in inputs["betas"]:
        be = _fq(beta)
        B = eye(n) * be  # B_k = beta_k I_n as printed
        tot += fro2(B * P * B.transpose() - P * be)  # (6.19) against (6.25) L_k = beta_k P_k
    be = _fq(inputs["betas"][0])
    return Measure(
        margin=tot,
        test="==0",
        quantities={
            "L_k of (6.19) = beta_k^2 P_k, beta_k^2": be * be,
            "(6.25): L_k = beta_k P_k, beta_k": be,
            "CRF (beta_k = 1/lambda): printed B_k = lambda^{-1} I, the text's CRF B_k = lambda^{-1/2} I": True,
        },
    )


VRF_P = st.fixed_dictionaries(
    {
        "P0": SQ.spd_matrices(2),
        "betas": st.lists(st.one_of(interval(Fraction(1, 100), 10), st.just(Fraction(1))), min_size=1, max_size=4),
    }
)
R_625 = Relation(
    "6.19-gives-6.25",
    "with B_k = beta_k I_n, L_k = B_k P_k B_k^T (6.19) equals beta_k P_k (6.25)",
    _rel_625,
    trust=EXACT,
)


claim(
    "ch6.spec.vrf", **SEC, label="Variable-Rate Forgetting (VRF)",
    equations=("(6.19)", "(6.25)", "(6.26)", "(6.27)"), kind="example", form="identity",
    statement="For all k >= 0, let beta_k in (0, oo), B_k = beta_k I_n, and Q_k = I_p. Then (6.19), (6.17), and (6.18) "
    "are given by L_k = beta_k P_k (6.25), P_{k+1} = L_k - L_k phi_k^T (I_p + phi_k L_k phi_k^T)^{-1} phi_k L_k "
    "(6.26), theta_{k+1} = theta_k + P_{k+1} phi_k^T (y_k - phi_k theta_k) (6.27).",
    reading="P_k any positive-definite matrix (the covariance of Theorem 7).", hypotheses=(h_beta, h_p),
    checks=[Fuzzed(R_625, VRF_P), Given(R_625, {"P0": [[1, 0], [0, 1]], "betas": [2]}, "P_k = I_2, beta_k = 2")],
    title="Section 6.5, VRF: B_k = beta_k I_n and (6.25).",
    notes="""(6.19) with B_k = beta_k I against (6.25), exactly.

    (6.19) gives L_k = beta_k^2 P_k. With beta_k = 1/lambda the printed B_k = lambda^{-1} I is not the CRF factor lambda^{-1/2} I of the text after Corollary 2 (nor chapter 4's VRF = CRF at beta_k = 1/lambda); VDF and VRDF take square roots ((6.29), (6.31)). B_k = sqrt(beta_k) I gives (6.25) (ch6.spec.vrf.corrected).""",
)


def _vrf_run(inputs: Mapping[str, Any], printed_625: bool) -> tuple[flint.fmpq, int]:
    """Theorem 7 with B_k = c_k I (c_k = sqrt(beta_k) rational) against (6.25)-(6.27), every k."""
    pr = problem(inputs)
    d = thm7_minima({**inputs, "Bs": [_scalar_B(pr.n, c) for c in inputs["cs"]], "Qs": None})
    th, P = pr.theta0, pr.P0
    tot, singular = flint.fmpq(0), 0
    for k, m in enumerate(d.minima):
        c = _fq(inputs["cs"][k])
        L = P * (c * c)  # (6.25) with beta_k = c^2
        phi = pr.phis[k]
        p = phi.nrows()
        P1 = L - L * phi.transpose() * (eye(p) + phi * L * phi.transpose()).inv() * phi * L  # (6.26)
        th1 = th + P1 * phi.transpose() * (pr.ys[k] - phi * th)  # (6.27)
        if m.extras["rank_R"] < pr.n:
            singular += 1
        tot += fro2(P1 - m.A.inv()) + fro2(th1 - m.theta)
        th, P = m.theta, m.A.inv()
    return tot, singular


@hypothesis("R_k nonsingular", "Corollary 2 (the specialisations of section 6.5): R_k nonsingular at every step")
def h_r_ns(b: Any, inputs: Mapping[str, Any]) -> bool:
    n = len(inputs["theta0"])
    d = thm7_minima({**inputs, "Bs": [_scalar_B(n, c) for c in inputs["cs"]], "Qs": None})
    return all(m.extras["rank_R"] == n for m in d.minima)


def _rel_vrf_c(b: Any, inputs: Mapping[str, Any]) -> Measure:
    tot, _ = _vrf_run(inputs, False)
    return Measure(margin=tot, test="==0", quantities={"K": len(inputs["ys"])})


SQRT_BETA = st.one_of(interval(Fraction(1, 10), 4), st.sampled_from([Fraction(1), Fraction(10, 9), Fraction(100)]))


@st.composite
def _vrf_data(draw: Any) -> dict[str, Any]:
    d = draw(problems(n=(1, 3), p=(1, 2), length=(1, 5)))
    d["cs"] = [draw(SQRT_BETA) for _ in d["ys"]]
    d["betas"] = [c * c for c in d["cs"]]
    return d


R_VRFC = Relation(
    "theorem7-with-sqrt-beta-is-6.25-6.27",
    "with B_k = sqrt(beta_k) I_n and Q_k = I_p the minimiser of (6.1) with (6.14)-(6.16) and P_{k+1} = A_k^{-1} are "
    "(6.25)-(6.27), for every k",
    _rel_vrf_c,
    trust=EXACT,
)


claim(
    "ch6.spec.vrf.corrected", **SEC, label="Variable-Rate Forgetting (VRF)",
    equations=("(6.19)", "(6.25)", "(6.26)", "(6.27)"), kind="example", form="identity",
    statement="Corrected: with B_k = sqrt(beta_k) I_n and Q_k = I_p, (6.19), (6.17), (6.18) are given by (6.25)-(6.27) "
    "(wherever R_k is nonsingular, as Corollary 2 assumes).",
    corrects="ch6.spec.vrf", uses=("ch6.cor2.theorem",), hypotheses=(h_beta, h_r_ns),
    checks=[Fuzzed(R_VRFC, _vrf_data())], title="VRF as matrix forgetting with B_k = sqrt(beta_k) I.",
    notes="The minimisers of (6.1) built from the sums against (6.25)-(6.27), exactly; beta_k = c^2 with c rational from 1/10 to 100.",
)


def _rel_vrf_ch4(b: Any, inputs: Mapping[str, Any]) -> Measure:
    pr = problem(inputs)
    th, P = pr.theta0, pr.P0
    tv, Pv = pr.theta0, pr.P0
    tot = Q(0)
    for k in range(pr.K):
        be = _fq(inputs["betas"][k])
        L = P * be  # (6.25)
        phi = pr.phis[k]
        p = phi.nrows()
        P = L - L * phi.transpose() * (eye(p) + phi * L * phi.transpose()).inv() * phi * L  # (6.26)
        th = th + P * phi.transpose() * (pr.ys[k] - phi * th)  # (6.27)
        tv, Pv = vrf_step(tv, Pv, pr.phis[k], pr.ys[k], be)  # chapter 4, Theorem 3 (4.11)-(4.13)
        tot += fro2(th - tv) + fro2(P - Pv)
    return Measure(margin=tot, test="==0", quantities={"K": pr.K})


R_VRF4 = Relation(
    "6.25-6.27-is-theorem3",
    "(6.25)-(6.27) from theta_0, P_0 equal chapter 4's RLS-VRF (4.11)-(4.13), every k",
    _rel_vrf_ch4,
    trust=EXACT,
)


claim(
    "ch6.spec.vrf-is-ch4", **SEC, label="Variable-Rate Forgetting (VRF)",
    equations=("(6.25)", "(6.26)", "(6.27)", "(4.11)", "(4.12)", "(4.13)"), kind="remark", form="identity",
    statement="Equations (6.25)-(6.27) give RLS with variable-rate forgetting (RLS-VRF) [86].",
    reading="[86] is the VRF of chapter 4 (Theorem 3, (4.11)-(4.13)).", hypotheses=(h_beta,),
    checks=[Fuzzed(R_VRF4, problems(n=(1, 3), p=(1, 2), length=(1, 6), betas="any", allow_below_one=True))],
    title="(6.25)-(6.27) are chapter 4's VRF.",
    notes="Both recursions exactly, beta_k > 0 of every kind (below 1 included).",
)


def _rel_two_costs(b: Any, inputs: Mapping[str, Any]) -> Measure:
    from theorems.thesis.common.costs import residual_sq

    pr = problem(inputs)
    n = pr.n
    cs = [_fq(c) for c in inputs["cs"]]
    betas = [c * c for c in cs]
    rho = rho_seq(betas)
    d = thm7_minima({**inputs, "Bs": [_scalar_B(n, c) for c in inputs["cs"]], "Qs": None})
    th = pr.theta0
    P = pr.P0
    tot = Q(0)
    offsets = []
    for k, m in enumerate(d.minima):
        th, P = vrf_step(th, P, pr.phis[k], pr.ys[k], betas[k])

        def J45(t: Any, k: int = k) -> Any:  # (4.5) with ||e_i||^2
            s = Q(0)
            for i in range(k + 1):
                s += rho[i] / rho[k] * residual_sq(pr, i, t)
            return s + ((t - pr.theta0).transpose() * pr.P0inv * (t - pr.theta0))[0, 0] / rho[k]

        tot += fro2(th - m.theta) + stationarity(J45, th)
        # (6.1) minus (4.5) at two points: equal, i.e. the costs differ by a constant
        from theorems.thesis.common.matrix_forgetting import cost61

        t2 = th + qvec([1] * n)
        Qs = [eye(pr.p)] * (k + 1)
        d1 = cost61(inputs["phis"][: k + 1], inputs["ys"][: k + 1], Qs, m.extras["R"], m.extras["alpha"], th) - J45(th)
        d2 = cost61(inputs["phis"][: k + 1], inputs["ys"][: k + 1], Qs, m.extras["R"], m.extras["alpha"], t2) - J45(t2)
        offsets.append((d1, d2))
    return Measure(
        margin=tot,
        test="==0",
        quantities={
            "(6.1) - (4.5) at theta_{k+1} and at theta_{k+1} + 1, per k": offsets,
            "R_k": [m.extras["R"] for m in d.minima],
        },
    )


R_TWO = Relation(
    "vrf-minimises-4.5-and-6.1",
    "the RLS-VRF iterate theta_{k+1} (4.11)-(4.13) minimises both (4.5) (with e_i) and (6.1) with (6.14)-(6.16) and B_k = "
    "sqrt(beta_k) I, for every k",
    _rel_two_costs,
    trust=EXACT,
)


claim(
    "ch6.spec.two-costs", chapter=6, section="6.1", label="Preface (VRF as matrix forgetting)",
    equations=("(4.5)", "(6.1)", "(6.14)", "(6.15)", "(6.16)"), kind="remark", form="identity",
    statement="One interesting implication of the specialization to VRF is the fact that the same iteration can arise as "
    "the minimizer to multiple, very different least-squares costs ... suppose we are using VRF, which we interpret to be "
    "the minimizer of the cost given in [20]. This will have a matrix interpretation in which the forgetting factor is "
    "given by beta_k I.",
    reading="[20] is chapter 4's (4.5) (with ||e_i||^2); the matrix interpretation uses B_k = sqrt(beta_k) I (see "
    "ch6.spec.vrf); R_k nonsingular at every step (Corollary 2).",
    uses=("ch6.spec.vrf.corrected",), hypotheses=(h_beta, h_r_ns), checks=[Fuzzed(R_TWO, _vrf_data())],
    title="Section 6.1: the VRF iterate minimises both (4.5) and the matrix-forgetting cost (6.1).",
    notes="""The VRF recursion against the minimiser of (6.1) built from the sums and the stationarity of (4.5), exactly; the difference of the two costs at two points is reported.

    Both costs are quadratics with the same Hessian (P_{k+1}^{-1}) and the same minimiser, so they differ by a constant: (6.1) - (4.5) takes the same value at both points reported. They are written very differently (the forgetting moves into R_k), but as functions of theta they coincide up to an additive constant.""",
)


# ---- VDF / VRDF: the rules given an eigenbasis --------------------------------------------------------------------
def _rot(n: int, a: Fraction, bb: Fraction) -> list[list[Fraction]]:
    """The rational rotation by (a, b), a^2 + b^2 = 1, in the plane of the first two coordinates."""
    G = [[Fraction(int(i == j)) for j in range(n)] for i in range(n)]
    G[0][0], G[0][1], G[1][0], G[1][1] = a, -bb, bb, a
    return G


PYTH = [(Fraction(3, 5), Fraction(4, 5)), (Fraction(5, 13), Fraction(12, 13)), (Fraction(8, 17), Fraction(15, 17))]


@st.composite
def rule_cases(draw: Any, *, repeated: bool | None = None) -> dict[str, Any]:
    """``P_k = U diag(d) U^T`` (``U`` rational orthogonal, the first two eigenvalues equal in about half the cases),
    a second eigenbasis ``U G`` (``G`` a rational rotation of the first two eigenvectors when they share an eigenvalue,
    else a sign flip), ``phi_k`` (p x n), ``eps > 0`` and ``c`` (``lambda = 1/c^2``, ``beta = c^2``)."""
    from theorems.thesis.common.matrix_forgetting import _rng, vector

    n = draw(st.integers(2, 3))
    p = draw(st.integers(1, 2))
    rep = draw(st.booleans()) if repeated is None else repeated
    rot = draw(st.sampled_from(PYTH))
    rng = _rng(draw)
    U = qmat(SQ.rational_orthogonal([int(x) for x in rng.integers(-2, 3, n * (n - 1) // 2)], n))
    d = [Fraction(int(rng.integers(1, 1001)), 100) for _ in range(n)]
    if rep:
        d[1] = d[0]
        G = qmat(_rot(n, *rot))
    else:
        G = qmat([[(-1 if (i == j == 0) else int(i == j)) for j in range(n)] for i in range(n)])
    D = qmat([[d[i] if i == j else 0 for j in range(n)] for i in range(n)])
    U2 = U * G
    fr = to_fractions
    eps = [Fraction(1, 10**6), Fraction(1, 2), Fraction(int(rng.integers(1, 301)), 100)][int(rng.integers(0, 3))]
    c = [Fraction(10, 9), Fraction(1000), Fraction(int(rng.integers(9, 33)), 8)][int(rng.integers(0, 3))]
    return {
        "P": fr(U * D * U.transpose()),
        "U1": fr(U),
        "U2": fr(U2),
        "phi": [vector(rng, n, 1) for _ in range(p)],
        "eps": eps,
        "c": c,
    }


def _orth_eig(U: flint.fmpq_mat, P: flint.fmpq_mat) -> bool:
    n = U.nrows()
    if U.transpose() * U != eye(n):
        return False
    T = U.transpose() * P * U
    return all(T[i, j] == 0 for i in range(n) for j in range(n) if i != j)


@hypothesis("U_k orthonormal eigenbases of P_k", "(6.28): P_k = U_k Sigma_k U_k^T with U_k orthonormal (both bases)")
def h_u(b: Any, inputs: Mapping[str, Any]) -> bool:
    P = qmat(inputs["P"])
    return is_pd(P) and all(_orth_eig(qmat(inputs[k]), P) for k in ("U1", "U2"))


@hypothesis("eps > 0, lambda in (0, 1)", "(6.29): eps > 0 and lambda = 1/c^2 in (0, 1)")
def h_eps(b: Any, inputs: Mapping[str, Any]) -> bool:
    return Fraction(inputs["eps"]) > 0 and Fraction(inputs["c"]) > 1


#: the same hypotheses restricted to the basis relation (for claims that decide other relations too)
h_u_basis = hypothesis(h_u.name, h_u.text, relations=("B_k-independent-of-U_k",))(h_u.fn)
h_eps_basis = hypothesis(h_eps.name, h_eps.text, relations=("B_k-independent-of-U_k",))(h_eps.fn)


def _B(inputs: Mapping[str, Any], key: str, factor: flint.fmpq) -> tuple[Any, list[bool]]:
    return RC.direction_matrix(EX, qmat(inputs[key]), qmat(inputs["phi"]), _fq(inputs["eps"]), factor)


def _rel_basis(b: Any, inputs: Mapping[str, Any]) -> Measure:
    c = _fq(inputs["c"])
    B1, e1 = _B(inputs, "U1", c)
    B2, e2 = _B(inputs, "U2", c)
    return Measure(
        margin=fro2(B1 - B2),
        test="==0",
        quantities={"B_k with U1": B1, "B_k with U2": B2, "excited columns (U1)": e1, "excited columns (U2)": e2},
    )


R_BASIS = Relation(
    "B_k-independent-of-U_k",
    "B_k = U_k Lambdabar_k^{-1} U_k^T of (6.28)-(6.30) is the same for two orthonormal eigenbases U_k of P_k",
    _rel_basis,
    trust=EXACT,
)
AMBIGUOUS = {
    "P": [[1, 0], [0, 1]],
    "U1": [[1, 0], [0, 1]],
    "U2": [[Fraction(3, 5), Fraction(-4, 5)], [Fraction(4, 5), Fraction(3, 5)]],
    "phi": [[1, 0]],
    "eps": Fraction(1, 2),
    "c": 2,
}
AMB_TEXT = "P_k = I_2 (e.g. P_0 = I), phi_k = [1 0], eps = 1/2, lambda = 1/4; U1 = I, U2 = the rotation (3/5, 4/5)"


claim(
    "ch6.spec.vdf-definition", **SEC, label="Variable-Direction Forgetting (VDF)",
    equations=("(6.28)", "(6.29)", "(6.30)"), kind="definition", form="well-formed",
    statement="Compute the singular value decomposition P_k = U_k Sigma_k U_k^T, where U_k in R^{n x n} is orthonormal, "
    "and define psi_k = phi_k U_k (6.28). Next, let eps > 0 ... let lambda in (0, 1), and define Lambdabar_k(i, i) = "
    "sqrt(lambda) if ||psi_{k,i}|| > eps, 1 otherwise (6.29), where psi_{k,i} is the ith column of psi_k. Finally, "
    "define B_k = U_k Lambdabar_k^{-1} U_k^T (6.30).",
    reading="Well-formed means B_k is determined by P_k and phi_k: the same for every orthonormal U_k with P_k = U_k "
    "Sigma_k U_k^T (for the symmetric positive-definite P_k the singular value decomposition is the eigendecomposition).",
    hypotheses=(h_u, h_eps),
    checks=[Given(R_BASIS, AMBIGUOUS, AMB_TEXT), Fuzzed(R_BASIS, rule_cases(), shrink_steps=10)],
    title="(6.28)-(6.30): is B_k a function of P_k and phi_k?",
    notes="""B_k from two orthonormal eigenbases of the same P_k, exactly (rational eigenbases, Pythagorean rotations inside a repeated eigenvalue).

    At a repeated eigenvalue whose eigenspace holds directions on both sides of eps, the columns psi_{k,i} depend on the basis chosen inside the eigenspace, and so does B_k: at P_0 = c I (the usual start) any phi_0 with ||phi_0|| > eps and n > p gives different B_0. The thesis does not say which basis; a float implementation uses its eigensolver's. Where every eigenspace is excited as a whole or not at all, B_k is well defined (ch6.spec.vdf-definition.corrected); the reference computes it basis-free (oracles.numerics.reference.matrix).""",
)


def _uniform(inputs: Mapping[str, Any]) -> bool:
    """Every eigenspace of P_k excited as a whole (||phi u|| > eps for all unit u in it) or not at all."""
    P, U, phi = qmat(inputs["P"]), qmat(inputs["U1"]), qmat(inputs["phi"])
    e2 = _fq(inputs["eps"]) ** 2
    n = P.nrows()
    T = U.transpose() * P * U
    groups: dict[Any, list[int]] = {}
    for i in range(n):
        groups.setdefault(T[i, i], []).append(i)
    for idx in groups.values():
        Uc = qmat([[U[r, j] for j in idx] for r in range(n)])
        G = (phi * Uc).transpose() * (phi * Uc)
        m = len(idx)
        if not (is_pd(G - eye(m) * e2) or is_psd(eye(m) * e2 - G)):
            return False
    return True


@hypothesis(
    "eigenspaces of P_k uniformly excited",
    "each eigenspace of P_k excited as a whole (||phi_k u|| > eps for every unit u in it) or not at all",
)
def h_uniform(b: Any, inputs: Mapping[str, Any]) -> bool:
    return _uniform(inputs)


@st.composite
def _uniform_cases(draw: Any) -> dict[str, Any]:
    d = draw(rule_cases(repeated=True))
    if draw(st.booleans()):  # phi orthogonal to the repeated eigenspace, or a large eps: unexcited as a whole
        d["eps"] = Fraction(10**6)
    return d


claim(
    "ch6.spec.vdf-definition.corrected", **SEC, label="Variable-Direction Forgetting (VDF)",
    equations=("(6.28)", "(6.29)", "(6.30)"), kind="definition", form="well-formed",
    statement="Corrected: where every eigenspace of P_k is excited as a whole or not at all, (6.28)-(6.30) define one "
    "B_k = I + (lambda^{-1/2} - 1) sum of the excited eigenprojectors, whatever orthonormal U_k is used.",
    corrects="ch6.spec.vdf-definition", hypotheses=(h_u, h_eps, h_uniform),
    checks=[Fuzzed(R_BASIS, _uniform_cases())],
    title="(6.28)-(6.30) are basis-free where each eigenspace is uniformly excited.",
    notes="Exact, two eigenbases related by a rotation inside the repeated eigenvalue, uniform excitation decided exactly from (phi U_c)^T (phi U_c) - eps^2 I.",
)


def _rel_vdf_unity(b: Any, inputs: Mapping[str, Any]) -> Measure:
    c = _fq(inputs["c"])
    U = qmat(inputs["U1"])
    B, ex = _B(inputs, "U1", c)
    n = U.nrows()
    tot = Q(0)
    for i in range(n):
        u = qmat([[U[r, i]] for r in range(n)])
        tot += fro2(B * u - u * (c if ex[i] else 1))
    allx = all(ex)
    return Measure(
        margin=tot,
        test="==0",
        quantities={
            "excited columns": ex,
            "B_k = lambda^{-1/2} I (all excited)": allx and B == eye(n) * c,
            "B_k = I (none excited)": (not any(ex)) and B == eye(n),
        },
    )


R_UNITY = Relation(
    "vdf-unity-on-unexcited",
    "B_k u_i = u_i for every eigenvector u_i of P_k with ||phi_k u_i|| <= eps, and B_k u_i = lambda^{-1/2} u_i for the "
    "others; so B_k = lambda^{-1/2} I (CRF's) when every column is excited and B_k = I (RLS) when none is",
    _rel_vdf_unity,
    trust=EXACT,
)


claim(
    "ch6.spec.vdf-unity", chapter=6, section="6.1", label="Preface (VDF)", equations=("(6.29)", "(6.30)"),
    kind="remark", form="identity",
    statement="VDF stops this from happening by setting the forgetting factor to unity for all of the axes in which no "
    "new measurement information is available.",
    reading="The axes are the eigenvectors u_i of P_k (6.28); 'no new information' is ||phi_k u_i|| <= eps (6.29); the "
    "forgetting factor along u_i is the eigenvalue of B_k (with the U_k the rule is computed with).",
    uses=("ch6.spec.vdf-definition.corrected",), hypotheses=(h_u, h_eps), checks=[Fuzzed(R_UNITY, rule_cases())],
    title="Section 6.1/6.5: VDF does not forget along unexcited eigen-axes.",
    notes="B_k applied to each eigenvector, exactly.",
)


def _rel_vrdf_index(b: Any, inputs: Mapping[str, Any]) -> Measure:
    n, p = int(inputs["n"]), int(inputs["p"])
    return Measure(
        margin=Fraction(n - p),
        test="==0",
        quantities={"diagonal entries of Dbar_k (n)": n, "entries (6.31) defines (i = 1..p)": p, "columns of psi_k": n},
    )


R_VRDF_IDX = Relation(
    "6.31-defines-every-entry",
    "(6.31) defines every diagonal entry of the n x n Dbar_k: i = 1, ..., p covers 1, ..., n (and psi_{k,i} exists)",
    _rel_vrdf_index,
    trust=EXACT,
)


claim(
    "ch6.spec.vrdf-definition", **SEC, label="Variable-Rate and -Direction Forgetting (VRDF)",
    equations=("(6.31)", "(6.32)"), kind="definition", form="well-formed",
    statement="For all k >= 0 and i = 1, ..., p, let beta_{i,k} in (0, oo), define Dbar_k(i, i) = sqrt(beta_{i,k}) if "
    "||psi_{k,i}|| > eps, 1 otherwise (6.31), with U_k, psi_k, psi_{k,i} as in (6.28), and let B_k = U_k Dbar_k U_k^T "
    "(6.32).",
    hypotheses=(h_u_basis, h_eps_basis),
    checks=[
        Given(R_VRDF_IDX, {"n": 4, "p": 1}, "section 6.6's example: n = 4 parameters, p = 1 output"),
        Given(R_BASIS, AMBIGUOUS, AMB_TEXT + " (VRDF with beta = 4)"),
    ],
    title="(6.31)-(6.32): the index range and the eigenbasis.",
    notes="""The index range of (6.31) against the size of Dbar_k on the example's dimensions; B_k from two eigenbases as for VDF.

    Dbar_k is n x n (B_k = U_k Dbar_k U_k^T) and psi_k = phi_k U_k has n columns, but (6.31) runs i over 1..p: for p < n (section 6.6: n = 4, p = 1) Dbar_k(i, i), i > p, is undefined; for p > n, psi_{k,i} does not exist. Read with i = 1..n (ch6.spec.vrdf-definition.corrected); and like VDF, B_k depends on U_k at a mixed repeated eigenvalue.""",
)


claim(
    "ch6.spec.vrdf-definition.corrected", **SEC, label="Variable-Rate and -Direction Forgetting (VRDF)",
    equations=("(6.31)", "(6.32)"), kind="definition", form="well-formed",
    statement="Corrected: with i = 1, ..., n and one rate beta_k for every direction (as section 6.6 uses), (6.31)-(6.32) "
    "define one B_k wherever every eigenspace of P_k is excited as a whole or not at all.",
    corrects="ch6.spec.vrdf-definition", hypotheses=(h_u, h_eps, h_uniform),
    checks=[Fuzzed(R_BASIS, _uniform_cases())], title="(6.31)-(6.32) with i = 1..n and one rate.",
    notes="As for VDF (the factor sqrt(beta_k) = c).",
)


def _rel_combines(b: Any, inputs: Mapping[str, Any]) -> Measure:
    c = _fq(inputs["c"])  # sqrt(beta_k) = c; lambda = 1/beta_k = 1/c^2
    n = len(inputs["U1"])
    Bvrdf, ex = _B(inputs, "U1", c)  # (6.31)-(6.32): Dbar_k(i, i) = sqrt(beta_k) = c
    Lam, _ = _B(inputs, "U1", 1 / c)  # (6.29): U Lambdabar_k U^T with Lambdabar_k(i, i) = sqrt(lambda) = 1/c
    Bvdf = Lam.inv()  # (6.30): U Lambdabar_k^{-1} U^T
    m = fro2(Bvrdf - Bvdf)
    q: dict[str, Any] = {"VRDF with beta = c^2 equals VDF with lambda = 1/c^2": m == 0}
    if all(ex):
        m += fro2(Bvrdf - eye(n) * c)  # every direction excited: B_k = sqrt(beta_k) I, VRF's (corrected (6.25))
        q["all excited: B_k = sqrt(beta_k) I"] = Bvrdf == eye(n) * c
    return Measure(margin=m, test="==0", quantities=q)


R_COMB = Relation(
    "vrdf-combines-vrf-and-vdf",
    "VRDF (6.31)-(6.32) with beta_k = 1/lambda is VDF (6.29)-(6.30); with every direction excited it is VRF's B_k = "
    "sqrt(beta_k) I",
    _rel_combines,
    trust=EXACT,
)


claim(
    "ch6.spec.vrdf-combines", **SEC, label="Variable-Rate and -Direction Forgetting (VRDF)",
    equations=("(6.29)", "(6.30)", "(6.31)", "(6.32)", "(6.25)"), kind="remark", form="identity",
    statement="Then, with B_k given by (6.32), equations (6.19), (6.23), (6.24) give variable-rate and -direction "
    "forgetting (RLS-VRDF), which combines RLS-VRF and RLS-VDF.",
    reading="'Combines': VRDF reduces to VDF for beta_k = 1/lambda and to VRF (B_k = sqrt(beta_k) I, the corrected "
    "(6.25)) when every direction is excited; one rate beta_k, i = 1..n.",
    uses=("ch6.spec.vrdf-definition.corrected", "ch6.spec.vdf-definition.corrected", "ch6.spec.vrf.corrected"),
    hypotheses=(h_u, h_eps), checks=[Fuzzed(R_COMB, rule_cases())], title="VRDF combines VRF and VDF.",
    notes="The forgetting matrices, exactly, for a given eigenbasis.",
)


_ = (H_THM7, thm7_cases, guarded, is_psd, Q)

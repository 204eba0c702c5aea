"""Chapter 8, sections 8.1-8.2.4: the instantaneous cost (8.1), the gradient maps (8.3)-(8.4), the
assumptions A1-A4 and the gradient iteration (8.5)-(8.6).

Every relation here is decided in exact rational arithmetic: minimiser sets are affine sets
``{x : A x = -b}`` computed by exact row reduction, costs by the definition oracle
(:func:`oracles.numerics.definitions.sgd_costs`, independent of the recursions) and the step (8.5) by
:func:`oracles.numerics.recursions.gradient_step`.
"""

from __future__ import annotations

from collections.abc import Mapping
from fractions import Fraction
from typing import Any

import flint
from hypothesis import strategies as st

from oracles import exact_strategies as S
from oracles.numerics import definitions as D
from oracles.numerics import recursions as R
from oracles.numerics.exact import is_psd, qmat, qvec, to_fractions
from theorems.engine.claims import Measure, Relation, claim, hypothesis
from theorems.engine.sources import Fuzzed
from theorems.thesis.ch8 import _sgd as G
from theorems.thesis.ch8 import _sgd_strategies as GS
from theorems.thesis.common.problems import Outside, guarded

EX = G.EXACT
TRUST = "exact rational arithmetic (flint fmpq_mat: row reduction, products)"


def _rank_deficient(p: int, n: int) -> Any:
    """``p x n`` rational regressors of rank ``< min(p, n)``: dependent rows, zero rows, tiny and huge entries."""

    @st.composite
    def build(draw: Any) -> list[list[Fraction]]:
        r = min(p, n) - 1  # the rank we aim at (at most)
        base = [draw(S.row(n, scale_exp=3, allow_zero=False)) for _ in range(max(r, 0))]
        rows = []
        for _ in range(p):
            coefs = [draw(st.integers(-2, 2)) for _ in base]
            rows.append([sum((Fraction(c) * b[j] for c, b in zip(coefs, base)), Fraction(0)) for j in range(n)])
        return rows

    return build()


@st.composite
def _ls_instant(draw: Any) -> dict[str, Any]:
    p, n = draw(st.integers(1, 3)), draw(st.integers(1, 3))
    return {"phi": draw(_rank_deficient(p, n)), "y": draw(S.row(p, scale_exp=3)), "t": draw(S.positive(-3, 3))}


@hypothesis("rank(phi_k) < min(p, n) (phi_k not full rank)", "the regressor of (8.1) is rank deficient (exact rank)")
def H_NOT_FULL(b: Any, inputs: Mapping[str, Any]) -> bool:
    phi = qmat(inputs["phi"])
    return phi.rank() < min(phi.nrows(), phi.ncols())


@guarded
def _instant(b: Any, inputs: Mapping[str, Any]) -> Measure:
    phi, y = qmat(inputs["phi"]), qvec(inputs["y"])
    t = G.fq(inputs["t"])
    m = D.sgd_costs([inputs["phi"]], [inputs["y"]], backend="exact")
    x0 = m.minima[0].theta  # the minimum-norm minimiser of (8.1)
    N = G.nullspace(phi)
    if not N:
        return Measure(margin=flint.fmpq(-1), test=">0", quantities={"dim N(phi_k)": 0})
    v = N[0]
    x1 = x0 + v * t
    Jm = m.minima[0].value
    J0, J1, Jmid = m.cost(0, x0), m.cost(0, x1), m.cost(0, (x0 + x1) * flint.fmpq(1, 2))
    # the line x0 + t N(phi_k) consists of minimisers (uncountably many), and J is affine along it
    # (convex but not strictly: J((x0 + x1)/2) = (J(x0) + J(x1))/2 with x0 != x1)
    dev = abs(J0 - Jm) + abs(J1 - Jm) + abs(2 * Jmid - J0 - J1)
    grad = phi.transpose() * (phi * x1 - y)  # grad of (8.1) at x1: zero (a minimiser)
    dev += G.sq(grad)
    margin = flint.fmpq(len(N)) if dev == 0 else -dev
    return Measure(
        margin=margin,
        test=">0",
        quantities={"dim N(phi_k)": len(N), "J at the minimisers": Jm, "deviation": dev},
    )


R_INSTANT = Relation(
    "8.1-minimisers",
    "rank(phi_k) < min(p, n): the minimisers of (8.1) form the affine set x_0 + N(phi_k) of dimension >= 1 "
    "(uncountably many), along which J_k is constant (convex, not strictly convex)",
    _instant,
    trust=TRUST,
)


claim(
    "ch8.iteration.instantaneous-cost", chapter=8, section="8.1", label="(8.1)", equations=("(8.1)",),
    kind="remark", form="statement",
    statement="When phi_k is not full-rank, (8.1) J_k(theta) = 1/2 ||y_k - phi_k theta||^2 does not have an analytic "
    "formula for its minimizer. In fact, this cost is in general convex, but not strictly convex, and thus admits an "
    "uncountably infinite number of minimizers, consisting of all the points in some subspace.",
    reading="'Some subspace' is the affine set phi_k^+ y_k + N(phi_k) (a linear subspace only when phi_k^T y_k = 0); "
    "'not full-rank' is rank(phi_k) < min(p, n).",
    hypotheses=[H_NOT_FULL], checks=[Fuzzed(R_INSTANT, _ls_instant())],
    title="(8.1): a rank-deficient instantaneous cost has an affine set of minimisers.",
    notes="""'Subspace' read as an affine subspace.

    Fuzzed p x n regressors (p, n <= 3) of rank < min(p, n) (dependent and zero rows, entries from 1e-3 to 1e3): the minimum-norm minimiser of the definition oracle, a null vector v of phi_k and the point x_0 + t v (t from 1e-3 to 1e3) are all minimisers, the gradient vanishes there and J_k is affine along the line.

    'Not full-rank' is sufficient but not necessary: a full-rank row regressor (p = 1 < n), the case of most of chapter 8, also has a line of minimisers.  The minimiser set is affine, not a linear subspace, unless phi_k^T y_k = 0.""",
)


# ---- (8.3)-(8.4): gradient maps with many fixed points ------------------------------------------------------------
@st.composite
def _quad_one(draw: Any) -> dict[str, Any]:
    n = draw(st.integers(2, 3))
    A, d, Qr = draw(S.eigen_spd(n, Fraction(0), Fraction(4)))
    k = draw(st.integers(0, n - 2))  # at least one zero eigenvalue: not strictly convex
    d = [Fraction(0) if i <= k else x for i, x in enumerate(d)]
    A = [[sum((d[i] * Qr[i][a] * Qr[i][c] for i in range(n)), Fraction(0)) for c in range(n)] for a in range(n)]
    if all(x == 0 for r in A for x in r):
        A = GS.rank_one(Qr[-1])
    return {
        "A": A,
        "x_star": draw(S.row(n, scale_exp=3)),
        "mu": draw(S.positive(-3, 1)),
        "t": draw(S.positive(-3, 3)),
    }


@hypothesis(
    "J_k quadratic, not strictly convex: A_k in N^n \\ {0} singular",
    "A4 with det(A_k) = 0 (exact), mu_k > 0",
)
def H_NOT_STRICT(b: Any, inputs: Mapping[str, Any]) -> bool:
    A = qmat(inputs["A"])
    return A == A.transpose() and is_psd(A) and A.det() == 0 and A.rank() > 0 and G.fq(inputs["mu"]) > 0


@guarded
def _fixed(b: Any, inputs: Mapping[str, Any]) -> Measure:
    A, xs = qmat(inputs["A"]), qvec(inputs["x_star"])
    mu, t = G.fq(inputs["mu"]), G.fq(inputs["t"])
    g = A * xs  # J_k(x) = 1/2 (x - x*)^T A (x - x*): grad J_k(x) = A x - A x*
    v = G.nullspace(A)[0]
    theta_star = xs + v * t  # a minimiser other than x*
    f_theta, _ = R.gradient_step(EX, theta_star, A, g, mu)  # (8.3) f_k(theta*)
    f_x, _ = R.gradient_step(EX, xs, A, g, mu)
    dev = G.sq(f_theta - theta_star) + G.sq(f_x - xs)
    dist = G.sq(theta_star - xs)
    return Measure(
        margin=dist if dev == 0 else -dev,
        test=">0",
        quantities={"||theta* - x*||^2": dist, "||f_k(theta*) - theta*||^2": dev, "Delta V_k(theta*)": "0"},
    )


R_FIXED = Relation(
    "8.3-8.4-fixed-points",
    "for J_k not strictly convex and mu_k > 0, the gradient map (8.3) f_k has a fixed point theta* != x*, so "
    "Delta V_k(theta*) = V_k(f_k(theta*)) - V_k(theta*) = 0 (8.4) for every V",
    _fixed,
    trust=TRUST,
)


claim(
    "ch8.iteration.lyapunov-difference", chapter=8, section="8.1", label="(8.3)-(8.4)",
    equations=("(8.3)", "(8.4)"), kind="remark", form="statement",
    statement="Since J_k is not strictly convex, there exist multiple minima, and hence multiple stationary points of "
    "J_k. Thus, the gradient map f_k(theta) = theta - mu_k grad J_k(theta) (8.3) has multiple distinct fixed points. "
    "Exactly one of these is the equilibrium of the sequence (f_k), and thus there exists at least one non-equilibrium "
    "point theta* that is also a fixed point of f_k. The Lyapunov difference evaluated at this point is Delta V_k(theta*) "
    "= V_k o f_k(theta*) - V_k(theta*) = 0 (8.4).",
    reading="J_k a quadratic cost (A4) with a singular Hessian, mu_k > 0, x* a minimiser (the equilibrium of a sequence "
    "with the common minimiser x*).",
    hypotheses=[H_NOT_STRICT], checks=[Fuzzed(R_FIXED, _quad_one())],
    title="(8.3)-(8.4): fixed points of a gradient map of a non-strictly convex cost.",
    notes="Fuzzed singular A_k in N^n (n = 2, 3; rational eigenvectors, eigenvalues up to 4), x* and mu_k > 0 (1e-3 to 10): theta* = x* + t v with v in N(A_k) is a fixed point of (8.3) distinct from x* (the step computed by oracles.numerics.recursions.gradient_step), so (8.4) vanishes whatever V_k.",
)


# ---- 8.2.3: instantaneous least-squares costs with one common minimiser --------------------------------------------
@st.composite
def _family(draw: Any) -> dict[str, Any]:
    n = draw(st.integers(2, 3))
    p = draw(st.integers(n, n + 1))  # rank < min(p, n) = n: rank deficient in R^n
    K = draw(st.integers(3, 4))
    basis = draw(GS.rational_basis(n, draw(st.booleans())))
    coef = st.sampled_from([Fraction(1), Fraction(-1), Fraction(2), Fraction(1, 3)])
    phis = []
    for k in range(K):
        # phi_k for k >= 1 excites n - 1 directions, shifted from one cost to the next, so the null spaces
        # meet in {0}; phi_0 is any rank-deficient regressor (the printed intersection starts at k = 1)
        start = draw(st.integers(0, n - 1)) if k == 0 or k > 2 else k - 1
        dirs = [basis[(start + j) % n] for j in range(n - 1)]
        phis.append(
            [[c * x for x in dirs[r % len(dirs)]] for r, c in enumerate(draw(st.lists(coef, min_size=p, max_size=p)))]
        )
    return {"phis": phis, "x_star": draw(S.row(n, scale_exp=3))}


@hypothesis(
    "rank(phi_k) < min(m, n), y_k = phi_k x*, the intersection of N(phi_k), k >= 1, is {0}",
    "exact ranks; the intersection over the costs k >= 1 of the family",
)
def H_FAMILY(b: Any, inputs: Mapping[str, Any]) -> bool:
    phis = [qmat(ph) for ph in inputs["phis"]]
    if len(phis) < 2 or any(ph.rank() >= min(ph.nrows(), ph.ncols()) for ph in phis):
        return False
    return G.nullity(G.stack(phis[1:])) == 0


@guarded
def _family_rel(b: Any, inputs: Mapping[str, Any]) -> Measure:
    phis = [qmat(ph) for ph in inputs["phis"]]
    xs = qvec(inputs["x_star"])
    items = []
    for ph in phis:  # M_{J_k} = x* + N(phi_k): the solution set of phi_k x = y_k
        part, N = G.solution_set(ph, ph * xs)
        if part is None:
            raise Outside("y_k = phi_k x*")
        items.append(len(N))
    allA = G.stack(phis)
    part, N = G.solution_set(allA, allA * xs)
    unique = part is not None and not N and part == xs
    margin = flint.fmpq(min(items)) if unique else flint.fmpq(-1)
    return Measure(
        margin=margin,
        test=">0",
        quantities={"dim M_{J_k} (min over k)": min(items), "|M_J| = 1": unique},
    )


R_FAMILY = Relation(
    "8.2.3-common-minimiser",
    "for J_k(x) = 1/2 ||y_k - phi_k x||^2 with y_k = phi_k x*, rank(phi_k) < min(m, n) and the intersection of the "
    "N(phi_k) equal to {0}: |M_{J_k}| > 1 for every k and the intersection M_J of the M_{J_k} is {x*}",
    _family_rel,
    trust=TRUST,
)


claim(
    "ch8.iteration.common-minimiser", chapter=8, section="8.2.3", label="section 8.2.3", kind="remark",
    form="statement",
    statement="The set of instantaneous least squares costs J_k(x) = 1/2 ||y_k - phi_k x||^2, k >= 0, where (y_k) in "
    "R^m and (phi_k) in R^{m x n} is a sequence of regressor matrices such that rank(phi_k) < min(m, n), satisfies "
    "|M_J| > 1 for all J but |M_calJ| = 1 in the case where y_k = phi_k x* and the intersection over k >= 1 of "
    "N(phi_k) is {0}.",
    reading="Decided on finite families of costs (the intersection over the family).", hypotheses=[H_FAMILY],
    checks=[Fuzzed(R_FAMILY, _family())], title="Section 8.2.3: many minimisers per cost, one common minimiser.",
    notes="Fuzzed families of 2-4 rank-deficient m x n regressors (n = 2, 3, m = n, n + 1; rows along directions of a rational basis, nearly parallel ones included) whose null spaces meet in {0}: each minimiser set x* + N(phi_k) and the common one, by exact row reduction.",
)


# ---- A4: minimisers of a quadratic cost, and the range condition ---------------------------------------------------
@st.composite
def _a4_family(draw: Any) -> dict[str, Any]:
    n = draw(st.integers(1, 3))
    K = draw(st.integers(1, 3))
    As, bs = [], []
    xs = draw(S.row(n, scale_exp=2))
    for _ in range(K):
        A = draw(GS.psd_block(n, 2, draw(st.booleans())))[0]
        if all(x == 0 for r in A for x in r):
            A = GS.rank_one([Fraction(1)] * n)
        Am = qmat(A)
        # b_k in R(A_k): b_k = -A_k z_k; a common minimiser when z_k = x* + (a null vector)
        z = qvec(xs)
        if draw(st.booleans()):
            z = qvec(draw(S.row(n, scale_exp=2)))
        bs.append([-r[0] for r in to_fractions(Am * z)])
        As.append(A)
    return {"As": As, "bs": bs}


@hypothesis("A4: A_k in N^n \\ {0}, b_k in R(A_k)", "exact: PSD, nonzero, rank([A_k b_k]) = rank(A_k)")
def H_A4B(b: Any, inputs: Mapping[str, Any]) -> bool:
    for A, bb in zip(inputs["As"], inputs["bs"]):
        Am, bv = qmat(A), qvec(bb)
        if Am != Am.transpose() or not is_psd(Am) or Am.rank() == 0:
            return False
        if G.solution_set(Am, bv * -1)[0] is None:
            return False
    return len(inputs["As"]) == len(inputs["bs"]) > 0


@guarded
def _a4(b: Any, inputs: Mapping[str, Any]) -> Measure:
    As = [qmat(A) for A in inputs["As"]]
    bs = [qvec(v) for v in inputs["bs"]]
    n = As[0].nrows()
    dev = flint.fmpq(0)
    for A, bv in zip(As, bs):
        Ap, _ = EX.pinv(A)
        x0 = -(Ap * bv)  # -A_k^+ b_k
        dev += G.sq(A * x0 + bv)  # a stationary point, hence a minimiser of the convex J_k
        part, N = G.solution_set(A, -bv)  # {x : grad J_k(x) = A_k x + b_k = 0} = M_{J_k}
        if part is None or len(N) != n - A.rank():
            dev += 1
        for v in G.nullspace(A):  # the directions of M_{J_k} are N(A_k)
            dev += G.sq(A * v)
    # |intersection of the -A_k^+ b_k + N(A_k)| = 1  iff  the stacked system has one solution
    allA = G.stack(As)
    rhs = G.stack([-bv for bv in bs])
    part, N = G.solution_set(allA, rhs)
    one = part is not None and not N
    return Measure(
        margin=dev,
        test="==0",
        quantities={"deviation": dev, "|intersection| = 1 (A1-A2 with calJ = {J_k})": one},
    )


R_A4 = Relation(
    "A4-minimisers",
    "under A4 the minimisers of J_k are -A_k^+ b_k + N(A_k), the solution set of A_k x + b_k = 0",
    _a4,
    trust=TRUST,
)


claim(
    "ch8.iteration.a4-minimisers", chapter=8, section="8.2.4", label="A1-A4", kind="remark", form="statement",
    statement="Note that a quadratic cost sequence satisfies A1-2 if and only if |cap_{k >= 0} [-A_k^+ b_k + N(A_k)]| = 1.",
    reading="The set calJ of A1 is the set of the sequence's costs; the statement rests on M_{J_k} = -A_k^+ b_k + "
    "N(A_k), which is what is decided (the equivalence is then the definition of A1-A2).",
    hypotheses=[H_A4B], checks=[Fuzzed(R_A4, _a4_family())], title="A1-A4: the minimiser sets of quadratic costs.",
    notes="""As stated.

    Fuzzed families of 1-3 quadratics (n <= 3, rank-deficient A_k, b_k in R(A_k), with and without a common minimiser): -A_k^+ b_k (exact pseudo-inverse) solves A_k x + b_k = 0, whose solution set has dimension n - rank(A_k) along N(A_k); the intersection is reported.""",
)


@st.composite
def _outside_range(draw: Any) -> dict[str, Any]:
    n = draw(st.integers(2, 3))
    A, d, Qr = draw(S.eigen_spd(n, Fraction(1, 10), Fraction(4)))
    A = GS.rank_one(Qr[0], d[0])  # rank one: R(A) is a line
    bb = [draw(st.integers(-2, 2)) * Qr[0][i] + draw(S.positive(-3, 3)) * Qr[1][i] for i in range(n)]
    return {"A": A, "b": bb, "c": draw(S.row(1, scale_exp=2))[0]}


@hypothesis("A_k in N^n, b_k not in R(A_k)", "exact: PSD and rank([A_k b_k]) > rank(A_k)")
def H_NOT_RANGE(b: Any, inputs: Mapping[str, Any]) -> bool:
    A, bv = qmat(inputs["A"]), qvec(inputs["b"])
    return A == A.transpose() and is_psd(A) and G.solution_set(A, bv)[0] is None


@guarded
def _range(b: Any, inputs: Mapping[str, Any]) -> Measure:
    A, bv, c = qmat(inputs["A"]), qvec(inputs["b"]), G.fq(inputs["c"])
    Ap, _ = EX.pinv(A)
    v = bv - A * (Ap * bv)  # the component of b in N(A) (R(A) and N(A) are orthogonal)
    slope = (bv.transpose() * v)[0, 0]  # J(-t v) = c - t ||v||^2: unbounded below
    t = flint.fmpq(10) ** 6
    x = v * (-t)
    J = (x.transpose() * A * x)[0, 0] / 2 + (bv.transpose() * x)[0, 0] + c
    return Measure(margin=slope, test=">0", quantities={"b^T v = ||v||^2": slope, "J(-10^6 v)": J})


R_RANGE = Relation(
    "A4-range",
    "b_k not in R(A_k): J_k(x) = 1/2 x^T A_k x + b_k^T x + c_k decreases without bound along -v, v the component of "
    "b_k in N(A_k) (no minimiser)",
    _range,
    trust=TRUST,
)


claim(
    "ch8.iteration.range-condition", chapter=8, section="8.2.4", label="A4", kind="remark", form="statement",
    statement="The assumption that b_k in R(A_k) is necessary to ensure the existence of finite-norm minimizers.",
    hypotheses=[H_NOT_RANGE], checks=[Fuzzed(R_RANGE, _outside_range())],
    title="A4: without b_k in R(A_k) the quadratic has no minimiser.",
    notes="Fuzzed rank-one A_k (n = 2, 3) and b_k with a component in N(A_k): that component v has b_k^T v = ||v||^2 > 0, so J_k(-t v) = c_k - t ||v||^2 is unbounded below (exact).",
)


# ---- (8.5)-(8.6): x* is an equilibrium -------------------------------------------------------------------------------
@st.composite
def _equilibrium(draw: Any) -> dict[str, Any]:
    pr = draw(GS.quadratic_inputs())
    n = len(pr["As"][0])
    return {**pr, "x_star": draw(S.row(n, scale_exp=3)), "mus": [draw(S.positive(-3, 3)) for _ in pr["As"]]}


@hypothesis("A1-A4 with the common minimiser x*: b_k = -A_k x*, mu_k >= 0", "A_k in N^n \\ {0}, mu_k >= 0")
def H_EQ(b: Any, inputs: Mapping[str, Any]) -> bool:
    return all(is_psd(qmat(A)) and qmat(A).rank() > 0 for A in inputs["As"]) and all(
        G.fq(m) >= 0 for m in inputs["mus"]
    )


@guarded
def _eq(b: Any, inputs: Mapping[str, Any]) -> Measure:
    xs = qvec(inputs["x_star"])
    x, dev = xs, flint.fmpq(0)
    for A, mu in zip(inputs["As"], inputs["mus"]):
        Am = qmat(A)
        x, grad = R.gradient_step(EX, x, Am, Am * xs, G.fq(mu))  # grad J_k(x) = A_k x + b_k, b_k = -A_k x*
        dev += G.sq(grad) + G.sq(x - xs)
    return Measure(margin=dev, test="==0", quantities={"sum ||grad J_k(x*)||^2 + ||x_{k+1} - x*||^2": dev})


R_EQ = Relation(
    "8.5-equilibrium",
    "x_0 = x* gives x_k = x* for every k under (8.5) (x* is an equilibrium of (8.5)-(8.6))",
    _eq,
    trust=TRUST,
)


claim(
    "ch8.iteration.equilibrium", chapter=8, section="8.2.4", label="(8.5)-(8.6)", equations=("(8.5)", "(8.6)"),
    kind="remark", form="statement",
    statement="Let (mu_k) in [0, oo). The gradient iteration of (J_k) is x_{k+1} = x_k - mu_k grad J_k(x_k) (8.5), x_0 "
    "in R^n (8.6). Note that x* is an equilibrium point of the gradient iteration (8.5)-(8.6).",
    hypotheses=[H_EQ], checks=[Fuzzed(R_EQ, _equilibrium())],
    title="(8.5)-(8.6): the common minimiser is an equilibrium.",
    notes="Fuzzed quadratic costs with the common minimiser x* (rank-deficient A_k, any mu_k >= 0 from 1e-3 to 1e3, beyond (8.12) too): (8.5) by oracles.numerics.recursions.gradient_step from x_0 = x* stays at x*.",
)


# ---- 8.1: subiterations ------------------------------------------------------------------------------------------------
@st.composite
def _subiterations(draw: Any) -> dict[str, Any]:
    pr = draw(GS.quadratic_inputs())
    return {**pr, "m": [draw(st.integers(1, 4)) for _ in pr["As"]]}


@guarded
def _subit(b: Any, inputs: Mapping[str, Any]) -> Measure:
    pr = G.quadratic(inputs)
    ms = [int(Fraction(m)) for m in inputs["m"]]
    if any(m < 1 for m in ms):
        raise Outside("m_k >= 1 subiterations")
    powered = [G.product([Mk] * m, pr.n) for Mk, m in zip(pr.maps, ms)]
    Pm = G.product(powered, pr.n)
    ex = G.exact_of(b)
    q = G.norm_sq(Pm, exact=ex)
    single = G.norm_sq(pr.period_product(), exact=ex)
    return Measure(
        margin=1 - q,
        test=">0",
        quantities={"||period product with subiterations||^2": q, "without": single},
        scale=1.0,
    )


R_SUBIT = Relation(
    "8.1-subiterations",
    "with m_k >= 1 gradient steps on J_k at step k, the error maps (I - mu_k A_k)^{m_k} of one period still "
    "contract (||product|| < 1): GAS is kept under the hypotheses of Theorem 13",
    _subit,
    trust="exact rational arithmetic; eigenvalues of M^T M exact or Arb-enclosed",
)


claim(
    "ch8.iteration.subiterations", chapter=8, section="8.1", label="section 8.1", kind="remark", form="statement",
    statement="It is possible to consider subiterations of (8.2); that is, multiple gradient-descent iterations using "
    "the same cost and executed in the time between successive measurement updates; these subiterations will only "
    "affect the convergence-rate, not asymptotic convergence or global asymptotic stability.",
    reading="Within the hypotheses of Theorem 13 (A4, (8.12), weak ultimate positivity), decided on periodic data: "
    "x* stays GAS when step k applies f_k m_k >= 1 times (each power is nonexpansive and the period product "
    "contracts).",
    about=("ch8.gas.theorem13",), hypotheses=[G.H_PARTITION, G.H_A4, G.H_812, G.H_WUP],
    checks=[Fuzzed(R_SUBIT, _subiterations())], title="Section 8.1: subiterations do not change GAS.",
    notes="""As stated.

    Periodic quadratic data inside Theorem 13's hypotheses (see ch8.gas.theorem13; barely exciting blocks, c_k = 1 at the (8.12) boundary) with 1-4 subiterations per step: the squared norm of the period product of the powered maps is below 1 (exact or Arb), target toward 1.""",
)

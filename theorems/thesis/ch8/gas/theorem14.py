"""Chapter 8, section 8.5: Theorem 14 (GAS of SGD on least-squares costs (8.13) with (8.14)), as
printed and corrected, and its proof steps.

As printed the lower bound ``W_{k,i} >= xi I`` covers ``1 <= i <= l_k`` only, so with ``l_k = 0``
(every window of one measurement) it constrains nothing: a weight ``W_{k,0} = w r^k`` that decays
fast enough makes ``sum_k mu_k A_k`` summable, and the error tends to
``prod_{k >= 0} (1 - mu w phi^2 r^k) (x_0 - x*) != 0`` although every printed hypothesis holds.  The
proof's first inequality uses ``W_{k,i} >= xi I`` for ``i = 0`` too; with it (the corrected
theorem) GAS holds.  The infinite product is enclosed rigorously: an exact prefix and the tail
bound ``1 >= prod_{k >= K} (1 - a_k) >= 1 - sum_{k >= K} a_k``.

The GAS statements are decided as for Theorem 13 (:mod:`.theorem13`): the periodic product of
the error maps ``I - mu_k A_k`` with ``mu_k = c_k / lambda_max(A_k)`` (Arb: ``lambda_max`` of a
window sum is irrational in general), and long non-periodic trajectories of (8.5) on (8.13)
computed by :func:`oracles.numerics.recursions.ls_window` and :func:`oracles.numerics.recursions.gradient_step`.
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
from oracles.numerics.exact import is_psd, qvec, rmin, to_float, to_fractions
from theorems.engine.claims import Hypothesis, Measure, Relation, claim
from theorems.engine.fuzz import fuzz
from theorems.engine.sources import Computed, Fuzzed, Given
from theorems.thesis.ch8 import _sgd as G
from theorems.thesis.ch8 import _sgd_strategies as GS
from theorems.thesis.common.problems import Outside, guarded

SEC = {"chapter": 8, "section": "8.5", "label": "Theorem 14"}
PROOF = {"chapter": 8, "section": "8.5", "label": "Theorem 14 (proof)"}
TRUST = "exact rational arithmetic and Arb balls (lambda_max of the window sums, norms)"
STATEMENT = (
    "Let (phi_k) in R^{p x n} be weakly ultimately positive, and, for all k in N_0, define y_k = phi_k x*, where x* in "
    "R^n, let 0 <= l_k <= k, and assume that, for all 1 <= i <= l_k, W_{k,i} in P^n and W_{k,i} >= xi I_n, where xi > "
    "0. Finally, let (mu_k) in [0, oo) be an ultimately positive sequence such that, for all k in N_0, mu_k <= 1 / "
    "lambda_max(sum_{i=0}^{l_k} phi_{k-i}^T W_{k,i} phi_{k-i}) (8.14). Then x* is the globally asymptotically stable "
    "equilibrium of (8.5)-(8.6) with J_k given, for all k >= 0, by (8.13)."
)
LS = GS.ls_inputs()
LS_BELOW = GS.ls_inputs(w0_below=True)


# ---- periodic and long-horizon forms of GAS ------------------------------------------------------------------------
@guarded
def _attract(b: Any, inputs: Mapping[str, Any]) -> Measure:
    d = G.least_squares(inputs)
    M = d.steady_product()
    q = G.norm_sq(M, exact=G.exact_of(b))
    if G.below(q, 1):  # ||M|| < 1: every error decays, whatever the transient
        return Measure(margin=1 - q, test=">0", quantities={"||steady period product||^2": q, "k0": d.k0}, scale=1.0)
    margin, how = G.reachable_attractivity(M, d.transient_product())  # the transient may annihilate errors
    return Measure(
        margin=margin, test=">0", quantities={"||steady period product||^2": q, "decided by": how}, scale=1.0
    )


R_ATTR = Relation(
    "theorem14-attractive-periodic",
    "periodic (8.13) data: the product of the error maps I - mu_k A_k over one period of the steady regime "
    "(k >= max l_k) has norm < 1, so x_k -> x* for every x_0",
    _attract,
    trust=TRUST,
)


def _traj_inputs(blocks: int) -> Any:
    @st.composite
    def build(draw: Any) -> dict[str, Any]:
        d = draw(GS.ls_inputs(L=(2, 3), blocks=(blocks, blocks)))
        n = len(d["phis"][0][0])
        return {**d, "x_star": draw(S.row(n, scale_exp=2)), "x0": draw(S.row(n, scale_exp=3))}

    return build()


@guarded
def _traj(b: Any, inputs: Mapping[str, Any]) -> Measure:
    d = G.least_squares(inputs)
    xs, x = qvec(inputs["x_star"]), qvec(inputs["x0"])
    if x == xs:
        raise Outside("x_0 != x*")
    e0 = G.sq(x - xs)
    ex = G.exact_of(b)
    bound: Any = flint.fmpq(1)
    items, steps = [], 0
    for U in G.blocks(d.T, d.L):
        for k in U:
            lk = d.l_k(k)
            win = [(d.phi(k - i), d.phi(k - i) * xs) for i in range(lk + 1)]  # (phi_{k-i}, y_{k-i}), y = phi x*
            A, g, _ = R.ls_window(G.EXACT, win, d.weights(k))  # (8.13)
            xn = G.grad_step(x, A, g, d.step(k))  # (8.5)
            items.append(G.norm_sq(G.sub(x, xs), exact=True) - G.norm_sq(G.sub(xn, xs), exact=True))
            x, steps = xn, steps + 1
        q = G.norm_sq(G.product([d.error_map(k) for k in U], d.n), exact=ex)
        bound = G.lift(bound) * q if G.is_ball(q) or G.is_ball(bound) else bound * q
        items.append(bound * e0 - G.norm_sq(G.sub(x, xs), exact=True))
    return Measure(
        margin=rmin(items), test=">=0", quantities={"steps": steps, "prod q_j^2": bound}, scale=float(to_float(e0)) or 1.0
    )


R_TRAJ = Relation(
    "theorem14-trajectory",
    "along (8.5) on (8.13) (oracles.numerics.recursions.ls_window, gradient_step): ||x_{k+1} - x*|| <= ||x_k - x*|| and, at "
    "the end of each block U_j, ||x - x*|| <= (prod_{i <= j} q_i) ||x_0 - x*||",
    _traj,
    trust=TRUST,
)


# ---- the printed range of the lower bound: a decaying W_{k,0} ------------------------------------------------------
def _literal(b: Any, inputs: Mapping[str, Any]) -> Measure:
    phi, w, r, mu = (G.fq(inputs[k]) for k in ("phi", "w", "r", "mu"))
    a = mu * w * phi * phi  # e_{k+1} = (1 - a r^k) e_k: n = p = 1, l_k = 0, W_{k,0} = w r^k
    K = 64
    P = flint.fmpq(1)
    for k in range(K):
        P *= 1 - a * r**k
    tail = a * r**K / (1 - r)  # prod_{k >= K} (1 - a r^k) in [1 - tail, 1]
    lo, hi = G.lift(P) * (1 - G.lift(tail)), G.lift(P)
    lim = (lo + hi) / 2 + flint.arb(0, 1) * ((hi - lo) / 2)  # a ball holding lim_k |e_k| / |e_0|
    return Measure(margin=lim, test="==0", quantities={"lim |x_k - x*| / |x_0 - x*|": lim, "a = mu w phi^2": a})


R_LIT = Relation(
    "theorem14-decaying-weight",
    "x_k -> x*: with n = p = 1, l_k = 0, W_{k,0} = w r^k, |x_k - x*| / |x_0 - x*| = prod_{j<k} (1 - mu w phi^2 r^j) "
    "must tend to 0",
    _literal,
    trust="exact rational prefix of 64 factors and the tail bound 1 - sum a_k <= prod (1 - a_k) <= 1, in Arb",
)


def _lit_h(name: str, text: str, fn: Any) -> Hypothesis:
    return Hypothesis(name, text, fn, (R_LIT.name,))


H_LIT = [
    _lit_h("Definition 15: phi_k != 0", "phi != 0", lambda b, i: G.fq(i["phi"]) != 0),
    _lit_h(
        "Definition 15: W_{k,0} = w r^k in P^1; Theorem 14: W_{k,i} >= xi I for 1 <= i <= l_k (none: l_k = 0)",
        "w > 0, 0 < r < 1",
        lambda b, i: G.fq(i["w"]) > 0 and 0 < G.fq(i["r"]) < 1,
    ),
    _lit_h(
        "Theorem 14: (phi_k) weakly ultimately positive",
        "phi_k^T phi_k = phi^2 > 0 for every k",
        lambda b, i: G.fq(i["phi"]) != 0,
    ),
    _lit_h("Theorem 14: (mu_k) ultimately positive", "mu_k = mu > 0", lambda b, i: G.fq(i["mu"]) > 0),
    _lit_h(
        "(8.14): mu_k <= 1/lambda_max(A_k), A_k = w r^k phi^2",
        "mu w phi^2 <= 1 (k = 0 is the tightest)",
        lambda b, i: G.fq(i["mu"]) * G.fq(i["w"]) * G.fq(i["phi"]) ** 2 <= 1,
    ),
]
DECAY = {"phi": Fraction(1), "w": Fraction(1, 4), "r": Fraction(1, 4), "mu": Fraction(1)}


claim(
    "ch8.gas.theorem14", **SEC, equations=("(8.13)", "(8.14)", "(8.5)", "(8.6)"), kind="theorem", form="statement",
    statement=STATEMENT,
    reading="The weights are p x p (ch8.gas.theorem14-weights); W_{k,0}, used by (8.13) but not introduced "
    "(ch8.gas.definition15), is a weight in P^p like the others, and the lower bound xi is read as printed, for 1 <= "
    "i <= l_k.  GAS decided as for Theorem 13: periodic data, and the closed form of a decaying W_{k,0}.",
    uses=(
        "ch8.gas.definition15",
        "ch8.gas.theorem14-weights",
        "ch8.gas.theorem13",
        "ch8.gas.theorem14.proof.quadratic",
        "ch8.gas.theorem14.proof.lower-bound",
    ),
    hypotheses=[*G.H_T14(printed=True, relations=(R_ATTR.name,)), *H_LIT],
    checks=[
        Given(R_LIT, DECAY, "n = p = 1, phi_k = 1, l_k = 0, W_{k,0} = 4^-(k+1), mu_k = 1"),
        Fuzzed(R_ATTR, LS_BELOW),
    ],
    title="Theorem 14 as printed: GAS on least-squares costs.",
    notes="""As stated.

    The closed form: n = p = 1, phi_k = 1 (weakly ultimately positive), l_k = 0 (so the printed lower bound is vacuous), W_{k,0} = 4^-(k+1) in P^1, mu_k = 1 (ultimately positive, and (8.14): 1 <= 4^(k+1)); the limit of |x_k - x*| / |x_0 - x*| enclosed in Arb.  Periodic data as for the corrected theorem with W_{k,0} between xi/1000 and xi/2 (what the printed range allows).

    prod_{k >= 0} (1 - 4^-(k+1)) = 0.6885...: the error keeps 69% of its initial size.  On periodic data a W_{k,0} below xi is still bounded below and GAS holds; what breaks it is a weight of the newest measurement decaying to 0, which the printed range allows and the proof's first inequality excludes.""",
)


def check_theorem14_corrected(ctx: Any) -> Any:
    """Periodic (8.13) data: rank-deficient phi_k in R^{p x n} (n <= 3, p <= 2; rows along a rational basis, two directions 1e-9 apart when barely exciting, scales 1e-3 to 1e3), blocks of ceil(n/p)-3 steps exciting every direction jointly, windows l_k up to 3, weights from xi I (the boundary) to 1000 xi, xi from 1e-6 to 1, the rule mu_k = c_k / lambda_max(A_k) with c_k = 1 at the (8.14) boundary; the search steers toward the slowest contraction.  Long horizons: independent blocks of 2-3 steps (6 at the quick budget, 25 at the standard -- 50 to 75 steps --, 60 at the deep), the trajectory of (8.5) on (8.13)."""
    blocks = ctx.budget.scaled(6, 25, 60)
    yield fuzz(
        ctx,
        R_TRAJ,
        _traj_inputs(blocks),
        statement=R_TRAJ.name,
        examples=ctx.budget.scaled(8, 60, 400),
        shrink_steps=ctx.budget.shrink_steps,
        note=f"{blocks} independent blocks of 2-3 steps ({2 * blocks}-{3 * blocks} steps)",
    )


claim(
    "ch8.gas.theorem14.corrected", **SEC, equations=("(8.13)", "(8.14)", "(8.5)", "(8.6)"), kind="theorem",
    form="statement",
    statement="Corrected: with W_{k,i} in P^p and W_{k,i} >= xi I_p for 0 <= i <= l_k (the range the proof uses), and "
    "the other hypotheses as printed, x* is the globally asymptotically stable equilibrium of (8.5)-(8.6) with (8.13).",
    corrects="ch8.gas.theorem14",
    uses=(
        "ch8.gas.definition15.corrected",
        "ch8.gas.theorem14-weights.corrected",
        "ch8.gas.theorem13",
        "ch8.gas.theorem14.proof.quadratic",
        "ch8.gas.theorem14.proof.lower-bound.corrected",
    ),
    hypotheses=G.H_T14(), relations=[R_TRAJ],
    checks=[Fuzzed(R_ATTR, LS), Computed(check_theorem14_corrected, trust="exact rational arithmetic and Arb balls, hypothesis cases")],
    title="Theorem 14 with the lower bound on every weight.",
)


# ---- proof: (8.13) as a quadratic in x~ ------------------------------------------------------------------------------
@st.composite
def _quad_in(draw: Any) -> dict[str, Any]:
    d = draw(LS)
    n = len(d["phis"][0][0])
    return {**d, "x_star": draw(S.row(n, scale_exp=2)), "x": draw(S.row(n, scale_exp=3)), "k": draw(st.integers(0, 7))}


@guarded
def _quad(b: Any, inputs: Mapping[str, Any]) -> Measure:
    d = G.least_squares(inputs)
    k = int(Fraction(inputs["k"]))
    xs, x = qvec(inputs["x_star"]), qvec(inputs["x"])
    phis = [to_fractions(d.phi(j)) for j in range(k + 1)]
    ys = [[r[0] for r in to_fractions(d.phi(j) * xs)] for j in range(k + 1)]
    Wk = {i: to_fractions(W) for i, W in enumerate(d.weights(k))}
    eye_p = [[1 if a == c else 0 for c in range(d.p)] for a in range(d.p)]
    costs = D.sgd_costs(
        phis,
        ys,
        window=[d.l_k(j) for j in range(k + 1)],
        weights=lambda kk, i: Wk[i] if kk == k else eye_p,
        backend="exact",
    )
    A = d.hessian(k)
    xt = xs - x
    dev = abs(costs.cost(k, x) - (xt.transpose() * A * xt)[0, 0] / 2)  # J_k(x) = 1/2 x~^T A_k x~
    ok = dev == 0 and is_psd(A) and any(v != 0 for v in A.entries())  # A_k in N^n \ {0}: (8.12) is (8.14)
    return Measure(
        margin=dev if ok or dev != 0 else flint.fmpq(1), test="==0", quantities={"|J_k(x) - 1/2 x~^T A_k x~|": dev}
    )


R_QUAD = Relation(
    "theorem14-quadratic",
    "(8.13) with y = phi x*: J_k(x) = 1/2 x~^T A_k x~, x~ = x* - x, A_k = sum_{i=0}^{l_k} phi_{k-i}^T W_{k,i} phi_{k-i} "
    "in N^n \\ {0}, so (8.14) is (8.12) for A_k",
    _quad,
    trust="exact rational arithmetic (definition oracle oracles.numerics.definitions.sgd_costs, oracles.numerics.recursions.ls_window)",
)


claim(
    "ch8.gas.theorem14.proof.quadratic", **PROOF, equations=("(8.13)", "(8.12)", "(8.14)"), kind="proof step",
    form="identity",
    statement="Note that (8.13) can be written as J_k(x~) = 1/2 x~^T A_k x~, where A_k = sum_{i=0}^{l_k} phi_{k-i}^T "
    "W_{k,i} phi_{k-i} and x~ = x* - x. Then mu_k satisfies (8.12) by construction.",
    hypotheses=G.H_T14(),
    checks=[Fuzzed(R_QUAD, _quad_in(), examples=lambda ctx: ctx.budget.scaled(20, 200, 2000))],
    title="Theorem 14's proof: (8.13) as a quadratic in the error.",
    notes="Fuzzed (8.13) data as for the corrected theorem, a step k <= 7 and a point x: the definition oracle's J_k(x) equals 1/2 x~^T A_k x~ with A_k by oracles.numerics.recursions.ls_window, which is in N^n \\ {0}, exactly.",
)


# ---- proof: the lower bound of lambda_min(sum mu_j A_j) -------------------------------------------------------------
@guarded
def _lower(b: Any, inputs: Mapping[str, Any]) -> Measure:
    d = G.least_squares(inputs)
    ex = G.exact_of(b)
    items = []
    worst = None
    for U in G.blocks(d.T, d.L):
        ks = [d.k0 + j for j in U]  # a block of the periodic regime
        mus = [d.step(k) for k in ks]
        mu_min = mus[0]
        for m in mus[1:]:
            mu_min = G.lift(mu_min).min(G.lift(m)) if (G.is_ball(m) or G.is_ball(mu_min)) else min(mu_min, m)
        S1: Any = flint.fmpq_mat(d.n, d.n)
        S2 = flint.fmpq_mat(d.n, d.n)
        S3 = flint.fmpq_mat(d.n, d.n)
        for k, m in zip(ks, mus):
            S1 = G.add(S1, G.scal(m, d.hessian(k)))
            for i in range(d.l_k(k) + 1):
                S2 += d.phi(k - i).transpose() * d.phi(k - i)
            S3 += d.phi(k).transpose() * d.phi(k)
        lhs = G.lmin(S1, exact=ex)
        r1 = G.lift(d.xi) * G.lift(mu_min) * G.lift(G.lmin(S2, exact=ex))
        r2 = G.lift(d.xi) * G.lift(mu_min) * G.lift(G.lmin(S3, exact=ex))
        xiI = G.eye(d.p) * d.xi
        # exact ties, decided without cancelling balls: one step with every weight xi I (sum mu A = xi mu S2),
        # and windows of the current measurement only (S2 = S3)
        tie1 = len(ks) == 1 and all(W == xiI for k in ks for W in d.weights(k))
        items.append(flint.fmpq(0) if tie1 else lhs - r1)
        items.append(flint.fmpq(0) if S2 == S3 else r1 - r2)
        worst = r2 if worst is None else worst.min(r2)
    # each link: lambda_min(sum mu A) >= xi mu^- lambda_min(sum sum phi^T phi) >= xi mu^- lambda_min(sum phi_j^T phi_j) > 0
    return Measure(
        margin=rmin([*items, worst]),
        test=">=0",
        quantities={"min xi mu^- lambda_min(sum phi_j^T phi_j)": worst},
        scale=1.0,
    )


R_LOWER = Relation(
    "theorem14-lower-bound",
    "per block U_k of the periodic regime: lambda_min(sum_{j in U_k} mu_j A_j) >= xi mu_k^- lambda_min(sum_{j in U_k} "
    "sum_{i=0}^{l_j} phi_{j-i}^T phi_{j-i}) >= xi mu_k^- lambda_min(sum_{j in U_k} phi_j^T phi_j) (> 0 by weak "
    "ultimate positivity)",
    _lower,
    trust=TRUST,
)
HALF_W0 = {
    "phis": [[[Fraction(1)]]],
    "ell": [0],
    "Ws": [[[[Fraction(1, 2)]]]],
    "cs": [Fraction(1)],
    "L": 1,
    "xi": Fraction(1),
}


claim(
    "ch8.gas.theorem14.proof.lower-bound", **PROOF, equations=("(8.13)",), kind="proof step", form="inequality",
    statement="liminf lambda_min(sum_{j in U_k} mu_j A_j) >= xi liminf mu_k^- lambda_min(sum_{j in U_k} sum_{i=0}^{l_j} "
    "phi_{j-i}^T phi_{j-i}) >= xi liminf mu_k^- lambda_min(sum_{j in U_k} phi_j^T phi_j) > 0, with mu_k^- = min_{j in "
    "U_k} mu_j.",
    reading="Under the theorem's hypotheses as printed (the lower bound xi for 1 <= i <= l_k; W_{k,0} in P^p), decided "
    "blockwise on periodic data.",
    hypotheses=G.H_T14(printed=True),
    checks=[
        Given(R_LOWER, HALF_W0, "n = p = 1, phi_k = 1, l_k = 0, W_{k,0} = xi/2, xi = 1, mu_k = 1/lambda_max(A_k) = 2"),
        Fuzzed(R_LOWER, LS_BELOW),
    ],
    title="Theorem 14's proof: the lower bound of the block sums, as printed.",
    notes="""As stated.

    A one-dimensional instance with W_{k,0} = xi/2 (allowed: l_k = 0 leaves no weight under the bound), and fuzzed periodic data with W_{k,0} from xi/1000 to xi/2: each link per block.

    The first inequality needs W_{k,i} >= xi I for every i of the window, the newest measurement i = 0 included.""",
)


claim(
    "ch8.gas.theorem14.proof.lower-bound.corrected", **PROOF, equations=("(8.13)",), kind="proof step",
    form="inequality", statement="Corrected: with W_{k,i} >= xi I_p for 0 <= i <= l_k, the chain holds.",
    corrects="ch8.gas.theorem14.proof.lower-bound", hypotheses=G.H_T14(),
    checks=[Fuzzed(R_LOWER, LS, try_exact=True)],
    title="Theorem 14's proof: the lower bound with every weight bounded below.",
    notes="Fuzzed periodic data as for the corrected theorem, each link per block of the periodic regime (where mu_k^- is the minimum over the block).",
)

"""Chapter 8, section 8.4: Theorem 13 (GAS of SGD on quadratic costs), its proof steps and the note
after it.

GAS is decided in its finite forms: on periodic data exactly or in Arb (Lyapunov stability: every
error map is nonexpansive; attractivity: the product of the error maps over one period has norm
below 1, equivalently spectral radius below 1 since every factor is a symmetric contraction with
spectrum in [0, 1]), and on long non-periodic horizons through the trajectory of (8.5) itself
(:func:`oracles.numerics.recursions.gradient_step`) against the bound of Propositions 8 and 10,
``||x_{end of U_j} - x*|| <= prod_{i <= j} q_i ||x_0 - x*||``.
"""

from __future__ import annotations

from collections.abc import Mapping
from fractions import Fraction
from typing import Any

import flint
import sympy as sp
from hypothesis import strategies as st

from oracles import exact_strategies as S
from oracles.numerics.exact import qmat, qvec, rmax, rmin, to_float, to_fractions
from theorems.engine.claims import Measure, Relation, claim, hypothesis
from theorems.engine.fuzz import fuzz
from theorems.engine.sources import Computed, Fuzzed, Given, chain, prove_and_fuzz
from theorems.thesis.ch8 import _sgd as G
from theorems.thesis.ch8 import _sgd_strategies as GS
from theorems.thesis.common.problems import Outside, guarded

SEC = {"chapter": 8, "section": "8.4", "label": "Theorem 13"}
PROOF = {"chapter": 8, "section": "8.4", "label": "Theorem 13 (proof)"}
TRUST = "exact rational arithmetic; norms from exact or Arb-enclosed eigenvalues"
HYP = [G.H_PARTITION, G.H_A4, G.H_812, G.H_WUP]
QUAD = GS.quadratic_inputs()
STATEMENT = (
    "Under the notation and assumptions A1-A4, let (mu_k) in [0, oo) satisfy (8.12) and assume that (mu_k A_k) is "
    "weakly ultimately positive. Then x* in M_calJ is the globally asymptotic stable equilibrium of (8.5)-(8.6)."
)


# ---- the statement, periodic ------------------------------------------------------------------------------------
@guarded
def _attract(b: Any, inputs: Mapping[str, Any]) -> Measure:
    pr = G.quadratic(inputs)
    q = G.norm_sq(pr.period_product(), exact=G.exact_of(b))
    return Measure(margin=1 - q, test=">0", quantities={"||prod over one period||^2": q, "period": pr.T}, scale=1.0)


@guarded
def _stable(b: Any, inputs: Mapping[str, Any]) -> Measure:
    pr = G.quadratic(inputs)
    items = [1 - G.norm_sq(Mk) for Mk in pr.maps]  # exact: I - mu_k A_k has a rational spectrum here
    return Measure(margin=rmin(items), test=">=0", quantities={"min_k 1 - ||I - mu_k A_k||^2": rmin(items)})


R_ATTR = Relation(
    "theorem13-attractive-periodic",
    "x_{mT} - x* = M^m (x_0 - x*) with ||M|| < 1, M the product of the error maps I - mu_k A_k over one period: "
    "x_k -> x* for every x_0",
    _attract,
    trust=TRUST,
)
R_STAB = Relation(
    "theorem13-stable-periodic",
    "||I - mu_k A_k|| <= 1 for every k: ||x_k - x*|| <= ||x_0 - x*|| (Lyapunov stable)",
    _stable,
    trust="exact rational arithmetic (rational spectra)",
)


# ---- the statement, long horizons --------------------------------------------------------------------------------
def _traj_inputs(blocks: int) -> Any:
    @st.composite
    def build(draw: Any) -> dict[str, Any]:
        d = draw(GS.quadratic_inputs(L=(2, 3), periods=(blocks, blocks)))
        n = len(d["As"][0])
        return {**d, "x_star": draw(S.row(n, scale_exp=2)), "x0": draw(S.row(n, scale_exp=3))}

    return build()


@guarded
def _traj(b: Any, inputs: Mapping[str, Any]) -> Measure:
    pr = G.quadratic(inputs)
    xs, x = qvec(inputs["x_star"]), qvec(inputs["x0"])
    if x == xs:
        raise Outside("x_0 != x*")
    e0 = G.sq(x - xs)
    ex = G.exact_of(b)
    bound = flint.fmpq(1)
    items, steps = [], 0
    for U in pr.block_ranges():
        for k in U:
            A = pr.As[k]
            xn = G.grad_step(x, A, A * xs, pr.mus[k])  # (8.5) with b_k = -A_k x*: grad J_k(x) = A_k x - A_k x*
            en, ek = G.norm_sq(G.sub(xn, xs), exact=True), G.norm_sq(G.sub(x, xs), exact=True)
            items.append(ek - en)  # nonexpansive: the error never grows
            x, steps = xn, steps + 1
        q = G.norm_sq(G.product([pr.maps[j] for j in U], pr.n), exact=ex)
        bound = q * bound if not G.is_ball(q) else G.lift(bound) * q
        items.append(bound * e0 - G.norm_sq(G.sub(x, xs), exact=True))  # Propositions 8, 10 on (F_k)
    return Measure(
        margin=rmin(items),
        test=">=0",
        quantities={
            "steps": steps,
            "prod q_j^2": bound,
            "||x_K - x*||^2 / ||x_0 - x*||^2": G.norm_sq(G.sub(x, xs), exact=True) / e0,
        },
        scale=float(to_float(e0)) or 1.0,
    )


R_TRAJ = Relation(
    "theorem13-trajectory",
    "along (8.5) (oracles.numerics.recursions.gradient_step): ||x_{k+1} - x*|| <= ||x_k - x*|| and, at the end of each block "
    "U_j, ||x - x*|| <= (prod_{i <= j} q_i) ||x_0 - x*|| with q_i < 1 (the finite form of the proof)",
    _traj,
    trust=TRUST,
)


def check_theorem13(ctx: Any) -> Any:
    """Periodic quadratic data (n <= 3): rank-deficient A_k with rational eigenvectors and eigenvalues from 1e-3 to 1e3, mu_k = c_k / lambda_max(A_k) with c_k = 1 (the (8.12) boundary), generic or 1e-6, blocks of 1-3 steps exciting every direction jointly, barely (two directions 1e-9 apart) on half the draws, one or two blocks per period; the search steers toward the slowest contraction.  Long horizons: independent blocks of 2-3 steps (6 blocks at the quick budget, 25 at the standard -- 50 to 75 steps --, 60 at the deep), the trajectory of (8.5) from x_0 at distance 1e-3 to 1e3 of x*."""
    blocks = ctx.budget.scaled(6, 25, 60)
    yield fuzz(
        ctx,
        R_TRAJ,
        _traj_inputs(blocks),
        statement=R_TRAJ.name,
        examples=ctx.budget.scaled(10, 60, 400),
        shrink_steps=ctx.budget.shrink_steps,
        note=f"{blocks} independent blocks of 2-3 steps ({2 * blocks}-{3 * blocks} steps)",
    )


claim(
    "ch8.gas.theorem13", **SEC, equations=("(8.5)", "(8.6)", "(8.12)"), kind="theorem", form="statement",
    statement=STATEMENT,
    reading="Decided in finite forms: periodic data (the partition repeating with the data) decide GAS exactly -- "
    "Lyapunov stability by nonexpansive error maps, attractivity by a contracting period product; long non-periodic "
    "horizons follow the trajectory of (8.5) against the proof's bound.",
    uses=(
        "ch8.fixedpoint.proposition8",
        "ch8.fixedpoint.proposition9",
        "ch8.fixedpoint.proposition10",
        "ch8.lemmas.lemma13",
        "ch8.gas.theorem13.proof.nonexpansive",
        "ch8.gas.theorem13.proof.block-contraction",
        "ch8.gas.theorem13.proof.margin",
        "ch8.gas.theorem13.proof.unique-fixed-point",
    ),
    hypotheses=HYP, relations=[R_TRAJ],
    checks=[Fuzzed(R_ATTR, QUAD), Fuzzed(R_STAB, QUAD), Computed(check_theorem13, trust="exact rational arithmetic and Arb balls, hypothesis cases")],
    title="Theorem 13: GAS of sequential-cost gradient descent on quadratic costs.", notes="As stated.",
)


# ---- proof: ||I - mu A|| = 1 - mu lambda_min in [0, 1] -----------------------------------------------------------
@st.composite
def _one(draw: Any) -> dict[str, Any]:
    d = draw(GS.quadratic_inputs(L=(1, 1), periods=(1, 1)))
    return {"As": d["As"][:1], "cs": d["cs"][:1], "L": 1}


@guarded
def _nonexp(b: Any, inputs: Mapping[str, Any]) -> Measure:
    pr = G.quadratic(inputs)
    A, mu = pr.As[0], pr.mus[0]
    lm = G.lmin(A)
    v = 1 - mu * lm
    nrm = G.norm_sq(pr.maps[0])
    dev = nrm - v * v
    if dev != 0:
        return Measure(margin=-abs(dev), test=">=0", quantities={"||I - mu A||^2": nrm, "(1 - mu lambda_min)^2": v * v})
    return Measure(margin=min(v, 1 - v), test=">=0", quantities={"||I - mu A||": v}, scale=1.0)


R_NONEXP = Relation(
    "theorem13-norm",
    "(8.12) implies ||I - mu_k A_k|| = 1 - mu_k lambda_min(A_k) in [0, 1]",
    _nonexp,
    trust="exact rational arithmetic (rational spectra)",
)
lam, lmn, lmx, mu = sp.symbols("lam lambda_min lambda_max mu", real=True)
SCALAR = chain(
    "theorem13-norm-scalar",
    "each eigenvalue 1 - mu lam of I - mu A, lambda_min <= lam <= lambda_max, 0 <= mu <= 1/lambda_max",
    (lam, lmn, lmx, mu),
    (
        ("lambda_max > 0 (A != 0)", lmx > 0),
        ("0 <= lambda_min", lmn >= 0),
        ("lambda_min <= lam", lmn <= lam),
        ("lam <= lambda_max", lam <= lmx),
        ("mu >= 0", mu >= 0),
        ("(8.12) mu <= 1/lambda_max", mu <= 1 / lmx),
    ),
    [sp.Integer(0), 1 - mu * lam, 1 - mu * lmn, sp.Integer(1)],
    ["<=", "<=", "<="],
)


@st.composite
def _scalars(draw: Any) -> dict[str, Any]:
    lx = draw(S.positive(-6, 6))
    ln = lx * draw(S.unit(closed=True))
    la = ln + (lx - ln) * draw(S.unit(closed=True))
    return {"lam": la, "lambda_min": ln, "lambda_max": lx, "mu": draw(S.unit(closed=True)) / lx}


def check_t13_nonexpansive(ctx: Any) -> Any:
    r"""Fuzzed A_k in N^n \ {0} (rational spectra, singular ones included) and mu_k = c_k / lambda_max(A_k), c_k in [0, 1] with the boundary: ||I - mu A||^2 = (1 - mu lambda_min)^2 and 1 - mu lambda_min in [0, 1], exactly; z3 proves the scalar core (every eigenvalue 1 - mu lam of I - mu A lies in [0, 1 - mu lambda_min] within [0, 1]), the division 1/lambda_max guarded by lambda_max > 0."""
    for s in SCALAR:
        yield from prove_and_fuzz(ctx, s, _scalars(), lemma=True, examples=ctx.budget.scaled(10, 100, 1000))


claim(
    "ch8.gas.theorem13.proof.nonexpansive", **PROOF, equations=("(8.12)",), kind="proof step", form="inequality",
    statement="Since (8.12) implies that ||I - mu_k A_k|| = 1 - mu_k lambda_min(A_k) in [0, 1], it follows that, for all "
    "x, y in R^n, ||f_k(x) - f_k(y)|| <= ||I - mu_k A_k|| ||x - y|| <= ||x - y||, and thus (f_k) is nonexpansive.",
    hypotheses=[G.only(h, R_NONEXP) for h in (G.H_A4, G.H_812)], relations=[s.relation() for s in SCALAR],
    checks=[Fuzzed(R_NONEXP, _one()), Computed(check_t13_nonexpansive, trust="exact rational arithmetic, hypothesis cases; z3 (the scalar core, a reduction)")],
    title="Theorem 13's proof: the norm of an error map under (8.12).",
)


# ---- proof: block contraction of F_k ---------------------------------------------------------------------------------
@st.composite
def _block_xy(draw: Any) -> dict[str, Any]:
    d = draw(QUAD)
    n = len(d["As"][0])
    return {
        **d,
        "x": draw(S.row(n, scale_exp=3)),
        "y": draw(S.row(n, scale_exp=3)),
        "x_star": draw(S.row(n, scale_exp=2)),
    }


@guarded
def _block(b: Any, inputs: Mapping[str, Any]) -> Measure:
    pr = G.quadratic(inputs)
    xs, x, y = qvec(inputs["x_star"]), qvec(inputs["x"]), qvec(inputs["y"])
    ex = G.exact_of(b)
    items, dev = [], flint.fmpq(0)
    for U, P in zip(pr.block_ranges(), pr.block_products()):
        Fx, Fy = x, y
        for k in U:  # F_k = f_{max U} o ... o f_{min U}, each f the step (8.5)
            A = pr.As[k]
            Fx, Fy = G.grad_step(Fx, A, A * xs, pr.mus[k]), G.grad_step(Fy, A, A * xs, pr.mus[k])
        d = G.sub(G.sub(Fx, Fy), G.mul(P, x - y))  # F_k(x) - F_k(y) = [prod (I - mu_j A_j)](x - y)
        dev = dev + G.norm_sq(d, exact=True) if not G.is_ball(d) else dev
        q = G.norm_sq(P, exact=ex)
        items += [q * G.sq(x - y) - G.norm_sq(G.sub(Fx, Fy), exact=True), 1 - q]
    if dev != 0:
        return Measure(margin=-dev, test=">=0", quantities={"deviation from the product": dev})
    return Measure(margin=rmin(items), test=">=0", quantities={"blocks": len(items) // 2})


R_BLOCK = Relation(
    "theorem13-block-contraction",
    "||F_k(x) - F_k(y)|| = ||[prod_{j in U_k} (I_n - mu_j A_j)](x - y)|| <= q_k ||x - y||, and q_k in [0, 1]",
    _block,
    trust=TRUST,
)


claim(
    "ch8.gas.theorem13.proof.block-contraction", **PROOF, equations=("(8.11)",), kind="proof step",
    form="inequality",
    statement="Using (8.11), it follows that, for all k in N_0, ||F_k(x) - F_k(y)|| = ||[prod_{j in U_k} (I_n - mu_j "
    "A_j)](x - y)|| <= q_k ||x - y||. Finally, ||I_n - mu_k A_k|| <= 1 implies that q_k in [0, 1].",
    hypotheses=HYP, checks=[Fuzzed(R_BLOCK, _block_xy())], title="Theorem 13's proof: each F_k contracts by q_k.",
    notes="""Periodic quadratic data as for Theorem 13 and points x, y (1e-3 to 1e3): F_k computed by composing (8.5) over the block equals the block product applied to x - y, within q_k, q_k <= 1.

    The display writes J_k for U_k.""",
)


# ---- proof: 1 - limsup q_k in (0, 1) ------------------------------------------------------------------------------------
def _margin(closed: bool):
    @guarded
    def fn(b: Any, inputs: Mapping[str, Any]) -> Measure:
        pr = G.quadratic(inputs)
        top = rmax(G.norm_sq(P, exact=G.exact_of(b)) for P in pr.block_products())  # limsup q_k^2
        # 1 - limsup q_k in (0, 1)  iff  0 < limsup q_k < 1; in (0, 1]  iff  0 <= limsup q_k < 1
        m = 1 - top if closed else rmin([1 - top, top])
        return Measure(margin=m, test=">0" if not closed else ">0", quantities={"limsup q_k^2": top}, scale=1.0)

    return fn


R_MARGIN = Relation(
    "theorem13-margin",
    "1 - limsup q_k in (0, 1), i.e. 0 < limsup q_k < 1",
    _margin(False),
    trust=TRUST,
)
R_MARGIN_C = Relation("theorem13-margin-corrected", "1 - limsup q_k in (0, 1]", _margin(True), trust=TRUST)
IDENTITY = {"As": [[[1, 0], [0, 1]]], "cs": [Fraction(1)], "L": 1}


claim(
    "ch8.gas.theorem13.proof.margin", **PROOF, kind="proof step", form="inequality",
    statement="Next, since (mu_k A_k) is weakly ultimately positive, it follows that Lemma 13 holds, and thus (13) "
    "implies that 1 - limsup q_k in (0, 1). Hence, let alpha in (0, 1 - limsup q_k).",
    hypotheses=HYP,
    checks=[Given(R_MARGIN, IDENTITY, "A_k = I_2, mu_k = 1 (the (8.12) boundary), U_k = {k}"), Fuzzed(R_MARGIN, QUAD)],
    title="Theorem 13's proof: the margin 1 - limsup q_k.",
    notes="""A_k = I_2 with mu_k = 1 (inside every hypothesis: A4, (8.12) at its boundary, mu_k A_k = I weakly ultimately positive), and fuzzed periodic data: 0 < limsup q_k < 1.

    When mu_k A_k = I (or any block product vanishes), q_k = 0 and 1 - limsup q_k = 1 is not in (0, 1); the interval is (0, 1], and alpha in (0, 1 - limsup q_k) still exists.  '(13)' refers to Lemma 13.  The next paragraph calls q~_k a nonexpansion coefficient of f_k; it is one of F_k.""",
)


claim(
    "ch8.gas.theorem13.proof.margin.corrected", **PROOF, kind="proof step", form="inequality",
    statement="Corrected: 1 - limsup q_k in (0, 1].", corrects="ch8.gas.theorem13.proof.margin",
    uses=("ch8.lemmas.lemma13",), hypotheses=HYP,
    checks=[Given(R_MARGIN_C, IDENTITY, "A_k = I_2, mu_k = 1"), Fuzzed(R_MARGIN_C, QUAD)],
    title="Theorem 13's proof: 1 - limsup q_k in (0, 1].",
)


# ---- proof: x* is the unique fixed point of (f_k) ------------------------------------------------------------------------
@guarded
def _fix(b: Any, inputs: Mapping[str, Any]) -> Measure:
    pr = G.quadratic(inputs)
    # Fix[(f_k)] = {x : mu_k grad J_k(x) = 0 for all k} = x* + cap_{k : mu_k > 0} N(A_k)
    active = [A for A, m in zip(pr.As, pr.mus) if m != 0]
    dim = pr.n if not active else G.nullity(G.stack(active))
    return Measure(margin=flint.fmpq(dim), test="==0", quantities={"dim Fix[(f_k)]": dim})


R_FIX = Relation(
    "theorem13-unique-fixed-point",
    "x* is the only fixed point of (f_k): the N(A_k) of the steps with mu_k > 0 meet in {0}",
    _fix,
    trust="exact rational arithmetic (ranks)",
)


@hypothesis("A1 with A2 (the sequence's costs): the N(A_k) meet in {0}", "exact rank of the stacked A_k")
def H_A1(b: Any, inputs: Mapping[str, Any]) -> bool:
    try:
        pr = G.quadratic(inputs)
    except Outside:
        return False
    return G.nullity(G.stack(pr.As)) == 0


@st.composite
def _zero_steps(draw: Any) -> dict[str, Any]:
    """A1-A4 and (8.12), with mu_k = 0 (c_k = 0) on some steps: the costs that pin x* may get no step."""
    d = draw(QUAD)
    cs = [c if draw(st.booleans()) else Fraction(0) for c in d["cs"]]
    return {**d, "cs": cs}


ZERO_GIVEN = {"As": [[[1, 0], [0, 0]], [[0, 0], [0, 1]]], "cs": [Fraction(1), Fraction(0)], "L": 2}
R_FIX_A1 = Relation("theorem13-unique-fixed-point-from-A1", "A1 alone: " + R_FIX.text, _fix, trust=R_FIX.trust)


claim(
    "ch8.gas.theorem13.proof.unique-fixed-point", **PROOF, kind="proof step", form="statement",
    statement="From A1, it follows that x* is the unique fixed point of (f_k).",
    reading="The statement is decided under the theorem's hypotheses (weak ultimate positivity included); the "
    "justification 'from A1' on A1-A4 and (8.12) alone.",
    hypotheses=[G.H_PARTITION, G.H_A4, G.H_812, G.only(G.H_WUP, R_FIX), G.only(H_A1, R_FIX_A1)],
    checks=[
        Fuzzed(R_FIX, QUAD),
        Given(R_FIX_A1, ZERO_GIVEN, "A_0 = diag(1, 0), A_1 = diag(0, 1), mu_0 = 1, mu_1 = 0", role="justification"),
        Fuzzed(R_FIX_A1, _zero_steps(), role="justification"),
    ],
    title="Theorem 13's proof: the fixed points of (f_k).",
    notes="""As stated.

    Statement: on the periodic data of Theorem 13 the steps with mu_k > 0 pin x* (exact ranks).  Justification: A1-A4 and (8.12) with mu_k = 0 allowed -- A_0 = diag(1, 0), A_1 = diag(0, 1), mu_1 = 0 satisfies A1, yet every x* + t e_2 is a fixed point of every f_k.

    (8.12) allows mu_k = 0, and f_k is then the identity: Fix[(f_k)] is x* plus the intersection of the N(A_k) over the steps with mu_k > 0, which A1 does not control.  Weak ultimate positivity of (mu_k A_k) does, so the conclusion holds for another reason than the one given.""",
)


# ---- the note after Theorem 13 ---------------------------------------------------------------------------------------------
@st.composite
def _note(draw: Any) -> dict[str, Any]:
    d = draw(QUAD)
    n = len(d["As"][0])
    x0 = qvec(draw(S.row(n, scale_exp=2)))
    return {**d, "bs": [[-r[0] for r in to_fractions(qmat(A) * x0)] for A in d["As"]]}


@hypothesis(
    "cap_{k >= 0} [-A_k^+ b_k + N(A_k)] != {} (b_k in R(A_k))",
    "the stacked system A_k x = -b_k is consistent (exact)",
)
def H_NONEMPTY(b: Any, inputs: Mapping[str, Any]) -> bool:
    As = [qmat(A) for A in inputs["As"]]
    bs = [qvec(v) for v in inputs["bs"]]
    return G.solution_set(G.stack(As), G.stack([-v for v in bs]))[0] is not None


@guarded
def _note_rel(b: Any, inputs: Mapping[str, Any]) -> Measure:
    As = [qmat(A) for A in inputs["As"]]
    bs = [qvec(v) for v in inputs["bs"]]
    x, N = G.solution_set(G.stack(As), G.stack([-v for v in bs]))
    return Measure(margin=flint.fmpq(len(N)), test="==0", quantities={"dim of the intersection": len(N)})


R_NOTE = Relation(
    "theorem13-note",
    "(8.12), weak ultimate positivity and a nonempty intersection of the -A_k^+ b_k + N(A_k): the intersection is one "
    "point (the GAS equilibrium by Theorem 13)",
    _note_rel,
    trust="exact rational arithmetic (row reduction)",
)


claim(
    "ch8.gas.theorem13.note", **SEC, equations=("(8.12)",), kind="remark", form="statement",
    statement="Note that Theorem 13 combined with the uniqueness of the universal fixed point in Proposition 8 implies "
    "that if (mu_k) satisfies (8.12), (mu_k A_k) is weakly ultimately positive, and cap_{k >= 0} [-A_k^+ b_k + N(A_k)] "
    "!= {}, then, moreover, |cap_{k >= 0} [-A_k^+ b_k + N(A_k)]| = 1 and x* in cap_{k >= 0} [-A_k^+ b_k + N(A_k)] is "
    "the GAS equilibrium of (8.5)-(8.6).",
    uses=("ch8.gas.theorem13", "ch8.fixedpoint.proposition8"), hypotheses=[*HYP, H_NONEMPTY],
    checks=[Fuzzed(R_NOTE, _note())],
    title="The note after Theorem 13: a nonempty intersection of minimiser sets is a point.",
    notes="Periodic quadratic data as for Theorem 13 with b_k = -A_k x_0 (a nonempty intersection): the intersection has dimension 0, exactly.",
)

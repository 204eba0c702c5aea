"""Chapter 8, section 8.3: fixed-point theory -- nonexpansive maps, Definition 13, Propositions 8-10
((8.9)-(8.11)).

The metric space is ``R^n`` with the Euclidean distance.  The maps are nonexpansive with a common
fixed point ``p`` and stated coefficients ``q_k in (0, 1]``, exactly rational and not all linear:
``f_k(x) = p + q_k clip_r(O_k (x - p))`` with ``O_k`` a rational orthogonal matrix (Cayley
transform; an isometry) and ``clip_r`` the projection onto the box ``[-r, r]^n`` (nonexpansive,
fixing 0).  Squared distances are compared, so every relation is decided in exact rationals.
Limits are decided in their finite forms: the bound of Proposition 8 at every step of a prefix,
the uniqueness of the fixed point on periodic coefficients (whose product tends to 0), and for
Proposition 10 the subsequence identity and the monotonicity that carry the limit of (F_k) to
(f_k).
"""

from __future__ import annotations

from collections.abc import Mapping
from fractions import Fraction
from typing import Any

import flint
import sympy as sp
from hypothesis import strategies as st

from oracles import exact_strategies as S
from oracles.numerics.exact import qmat, qvec
from theorems.engine.claims import Measure, Relation, claim, hypothesis
from theorems.engine.fuzz import fuzz
from theorems.engine.sources import Computed, Fuzzed, reduction
from theorems.maths.limits import prove_limit
from theorems.maths.sequences import rational_orthogonal
from theorems.thesis.ch8 import _sgd as G
from theorems.thesis.common.problems import Outside, guarded

SEC = {"chapter": 8, "section": "8.3"}
TRUST = "exact rational arithmetic (squared Euclidean distances)"


# ---- nonexpansive maps with a common fixed point ---------------------------------------------------------------------
def _clip(v: flint.fmpq_mat, r: flint.fmpq) -> flint.fmpq_mat:
    out = flint.fmpq_mat(v.nrows(), 1)
    for i in range(v.nrows()):
        out[i, 0] = max(-r, min(r, v[i, 0]))
    return out


class _Maps:
    """The maps ``f_k(x) = p + q_k clip_r(O_k (x - p))`` of the inputs (``p``, ``qs``, ``skews``, ``r``)."""

    def __init__(self, inputs: Mapping[str, Any]):
        self.p = qvec(inputs["p"])
        self.n = self.p.nrows()
        self.qs = [G.fq(q) for q in inputs["qs"]]
        self.r = G.fq(inputs["r"])
        self.O = [qmat(rational_orthogonal(list(s), self.n)) for s in inputs["skews"]]
        if len(self.O) != len(self.qs) or not self.qs:
            raise Outside("one map per coefficient")

    def __call__(self, k: int, x: flint.fmpq_mat) -> flint.fmpq_mat:
        j = k % len(self.qs)
        return self.p + _clip(self.O[j] * (x - self.p), self.r) * self.qs[j]

    def q(self, k: int) -> flint.fmpq:
        return self.qs[k % len(self.qs)]


@hypothesis(
    "f_k nonexpansive with coefficient q_k in (0, 1] and fixed point p",
    "q_k in (0, 1], box radius r > 0 (f_k(p) = p, ||f_k(x) - f_k(y)|| <= q_k ||x - y|| by construction)",
)
def H_NONEXP(b: Any, inputs: Mapping[str, Any]) -> bool:
    return all(0 < G.fq(q) <= 1 for q in inputs["qs"]) and G.fq(inputs["r"]) > 0


def _maps(n_rng: tuple[int, int] = (1, 3), K: tuple[int, int] = (1, 8), q_one: bool = False, horizon: int = 24) -> Any:
    @st.composite
    def build(draw: Any) -> dict[str, Any]:
        n = draw(st.integers(*n_rng))
        T = draw(st.integers(*K))
        q = st.just(Fraction(1)) if q_one else st.one_of(st.just(Fraction(1)), S.interval(0, 1, hi_closed=True))
        return {
            "p": draw(S.row(n, scale_exp=2)),
            "x0": draw(S.row(n, scale_exp=3)),
            "y0": draw(S.row(n, scale_exp=3)),
            "qs": [draw(q) for _ in range(T)],
            "skews": [
                draw(st.lists(st.integers(-3, 3), min_size=n * (n - 1) // 2, max_size=n * (n - 1) // 2))
                for _ in range(T)
            ],
            "r": draw(st.one_of(S.positive(-2, 3), st.just(Fraction(10**6)))),
            "horizon": draw(st.one_of(st.integers(1, horizon), st.just(horizon))),
        }

    return build()


@guarded
def _prop8(b: Any, inputs: Mapping[str, Any]) -> Measure:
    f = _Maps(inputs)
    x = qvec(inputs["x0"])
    d0 = G.sq(x - f.p)
    prod, worst, at = flint.fmpq(1), None, 0
    for k in range(int(Fraction(inputs["horizon"]))):
        x = f(k, x)
        prod *= f.q(k)
        m = prod * prod * d0 - G.sq(x - f.p)  # d(x_{k+1}, p)^2 <= (prod_{l <= k} q_l)^2 d(x_0, p)^2
        if worst is None or m < worst:
            worst, at = m, k + 1
    return Measure(margin=worst, test=">=0", quantities={"step": at, "d(x_0, p)^2": d0}, scale=float(d0) or 1.0)


R_P8 = Relation(
    "prop8-bound",
    "d(x_k, p) <= (prod_{l=0}^{k-1} q_l) d(x_0, p) at every step of the prefix (the finite form of Proposition 8)",
    _prop8,
    trust=TRUST,
)


@guarded
def _prop8_unique(b: Any, inputs: Mapping[str, Any]) -> Measure:
    f = _Maps(inputs)
    pp = qvec(inputs["y0"])
    if pp == f.p:
        raise Outside("p' != p")
    moved = max(G.sq(f(k, pp) - pp) for k in range(len(f.qs)))  # some f_k moves p'
    return Measure(margin=moved, test=">0", quantities={"max_k ||f_k(p') - p'||^2": moved})


R_P8U = Relation(
    "prop8-unique",
    "with prod q_k = 0 (periodic coefficients, one of them < 1): no p' != p is a fixed point of every f_k",
    _prop8_unique,
    trust=TRUST,
)


@hypothesis(
    "prod_{k >= 0} q_k = 0", "periodic coefficients with one q_k < 1 (their product over m periods is Q^m -> 0)"
)
def H_PROD0(b: Any, inputs: Mapping[str, Any]) -> bool:
    return any(G.fq(q) < 1 for q in inputs["qs"])


qq, mm = sp.symbols("t m", positive=True)


def _qlim(b: Any, inputs: Mapping[str, Any]) -> Measure:
    Q = sp.Rational(Fraction(inputs["Q"]).numerator, Fraction(inputs["Q"]).denominator)
    L = sp.limit(Q**mm, mm, sp.oo)
    return Measure(margin=flint.fmpq(0 if L == 0 else 1), test="==0", quantities={"limit": sp.sstr(L)})


R_QLIM = Relation("prop8-product-limit", "lim_{m -> oo} Q^m = 0 for 0 < Q < 1", _qlim, trust="sympy exact limit")


def check_proposition8(ctx: Any) -> Any:
    """Fuzzed maps f_k(x) = p + q_k clip_r(O_k (x - p)) (n <= 3, q_k in (0, 1] including 1, rational rotations, boxes from 1e-2 to 1e6, up to 24 steps at the quick budget, 60 at the standard, 200 at the deep): d(x_k, p)^2 <= (prod q)^2 d(x_0, p)^2 at every step, and uniqueness of p for periodic q with a factor < 1; sympy: Q^m -> 0."""
    H = ctx.budget.scaled(24, 60, 200)
    yield fuzz(
        ctx, R_P8, _maps(horizon=H), statement=R_P8.name, shrink_steps=ctx.budget.shrink_steps, note=f"up to {H} steps"
    )
    yield fuzz(ctx, R_QLIM, st.fixed_dictionaries({"Q": S.interval(0, 1)}), statement=R_QLIM.name, examples=6)
    yield reduction(
        prove_limit(
            R_QLIM.name, R_QLIM.text, (1 / (1 + qq)) ** mm, mm, sp.Integer(0), assumptions="Q = 1/(1 + t), t > 0"
        ),
        "the product of periodic coefficients",
    )


claim(
    "ch8.fixedpoint.proposition8", **SEC, label="Proposition 8", kind="proposition", form="limit",
    statement="For all k in N_0, let f_k: M -> M be nonexpansive with nonexpansion coefficient q_k. Let x_0 in M, define "
    "x_{k+1} = f_k(x_k), and assume that p is a fixed point of (f_k). Then lim d(x_k, p) <= (prod_{k=0}^oo q_k) "
    "d(x_0, p), and, furthermore, if prod q_k = 0, then p is the only fixed point of (f_k) and lim x_k = p.",
    reading="The limit exists: d(x_k, p) is nonincreasing.  Decided in finite forms on (R^n, Euclidean distance): the "
    "bound at every step of a prefix (so the limit is at most the infinite product), and, for periodic coefficients "
    "whose product tends to 0, that no other point is fixed by every f_k.",
    hypotheses=[G.only(H_NONEXP, R_P8, R_P8U)], relations=[R_QLIM, R_P8],
    checks=[*[Fuzzed(R_P8U, _maps(K=(1, 4)).filter(lambda d: any(q < 1 for q in d["qs"])))], Computed(check_proposition8, trust="exact rational arithmetic, hypothesis cases; sympy limit")],
    title="Proposition 8: the product of the nonexpansion coefficients bounds the distance to p.",
    notes="As stated.",
)


# ---- Proposition 9 ---------------------------------------------------------------------------------------------------
@guarded
def _prop9(b: Any, inputs: Mapping[str, Any]) -> Measure:
    f = _Maps(inputs)
    x = qvec(inputs["x0"])
    d0 = G.sq(x - f.p)
    worst = None
    for k in range(int(Fraction(inputs["horizon"]))):
        x = f(k, x)
        m = d0 - G.sq(x - f.p)
        worst = m if worst is None or m < worst else worst
    return Measure(margin=worst, test=">=0", quantities={"d(x_0, p)^2": d0}, scale=float(d0) or 1.0)


R_P9 = Relation(
    "prop9-stable",
    "d(x_k, p) <= d(x_0, p) for every k of the prefix: x_0 in B_eps(p) stays in B_eps(p) (Lyapunov stability of (8.9)-(8.10))",
    _prop9,
    trust=TRUST,
)


def check_proposition9(ctx: Any) -> Any:
    """As for Proposition 8, and with every q_k = 1 (rotations and box projections, no contraction)."""
    H = ctx.budget.scaled(24, 60, 200)
    for q_one in (False, True):
        yield fuzz(
            ctx,
            R_P9,
            _maps(q_one=q_one, horizon=H),
            statement=R_P9.name,
            shrink_steps=ctx.budget.shrink_steps,
            note=f"up to {H} steps" + (", every q_k = 1" if q_one else ""),
        )


claim(
    "ch8.fixedpoint.proposition9", **SEC, label="Proposition 9", equations=("(8.9)", "(8.10)"), kind="proposition",
    form="statement",
    statement="Let (f_k) be a sequence of nonexpansive functions on (M, d) with fixed point p. Then p is a Lyapunov stable "
    "equilibrium of the system x_{k+1} = f_k(x_k) (8.9), x_0 in M (8.10).",
    reading="Decided in its finite form: d(x_k, p) <= d(x_0, p) on prefixes, with coefficients q_k = 1 (isometries, no "
    "contraction) included.",
    hypotheses=[H_NONEXP], relations=[R_P9],
    checks=[Computed(check_proposition9, trust="exact rational arithmetic, hypothesis cases")],
    title="Proposition 9: nonexpansive maps with a common fixed point are Lyapunov stable.",
    notes="""As stated.

    The proof writes d(f_{k-1}(x_{k-1}), f_k(p)); f_{k-1}(p) is meant (equal, p being fixed by every map).""",
)


# ---- Proposition 10 --------------------------------------------------------------------------------------------------
def _partition(inputs: Mapping[str, Any], K: int) -> list[range]:
    sizes = [int(Fraction(s)) for s in inputs["sizes"]]
    if any(s < 1 for s in sizes):
        raise Outside("bounded intervals {n, ..., n + m}: sizes >= 1")
    out, start = [], 0
    for s in sizes:
        if start >= K:
            break
        out.append(range(start, min(start + s, K)))
        start += s
    return out


def _bip(K: tuple[int, int] = (4, 20)) -> Any:
    @st.composite
    def build(draw: Any) -> dict[str, Any]:
        base = draw(_maps(K=(1, 6)))
        kind = draw(st.sampled_from(["growing", "random", "ones"]))
        if kind == "growing":  # 1, 2, 3, ...: bounded but not uniformly bounded
            sizes = list(range(1, 8))
        elif kind == "ones":
            sizes = [1] * 30
        else:
            sizes = draw(st.lists(st.integers(1, 5), min_size=8, max_size=12))
        return {**base, "sizes": sizes, "horizon": draw(st.integers(*K))}

    return build()


def _F(f: _Maps, U: range, x: flint.fmpq_mat) -> flint.fmpq_mat:
    """(8.11) F_k = f_{max U_k} o ... o f_{min U_k}."""
    for j in U:
        x = f(j, x)
    return x


@guarded
def _prop10(b: Any, inputs: Mapping[str, Any]) -> Measure:
    f = _Maps(inputs)
    K = int(Fraction(inputs["horizon"]))
    Us = _partition(inputs, K)
    x, y = qvec(inputs["x0"]), qvec(inputs["y0"])
    dev = flint.fmpq(0)
    slack = None
    xs = [x]
    for k in range(K):
        xs.append(f(k, xs[-1]))
    z = x
    for U in Us:
        q = flint.fmpq(1)
        for j in U:
            q *= f.q(j)
        Fz, Fy, Fp = _F(f, U, z), _F(f, U, y), _F(f, U, f.p)
        dev += G.sq(Fp - f.p)  # (i) p is a fixed point of (F_k)
        m = q * q * G.sq(z - y) - G.sq(Fz - Fy)  # (ii) F_k nonexpansive with coefficient prod_{U_k} q_j
        slack = m if slack is None or m < slack else slack
        z, y = Fz, Fy
        dev += G.sq(z - xs[U[-1] + 1])  # (iii) (z_k) is the subsequence x_{max U_k + 1} of (x_k)
    for m_ in range(1, len(xs)):  # (iii) d(x_m, p) <= d(x_M, p) for m > M: the tail follows the subsequence
        d1, d2 = G.sq(xs[m_] - f.p), G.sq(xs[m_ - 1] - f.p)
        mono = d2 - d1
        slack = mono if slack is None or mono < slack else slack
    if dev != 0:
        return Measure(margin=-dev, test=">=0", quantities={"deviation (i), (iii)": dev})
    return Measure(margin=slack, test=">=0", quantities={"blocks": len(Us), "deviation (i), (iii)": dev})


R_P10 = Relation(
    "prop10-finite",
    "(i) F_k(p) = p; (ii) d(F_k x, F_k y) <= (prod_{j in U_k} q_j) d(x, y); (iii) the iterates of (F_k) are the "
    "subsequence x_{max U_k + 1} and d(x_m, p) is nonincreasing, so both sequences have the same limit",
    _prop10,
    trust=TRUST,
)


claim(
    "ch8.fixedpoint.proposition10", **SEC, label="Proposition 10", equations=("(8.11)",), kind="proposition",
    form="statement",
    statement="Let (f_k) be a sequence of nonexpansive functions on (M, d) with fixed point p, let (U_k) be a bounded "
    "interval partition of N_0, and define F_k = f_{max U_k} o ... o f_{min U_k} (8.11). Then i) p is a fixed point of "
    "(F_k); ii) (F_k) is nonexpansive; iii) for all x in M, lim F_k o ... o F_0(x) = p iff lim f_k o ... o f_0(x) = p.",
    reading="(U_k) enumerates the intervals in increasing order (min U_{k+1} = max U_k + 1), as the proof's 'subsequence' "
    "needs; (iii) is decided through the two facts its proof rests on, on finite prefixes.",
    hypotheses=[H_NONEXP], checks=[Fuzzed(R_P10, _bip())],
    title="Proposition 10 (8.11): composing nonexpansive maps over a bounded interval partition.",
    notes="""As stated.

    Fuzzed maps as for Proposition 8 over partitions with blocks of sizes 1, 2, 3, ... (bounded, not uniformly), random sizes up to 5, and singletons: (i), (ii) and the subsequence identity and monotonicity of (iii), exactly.

    The proof defines (y_k) and then uses (z_k); it writes f_m^{n_m} o ... o f_M^{n_M} for the composition of the maps between M and m.""",
)

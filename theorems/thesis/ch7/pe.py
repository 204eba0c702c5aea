"""Chapter 7, section 7.4.2: Definition 7 (PE), Theorem 9 with its proof, Proposition 5 with its proof,
and Example 1 (``S_k = 1/(k+1)`` is GAS but not PE) with the steps of its argument.

Statements about every PE sequence are fuzzed on prefixes inside Definition 7 (windows of ``N + 1``
steps all ``>= alpha I``, decided exactly; ``alpha`` at the smallest window bound, n = 1..3, tiny
weights).  Example 1's sequence is a family of :mod:`oracles.excitation`: its classes come from
kernel-verified certificates (proofs for every ``k``), quick-checked on the exact prefix.
"""

from __future__ import annotations

from collections.abc import Mapping
from fractions import Fraction
from typing import Any

import flint
import sympy as sp
from hypothesis import strategies as st

from oracles.numerics.exact import lam_max, lam_min, rmin, to_fmpq
from theorems.engine.claims import Hypothesis, Measure, Relation, claim
from theorems.engine.fuzz import fuzz
from theorems.engine.sources import Computed, Fuzzed, Given
from theorems.maths.limits import prove_limit
from theorems.thesis.ch7._excitation import (
    FUZZ_TRUST,
    H_P0,
    H_PE,
    H_PSD,
    PE_REACH,
    Certified,
    as_mats,
    col,
    eye,
    fl,
    horizon,
    mat,
    partial,
    pe_cases,
    rls_path,
    scalar_spec,
    spd,
    sqn,
    uniform_relation,
    window,
)

SEC = {"chapter": 7, "section": "7.4.2"}
HARMONIC = scalar_spec("harmonic", "S_k = 1/(k+1)", p=1)


@st.composite
def _pe_rls(draw: Any, steps: int = 12) -> dict[str, Any]:
    case = draw(pe_cases(length=(2, max(steps, 12))))
    n = len(case["S"][0])
    th = [Fraction(draw(st.integers(-3, 3))) for _ in range(n)]
    if not any(th):
        th[0] = Fraction(1)
    return {**case, "P0": draw(spd(n)), "theta": th, "k0": draw(st.integers(0, len(case["S"]) - 1))}


PE_RLS = _pe_rls()
REACH = (
    "prefixes inside Definition 7 (n = 1..3, windows N = n - 1..n + 3, alpha at the smallest window bound, halved or "
    "1/1000 of it, weights 2^-8..2^8); P_0 of condition up to 2^24; horizons of 12 (quick), 60 (standard), 120 (deep) steps"
)


# ---- Definition 7 -----------------------------------------------------------------------------------------
def _def7(b: Any, inputs: Mapping[str, Any]) -> Measure:
    S = as_mats(inputs)
    N, alpha = int(Fraction(inputs["N"])), Fraction(inputs["alpha"])
    n = S[0].nrows()
    a = to_fmpq(alpha)
    items = [lam_min(window(S, j, j + N + 1) - a * eye(n)) for j in range(len(S) - N - 1)]
    if not items:
        return Measure(outside="no window of N + 2 steps in the prefix")
    return Measure(margin=rmin(items), test=">=0", quantities={"N": N, "alpha": alpha, "windows": len(items)})


R_DEF7 = Relation(
    "pe-window-N+1",
    "a sequence PE with window N (Definition 7, N in N_0) is PE with window N + 1 >= 1 and the same alpha (so Definition "
    "7 and Definition 3 of chapter 4, which asks N >= 1, define the same class)",
    _def7,
    trust=FUZZ_TRUST,
)


claim(
    "ch7.pe.definition7", **SEC, label="Definition 7", kind="definition", form="well-formed",
    statement="(S_k) subset N^n is persistently exciting (PE) if there exist alpha > 0 and N in N_0 such that, for all "
    "j in N_0, sum_{i=0}^N S_{i+j} >= alpha I_n.",
    hypotheses=[H_PSD, H_PE], checks=[Fuzzed(R_DEF7, pe_cases())], title="Definition 7: PE, with N = 0 allowed.",
    notes="""The definition is well formed; N = 0 (which chapter 4's Definition 3 excludes) gives the same class: on fuzzed
    prefixes inside Definition 7 (n = 1..3, alpha at the smallest window bound), every window of N + 2 steps is >= alpha I.""",
)


# ---- Proposition 5 -----------------------------------------------------------------------------------------
def _prop5(b: Any, inputs: Mapping[str, Any], link: int = 0) -> Measure:
    S = as_mats(inputs)
    N, alpha = int(Fraction(inputs["N"])), Fraction(inputs["alpha"])
    a = to_fmpq(alpha)
    n = S[0].nrows()
    P = partial(S)
    items = []
    for k in range(len(S)):
        q = (k + 1) // (N + 1)
        lhs = q * a * eye(n)
        blocks = sum((window(S, j * (N + 1), j * (N + 1) + N) for j in range(q)), flint.fmpq_mat(n, n))
        head = window(S, 0, (N + 1) * q - 1) if q else flint.fmpq_mat(n, n)
        terms = {0: (lhs, P[k]), 1: (lhs, blocks), 2: (blocks, head), 3: (head, P[k])}
        lo, hi = terms[link]
        items.append(lam_min(hi - lo))
    return Measure(margin=rmin(items), test=">=0", quantities={"N": N, "alpha": alpha, "K": len(S)})


_P5_TEXT = {
    0: "sum_{i=0}^k S_i >= floor((k+1)/(N+1)) alpha I_n for every k (Proposition 5)",
    1: "floor((k+1)/(N+1)) alpha I_n <= sum_{j=0}^{floor((k+1)/(N+1))-1} sum_{i=0}^N S_{i+j(N+1)}",
    2: "sum_{j} sum_{i=0}^N S_{i+j(N+1)} <= sum_{i=0}^{(N+1) floor((k+1)/(N+1)) - 1} S_i",
    3: "sum_{i=0}^{(N+1) floor((k+1)/(N+1)) - 1} S_i <= sum_{i=0}^k S_i",
}
R_P5 = [
    Relation(
        "prop5" if i == 0 else f"prop5-link{i}",
        _P5_TEXT[i],
        (lambda i: lambda b, x: _prop5(b, x, i))(i),  # noqa: B023 - bound by the outer lambda
        trust=FUZZ_TRUST,
    )
    for i in range(4)
]


claim(
    "ch7.pe.proposition5", **SEC, label="Proposition 5", kind="proposition", form="inequality",
    statement="Let (S_k) subset N^n be PE. Then, for all k in N_0, sum_{i=0}^k S_i >= floor((k+1)/(N+1)) alpha I_n.",
    reading="N and alpha are the window and bound of Definition 7.", uses=("ch7.pe.proposition5.proof",),
    hypotheses=[H_PSD, H_PE], checks=[Fuzzed(R_P5[0], pe_cases(), note=PE_REACH)],
    title="Proposition 5: a PE sequence's partial sums grow linearly.",
    notes="""N and alpha those of Definition 7.

    Fuzzed prefixes inside Definition 7 (n = 1..3; alpha at the smallest window bound, halved or tiny), every k of the
    prefix, exactly.""",
)


claim(
    "ch7.pe.proposition5.proof", **SEC, label="Proposition 5", kind="proof step", form="inequality",
    statement="floor((k+1)/(N+1)) alpha I_n <= sum_{j=0}^{floor((k+1)/(N+1))-1} sum_{i=0}^N S_{i+j(N+1)} <= "
    "sum_{i=0}^{(N+1) floor((k+1)/(N+1))-1} S_i <= sum_{i=0}^k S_i.",
    hypotheses=[H_PSD, H_PE], checks=[Fuzzed(r, pe_cases(), note=PE_REACH) for r in R_P5[1:]],
    title="Proposition 5's chain, link by link.",
    notes="Each link fuzzed on prefixes inside Definition 7, every k, exactly (the middle link is an equality).",
)


# ---- Theorem 9 ---------------------------------------------------------------------------------------------
def _thm9(b: Any, inputs: Mapping[str, Any]) -> Measure:
    S = as_mats(inputs)
    N, alpha = int(Fraction(inputs["N"])), Fraction(inputs["alpha"])
    a = to_fmpq(alpha)
    P0inv = mat(inputs["P0"]).inv()
    th0 = col(inputs["theta"])
    ths, Ps = rls_path(P0inv, S, th0, 0)
    l0 = lam_min(P0inv)
    base = sqn(P0inv * th0)
    items = []
    for k in range(1, len(S) + 1):
        lower = l0 + (k // (N + 1)) * a  # lambda_min(P_k^{-1}) >= lambda_min(P_0^{-1}) + floor(k/(N+1)) alpha
        items.append(1 / lower - lam_max(Ps[k].inv()))  # i) lambda_max(P_k) <= 1 / lower -> 0
        items.append(base / (lower * lower) - sqn(ths[k]))  # ii) |theta~_k| <= |P_0^{-1} theta~_0| / lower -> 0
    return Measure(margin=rmin(items), test=">=0", quantities={"N": N, "alpha": alpha, "K": len(S)})


R_THM9 = Relation(
    "thm9-finite",
    "for PE (S_k): lambda_max(P_k) <= 1/(lambda_min(P_0^{-1}) + floor(k/(N+1)) alpha) (so P_k -> 0, i)) and |theta~_k| <= "
    "|P_0^{-1} theta~_0| / (lambda_min(P_0^{-1}) + floor(k/(N+1)) alpha) (so theta~_k -> 0 from every theta~_0, ii))",
    _thm9,
    trust=FUZZ_TRUST,
)
_c, _a, _N, _k = sp.symbols("c alpha N k", positive=True)


claim(
    "ch7.pe.theorem9", **SEC, label="Theorem 9", equations=("(7.9)", "(7.10)"), kind="theorem", form="statement",
    statement="Let (S_k) be PE, and, for all k in N_0, define P_k by (7.10). Then i) lim_{k -> inf} P_k = 0, and ii) "
    "(7.9)-(7.10) is GAS.",
    reading="GAS = Lyapunov stable (Definition 5 i), see ch7.pe.theorem9.proof.stability.corrected) and globally "
    "attractive; both limits in the finite form the proof's bounds give.",
    uses=("ch7.pe.proposition5", "ch7.pe.theorem9.proof.stability", "ch7.pe.theorem9.proof.attractivity"),
    hypotheses=[H_PSD, H_PE, H_P0], checks=[Fuzzed(R_THM9, lambda ctx: _pe_rls(horizon(ctx)), note=REACH)],
    title="Theorem 9: PE gives P_k -> 0 and GAS.",
    notes="""Finite forms of both limits.

    Fuzzed PE prefixes with P_0 of condition up to 2^24 and any theta~_0: both bounds at every k, exactly; the bounds
    tend to 0 as floor(k/(N+1)) alpha grows.""",
)


R_T9_STAB = uniform_relation(
    "uniform-bound-on-X-pe",
    "uniform Lyapunov stability of (7.9)-(7.10) for the PE sequence X (N = 1, alpha = 1, P_0 = I, n = 2): some C with "
    "|theta~_k| <= C |theta~_k0| for all k >= k_0 >= 0; the relation searches the stages of X for a growth above C",
)


def _h_C(b: Any, inputs: Mapping[str, Any]) -> bool:
    return Fraction(inputs["C"]) > 0


H_C = Hypothesis("C > 0", "a candidate bound C = eps / delta(eps) (eps = 1)", _h_C)


claim(
    "ch7.pe.theorem9.proof.stability", **SEC, label="Theorem 9", kind="proof step", form="statement",
    statement="... and the uniform Lyapunov stability of (7.9)-(7.10) follows from Proposition 4.",
    reading="Under Theorem 9's hypothesis (PE): uniform Lyapunov stability of (7.9)-(7.10).",
    uses=("ch7.rls.proposition4",), hypotheses=[H_C],
    checks=[Given(R_T9_STAB, {"C": 10**6}, "C = 10^6", instance=False)],
    title="Theorem 9's proof: uniform stability from Proposition 4 -- false even for PE sequences.",
    notes="""Under PE.

    The sequence X of ch7.rls.proposition4 is PE (every window of two steps contains some S_{2j-2} = T_j diag(1, 16^j)
    >= I, checked on the prefix used) and its one-step error growth exceeds any C (witness C = 10^6, stage 11).

    Finding: Proposition 4 fails for n >= 2 even under PE; GAS needs only Lyapunov stability, which holds
    (ch7.pe.theorem9.proof.stability.corrected).""",
)


def _stable_pe(b: Any, inputs: Mapping[str, Any]) -> Measure:
    S = as_mats(inputs)
    P0 = mat(inputs["P0"])
    k0 = int(Fraction(inputs["k0"]))
    th = col(inputs["theta"])
    ths, Ps = rls_path(P0.inv(), S, th, k0)
    lm = lam_max(P0)
    base = sqn(Ps[0] * th)
    if len(ths) < 2:
        return Measure(outside="no step after k_0")
    return Measure(
        margin=rmin(lm * lm * base - sqn(t) for t in ths[1:]),
        test=">=0",
        quantities={"k_0": k0, "max growth": max(fl(sqn(t)) / fl(sqn(th)) for t in ths[1:]) ** 0.5},
        scale=fl(lm * lm * base),
    )


R_STAB_PE = Relation(
    "lyapunov-stable-pe",
    "for PE (S_k), k >= k_0: |theta~_k| <= lambda_max(P_0) |P_{k_0}^{-1} theta~_{k_0}|, i.e. delta(k_0, eps) = eps / "
    "(lambda_max(P_0) lambda_max(P_{k_0}^{-1})) (Definition 5 i))",
    _stable_pe,
    trust=FUZZ_TRUST,
)


claim(
    "ch7.pe.theorem9.proof.stability.corrected", **SEC, label="Theorem 9", kind="proof step", form="statement",
    statement="Corrected: (7.9)-(7.10) is Lyapunov stable (Proposition 4 corrected), which is what GAS (Definition 5 "
    "iv)) requires.",
    corrects="ch7.pe.theorem9.proof.stability", uses=("ch7.rls.proposition4.corrected",),
    hypotheses=[H_PSD, H_PE, H_P0],
    checks=[
        Fuzzed(
            R_STAB_PE,
            lambda ctx: _pe_rls(horizon(ctx)),
            examples=lambda ctx: ctx.budget.scaled(80, 800, 8000),
            note=REACH,
        )
    ],
    title="Theorem 9's stability step with Lyapunov stability.",
    notes="Trajectories on PE prefixes from every start k_0, steered toward the largest growth.",
)


def _attr_identity(b: Any, inputs: Mapping[str, Any]) -> Measure:
    S = as_mats(inputs)
    P0inv = mat(inputs["P0"]).inv()
    k0 = int(Fraction(inputs["k0"]))
    th = col(inputs["theta"])
    ths, Ps = rls_path(P0inv, S, th, k0)
    tot = flint.fmpq(0)
    items = []
    for i, t in enumerate(ths):
        tot += sqn(t - Ps[i].inv() * Ps[0] * th)  # theta~_k = P_k P_{k_0}^{-1} theta~_{k_0}
        items.append(lam_max(Ps[i].inv()) ** 2 * sqn(Ps[0] * th) - sqn(t))  # |theta~_k| <= ||P_k|| |P_k0^-1 th|
    m = rmin(items)
    return Measure(margin=m - tot, test=">=0", quantities={"identity residual": tot})


R_ATTR = Relation(
    "theta~_k=P_k-P_k0^-1-theta~_k0",
    "theta~_k = P_k P_{k_0}^{-1} theta~_{k_0} (7.9), hence |theta~_k| <= ||P_k|| |P_{k_0}^{-1} theta~_{k_0}|: lim P_k = 0 "
    "implies lim theta~_k = 0",
    _attr_identity,
    trust=FUZZ_TRUST,
)


def _printed_implication(b: Any, inputs: Mapping[str, Any]) -> Measure:
    """S_k = v v^T for every k, P_0 = I (a solution of (7.9)-(7.10)): closed-form limits (exact)."""
    v = col(inputs["v"])
    th0 = col(inputs["theta0"])
    n = v.nrows()
    vv = sqn(v)
    Pinf = eye(n) - (v * v.transpose()) / vv  # lim (I + k v v^T)^{-1}
    th_inf = Pinf * th0  # lim theta~_k = lim P_k theta~_0
    lim_theta = sqn(th_inf)
    lim_P = sum((Pinf[i, j] ** 2 for i in range(n) for j in range(n)), flint.fmpq(0))
    # the implication "lim theta~_k = 0 => lim P_k = 0": fails iff lim theta~ = 0 and lim P != 0
    margin = lim_theta if lim_theta != 0 else -lim_P
    return Measure(margin=margin, test=">=0", quantities={"lim |theta~_k|^2": lim_theta, "lim |P_k|_F^2": lim_P})


def _h_v(b: Any, inputs: Mapping[str, Any]) -> bool:
    return sqn(col(inputs["v"])) != 0 and len(inputs["v"]) == len(inputs["theta0"]) >= 1


H_V = Hypothesis(
    "(7.9)-(7.10) data",
    "S_k = v v^T (v != 0) for every k, P_0 = I: the recursion the step derives from",
    _h_v,
    relations=("lim-theta~=0=>lim-P=0",),
)
R_PRINTED = Relation(
    "lim-theta~=0=>lim-P=0",
    "from (7.9): theta~_k = P_k P_{k_0}^{-1} theta~_{k_0}, and thus lim theta~_k = 0 implies lim P_k = 0 (on a solution "
    "of (7.9)-(7.10) with S_k = v v^T, whose limits are closed forms)",
    _printed_implication,
    trust="exact rational arithmetic on closed-form limits (P_k = (I + k v v^T)^{-1} -> I - v v^T / |v|^2)",
)


claim(
    "ch7.pe.theorem9.proof.attractivity", **SEC, label="Theorem 9", equations=("(7.9)",), kind="proof step",
    form="statement",
    statement="To prove attractivity, let k_0 in N_0 and theta_{k0} in R^n. From (7.9) it follows that theta~_k = P_k "
    "P_{k0}^{-1} theta_{k0} and thus lim_{k -> inf} theta~_k = 0 implies lim_{k -> inf} P_k = 0.",
    reading="theta_{k0} read theta~_{k0} (a typo).  The display is checked as the step needs it (lim P_k = 0, i.e. i), "
    "implies lim theta~_k = 0); the printed implication, the converse, is checked as the justification offered, on "
    "solutions of (7.9) (from which the step says it follows).",
    hypotheses=[
        Hypothesis("Definition 7 (PE)", H_PE.text, H_PE.fn, relations=("theta~_k=P_k-P_k0^-1-theta~_k0",)),
        Hypothesis("(S_k) subset N^n", H_PSD.text, H_PSD.fn, relations=("theta~_k=P_k-P_k0^-1-theta~_k0",)),
        Hypothesis("P_0 in P^n", H_P0.text, H_P0.fn, relations=("theta~_k=P_k-P_k0^-1-theta~_k0",)),
        H_V,
    ],
    checks=[
        Fuzzed(R_ATTR, PE_RLS),
        Given(
            R_PRINTED,
            {"v": [1, 0], "theta0": [1, 0]},
            "S_k = e_1 e_1^T, theta~_0 = e_1",
            instance=False,
            role="justification",
        ),
    ],
    title="Theorem 9's proof: attractivity -- the implication is printed the wrong way round.",
    notes="""theta~_{k0}; the needed direction as the statement, the printed one as its justification.

    The identity and the bound |theta~_k| <= ||P_k|| |P_k0^{-1} theta~_k0| fuzzed on PE prefixes (holds); the printed
    "lim theta~_k = 0 implies lim P_k = 0" on the solution of (7.9)-(7.10) with S_k = e_1 e_1^T, theta~_0 = e_1:
    theta~_k = e_1/(1+k) -> 0 while P_k -> diag(0, 1) (exact closed-form limits).

    Finding (proof of Theorem 9): the implication is reversed (the proof needs P_k -> 0 implies theta~_k -> 0), and
    theta_{k0} is written for theta~_{k0}.""",
)


claim(
    "ch7.pe.theorem9.proof.attractivity.corrected", **SEC, label="Theorem 9", equations=("(7.9)",),
    kind="proof step", form="statement",
    statement="Corrected: theta~_k = P_k P_{k_0}^{-1} theta~_{k_0}, so |theta~_k| <= ||P_k|| |P_{k_0}^{-1} theta~_{k_0}| "
    "and lim P_k = 0 (part i)) implies lim theta~_k = 0.",
    corrects="ch7.pe.theorem9.proof.attractivity", hypotheses=[H_PSD, H_PE, H_P0], checks=[Fuzzed(R_ATTR, PE_RLS)],
    title="Theorem 9's attractivity with the implication the right way round.",
)


# ---- Example 1 -------------------------------------------------------------------------------------------------
def _harm_P(b: Any, inputs: Mapping[str, Any]) -> Measure:
    k = int(Fraction(inputs["k"]))
    p0 = Fraction(inputs["P0"])
    if k < 0 or k > 5000 or p0 <= 0:
        return Measure(outside="k in 0..5000, P_0 > 0")
    Pinv = 1 / p0 + sum((Fraction(1, i + 1) for i in range(k)), Fraction(0))  # (7.12) with S_i = 1/(i+1)
    Hk = sum((Fraction(1, p) for p in range(1, k + 1)), Fraction(0))
    return Measure(margin=Pinv - (1 / p0 + Hk), test="==0", quantities={"P_k^{-1}": Pinv})


R_HARM_P = Relation(
    "P_k=(P_0^-1+H_k)^-1",
    "from (7.12) with S_k = 1/(k+1): P_k = (P_0^{-1} + H_k)^{-1}",
    _harm_P,
    trust="exact rationals",
)
_h = sp.Symbol("x", positive=True)


def check_example1(ctx: Any) -> Any:
    """P_k = (P_0^{-1} + H_k)^{-1} from (7.12), fuzzed exactly (k up to 5000, any P_0 > 0); sympy: lim 1/(c + H_k) = 0
    (harmonic numbers diverge), the same statement; GAS then by (7.11) (theta~_k = P_k P_0^{-1} theta~_0) and Lyapunov
    stability (uniform for n = 1).
    """
    key = "P_k->0"
    ev = prove_limit(key, "lim (P_0^{-1} + H_k)^{-1} = 0", 1 / (_c + sp.harmonic(_k)), _k, 0)
    yield ev
    strat = st.fixed_dictionaries(
        {
            "k": st.one_of(st.integers(0, 64), st.integers(0, 5000)),
            "P0": st.sampled_from([Fraction(1), Fraction(1, 1000), Fraction(10**6)]),
        }
    )
    yield fuzz(ctx, R_HARM_P, strat, statement=key, examples=max(8, ctx.budget.examples // 4))


claim(
    "ch7.pe.example1", **SEC, label="Example 1", equations=("(7.12)", "(7.3)"), kind="example", form="limit",
    statement="Let S_k = 1/(k+1). From (7.12), lim_{k -> inf} P_k = lim_{k -> inf} (P_0^{-1} + H_k)^{-1} = 0, and thus "
    "(7.9)-(7.10) is GAS.",
    uses=("ch7.rls.proposition4.corrected",), relations=[R_HARM_P],
    checks=[Computed(check_example1, trust="sympy limit; hypothesis cases in exact rationals.")],
    title="Example 1: the harmonic regressor makes RLS GAS.",
)


claim(
    "ch7.pe.example1.not-pe", **SEC, label="Example 1", kind="example", form="statement",
    statement="S_k = 1/(k+1) is not PE (suppose for contradiction that (S_k) is PE with lower bound alpha > 0 and window "
    "parameter N ... contradicting Proposition 5).",
    uses=("ch7.pe.example1.harmonic-bound", "ch7.pe.example1.contradiction", "ch7.pe.proposition5"),
    checks=[Certified(HARMONIC, "PE", False, statement="harmonic-not-PE")], title="Example 1: 1/(k+1) is not PE.",
    notes="""The kernel verifies the deciders' vanishing-direction certificate: for every N and alpha the window j(N, alpha) =
    ceil((N+1)/alpha) .. j + N has sum below alpha (a closed form, proved on the weights' normal form); quick-checked by
    fuzzing (N, alpha) on the exact prefix.""",
)


def _hb(b: Any, inputs: Mapping[str, Any]) -> Measure:
    k = int(Fraction(inputs["k"]))
    if k < 0 or k > 20000:
        return Measure(outside="k in 0..20000")
    H = sum((Fraction(1, p) for p in range(1, k + 2)), Fraction(0))  # H_{k+1} = sum_{i<=k} 1/(i+1)
    with flint.ctx.workprec(128):
        rhs = flint.arb(k + 1).log() + 1
        hq = flint.arb(to_fmpq(H))
        return Measure(margin=rhs - hq, test=">0", quantities={"H_{k+1}": hq, "log(k+1) + 1": rhs}, scale=fl(rhs))


def _hb_c(b: Any, inputs: Mapping[str, Any]) -> Measure:
    m = _hb(b, inputs)
    if m.outside:
        return m
    k = int(Fraction(inputs["k"]))
    return Measure(margin=m.margin, test=">=0" if k == 0 else ">0", quantities=m.quantities, scale=m.scale)


R_HB = Relation(
    "H_k+1<log(k+1)+1", "for all k in N_0: sum_{i=0}^k S_i = H_{k+1} < log(k+1) + 1", _hb, trust="exact H, Arb log"
)
R_HB_C = Relation(
    "H_k+1<=log(k+1)+1",
    "for all k in N_0: H_{k+1} <= log(k+1) + 1, with equality only at k = 0",
    _hb_c,
    trust="exact H, Arb log",
)
_K = st.fixed_dictionaries({"k": st.one_of(st.integers(0, 50), st.integers(0, 4000))})


claim(
    "ch7.pe.example1.harmonic-bound", **SEC, label="Example 1", equations=("(7.3)",), kind="proof step",
    form="inequality", statement="Noting that, for all k in N_0, sum_{i=0}^k S_i = H_{k+1} < log(k+1) + 1, ...",
    checks=[Given(R_HB, {"k": 0}, "k = 0", instance=False), Fuzzed(R_HB, _K)],
    title="Example 1: H_{k+1} < log(k+1) + 1 -- an equality at k = 0.",
    notes="""At k = 0: H_1 = 1 = log(1) + 1 (the strict inequality fails); fuzzed k up to 4000 (exact H, Arb log).

    Finding (Example 1): < holds only for k >= 1; <= is what holds for all k.""",
)


claim(
    "ch7.pe.example1.harmonic-bound.corrected", **SEC, label="Example 1", equations=("(7.3)",), kind="proof step",
    form="inequality",
    statement="Corrected: for all k in N_0, H_{k+1} <= log(k+1) + 1, with equality only at k = 0.",
    corrects="ch7.pe.example1.harmonic-bound", checks=[Fuzzed(R_HB_C, _K)], title="H_{k+1} <= log(k+1) + 1.",
)


def _h_N(b: Any, inputs: Mapping[str, Any]) -> bool:
    N = Fraction(inputs["N"])
    return N.denominator == 1 and N >= 0


H_N = Hypothesis("N in N_0", "Definition 7's window parameter, N in N_0 (N = 0 allowed)", _h_N)


def _den(b: Any, inputs: Mapping[str, Any]) -> Measure:
    N = Fraction(inputs["N"])
    return Measure(margin=2 * N, test=">0", quantities={"2N": 2 * N})


R_DEN = Relation("alpha-k/(2N)-defined", "alpha k / (2N) is defined: 2N != 0", _den, trust="exact rationals")


claim(
    "ch7.pe.example1.contradiction", **SEC, label="Example 1", kind="proof step", form="well-formed",
    statement="... suppose for contradiction that (S_k) is PE with lower bound alpha > 0 and window parameter N in N_0. "
    "Then alpha k / (2N) < log(k+1) + 1, which is false for all sufficiently large k in N_0, contradicting "
    "Proposition 5.",
    hypotheses=[H_N],
    checks=[
        Given(R_DEN, {"N": 0}, "N = 0", instance=False),
        Fuzzed(R_DEN, st.fixed_dictionaries({"N": st.integers(0, 20)})),
    ],
    title="Example 1: alpha k / (2N) is undefined at N = 0, which Definition 7 allows.",
    notes="""Finding (Example 1).  Also, for N >= 2 the bound alpha k / (2N) <= floor((k+1)/(N+1)) alpha it takes from
    Proposition 5 fails at k = N - 1 (floor(N/(N+1)) = 0); it holds for large k, which is all the argument needs.  The
    corrected argument uses floor((k+1)/(N+1)) >= (k+1)/(N+1) - 1 (ch7.pe.example1.contradiction.corrected).""",
)


def _contra_c(b: Any, inputs: Mapping[str, Any]) -> Measure:
    N, alpha = int(Fraction(inputs["N"])), Fraction(inputs["alpha"])
    if N < 0 or alpha <= 0:
        return Measure(outside="alpha > 0, N in N_0")
    with flint.ctx.workprec(128):
        k = 1
        for _ in range(200):  # the first k = 2^i - 1 where the linear lower bound passes log(k+1) + 1
            lhs = flint.arb(to_fmpq(alpha)) * (flint.arb(k + 1) / (N + 1) - 1)
            rhs = flint.arb(k + 1).log() + 1
            if lhs > rhs:
                break
            k = 2 * k + 1
        return Measure(
            margin=lhs - rhs, test=">0", quantities={"k": k, "alpha ((k+1)/(N+1) - 1)": lhs, "log(k+1)+1": rhs}
        )


R_CONTRA_C = Relation(
    "linear-bound-passes-log",
    "for every N in N_0 and alpha > 0 some k has alpha ((k+1)/(N+1) - 1) > log(k+1) + 1 >= H_{k+1}, while a PE sequence "
    "has sum_{i<=k} S_i >= floor((k+1)/(N+1)) alpha >= alpha ((k+1)/(N+1) - 1) (Proposition 5)",
    _contra_c,
    trust="Arb balls",
)


claim(
    "ch7.pe.example1.contradiction.corrected", **SEC, label="Example 1", kind="proof step", form="inequality",
    statement="Corrected: by Proposition 5 and floor((k+1)/(N+1)) >= (k+1)/(N+1) - 1, alpha ((k+1)/(N+1) - 1) <= H_{k+1} "
    "<= log(k+1) + 1, which is false for all sufficiently large k, for every N in N_0.",
    corrects="ch7.pe.example1.contradiction",
    uses=("ch7.pe.proposition5", "ch7.pe.example1.harmonic-bound.corrected"),
    checks=[
        Fuzzed(
            R_CONTRA_C,
            st.fixed_dictionaries(
                {
                    "N": st.integers(0, 60),
                    "alpha": st.sampled_from([Fraction(1, 2**e) for e in range(0, 12)] + [Fraction(5)]),
                }
            ),
        )
    ],
    title="Example 1's contradiction for every N in N_0.",
    notes="For fuzzed N (0 included) and alpha down to 2^-11, a k where the linear bound passes log(k+1) + 1 (Arb).",
)

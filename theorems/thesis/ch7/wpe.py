"""Chapter 7, section 7.5: bounded interval partitions, Definition 10 (WPE) and the three observations after
it (WPE is sufficient for (7.1); every PE sequence is WPE, with its BIP; the WPE-but-not-PE sequence 1, 0, 1, 0,
0, 1, ...), Table 7.1 and the remark after it.

BIPs on prefixes are drawn as consecutive windows from 0 with bounds ``alpha_m in [0, lambda_min]`` (Definition
10 allows 0); the thesis's sequences are families whose classes the kernel certifies.
"""

from __future__ import annotations

from collections.abc import Mapping
from fractions import Fraction
from typing import Any

import flint
from hypothesis import strategies as st

from oracles.excitation.findings import is_bip_prefix
from oracles.numerics.exact import is_psd, lam_min, rmin, to_fmpq
from theorems.engine.claims import Hypothesis, Measure, Relation, claim
from theorems.engine.sources import Fuzzed, Given
from theorems.thesis.ch7._excitation import (
    BIP_REACH,
    FUZZ_TRUST,
    GENERATED_MORE,
    H_BIP,
    H_PE,
    H_PSD,
    PE_REACH,
    Certified,
    Instances,
    as_mats,
    bip_cases,
    eye,
    generated_spec,
    partial,
    pe_cases,
    pulse_spec,
    scalar_spec,
    verified,
    window,
)

SEC = {"chapter": 7, "section": "7.5"}
PULSES = pulse_spec("pulses", "1, 0, 1, 0, 0, 1, 0, 0, 0, 1, ... (the n-th 1 followed by n 0's)", "1")


def _wins(inputs: Mapping[str, Any]) -> list[tuple[int, int]]:
    out, a = [], 0
    for x in inputs["L"]:
        L = int(Fraction(x))
        out.append((a, a + L - 1))
        a += L
    return out


# ---- BIPs ---------------------------------------------------------------------------------------------------
def _bip_equiv(b: Any, inputs: Mapping[str, Any]) -> Measure:
    wins = [(int(Fraction(a)), int(Fraction(c))) for a, c in inputs["W"]]
    wins.sort(key=lambda w: w[0])  # order inherited from the minimal elements
    top = max((c for _, c in wins), default=-1)
    sets = [set(range(a, c + 1)) for a, c in wins]
    bounded = all(a <= c and a >= 0 for a, c in wins)  # i): (n, n+1, ..., n+m), n, m in N_0
    disjoint = all(not (sets[i] & sets[j]) for i in range(len(sets)) for j in range(i))  # ii)
    covers = set().union(*sets) == set(range(top + 1)) if sets else True  # iii) on the part covered
    conditions = bounded and disjoint and covers
    adjacent, _ = is_bip_prefix(wins)  # min W_0 = 0 and min W_{k+1} = max W_k + 1
    return Measure(
        margin=Fraction(0 if conditions == adjacent else -1),
        test=">=0",
        quantities={"i)-iii) on the prefix": conditions, "consecutive from 0": adjacent},
    )


R_BIP = Relation(
    "bip-conditions",
    "intervals ordered by their minima satisfy i) (bounded intervals of N_0), ii) (pairwise disjoint) and iii) (cover "
    "N_0, up to the last) iff min W_0 = 0 and min W_{k+1} = max W_k + 1",
    _bip_equiv,
    trust="exact integer sets",
)


@st.composite
def _interval_lists(draw: Any) -> dict[str, Any]:
    m = draw(st.integers(1, 6))
    if draw(st.booleans()):  # a BIP prefix, possibly perturbed
        a, out = 0, []
        for _ in range(m):
            L = draw(st.integers(1, 4))
            out.append([a, a + L - 1])
            a += L
        if draw(st.booleans()):
            i = draw(st.integers(0, m - 1))
            out[i][draw(st.integers(0, 1))] += draw(st.sampled_from([-1, 1]))
        return {"W": out}
    return {"W": [[draw(st.integers(0, 8)), draw(st.integers(0, 10))] for _ in range(m)]}


claim(
    "ch7.wpe.bip", **SEC, label="Section 7.5 (BIP)", kind="definition", form="well-formed",
    statement="A bounded interval partition (BIP) of N_0 is a sequence (W_k) of subsets of N_0 such that, for all k, k': "
    "i) W_k is a bounded interval (n, n + 1, ..., n + m), n, m in N_0; ii) k != k' implies W_k and W_k' are disjoint; "
    "iii) the union of the W_k is N_0; its order is inherited from the order of the minimal elements (so min W_{k+1} = "
    "max W_k + 1).",
    checks=[Fuzzed(R_BIP, _interval_lists())],
    title="BIPs: conditions i)-iii) and the adjacency of consecutive windows.",
    notes="""On fuzzed lists of intervals (BIP prefixes, perturbed ones, arbitrary ones), i)-iii) (on the covered part) hold iff
    the windows, ordered by their minima, are consecutive from 0 (oracles.excitation.findings.is_bip_prefix).""",
)


# ---- Definition 10 ------------------------------------------------------------------------------------------------
def _def10(b: Any, inputs: Mapping[str, Any]) -> Measure:
    S = as_mats(inputs)
    n = S[0].nrows()
    alphas = [Fraction(a) for a in inputs["alpha"]]
    ok = [
        is_psd(window(S, a, c) - to_fmpq(al) * eye(n))
        for (a, c), al in zip(_wins(inputs), alphas)
    ]
    return Measure(margin=Fraction(0 if all(ok) else -1), test=">=0", quantities={"windows": len(ok)})


R_DEF10 = Relation(
    "def10-windows",
    "Definition 10's data on a prefix: a BIP (W_k), (alpha_k) subset [0, inf) with sum_{i in W_k} S_i >= alpha_k I_n, "
    "decided from the data alone (alpha_k = 0 allowed)",
    _def10,
    trust="exact Loewner order",
)


claim(
    "ch7.wpe.definition10", **SEC, label="Definition 10", kind="definition", form="well-formed",
    statement="The sequence (S_k) is weakly persistently exciting (WPE) if there exists a BIP (W_k) and a sequence "
    "(alpha_k) subset [0, inf) such that sum_{k=0}^inf alpha_k = inf and, for all k in N_0, sum_{i in W_k} S_i >= "
    "alpha_k I_n.",
    hypotheses=[H_PSD, H_BIP], checks=[Fuzzed(R_DEF10, bip_cases())],
    title="Definition 10: WPE is well formed (the sequences are quantified before 'for all k').",
    notes="""On fuzzed BIP prefixes with bounds in [0, lambda_min] (zero bounds included), the window inequalities are decided
    from the data.

    Definition 10 allows alpha_k = 0, Table 7.1 and the remark after it ask alpha_k > 0 (the same class, not the same
    BIPs: ch7.wpe.remark-positivity).""",
)


# ---- first observation: WPE is sufficient for (7.1) -----------------------------------------------------------------
def _suff(b: Any, inputs: Mapping[str, Any], link: int) -> Measure:
    S = as_mats(inputs)
    P = partial(S)
    wins = _wins(inputs)
    alphas = [Fraction(a) for a in inputs["alpha"]]
    lams = [lam_min(window(S, a, c)) for a, c in wins]
    items = []
    for n in range(len(S)):
        Kn = max((m for m, (_, c) in enumerate(wins) if c <= n), default=-1)  # max of the empty set: the empty sum
        s_lam = sum(lams[: Kn + 1], flint.fmpq(0))
        s_al = sum((to_fmpq(a) for a in alphas[: Kn + 1]), flint.fmpq(0))
        if link == 1 and Kn == 0 and wins[0][1] == n:
            continue  # sum_{k<=n} S_k is the window W_0 itself: an equality
        items.append(lam_min(P[n]) - s_lam if link == 1 else s_lam - s_al)
    if not items:
        return Measure(outside="no n beyond the first window")
    return Measure(margin=rmin(items), test=">=0", quantities={"K": len(S), "windows": len(wins)})


R_SUFF = [
    Relation(
        "wpe-sufficiency-link1",
        "lambda_min[sum_{k=0}^n S_k] >= sum_{k=0}^{K_n} lambda_min[sum_{j in W_k} S_j], K_n = max{l : max W_l <= n}",
        lambda b, x: _suff(b, x, 1),
        trust=FUZZ_TRUST,
    ),
    Relation(
        "wpe-sufficiency-link2",
        "sum_{k=0}^{K_n} lambda_min[sum_{j in W_k} S_j] >= sum_{k=0}^{K_n} alpha_k",
        lambda b, x: _suff(b, x, 2),
        trust=FUZZ_TRUST,
    ),
]


claim(
    "ch7.wpe.sufficiency", **SEC, label="Definition 10", equations=("(7.1)",), kind="remark", form="inequality",
    statement="First, unlike GPE-1 or 2, WPE is sufficient for (7.1), as is seen by noting that lambda_min[sum_{k=0}^n "
    "S_k] >= sum_{k=0}^{K_n} lambda_min[sum_{j in W_k} S_j] >= sum_{k=0}^{K_n} alpha_k, where K_n = max{l in N_0 : max "
    "W_l <= n}. Since K_n -> inf as n -> inf, lim lambda_min(sum_{k=0}^n S_k) >= sum_{k=0}^inf alpha_k = inf.",
    reading="For n < max W_0 the set defining K_n is empty; its max read as -1 (the empty sum, section 7.3's convention).",
    hypotheses=[H_PSD, H_BIP], checks=[Fuzzed(r, bip_cases(), note=BIP_REACH) for r in R_SUFF],
    title="WPE implies (7.1): the display after Definition 10.",
    notes="""The empty maximum.

    Both links on fuzzed BIP prefixes (n = 1..3, windows of 1-4 steps, zero bounds included), every n of the prefix.""",
)


# ---- second observation: every PE sequence is WPE ----------------------------------------------------------------------
def _pe_windows(b: Any, inputs: Mapping[str, Any]) -> Measure:
    S = as_mats(inputs)
    N, alpha = int(Fraction(inputs["N"])), Fraction(inputs["alpha"])
    a = to_fmpq(alpha)
    n = S[0].nrows()
    items = [lam_min(window(S, m * (N + 1), m * (N + 1) + N) - a * eye(n)) for m in range(len(S) // (N + 1))]
    if not items:
        return Measure(outside="no whole window in the prefix")
    return Measure(margin=rmin(items), test=">=0", quantities={"windows": len(items)})


R_PE_WIN = Relation(
    "pe-bip-windows",
    "for PE (S_k) with (N, alpha): the windows W_m = (m(N+1), ..., m(N+1) + N) each sum to >= alpha I_n (so alpha_m = "
    "alpha, sum alpha_m = inf)",
    _pe_windows,
    trust=FUZZ_TRUST,
)


def _h_nat(b: Any, inputs: Mapping[str, Any]) -> bool:
    N = Fraction(inputs["N"])
    return N.denominator == 1 and N >= 0


def _printed_bip(b: Any, inputs: Mapping[str, Any]) -> Measure:
    N = int(Fraction(inputs["N"]))
    formula = [(k * N + k + 1, (k + 1) * N + k + 2) for k in range(4)]
    listed = [(0, N + 1), (N + 2, 2 * N + 3), (2 * N + 3, 3 * N + 4)]
    ok_f, why_f = is_bip_prefix(formula)
    ok_l, why_l = is_bip_prefix(listed)
    return Measure(
        margin=Fraction(0 if (ok_f and ok_l) else -1),
        test=">=0",
        quantities={"windows": str(formula), "formula": why_f or "a BIP prefix", "listed": why_l or "a BIP prefix"},
    )


R_PRINTED_BIP = Relation(
    "printed-pe-bip",
    "W_k = (kN + k + 1, ..., (k+1)N + k + 2) and the listed W_0 = (0, ..., N+1), W_1 = (N+2, ..., 2N+3), W_2 = (2N+3, "
    "..., 3N+4) are the first windows of a BIP",
    _printed_bip,
    trust="exact integer arithmetic",
)
H_NAT = Hypothesis("N in N_0", "Definition 7's window", _h_nat, relations=("printed-pe-bip",))
H_NAT_C = Hypothesis("N in N_0", "Definition 7's window", _h_nat, relations=("corrected-pe-bip",))


def _corrected_bip(b: Any, inputs: Mapping[str, Any]) -> Measure:
    N = int(Fraction(inputs["N"]))
    ok, why = is_bip_prefix([(k * (N + 1), k * (N + 1) + N) for k in range(8)])
    return Measure(margin=Fraction(0 if ok else -1), test=">=0", quantities={"corrected": why or "a BIP prefix"})


R_CORR_BIP = Relation(
    "corrected-pe-bip",
    "W_k = (k(N+1), ..., k(N+1) + N) are the first windows of a BIP",
    _corrected_bip,
    trust="exact integer arithmetic",
)
_PE_H = [Hypothesis(h.name, h.text, h.fn, relations=("pe-bip-windows",)) for h in (H_PSD, H_PE)]


claim(
    "ch7.wpe.pe-implies-wpe", **SEC, label="Definition 10", kind="remark", form="statement",
    statement="Second, every PE sequence is WPE, as can be seen by setting alpha_k = alpha for all k and taking the BIP "
    "W_k = (kN + k + 1, ..., (k+1)N + k + 2): W_0 = (0, ..., N + 1), W_1 = (N + 2, ..., 2N + 3), W_2 = (2N + 3, ..., 3N "
    "+ 4), ...",
    hypotheses=[*_PE_H, H_NAT],
    checks=[
        Fuzzed(R_PE_WIN, pe_cases(), note=PE_REACH),
        Given(R_PRINTED_BIP, {"N": 0}, "N = 0", instance=False, role="justification"),
        Fuzzed(R_PRINTED_BIP, st.fixed_dictionaries({"N": st.integers(0, 50)}), role="justification"),
    ],
    title="Every PE sequence is WPE -- true, but the printed BIP is not a partition.",
    notes="""The statement: on fuzzed PE prefixes, windows of N + 1 steps each sum to >= alpha I (so alpha_k = alpha works).  The
    justification: the printed formula gives W_0 = (1, ..., N + 2), which misses 0, and W_1 = (N + 2, ...) overlaps it;
    the listed W_1 and W_2 share 2N + 3 (every N; witness N = 0).

    Finding (section 7.5): corrected BIP W_k = (k(N+1), ..., k(N+1) + N) (ch7.wpe.pe-implies-wpe.corrected).""",
)


claim(
    "ch7.wpe.pe-implies-wpe.corrected", **SEC, label="Definition 10", kind="remark", form="statement",
    statement="Corrected: every PE sequence is WPE with alpha_k = alpha and the BIP W_k = (k(N+1), ..., k(N+1) + N).",
    corrects="ch7.wpe.pe-implies-wpe", hypotheses=[*_PE_H, H_NAT_C],
    checks=[
        Fuzzed(R_PE_WIN, pe_cases(), note=PE_REACH),
        Fuzzed(R_CORR_BIP, st.fixed_dictionaries({"N": st.integers(0, 50)})),
    ],
    title="PE implies WPE with windows of N + 1 steps.",
    notes="The windows on fuzzed PE prefixes; the windows form a BIP prefix for every N.",
)


# ---- third observation: 1, 0, 1, 0, 0, 1, ... ---------------------------------------------------------------------------
_PRINTED_LIST = [1, 0, 1, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 0]


def _listed(b: Any, inputs: Mapping[str, Any]) -> Measure:
    vals = [Fraction(v) for v in inputs["values"]]
    pre = PULSES.family().prefix(len(vals))
    fam_vals = [M[0][0] for M in pre.mats]
    # "the n-th 1 is followed by n 0's"
    rule, n = [], 1
    while len(rule) < len(vals):
        rule += [Fraction(1)] + [Fraction(0)] * n
        n += 1
    bad = sum(1 for v, f, r in zip(vals, fam_vals, rule) if not (v == f == r))
    return Measure(margin=Fraction(-bad), test=">=0", quantities={"terms": len(vals), "mismatches": bad})


R_LISTED = Relation(
    "listed-terms",
    "the printed terms 1, 0, 1, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 0 follow the rule (the n-th 1 followed by n 0's) and are the "
    "family's (pulses at k = m(m+3)/2)",
    _listed,
    trust="exact rationals",
)


claim(
    "ch7.wpe.pulse-example", **SEC, label="Definition 10", kind="example", form="statement",
    statement="Third, WPE is strictly weaker than PE. For example, the sequence 1, 0, 1, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 0, "
    "..., in which the n-th 1 is followed by n 0's, is WPE but not PE.",
    checks=[
        Given(R_LISTED, {"values": _PRINTED_LIST}, "the printed terms", instance=False),
        Certified(PULSES, "WPE", True),
        Certified(PULSES, "PE", False),
    ],
    title="1, 0, 1, 0, 0, 1, ... is WPE but not PE.",
    notes="""The printed terms against the rule and the family (pulses at m(m+3)/2); the kernel verifies WPE (the BIP aligned with
    the pulses, one 1 per window, alpha_m = 1) and the refutation of PE (for N and alpha, the window after the (N+1)-th
    gap is all zeros; closed form), each quick-checked on the exact prefix.""",
)


def _wpe_not_pe(fam: Any, d: Any, kern: Any) -> tuple[bool | None, str, frozenset[str]]:
    w, p = verified(kern, d, "WPE"), verified(kern, d, "PE")
    if w is None or p is None:
        return None, "WPE or PE undecided", frozenset()
    return w[0].holds and not p[0].holds, f"WPE by {w[0].method}, PE fails by {p[0].method}", w[1] | p[1]


claim(
    "ch7.wpe.strictly-weaker", **SEC, label="Definition 10", kind="remark", form="statement",
    statement="These observations show that WPE improves PE as a sufficient condition for GAS.",
    reading="PE implies WPE, WPE does not imply PE, and WPE is sufficient for (7.1) (hence GAS, Theorem 10).",
    uses=("ch7.wpe.pe-implies-wpe", "ch7.wpe.pulse-example", "ch7.wpe.sufficiency", "ch7.gas.theorem10"),
    checks=[
        Instances(
            (generated_spec(4, "pulses", 2), generated_spec(4, "decay", 2)),
            _wpe_not_pe,
            "wpe-not-pe",
            "WPE but not PE",
            more=tuple(s for s in GENERATED_MORE if s.params["level"] == 4),
        )
    ],
    title="WPE is strictly weaker than PE.",
    notes="""The three observations together.

    The generator's WPE-but-not-PE families (pulses with growing gaps, decaying weights on cycles of directions, n = 2;
    more at the standard budget), each classified by kernel-verified certificates.""",
)


# ---- Table 7.1 ------------------------------------------------------------------------------------------------------------
def _row(b: Any, inputs: Mapping[str, Any]) -> Measure:
    """Table 7.1's GPE-2 / WPE rows: [... >= alpha_k I_n and sum_{k=0}^inf alpha_k = inf] inside 'for all k exists
    alpha_k > 0': the value at k, with the unbound alpha_j (j != k) completed two ways."""
    S = as_mats(inputs)
    alpha = Fraction(inputs["alpha"])
    n = S[0].nrows()
    win = is_psd(S[0] - to_fmpq(alpha) * eye(n))
    vals = [win and divergent for divergent in (True, False)]
    return Measure(
        margin=Fraction(0 if vals[0] == vals[1] else -1),
        test=">=0",
        quantities={"alpha_j = 1": vals[0], "alpha_j = 2^-j": vals[1]},
    )


R_ROW = Relation(
    "table71-row-determined",
    "the WPE row of Table 7.1 at k (with W_0 = (0)): sum_{i in W_k} S_i >= alpha_k I_n and sum_{k=0}^inf alpha_k = inf is "
    "determined by k and alpha_k",
    _row,
    trust="exact Loewner order",
)


claim(
    "ch7.wpe.table71", **SEC, label="Table 7.1", kind="remark", form="well-formed",
    statement="Table 7.1: GPE-2: for all k >= 0 exists N_k >= 0 exists alpha_k > 0 [sum_{i=0}^{N_k} S_{k+i} >= alpha_k I_n "
    "and sum_{k=0}^inf alpha_k = inf]; WPE: exists BIP (W_k) for all k >= 0 exists alpha_k > 0 [sum_{i in W_k} S_i >= "
    "alpha_k I_n and sum_{k=0}^inf alpha_k = inf].",
    checks=[Given(R_ROW, {"S": [[[1]]], "alpha": 1}, "S_0 = 1, W_0 = (0), alpha_0 = 1", instance=False)],
    title="Table 7.1's GPE-2 and WPE rows bind k twice -- ill-formed.",
    notes="""At k = 0 (S_0 = 1, alpha_0 = 1) the WPE row's bracket is true with the unbound alpha_j = 1 and false with alpha_j =
    2^-j (the GPE-2 row: ch7.gpe.definition9).

    Finding (Table 7.1); also its WPE row asks alpha_k > 0 where Definition 10 allows 0.""",
)


claim(
    "ch7.wpe.table71.corrected", **SEC, label="Table 7.1", kind="remark", form="well-formed",
    statement="Corrected: GPE-2: exists (N_k) exists (alpha_k) subset (0, inf) [for all k, sum_{i=0}^{N_k} S_{k+i} >= "
    "alpha_k I_n] and sum_k alpha_k = inf; WPE: exists BIP (W_k) exists (alpha_k) [for all k, sum_{i in W_k} S_i >= "
    "alpha_k I_n] and sum_k alpha_k = inf.",
    corrects="ch7.wpe.table71", hypotheses=[H_PSD, H_BIP], checks=[Fuzzed(R_DEF10, bip_cases())],
    title="Table 7.1 with the sequences quantified first.",
    notes="The bracket is decided from the data (fuzzed BIP prefixes).",
)


HARMONIC = scalar_spec("harmonic", "S_k = 1/(k+1)", p=1)
INV_SQ = scalar_spec("inv-square", "S_k = 1/(k+1)^2", p=2)
GPE2EX = scalar_spec("gpe2-example", "1, 1, 1/2^2, 1/2^2, ...", p=2, repeat=2)


claim(
    "ch7.wpe.table71-status", **SEC, label="Table 7.1", equations=("(7.15)",), kind="remark", form="statement",
    statement="Table 7.1, necessity/sufficiency for the GAS of RLS: PE 'S but not N'; GPE-1 'N but not S'; GPE-2 'N but "
    "not S'; WPE 'Both N and S'. Only WPE is both necessary and sufficient.",
    uses=("ch7.pe.theorem9", "ch7.gas.theorem10", "ch7.gpe.necessary", "ch7.theorem11.wpe-iff-715"),
    checks=[
        Certified(HARMONIC, "PE", False, statement="pe-not-necessary", what="1/(k+1) (GAS) is not PE"),
        Certified(
            HARMONIC, "7.15", True, statement="pe-not-necessary-715", what="1/(k+1) satisfies (7.15)", quick=False
        ),
        Certified(INV_SQ, "GPE-1", True, statement="gpe1-not-sufficient", what="1/(k+1)^2 is GPE-1"),
        Certified(INV_SQ, "7.15", False, statement="gpe1-not-sufficient-715", what="1/(k+1)^2 is not (7.15)"),
        Certified(GPE2EX, "GPE-2", True, statement="gpe2-not-sufficient", what="1, 1, 1/4, 1/4, ... is GPE-2"),
        Certified(GPE2EX, "7.15", False, statement="gpe2-not-sufficient-715", what="1, 1, 1/4, 1/4, ... is not (7.15)"),
    ],
    title="Table 7.1's status column.",
    notes="""The separations, each verified by the kernel on the chapter's sequences (1/(k+1): GAS, not PE; 1/(k+1)^2: GPE-1, not
    (7.15); 1, 1, 1/4, 1/4, ...: GPE-2, not (7.15)); the implications rest on Theorems 9-11 and the necessity of
    GPE-1/GPE-2 (uses).""",
)


# ---- the remark after Table 7.1 -----------------------------------------------------------------------------------------
def _ineq(b: Any, inputs: Mapping[str, Any], printed: bool) -> Measure:
    S = as_mats(inputs)
    alphas = [Fraction(a) for a in inputs["alpha"]]
    items = []
    for (a, c), al in zip(_wins(inputs), alphas):
        lm = lam_min(window(S, a, c))
        q = to_fmpq(al)
        items.append(q - lm if printed else lm - q)
    return Measure(margin=rmin(items), test=">=0", quantities={"windows": len(items)})


R_INEQ = Relation(
    "lambda_min<=alpha_k",
    "for Definition 10's data: lambda_min[sum_{j in W_k} S_j] <= alpha_k (I_n) for every k",
    lambda b, x: _ineq(b, x, True),
    trust=FUZZ_TRUST,
)
R_INEQ_C = Relation(
    "lambda_min>=alpha_k",
    "for Definition 10's data: lambda_min[sum_{j in W_k} S_j] >= alpha_k for every k",
    lambda b, x: _ineq(b, x, False),
    trust=FUZZ_TRUST,
)


claim(
    "ch7.wpe.remark-inequality", **SEC, label="Table 7.1 (remark)", kind="remark", form="inequality",
    statement="Note that by summing over k on each side of the inequality lambda_min[sum_{j in W_k} S_j] <= alpha_k I_n "
    "under the assumption that sum_k alpha_k = inf, we obtain ...",
    reading="A scalar compared with alpha_k I_n read as compared with alpha_k (n = 1 makes both sides scalars).",
    hypotheses=[H_PSD, H_BIP],
    checks=[Given(R_INEQ, {"S": [[[2]]], "L": [1], "alpha": [1]}, "S_0 = 2, W_0 = (0), alpha_0 = 1", instance=False)],
    title="The remark after Table 7.1 reverses Definition 10's inequality.",
    notes="""Scalar against alpha_k.

    With S_0 = 2, W_0 = (0), alpha_0 = 1 (Definition 10's S_0 >= alpha_0): lambda_min = 2 > 1.

    Finding: the inequality is reversed (and mixes a scalar with I_n).""",
)


claim(
    "ch7.wpe.remark-inequality.corrected", **SEC, label="Table 7.1 (remark)", kind="remark", form="inequality",
    statement="Corrected: lambda_min[sum_{j in W_k} S_j] >= alpha_k (Definition 10: sum_{j in W_k} S_j >= alpha_k I_n).",
    corrects="ch7.wpe.remark-inequality", hypotheses=[H_PSD, H_BIP], checks=[Fuzzed(R_INEQ_C, bip_cases())],
    title="The remark's inequality the right way round.", notes="Fuzzed BIP prefixes inside Definition 10.",
)


def _h_s0c(b: Any, inputs: Mapping[str, Any]) -> bool:
    return Fraction(inputs["s0"]) >= 0 and Fraction(inputs["c"]) > 0


H_S0C = Hypothesis(
    "Definition 10's data",
    "S_0 = s0 >= 0, S_k = c > 0 for k >= 1; the BIP of singletons W_k = (k) with alpha_0 = s0, alpha_k = c: sum_k alpha_k "
    "= inf and S_k >= alpha_k for every k",
    _h_s0c,
    relations=("remark-positivity",),
)


def _positivity(b: Any, inputs: Mapping[str, Any]) -> Measure:
    s0, c = Fraction(inputs["s0"]), Fraction(inputs["c"])
    lams = [s0] + [c] * 7  # lambda_min over the singleton windows W_0, W_1, ...
    m = min(lams)
    return Measure(
        margin=to_fmpq(m),
        test=">0",
        quantities={"lambda_min(S_0)": s0, "lambda_min(S_k), k >= 1": c},
    )


R_POS = Relation(
    "remark-positivity",
    "from Definition 10's data: for all k, lambda_min[sum_{j in W_k} S_j] > 0 (and sum_k lambda_min = inf)",
    _positivity,
    trust="exact rationals",
)


claim(
    "ch7.wpe.remark-positivity", **SEC, label="Table 7.1 (remark)", kind="remark", form="statement",
    statement="... we obtain the conditions that, for all k in N_0, lambda_min[sum_{j in W_k} S_j] > 0 and sum_{k=0}^inf "
    "lambda_min[sum_{j in W_k} S_j] = inf, which are equivalent to the predicate of WPE given in Table 7.1 and shows "
    "that WPE can be stated without reference to (alpha_k).",
    reading="Obtained from Definition 10's data (W_k), (alpha_k) subset [0, inf) with sum alpha_k = inf, for that BIP.",
    hypotheses=[H_S0C],
    checks=[
        Given(R_POS, {"s0": 0, "c": 1}, "S = (0, 1, 1, ...), singleton BIP, alpha = (0, 1, 1, ...)", instance=False)
    ],
    title="The remark's positivity does not follow from Definition 10 for the given BIP.",
    notes="""For the BIP of Definition 10's data.

    S = (0, 1, 1, ...) with the singleton BIP and alpha = (0, 1, 1, ...) satisfies Definition 10 (sum alpha = inf), yet
    lambda_min(S_0) = 0.

    Finding: Definition 10 allows alpha_k = 0 where Table 7.1 asks alpha_k > 0; the classes agree after merging windows
    (ch7.wpe.remark-positivity.corrected).  Theorem 12's proof takes its BIP from this remark (ch7.theorem12.proof.bip-choice).""",
)


def _merge(b: Any, inputs: Mapping[str, Any]) -> Measure:
    S = as_mats(inputs)
    wins = _wins(inputs)
    items = []
    for m in range(len(wins) - 1):  # superadditivity: merging W_m with W_{m+1} loses no bound
        (a, c), (_, e) = wins[m], wins[m + 1]
        items.append(lam_min(window(S, a, e)) - lam_min(window(S, a, c)) - lam_min(window(S, c + 1, e)))
    if not items:
        return Measure(outside="a single window")
    return Measure(margin=rmin(items), test=">=0", quantities={"windows": len(wins)})


R_MERGE = Relation(
    "merge-superadditive",
    "lambda_min(sum_{W_m cup W_{m+1}} S) >= lambda_min(sum_{W_m} S) + lambda_min(sum_{W_{m+1}} S): merging each window "
    "with lambda_min = 0 into the next keeps every bound and makes all of them positive",
    _merge,
    trust=FUZZ_TRUST,
)


claim(
    "ch7.wpe.remark-positivity.corrected", **SEC, label="Table 7.1 (remark)", kind="remark", form="statement",
    statement="Corrected: with alpha_k > 0 (Table 7.1) the conditions lambda_min > 0 and sum lambda_min = inf hold for that "
    "BIP and are equivalent to its predicate; a BIP of Definition 10 (alpha_k >= 0) gives such a BIP by merging each run "
    "of windows with lambda_min = 0 into the next window with lambda_min > 0.",
    corrects="ch7.wpe.remark-positivity", hypotheses=[H_PSD, H_BIP],
    checks=[Fuzzed(R_MERGE, bip_cases(), note=BIP_REACH), Fuzzed(R_INEQ_C, bip_cases())],
    title="The remark for positive bounds, and Definition 10 after merging.",
    notes="Superadditivity of lambda_min over adjacent windows and lambda_min >= alpha_k, on fuzzed BIP prefixes.",
)

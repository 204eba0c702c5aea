"""Chapter 7, section 7.6: Corollaries 3-5, the example after Corollary 4, and Proposition 7 with its proof.

The example after Corollary 4 prints ``1, 0, 1/2, 0, 0, 1/4, 0, 0, 0, ...``: read with the printed values
``2^-m`` (each followed by ``m + 1`` zeros) its sum is 2, so it is not WPE (the display after Definition 10), and
its printed BIP overlaps at 5 and misses 0; the harmonic values ``1/(m+1)`` are WPE, as the example intends.
Proposition 7's proof labels its two directions the wrong way round (a reading; both directions hold).
"""

from __future__ import annotations

from collections.abc import Mapping
from fractions import Fraction
from typing import Any

from hypothesis import strategies as st

from oracles.excitation import constructions as XC
from oracles.excitation import sequences as XS
from oracles.excitation.findings import is_bip_prefix
from oracles.numerics.exact import lam_min, parse_exact, rmin, to_fmpq
from theorems.engine.claims import Hypothesis, Measure, Relation, claim
from theorems.engine.sources import Fuzzed, Given
from theorems.thesis.ch7._excitation import (
    FUZZ_TRUST,
    GENERATED_MORE,
    GENERATED_QUICK,
    H_PE,
    H_PSD,
    PE_REACH,
    Certified,
    Instances,
    Spec,
    as_mats,
    eye,
    pe_cases,
    pulse_spec,
    scalar_spec,
    verified,
    window,
)

SEC = {"chapter": 7, "section": "7.6"}


def _geo(q: Mapping[str, Any]) -> Any:
    v0, v1, v2 = (Fraction(q[k]) for k in ("v0", "v1", "v2"))
    if v0 <= 0 or v1 <= 0 or v1 * v1 != v0 * v2:
        raise ValueError("the printed values must continue geometrically")
    r = v1 / v0
    return XS.Family.pulses(
        "m*(m+3)/2",
        f"({v0.numerator}/{v0.denominator})*({r.numerator}/{r.denominator})^m",
        name="1, 0, 1/2, 0, 0, 1/4, ...",
    )


GEO = Spec(
    "cor4-example",
    "1, 0, 1/2, 0, 0, 1/4, 0, 0, 0, ... (the values 2^-m)",
    _geo,
    {"v0": 1, "v1": Fraction(1, 2), "v2": Fraction(1, 4)},
)
HARMONIC_PULSES = pulse_spec("harmonic-pulses", "1, 0, 1/2, 0, 0, 1/3, 0, 0, 0, ... (the values 1/(m+1))", "1/(m+1)")


def _h_geo(b: Any, inputs: Mapping[str, Any]) -> bool:
    v = [Fraction(inputs[k]) for k in ("v0", "v1", "v2")]
    return v[0] > 0 and v[1] > 0 and v[1] * v[1] == v[0] * v[2]


H_GEO = Hypothesis(
    "the printed values",
    "1, 1/2, 1/4 (v0, v1, v2) continued as they begin (geometrically), each followed by one more zero than the last",
    _h_geo,
)


claim(
    "ch7.corollaries.variable-alpha-example", **SEC, label="Corollary 4 (example)", kind="example",
    form="statement",
    statement="For example, the sequence 1, 0, 1/2, 0, 0, 1/4, 0, 0, 0, ... is more easily verified to be WPE using "
    "Definition 10 and the BIP W_1 = (1, 2), W_2 = (3, 4, 5), W_3 = (5, 6, 7, 8), ... than it would be from a "
    "definition that required a uniform lower bound.",
    reading="The values continue as printed, 2^-m (1, 1/2, 1/4, ...), the m-th followed by m + 1 zeros.  WPE is "
    "refuted through (7.15): a WPE sequence has sum_k S_k = inf (ch7.wpe.sufficiency).",
    uses=("ch7.wpe.sufficiency",), hypotheses=[H_GEO],
    checks=[
        Certified(
            GEO,
            "7.15",
            True,
            statement="example-sum-diverges",
            what="1, 0, 1/2, 0, 0, 1/4, ... is WPE, so sum_k S_k = inf",
        )
    ],
    title="The example after Corollary 4 is not WPE as printed.",
    notes="""The values 2^-m; WPE needs a divergent sum.

    The kernel verifies the summable direction: sum_k S_k = sum_m 2^-m = 2, exactly, so (7.15) fails and the sequence is
    not WPE.

    Finding (section 7.6).  The harmonic values are WPE (ch7.corollaries.variable-alpha-example.corrected).""",
)


claim(
    "ch7.corollaries.variable-alpha-example.corrected", **SEC, label="Corollary 4 (example)", kind="example",
    form="statement",
    statement="Corrected: 1, 0, 1/2, 0, 0, 1/3, 0, 0, 0, ... (the values 1/(m+1)) is WPE with the BIP aligned with its "
    "nonzero terms and alpha_m = 1/(m+1), and -- the converse of Corollary 4 -- has a MEOP (a uniform lower bound after "
    "grouping the windows dyadically).",
    corrects="ch7.corollaries.variable-alpha-example",
    checks=[Certified(HARMONIC_PULSES, "WPE", True), Certified(HARMONIC_PULSES, "MEOP", True)],
    title="The harmonic reading of the example after Corollary 4.",
    notes="""The kernel verifies WPE (pulse-aligned BIP, lower bound (m+1)^-1, p-series divergence) and MEOP (dyadic groups, inf
    g >= 1/2); each quick-checked on the exact prefix.""",
)


_PRINTED_BIP = [[1, 2], [3, 5], [5, 8]]


def _bip_rel(b: Any, inputs: Mapping[str, Any]) -> Measure:
    wins = [(int(Fraction(a)), int(Fraction(c))) for a, c in inputs["W"]]
    ok, why = is_bip_prefix(wins)
    overlaps = [(w, x) for w, x in zip(wins, wins[1:]) if x[0] <= w[1]]
    return Measure(
        margin=Fraction(0 if ok else -1),
        test=">=0",
        quantities={"why": why or "a BIP prefix", "overlaps": str(overlaps)},
    )


R_BIP = Relation(
    "bip-prefix",
    "the windows are the first windows of a BIP of N_0 (consecutive from 0)",
    _bip_rel,
    trust="exact integer arithmetic",
)


claim(
    "ch7.corollaries.variable-alpha-bip", **SEC, label="Corollary 4 (example)", kind="example", form="statement",
    statement="... the BIP W_1 = (1, 2), W_2 = (3, 4, 5), W_3 = (5, 6, 7, 8), ...",
    checks=[Given(R_BIP, {"W": _PRINTED_BIP}, "the printed windows", instance=False)],
    title="The BIP printed after Corollary 4 is not a partition.",
    notes="""W_1 starts at 1 (0 is in no window) and W_2, W_3 share 5.

    Finding (section 7.6); corrected: W_m = (m(m+3)/2, ..., (m+1)(m+4)/2 - 1).""",
)


def _aligned(b: Any, inputs: Mapping[str, Any]) -> Measure:
    M = int(Fraction(inputs["M"]))
    wins = [(m * (m + 3) // 2, (m + 1) * (m + 4) // 2 - 1) for m in range(M)]
    ok, _ = is_bip_prefix(wins)
    pre = HARMONIC_PULSES.family().prefix(wins[-1][1] + 1)
    one_each = all(sum(1 for i in range(a, c + 1) if pre.mats[i][0][0] != 0) == 1 for a, c in wins)
    return Measure(margin=Fraction(0 if (ok and one_each) else -1), test=">=0", quantities={"windows": str(wins[:4])})


R_ALIGNED = Relation(
    "aligned-bip",
    "W_m = (m(m+3)/2, ..., (m+1)(m+4)/2 - 1) (W_0 = (0, 1), W_1 = (2, 3, 4), W_2 = (5, ..., 8), ...) is a BIP prefix "
    "and each window holds exactly one nonzero term",
    _aligned,
    trust="exact rationals",
)


claim(
    "ch7.corollaries.variable-alpha-bip.corrected", **SEC, label="Corollary 4 (example)", kind="example",
    form="statement",
    statement="Corrected: W_0 = (0, 1), W_1 = (2, 3, 4), W_2 = (5, 6, 7, 8), ..., W_m = (m(m+3)/2, ..., (m+1)(m+4)/2 - 1), "
    "each holding one nonzero term.",
    corrects="ch7.corollaries.variable-alpha-bip",
    checks=[Given(R_ALIGNED, {"M": 40}, "the first 40 windows", instance=False)],
    title="The BIP aligned with the nonzero terms.",
)


# ---- Corollaries 3 and 4 -------------------------------------------------------------------------------------------
SCALARS = (
    scalar_spec("harmonic", "a_k = 1/(k+1)", p=1),
    scalar_spec("sqrt-decay", "a_k = (k+1)^(-1/2)", p=Fraction(1, 2)),
    scalar_spec("inv-square", "a_k = 1/(k+1)^2", p=2),
    pulse_spec("pulses", "1, 0, 1, 0, 0, 1, ...", "1"),
    GEO,
)


def _cor3(fam: Any, d: Any, kern: Any) -> tuple[bool | None, str, frozenset[str]]:
    op, c = verified(kern, d, "OP"), verified(kern, d, "7.15")
    if op is None or c is None:
        return None, "OP or (7.15) undecided", frozenset()
    return (
        op[0].holds == c[0].holds,
        f"OP {op[0].holds} ({op[0].method}), sum = inf {c[0].holds} ({c[0].method})",
        op[1] | c[1],
    )


claim(
    "ch7.corollaries.corollary3", **SEC, label="Corollary 3", kind="corollary", form="statement",
    statement="Let (a_k) subset [0, inf). Then sum_{k=0}^inf a_k = inf if and only if there exists an OP of (a_k).",
    reading="Theorem 12 with n = 1 (and Theorem 11: WPE iff (7.15), which for n = 1 is the divergence of the sum).",
    uses=("ch7.theorem12.wpe-iff-meop", "ch7.theorem11.wpe-iff-715", "ch7.oresme.proposition6"),
    checks=[Instances(SCALARS, _cor3, "scalar-families", "sum = inf iff an OP exists")],
    title="Corollary 3: a nonnegative series diverges iff it has an Oresme partition.",
    notes="""n = 1.

    On certified scalar families (1/(k+1), (k+1)^(-1/2), 1/(k+1)^2, the pulse sequences of the chapter): the kernel's OP
    and divergence decisions agree.""",
)


def _cor4(fam: Any, d: Any, kern: Any) -> tuple[bool | None, str, frozenset[str]]:
    w = verified(kern, d, "WPE")
    if w is None:
        return None, "WPE undecided", frozenset()
    if not w[0].holds or w[0].method != "bip":
        return True, f"WPE {w[0].holds} ({w[0].method}): nothing to construct", w[1]
    c = XC.corollary4(w[0])
    v = kern.verify(c)
    return (
        v.ok,
        f"constant lower bound {c.data['inf']} on a {c.data['bip']['kind']} BIP "
        + ("accepted" if v.ok else f"rejected: {v.reason}"),
        w[1] | frozenset(v.trust),
    )


claim(
    "ch7.corollaries.corollary4", **SEC, label="Corollary 4", kind="corollary", form="statement",
    statement="The sequence (S_k) is WPE with lower bound sequence (alpha_k) if and only if it is WPE with a constant lower "
    "bound sequence alpha_k = alpha > 0.",
    uses=("ch7.theorem12.wpe-iff-meop",),
    checks=[
        Instances(
            SCALARS[:2] + (HARMONIC_PULSES,) + GENERATED_QUICK[:2],
            _cor4,
            "families",
            "WPE with a constant bound",
            more=GENERATED_MORE,
        )
    ],
    title="Corollary 4: a constant lower bound suffices.",
    notes="""On certified WPE families (1/(k+1), (k+1)^(-1/2), the harmonic pulses, the generator's PE and WPE families): the
    construction of Corollary 4 (the BIP of Theorem 12, bound alpha = inf g) is accepted by the kernel.""",
)


# ---- Proposition 7 ---------------------------------------------------------------------------------------------------
def _pe_meop(b: Any, inputs: Mapping[str, Any]) -> Measure:
    S = as_mats(inputs)
    N, alpha = int(Fraction(inputs["N"])), Fraction(inputs["alpha"])
    a = to_fmpq(alpha)
    items = [lam_min(window(S, m * (N + 1), m * (N + 1) + N)) - a for m in range(len(S) // (N + 1))]
    if not items:
        return Measure(outside="no whole window in the prefix")
    return Measure(margin=rmin(items), test=">=0", quantities={"windows": len(items)})


R_PE_MEOP = Relation(
    "pe-gives-uniform-meop",
    "for PE (N, alpha): the BIP U_0 = (0, ..., N), U_1 = (N+1, ..., 2N+1), ... has g_m = lambda_min(sum_{U_m} S) >= alpha "
    "> 0: a MEOP of constant-length windows",
    _pe_meop,
    trust=FUZZ_TRUST,
)


claim(
    "ch7.corollaries.proposition7.proof.pe-to-meop", **SEC, label="Proposition 7", kind="proof step",
    form="statement",
    statement="Sufficiency follows immediately by using the BIP U_0 = (0, ..., N), U_1 = (N + 1, ..., 2N + 1), ...",
    reading="This paragraph proves PE => a MEOP of constant-length windows, the necessity of the MEOP condition for PE "
    "(the labels 'sufficiency' and 'necessity' are swapped: a slip that leaves the proof meaningful).",
    hypotheses=[H_PSD, H_PE], checks=[Fuzzed(R_PE_MEOP, pe_cases(), note=PE_REACH)],
    title="Proposition 7's proof: PE gives a MEOP of windows of N + 1 steps.",
    notes="""The direction the paragraph proves.

    Fuzzed PE prefixes (n = 1..3, alpha at the smallest window bound): every window U_m sums to >= alpha I.

    Finding 15 of the toolkit (labels swapped).""",
)


def _h_uniform(b: Any, inputs: Mapping[str, Any]) -> bool:
    S = as_mats(inputs)
    L = int(Fraction(inputs["L"]))
    g = Fraction(inputs["g"])
    n = S[0].nrows()
    from oracles.numerics.exact import is_psd

    return (
        L >= 1
        and g > 0
        and len(S) >= 2 * L + 1
        and all(
            is_psd(window(S, m * L, m * L + L - 1) - to_fmpq(g) * eye(n))
            for m in range(len(S) // L)
        )
    )


H_UNIFORM = Hypothesis(
    "a MEOP of constant-length windows",
    "U_m = (mL, ..., mL + L - 1) with inf_m lambda_min(sum_{U_m} S) >= g > 0 on the prefix",
    _h_uniform,
)


def _meop_pe(b: Any, inputs: Mapping[str, Any]) -> Measure:
    S = as_mats(inputs)
    L = int(Fraction(inputs["L"]))
    g = Fraction(inputs["g"])
    N = 2 * L  # N = 2 |U_0|
    n = S[0].nrows()
    items = []
    for j in range(len(S) - N):
        k = -(-j // L)  # the first U_k starting at or after j: U_k subset (j, ..., j + N)
        contained = k * L + L - 1 <= j + N
        items.append(Fraction(0 if contained else -1))
        items.append(lam_min(window(S, j, j + N) - to_fmpq(g) * eye(n)))
    if not items:
        return Measure(outside="no window of N + 1 steps")
    return Measure(
        margin=rmin(to_fmpq(x) if isinstance(x, Fraction) else x for x in items),
        test=">=0",
        quantities={"N": N},
    )


R_MEOP_PE = Relation(
    "uniform-meop-gives-pe",
    "with N = 2|U_0| and alpha = inf g: for every j some U_{k(j)} lies in (j, ..., j + N), so sum_{i=0}^N S_{i+j} >= "
    "sum_{i in U_k(j)} S_i >= alpha I_n",
    _meop_pe,
    trust=FUZZ_TRUST,
)


@st.composite
def _uniform_cases(draw: Any) -> dict[str, Any]:
    L = draw(st.integers(1, 3))
    case = draw(pe_cases(n=(1, 2), length=(3 * L + 2, 3 * L + 8)))
    S = [[list(r) for r in M] for M in case["S"]]
    Sm = as_mats({"S": S})
    n = Sm[0].nrows()
    from theorems.thesis.ch7._excitation import _det_lower

    lows = [_det_lower(window(Sm, m * L, m * L + L - 1)) for m in range(len(S) // L)]
    lo = min(lows)
    g = parse_exact(lo) if lo > 0 else Fraction(1, 2**40)
    del n
    return {"S": S, "L": L, "g": g}


claim(
    "ch7.corollaries.proposition7.proof.meop-to-pe", **SEC, label="Proposition 7", kind="proof step",
    form="statement",
    statement="To prove necessity, suppose that (g_k) is a MEOP of (S_k) with BIP (U_k) of constant-length intervals and set "
    "N = 2|U_0| and alpha = inf_k g_k > 0. Since, for all k, |U_k| = N/2, for all j there exists k(j) such that U_{k(j)} "
    "subset (j, j + 1, ..., j + N), and thus sum_{i=0}^N S_{i+j} >= sum_{i in U_k(j)} S_i >= alpha.",
    reading="This paragraph proves a MEOP of constant-length windows => PE (labels swapped, as above); '>= alpha' read "
    ">= alpha I_n.",
    hypotheses=[H_PSD, H_UNIFORM], checks=[Fuzzed(R_MEOP_PE, _uniform_cases(), note=PE_REACH)],
    title="Proposition 7's proof: a uniform MEOP gives PE with N = 2|U_0|.",
    notes="""The direction the paragraph proves; alpha I_n.

    On fuzzed prefixes with a MEOP of windows of L = 1..3 steps: every window j..j+2L contains some U_k and sums to >=
    g I (exact, Arb eigenvalues).

    Finding 15 of the toolkit (labels swapped).  N = 2L - 1 already suffices.""",
)


def _prop7(fam: Any, d: Any, kern: Any) -> tuple[bool | None, str, frozenset[str]]:
    p, m = verified(kern, d, "PE"), verified(kern, d, "MEOP")
    if p is None or m is None:
        return None, "PE or MEOP undecided", frozenset()
    if p[0].holds:
        c = XC.pe_to_meop(p[0])
        v = kern.verify(c)
        return (
            v.ok,
            "PE -> a MEOP of windows of N + 1 steps, accepted" if v.ok else f"rejected: {v.reason}",
            p[1] | frozenset(v.trust),
        )
    kind = m[0].data.get("bip", {}).get("kind") if m[0].holds and m[0].method == "bip" else None
    return kind != "uniform", f"not PE; MEOP {m[0].holds} ({kind or m[0].method})", p[1] | m[1]


claim(
    "ch7.corollaries.proposition7", **SEC, label="Proposition 7", kind="proposition", form="statement",
    statement="Let (S_k) subset N^n. Then (S_k) is PE if and only if it has a MEOP whose BIP (U_k) consists of "
    "constant-length intervals. That is, for all k, k' in N_0, |U_k| = |U_k'|.",
    uses=("ch7.corollaries.proposition7.proof.pe-to-meop", "ch7.corollaries.proposition7.proof.meop-to-pe"),
    checks=[
        Instances(
            (scalar_spec("harmonic", "S_k = 1/(k+1)", p=1), pulse_spec("pulses", "1, 0, 1, 0, 0, 1, ...", "1"))
            + GENERATED_QUICK[:2],
            _prop7,
            "families",
            "PE iff a MEOP of constant-length windows",
            more=GENERATED_MORE,
        )
    ],
    title="Proposition 7: PE iff a MEOP of constant-length windows.",
    notes="""Both directions on fuzzed prefixes (the proof steps); on certified families: PE families give a MEOP of windows of
    N + 1 steps (accepted by the kernel); the non-PE WPE families' MEOPs have windows of growing length.""",
)


def _cor5(fam: Any, d: Any, kern: Any) -> tuple[bool | None, str, frozenset[str]]:
    p, c, m = verified(kern, d, "PE"), verified(kern, d, "7.15"), verified(kern, d, "MEOP")
    if p is None or c is None or m is None:
        return None, "PE, (7.15) or MEOP undecided", frozenset()
    lhs = (not p[0].holds) and c[0].holds
    variable = m[0].holds and m[0].method == "bip" and m[0].data["bip"]["kind"] != "uniform"
    rhs = variable and not p[0].holds  # no uniform MEOP iff not PE (Proposition 7)
    return (
        lhs == rhs,
        f"non-PE and GAS: {lhs}; a MEOP with a variable BIP and no uniform one: {rhs}",
        p[1] | c[1] | m[1],
    )


claim(
    "ch7.corollaries.corollary5", **SEC, label="Corollary 5", kind="corollary", form="statement",
    statement="The non-PE sequences that guarantee the GAS of RLS are exactly the sequences that have a MEOP with a "
    "variable BIP, but no MEOP with a uniform BIP.",
    uses=(
        "ch7.corollaries.proposition7",
        "ch7.theorem12.wpe-iff-meop",
        "ch7.theorem11.wpe-iff-715",
        "ch7.gas.theorem10",
    ),
    checks=[
        Instances(
            (
                scalar_spec("harmonic", "S_k = 1/(k+1)", p=1),
                HARMONIC_PULSES,
                scalar_spec("inv-square", "S_k = 1/(k+1)^2", p=2),
            )
            + GENERATED_QUICK,
            _cor5,
            "families",
            "non-PE and GAS iff a variable MEOP and no uniform one",
            more=GENERATED_MORE,
        )
    ],
    title="Corollary 5: the non-PE GAS sequences are those with only variable MEOPs.",
    notes="""On certified families (the chapter's and the generator's, every level): non-PE with (7.15) exactly when the kernel's
    MEOP has a variable BIP and the sequence is not PE (no uniform MEOP, by Proposition 7).""",
)

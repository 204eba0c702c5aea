"""Chapter 7, section 7.6: Theorem 12 (WPE iff a MEOP exists) and each step of its proof.

The proof groups the windows ``U_k`` of a WPE BIP into ``V_k = union_{j in W_k} U_j`` so that each group's
bounds ``lambda_j = lambda_min(sum_{i in U_j} S_i)`` add up to ``lambda_0``.  It takes ``(U_k)`` with every
``lambda_k > 0`` from the remark after Table 7.1; Definition 10 allows ``alpha_0 = 0`` and the remark's
positivity fails for that BIP (ch7.wpe.remark-positivity), and with ``lambda_0 = 0`` the printed construction
yields ``inf g = 0``: the step is unjustified, its statement (such a BIP exists) true after merging.  The grouping
runs exactly on BIP prefixes; on families the dyadic grouping (Theorem 12 in closed form,
:func:`oracles.excitation.constructions.theorem12`) is checked by the kernel.
"""

from __future__ import annotations

from collections.abc import Mapping
from fractions import Fraction
from typing import Any

import flint
from hypothesis import strategies as st

from oracles.excitation import constructions as XC
from oracles.numerics.exact import is_psd, lam_min, rmin, to_fmpq
from theorems.engine.claims import Hypothesis, Measure, Relation, claim
from theorems.engine.sources import Fuzzed, Given
from theorems.thesis.ch7._excitation import (
    BIP_REACH,
    FUZZ_TRUST,
    GENERATED_MORE,
    GENERATED_QUICK,
    H_BIP,
    H_PSD,
    Instances,
    as_mats,
    bip_cases,
    pe_cases,
    pulse_spec,
    scalar_spec,
    verified,
    window,
)

SEC = {"chapter": 7, "section": "7.6", "label": "Theorem 12"}
POS_REACH = (
    "BIP prefixes with every window bound positive: windows of N + 1 to N + 3 steps over prefixes inside Definition 7 "
    "(n = 1..3, alpha at the smallest window bound, weights 2^-8..2^8)"
)


def _certain_ge(x: Any, y: Any) -> bool:
    d = x - y
    return bool(d >= 0) if isinstance(d, flint.arb) else d >= 0


def _wins(inputs: Mapping[str, Any]) -> list[tuple[int, int]]:
    out, a = [], 0
    for x in inputs["L"]:
        L = int(Fraction(x))
        out.append((a, a + L - 1))
        a += L
    return out


def _lams(inputs: Mapping[str, Any]) -> tuple[list[Any], list[tuple[int, int]], list[Any]]:
    S = as_mats(inputs)
    wins = _wins(inputs)
    return [lam_min(window(S, a, c)) for a, c in wins], wins, S


def grouping(lams: list[Any], *, printed: bool) -> tuple[list[tuple[int, int]], Any]:
    """The grouping of the proof: ``W_0 = {0}`` and ``W_{k+1} = {max W_k + 1, ..., n_{k+1}}`` with the least ``n_{k+1} >
    max W_k + 1`` whose bounds add up to the threshold ``lambda_0`` (printed), or the threshold at the first positive
    bound with the windows before it merged into ``W_0`` and groups of one window allowed (corrected).  Comparisons are
    certain (Arb) or exact; groups not completed inside the prefix are left out."""
    if printed:
        thr, groups, p = lams[0], [(0, 0)], 1
        need_two = True
    else:
        j = next((i for i, v in enumerate(lams) if _certain_ge(v, 0) and not _certain_ge(0, v)), None)
        if j is None:
            return [], flint.fmpq(0)
        thr, groups, p, need_two = lams[j], [(0, j)], j + 1, False
    while p < len(lams):
        acc: Any = flint.fmpq(0)
        end = None
        for q in range(p, len(lams)):
            acc = acc + lams[q]
            if (q > p or not need_two) and _certain_ge(acc, thr):
                end = q
                break
        if end is None:
            break
        groups.append((p, end))
        p = end + 1
    return groups, thr


def _h_pos(b: Any, inputs: Mapping[str, Any]) -> bool:
    lams, _, _ = _lams(inputs)
    return all(_certain_ge(v, 0) and not _certain_ge(0, v) for v in lams)


H_POS = Hypothesis(
    "lambda_k > 0 for every k",
    "the proof's BIP (U_k): every window has lambda_min(sum_{j in U_k} S_j) > 0",
    _h_pos,
)


def _grouping_rel(b: Any, inputs: Mapping[str, Any]) -> Measure:
    lams, wins, S = _lams(inputs)
    groups, thr = grouping(lams, printed=True)
    if len(groups) < 2:
        return Measure(outside="the prefix completes fewer than two groups")
    items = []
    for i, j in groups:
        a, c = wins[i][0], wins[j][1]
        s = sum(lams[i : j + 1], flint.fmpq(0))
        if j > i:  # lambda_min(sum_{i in V_k} S_i) >= sum_{j in W_k} lambda_min(sum_{i in U_j} S_i)
            items.append(lam_min(window(S, a, c)) - s)
        if i > 0:
            items.append(s - thr)  # >= lambda_0 (g_0 = lambda_0: V_0 = U_0)
    return Measure(margin=rmin(items), test=">=0", quantities={"groups": str(groups), "lambda_0": thr})


R_GROUPING = Relation(
    "theorem12-grouping",
    "with every lambda_k > 0: the groups W_0 = {0}, W_{k+1} = {max W_k + 1, ..., n_{k+1}} (n_{k+1} > max W_k + 1, Lemma "
    "10) give lambda_min(sum_{i in V_k} S_i) >= sum_{j in W_k} lambda_min(sum_{i in U_j} S_i) >= lambda_0 and g_0 = "
    "lambda_0, so inf_k g_k = lambda_0",
    _grouping_rel,
    trust=FUZZ_TRUST,
)


@st.composite
def _positive_bips(draw: Any) -> dict[str, Any]:
    """BIP prefixes whose windows all have lambda_min > 0: windows of at least N + 1 steps of a sequence inside
    Definition 7 on the prefix (each holds a PE window, so its bound is >= alpha > 0)."""
    case = draw(pe_cases(n=(1, 3), length=(8, 16)))
    N, K = case["N"], len(case["S"])
    lengths, used = [], 0
    while used + N + 1 <= K:
        L = draw(st.integers(N + 1, N + 3))
        if used + L > K:
            L = N + 1
        lengths.append(L)
        used += L
    return {"S": case["S"][:used], "L": lengths, "alpha": [Fraction(0)] * len(lengths)}


claim(
    "ch7.theorem12.proof.grouping", **SEC, kind="proof step", form="inequality",
    statement="Define W_0 = {0} ... Lemma 10 implies that there exists n_{k+1} > max(W_k) + 1 such that sum_{j=max(W_k)+1}^"
    "{n_{k+1}} lambda_j >= lambda_0. Defining W_{k+1} = {max(W_k) + 1, ..., n_{k+1}}, ... for all 0 <= j+1 <= k, "
    "sum_{i in W_j} lambda_i >= lambda_0 ... V_k = union_{j in W_k} U_j ... lambda_min(sum_{i in V_k} S_i) = "
    "lambda_min(sum_{j in W_k} sum_{i in U_j} S_i) >= sum_{j in W_k} lambda_min(sum_{i in U_k} S_i) >= lambda_0, it "
    "follows that inf_k lambda_min(sum_{i in V_k} S_i) = lambda_0 > 0.",
    reading="'0 <= j+1 <= k' read '0 <= j <= k+1'; 'U_k' inside the last sum read 'U_j' (typos); under the proof's "
    "assumption lambda_k > 0 for every k.",
    uses=("ch7.oresme.lemma10",), hypotheses=[H_PSD, H_POS],
    checks=[Fuzzed(R_GROUPING, _positive_bips(), note=POS_REACH)],
    title="Theorem 12's proof: the grouping and its display.",
    notes="""The two index typos; lambda_k > 0.

    The printed grouping on fuzzed BIP prefixes (n = 1..3, 4-9 windows, every lambda_k > 0): each group's lambda_min
    against the sum of its windows' bounds and lambda_0, and g_0 = lambda_0 (exact rationals, Arb eigenvalues, certain
    comparisons).

    Finding 7 of the toolkit: U_k written for U_j, and 0 <= j+1 <= k for 0 <= j <= k+1.""",
)


def _h_s0c(b: Any, inputs: Mapping[str, Any]) -> bool:
    return Fraction(inputs["s0"]) >= 0 and Fraction(inputs["c"]) > 0


H_S0C = Hypothesis(
    "Definition 10's data (S_0 = s0 >= 0, S_k = c > 0)",
    "the singleton BIP with alpha_0 = s0, alpha_k = c: WPE by Definition 10 (sum alpha = inf)",
    _h_s0c,
    relations=("printed-construction-inf",),
)


def _gap(b: Any, inputs: Mapping[str, Any]) -> Measure:
    s0, c = Fraction(inputs["s0"]), Fraction(inputs["c"])
    lams = [to_fmpq(s0)] + [to_fmpq(c)] * 11
    groups, thr = grouping(lams, printed=True)
    return Measure(margin=thr, test=">0", quantities={"groups": str(groups), "inf g = lambda_0": thr})


R_GAP = Relation(
    "printed-construction-inf",
    "from Definition 10's BIP the printed construction gives inf_k g_k = lambda_0 > 0",
    _gap,
    trust="exact rationals",
)


def _merge_runs(b: Any, inputs: Mapping[str, Any]) -> Measure:
    """Merge every run of windows with lambda_min = 0 into the next window with a positive bound."""
    lams, wins, S = _lams(inputs)
    merged, start = [], 0
    for m, v in enumerate(lams):
        if _certain_ge(v, 0) and not _certain_ge(0, v):
            merged.append((start, m))
            start = m + 1
    if not merged:
        return Measure(outside="no window with a positive bound in the prefix")
    # the merged window's sum is >= the positive window's (the zero windows add S_i >= 0), exactly: lambda_min >= lambda_j
    bad = sum(1 for i, j in merged if not is_psd(window(S, wins[i][0], wins[j][1]) - window(S, wins[j][0], wins[j][1])))
    return Measure(margin=Fraction(-bad), test=">=0", quantities={"merged": str(merged)})


R_MERGE_RUNS = Relation(
    "merge-zero-runs",
    "merging each run of windows with lambda_min = 0 into the next window with lambda_min > 0 gives a BIP whose every "
    "window has lambda_min > 0 (at least the positive bound); the bounds' sum still diverges",
    _merge_runs,
    trust=FUZZ_TRUST,
)


claim(
    "ch7.theorem12.proof.bip-choice", **SEC, kind="proof step", form="statement",
    statement="To prove necessity, suppose that (S_k) is WPE and let (U_k) be a BIP such that, for all k in N_0, "
    "lambda_min(sum_{j in U_k} S_j) > 0 and sum_{k=0}^inf lambda_min(sum_{j in U_k} S_j) = inf. ... Since lambda_0 > 0 "
    "by construction, ...",
    reading="The statement: a WPE sequence has such a BIP (checked by merging windows).  Its justification is the remark "
    "after Table 7.1 applied to the BIP of Definition 10, checked as the construction the proof then runs on it.",
    uses=("ch7.wpe.remark-positivity",),
    hypotheses=[
        Hypothesis(H_PSD.name, H_PSD.text, H_PSD.fn, relations=("merge-zero-runs",)),
        Hypothesis(H_BIP.name, H_BIP.text, H_BIP.fn, relations=("merge-zero-runs",)),
        H_S0C,
    ],
    checks=[
        Fuzzed(R_MERGE_RUNS, bip_cases(n=(1, 3), windows=(2, 7))),
        Given(R_GAP, {"s0": 0, "c": 1}, "S = (0, 1, 1, ...), singleton BIP", instance=False, role="justification"),
    ],
    title="Theorem 12's proof assumes a BIP with every window bound positive -- true, but not given by Definition 10.",
    notes="""Statement: existence; justification: the remark after Table 7.1.

    The statement: on fuzzed BIP prefixes with zero bounds, merging each run of zero windows into the next positive one
    leaves every window with lambda_min at least that bound (exact).  The justification: S = (0, 1, 1, ...) with the
    singleton BIP is WPE by Definition 10 (alpha_0 = 0, alpha_k = 1), and the printed construction on it has threshold
    lambda_0 = 0, so inf g = 0: no MEOP from that BIP (oracles.excitation.constructions.theorem12_gap_witness).

    Finding 7 of the toolkit (the proof needs lambda_0 > 0).""",
)


def _corrected(b: Any, inputs: Mapping[str, Any]) -> Measure:
    lams, wins, S = _lams(inputs)
    groups, thr = grouping(lams, printed=False)
    if not groups:
        return Measure(outside="no window with a positive bound in the prefix")
    items = [thr]  # the threshold is positive
    for g_i, (i, j) in enumerate(groups):
        if g_i > 0:  # the group's bounds reach the threshold (the first group's sum is the threshold itself)
            items.append(sum(lams[i : j + 1], flint.fmpq(0)) - thr)
        if j > i:  # superadditivity (a single window is its own bound)
            items.append(lam_min(window(S, wins[i][0], wins[j][1])) - sum(lams[i : j + 1], flint.fmpq(0)))
    return Measure(
        margin=rmin(items), test=">=0" if len(items) > 1 else ">0", quantities={"groups": str(groups), "threshold": thr}
    )


R_CORRECTED = Relation(
    "theorem12-corrected-grouping",
    "threshold the first positive window bound lambda_j, W_0 = {0, ..., j} (the zero windows merged), later groups the "
    "least runs whose bounds reach it: every group has lambda_min >= lambda_j > 0, a MEOP",
    _corrected,
    trust=FUZZ_TRUST,
)


claim(
    "ch7.theorem12.proof.bip-choice.corrected", **SEC, kind="proof step", form="statement",
    statement="Corrected: from any BIP of Definition 10 (alpha_k >= 0, sum alpha_k = inf), take the threshold at the first "
    "window with lambda_min > 0, merge the windows before it into the first group, and group the rest until their bounds "
    "reach the threshold: inf g >= that bound > 0.",
    corrects="ch7.theorem12.proof.bip-choice", hypotheses=[H_PSD, H_BIP],
    checks=[Fuzzed(R_CORRECTED, bip_cases(n=(1, 3), windows=(2, 8)), note=BIP_REACH)],
    title="Theorem 12's construction from any WPE BIP.",
    notes="The corrected grouping on fuzzed BIP prefixes with zero bounds (exact rationals, Arb eigenvalues).",
)


def _suff(b: Any, inputs: Mapping[str, Any]) -> Measure:
    lams, _, _ = _lams(inputs)
    lo = rmin(lams)
    acc: Any = flint.fmpq(0)
    items = []
    for m, v in enumerate(lams):
        acc = acc + v
        items.append(acc - (m + 1) * lo)  # sum_{k<=m} alpha_k with alpha_k = g_k >= (m+1) inf g
    return Measure(margin=rmin(items), test=">=0", quantities={"inf g": lo})


R_SUFF = Relation(
    "meop-gives-wpe",
    "alpha_k = g_k: the window inequalities hold by definition and sum_{k<=m} alpha_k >= (m+1) inf g -> inf",
    _suff,
    trust=FUZZ_TRUST,
)


claim(
    "ch7.theorem12.proof.sufficiency", **SEC, kind="proof step", form="statement",
    statement="Let (g_k) be a MEOP of (S_k). Then sufficiency follows immediately from setting alpha_k = g_k for all k in N_0.",
    hypotheses=[H_PSD, H_POS], checks=[Fuzzed(R_SUFF, _positive_bips(), note=POS_REACH)],
    title="Theorem 12's proof: a MEOP is WPE data.",
    notes="On fuzzed BIP prefixes with positive bounds: the partial sums of alpha_k = g_k grow at least like (m+1) inf g.",
)


THESIS = (
    scalar_spec("harmonic", "S_k = 1/(k+1)", p=1),
    pulse_spec("pulses", "1, 0, 1, 0, 0, 1, ...", "1"),
    pulse_spec("harmonic-pulses", "1, 0, 1/2, 0, 0, 1/3, ...", "1/(m+1)"),
    scalar_spec("inv-square", "S_k = 1/(k+1)^2", p=2),
)


def _t12(fam: Any, d: Any, kern: Any) -> tuple[bool | None, str, frozenset[str]]:
    w, m = verified(kern, d, "WPE"), verified(kern, d, "MEOP")
    if w is None or m is None:
        return None, "WPE or MEOP undecided", frozenset()
    if w[0].holds != m[0].holds:
        return False, f"WPE {w[0].holds}, MEOP {m[0].holds}", w[1] | m[1]
    if w[0].holds and w[0].method == "bip":
        built = XC.theorem12(w[0])
        v = kern.verify(built)
        return (
            v.ok,
            f"Theorem 12's construction ({built.data['bip']['kind']} BIP, inf g >= {built.data['inf']}) "
            + ("accepted by the kernel" if v.ok else f"rejected: {v.reason}"),
            w[1] | frozenset(v.trust),
        )
    return True, f"WPE {w[0].holds} ({w[0].method}), MEOP {m[0].holds} ({m[0].method})", w[1] | m[1]


claim(
    "ch7.theorem12.wpe-iff-meop", **SEC, kind="theorem", form="statement",
    statement="The sequence (S_k) subset N^n is WPE if and only if it has a MEOP.",
    uses=(
        "ch7.theorem12.proof.sufficiency",
        "ch7.theorem12.proof.bip-choice",
        "ch7.theorem12.proof.grouping",
        "ch7.oresme.lemma10",
    ),
    hypotheses=[H_PSD, H_BIP],
    checks=[
        Fuzzed(R_CORRECTED, bip_cases(n=(1, 3), windows=(2, 8)), note=BIP_REACH),
        Instances(THESIS + GENERATED_QUICK, _t12, "families", "WPE iff MEOP", more=GENERATED_MORE),
    ],
    title="Theorem 12: WPE iff a MEOP exists.",
    notes="""Necessity on fuzzed BIP prefixes (the corrected grouping, exact).  On certified families (1/(k+1), the pulse
    sequences of the chapter, 1/(k+1)^2 and the generator's, one per level, n = 2): the WPE certificate's BIP grouped by
    Theorem 12 in closed form (oracles.excitation.constructions.theorem12: the dyadic grouping when the bounds decay) is
    a MEOP the kernel accepts; where WPE fails, so does MEOP.""",
)

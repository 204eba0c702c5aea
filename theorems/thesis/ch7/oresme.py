"""Chapter 7, section 7.6: Oresme's divergence proof of the harmonic series and its BIP, Definitions 11-12 (OP,
MEOP), Proposition 6 and Lemma 10 with its proof.

Oresme's groups are decided exactly (the termwise bound proved by z3, the group sums fuzzed); the OP of
``1/(k+1)`` is the kernel's dyadic certificate.  Lemma 10 is checked on certified divergent families
(harmonic, ``1/(k+3)``, pulses with growing gaps and constant or harmonic weights) by an exact search for
``n > p``.
"""

from __future__ import annotations

from collections.abc import Mapping
from fractions import Fraction
from typing import Any

import flint
import sympy as sp
from hypothesis import strategies as st

from oracles.excitation.findings import is_bip_prefix
from oracles.numerics.exact import lam_min, to_fmpq
from theorems.engine.claims import Hypothesis, Measure, Relation, claim
from theorems.engine.sources import Fuzzed, Given, Proved, rel
from theorems.engine.symbolic import Statement
from theorems.thesis.ch7._excitation import (
    BIP_REACH,
    FUZZ_TRUST,
    H_BIP,
    H_PSD,
    Certified,
    as_mats,
    bip_cases,
    decision,
    pulse_spec,
    scalar_spec,
    window,
)

SEC = {"chapter": 7, "section": "7.6"}
HARMONIC = scalar_spec("harmonic", "a_k = 1/(k+1) (the harmonic series 1/j, j = k + 1)", p=1)


# ---- Oresme's display ---------------------------------------------------------------------------------------
i_, t_ = sp.symbols("i t", positive=True)
TERMWISE = Statement(
    "oresme-termwise",
    "0 < i <= t implies 1/i >= 1/t (each term of a group (2^(j-1), 2^j] is at least 2^-j)",
    (i_, t_),
    (("0 < i", rel(i_, ">", 0)), ("i <= t", rel(i_, "<=", t_))),
    rel(1 / i_, ">=", 1 / t_),
)


def _group(b: Any, inputs: Mapping[str, Any]) -> Measure:
    j = int(Fraction(inputs["j"]))
    if not 1 <= j <= 14:
        return Measure(outside="j in 1..14")
    g = sum((Fraction(1, i) for i in range(2 ** (j - 1) + 1, 2**j + 1)), Fraction(0))
    return Measure(
        margin=to_fmpq(g) - flint.fmpq(1, 2), test=">=0", quantities={"group sum": g}
    )


R_GROUP = Relation(
    "oresme-groups",
    "1/(2^(j-1)+1) + ... + 1/2^j >= 2^(j-1) / 2^j = 1/2 (the groups (1/3 + 1/4), (1/5 + ... + 1/8), ...)",
    _group,
    trust="exact rationals",
)
_J = st.fixed_dictionaries({"j": st.integers(1, 14)})
_TW = st.builds(
    lambda i, d: {"i": i, "t": i + d},
    st.fractions(min_value=Fraction(1, 2**10), max_value=2**20, max_denominator=2**10),
    st.fractions(min_value=0, max_value=2**20, max_denominator=2**10),
)


claim(
    "ch7.oresme.harmonic-display", **SEC, label="Section 7.6 (Oresme)", kind="example", form="inequality",
    statement="1 + 1/2 + 1/3 + 1/4 + ... = 1 + 1/2 + (1/3 + 1/4) + (1/5 + 1/6 + 1/7 + 1/8) + ... >= 1 + 1/2 + (1/4 + 1/4) "
    "+ (1/8 + 1/8 + 1/8 + 1/8) + ... = 1 + 1/2 + 1/2 + 1/2 + ... = inf.",
    checks=[Proved(TERMWISE, _TW), Fuzzed(R_GROUP, _J)], title="Oresme's divergence proof of the harmonic series.",
    notes="""z3 proves the termwise bound 1/i >= 1/t for 0 < i <= t (each of the 2^(j-1) terms of group j is >= 2^-j); the group
    sums are >= 1/2, exactly, for the groups up to j = 14 (fuzzed).""",
)


def _obip(b: Any, inputs: Mapping[str, Any]) -> Measure:
    K = int(Fraction(inputs["K"]))
    if not 2 <= K <= 14:
        return Measure(outside="K in 2..14")
    # W_1 = (1), W_2 = (2), W_k = (2^(k-2) + 1, ..., 2^(k-1)) for k >= 3, as intervals of N = {1, 2, ...}
    wins = [(1, 1), (2, 2)] + [(2 ** (k - 2) + 1, 2 ** (k - 1)) for k in range(3, K + 1)]
    shifted = [(a - 1, c - 1) for a, c in wins]  # as a BIP of N_0 (a_k = 1/(k+1))
    ok, why = is_bip_prefix(shifted)
    g = [sum((Fraction(1, i) for i in range(a, c + 1)), Fraction(0)) for a, c in wins]
    inf_ok = min(g) == Fraction(1, 2) and g[1] == Fraction(1, 2)
    return Measure(
        margin=Fraction(0 if (ok and inf_ok) else -1),
        test=">=0",
        quantities={"g_1..g_4": str(g[:4]), "min g": min(g), "BIP of N_0 after the shift": why or "yes"},
    )


R_OBIP = Relation(
    "oresme-bip",
    "W_1 = (1), W_2 = (2), W_3 = (3, 4), W_4 = (5, ..., 8), ... partition N = {1, 2, ...} into consecutive bounded "
    "intervals (a BIP once shifted to N_0), and g_k = sum_{j in W_k} 1/j has min g = g_2 = 1/2 over the first K groups",
    _obip,
    trust="exact rationals",
)


claim(
    "ch7.oresme.harmonic-bip", **SEC, label="Section 7.6 (Oresme)", kind="example", form="statement",
    statement="This proof implicitly uses the BIP W_1 = (1), W_2 = (2), W_3 = (3, 4), W_4 = (5, 6, 7, 8), ... to define "
    "g_k = sum_{j in W_k} 1/j. Since inf_{k in N_0} g_k = 1/2 > 0, it follows that sum_{k=1}^inf g_k = inf and hence "
    "sum_{k=1}^inf 1/k = inf.",
    reading="The windows partition N = {1, 2, ...} (where 1/j is defined) and are indexed from 1; as a BIP of N_0 (section "
    "7.5) they are read shifted (a_k = 1/(k+1), W_0 = (0), W_1 = (1), W_2 = (2, 3), ...), the infimum over k >= 1: an "
    "index shift that leaves the argument meaningful.",
    checks=[
        Given(R_OBIP, {"K": 14}, "the first 14 groups", instance=False),
        Proved(TERMWISE, _TW),
        Certified(HARMONIC, "OP", True),
    ],
    title="Oresme's BIP and inf g = 1/2.",
    notes="""Indices shifted to N_0.

    The first 14 windows (exact): consecutive, g_2 = 1/2 the least; every later g_k >= 1/2 by the termwise bound (z3);
    the kernel verifies an OP of 1/(k+1) (the dyadic grouping, inf g >= 1/2).""",
)


# ---- Definitions 11-12, Proposition 6 ------------------------------------------------------------------------
def _g_range(b: Any, inputs: Mapping[str, Any], scalar: bool) -> Measure:
    S = as_mats(inputs)
    out, a = [], 0
    for x in inputs["L"]:
        L = int(Fraction(x))
        W = window(S, a, a + L - 1)
        out.append(W[0, 0] if scalar else lam_min(W))
        a += L
    m = out[0]
    for v in out[1:]:
        m = m.min(v) if isinstance(m, flint.arb) else (v.min(m) if isinstance(v, flint.arb) else min(m, v))
    return Measure(margin=m, test=">=0", quantities={"min g_k": m})


R_OP = Relation(
    "op-in-[0,inf)",
    "for (a_k) subset [0, inf) and a BIP, g_k = sum_{j in W_k} a_j lies in [0, inf) (the codomain Definition 11 gives)",
    lambda b, x: _g_range(b, x, True),
    trust="exact rationals",
)
R_MEOP = Relation(
    "meop-in-[0,inf)",
    "for (S_k) subset N^n and a BIP, g_k = lambda_min(sum_{j in W_k} S_j) lies in [0, inf) (Definition 12's codomain)",
    lambda b, x: _g_range(b, x, False),
    trust=FUZZ_TRUST,
)


claim(
    "ch7.oresme.definition11", **SEC, label="Definition 11", kind="definition", form="well-formed",
    statement="The sequence (g_k) subset [0, inf) is an Oresme partition (OP) of the sequence (a_k) subset [0, inf) if there "
    "exists a BIP (W_k) of N_0 such that g_k = sum_{j in W_k} a_j and inf_{k in N_0} g_k > 0.",
    hypotheses=[H_PSD, H_BIP], checks=[Fuzzed(R_OP, bip_cases(n=(1, 1)))],
    title="Definition 11: Oresme partitions.",
    notes="The g_k land in [0, inf) for nonnegative sequences and any BIP (fuzzed scalar BIP prefixes, exact).",
)


claim(
    "ch7.oresme.definition12", **SEC, label="Definition 12", kind="definition", form="well-formed",
    statement="The sequence (g_k) subset [0, inf) is a minimum eigenvalue Oresme partition (MEOP) of (S_k) subset N^n if there "
    "exists a BIP (W_k) of N_0 such that g_k = lambda_min(sum_{j in W_k} S_j) and inf_{k in N_0} g_k > 0.",
    hypotheses=[H_PSD, H_BIP], checks=[Fuzzed(R_MEOP, bip_cases())],
    title="Definition 12: minimum eigenvalue Oresme partitions.",
    notes="The g_k land in [0, inf) (fuzzed BIP prefixes, n = 1..3, exact rationals and Arb eigenvalues).",
)


def _prop6(b: Any, inputs: Mapping[str, Any]) -> Measure:
    S = as_mats(inputs)
    g, a, items = [], 0, []
    for x in inputs["L"]:
        L = int(Fraction(x))
        g.append(window(S, a, a + L - 1)[0, 0])
        a += L
        # sum_{j <= max W_m} a_j = g_0 + ... + g_m >= (m + 1) inf g
        items.append(window(S, 0, a - 1)[0, 0] - len(g) * min(g))
    return Measure(margin=min(items), test=">=0", quantities={"windows": len(g)})


R_P6 = Relation(
    "prop6-finite",
    "sum_{j=0}^{max W_m} a_j = g_0 + ... + g_m >= (m + 1) inf_k g_k, which diverges when inf g > 0",
    _prop6,
    trust="exact rationals",
)


claim(
    "ch7.oresme.proposition6", **SEC, label="Proposition 6", kind="proposition", form="statement",
    statement="If (a_k) subset [0, inf) has an OP, then sum_{k=0}^inf a_k = inf.", hypotheses=[H_PSD, H_BIP],
    checks=[Fuzzed(R_P6, bip_cases(n=(1, 1)), note=BIP_REACH)],
    title="Proposition 6: an Oresme partition forces divergence.",
    notes="The finite form on fuzzed scalar BIP prefixes (exact).",
)


# ---- Lemma 10 -------------------------------------------------------------------------------------------------------
DIVERGENT = (
    HARMONIC,
    scalar_spec("shifted-harmonic", "a_k = 1/(k+3)", p=1, a=3),
    pulse_spec("pulses", "1, 0, 1, 0, 0, 1, ...", "1"),
    pulse_spec("harmonic-pulses", "1, 0, 1/2, 0, 0, 1/3, ...", "1/(m+1)"),
)


def _h_div(b: Any, inputs: Mapping[str, Any]) -> bool:
    f = int(Fraction(inputs["f"]))
    if not 0 <= f < len(DIVERGENT):
        return False
    c = decision(DIVERGENT[f]).certificates.get("7.15")
    return c is not None and c.holds


H_DIV = Hypothesis(
    "sum a_k = inf",
    "(a_k) subset [0, inf) with a divergent sum: one of the certified divergent families (the kernel's (7.15) certificate)",
    _h_div,
)


def _lemma10(b: Any, inputs: Mapping[str, Any]) -> Measure:
    f, p = int(Fraction(inputs["f"])), int(Fraction(inputs["p"]))
    if p < 0:
        return Measure(outside="p in N_0")
    fam = DIVERGENT[f].family()
    K = 16 * (p + 2)
    while True:  # the prefix grows until the tail from p reaches a_0 (it must: the sum diverges)
        a = [M[0][0] for M in fam.prefix(K).mats]
        a0, tot = a[0], Fraction(0)
        for n_ in range(p, len(a)):
            tot += a[n_]
            if n_ > p and tot >= a0:
                return Measure(
                    margin=to_fmpq(tot) - to_fmpq(a0),
                    test=">=0",
                    quantities={"n": n_, "a_0": a0},
                )
        if K >= 20000:
            break
        K = min(4 * K, 20000)
    raise ArithmeticError("no n found within the exact prefix")


R_L10 = Relation(
    "lemma10",
    "for every p in N_0 some n > p has sum_{j=p}^n a_j >= a_0 (found by exact search on the family's prefix)",
    _lemma10,
    trust="exact rationals",
)


claim(
    "ch7.oresme.lemma10", **SEC, label="Lemma 10", kind="lemma", form="existence",
    statement="Let (a_k) subset [0, inf) satisfy sum_{k=0}^inf a_k = inf. Then, for all p in N_0, there exists n > p such "
    "that sum_{j=p}^n a_j >= a_0.",
    uses=("ch7.oresme.lemma10.proof",), hypotheses=[H_DIV],
    checks=[
        Fuzzed(
            R_L10,
            st.fixed_dictionaries({"f": st.integers(0, len(DIVERGENT) - 1), "p": st.integers(0, 30)}),
            note="divergent families 1/(k+1), 1/(k+3), pulses with growing gaps (weights 1 and 1/(m+1)); p up to 30",
        )
    ],
    title="Lemma 10: every tail of a divergent series reaches a_0.",
    notes="""On certified divergent families (1/(k+1), 1/(k+3), pulses with growing gaps and weights 1 or 1/(m+1)), for
    fuzzed p an n > p with sum_{j=p}^n a_j >= a_0, found and decided exactly.""",
)


def _h_contra(b: Any, inputs: Mapping[str, Any]) -> bool:
    a = [Fraction(x) for x in inputs["a"]]
    ell = int(Fraction(inputs["l"]))
    if any(x < 0 for x in a) or not 0 <= ell < len(a):
        return False
    return all(sum(a[ell : n_ + 1], Fraction(0)) < a[0] for n_ in range(ell + 1, len(a)))


H_CONTRA = Hypothesis(
    "the contrapositive's assumption",
    "a_k >= 0 and, for all n > l in the prefix, sum_{j=l}^n a_j < a_0",
    _h_contra,
)


def _l10proof(b: Any, inputs: Mapping[str, Any]) -> Measure:
    a = [Fraction(x) for x in inputs["a"]]
    ell = int(Fraction(inputs["l"]))
    items = [sum(a[:ell], Fraction(0)) + a[0] - sum(a[: n_ + 1], Fraction(0)) for n_ in range(ell + 1, len(a))]
    if not items:
        return Measure(outside="no n > l in the prefix")
    m = min(items)
    return Measure(margin=to_fmpq(m), test=">=0")


R_L10P = Relation(
    "lemma10-proof",
    "for all n > l: sum_{j=0}^n a_j = sum_{j=0}^{l-1} a_j + sum_{j=l}^n a_j <= sum_{j=0}^{l-1} a_j + a_0 (bounded "
    "partial sums)",
    _l10proof,
    trust="exact rationals",
)


@st.composite
def _contra_cases(draw: Any) -> dict[str, Any]:
    K = draw(st.integers(3, 10))
    a0 = Fraction(draw(st.integers(1, 8)))
    ell = draw(st.integers(1, K - 2))  # l = 0 cannot satisfy the assumption: sum_{j=0}^n a_j >= a_0
    a = [a0] + [Fraction(draw(st.integers(0, 8))) for _ in range(K - 1)]
    budget = a0  # keep sum_{j=l}^n a_j < a_0 for n > l
    for j in range(ell, K):
        cap = max(budget - Fraction(1, 2**10), Fraction(0))
        a[j] = min(a[j] / 8, cap / 2)
        budget -= a[j]
    return {"a": a, "l": ell}


claim(
    "ch7.oresme.lemma10.proof", **SEC, label="Lemma 10", kind="proof step", form="inequality",
    statement="Since the result is immediate for a_0 = 0, let a_0 > 0 and suppose for contrapositive that there exists l >= "
    "0 such that, for all n > l, sum_{j=l}^n a_j < a_0. Hence, for all n > l, sum_{j=0}^n a_j = sum_{j=0}^{l-1} a_j + "
    "sum_{j=l}^n a_j <= sum_{j=0}^{l-1} a_j + a_0, and thus sum_k a_k is finite.",
    hypotheses=[H_CONTRA], checks=[Fuzzed(R_L10P, _contra_cases())],
    title="Lemma 10's proof: the contrapositive bounds the partial sums.",
    notes="""On fuzzed nonnegative prefixes satisfying the contrapositive's assumption (l >= 1
    ...), the bound at every n > l, exactly (l = 0 never satisfies the assumption when a_0 > 0).""",
)

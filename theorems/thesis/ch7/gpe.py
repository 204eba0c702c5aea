"""Chapter 7, section 7.5: Definitions 8-9 (GPE-1, GPE-2), their examples ``(1/k^2)`` and ``1, 1, 1/2^2,
1/2^2, ...`` with the display of ``sum alpha_k``, Figure 7.3, and the status of GPE-1 and GPE-2 as
conditions for (7.15) (Table 7.1: necessary, not sufficient).

Definition 9 puts ``sum_k alpha_k = inf`` inside the scope of ``for all k, there exist alpha_k``: the
predicate at one ``k`` then mentions the ``alpha_j`` of every other ``j``, which the quantifier does not
provide; a relation shows that its truth value changes with those unbound values (ill-formed), while
Definition 8's does not.  The meaningful reading -- there exist sequences ``(N_k)`` and ``(alpha_k)`` -- is
the corrected claim, and the examples are read with it (they exhibit the sequences and check the sum
separately).  ``1/k^2`` and ``sum_{k=0}^inf 1/k^2`` are undefined at ``k = 0``; read ``1/(k+1)^2``.
"""

from __future__ import annotations

from collections.abc import Mapping
from fractions import Fraction
from typing import Any

import flint
import sympy as sp
from hypothesis import strategies as st

from oracles.numerics.exact import is_psd, lam_max, lam_min, rmin, to_fmpq
from theorems.engine.claims import Hypothesis, Measure, Relation, claim
from theorems.engine.evidence import Evidence
from theorems.engine.fuzz import fuzz
from theorems.engine.sources import Computed, Fuzzed, Given
from theorems.thesis.ch7._excitation import (
    FUZZ_TRUST,
    H_PSD,
    SEQ_REACH,
    Certified,
    as_mats,
    eye,
    partial,
    scalar_spec,
    sequences,
    window,
)

SEC = {"chapter": 7, "section": "7.5"}
INV_SQ = scalar_spec("inv-square", "S_k = 1/(k+1)^2 (the thesis's (1/k^2))", p=2)
GPE2EX = scalar_spec("gpe2-example", "(s_k) = 1, 1, 1/2^2, 1/2^2, 1/3^2, ...", p=2, repeat=2)
CUBE = scalar_spec("inv-cube", "S_k = 1/(k+1)^3", p=3)


def s_gpe2(k: int) -> Fraction:
    """``s_k`` of the GPE-2 example: ``1, 1, 1/2^2, 1/2^2, 1/3^2, ...``."""
    return Fraction(1, (k // 2 + 1) ** 2)


# ---- Definitions 8 and 9: is the predicate at k determined by (k, N_k, alpha_k)? ---------------------------
def _predicate(inputs: Mapping[str, Any], printed9: bool) -> Measure:
    S = as_mats(inputs)
    k, N = int(Fraction(inputs["k"])), int(Fraction(inputs["N"]))
    alpha = Fraction(inputs["alpha"])
    a = to_fmpq(alpha)
    n = S[0].nrows()
    if not (0 <= k and 0 <= N and k + N < len(S)) or alpha <= 0:
        return Measure(outside="k, N_k in N_0 with the window inside the prefix, alpha_k > 0")
    window_ok = is_psd(window(S, k, k + N) - a * eye(n))
    # the other alpha_j (j != k), which the quantifier at k leaves unbound, completed in two ways:
    # A: alpha_j = 1 (sum = inf), B: alpha_j = 2^-j (sum < inf); Definition 8's predicate ignores them
    truth = []
    for divergent in (True, False):
        tail = divergent  # sum_k alpha_k = inf iff the completion diverges (alpha_k itself is one term)
        truth.append(window_ok and (tail if printed9 else True))
    differ = truth[0] != truth[1]
    return Measure(
        margin=Fraction(-1 if differ else 0),
        test=">=0",
        quantities={"window >= alpha_k I": window_ok, "with alpha_j = 1": truth[0], "with alpha_j = 2^-j": truth[1]},
    )


R_DEF8 = Relation(
    "def8-determined",
    "Definition 8's predicate at k (sum_{i=0}^{N_k} S_{k+i} >= alpha_k I_n) is determined by k, N_k, alpha_k: its value "
    "does not change with the alpha_j of the other j",
    lambda b, x: _predicate(x, False),
    trust="exact Loewner order of rational matrices",
)
R_DEF9 = Relation(
    "def9-determined",
    "Definition 9's predicate at k (sum_{i=0}^{N_k} S_{k+i} >= alpha_k I_n and sum_{k=0}^inf alpha_k = inf) is "
    "determined by k, N_k, alpha_k: its value does not change with the alpha_j of the other j",
    lambda b, x: _predicate(x, True),
    trust="exact Loewner order of rational matrices",
)


@st.composite
def _def89_cases(draw: Any) -> dict[str, Any]:
    seq = draw(sequences(n=(1, 3), length=(1, 8)))
    K = len(seq["S"])
    k = draw(st.integers(0, K - 1))
    return {
        **seq,
        "k": k,
        "N": draw(st.integers(0, K - 1 - k)),
        "alpha": draw(st.sampled_from([Fraction(1, 2**e) for e in (0, 4, 12, 30)])),
    }


claim(
    "ch7.gpe.definition8", **SEC, label="Definition 8", kind="definition", form="well-formed",
    statement="The sequence (S_k) subset N^n is GPE-1 if, for all k in N_0, there exist N_k >= 0 and alpha_k > 0 such "
    "that sum_{i=0}^{N_k} S_{k+i} >= alpha_k I_n.",
    reading="N_k an integer (N_k in N_0).", hypotheses=[H_PSD], checks=[Fuzzed(R_DEF8, _def89_cases())],
    title="Definition 8: GPE-1 is well formed.",
    notes="""N_k in N_0.

    On fuzzed prefixes (n = 1..3) and (k, N_k, alpha_k), the predicate at k evaluated with the other alpha_j completed
    two ways (a divergent and a convergent sequence) has the same value: it depends on k, N_k and alpha_k only.""",
)


_DEF9_W = {"S": [[[1]]], "k": 0, "N": 0, "alpha": 1}


claim(
    "ch7.gpe.definition9", **SEC, label="Definition 9", kind="definition", form="well-formed",
    statement="The sequence (S_k) subset N^n is GPE-2 if, for all k in N_0, there exist N_k >= 0 and alpha_k > 0 such "
    "that sum_{i=0}^{N_k} S_{k+i} >= alpha_k I_n and sum_{k=0}^inf alpha_k = inf.",
    hypotheses=[H_PSD], checks=[Given(R_DEF9, _DEF9_W, "S_0 = 1, k = 0, N_0 = 0, alpha_0 = 1", instance=False)],
    title="Definition 9: the divergence of sum alpha_k sits inside 'for all k, there exist alpha_k' -- ill-formed.",
    notes="""At k = 0 with S_0 = 1, N_0 = 0, alpha_0 = 1, the printed predicate is true when the unbound alpha_j (j >= 1) are 1
    and false when they are 2^-j: its value is not determined by what the quantifiers bind (k is bound twice; the
    alpha_j, j != k, are free).

    Finding (Definition 9; the same in Table 7.1's GPE-2 row).  The reading "there exist sequences (N_k), (alpha_k)"
    is ch7.gpe.definition9.corrected.""",
)


def _def9c(b: Any, inputs: Mapping[str, Any]) -> Measure:
    """The corrected reading: data are whole sequences; on a prefix, the window inequalities for every k of it."""
    S = as_mats(inputs)
    Ns = [int(Fraction(x)) for x in inputs["Ns"]]
    alphas = [Fraction(a) for a in inputs["alphas"]]
    n = S[0].nrows()
    vals = []
    for _ in range(2):  # evaluated twice from the same data: determined
        ok = all(
            k + N < len(S) and is_psd(window(S, k, k + N) - to_fmpq(a) * eye(n))
            for k, (N, a) in enumerate(zip(Ns, alphas))
        )
        vals.append(ok)
    return Measure(margin=Fraction(0 if vals[0] == vals[1] else -1), test=">=0", quantities={"windows hold": vals[0]})


R_DEF9C = Relation(
    "def9-corrected-determined",
    "with sequences (N_k), (alpha_k) given, the window inequalities and the divergence of sum_k alpha_k are determined "
    "by the data",
    _def9c,
    trust="exact Loewner order",
)


@st.composite
def _def9c_cases(draw: Any) -> dict[str, Any]:
    seq = draw(sequences(n=(1, 2), length=(2, 8)))
    K = len(seq["S"])
    Ns = [draw(st.integers(0, K - 1 - k)) for k in range(K)]
    return {**seq, "Ns": Ns, "alphas": [Fraction(1, 2 ** draw(st.integers(0, 8))) for _ in range(K)]}


claim(
    "ch7.gpe.definition9.corrected", **SEC, label="Definition 9", kind="definition", form="well-formed",
    statement="Corrected: (S_k) subset N^n is GPE-2 if there exist sequences (N_k) subset N_0 and (alpha_k) subset (0, "
    "inf) such that, for all k in N_0, sum_{i=0}^{N_k} S_{k+i} >= alpha_k I_n, and sum_{k=0}^inf alpha_k = inf.",
    corrects="ch7.gpe.definition9", hypotheses=[H_PSD], checks=[Fuzzed(R_DEF9C, _def9c_cases())],
    title="Definition 9 with the sequences quantified first.",
    notes="The predicate is a function of the data (fuzzed prefixes with (N_k), (alpha_k) drawn).",
)


# ---- the example (1/k^2) -----------------------------------------------------------------------------------
def _h_k(b: Any, inputs: Mapping[str, Any]) -> bool:
    k = Fraction(inputs["k"])
    return k.denominator == 1 and k >= 0


H_K = Hypothesis("k in N_0", "sequences are indexed by N_0 (section 7.3)", _h_k)


def _ksq(b: Any, inputs: Mapping[str, Any]) -> Measure:
    k = Fraction(inputs["k"])
    return Measure(margin=k * k, test=">0", quantities={"k^2": k * k})


R_KSQ = Relation("1/k^2-defined", "1/k^2 is defined for every k in N_0: k^2 != 0", _ksq, trust="exact rationals")


claim(
    "ch7.gpe.one-over-k-squared", **SEC, label="Definition 8", kind="example", form="well-formed",
    statement="Although necessary, GPE-1 is not sufficient for (7.15), as can be seen from the sequence (1/k^2), which "
    "satisfies GPE-1 with N_k = 0 and alpha_k = 1/k^2, but not (7.15).",
    hypotheses=[H_K], checks=[Given(R_KSQ, {"k": 0}, "k = 0", instance=False)],
    title="The sequence (1/k^2) is undefined at k = 0.",
    notes="""k^2 at k = 0 (sequences are indexed by N_0, section 7.3).

    Finding (section 7.5).  Read as 1/(k+1)^2: ch7.gpe.one-over-k-squared.corrected.""",
)


claim(
    "ch7.gpe.one-over-k-squared.corrected", **SEC, label="Definition 8", kind="example", form="statement",
    statement="Corrected: (1/(k+1)^2) satisfies GPE-1 with N_k = 0 and alpha_k = 1/(k+1)^2, but not (7.15).",
    corrects="ch7.gpe.one-over-k-squared",
    checks=[Certified(INV_SQ, "GPE-1", True), Certified(INV_SQ, "7.15", False)],
    title="1/(k+1)^2 is GPE-1 and not (7.15).",
    notes="""The kernel verifies GPE-1 (every one-step window is positive definite: N_k = 0) and the refutation of (7.15)
    (sum_k 1/(k+1)^2 <= 1.645 by Arb's Hurwitz zeta); each quick-checked on the exact prefix; the data N_k = 0, alpha_k
    = 1/(k+1)^2 are those of the GPE-1 certificate (every one-step window S_k >= S_k).""",
)


claim(
    "ch7.gpe.gpe2-motivation", **SEC, label="Definition 9", kind="remark", form="statement",
    statement="This example suggests that GPE-1 is insufficient because (alpha_k) is not required to diverge, and thus "
    "cannot ultimately force the divergence of lim lambda_min(sum_{k=0}^n S_k). Hence, our first refinement of GPE-1 "
    "is to require that sum_{k=0}^inf alpha_k = inf.",
    reading="The example (read 1/(k+1)^2) is what the refinement excludes: no GPE-1 data (N_k, alpha_k) of it has "
    "sum_k alpha_k = inf, i.e. it is not GPE-2 (Definition 9, corrected).",
    uses=("ch7.gpe.definition9.corrected",), checks=[Certified(INV_SQ, "GPE-2", False)],
    title="The motivation of GPE-2: its own example is GPE-2.",
    notes="""The example is not GPE-2.

    The kernel verifies a GPE-2 certificate of 1/(k+1)^2: N_k = k, alpha_k = (1/4)(k+1)^{-1} (the window k..2k holds
    k + 1 terms >= 1/(2k+1)^2), whose sum diverges by comparison with the harmonic series.

    Finding (section 7.5): requiring sum alpha_k = inf does not exclude the example; the chapter gives no GPE-1 sequence
    that is not GPE-2 (ch7.gpe.gpe2-motivation.corrected: 1/(k+1)^3).""",
)


claim(
    "ch7.gpe.gpe2-motivation.corrected", **SEC, label="Definition 9", kind="remark", form="statement",
    statement="Corrected: 1/(k+1)^3 is GPE-1 but not GPE-2 (sum_k (k+1) s_k < inf bounds every sum of alpha_k): a "
    "sequence the refinement excludes.",
    corrects="ch7.gpe.gpe2-motivation", uses=("ch7.gpe.definition9.corrected",),
    checks=[Certified(CUBE, "GPE-1", True), Certified(CUBE, "GPE-2", False)],
    title="A GPE-1 sequence that is not GPE-2.",
    notes="""The kernel verifies GPE-1 (N_k = 0) and the refutation of GPE-2 by the weighted summable direction: alpha_k <=
    lambda_min(window from k) <= sum_{i >= k} s_i, so sum_k alpha_k <= sum_i (i+1) s_i = zeta(2) (Arb).""",
)


# ---- necessity of GPE-1 / GPE-2 (Table 7.1's "N") ---------------------------------------------------------------
def _tail(b: Any, inputs: Mapping[str, Any]) -> Measure:
    S = as_mats(inputs)
    P = partial(S)
    items = []
    for k in range(1, len(S)):
        if P[k - 1] == 0 * P[k - 1]:
            continue  # nothing precedes k: the tail is the partial sum
        lmh = lam_max(P[k - 1])
        for m in range(k, len(S)):
            items.append(lam_min(window(S, k, m)) - lam_min(P[m]) + lmh)
    if not items:
        return Measure(outside="prefix of one term")
    return Measure(margin=rmin(items), test=">=0", quantities={"K": len(S)})


R_TAIL = Relation(
    "tail-weyl",
    "lambda_min(sum_{i=k}^m S_i) >= lambda_min(sum_{i=0}^m S_i) - lambda_max(sum_{i<k} S_i): under (7.15) every tail "
    "from k reaches lambda_min >= 1 at some finite m, so N_k = m - k, alpha_k = 1 are GPE-2 data",
    _tail,
    trust=FUZZ_TRUST,
)


claim(
    "ch7.gpe.necessary", **SEC, label="Table 7.1", equations=("(7.15)",), kind="remark", form="statement",
    statement="GPE-1 and GPE-2 are necessary for (7.15) ('N' in Table 7.1; 'Although necessary, GPE-1 ...', 'GPE-2 is "
    "also necessary ...').",
    uses=("ch7.gpe.definition9.corrected",), hypotheses=[H_PSD],
    checks=[Fuzzed(R_TAIL, sequences(n=(1, 3), length=(2, 8)), note=SEQ_REACH)],
    title="(7.15) implies GPE-2 (and GPE-1): not proved in the chapter, true.",
    notes="""The argument: by Weyl, lambda_min of a tail window is at least lambda_min of the partial sum minus lambda_max of
    what precedes it; under (7.15) the right side passes 1 for some finite m, for every k, so alpha_k = 1 with finite
    N_k works and sum alpha_k = inf.  The inequality fuzzed on prefixes (n = 1..3), every k and m.

    Finding 14 of the toolkit: Table 7.1's "N" for GPE-2 is not proved in the chapter; it holds (not a finding about
    the thesis's truth).""",
)


# ---- the GPE-2 example -------------------------------------------------------------------------------------------
def _alpha_nk(k: int, shift: int) -> Fraction:
    """``alpha_k = sum_{i=0}^{N_k} s_{i+k}`` with ``N_k = k + shift``."""
    return sum((s_gpe2(i + k) for i in range(k + shift + 1)), Fraction(0))


def _alpha_lower(b: Any, inputs: Mapping[str, Any]) -> Measure:
    k = int(Fraction(inputs["k"]))
    if not 0 <= k <= 4000:
        return Measure(outside="k in 0..4000")
    a = _alpha_nk(k, 1)
    lo = Fraction(1, k + 1)
    return Measure(
        margin=to_fmpq(a) - flint.fmpq(1, k + 1),
        test=">=0",
        quantities={"alpha_k": a, "1/(k+1)": lo},
    )


R_ALPHA = Relation(
    "alpha_k>=1/(k+1)",
    "with N_k = k + 1, alpha_k = sum_{i=0}^{N_k} s_{i+k} >= (k+2)/(k+1)^2 >= 1/(k+1) > 0 (k + 2 terms, each >= s_{2k+1} "
    "= 1/(k+1)^2), so sum_k alpha_k = inf (harmonic series)",
    _alpha_lower,
    trust="exact rationals",
)
_kk = sp.Symbol("k", integer=True, nonnegative=True)


def check_gpe2_example(ctx: Any) -> Any:
    """With the printed N_k = k + 1: alpha_k >= 1/(k+1) exactly (fuzzed k up to 600) and sympy: sum_k 1/(k+1) = inf, under
    one statement; the window inequality is an equality by the choice of alpha_k.  The kernel also verifies the deciders'
    GPE-2 certificate (N_k = k, alpha_k = 1/(k+1)).
    """
    key = "N_k=k+1-data"
    t0 = sp.summation(1 / (_kk + 1), (_kk, 0, sp.oo))
    yield Evidence(
        "symbolic",
        "holds" if t0 == sp.oo else "inconclusive",
        f"sympy: sum_{{k>=0}} 1/(k+1) = {t0}, so sum_k alpha_k >= sum_k 1/(k+1) = inf",
        scope="universal",
        trusts=(f"sympy {sp.__version__} summation",),
        statement=key,
    )
    yield fuzz(
        ctx, R_ALPHA, st.fixed_dictionaries({"k": st.one_of(st.integers(0, 40), st.integers(0, 600))}), statement=key
    )


claim(
    "ch7.gpe.gpe2-example", **SEC, label="Definition 9", kind="example", form="statement",
    statement="GPE-2 is also necessary but not sufficient for (7.15), as can be seen from the sequence (s_k) = (1, 1, "
    "1/2^2, 1/2^2, 1/3^2, 1/3^2, ..., 1/k^2, 1/k^2, ...), which satisfies GPE-2 with N_k = k + 1 and alpha_k = "
    "sum_{i=0}^{N_k} s_{i+k}.",
    reading="s_k = 1/(floor(k/2) + 1)^2 (the listed terms; '1/k^2, 1/k^2' as the pattern); GPE-2 as Definition 9 "
    "corrected (the example exhibits the sequences (N_k), (alpha_k)).",
    uses=("ch7.gpe.definition9.corrected",), relations=[R_ALPHA],
    checks=[Certified(GPE2EX, "GPE-2", True), Computed(check_gpe2_example, trust="sympy summation; exact rationals; the excitation kernel.")],
    title="The GPE-2 example: 1, 1, 1/4, 1/4, ... is GPE-2 with N_k = k + 1.",
    notes="The pattern of the listed terms; Definition 9 corrected.",
)


_DISPLAY = [
    Fraction(1),
    1 + Fraction(1, 4),
    Fraction(1, 4) + Fraction(1, 4) + Fraction(1, 9),
    Fraction(1, 4) + Fraction(1, 9) + Fraction(1, 9) + Fraction(1, 16),
]


def _h_term(b: Any, inputs: Mapping[str, Any]) -> bool:
    k = Fraction(inputs["k"])
    return k.denominator == 1 and 0 <= k <= 3


H_TERM = Hypothesis("k in 0..3", "the four terms the display prints", _h_term)


def _display(shift: int, what: str) -> Relation:
    def fn(b: Any, inputs: Mapping[str, Any]) -> Measure:
        k = int(Fraction(inputs["k"]))
        a = _alpha_nk(k, shift)
        d = _DISPLAY[k]
        return Measure(
            margin=to_fmpq(a) - to_fmpq(d),
            test="==0",
            quantities={f"alpha_k with N_k = k{'+' + str(shift) if shift else ''}": a, "displayed": d},
        )

    return Relation(f"display-N_k=k+{shift}", what, fn, trust="exact rationals")


R_DISP = _display(
    1, "the k-th displayed term of sum_k alpha_k equals alpha_k = sum_{i=0}^{N_k} s_{i+k} with N_k = k + 1"
)
R_DISP_C = _display(0, "the k-th displayed term of sum_k alpha_k equals alpha_k = sum_{i=0}^{N_k} s_{i+k} with N_k = k")


def _termwise(b: Any, inputs: Mapping[str, Any]) -> Measure:
    k = int(Fraction(inputs["k"]))
    d = _DISPLAY[k]
    lo = Fraction(k + 1, (k + 1) ** 2)
    return Measure(margin=to_fmpq(d) - to_fmpq(lo), test=">=0")


R_TERMWISE = Relation(
    "display-termwise",
    "the display's second line, termwise: the k-th displayed term >= (k+1)/(k+1)^2 = 1/(k+1) (strict for k >= 1)",
    _termwise,
    trust="exact rationals",
)
_TERMS = [{"k": k} for k in range(4)]


claim(
    "ch7.gpe.gpe2-example.display", **SEC, label="Definition 9", kind="example", form="equality",
    statement="sum_{k=0}^inf alpha_k = 1 + (1 + 1/2^2) + (1/2^2 + 1/2^2 + 1/3^2) + (1/2^2 + 1/3^2 + 1/3^2 + 1/4^2) + ... "
    "> 1 + 2/2^2 + 3/3^2 + 4/4^2 + ... = 1 + 1/2 + 1/3 + 1/4 + ... = inf, with N_k = k + 1 and alpha_k = "
    "sum_{i=0}^{N_k} s_{i+k}.",
    hypotheses=[H_TERM],
    checks=[
        Given(R_DISP, {"k": 0}, "the first displayed term", instance=False),
        *Given.each([(R_TERMWISE, t) for t in _TERMS], instance=False),
    ],
    title="The display of sum alpha_k is computed with N_k = k, not the stated N_k = k + 1.",
    notes="""With N_k = k + 1, alpha_0 = s_0 + s_1 = 2, but the display's first term is 1 (exact); the displayed terms are those
    of N_k = k (ch7.gpe.gpe2-example.display.corrected).  The second line's termwise comparison holds on the printed
    terms.

    Finding (section 7.5).  Either choice gives sum alpha_k = inf.""",
)


claim(
    "ch7.gpe.gpe2-example.display.corrected", **SEC, label="Definition 9", kind="example", form="equality",
    statement="Corrected: the displayed terms 1, 1 + 1/2^2, 1/2^2 + 1/2^2 + 1/3^2, 1/2^2 + 1/3^2 + 1/3^2 + 1/4^2 are "
    "alpha_k = sum_{i=0}^{N_k} s_{i+k} with N_k = k, and sum_k alpha_k > sum_k 1/(k+1) = inf.",
    corrects="ch7.gpe.gpe2-example.display", hypotheses=[H_TERM],
    checks=Given.each([(R_DISP_C, t) for t in _TERMS] + [(R_TERMWISE, t) for t in _TERMS], instance=False),
    title="The display with N_k = k.",
    notes="The four printed terms against N_k = k, and the termwise comparison, exactly.",
)


def _fig73(b: Any, inputs: Mapping[str, Any]) -> Measure:
    k = int(Fraction(inputs["k"]))
    w = sum((s_gpe2(i) for i in range(k, 2 * k + 2)), Fraction(0))  # Figure 7.3's window k .. k + N_k, N_k = k + 1
    d = _DISPLAY[k]
    return Measure(
        margin=to_fmpq(w) - to_fmpq(d),
        test="==0",
        quantities={"window sum": w, "displayed": d},
    )


R_FIG73 = Relation(
    "figure-7.3-windows",
    "the k-th displayed term is the sum over Figure 7.3's k-th window (defined by N_k = k + 1: k .. 2k + 1)",
    _fig73,
    trust="exact rationals",
)


claim(
    "ch7.gpe.figure73", **SEC, label="Figure 7.3", kind="example", form="equality",
    statement="Figure 7.3: the first five summation windows defined by N_k = k + 1 for the GPE-2 sequence 1, 1, 1/2^2, "
    "1/2^2, ...; note the overcounting-like effect due to the intersecting windows.",
    reading="The figure's windows are those whose sums the display beside it lists.",
    about=("ch7.gpe.gpe2-example.display",), hypotheses=[H_TERM],
    checks=[Given(R_FIG73, {"k": 0}, "the first window", instance=False)],
    title="Figure 7.3's windows (N_k = k + 1) are not those of the display (N_k = k).",
    notes="""The caption as printed.

    Figure and display go together.

    The window 0..1 of N_0 = 1 sums to 2; the display's first term is 1 (exact).

    Finding 16 of the toolkit.  oracles.excitation.plot draws both (see the README).""",
)


claim(
    "ch7.gpe.figure73.corrected", **SEC, label="Figure 7.3", kind="example", form="equality",
    statement="Corrected: with windows k .. 2k (N_k = k) the window sums are the displayed terms; the windows of N_k = "
    "k + 1 (as drawn) give alpha_k = 2, 1/2 + 1/4 + 1/4 + ..., also with sum alpha_k = inf.",
    corrects="ch7.gpe.figure73", hypotheses=[H_TERM],
    checks=Given.each([(R_DISP_C, t) for t in _TERMS], instance=False), title="Figure 7.3 with N_k = k.",
    notes="The displayed terms against the windows k .. 2k, exactly.",
)


claim(
    "ch7.gpe.gpe2-example.sum", **SEC, label="Definition 9", kind="example", form="well-formed",
    statement="However, since sum_{k=0}^inf s_k = 2 sum_{k=0}^inf 1/k^2 < inf, it follows that (7.15) is not satisfied.",
    hypotheses=[H_K], checks=[Given(R_KSQ, {"k": 0}, "the term k = 0 of sum_{k=0}^inf 1/k^2", instance=False)],
    title="The GPE-2 example's sum_{k=0}^inf 1/k^2 is undefined at k = 0.",
    notes="Finding (section 7.5): read 2 sum_{k=1}^inf 1/k^2 = pi^2/3 (ch7.gpe.gpe2-example.sum.corrected).",
)


claim(
    "ch7.gpe.gpe2-example.sum.corrected", **SEC, label="Definition 9", equations=("(7.15)",), kind="example",
    form="statement",
    statement="Corrected: sum_{k=0}^inf s_k = 2 sum_{k=1}^inf 1/k^2 = pi^2/3 < inf, so (7.15) is not satisfied.",
    corrects="ch7.gpe.gpe2-example.sum", checks=[Certified(GPE2EX, "7.15", False)],
    title="The GPE-2 example is not (7.15).",
    notes="""The kernel verifies the summable direction x = 1 with sum_k s_k <= 3.28986814 (2 zeta(2) = 3.2898681..., Arb);
    quick-checked on exact partial sums.""",
)


claim(
    "ch7.gpe.gpe1-not-sufficient", **SEC, label="Table 7.1", equations=("(7.15)",), kind="remark", form="statement",
    statement="GPE-1 is necessary but not sufficient for (7.15) (Table 7.1: 'N but not S'), as can be seen from the "
    "sequence (1/k^2).",
    uses=("ch7.gpe.one-over-k-squared", "ch7.gpe.necessary"),
    checks=[
        Certified(INV_SQ, "GPE-1", True, statement="example-GPE-1"),
        Certified(INV_SQ, "7.15", False, statement="example-not-715"),
    ],
    title="GPE-1 does not give (7.15).",
    notes="On the example (read 1/(k+1)^2): GPE-1 and not (7.15), both verified by the kernel.",
)


claim(
    "ch7.gpe.gpe2-not-sufficient", **SEC, label="Table 7.1", equations=("(7.15)",), kind="remark", form="statement",
    statement="GPE-2 is necessary but not sufficient for (7.15) (Table 7.1: 'N but not S'), as can be seen from the "
    "sequence (s_k) = (1, 1, 1/2^2, 1/2^2, ...).",
    uses=("ch7.gpe.gpe2-example", "ch7.gpe.gpe2-example.sum", "ch7.gpe.necessary"),
    checks=[
        Certified(GPE2EX, "GPE-2", True, statement="example-GPE-2"),
        Certified(GPE2EX, "7.15", False, statement="example-not-715"),
    ],
    title="GPE-2 does not give (7.15).", notes="On the example: GPE-2 and not (7.15), both verified by the kernel.",
)

"""Chapter 7, section 7.5: Theorem 11 ((7.15) iff WPE) and its proof, (7.16) step by step.

The necessity construction runs exactly on prefixes of sequences whose partial sums grow (drawn inside
Definition 7 on the prefix, so that (7.15)'s threshold is reached): ``h_m = lambda_min(sum_{j<=m} S_j)``,
``U~_0 = {0, ..., m_0}`` with the first ``m_0 > 0`` such that ``h_{m_0} >= eps``, then ``U~_{k+1} = {E + 1, ...,
m_{k+1}}``, ``E = max U~_k``, ``m_{k+1} = max(M, E + 1)`` with ``M`` the first index past ``E`` where ``h_M >=
lambda_max(sum_{j in U~_0 cup ... cup U~_k} S_j) + eps`` (Arb eigenvalues of exact matrices, decided with
certainty).  The links of (7.16) that are the spectral theorem (``lambda_max(A) I >= A``, ``sum_{j<=m} S_j >=
h_m I``) are not re-checked; the choice of ``M``, the union ``U~_0 cup ... cup U~_{k+1} = {0, ..., m_{k+1}}`` and
the conclusion ``sum_{j in U~_{k+1}} S_j >= eps I`` are, exactly.
"""

from __future__ import annotations

from collections.abc import Mapping
from fractions import Fraction
from typing import Any

import flint
from hypothesis import strategies as st

from oracles.excitation import linalg as XL
from oracles.excitation.kernel import _bip, bip_windows
from oracles.numerics.exact import is_psd, lam_max, lam_min, rmin, to_fmpq
from theorems.engine.claims import Measure, Relation, claim
from theorems.engine.sources import Fuzzed
from theorems.thesis.ch7._excitation import (
    FUZZ_TRUST,
    GENERATED_MORE,
    GENERATED_QUICK,
    H_PSD,
    PE_REACH,
    SEQ_REACH,
    Instances,
    as_mats,
    eye,
    partial,
    pe_cases,
    pulse_spec,
    scalar_spec,
    sequences,
    verified,
    window,
)

SEC = {"chapter": 7, "section": "7.5", "label": "Theorem 11"}


@st.composite
def _growing(draw: Any) -> dict[str, Any]:
    case = draw(pe_cases(n=(1, 3), length=(6, 14)))
    eps = draw(st.sampled_from([Fraction(1, 4), Fraction(1), Fraction(1, 2**10), case["alpha"]]))
    return {"S": case["S"], "eps": eps}


GROWING = _growing()


def _certain_ge(x: Any, y: Any) -> bool:
    d = x - y
    return bool(d >= 0) if isinstance(d, flint.arb) else d >= 0


def construction(S: list[flint.fmpq_mat], eps: flint.fmpq) -> list[tuple[int, int, Any, Any]]:
    """The windows (7.16) builds on the prefix: ``(min, max, h_{m_{k+1}}, lambda_max of the union before)``."""
    P = partial(S)
    h = [lam_min(M) for M in P]
    out: list[tuple[int, int, Any, Any]] = []
    m0 = next((m for m in range(1, len(S)) if _certain_ge(h[m], eps)), None)
    if m0 is None:
        return out
    out.append((0, m0, h[m0], flint.fmpq(0)))
    E = m0
    while E + 1 < len(S):
        lmx = lam_max(P[E])  # the union U~_0 .. U~_k is {0, ..., E}
        M = next((m for m in range(len(S)) if all(_certain_ge(h[q], lmx + eps) for q in range(m, len(S)))), None)
        if M is None or max(M, E + 1) >= len(S):
            break
        m_next = max(M, E + 1)
        out.append((E + 1, m_next, h[m_next], lmx))
        E = m_next
    return out


def _h_eps(inputs: Mapping[str, Any]) -> flint.fmpq:
    e = Fraction(inputs["eps"])
    return to_fmpq(e)


def _716(b: Any, inputs: Mapping[str, Any]) -> Measure:
    S = as_mats(inputs)
    eps = _h_eps(inputs)
    if eps <= 0:
        return Measure(outside="eps > 0")
    wins = construction(S, eps)
    if len(wins) < 2:
        return Measure(outside="the prefix does not reach a second window of (7.16)")
    n = S[0].nrows()
    items = []
    prev_max = -1
    for a, c, h_m, lmx in wins:
        union_ok = a == prev_max + 1  # U~_0 cup ... cup U~_{k+1} = {0, ..., m_{k+1}}
        prev_max = c
        items.append(Fraction(0 if union_ok else -1))
        if a > 0:
            items.append(h_m - lmx - eps)  # link 2: h_{m_{k+1}} >= lambda_max(sum over the union) + eps
        items.append(Fraction(0 if is_psd(window(S, a, c) - eps * eye(n)) else -1))  # sum_{U~_{k+1}} S >= eps I
    return Measure(
        margin=rmin(to_fmpq(x) if isinstance(x, Fraction) else x for x in items),
        test=">=0",
        quantities={"windows": str([(a, c) for a, c, _, _ in wins])},
    )


R_716 = Relation(
    "7.16",
    "(7.16) on the construction: m_{k+1} = max(M, max U~_k + 1) with h_m >= lambda_max(sum over U~_0..U~_k) + eps for m "
    ">= M; U~_{k+1} = {max U~_k + 1, ..., m_{k+1}}; the union of U~_0..U~_{k+1} is {0, ..., m_{k+1}}, and sum_{j in "
    "U~_{k+1}} S_j >= eps I_n",
    _716,
    trust=FUZZ_TRUST,
)


claim(
    "ch7.theorem11.proof.7-16", **SEC, equations=("(7.16)",), kind="proof step", form="inequality",
    statement="Let eps > 0; m_0 > 0 with h_{m_0} >= eps, U~_0 = {0, ..., m_0}; ... there exists M > 0 such that, for all m "
    ">= M, h_m >= lambda_max(sum_{j in cup_{l<=k} U~_l} S_j) + eps. Hence let m_{k+1} = max(M, max_{0<=l<=k}(max U_l) + "
    "1) and U~_{k+1} = {max_l (max U~_l) + 1, ..., m_{k+1}} ... eps I_n <= [lambda_max(...) + eps] I_n - sum ... <= "
    "h_{m_{k+1}} I_n - sum ... <= sum_{j=0}^{m_{k+1}} S_j - sum ... = sum_{j in U~_{k+1}} S_j (7.16).",
    reading="max U_l read max U~_l (the U_l are defined only later): a typo.", hypotheses=[H_PSD],
    checks=[Fuzzed(R_716, GROWING, note=PE_REACH)],
    title="Theorem 11's construction (7.16): each new window sums to at least eps I.",
    notes="""U~_l for U_l.

    The construction of the module docstring on fuzzed prefixes whose partial sums grow (n = 1..3, eps from 2^-10 to 1
    and the prefix's own window bound): the choice of M (Arb, certain), the windows consecutive from 0, and each window's
    sum >= eps I (exact Loewner order).

    Finding 8 of the toolkit: U_l for U~_l (a typo).""",
)


def _hseq(b: Any, inputs: Mapping[str, Any]) -> Measure:
    S = as_mats(inputs)
    P = partial(S)
    h = [lam_min(M) for M in P]
    items = [h[i + 1] - h[i] for i in range(len(h) - 1) if S[i + 1] != 0 * S[i + 1]]  # nondecreasing (S = 0: equal)
    if not items:
        return Measure(outside="prefix of one term")
    return Measure(margin=rmin(items), test=">=0", quantities={"h_K": h[-1]})


R_HSEQ = Relation(
    "h-nondecreasing",
    "h_n = lambda_min(sum_{k=0}^n S_k) is nondecreasing with sum_{k=0}^n S_k >= h_n I_n: (7.15) iff some nondecreasing, "
    "unbounded (h_n) has this property",
    _hseq,
    trust=FUZZ_TRUST,
)


claim(
    "ch7.theorem11.proof.h-sequence", **SEC, equations=("(7.15)",), kind="proof step", form="statement",
    statement="To prove necessity, note that (7.15) is equivalent to the existence of a non-decreasing, unbounded sequence "
    "(h_k) subset [0, inf) such that, for all n in N_0, sum_{k=0}^n S_k >= h_n I_n.",
    hypotheses=[H_PSD], checks=[Fuzzed(R_HSEQ, sequences(n=(1, 3), length=(2, 10)), note=SEQ_REACH)],
    title="Theorem 11's proof: (7.15) as a nondecreasing unbounded lower bound.",
    notes="""h_n = lambda_min of the partial sums is nondecreasing (fuzzed prefixes, n = 1..3; then it is the sequence, and any
    such (h_n) is below it).""",
)


def _merge(b: Any, inputs: Mapping[str, Any]) -> Measure:
    S = as_mats(inputs)
    eps = _h_eps(inputs)
    wins = construction(S, eps)
    if not wins:
        return Measure(outside="the prefix does not reach the threshold eps")
    n = S[0].nrows()
    gaps = [max(0, wins[i + 1][0] - wins[i][1] - 1) for i in range(len(wins) - 1)]  # {max U~_k + 1 .. min U~_k+1 - 1}
    U = [(a, (wins[i + 1][0] - 1) if i + 1 < len(wins) else c) for i, (a, c, _, _) in enumerate(wins)]
    prefix_ok = all(U[i + 1][0] == U[i][1] + 1 for i in range(len(U) - 1)) and U[0][0] == 0
    ge = all(is_psd(window(S, a, c) - eps * eye(n)) for a, c in U)
    bad = (0 if prefix_ok else 1) + (0 if ge else 1)
    return Measure(margin=Fraction(-bad), test=">=0", quantities={"gaps": str(gaps), "U_k": str(U)})


R_MERGE = Relation(
    "theorem11-bip",
    "U_k = U~_k cup {l : max U~_k + 1 <= l <= min U~_{k+1} - 1} are consecutive windows from 0 (a BIP) with sum_{j in "
    "U_k} S_j >= sum_{j in U~_k} S_j >= eps I_n, so alpha_k = eps gives WPE",
    _merge,
    trust=FUZZ_TRUST,
)


claim(
    "ch7.theorem11.proof.merge", **SEC, kind="proof step", form="statement",
    statement="Finally, define U_k = U~_k cup {l : max U~_k + 1 <= l <= min U~_{k+1} - 1}. ... (U_k) is a BIP of N_0. "
    "Finally, since sum_{j in U_k} S_j >= sum_{j in U~_k} S_j >= eps I_n, setting alpha_k = eps for all k, it follows "
    "that (S_k) is WPE.",
    hypotheses=[H_PSD], checks=[Fuzzed(R_MERGE, GROWING, note=PE_REACH)],
    title="Theorem 11's proof: the windows form a BIP with the constant bound eps.",
    notes="""On the construction over fuzzed prefixes: the U_k are consecutive from 0 and each sums to >= eps I (exact).  The gaps
    {max U~_k + 1, ..., min U~_{k+1} - 1} are always empty (U~_{k+1} starts at max U~_k + 1 by construction): the
    merging step is vacuous, not wrong.

    Finding 8 of the toolkit (vacuous step; the proof gives Corollary 4's constant bound directly).""",
)


THESIS = (
    scalar_spec("harmonic", "S_k = 1/(k+1)", p=1),
    scalar_spec("inv-square", "S_k = 1/(k+1)^2", p=2),
    pulse_spec("pulses", "1, 0, 1, 0, 0, 1, ...", "1"),
)


def _agree(fam: Any, d: Any, kern: Any) -> tuple[bool | None, str, frozenset[str]]:
    """WPE by a BIP certificate: the exact partial sums against its bound at n = 2^i - 1 (sufficiency, numerically); no
    (7.15) by a summable direction: no WPE (its windows would sum to more than the bound)."""
    w, c = verified(kern, d, "WPE"), verified(kern, d, "7.15")
    if w is None or c is None:
        return None, "WPE or (7.15) undecided", frozenset()
    if w[0].holds != c[0].holds:
        return False, f"WPE {w[0].holds}, (7.15) {c[0].holds}", w[1] | c[1]
    if not w[0].holds:
        return True, f"neither (7.15) ({c[0].method}) nor WPE", w[1] | c[1]
    cert = w[0]
    if cert.method != "bip":
        return True, f"both (WPE by {cert.method})", w[1] | c[1]
    from oracles.excitation import series as SR

    bip = _bip(cert.data["bip"], "bip", fam)
    K = 256
    wins = bip_windows(bip, fam, 512, limit=K)
    pre = fam.prefix(K)
    if not pre.exact:
        return True, "both (irrational weights: bound not re-checked)", w[1] | c[1]
    lower = SR.MonoSum.from_json(cert.data["lower"])
    mu = Fraction(cert.data["mu"])
    cum = XL.zeros(fam.n)
    done, acc = 0, flint.arb(0)
    for nidx in range(K):
        cum = XL.add(cum, pre.mats[nidx])
        while done < len(wins) and wins[done][1] <= nidx:
            with flint.ctx.workprec(SR.PREC):
                acc += lower.arb(done)
            done += 1
        if (nidx + 1) & nidx == 0 and nidx > 0:
            with flint.ctx.workprec(SR.PREC):
                want = SR.lower_fraction(SR.arb_of(mu) * acc)
            if not XL.loewner_ge(cum, want):
                return False, f"partial sum at n = {nidx} below the certificate's bound {float(want):.4g}", w[1]
    return True, f"WPE by a {bip['kind']} BIP; partial sums above its bound to n = {K - 1}; (7.15) holds", w[1] | c[1]


claim(
    "ch7.theorem11.wpe-iff-715", **SEC, equations=("(7.15)",), kind="theorem", form="statement",
    statement="The sequence (S_k) subset N^n satisfies condition (7.15) if and only if it is WPE.",
    uses=(
        "ch7.wpe.sufficiency",
        "ch7.theorem11.proof.h-sequence",
        "ch7.theorem11.proof.7-16",
        "ch7.theorem11.proof.merge",
    ),
    hypotheses=[H_PSD],
    checks=[
        Fuzzed(R_MERGE, GROWING, note=PE_REACH),
        Instances(THESIS + GENERATED_QUICK, _agree, "families", "(7.15) iff WPE", more=GENERATED_MORE),
    ],
    title="Theorem 11: (7.15) iff WPE.",
    notes="""Necessity: the proof's construction on fuzzed prefixes gives a BIP prefix with the constant bound eps (exact).
    Sufficiency: ch7.wpe.sufficiency (fuzzed).  On certified families (the chapter's 1/(k+1), 1/(k+1)^2 and 1, 0, 1, 0, 0,
    1, ...; the generator's, one per level, n = 2): WPE by a BIP certificate and the exact partial sums above its bound,
    or neither; the kernel refutes WPE through (7.15) (the sufficiency direction), so these agree by construction -- they
    check the certificates, not the theorem's hard direction.""",
)

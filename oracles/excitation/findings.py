"""Findings about chapter 7 as printed, each computed with a witness (exact arithmetic).

Every function returns a dict with the printed statement (``printed``), what was computed, and
``holds`` (whether the printed statement survives).  The README's chapter-7 section lists them;
the claims of chapter 7 (a later engineer's task) can rest on these witnesses.

* :func:`gpe2_example_alphas` -- section 7.5's GPE-2 example states ``N_k = k + 1`` but its
  display of ``sum alpha_k`` is computed with ``N_k = k``.
* :func:`gpe1_example_is_gpe2` -- the sequence ``(1/k^2)`` (read ``1/(k+1)^2``, the index starts at
  0) that motivates GPE-2 is itself GPE-2 (``N_k = k``); GPE-1 without GPE-2 needs
  ``sum (k+1) s_k < inf``, e.g. ``1/(k+1)^3`` -- the chapter gives no such example.
* :func:`variable_alpha_example` -- after Corollary 4, ``1, 0, 1/2, 0, 0, 1/4, 0, 0, 0, ...`` is
  said to be WPE with the BIP ``W_1 = (1, 2), W_2 = (3, 4, 5), W_3 = (5, 6, 7, 8)``: those windows
  overlap (5) and miss 0, and with the values ``2^-m`` the series sums to 2, so the sequence is not
  WPE (Theorem 11); the harmonic reading ``1/(m+1)`` would be.
* :func:`pe_wpe_bip` -- the BIP ``W_k = (kN + k + 1, ..., (k+1)N + k + 2)`` of "every PE sequence
  is WPE" is not a partition (``W_1`` and ``W_2`` share ``2N + 3``; 0 is in no ``W_k``).
* :func:`oresme_groups` -- the Oresme grouping of the harmonic series: ``inf g_k = 1/2``.
* :func:`example1_strict` -- Example 1's ``H_{k+1} < log(k + 1) + 1`` fails at ``k = 0``
  (equality), and its ``alpha k / (2N)`` is undefined for ``N = 0`` (allowed by Definition 7).
* :func:`proposition4_lyapunov` -- Proposition 4's proof: ``P_{k+1}^{-1} >= P_k^{-1}`` does not
  imply ``(I + P_{k+1}^{-2})^{-1} <= (I + P_k^{-2})^{-1}`` (squaring is not operator monotone), and
  ``V`` (7.13) increases along (7.9)-(7.10) for a witness; its lower bound
  ``V >= ||P_0^{-1}||^2 / (1 + ||P_0^{-1}||^2) |theta|^2`` fails at ``k = 0`` (``lambda_min`` is
  needed in place of the norm).  The proposition itself holds: ``|theta~_k| <= kappa(P_0)
  |theta~_0|`` since ``P_k <= P_0``.
* :func:`theorem12_gap` -- Theorem 12's proof needs ``lambda_0 > 0``; Definition 10 allows
  ``alpha_0 = 0`` (:func:`oracles.excitation.constructions.theorem12_gap_witness`).
"""

from __future__ import annotations

import math
from fractions import Fraction
from typing import Any

import flint

from oracles.excitation import linalg as L
from oracles.excitation.constructions import theorem12_gap_witness
from oracles.numerics import exact as X

__all__ = [
    "gpe2_example_alphas",
    "gpe1_example_is_gpe2",
    "variable_alpha_example",
    "pe_wpe_bip",
    "oresme_groups",
    "example1_strict",
    "proposition4_lyapunov",
    "theorem12_gap",
    "is_bip_prefix",
    "ALL",
]


def _s_gpe2(k: int) -> Fraction:
    return Fraction(1, (k // 2 + 1) ** 2)  # 1, 1, 1/4, 1/4, 1/9, 1/9, ...


def gpe2_example_alphas(count: int = 4) -> dict[str, Any]:
    """``alpha_k = sum_{i=0}^{N_k} s_{i+k}`` with ``N_k = k + 1`` (stated) and ``N_k = k``, against the
    display ``1 + (1 + 1/2^2) + (1/2^2 + 1/2^2 + 1/3^2) + (1/2^2 + 1/3^2 + 1/3^2 + 1/4^2) + ...``."""
    printed = [Fraction(1), 1 + Fraction(1, 4), Fraction(1, 4) + Fraction(1, 4) + Fraction(1, 9)]
    printed.append(Fraction(1, 4) + Fraction(1, 9) + Fraction(1, 9) + Fraction(1, 16))
    stated = [sum((_s_gpe2(i + k) for i in range(k + 2)), Fraction(0)) for k in range(count)]
    with_k = [sum((_s_gpe2(i + k) for i in range(k + 1)), Fraction(0)) for k in range(count)]
    return {
        "printed": "N_k = k + 1 and alpha_k = sum_{i=0}^{N_k} s_{i+k}; the display lists 1, 1 + 1/2^2, ...",
        "display": printed[:count],
        "with N_k = k + 1": stated,
        "with N_k = k": with_k,
        "holds": stated == printed[:count],
        "reading": "the display is computed with N_k = k; both choices give sum alpha_k = inf",
    }


def gpe1_example_is_gpe2(K: int = 64) -> dict[str, Any]:
    """``s_k = 1/(k+1)^2``: GPE-2 with ``N_k = k`` and ``alpha_k = (k+1)/(2k+1)^2 >= 1/(4(k+1))``."""
    from oracles.excitation.deciders import decide
    from oracles.excitation.sequences import Family

    d = decide(Family.scalar("1/(k+1)^2"))
    ok = all(
        sum((Fraction(1, (i + 1) ** 2) for i in range(k, 2 * k + 1)), Fraction(0)) >= Fraction(k + 1, (2 * k + 1) ** 2)
        for k in range(K)
    )
    return {
        "printed": "(1/k^2) satisfies GPE-1 with N_k = 0 ... GPE-1 is insufficient because (alpha_k) is not "
        "required to diverge; our first refinement ... GPE-2",
        "decision": d.summary(),
        "window bound checked exactly for k < K": ok,
        "holds": "GPE-2" not in d.has,
        "reading": "1/k^2 read as 1/(k+1)^2 (k starts at 0); it is GPE-2, so it does not separate GPE-1 from "
        "GPE-2; 1/(k+1)^3 does (sum (k+1) s_k < inf)",
    }


def is_bip_prefix(windows: list[tuple[int, int]]) -> tuple[bool, str]:
    """Whether the windows are the first windows of a BIP of ``N_0`` (consecutive from 0)."""
    expect = 0
    for a, b in windows:
        if a != expect:
            return False, f"window ({a}..{b}) starts at {a}, expected {expect}"
        if b < a:
            return False, f"window ({a}..{b}) is empty"
        expect = b + 1
    return True, ""


def variable_alpha_example(K: int = 4000) -> dict[str, Any]:
    """The example after Corollary 4, in both readings of its values."""
    from oracles.excitation.deciders import decide
    from oracles.excitation.sequences import Family

    printed_bip = [(1, 2), (3, 5), (5, 8)]
    geo = decide(Family.pulses("m*(m+3)/2", "2^(-m)", name="1, 0, 1/2, 0, 0, 1/4, ..."))
    harm = decide(Family.pulses("m*(m+3)/2", "1/(m+1)", name="1, 0, 1/2, 0, 0, 1/3, ..."))
    total = sum((Fraction(1, 2**m) for m in range(64)), Fraction(0))
    return {
        "printed": "1, 0, 1/2, 0, 0, 1/4, 0, 0, 0, ... is more easily verified to be WPE using Definition 10 and "
        "the BIP W_1 = (1, 2), W_2 = (3, 4, 5), W_3 = (5, 6, 7, 8), ...",
        "printed BIP is a BIP": is_bip_prefix(printed_bip),
        "overlaps": [(a, b) for a, b in zip(printed_bip, printed_bip[1:]) if b[0] <= a[1]],
        "values 2^-m": geo.summary(),
        "sum of the first 64 values": str(total),
        "values 1/(m+1)": harm.summary(),
        "holds": "WPE" in geo.has,
    }


def pe_wpe_bip(N: int = 2) -> dict[str, Any]:
    """The BIP of the second observation after Definition 10, as printed by its formula."""
    wins = [(k * N + k + 1, (k + 1) * N + k + 2) for k in range(4)]
    listed = [(0, N + 1), (N + 2, 2 * N + 3), (2 * N + 3, 3 * N + 4)]
    return {
        "printed": "W_k = (kN + k + 1, ..., (k + 1)N + k + 2); W_0 = (0, ..., N + 1), W_1 = (N + 2, ..., 2N + 3), "
        "W_2 = (2N + 3, ..., 3N + 4)",
        "formula": wins,
        "formula is a BIP": is_bip_prefix(wins),
        "listed is a BIP": is_bip_prefix(listed),
        "holds": is_bip_prefix(wins)[0] and is_bip_prefix(listed)[0],
        "corrected": [(k * (N + 1), k * (N + 1) + N) for k in range(4)],
    }


def oresme_groups(groups: int = 12) -> dict[str, Any]:
    """``g_1 = 1, g_2 = 1/2, g_j = sum_{i=2^(j-2)+1}^{2^(j-1)} 1/i``: ``inf g = 1/2``."""
    g = [Fraction(1), Fraction(1, 2)]
    for j in range(3, groups + 1):
        g.append(sum((Fraction(1, i) for i in range(2 ** (j - 2) + 1, 2 ** (j - 1) + 1)), Fraction(0)))
    return {
        "printed": "inf g_k = 1/2",
        "g": [str(x) for x in g[:5]],
        "min": str(min(g)),
        "holds": min(g) == Fraction(1, 2),
    }


def example1_strict() -> dict[str, Any]:
    """``H_{k+1} < log(k+1) + 1`` at ``k = 0``: ``H_1 = 1 = log(1) + 1``."""
    h1 = Fraction(1)
    rhs = math.log(1) + 1
    return {
        "printed": "for all k in N_0, sum_{i=0}^k S_i = H_{k+1} < log(k+1) + 1; then alpha k / (2N) < log(k+1) + 1",
        "k = 0": {"H_1": str(h1), "log(1) + 1": rhs},
        "holds": h1 < rhs,
        "also": "alpha k / (2N) is undefined for N = 0, which Definition 7 allows",
        "corrected": "H_{k+1} <= log(k+1) + 1, equality only at k = 0; for N >= 0 use floor((k+1)/(N+1)) >= "
        "(k+1)/(N+1) - 1",
    }


def _V(Pinv: flint.fmpq_mat, th: flint.fmpq_mat) -> Fraction:
    n = Pinv.nrows()
    Id = flint.fmpq_mat([[int(i == j) for j in range(n)] for i in range(n)])
    M = Pinv * (Id + Pinv * Pinv).inv() * Pinv
    return X.parse_exact((th.transpose() * M * th)[0, 0])


def proposition4_lyapunov() -> dict[str, Any]:
    """A step of (7.9)-(7.10) along which ``V`` (7.13) increases, and the failing lower bound."""
    delta = Fraction(1, 100)
    B = ((Fraction(1), Fraction(0)), (Fraction(0), delta))  # P_k^{-1}
    S = ((Fraction(1), Fraction(1)), (Fraction(1), Fraction(1)))  # S_k = phi^T phi, phi = (1, 1)
    A = L.add(B, S)  # P_{k+1}^{-1}
    squares_ordered = L.is_psd(L.sub(L.matmul(A, A), L.matmul(B, B)))
    Bm, Am = X.qmat(B), X.qmat(A)
    # the direction of the most negative eigenvalue of (I + B^2)^{-1} - (I + A^2)^{-1} (floats), made rational
    import numpy as np

    Id = np.eye(2)
    Bf, Af = L.to_float(B), L.to_float(A)
    D = np.linalg.inv(Id + Af @ Af) - np.linalg.inv(Id + Bf @ Bf)
    w, U = np.linalg.eigh(D)
    u = U[:, -1]  # largest eigenvalue of D > 0: V increases along P_k^{-1} theta = u
    # theta with P_k^{-1} theta = u  =>  theta = B^{-1} u
    uq = [Fraction(float(x)).limit_denominator(1000) for x in u]
    th = Bm.inv() * X.qvec(uq)
    th_next = Am.inv() * Bm * th  # (7.9): theta_{k+1} = P_{k+1} P_k^{-1} theta_k
    dV = _V(Am, th_next) - _V(Bm, th)
    # the lower bound at k = 0 with P_0^{-1} = diag(1, 2), theta = e_1
    P0inv = X.qmat(((Fraction(1), Fraction(0)), (Fraction(0), Fraction(2))))
    e1 = flint.fmpq_mat([[1], [0]])
    V0 = _V(P0inv, e1)
    norm_sq = Fraction(4)  # ||P_0^{-1}||^2
    claimed = norm_sq / (1 + norm_sq)
    return {
        "printed": "P_{k+1}^{-1} >= P_k^{-1} implies (I + P_{k+1}^{-2})^{-1} <= (I + P_k^{-2})^{-1}, hence "
        "Delta V <= 0; and V(k, theta) >= (1 + ||P_0^{-1}||^2)^{-1} ||P_0^{-1}||^2 ||theta||^2",
        "P_k^{-1}": L.mat_text(B),
        "S_k": L.mat_text(S),
        "P_{k+1}^{-2} >= P_k^{-2}": squares_ordered,
        "theta_k": [str(X.parse_exact(th[i, 0])) for i in range(2)],
        "Delta V": str(dV),
        "lower bound at k = 0 (P_0^{-1} = diag(1, 2), theta = e_1)": {"V": str(V0), "claimed": str(claimed)},
        "holds": dV <= 0 and V0 >= claimed,
        "corrected": "V(k, theta) >= lambda_min(P_0^{-1})^2 / (1 + lambda_min(P_0^{-1})^2) |theta|^2 (x^2/(1+x^2) "
        "increases and every eigenvalue of P_k^{-1} is >= lambda_min(P_0^{-1})); uniform stability holds directly: "
        "|theta~_k| = |P_k P_0^{-1} theta~_0| <= kappa(P_0) |theta~_0| because P_k <= P_0",
    }


def theorem12_gap() -> dict[str, Any]:
    w = theorem12_gap_witness()
    return {
        "printed": "suppose that (S_k) is WPE and let (U_k) be a BIP such that lambda_min(sum_{U_k} S_j) > 0 ...; the "
        "construction gives inf_k g_k = lambda_0 > 0",
        "sequence": w["sequence"],
        "printed construction inf g": str(w["printed"]["inf_g"]),
        "corrected construction inf g": str(w["corrected"]["inf_g"]),
        "holds": w["printed"]["inf_g"] > 0,
        "corrected": "take the threshold at the first window with a positive bound, merging the windows before it",
    }


#: every finding, by name
ALL = {
    "gpe2_example_alphas": gpe2_example_alphas,
    "gpe1_example_is_gpe2": gpe1_example_is_gpe2,
    "variable_alpha_example": variable_alpha_example,
    "pe_wpe_bip": pe_wpe_bip,
    "oresme_groups": oresme_groups,
    "example1_strict": example1_strict,
    "proposition4_lyapunov": proposition4_lyapunov,
    "theorem12_gap": theorem12_gap,
}

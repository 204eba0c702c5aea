"""The constructions of chapter 7's proofs, as transformations of certificates.

Each function takes a certificate (or a prefix) and builds what the proof builds; the result is a
new certificate that :class:`~oracles.excitation.kernel.Kernel` checks like any other (or, on a
prefix, evidence that :func:`~oracles.excitation.prefix_evidence.verify_records` re-verifies).

Families (closed forms):

* :func:`theorem12` -- Theorem 12, WPE => MEOP: the windows of a WPE certificate grouped so that
  each group's lower bounds add up to a constant.  The proof's greedy grouping has no closed form;
  the dyadic grouping (groups ``2^j - 1 .. 2^(j+1) - 2``) does the same job whenever the lower
  bound is at least ``c (m + a)^(-p)`` with ``p <= 1`` -- Oresme's grouping of the harmonic series
  (section 7.6) -- giving ``inf_j g_j >= mu c (2 max(a, 1))^(-p)``.
* :func:`corollary4` -- Corollary 4: the same BIP as a WPE certificate with the constant lower
  bound ``alpha_k = alpha``.
* :func:`pe_to_meop` / :func:`meop_to_pe` -- Proposition 7 both ways: PE with ``(N, alpha)`` gives
  the MEOP of windows ``[m(N+1), m(N+1) + N]`` with ``inf >= alpha``; a MEOP with windows of
  constant length ``L`` gives PE with ``N = 2L - 1``.
* :func:`gpe2_from_wpe`, :func:`c715_from_wpe` -- the implications WPE => GPE-2 (``N_k`` reaching
  the end of the next window) and WPE => (7.15) (Theorem 11, sufficiency).

Prefixes (exact):

* :func:`theorem11_windows` -- Theorem 11's (7.16) windows for a threshold ``eps``;
* :func:`theorem12_groups` -- Theorem 12's greedy grouping *as printed* (``n_{k+1} >
  max(W_k) + 1``, threshold ``lambda_0``) and corrected (threshold the first positive window
  bound, the zero windows before it merged into the first group).

The printed grouping needs ``lambda_0 > 0``, which the proof takes from the remark after Table
7.1; Definition 10 allows ``alpha_0 = 0``.  :func:`theorem12_gap_witness` gives the witness:
``S = (0, 1, 1, 1, ...)`` with the BIP of singletons is WPE by Definition 10 (``alpha_0 = 0``,
``alpha_k = 1``), yet the printed construction yields ``inf g = lambda_0 = 0``: no MEOP.
"""

from __future__ import annotations

from fractions import Fraction
from typing import Any

from oracles.excitation import series as SR
from oracles.excitation.kernel import Certificate, _dyadic_floor
from oracles.excitation.sequences import Family, Prefix
from oracles.excitation.windows import cumulative, greedy_windows, lam_lower, theorem11_windows, window_sum

__all__ = [
    "theorem12",
    "corollary4",
    "pe_to_meop",
    "meop_to_pe",
    "gpe2_from_wpe",
    "c715_from_wpe",
    "theorem11_windows",
    "greedy_windows",
    "theorem12_groups",
    "theorem12_gap_witness",
    "window_bounds",
]


def _q(x: Fraction) -> str:
    return str(x.numerator) if x.denominator == 1 else f"{x.numerator}/{x.denominator}"


def _round_down(q: Fraction, digits: int = 12) -> Fraction:
    if q.denominator == 1:
        return q
    s = 10**digits
    return Fraction((q * s).__floor__(), s)


def _need(cert: Certificate, cls: tuple[str, ...], method: str | None = None) -> None:
    if cert.cls not in cls or not cert.holds or (method is not None and cert.method != method):
        want = " or ".join(cls) + (f" by {method}" if method else "")
        raise ValueError(
            f"expected a proof of {want}, found {cert.cls} ({'holds' if cert.holds else 'fails'}, {cert.method})"
        )


def theorem12(wpe: Certificate, *, cls: str = "MEOP") -> Certificate:
    """Theorem 12 (WPE => MEOP) on a ``bip`` certificate: the MEOP of the same BIP if its lower
    bound has a positive infimum, else of the dyadic grouping of its windows."""
    _need(wpe, ("WPE",), "bip")
    lower = SR.MonoSum.from_json(wpe.data["lower"])
    mu = Fraction(wpe.data["mu"])
    c = lower.inf_lower()
    data = {k: v for k, v in wpe.data.items() if k != "inf"}
    if c is not None and c > 0:
        data["inf"] = _q(_round_down(mu * c))
        note = "Theorem 12: the WPE windows already have a positive infimum"
    else:
        if wpe.data["bip"]["kind"] == "dyadic":
            raise ValueError("the BIP is already grouped")
        fl = _dyadic_floor(lower)
        if fl is None:
            raise ValueError(f"the lower bound {lower.text()} has no monomial c (m+a)^(-p), p <= 1, to group")
        data["bip"] = {"kind": "dyadic", "of": {k: v for k, v in wpe.data["bip"].items() if k != "start"}}
        data.pop("divergence", None)
        data["inf"] = _q(_round_down(mu * fl))
        note = "Theorem 12 (closed form): the WPE windows grouped dyadically, as Oresme groups 1/k"
    return Certificate(cls, True, "bip", data, note=note)


def corollary4(wpe: Certificate) -> Certificate:
    """Corollary 4: a WPE certificate with a constant lower bound ``alpha`` (the BIP of
    :func:`theorem12`)."""
    m = theorem12(wpe)
    return Certificate("WPE", True, "bip", m.data, note="Corollary 4: WPE with the constant lower bound alpha = inf")


def pe_to_meop(pe: Certificate, *, cls: str = "MEOP") -> Certificate:
    """Proposition 7 (PE => a MEOP of constant-length windows) and the second observation after
    Definition 10 (PE => WPE, ``cls="WPE"``).  The thesis prints the BIP as
    ``W_k = (kN + k + 1, ..., (k+1)N + k + 2)``, which skips 0 and overlaps (``2N + 3`` lies in
    both ``W_1`` and ``W_2``); the windows used are ``[k(N+1), k(N+1) + N]``."""
    _need(pe, ("PE",))
    if "N" not in pe.data or "alpha" not in pe.data:
        raise ValueError("the PE certificate must state N and alpha")
    N = int(pe.data["N"])
    return Certificate(
        cls,
        True,
        "from-pe",
        {"pe": pe.to_json(), "bip": {"kind": "uniform", "length": N + 1}, "inf": pe.data["alpha"]},
        note="Proposition 7: windows of length N + 1",
    )


def meop_to_pe(meop: Certificate) -> Certificate:
    """Proposition 7 (a MEOP of windows of constant length ``L`` => PE with ``N = 2L - 1``)."""
    _need(meop, ("MEOP", "OP"), "bip")
    bip = meop.data["bip"]
    if bip.get("kind") != "uniform":
        raise ValueError("Proposition 7 needs a BIP of constant-length windows")
    Lw = int(bip["length"])
    return Certificate(
        "PE",
        True,
        "uniform-meop",
        {"N": 2 * Lw - 1, "alpha": meop.data["inf"], "meop": meop.to_json()},
        note="Proposition 7: every window of 2L steps contains some W_m",
    )


def gpe2_from_wpe(wpe: Certificate) -> Certificate:
    """WPE => GPE-2 (``N_k`` to the end of the window after the one holding ``k``)."""
    _need(wpe, ("WPE", "MEOP", "OP"))
    return Certificate("GPE-2", True, "from-wpe", {"wpe": wpe.to_json()})


def c715_from_wpe(wpe: Certificate) -> Certificate:
    """WPE => (7.15): Theorem 11, sufficiency."""
    _need(wpe, ("WPE", "MEOP", "OP"))
    return Certificate("7.15", True, "from-wpe", {"wpe": wpe.to_json()})


def window_bounds(pre: Prefix, windows: list[tuple[int, int]]) -> list[Fraction]:
    """Certified lower bounds of ``lambda_min`` of each window's sum."""
    cum = cumulative(pre)
    return [lam_lower(window_sum(cum, a, b)) for a, b in windows]


def theorem12_groups(lams: list[Fraction], *, printed: bool = True) -> tuple[list[tuple[int, int]], Fraction]:
    """Theorem 12's grouping of windows with bounds ``lams`` (``lambda_k``), and the threshold.

    ``printed``: ``W_0 = {0}``, then ``W_{k+1} = {max W_k + 1, ..., n_{k+1}}`` with the least
    ``n_{k+1} > max(W_k) + 1`` such that the ``lambda``'s add up to ``lambda_0`` (Lemma 10 gives
    ``n > p``); the threshold is ``lambda_0``, so ``inf g = lambda_0``.  Corrected: the threshold is
    the first positive ``lambda_j``, ``W_0 = {0, ..., j}`` and later groups may be single windows.
    Groups that do not reach the threshold within ``lams`` are left out.
    """
    if printed:
        thr = lams[0]
        groups = [(0, 0)]
        p = 1
        while p < len(lams):
            acc = Fraction(0)
            n = None
            for q in range(p, len(lams)):
                acc += lams[q]
                if q > p and acc >= thr:
                    n = q
                    break
            if n is None:
                break
            groups.append((p, n))
            p = n + 1
        return groups, thr
    j = next((i for i, v in enumerate(lams) if v > 0), None)
    if j is None:
        return [], Fraction(0)
    thr = lams[j]
    groups = [(0, j)]
    p = j + 1
    while p < len(lams):
        acc = Fraction(0)
        n = None
        for q in range(p, len(lams)):
            acc += lams[q]
            if acc >= thr:
                n = q
                break
        if n is None:
            break
        groups.append((p, n))
        p = n + 1
    return groups, thr


def theorem12_gap_witness(K: int = 12) -> dict[str, Any]:
    """The witness of the gap in Theorem 12's proof (see the module docstring), computed on the
    family ``S_0 = 0, S_k = 1`` (pulses at ``p(m) = m + 1``) with the singleton BIP."""
    fam = Family.pulses("m + 1", name="0, 1, 1, 1, ...")
    pre = fam.prefix(K)
    lams = window_bounds(pre, [(k, k) for k in range(K)])
    groups, thr = theorem12_groups(lams, printed=True)
    groups_c, thr_c = theorem12_groups(lams, printed=False)
    return {
        "sequence": "S_0 = 0, S_k = 1 for k >= 1: WPE by Definition 10 with the singleton BIP "
        "(alpha_0 = 0, alpha_k = 1)",
        "family": fam,
        "lambda": lams,
        "printed": {"threshold": thr, "groups": groups, "inf_g": thr},
        "corrected": {"threshold": thr_c, "groups": groups_c, "inf_g": thr_c},
    }

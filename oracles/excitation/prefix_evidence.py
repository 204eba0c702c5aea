"""Evidence on a finite prefix ``S_0..S_{K-1}``: what the definitions look like on the data, never a proof.

Every class of chapter 7 is a property of the infinite sequence, so a prefix can only give
evidence.  :func:`evidence` computes, exactly (or with Arb for irrational values):

==========  =================================================================================================
``PE``      per window length ``N + 1``: the certified lower bound of ``min_j lambda_min(sum_{i=0}^N S_{j+i})``
            over the whole prefix and over its second half (a bound that decays with the position is the
            signature of a non-PE sequence)
``GPE-1``   per ``k``: the shortest ``N_k`` with a positive-definite window inside the prefix
``GPE-2``   per ``k``: a certified lower bound of ``lambda_min`` of the longest window ``k..K-1`` and the
            partial sums of these bounds
``WPE``     the windows of Theorem 11's construction (7.16) for a threshold ``eps`` and the greedy
            windows (each the shortest reaching ``eps I``)
``MEOP``    Theorem 12's greedy grouping of the BIP of windows of ``n`` steps (as printed when its first
            window is positive definite, else corrected), each group reaching the threshold
``7.15``    certified lower bounds of ``lambda_min(sum_{k<=n} S_k)`` at ``n = 2^i - 1``
==========  =================================================================================================

Each record is ``{"class", "kind", "data", "trust": "evidence"}``; :func:`verify_records` (used by
the checker) re-verifies every stated bound exactly and reports it as *evidence verified*, which
never establishes a ``has``/``lacks`` entry.
"""

from __future__ import annotations

from fractions import Fraction
from typing import Any

from oracles.excitation.constructions import theorem12_groups
from oracles.excitation.kernel import Entry
from oracles.excitation.sequences import ExcitationFormatError, Family, Prefix
from oracles.excitation.windows import cumulative, ge, greedy_windows, lam_lower, q_text, theorem11_windows, window_sum
from oracles.numerics.backends import parse_exact

__all__ = [
    "evidence",
    "verify_records",
    "lam_lower",
    "ge",
    "greedy_windows",
    "theorem11_windows",
]  # the last four from windows


def evidence(
    seq: Family | Prefix, *, K: int = 200, eps: Fraction | None = None, max_N: int = 16
) -> list[dict[str, Any]]:
    """Evidence records for every class on a prefix (a family's first ``K`` terms)."""
    pre = seq.prefix(K) if isinstance(seq, Family) else seq
    K = pre.K
    cum = cumulative(pre)
    recs: list[dict[str, Any]] = []
    # PE: window lengths
    rows = []
    for N in sorted({0, 1, 2, 3, 5, 8, max_N} & set(range(0, max(1, K // 2)))):
        lows = [lam_lower(window_sum(cum, j, j + N)) for j in range(0, K - N)]
        half = lows[len(lows) // 2 :]
        rows.append([N, q_text(min(lows)), q_text(min(half)) if half else q_text(min(lows))])
    recs.append(
        _rec(
            "PE",
            "window-minima",
            {"K": K, "columns": ["N", "min over all windows", "min over the second half"], "rows": rows},
        )
    )
    # GPE-1: shortest positive-definite window from each k
    Nk: list[int | None] = []
    for k in range(min(K, 64)):
        found = None
        for e in range(k, K):
            if lam_lower(window_sum(cum, k, e)) > 0:
                found = e - k
                break
        Nk.append(found)
    recs.append(_rec("GPE-1", "shortest-windows", {"K": K, "N_k": Nk}))
    # GPE-2: tails inside the prefix
    al = [lam_lower(window_sum(cum, k, K - 1)) for k in range(0, K, max(1, K // 32))]
    recs.append(_rec("GPE-2", "tail-minima", {"K": K, "step": max(1, K // 32), "alpha": [q_text(a) for a in al]}))
    # (7.15): partial sums
    rows = []
    n = 1
    while n <= K:
        rows.append([n - 1, q_text(lam_lower(cum[n]))])
        n *= 2
    if rows[-1][0] != K - 1:
        rows.append([K - 1, q_text(lam_lower(cum[K]))])
    recs.append(_rec("7.15", "partial-sums", {"K": K, "rows": rows}))
    # WPE / MEOP: the constructions' windows
    if eps is None:
        total = lam_lower(cum[K])
        eps = _nice(total / 8) if total > 0 else Fraction(0)
    if eps > 0:
        g = greedy_windows(pre, eps)
        t11 = theorem11_windows(pre, eps)
        recs.append(_rec("WPE", "greedy-windows", {"K": K, "eps": q_text(eps), "windows": [list(w) for w in g]}))
        recs.append(_rec("WPE", "theorem11-windows", {"K": K, "eps": q_text(eps), "windows": [list(w) for w in t11]}))
    # MEOP: Theorem 12's grouping of a WPE BIP (windows of n steps), threshold the first positive bound
    Lw = pre.n
    base = [(a, a + Lw - 1) for a in range(0, K - Lw + 1, Lw)]
    lams = [lam_lower(window_sum(cum, a, b)) for a, b in base]
    for printed in (True, False):
        groups, thr = theorem12_groups(lams, printed=printed)
        if thr > 0 and groups:
            wins = [[base[i][0], base[j][1]] for i, j in groups]
            kind = "theorem12-groups"
            data = {"K": K, "eps": q_text(thr), "printed": printed, "base_length": Lw, "windows": wins}
            recs.append(_rec("MEOP", kind, data))
            break
    return recs


def _nice(q: Fraction) -> Fraction:
    if q <= 0:
        return q
    e = 0
    while q * 10**e < 1:
        e += 1
    return Fraction(int(q * 10**e * 100) or 1, 100 * 10**e)


def _rec(cls: str, kind: str, data: dict[str, Any]) -> dict[str, Any]:
    return {"class": cls, "kind": kind, "trust": "evidence", "data": data}


def verify_records(seq: Family | Prefix, records: Any, path: str) -> list[Any]:
    """Re-verify evidence records (every stated bound, exactly); returns checker entries."""
    if not isinstance(records, list) or len(records) > 64:
        raise ExcitationFormatError(path, "expected a list of at most 64 evidence records")
    out = []
    cache: dict[int, tuple[Prefix, list[Any]]] = {}

    def prefix(K: int) -> tuple[Prefix, list[Any]]:
        if K not in cache:
            if isinstance(seq, Prefix):
                if K > seq.K:
                    raise ExcitationFormatError(path, f"a record uses K = {K} beyond the prefix's {seq.K} terms")
                pre = Prefix(seq.n, seq.mats[:K])
            else:
                if K > 5000:
                    raise ExcitationFormatError(path, "K beyond 5000")
                pre = seq.prefix(K)
            cache[K] = (pre, cumulative(pre))
        return cache[K]

    for i, r in enumerate(records):
        rp = f"{path}[{i}]"
        if not isinstance(r, dict) or set(r) != {"class", "kind", "trust", "data"} or r["trust"] != "evidence":
            raise ExcitationFormatError(rp, "expected {class, kind, trust: evidence, data}")
        d = r["data"]
        if not isinstance(d, dict) or not isinstance(d.get("K"), int) or isinstance(d.get("K"), bool) or d["K"] < 1:
            raise ExcitationFormatError(f"{rp}.data.K", "expected a positive integer")
        pre, cum = prefix(d["K"])
        try:
            ok, why = _verify_one(r["kind"], d, pre, cum)
        except (KeyError, TypeError, ValueError, IndexError) as exc:
            raise ExcitationFormatError(f"{rp}.data", f"malformed: {exc}") from None
        label = f"{r['class']}/{r['kind']}"
        reason = f"evidence on {pre.K} terms verified (not a proof)" if ok else why
        out.append(Entry("evid.", label, ok, reason, ("exact",)))
    return out


def _verify_one(kind: str, d: dict[str, Any], pre: Prefix, cum: list[Any]) -> tuple[bool, str]:
    K = pre.K
    if kind == "window-minima":
        for N, a_all, a_half in d["rows"]:
            N = int(N)
            a_all, a_half = parse_exact(a_all), parse_exact(a_half)
            for j in range(0, K - N):
                if not ge(window_sum(cum, j, j + N), a_all):
                    return False, f"window {j}..{j + N} is not >= {a_all} I"
            for j in range((K - N) // 2, K - N):
                if not ge(window_sum(cum, j, j + N), a_half):
                    return False, f"window {j}..{j + N} is not >= {a_half} I"
        return True, ""
    if kind == "shortest-windows":
        for k, N in enumerate(d["N_k"]):
            if N is None:
                continue
            if lam_lower(window_sum(cum, k, k + int(N))) <= 0:
                return False, f"the window {k}..{k + N} is not shown positive definite"
        return True, ""
    if kind == "tail-minima":
        step = int(d["step"])
        for i, a in enumerate(d["alpha"]):
            if not ge(window_sum(cum, i * step, K - 1), parse_exact(a)):
                return False, f"the tail {i * step}..{K - 1} is not >= {a} I"
        return True, ""
    if kind == "partial-sums":
        for n, a in d["rows"]:
            if not ge(cum[int(n) + 1], parse_exact(a)):
                return False, f"sum_(k<={n}) S_k is not >= {a} I"
        return True, ""
    if kind in ("greedy-windows", "theorem11-windows", "theorem12-groups"):
        eps = parse_exact(d["eps"])
        prev = -1
        for a, b in d["windows"]:
            a, b = int(a), int(b)
            if a != prev + 1 or b < a or b >= K:
                return False, f"the windows are not consecutive from 0 (at {a}..{b})"
            if not ge(window_sum(cum, a, b), eps):
                return False, f"the window {a}..{b} is not >= {eps} I"
            prev = b
        return True, ""
    raise ValueError(f"unknown evidence kind {kind!r}")

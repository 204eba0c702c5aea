"""Window diagrams in the style of Figures 7.1-7.4, and the RLS consequence (matplotlib, Agg).

:func:`plot_document` draws, for a certificate document of a family:

* the sequence ``S_k`` (``n = 1``: its values; ``n >= 2``: ``lambda_min`` and ``lambda_max`` of
  ``S_k``) as stems, as in the thesis's window diagrams;
* below it, one row of windows per certificate that has them: PE's sliding windows
  ``j..j+N`` (Figure 7.1), GPE's windows ``k..k+N_k`` starting at every ``k`` and overlapping
  (Figures 7.2-7.3), the disjoint windows of the WPE BIP with their lower bounds ``alpha_m``
  (Figure 7.4) and the MEOP's grouped windows;
* a second panel with the consequence: ``|theta~_k|^2`` of (7.9)-(7.10) with the proved lower
  bound (not GAS), or the certified ``lambda_min`` of the partial sums with the certificate's
  growth bound (GAS).
"""

from __future__ import annotations

from fractions import Fraction
from pathlib import Path
from typing import Any

import numpy as np

from oracles.excitation import analysis as AN
from oracles.excitation import series as SR
from oracles.excitation.kernel import Certificate, Kernel, _bip, bip_windows
from oracles.excitation.sequences import Family

__all__ = ["plot_document", "windows_of"]


def windows_of(
    family: Family, cert: Certificate, K: int, count: int = 6
) -> tuple[str, list[tuple[int, int]], list[str]]:
    """The label, the first windows inside ``0..K-1`` and their annotations for a certificate."""
    d = cert.data
    if cert.method == "periodic-minorant" or cert.method == "uniform-meop":
        N = int(d["N"])
        return f"PE: windows j..j+{N} (alpha = {d['alpha']})", [(j, j + N) for j in range(min(count, K - N))], []
    if cert.method == "growing-windows":
        T = int(d["T"])
        wins = [(k, k + T * (k + 1) - 1) for k in range(count) if k + T * (k + 1) - 1 < K]
        return "GPE-2: windows k..k+N_k, N_k = " + ("k" if T == 1 else f"{T}(k+1)-1"), wins, []
    if cert.method == "spanning":
        k = Kernel(family)
        infos = [AN.term_info(family)[i] for i in d["terms"]]
        wins = []
        for j in range(count):
            e = k._span_end(infos, j)
            if e < K:
                wins.append((j, e))
        return "GPE-1: windows k..k+N_k", wins, []
    if cert.method == "bip":
        bip = _bip(d["bip"], "bip", family)
        wins = bip_windows(bip, family, 64, limit=K)
        ann = []
        if bip["kind"] != "dyadic" and "lower" in d:
            lower = SR.MonoSum.from_json(d["lower"])
            mu = Fraction(d["mu"])
            ann = [f"{float(mu) * float(lower.arb(m).mid()):.2g}" for m in range(len(wins))]
            return f"{cert.cls}: BIP windows (alpha_m)", wins, ann
        return f"{cert.cls}: BIP windows (inf g >= {d.get('inf')})", wins, []
    return "", [], []


def _values(family: Family, K: int) -> tuple[np.ndarray, np.ndarray]:
    pre = family.prefix(K)
    lo, hi = [], []
    for M in pre.mats:
        if hasattr(M, "ncols"):
            F = np.array([[float(M[i, j].mid()) for j in range(M.ncols())] for i in range(M.nrows())])
        else:
            F = np.array([[float(x) for x in r] for r in M])
        w = np.linalg.eigvalsh(0.5 * (F + F.T))
        lo.append(w[0])
        hi.append(w[-1])
    return np.array(lo), np.array(hi)


def plot_document(doc: dict[str, Any], path: str | Path, *, K: int | None = None) -> Path:
    """Draw the window diagram and the consequence of a document (see the module docstring)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from oracles.excitation.certificates import read_document

    seq, has, lacks, certs = read_document(doc, "document")
    if not isinstance(seq, Family):
        raise ValueError("plots are drawn for families")
    cons = doc.get("consequence", {})
    K = K or min(int(cons.get("steps", 48)), 120)
    lo, hi = _values(seq, K)
    rows = []
    for cls in ("PE", "GPE-2", "GPE-1", "WPE", "MEOP", "OP"):
        c = certs.get(cls)
        if c is None or not c.holds:
            continue
        label, wins, ann = windows_of(seq, c, K)
        if wins and label not in [r[0] for r in rows]:
            rows.append((label, wins, ann))
    fig, (ax, ax2) = plt.subplots(2, 1, figsize=(9, 6.5), gridspec_kw={"height_ratios": [2.2, 1]})
    ks = np.arange(K)
    if seq.n == 1:
        ax.vlines(ks, 0, hi, color="0.2", lw=1.2)
        ax.plot(ks, hi, "o", color="0.2", ms=3)
        ax.set_ylabel("S_k")
    else:
        ax.vlines(ks, 0, hi, color="0.6", lw=1.0, label="lambda_max(S_k)")
        ax.vlines(ks + 0.15, 0, lo, color="C3", lw=1.4, label="lambda_min(S_k)")
        ax.legend(loc="upper right", fontsize=8)
    top = float(np.max(hi)) if len(hi) and np.max(hi) > 0 else 1.0
    y = -0.12 * top
    for label, wins, ann in rows:
        for i, (a, b) in enumerate(wins):
            col = f"C{i % 2}" if "BIP" in label else "C2"
            yy = y - (0.04 * top * (i % 3) if "BIP" not in label else 0)
            ax.plot([a - 0.35, b + 0.35], [yy, yy], color=col, lw=4, solid_capstyle="butt", alpha=0.8)
            if ann and i < len(ann) and b - a >= 1:
                ax.text((a + b) / 2, yy - 0.05 * top, ann[i], ha="center", va="top", fontsize=6)
        ax.text(K - 0.5, y, label, ha="right", va="bottom", fontsize=7)
        y -= 0.22 * top
    ax.set_ylim(y, top * 1.12)
    ax.axhline(0, color="0.8", lw=0.5)
    title = seq.name or "family"
    ax.set_title(f"{title}: has {', '.join(has) or '-'}; lacks {', '.join(lacks) or '-'}", fontsize=9)
    ax.set_xlim(-1, K)
    # consequence
    traj = cons.get("trajectory_sq")
    if cons.get("kind") == "not GAS" and traj:
        kk = [t[0] for t in traj]
        vv = [float(t[1]) for t in traj]
        ax2.semilogy(kk, vv, "o-", ms=3, label="|theta~_k|^2 by (7.9)-(7.10)")
        ax2.axhline(float(Fraction(cons["error_lower_bound_sq"])), color="C3", ls="--", label="proved lower bound")
        ax2.set_title("not GAS: the RLS error stays away from 0", fontsize=9)
    elif cons.get("kind") == "GAS":
        g = cons.get("lambda_min_growth", {}).get("rows", [])
        if g:
            nn = [r[0] for r in g]
            ax2.plot(nn, [float(r[1]) for r in g], "s--", ms=3, label="certificate: mu sum alpha_m")
            ax2.plot(nn, [float(r[2]) if r[2] != "-" else np.nan for r in g], "o-", ms=3, label="lambda_min(sum S_k)")
            ax2.set_xscale("symlog")
        ax2.set_title("GAS: lambda_min of the partial sums grows without bound", fontsize=9)
    ax2.legend(fontsize=8)
    ax2.set_xlabel("k (steps of RLS) / n (partial sums)")
    fig.tight_layout()
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    tmp = p.with_name(f".{p.name}.tmp.png")
    fig.savefig(tmp, dpi=110)
    plt.close(fig)
    tmp.replace(p)
    return p

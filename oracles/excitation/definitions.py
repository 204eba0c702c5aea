"""The conditions of chapter 7 on ``(S_k) subset N^n``, as printed and as read here.

Class names (the ``has`` / ``lacks`` entries of an ``ltf-excitation/1`` file):

``PE`` -- Definition 7 (persistently exciting)
    *"there exist alpha > 0 and N in N_0 such that, for all j in N_0, sum_{i=0}^N S_{i+j} >= alpha I_n."*
    Unlike Definition 3 (chapter 4, (4.16)), which asks ``N >= 1``, ``N = 0`` is allowed; the two
    define the same class (a window of ``N + 1`` terms contains one of ``N``).
``GPE-1`` -- Definition 8
    *"for all k in N_0, there exist N_k >= 0 and alpha_k > 0 such that sum_{i=0}^{N_k} S_{k+i} >= alpha_k I_n."*
    Read with ``N_k`` an integer.  Equivalently: for every ``k`` some window starting at ``k`` has
    a positive-definite sum.
``GPE-2`` -- Definition 9
    *"for all k in N_0, there exist N_k >= 0 and alpha_k > 0 such that sum_{i=0}^{N_k} S_{k+i} >=
    alpha_k I_n and sum_{k=0}^inf alpha_k = inf."*  **Ambiguous as printed**: the divergence of
    ``sum_k alpha_k`` sits inside the scope of ``for all k, there exist alpha_k`` (also in Table
    7.1), where ``k`` is bound twice.  Read: *there exist sequences* ``(N_k)`` and ``(alpha_k)``
    with the window inequality for every ``k`` and ``sum_k alpha_k = inf``.  Then GPE-2 holds iff
    ``T_k = lim_N lambda_min(sum_{i=0}^N S_{k+i}) > 0`` for every ``k`` and ``sum_k T_k = inf``.
``WPE`` -- Definition 10 (weakly persistently exciting)
    *"there exists a BIP (W_k) and a sequence (alpha_k) subset [0, inf) such that sum_k alpha_k = inf
    and, for all k in N_0, sum_{i in W_k} S_i >= alpha_k I_n."*  A BIP (bounded interval partition,
    section 7.5) is a partition of ``N_0`` into bounded intervals ordered by their minima.  Table
    7.1 and the remark after it ask ``alpha_k > 0``; Definition 10 allows ``alpha_k = 0``.  The two
    classes coincide (both are equivalent to (7.15)), but *for a fixed BIP* they do not (see
    :mod:`oracles.excitation.constructions`, Theorem 12's proof).
``MEOP`` -- Definition 12 (minimum eigenvalue Oresme partition)
    *"(g_k) is a MEOP of (S_k) if there exists a BIP (W_k) of N_0 such that g_k =
    lambda_min(sum_{j in W_k} S_j) and inf_k g_k > 0."*  The class: sequences that *have* a MEOP.
``OP`` -- Definition 11 (Oresme partition), for scalar sequences ``(a_k) subset [0, inf)`` only;
    ``OP`` applies to ``n = 1`` (where it is MEOP).
``7.15`` -- Theorem 10's condition ``lim_{n -> inf} lambda_min(sum_{k=0}^n S_k) = inf``, i.e. (7.1)
    with ``S_k = phi_k^T phi_k``.  It holds iff ``sum_k x^T S_k x = inf`` for every ``x != 0``
    (the partial sums increase; a compactness argument gives the converse), i.e. ``E = R^n`` in
    (7.2).

The hierarchy (each arrow checked by hand against the thesis's argument, see the README):
``PE => WPE <=> MEOP <=> (7.15) => GPE-2 => GPE-1``, and ``OP <=> MEOP`` for ``n = 1``.
``PE => WPE`` is the second observation after Definition 10 (its BIP is misprinted, see
:func:`oracles.excitation.constructions.pe_to_meop`); ``WPE <=> (7.15)`` is Theorem 11;
``WPE <=> MEOP`` Theorem 12; ``(7.15) => GPE-2`` is Table 7.1's "N" for GPE-2, not proved in
the thesis: every tail of a (7.15) sequence diverges in every direction, so ``alpha_k = 1`` with
finite ``N_k`` works.
"""

from __future__ import annotations

__all__ = [
    "CLASSES",
    "LEVEL",
    "TITLES",
    "implies",
    "implication_reason",
    "applicable",
    "classes_for",
]

CLASSES: tuple[str, ...] = ("PE", "WPE", "MEOP", "OP", "7.15", "GPE-2", "GPE-1")

#: Position in the hierarchy: a class implies every class of a lower or equal level.
LEVEL: dict[str, int] = {"PE": 5, "WPE": 4, "MEOP": 4, "OP": 4, "7.15": 4, "GPE-2": 3, "GPE-1": 2}

TITLES: dict[str, str] = {
    "PE": "persistently exciting (Definition 7)",
    "GPE-1": "GPE-1 (Definition 8)",
    "GPE-2": "GPE-2 (Definition 9)",
    "WPE": "weakly persistently exciting (Definition 10)",
    "MEOP": "has a minimum eigenvalue Oresme partition (Definition 12)",
    "OP": "has an Oresme partition (Definition 11, n = 1)",
    "7.15": "condition (7.15): lambda_min(sum_{k<=n} S_k) -> inf (Theorem 10)",
}

_REASON = {
    ("PE", "WPE"): "PE => WPE: the second observation after Definition 10 (BIP of windows of length N + 1)",
    ("WPE", "7.15"): "WPE => (7.15): Theorem 11, sufficiency (the display after Definition 10)",
    ("7.15", "WPE"): "(7.15) => WPE: Theorem 11, necessity ((7.16))",
    ("MEOP", "WPE"): "MEOP => WPE: Theorem 12, sufficiency (alpha_k = g_k)",
    ("WPE", "MEOP"): "WPE => MEOP: Theorem 12, necessity (grouping the windows)",
    ("7.15", "GPE-2"): "(7.15) => GPE-2: every tail diverges in every direction (alpha_k = 1)",
    ("GPE-2", "GPE-1"): "GPE-2 => GPE-1: Definition 9 contains Definition 8",
    ("OP", "MEOP"): "for n = 1, Definition 11 is Definition 12",
    ("MEOP", "OP"): "for n = 1, Definition 12 is Definition 11",
}


def applicable(cls: str, n: int) -> bool:
    """Whether the class is defined for dimension ``n`` (``OP`` only for scalars)."""
    return cls != "OP" or n == 1


def classes_for(n: int) -> tuple[str, ...]:
    return tuple(c for c in CLASSES if applicable(c, n))


def implies(a: str, b: str) -> bool:
    """Whether class ``a`` implies class ``b`` (for sequences of a dimension where both apply)."""
    return LEVEL[a] >= LEVEL[b]


def implication_reason(a: str, b: str) -> str:
    """The chain of results by which ``a`` implies ``b``."""
    if a == b:
        return "the same class"
    if not implies(a, b):
        raise ValueError(f"{a} does not imply {b}")
    chain_of = {"PE": 5, "WPE": 4, "GPE-2": 3, "GPE-1": 2}
    rep = {5: "PE", 4: "WPE", 3: "GPE-2", 2: "GPE-1"}
    steps = []
    x, y = a, b
    # within level 4, route through WPE
    if LEVEL[x] == 4 and x != "WPE":
        steps.append(_REASON.get((x, "WPE")) or _REASON[(x, "MEOP")] + "; " + _REASON[("MEOP", "WPE")])
        x = "WPE"
    lx, ly = chain_of.get(x, LEVEL[x]), LEVEL[y]
    cur = x
    while lx > ly:
        nxt = rep[lx - 1]
        if cur == "WPE" and nxt == "GPE-2":
            steps.append(_REASON[("WPE", "7.15")])
            steps.append(_REASON[("7.15", "GPE-2")])
        else:
            steps.append(_REASON[(cur, nxt)])
        cur, lx = nxt, lx - 1
    if LEVEL[y] == 4 and y != cur:
        steps.append(_REASON.get((cur, y)) or _REASON[("WPE", "MEOP")] + "; " + _REASON[("MEOP", y)])
    return "; ".join(steps)

"""RLS test cases from chapter-7 sequences: slowly exciting and excitation-losing data.

:func:`rls_case` turns a family into an :class:`oracles.conformance.cases.Case` for ``"rls"`` or ``"crf"``
with ``lam = 1``: the regressors are ``phi_k`` with ``phi_k^T phi_k = S_k``
(:meth:`~oracles.excitation.sequences.Family.regressor`, rounded to float64: the case's data is
what a candidate receives, the reference then takes those floats exactly), the measurements
``y_k = phi_k theta`` for a drawn ``theta``.  Slowly exciting sequences (``(k+1)^(-p)``, pulses
with growing gaps) make ``P_k^{-1}`` grow like ``log k`` or ``k^(1-p)``; excitation-losing ones
(summable weights along a direction) leave ``P_k`` with an eigenvalue that never falls.

:func:`excitation_cases` is a hypothesis strategy of such cases over the generator's families
(levels 2 to 4, ``n = 1..3``), for fuzzing an implementation with :func:`oracles.conformance.trace.evaluate`.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from hypothesis import strategies as st

from oracles.conformance.cases import Case
from oracles.excitation.generator import FAMILIES, build
from oracles.excitation.sequences import Family

__all__ = ["rls_case", "excitation_cases"]


def rls_case(
    family: Family,
    K: int,
    *,
    algorithm: str = "rls",
    theta: Any = None,
    theta0: Any = None,
    P0: Any = None,
    labels: tuple[str, ...] = (),
) -> Case:
    """An ``"rls"`` / ``"crf"`` (``lam = 1``) case of ``K`` steps on the family's regressors."""
    if algorithm not in ("rls", "crf"):
        raise ValueError(f"algorithm: expected 'rls' or 'crf', found {algorithm!r}")
    n = family.n
    rows = family.max_rows()
    phis = np.zeros((K, rows, n))
    for k in range(K):
        phi = family.regressor(k, rows=rows)
        for i in range(rows):
            for j in range(n):
                phis[k, i, j] = float(phi[i, j].mid())
    th = np.ones(n) if theta is None else np.asarray(theta, dtype=float)
    ys = phis @ th
    th0 = np.zeros(n) if theta0 is None else np.asarray(theta0, dtype=float)
    P = np.eye(n) if P0 is None else np.asarray(P0, dtype=float)
    params = {} if algorithm == "rls" else {"lam": 1.0}
    return Case(algorithm, th0, P, phis, ys, params, labels or (family.name,))


@st.composite
def excitation_cases(
    draw: st.DrawFn, *, algorithm: str | None = None, n: tuple[int, int] = (1, 3), length: tuple[int, int] = (8, 80)
) -> Case:
    """A case on a seeded family of level 2 (GPE-1, not GPE-2), 3 (GPE-2, not WPE) or 4 (WPE, not
    PE): slowly exciting or losing excitation, ``lam = 1``."""
    level = draw(st.sampled_from([4, 3, 2]))
    dim = draw(st.integers(*n))
    kinds = [k for k in FAMILIES[level] if dim >= 2 or not k.startswith("rotation")]
    kind = draw(st.sampled_from(kinds))
    seed = draw(st.integers(0, 2**16))
    fam, used = build(level, kind, dim, np.random.default_rng([seed, level, dim]), {})
    K = draw(st.integers(*length))
    alg = algorithm or draw(st.sampled_from(["rls", "crf"]))
    theta = draw(st.lists(st.floats(-10, 10, allow_nan=False, width=32), min_size=dim, max_size=dim))
    P0s = draw(st.sampled_from([1.0, 1e-3, 1e3]))
    labels = (f"level {level}", kind, *(f"{k}={v}" for k, v in sorted(used.items()) if k != "R"))
    return rls_case(fam, K, algorithm=alg, theta=theta, P0=np.eye(dim) * P0s, labels=labels)

"""Seeded hypothesis generation that does not depend on the modules loaded in the process.

A leaf module: the fuzzer of :mod:`theorems` and the campaigns of :mod:`oracles` both use it.
"""

from __future__ import annotations

import contextlib
from collections.abc import Iterator

__all__ = ["reproducible_generation"]


@contextlib.contextmanager
def reproducible_generation() -> Iterator[None]:
    """Make seeded hypothesis generation independent of the modules imported.

    Hypothesis (>= 6.13x) mixes into its draws literal constants mined from every *local* module
    loaded in the process, so the same seed would give different cases depending on what else was
    imported.  Inside this block that pool is empty (hypothesis's built-in constants remain), so a
    campaign is reproduced by its seed and the hypothesis version alone.  If hypothesis's internals
    change, the block does nothing (generation stays valid, only less reproducible).
    """
    try:
        from hypothesis.internal.conjecture import providers as _prov
        from hypothesis.internal.constants_ast import Constants
    except ImportError:  # pragma: no cover - other hypothesis versions
        yield
        return
    orig = getattr(_prov, "_get_local_constants", None)
    cache = getattr(_prov, "CONSTANTS_CACHE", None)
    if orig is None or cache is None:  # pragma: no cover
        yield
        return
    empty = Constants()
    _prov._get_local_constants = lambda: empty
    cache.cache.clear()
    try:
        yield
    finally:
        _prov._get_local_constants = orig
        cache.cache.clear()

"""Deciding a theorem's parameter hypotheses in a backend (used by EFRA and MRLS).

The hypotheses involve square roots ((3.6), (3.7), (3.13), (3.14)), which are irrational in
general; for the exact backend they are decided in Arb from the exact rational inputs, at 256,
1024 and 4096 bits in turn, which is rigorous.  A hypothesis that holds with equality cannot be
decided by balls and raises :class:`~oracles.numerics.backends.UndecidableError`.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from oracles.numerics.backends import ArbBackend, Backend, UndecidableError

__all__ = ["decide"]


def decide(b: Backend, fn: Callable[[Backend], Any]) -> Any:
    """``fn(backend)`` in ``b`` itself, or for exact arithmetic in Arb at increasing precision."""
    if not b.exact:
        return fn(b)
    last: UndecidableError | None = None
    for prec in (256, 1024, 4096):
        a = ArbBackend(prec=prec)
        try:
            with a.scope():
                return fn(a)
        except UndecidableError as exc:
            last = exc
    assert last is not None
    raise last


def convert(b: Backend, a: Backend, x: Any) -> Any:
    """A number ``x`` (of backend ``b``, or any input) as a number of backend ``a``."""
    x = b.num(x)
    return x if a is b else a.num(b.to_fraction(x))


def convert_matrix(b: Backend, a: Backend, M: Any) -> Any:
    """A matrix (native to ``b``, or any 2-D input) as a matrix of backend ``a``."""
    from oracles.numerics.backends import is_native
    from oracles.numerics.reference._base import to_matrix

    if not is_native(M):
        M = to_matrix(b, M, "P0")
    return M if a is b else a.matrix([[a.num(b.to_fraction(x)) for x in row] for row in b.rows(M)])

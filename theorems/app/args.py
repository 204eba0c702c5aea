"""Command-line values: numbers written with ASCII digits within documented caps, claim ids, and the
check that an option given explicitly applies to what was asked.

argparse's ``type=int`` and ``type=float`` accept any Unicode digit (``int("\\u0661")`` is 1) and any
size; every numeric option of ``ltf`` goes through :func:`integer` or :func:`real` instead, so a value
outside its cap is refused before any work starts, with one line naming the option.
"""

from __future__ import annotations

import argparse
import math
import re
from collections.abc import Callable, Iterable
from typing import Any

__all__ = ["integer", "real", "claim_id", "not_applicable", "MAX_SEED", "MAX_CHAPTER"]

#: Largest seed (``--seed``): seeds are nonnegative integers below 2^63.
MAX_SEED = 2**63 - 1
#: Largest chapter number (``--chapter``).
MAX_CHAPTER = 99

_INT = re.compile(r"[+-]?[0-9]{1,20}", re.ASCII)
_REAL = re.compile(r"[+-]?([0-9]{1,30}(\.[0-9]{0,30})?|\.[0-9]{1,30})([eE][+-]?[0-9]{1,3})?", re.ASCII)


def integer(lo: int, hi: int, *, what: str = "an integer") -> Callable[[str], int]:
    """An argparse ``type``: an integer written with ASCII digits in ``lo..hi``."""

    def parse(text: str) -> int:
        if not _INT.fullmatch(text):
            raise argparse.ArgumentTypeError(f"expected {what} written with the digits 0-9, found {text[:40]!r}")
        v = int(text)
        if not lo <= v <= hi:
            raise argparse.ArgumentTypeError(f"expected {what} in {lo}..{hi}, found {v}")
        return v

    parse.__name__ = "integer"
    return parse


def real(lo: float, hi: float, *, lo_open: bool = False, what: str = "a number") -> Callable[[str], float]:
    """An argparse ``type``: a finite decimal number written with ASCII digits, in ``[lo, hi]``
    (``(lo, hi]`` with ``lo_open``)."""

    def parse(text: str) -> float:
        if not _REAL.fullmatch(text):
            raise argparse.ArgumentTypeError(f"expected {what} written with the digits 0-9, found {text[:40]!r}")
        v = float(text)
        below = v <= lo if lo_open else v < lo
        if not math.isfinite(v) or below or v > hi:
            rng = f"({lo:g}, {hi:g}]" if lo_open else f"[{lo:g}, {hi:g}]"
            raise argparse.ArgumentTypeError(f"expected {what} in {rng}, found {text[:40]}")
        return v

    parse.__name__ = "real"
    return parse


def claim_id(text: str) -> str:
    """An argparse ``type``: a claim id (ASCII, nothing after its last segment)."""
    from theorems.engine.witness import MAX_ID, is_claim_id

    if not is_claim_id(text):
        raise argparse.ArgumentTypeError(
            f"expected a claim id ch<N>.<topic>.<name> (ASCII, at most {MAX_ID} characters), found {text[:80]!r}"
        )
    return text


def not_applicable(args: argparse.Namespace, options: Iterable[str], why: str) -> None:
    """Raise ``ValueError`` naming the first of ``options`` (attribute names) given explicitly (not
    ``None``, ``False`` or empty): an option that does not apply is refused, never ignored."""
    for name in options:
        v: Any = getattr(args, name, None)
        if v is not None and v is not False and v != []:
            flag = "--" + name.replace("_", "-")
            raise ValueError(f"{flag} does not apply {why}")

"""Where the project's shared inputs are: the thesis text and the NIST StRD files of ``../shared``.

``$LTF_SHARED`` if set; else the first ``shared`` directory holding the requested entry among the
one beside the repository root (a source checkout) and the one beside the current directory (an
installed package run from the checkout).
"""

from __future__ import annotations

import os
from pathlib import Path

__all__ = ["shared_path", "THESIS"]

THESIS = ("thesis", "000_707cf3093ea56b49.txt")
"""The path of the thesis text under the shared directory."""


def _roots() -> list[Path]:
    env = os.environ.get("LTF_SHARED")
    if env:
        return [Path(env)]
    return [Path(__file__).resolve().parents[1].parent / "shared", Path.cwd().resolve().parent / "shared"]


def shared_path(*parts: str, glob: str | None = None) -> Path:
    """The first candidate ``ROOT/parts...`` that exists (for a directory with ``glob``: that holds
    a match); the first candidate if none does, so the caller's error names where it looked."""
    roots = _roots()
    for root in roots:
        p = root.joinpath(*parts)
        if (glob is None and p.exists()) or (glob is not None and any(p.glob(glob))):
            return p
    return roots[0].joinpath(*parts)

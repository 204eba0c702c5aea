"""Reading untrusted files strictly: the one JSON reader of the tools that take files.

:func:`read_json` parses with a size limit, refuses NaN/Infinity and duplicate keys, and keeps
non-integer numbers as their text (read later, exactly, by :func:`oracles.backends.parse_exact`).
This module imports nothing of the project (a leaf), so every reader can use it.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

__all__ = ["CaseFormatError", "read_json", "MAX_BYTES", "MAX_NUMBER_CHARS"]


class CaseFormatError(ValueError):
    """A case (or trace) file that does not follow its schema; ``.path`` says where."""

    def __init__(self, path: str, message: str):
        self.path = path
        super().__init__(f"{path}: {message}")


#: Default size limit of a file read (bytes).
MAX_BYTES = 256 * 2**20
MAX_NUMBER_CHARS = 2000


class _Num(str):
    """A JSON number token kept as its text."""


def _no_dups(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for k, v in pairs:
        if k in out:
            raise ValueError(f"duplicate key {k!r}")
        out[k] = v
    return out


def _reject(token: str) -> Any:
    raise ValueError(f"{token} is not a JSON number")


def _number(token: str) -> _Num:
    if len(token) > MAX_NUMBER_CHARS:
        raise ValueError("number token too long")
    return _Num(token)


def _int(token: str) -> int | _Num:
    if len(token) > 30:
        return _number(token)
    return int(token)


def read_json(path: Path, max_bytes: int = MAX_BYTES) -> Any:
    """Parse an untrusted JSON file strictly: size-limited, no NaN/Infinity, no duplicate keys;
    non-integer numbers are kept as their text (read later by ``parse_exact``).

    Raises
    ------
    CaseFormatError
        With the file name and the reason.
    """
    p = Path(path)
    try:
        size = p.stat().st_size
    except OSError as exc:
        raise CaseFormatError(str(p), f"cannot read: {exc.strerror or exc}") from None
    if size > max_bytes:
        raise CaseFormatError(str(p), f"{size} bytes exceeds the limit of {max_bytes}")
    try:
        raw = p.read_bytes()
        text = raw.decode("utf-8")
        return json.loads(text, parse_float=_number, parse_int=_int, parse_constant=_reject, object_pairs_hook=_no_dups)
    except UnicodeDecodeError:
        raise CaseFormatError(str(p), "not UTF-8 text") from None
    except RecursionError:
        raise CaseFormatError(str(p), "nested too deeply") from None
    except ValueError as exc:
        raise CaseFormatError(str(p), f"not valid JSON: {exc}") from None

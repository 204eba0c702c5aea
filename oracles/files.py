"""Reading untrusted files: the one reader of every file the tools take (witnesses, traces, vectors,
cases, excitation specs).

Every limit is checked before the work it protects:

* only a **regular file** is read (a FIFO, a device such as ``/dev/zero`` behind a symlink, a
  directory or a socket is refused without blocking), and at most ``max_bytes`` of it;
* the JSON may nest at most ``max_depth`` levels (checked by a scan before parsing);
* every number token is **ASCII** (``[0-9]``: the other Unicode digits Python's parser accepts are
  refused), at most :data:`MAX_NUMBER_CHARS` characters, with a decimal exponent of at most
  :data:`MAX_EXPONENT` in absolute value (``1e100000000`` is refused before anything is computed);
* ``NaN``, ``Infinity`` and duplicate keys are refused;
* non-integer numbers are kept as their text, read later, exactly and within the same limits, by
  :func:`oracles.numerics.backends.parse_exact`.

A file that breaks a rule raises :class:`CaseFormatError` (a ``ValueError``) naming the file, the
field when known, and the problem, so a command prints one line and exits 2.  This module imports
nothing of the project (a leaf), so every reader can use it.
"""

from __future__ import annotations

import errno
import json
import os
import re
import stat
from pathlib import Path
from typing import Any

__all__ = [
    "CaseFormatError",
    "read_json",
    "read_bytes",
    "check_number_token",
    "MAX_BYTES",
    "MAX_DEPTH",
    "MAX_NUMBER_CHARS",
    "MAX_EXPONENT",
]


class CaseFormatError(ValueError):
    """An input file (case, trace, vectors, witness, spec) that breaks its rules; ``.path`` says where
    (the file, then the field)."""

    def __init__(self, path: str, message: str):
        self.path = path
        super().__init__(f"{path}: {message}")


#: Default size limit of a file read (bytes).
MAX_BYTES = 256 * 2**20
#: Default nesting limit of a JSON document.
MAX_DEPTH = 64
#: Longest number token (characters).
MAX_NUMBER_CHARS = 2000
#: Largest decimal exponent (in absolute value) of a number token.
MAX_EXPONENT = 10_000

_NUMBER = re.compile(r"-?(0|[1-9][0-9]*)(\.[0-9]+)?([eE][-+]?[0-9]+)?", re.ASCII)


def check_number_token(token: str) -> None:
    """Raise ``ValueError`` unless ``token`` is an ASCII JSON number within the limits."""
    if len(token) > MAX_NUMBER_CHARS:
        raise ValueError(f"number of {len(token)} characters (the limit is {MAX_NUMBER_CHARS})")
    m = _NUMBER.fullmatch(token)
    if m is None:
        raise ValueError(f"number {token[:40]!r} is not written with ASCII digits")
    if m.group(3):
        e = m.group(3)[1:].lstrip("+-").lstrip("0") or "0"
        if len(e) > 6 or int(e) > MAX_EXPONENT:
            raise ValueError(f"number {token[:40]!r}: exponent beyond +-{MAX_EXPONENT}")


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
    check_number_token(token)
    return _Num(token)


def _float(token: str) -> float:
    check_number_token(token)
    return float(token)


def _int(token: str) -> int | _Num:
    check_number_token(token)
    if len(token) > 30:
        return _Num(token)
    return int(token)


def read_bytes(path: str | Path, max_bytes: int = MAX_BYTES) -> bytes:
    """The bytes of a regular file, at most ``max_bytes`` of them.

    Raises
    ------
    CaseFormatError
        The path cannot be opened, is not a regular file (FIFO, device, directory, socket -- refused
        without blocking), or is larger than ``max_bytes``.
    """
    p = str(path)
    try:
        fd = os.open(p, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_CLOEXEC", 0))
    except OSError as exc:
        if exc.errno == errno.EISDIR:
            raise CaseFormatError(p, "is a directory, not a file") from None
        raise CaseFormatError(p, f"cannot read: {exc.strerror or exc}") from None
    try:
        st = os.fstat(fd)
        if not stat.S_ISREG(st.st_mode):
            kind = (
                "a directory"
                if stat.S_ISDIR(st.st_mode)
                else "a FIFO"
                if stat.S_ISFIFO(st.st_mode)
                else "a device"
                if stat.S_ISCHR(st.st_mode) or stat.S_ISBLK(st.st_mode)
                else "a socket"
                if stat.S_ISSOCK(st.st_mode)
                else "not a regular file"
            )
            raise CaseFormatError(p, f"is {kind}, not a regular file")
        if st.st_size > max_bytes:
            raise CaseFormatError(p, f"{st.st_size} bytes exceeds the limit of {max_bytes}")
        chunks = []
        total = 0
        while True:
            b = os.read(fd, min(1 << 20, max_bytes + 1 - total))
            if not b:
                break
            chunks.append(b)
            total += len(b)
            if total > max_bytes:
                raise CaseFormatError(p, f"more than {max_bytes} bytes")
        return b"".join(chunks)
    finally:
        os.close(fd)


def _depth(text: str) -> int:
    """Largest nesting of ``[``/``{`` outside strings (a linear scan, before parsing)."""
    depth = best = 0
    in_str = esc = False
    for ch in text:
        if in_str:
            if esc:
                esc = False
            elif ch == "\\":
                esc = True
            elif ch == '"':
                in_str = False
        elif ch == '"':
            in_str = True
        elif ch in "[{":
            depth += 1
            best = max(best, depth)
        elif ch in "]}":
            depth -= 1
    return best


def read_json(
    path: str | Path, max_bytes: int = MAX_BYTES, *, max_depth: int = MAX_DEPTH, exact_numbers: bool = True
) -> Any:
    """Parse an untrusted JSON file strictly (see the module docstring for the rules): size- and
    depth-limited, a regular file only, ASCII numbers with bounded exponents, no NaN/Infinity, no
    duplicate keys; non-integer numbers are kept as their text (read later by ``parse_exact``), or
    with ``exact_numbers=False`` read as floats (documents whose numbers are only displayed, such
    as reports), and integers of more than 30 digits are kept as their text.

    Raises
    ------
    CaseFormatError
        With the file name and the reason.
    """
    p = str(path)
    raw = read_bytes(p, max_bytes)
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError:
        raise CaseFormatError(p, "not UTF-8 text") from None
    d = _depth(text)
    if d > max_depth:
        raise CaseFormatError(p, f"nested {d} levels deep (the limit is {max_depth})")
    try:
        return json.loads(
            text,
            parse_float=_number if exact_numbers else _float,
            parse_int=_int,
            parse_constant=_reject,
            object_pairs_hook=_no_dups,
        )
    except RecursionError:
        raise CaseFormatError(p, "nested too deeply") from None
    except ValueError as exc:
        raise CaseFormatError(p, f"not valid JSON: {exc}") from None

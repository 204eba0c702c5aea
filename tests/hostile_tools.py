"""Helpers of the hostile suite: run ``ltf`` (in a subprocess or in this process), check that the
answer is one line, and prove that nothing outside the output folder changed."""

from __future__ import annotations

import hashlib
import os
import stat
import subprocess
import sys
import time
from collections.abc import Callable, Iterable
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
LTF = [sys.executable, "-m", "theorems.app.cli"]


def ltf(
    *args: str,
    cwd: Path | None = None,
    timeout: float = 180,
    env: dict | None = None,
    preexec: Callable[[], None] | None = None,
) -> tuple[subprocess.CompletedProcess, float]:
    """Run ``ltf ARGS`` in a subprocess; return the result and the wall time."""
    e = {**os.environ, "PYTHONPATH": str(ROOT), **(env or {})}
    t0 = time.perf_counter()
    r = subprocess.run(
        [*LTF, *args], cwd=cwd, capture_output=True, text=True, timeout=timeout, env=e, preexec_fn=preexec
    )
    return r, time.perf_counter() - t0


def ltf_here(capsys, *args: str) -> tuple[int, str, str, float]:
    """Run ``ltf ARGS`` in this process (the registry is loaded once); exit status, out, err, seconds."""
    from theorems.app.cli import main

    capsys.readouterr()
    t0 = time.perf_counter()
    try:
        code = main(list(args))
    except SystemExit as exc:  # argparse
        code = int(exc.code or 0)
    el = time.perf_counter() - t0
    out, err = capsys.readouterr()
    return code, out, err, el


def one_line(text: str) -> str:
    """The one non-empty line of ``text`` (assert there is exactly one, and no traceback)."""
    lines = [line for line in text.splitlines() if line.strip()]
    assert "Traceback" not in text, text
    assert len(lines) == 1, f"expected one line, found {len(lines)}:\n{text}"
    return lines[0]


def _entry(p: Path) -> tuple:
    st = os.lstat(p)
    if stat.S_ISLNK(st.st_mode):
        return ("link", os.readlink(p))
    if stat.S_ISREG(st.st_mode):
        return ("file", st.st_size, stat.S_IMODE(st.st_mode), hashlib.sha256(p.read_bytes()).hexdigest())
    if stat.S_ISDIR(st.st_mode):
        return ("dir", stat.S_IMODE(st.st_mode))
    return ("special", stat.S_IFMT(st.st_mode), stat.S_IMODE(st.st_mode))


def snapshot(root: Path, *, outputs: Iterable[Path] = ()) -> dict[str, tuple]:
    """Every entry under ``root`` (links not followed) with its kind, size, mode and content hash,
    except the declared outputs (and what is inside them)."""
    skip = {os.path.abspath(p) for p in outputs}
    out: dict[str, tuple] = {}
    for dirpath, dirnames, filenames in os.walk(root, followlinks=False):
        for name in [*dirnames, *filenames]:
            p = Path(dirpath) / name
            a = os.path.abspath(p)
            if a in skip or any(a.startswith(s + os.sep) for s in skip):
                continue
            out[str(p.relative_to(root))] = _entry(p)
        dirnames[:] = [d for d in dirnames if os.path.abspath(Path(dirpath) / d) not in skip]
    return out


def assert_unchanged(before: dict[str, tuple], root: Path, *, outputs: Iterable[Path] = ()) -> None:
    after = snapshot(root, outputs=outputs)
    changed = sorted(k for k in set(before) | set(after) if before.get(k) != after.get(k))
    assert not changed, f"changed outside the outputs: {changed[:10]}"


def assert_dev_null_intact() -> None:
    st = os.lstat("/dev/null")
    assert stat.S_ISCHR(st.st_mode) and os.major(st.st_rdev) == 1 and os.minor(st.st_rdev) == 3, "/dev/null replaced"

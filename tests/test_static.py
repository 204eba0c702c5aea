"""Static checks of the code, run as tests: ruff on the whole repository, mypy on the typed core.

* ``ruff check`` (the rules of ``[tool.ruff]``) finds nothing anywhere in the repository;
* ``mypy`` (``[tool.mypy]``: the verdict core ``theorems/engine``, the exact layer and the number
  backends of ``oracles/numerics``, the estimators) finds no error.

Both write their caches outside the tree.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _run(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", *args], cwd=ROOT, capture_output=True, text=True, timeout=900)


def test_ruff_finds_nothing():
    out = _run("ruff", "check", "--no-cache", ".")
    assert out.returncode == 0, out.stdout + out.stderr


def test_mypy_finds_no_error_in_the_engine_the_exact_layer_and_the_estimators(tmp_path):
    out = _run("mypy", "--config-file", "pyproject.toml", "--cache-dir", str(tmp_path / "mypy"))
    assert out.returncode == 0, out.stdout + out.stderr
    assert "Success: no issues found" in out.stdout

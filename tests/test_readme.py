"""The README is a page a newcomer reads in minutes, and its tour runs as written.

* at most 300 lines; every local link it makes points at a file of the repository;
* every command of "A tour" runs, in order, in a fresh folder, with exit status 0 (the commands are
  the README's own lines, run by ``ltf``'s ``main`` in this process's interpreter).
"""

from __future__ import annotations

import os
import re
import shlex
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text()


def test_the_readme_is_a_page():
    assert len(README.splitlines()) <= 300


def test_every_local_link_of_the_readme_exists():
    links = re.findall(r"\]\(([^)#]+)(?:#[^)]*)?\)", README)
    missing = [u for u in links if "://" not in u and not (ROOT / u).exists()]
    assert links and not missing


def tour() -> list[str]:
    section = README.split("## A tour", 1)[1].split("\n## ", 1)[0]
    return [line.strip().split("  #", 1)[0].strip() for line in section.splitlines() if line.startswith("    ltf ")]


def test_the_tour_runs_as_written_in_a_fresh_folder(tmp_path):
    cmds = tour()
    assert len(cmds) >= 8
    env = {**os.environ, "LTF_SHARED": str(ROOT.parent / "shared"), "PYTHONPATH": str(ROOT)}
    for cmd in cmds:
        argv = shlex.split(cmd)
        # the shell expands the README's globs; so does the test, in the tour's folder
        args = [str(p) for a in argv[1:] for p in (sorted(tmp_path.glob(a)) if "*" in a else [a])]
        run = subprocess.run(
            [sys.executable, "-m", "theorems.app.cli", *args], cwd=tmp_path, env=env, capture_output=True, text=True
        )
        assert run.returncode == 0, f"{cmd}: exit {run.returncode}\n{run.stderr[-2000:]}"

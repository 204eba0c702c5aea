"""The runners: ``ltf conform run MODULE:FACTORY`` and the pytest plugin work from another folder on
the installed package (exit 0 iff the implementation passes, 1 if not, 2 on usage errors), and the
JavaScript reference client in ``conformance/`` conforms where node is installed."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

CANDIDATE = '''
import numpy as np

class Conventional:
    """(4.2)-(4.3) as printed."""

    def __init__(self, theta0, P0, lam):
        self.theta, self.P, self.lam = np.array(theta0, float), np.array(P0, float), float(lam)

    def update(self, phi, y):
        P, lam = self.P, self.lam
        S = lam * np.eye(phi.shape[0]) + phi @ P @ phi.T
        self.P = (P - P @ phi.T @ np.linalg.solve(S, phi @ P)) / lam
        self.theta = self.theta + self.P @ phi.T @ (y - phi @ self.theta)
        return {}

class LamTwice(Conventional):
    def update(self, phi, y):
        super().update(phi, y)
        self.P = self.P / self.lam
        return {}

def good(theta0, P0, lam):
    return Conventional(theta0, P0, lam)

def bad(theta0, P0, lam):
    return LamTwice(theta0, P0, lam)
'''


@pytest.fixture()
def user_dir(tmp_path):
    (tmp_path / "mycrf.py").write_text(CANDIDATE)
    return tmp_path


def _run(args, cwd):
    env = {k: v for k, v in __import__("os").environ.items() if k != "PYTHONPATH"}
    return subprocess.run(args, cwd=cwd, capture_output=True, text=True, env=env, timeout=600)


def test_ltf_conform_run_exit_codes(user_dir):
    ltf = [sys.executable, "-m", "theorems.app.cli", "conform", "run"]
    common = ["--algorithm", "crf", "--cases", "30", "--seed", "1"]
    ok = _run([*ltf, "mycrf:good", *common, "--json", "report.json"], user_dir)
    assert ok.returncode == 0, ok.stdout + ok.stderr
    assert json.loads((user_dir / "report.json").read_text())["passed"] is True
    bad = _run([*ltf, "mycrf:bad", *common, "--save-failures", "fails"], user_dir)
    assert bad.returncode == 1 and "lambda-twice" in bad.stdout, bad.stdout + bad.stderr
    assert list((user_dir / "fails").glob("*lambda-twice*.json"))
    for spec in ("mycrf", "nosuchmodule:f", "mycrf:nothing"):
        usage = _run([*ltf, spec, "--algorithm", "crf"], user_dir)
        assert usage.returncode == 2 and "factory" in usage.stderr and "Traceback" not in usage.stderr


def test_the_pytest_plugin_runs_the_campaign_as_items(user_dir):
    pytest_ = [sys.executable, "-m", "pytest", "-p", "no:cacheprovider", "-q", "--ltf-algorithm", "crf"]
    ok = _run([*pytest_, "--ltf-factory", "mycrf:good", "--ltf-cases", "30", "--ltf-p", "1"], user_dir)
    assert ok.returncode == 0 and "passed" in ok.stdout, ok.stdout + ok.stderr
    bad = _run([*pytest_, "--ltf-factory", "mycrf:bad", "--ltf-cases", "30", "-rf"], user_dir)
    assert bad.returncode == 1 and "fails:lambda-twice" in bad.stdout, bad.stdout + bad.stderr


@pytest.mark.skipif(shutil.which("node") is None, reason="node is not installed")
def test_the_javascript_reference_client_conforms(tmp_path):
    from theorems.app.cli import main as ltf

    v, t = tmp_path / "v", tmp_path / "t"
    assert ltf(["conform", "vectors", "--algorithm", "crf", "--count", "30", "--seed", "11", "--out", str(v)]) == 0
    r = subprocess.run(["node", str(ROOT / "conformance" / "crf.js"), str(v), str(t)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    out = tmp_path / "report.json"
    code = ltf(["conform", "check", *map(str, sorted(t.glob("*.json"))), "--vectors", str(v), "--format", "json",
                "--out", str(out)])  # fmt: skip
    rows = json.loads(out.read_text())["traces"]
    assert code == 0 and not [r for r in rows if r["verdict"] in ("fails", "error")], rows
    assert any(r["verdict"] == "conforms-with-weaknesses" for r in rows)  # (4.3) cancels on some of them

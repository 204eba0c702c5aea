"""``ltf conform``: vectors written with exact inputs and expected trajectories; traces of a correct
implementation pass (exit 0), of a buggy one fail (exit 1); untrusted files are refused with a
clear message (exit 2), never evaluated."""

from __future__ import annotations

import hashlib
import json
import re

import numpy as np
import pytest
from mutants import CORRECT, MUTANTS
from test_agreement import Float32CRF

from oracles.cases import case_from_json
from oracles.conform import write_trace
from oracles.files import read_json
from oracles.trace import run_candidate
from theorems.engine.cli import main as ltf


@pytest.fixture(scope="module")
def vectors(tmp_path_factory):
    d = tmp_path_factory.mktemp("vectors")
    assert ltf(["conform", "vectors", "--algorithm", "crf", "--count", "6", "--seed", "3", "--out", str(d)]) == 0
    return d


def traces(vectors, out, factory, precision="binary64"):
    out.mkdir(exist_ok=True)
    paths = []
    for f in sorted(vectors.glob("crf-*.json")):
        obj = read_json(f)
        case = case_from_json(obj, str(f))
        tr = run_candidate(factory, case)
        ex = {k: v[: tr.updates] for k, v in tr.extras.items() if k == "residual"}
        err = None if tr.error is None else (tr.error[0], tr.error[2])
        paths.append(write_trace(out / f.name, obj["id"], tr.theta, tr.P, extras=ex, precision=precision, error=err))
    return paths


def test_vectors_hold_exact_inputs_the_reference_and_its_tolerances(vectors):
    index = json.loads((vectors / "index.json").read_text())
    assert index["schema"] == "ltf-vectors/1" and len(index["cases"]) == 6
    for entry in index["cases"]:
        text = (vectors / entry["file"]).read_text()
        assert hashlib.sha256(text.encode()).hexdigest() == entry["sha256"]
        obj = json.loads(text)
        case = case_from_json(obj)
        exp = obj["expected"]
        K = case.steps
        assert len(exp["theta"]) == len(exp["tol_theta"]) == K + 1 and len(exp["P"]) == K + 1
        assert all(isinstance(x, str) for x in obj["inputs"]["theta0"])  # exact decimal strings
        # an implementer can check a run against the expected trajectory without the tool
        tr = run_candidate(CORRECT["crf"], case)
        k = min(exp["checked"], tr.theta.shape[0]) - 1
        err = np.linalg.norm(tr.theta[k] - np.array([float(x) for x in exp["theta"][k]]))
        assert err <= float(exp["tol_theta"][k]) + 1e-15 * np.linalg.norm(tr.theta[k])


def test_traces_of_a_correct_implementation_pass_and_of_a_buggy_one_fail(vectors, tmp_path, capsys):
    good = traces(vectors, tmp_path / "good", CORRECT["crf"])
    assert ltf(["conform", "check", *map(str, good), "--vectors", str(vectors)]) == 0
    assert "0 failed" in capsys.readouterr().out
    mutant = next(m for m in MUTANTS if m.name == "gain-sign")
    bad = traces(vectors, tmp_path / "bad", mutant.factory)
    out = tmp_path / "report.json"
    assert (
        ltf(["conform", "check", *map(str, bad), "--vectors", str(vectors), "--format", "json", "--out", str(out)]) == 1
    )
    rows = json.loads(out.read_text())["traces"]
    assert any(r["status"] == "fail" and r["kind"] in ("P", "theta") for r in rows)


def test_a_binary32_trace_is_held_to_binary32(vectors, tmp_path):
    fac = lambda th, P, lam: Float32CRF(th, P, lam)  # noqa: E731
    paths = traces(vectors, tmp_path / "f32", fac, precision="binary32")
    assert ltf(["conform", "check", *map(str, paths), "--vectors", str(vectors)]) == 0
    for p in paths:  # the same numbers declared binary64
        obj = json.loads(p.read_text())
        obj["precision"] = "binary64"
        p.write_text(json.dumps(obj))
    assert ltf(["conform", "check", *map(str, paths), "--vectors", str(vectors)]) == 1


def _one_trace(vectors, tmp_path):
    return traces(vectors, tmp_path / "t", CORRECT["crf"])[1]


@pytest.mark.parametrize(
    "mutate, message",
    [
        (lambda t: t.replace('"theta": [[', '"theta": [[NaN, ', 1), "not a JSON number"),
        (lambda t: t.replace('{"schema"', '{"schema": "x", "schema"', 1), "duplicate key"),
        (lambda t: t.replace('{"schema"', '{"__class__": 1, "schema"', 1), "unknown keys"),
        (lambda t: t.replace('"case": "crf-0001"', '"case": "../crf-0001"', 1), "expected a case id"),
        (lambda t: re.sub(r'"theta": \[\[[^,\]]+', '"theta": [["1+1"', t, count=1), "not a decimal or rational"),
        (lambda t: t.replace('"precision": "binary64"', '"precision": "decimal128"', 1), "expected one of"),
        (lambda t: t.replace('"theta": [[', '"theta": [[[', 1)[:-2], "not valid JSON"),
    ],
    ids=["nan", "duplicate-key", "unknown-key", "path-traversal", "expression", "precision", "truncated"],
)
def test_untrusted_traces_are_refused_with_a_clear_message(vectors, tmp_path, capsys, mutate, message):
    p = _one_trace(vectors, tmp_path)
    p.write_text(mutate(p.read_text()))
    assert ltf(["conform", "check", str(p), "--vectors", str(vectors), "--format", "json"]) == 2
    row = json.loads(capsys.readouterr().out)["traces"][0]
    assert row["status"] == "error" and message in row["message"]


def test_size_limits_and_tampered_cases_are_refused(vectors, tmp_path, capsys):
    p = _one_trace(vectors, tmp_path)
    assert ltf(["conform", "check", str(p), "--vectors", str(vectors), "--max-bytes", "100"]) == 2
    assert "exceeds the limit" in capsys.readouterr().out
    obj = json.loads(p.read_text())
    obj["case_sha256"] = "0" * 64
    p.write_text(json.dumps(obj))
    assert ltf(["conform", "check", str(p), "--vectors", str(vectors), "--format", "json"]) == 2
    assert "differs from the trace's case_sha256" in capsys.readouterr().out


def test_wrong_shapes_in_a_trace_are_format_errors(vectors, tmp_path, capsys):
    p = _one_trace(vectors, tmp_path)
    obj = json.loads(p.read_text())
    obj["theta"][0] = obj["theta"][0] + [0.0]
    p.write_text(json.dumps(obj))
    assert ltf(["conform", "check", str(p), "--vectors", str(vectors), "--format", "json"]) == 2
    assert "expected a list of" in capsys.readouterr().out

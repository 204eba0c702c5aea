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

from oracles.conformance.cases import case_from_json
from oracles.conformance.conform import write_trace
from oracles.conformance.trace import run_candidate
from oracles.files import read_json
from theorems.app.cli import main as ltf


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


def test_a_binary32_trace_is_held_to_binary32_vectors(tmp_path):
    v32 = tmp_path / "v32"
    assert ltf(["conform", "vectors", "--algorithm", "crf", "--count", "6", "--seed", "3", "--out", str(v32)]) == 0
    assert ltf(["conform", "vectors", "--algorithm", "crf", "--count", "6", "--seed", "3", "--out", str(v32),
                "--precision", "binary32"]) == 0  # fmt: skip
    fac = lambda th, P, lam: Float32CRF(th, P, lam)  # noqa: E731
    paths = traces(v32, tmp_path / "f32", fac, precision="binary32")
    assert ltf(["conform", "check", *map(str, paths), "--vectors", str(v32)]) == 0


def test_the_required_precision_comes_from_the_vectors(vectors, tmp_path, capsys):
    # a binary32 trace against binary64 vectors fails, whatever tolerance it would have liked
    fac = lambda th, P, lam: Float32CRF(th, P, lam)  # noqa: E731
    paths = traces(vectors, tmp_path / "f32", fac, precision="binary32")
    assert ltf(["conform", "check", *map(str, paths), "--vectors", str(vectors), "--format", "json"]) == 1
    rows = json.loads(capsys.readouterr().out)["traces"]
    assert all(r["verdict"] == "fails" and r["cause"] == "precision-lower-than-declared" for r in rows)
    # a trace off by 0.5 that declares binary16 does not pass either
    good = traces(vectors, tmp_path / "good", CORRECT["crf"])
    obj = json.loads(good[0].read_text())
    obj["precision"] = "binary16"
    obj["theta"] = [[x + 0.5 for x in th] for th in obj["theta"]]
    good[0].write_text(json.dumps(obj))
    assert ltf(["conform", "check", str(good[0]), "--vectors", str(vectors)]) == 1


def test_vectors_hold_no_duplicate_cases_and_follow_the_profile(tmp_path):
    d = tmp_path / "v"
    args = ["--count", "12", "--seed", "5", "--n", "1-2", "--p", "1", "--P0", "scaled-identity", "--theta0", "zero"]
    assert ltf(["conform", "vectors", "--algorithm", "crf", "--out", str(d), *args]) == 0
    keys = set()
    for f in sorted(d.glob("crf-*.json")):
        case = case_from_json(read_json(f), str(f))
        keys.add(case.key)
        assert case.n <= 2 and case.p == 1 and not case.theta0.any()
        assert np.array_equal(case.P0, case.P0[0, 0] * np.eye(case.n)) and np.frexp(case.P0[0, 0])[0] == 0.5
    assert len(keys) == len(list(d.glob("crf-*.json"))) == 12


def test_non_finite_states_in_any_json_spelling_are_judged(tmp_path, capsys):
    # lam = 1e-6 and no excitation: P_k = 1e6^k P_0 leaves binary64 at k ~ 52; a correct
    # implementation's trace holds NaN/Infinity there, written as null or as strings
    from oracles.conformance.cases import Case, case_to_json

    d = tmp_path / "v"
    d.mkdir()
    case = Case("crf", np.zeros(1), np.eye(1), np.zeros((60, 1, 1)), np.zeros((60, 1)), {"lam": 1e-6})
    obj = case_to_json(case)
    obj["id"] = "overflow"
    obj["expected"] = {"precision": "binary64"}
    (d / "overflow.json").write_text(json.dumps(obj))
    P = [float(1e6**k) if k <= 51 else float("inf") for k in range(61)]
    for spelling in (None, "inf", "nan"):
        P_txt = [[[p if p != float("inf") else spelling]] for p in P]
        tr = {"schema": "ltf-trace/1", "case": "overflow", "theta": [[0.0]] * 61, "P": P_txt}
        (tmp_path / "t.json").write_text(json.dumps(tr))
        assert ltf(["conform", "check", str(tmp_path / "t.json"), "--vectors", str(d), "--format", "json"]) == 0
        row = json.loads(capsys.readouterr().out)["traces"][0]
        # a legitimate stop: the exact P_52 leaves binary64, beyond what the model can check
        assert row["status"] in ("out-of-range", "beyond-precision") and "not finite" in row["message"], row


def test_unsupported_cases_are_neither_passed_nor_failed(vectors, tmp_path, capsys):
    good = traces(vectors, tmp_path / "good", CORRECT["crf"])
    obj = json.loads(good[0].read_text())
    (tmp_path / "u.json").write_text(json.dumps({"schema": "ltf-trace/1", "case": obj["case"], "unsupported": "p>1"}))
    assert ltf(["conform", "check", str(tmp_path / "u.json"), "--vectors", str(vectors), "--format", "json"]) == 0
    assert json.loads(capsys.readouterr().out)["traces"][0]["verdict"] == "unsupported"
    # cases outside a declared profile are unsupported, whatever the trace holds
    assert ltf(["conform", "check", *map(str, good), "--vectors", str(vectors), "--n", "9", "--format", "json"]) == 0
    rows = json.loads(capsys.readouterr().out)["traces"]
    assert all(r["verdict"] == "unsupported" for r in rows)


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

"""Hostile input, interrupts and outputs: every bad file gets one clear line and nothing is lost.

Each test feeds the tools what an adversarial review fed them and asserts the behaviour and a time
limit: numbers with huge exponents, FIFOs, devices behind symlinks, directories, deep nesting,
NaN/Infinity, duplicate keys, non-ASCII digits, witnesses edited to lie, simulation witnesses asking
for more than the largest budget, a batch with a bad file in the middle, unwritable outputs, a full
disk, SIGINT/SIGTERM during a run, and the hash seed of the process.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from oracles.files import CaseFormatError, read_json
from theorems.engine import load_all, run_claims
from theorems.engine.witness import WitnessError, atomic_write, read_witness

REG = load_all()
LTF = [sys.executable, "-m", "theorems.app.cli"]
ROOT = Path(__file__).resolve().parents[1]


def ltf(*args: str, cwd: Path | None = None, timeout: float = 120, env: dict | None = None):
    e = {**os.environ, "PYTHONPATH": str(ROOT), **(env or {})}
    t0 = time.perf_counter()
    r = subprocess.run([*LTF, *args], cwd=cwd, capture_output=True, text=True, timeout=timeout, env=e)
    return r, time.perf_counter() - t0


def one_line(text: str) -> bool:
    return "Traceback" not in text and len([line for line in text.splitlines() if line.strip()]) >= 1


@pytest.fixture(scope="module")
def witness(tmp_path_factory) -> Path:
    """A real witness of a refuted claim (Lemma 6 as printed), written by a quick run."""
    wd = tmp_path_factory.mktemp("w")
    rep = run_claims(REG.select(ids=["ch2.bayes.2-22"], closure=False), budget="quick", witness_dir=wd)
    (path, *_) = rep.results[0].witnesses
    return Path(path)


def edited(witness: Path, tmp_path: Path, name: str, change) -> Path:
    raw = json.loads(witness.read_text())
    change(raw)
    p = tmp_path / name
    p.write_text(json.dumps(raw) if not isinstance(raw, str) else raw)
    return p


# ---- bounded parsing ------------------------------------------------------------------------------------
@pytest.mark.parametrize("number", ["1e100000000", "1e-100000000", "-9e99999999999"])
def test_a_number_with_a_huge_exponent_is_refused_at_once(witness, tmp_path, number):
    def change(raw):
        k = next(iter(raw["inputs"]))
        raw["inputs"][k] = number

    p = edited(witness, tmp_path, "huge.json", change)
    t0 = time.perf_counter()
    with pytest.raises(WitnessError, match="exponent"):
        read_witness(p)
    assert time.perf_counter() - t0 < 1.0
    raw_number = tmp_path / "raw.json"  # the same as a JSON number token, not a string
    raw_number.write_text('{"x": ' + number + "}")
    with pytest.raises(CaseFormatError, match="exponent"):
        read_json(raw_number)


@pytest.mark.parametrize(
    "text,why",
    [
        ('{"x": NaN}', "NaN"),
        ('{"x": Infinity}', "Infinity"),
        ('{"x": 1, "x": 2}', "duplicate"),
        ('{"x": \u0661\u0662}', "JSON"),  # Arabic-Indic digits are not JSON numbers
        ("[" * 100 + "]" * 100, "nested"),
        ("\xff\xfe", "UTF-8"),
    ],
)
def test_malformed_json_is_refused_with_the_reason(tmp_path, text, why):
    p = tmp_path / "bad.json"
    p.write_bytes(text.encode("utf-8", "surrogateescape") if why != "UTF-8" else b"\xff\xfe")
    with pytest.raises(CaseFormatError, match=why):
        read_json(p)


def test_non_ascii_digits_in_a_number_string_are_refused(witness, tmp_path):
    def change(raw):
        k = next(iter(raw["inputs"]))
        raw["inputs"][k] = "\u0661/\u0662"

    with pytest.raises(WitnessError, match="not a decimal or rational"):
        read_witness(edited(witness, tmp_path, "digits.json", change))


def test_a_fifo_a_device_and_a_directory_are_refused_without_blocking(tmp_path):
    fifo = tmp_path / "fifo.json"
    os.mkfifo(fifo)
    zero = tmp_path / "zero.json"
    zero.symlink_to("/dev/zero")
    for path, kind in ((fifo, "FIFO"), (zero, "device"), (tmp_path, "directory")):
        t0 = time.perf_counter()
        with pytest.raises(CaseFormatError, match=kind):
            read_json(path)
        assert time.perf_counter() - t0 < 1.0
    r, el = ltf("replay", str(fifo), str(zero), str(tmp_path), timeout=60)
    assert r.returncode == 2 and one_line(r.stderr) and "Traceback" not in r.stderr, r.stderr
    assert r.stderr.count("invalid witness") == 3


def test_a_batch_reports_every_file_and_goes_on_after_a_bad_one(witness, tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text("{not json")
    r, _ = ltf("replay", str(witness), str(bad), str(witness))
    assert r.returncode == 2, r.stdout + r.stderr
    assert r.stdout.count("refutation stands") == 2 and "bad.json: invalid witness" in r.stderr
    assert "Traceback" not in r.stderr


def test_a_witness_whose_stored_margin_was_edited_is_not_accepted(witness, tmp_path):
    def change(raw):
        raw["margin"] = "-123456"

    r, _ = ltf("replay", str(edited(witness, tmp_path, "margin.json", change)))
    assert r.returncode == 1 and "differs from the recomputed" in r.stdout, r.stdout + r.stderr


def test_a_witness_whose_test_was_edited_is_not_accepted(witness, tmp_path):
    def change(raw):
        raw["test"] = ">0" if raw["test"] != ">0" else ">=0"

    r, _ = ltf("replay", str(edited(witness, tmp_path, "test.json", change)))
    assert r.returncode == 1 and "test" in r.stdout, r.stdout + r.stderr


def test_a_simulation_witness_beyond_the_largest_budget_is_refused_before_any_work(tmp_path):
    sim = next(c for c in REG if c.form == "behaviour" and c.relations)
    rel = next(iter(sim.relations))
    w = {
        "schema": "ltf-witness/1",
        "claim": sim.id,
        "relation": rel,
        "inputs": {"horizon": "1000000000", "seeds": [str(i) for i in range(5)]},
        "test": ">0",
        "margin": "-1",
    }
    p = tmp_path / "sim.json"
    p.write_text(json.dumps(w))
    r, el = ltf("replay", str(p), timeout=60)
    assert r.returncode == 2 and "horizon" in r.stderr and el < 30, (r.stdout, r.stderr)


# ---- outputs --------------------------------------------------------------------------------------------
def test_an_unwritable_out_fails_before_the_run(tmp_path):
    ro = tmp_path / "ro"
    ro.mkdir()
    ro.chmod(0o500)
    try:
        if os.access(ro, os.W_OK):  # root ignores permissions: use a path under a file instead
            target = tmp_path / "a-file"
            target.write_text("x")
            out = target / "report.json"
        else:
            out = ro / "report.json"
        r, el = ltf("verify", "--budget", "quick", "--out", str(out), "--no-progress")
        assert r.returncode == 2 and "not writable" in r.stderr and el < 30, r.stderr
        r, el = ltf("verify", "--budget", "quick", "--witness-dir", str(out), "--no-progress")
        assert r.returncode == 2 and "--witness-dir" in r.stderr and el < 30, r.stderr
    finally:
        ro.chmod(0o700)


def test_a_full_disk_leaves_the_old_report_intact(tmp_path, monkeypatch):
    target = tmp_path / "report.json"
    target.write_text('{"old": true}')

    def full(fd):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(os, "fsync", full)
    with pytest.raises(OSError, match="No space"):
        atomic_write(target, "new report " * 1000)
    assert target.read_text() == '{"old": true}'
    assert [p.name for p in tmp_path.iterdir()] == ["report.json"]  # no temporary file left


# ---- interrupts -----------------------------------------------------------------------------------------
@pytest.mark.parametrize("sig,code", [(signal.SIGINT, 130), (signal.SIGTERM, 143)])
def test_an_interrupt_stops_verify_at_once_and_writes_nothing(tmp_path, sig, code):
    out = tmp_path / "report.json"
    out.write_text("previous report")
    wd = tmp_path / "witnesses"
    wd.mkdir()
    (wd / "previous.json").write_text("{}")
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    args = [*LTF, "verify", "--budget", "standard", "--jobs", "2", "--out", str(out), "--witness-dir", str(wd)]
    proc = subprocess.Popen(
        [*args, "--no-progress"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env
    )
    time.sleep(12)  # loading the claim modules, then the workers are busy
    assert proc.poll() is None, proc.communicate()
    proc.send_signal(sig)
    t0 = time.perf_counter()
    _, err = proc.communicate(timeout=30)
    assert time.perf_counter() - t0 < 5.0
    assert proc.returncode == code, err
    assert "Traceback" not in err and "interrupted" in err
    assert out.read_text() == "previous report"
    assert sorted(p.name for p in wd.iterdir()) == ["previous.json"]


# ---- determinism ----------------------------------------------------------------------------------------
def test_reports_do_not_depend_on_the_hash_seed(tmp_path):
    outs = []
    for h in ("0", "12345"):
        out = tmp_path / f"r{h}.json"
        r, _ = ltf(
            "verify",
            "--claim",
            "ch3.mrls.proof.sqrt-chain",
            "--budget",
            "quick",
            "--format",
            "json",
            "--out",
            str(out),
            "--witness-dir",
            str(tmp_path / f"w{h}"),
            "--jobs",
            "1",
            "--no-progress",
            env={"PYTHONHASHSEED": h},
        )
        assert r.returncode == 0, r.stderr
        doc = json.loads(out.read_text().replace(str(tmp_path / f"w{h}"), "WD"))
        for c in doc["claims"]:
            c.pop("elapsed")
            for e in c["evidence"]:
                e.pop("elapsed")
        outs.append(doc["claims"])
    assert outs[0] == outs[1]


# ---- conformance files ----------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def vectors(tmp_path_factory) -> Path:
    d = tmp_path_factory.mktemp("vec")
    r, _ = ltf("conform", "vectors", "--algorithm", "crf", "--out", str(d), "--count", "3", "--seed", "1", "--n", "1")
    assert r.returncode == 0, r.stderr
    return d


def _trace(vectors: Path, case: str, out: Path, P_last: str | None = None) -> Path:
    from oracles.conformance.conform import write_trace

    c = json.loads((vectors / f"{case}.json").read_text())
    n, K = len(c["inputs"]["theta0"]), len(c["expected"]["theta"])
    write_trace(out, case, [[0.0] * n] * K, [[[1.0 if i == j else 0.0 for j in range(n)] for i in range(n)]] * K)
    if P_last is not None:
        raw = json.loads(out.read_text())
        raw["P"][-1][0][0] = "P_LAST"
        out.write_text(json.dumps(raw).replace('"P_LAST"', P_last))
    return out


def test_a_trace_with_a_number_beyond_the_format_is_judged_and_the_others_too(vectors, tmp_path):
    good = _trace(vectors, "crf-0000", tmp_path / "a.json")
    big = _trace(vectors, "crf-0000", tmp_path / "b.json", P_last="1e400")
    r, _ = ltf("conform", "check", str(good), str(big), str(good), "--vectors", str(vectors))
    assert "Traceback" not in r.stderr and r.stdout.count("a.json") == 2 and "b.json" in r.stdout, r.stdout + r.stderr


def test_a_case_file_breaking_a_parameter_range_is_one_line_and_the_batch_goes_on(vectors, tmp_path):
    bad_vectors = tmp_path / "vec"
    bad_vectors.mkdir()
    for p in vectors.iterdir():
        (bad_vectors / p.name).write_text(p.read_text())
    c = json.loads((bad_vectors / "crf-0001.json").read_text())
    c["inputs"]["params"]["lam"] = "0"
    (bad_vectors / "crf-0001.json").write_text(json.dumps(c))
    t1 = _trace(bad_vectors, "crf-0001", tmp_path / "t1.json")
    t0 = _trace(bad_vectors, "crf-0000", tmp_path / "t0.json")
    r, _ = ltf("conform", "check", str(t1), str(t0), "--vectors", str(bad_vectors))
    assert r.returncode == 2 and "Traceback" not in r.stderr, r.stdout + r.stderr
    assert "forgetting factor" in r.stdout and "t0.json" in r.stdout

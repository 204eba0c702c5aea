"""Hostile input, interrupts and outputs: every bad file gets one clear line and nothing is lost.

Each test feeds the tools what an adversarial review fed them and asserts the behaviour and a time
limit: numbers with huge exponents, FIFOs, devices behind symlinks, directories, deep nesting,
NaN/Infinity, duplicate keys, non-ASCII digits, witnesses edited to lie, simulation witnesses asking
for more than the largest budget, a batch with a bad file in the middle, unwritable outputs, a full
disk, SIGINT/SIGTERM during a run, and the hash seed of the process.  The cases of issue 23 -- each
asserting one line, the exit status, a time bound and that nothing outside the output folder
changed -- are in the second half of this file and in ``tests/test_hostile_site.py``.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import time
from pathlib import Path

import pytest

from oracles.files import CaseFormatError, read_json
from oracles.outputs import write_output
from tests.hostile_tools import LTF, ROOT, assert_dev_null_intact, assert_unchanged, ltf, ltf_here, one_line, snapshot
from theorems.engine import load_all, run_claims
from theorems.engine.witness import WitnessError, read_witness

REG = load_all()


@pytest.fixture(autouse=True)
def _dev_null_survives():
    yield
    assert_dev_null_intact()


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
    assert r.returncode == 2 and "Traceback" not in r.stderr, r.stderr
    assert r.stderr.count("invalid witness") == 3 and len(r.stderr.splitlines()) == 3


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
        assert r.returncode == 2 and "--out" in one_line(r.stderr) and el < 30, r.stderr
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
        write_output(target, "new report " * 1000)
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


# =========================================================================================================
# Issue 23: every case gives one line, the right exit status, a bounded time, and changes nothing outside
# the output folder.
# =========================================================================================================
CID = "ch3.efra.update-well-formed"  # one quick claim with a witness (ill-formed as printed)


def _verify(capsys, tmp_path, *extra: str) -> tuple[int, str, str, float]:
    wd = tmp_path / "w"
    return ltf_here(
        capsys, "verify", "--claim", CID, "--budget", "quick", "--jobs", "1", "--no-progress",
        "--witness-dir", str(wd), *extra,
    )  # fmt: skip


# ---- 1. write only regular files we create --------------------------------------------------------------
@pytest.mark.skipif(os.geteuid() != 0, reason="mknod needs root")
def test_out_to_a_device_is_written_through_never_replaced(capsys, tmp_path):
    import stat

    dev = tmp_path / "null"
    os.mknod(dev, 0o666 | stat.S_IFCHR, os.makedev(1, 3))  # a /dev/null of our own
    before = snapshot(tmp_path, outputs=[tmp_path / "w"])
    code, _, err, el = _verify(capsys, tmp_path, "--out", str(dev))
    assert code == 0 and "-> " in one_line(err) and el < 60
    assert stat.S_ISCHR(os.lstat(dev).st_mode)
    assert_unchanged(before, tmp_path, outputs=[tmp_path / "w"])


def test_out_to_a_fifo_nobody_reads_is_refused_before_the_run(capsys, tmp_path):
    fifo = tmp_path / "pipe"
    os.mkfifo(fifo)
    before = snapshot(tmp_path)
    code, _, err, el = ltf_here(capsys, "verify", "--budget", "quick", "--out", str(fifo), "--witness-dir",
                                str(tmp_path / "w"), "--no-progress")  # fmt: skip
    assert code == 2 and "no process is reading" in one_line(err) and el < 10
    assert_unchanged(before, tmp_path)  # no witness folder either: refused before anything


def test_out_through_a_symlink_writes_its_target_and_keeps_the_link(capsys, tmp_path):
    target = tmp_path / "real.json"
    target.write_text("old")
    link = tmp_path / "report.json"
    link.symlink_to(target)
    before = snapshot(tmp_path, outputs=[tmp_path / "w", target])
    code, _, err, el = _verify(capsys, tmp_path, "--out", str(link), "--format", "json")
    assert code == 0 and one_line(err) and el < 60
    assert link.is_symlink() and json.loads(target.read_text())["schema"] == "ltf-report/1"
    assert_unchanged(before, tmp_path, outputs=[tmp_path / "w", target])


def test_outputs_follow_the_umask(tmp_path):
    r, el = ltf("verify", "--claim", CID, "--budget", "quick", "--jobs", "1", "--no-progress", "--out", "r.json",
                "--witness-dir", "w", cwd=tmp_path, preexec=lambda: os.umask(0o027))  # fmt: skip
    assert r.returncode == 0 and one_line(r.stderr) and el < 120
    modes = {p.name: p.stat().st_mode & 0o777 for p in [tmp_path / "r.json", *(tmp_path / "w").iterdir()]}
    assert set(modes.values()) == {0o640}, modes
    assert (tmp_path / "w").stat().st_mode & 0o777 == 0o750


def test_a_full_disk_keeps_the_previous_report_with_its_witnesses_and_manifest(tmp_path):
    """``ulimit -f``: the seed-7 run cannot write its report, so the seed-0 report, witnesses and manifest
    stay together (the run's files are all written under temporary names before any is renamed)."""
    import resource

    claim = "ch2.bayes.2-22"
    args = ["verify", "--claim", claim, "--budget", "quick", "--jobs", "1", "--no-progress", "--format", "json",
            "--out", "r.json", "--witness-dir", "w"]  # fmt: skip
    r, _ = ltf(*args, "--seed", "0", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    before = snapshot(tmp_path)
    biggest = max(p.stat().st_size for p in (tmp_path / "w").iterdir())
    assert biggest < (tmp_path / "r.json").stat().st_size  # the limit below lets witnesses through, not the report

    def limit():
        resource.setrlimit(resource.RLIMIT_FSIZE, (biggest + 1, biggest + 1))

    r, el = ltf(*args, "--seed", "7", cwd=tmp_path, preexec=limit)
    assert r.returncode == 2 and "unchanged" in one_line(r.stderr) and el < 120, r.stderr
    assert_unchanged(before, tmp_path)  # nothing changed at all, no temporary file left


# ---- 3. witnesses checked whole -------------------------------------------------------------------------
EFRA_ASYMMETRIC = {  # written by the quick run's fuzzer before the fix: P0 is not symmetric
    "schema": "ltf-witness/1",
    "claim": "ch3.efra.bounds-scalar-reading",
    "relation": "i-scalar-reading",
    "test": ">=0",
    "inputs": {
        "alpha": "1/2", "gamma": "1/3", "beta": "5/231", "delta": "1",
        "P0": [["1/4", "0", "-1"], ["0", "1/7", "0"], ["1", "0", "0"]],
        "phis": [[["0", "0", "0"]]],
    },
    "margin": "-0.7680826301262414265805373364305793775846",
}  # fmt: skip


def test_a_witness_with_an_asymmetric_matrix_does_not_stand(capsys, tmp_path):
    p = tmp_path / "efra.json"
    p.write_text(json.dumps(EFRA_ASYMMETRIC))
    before = snapshot(tmp_path)
    code, out, err, el = ltf_here(capsys, "replay", str(p))
    line = one_line(out)
    assert code == 1 and not err and "does not stand: outside hypothesis (3.8)" in line and "symmetric" in line
    assert el < 30
    assert_unchanged(before, tmp_path)


def test_min_eig_checks_symmetry_and_never_reads_a_real_part():
    import flint

    from oracles.numerics.exact import NotSymmetricError, is_psd, lam_min

    asym = flint.fmpq_mat([[1, 0, -4], [0, 1, 0], [4, 0, 1]])  # eigenvalues 1 and 1 +- 4i: real parts 1
    with pytest.raises(NotSymmetricError):
        lam_min(asym)
    with pytest.raises(NotSymmetricError):
        lam_min(flint.arb_mat(asym), exact=False)
    assert not is_psd(asym)


def test_the_quick_fuzzer_draws_and_shrinks_only_symmetric_matrices(efra_witness):
    """The strategy drew symmetric P_0; the shrinker simplified one entry at a time and the band test read
    real parts, so an asymmetric matrix stood.  Now both entries move together and the band is exact."""
    from fractions import Fraction

    from theorems.engine.witness import replay

    files = [str(efra_witness)]
    for f in files:
        P0 = [[Fraction(x) for x in row] for row in json.loads(Path(f).read_text())["inputs"]["P0"]]
        assert all(P0[i][j] == P0[j][i] for i in range(len(P0)) for j in range(len(P0)))
        assert replay(f, REG).stands


# ---- 4. batches finish ----------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def efra_witness(tmp_path_factory) -> Path:
    """A witness with scalar inputs (alpha, gamma, beta, delta) and matrices, from a quick run."""
    wd = tmp_path_factory.mktemp("efra")
    rep = run_claims(REG.select(ids=["ch3.efra.bounds-scalar-reading"], closure=False), budget="quick",
                     witness_dir=wd)  # fmt: skip
    return Path(rep.results[0].witnesses[0])


def test_a_batch_with_a_nested_list_where_a_number_belongs_reports_every_file(capsys, tmp_path, efra_witness):
    bad = edited(efra_witness, tmp_path, "bad.json", lambda raw: raw["inputs"].update(alpha=[["1/2"]]))
    good = str(efra_witness)
    before = snapshot(tmp_path)
    code, out, err, el = ltf_here(capsys, "replay", good, str(bad), good)
    assert code == 2 and "bad.json: invalid witness" in one_line(err) and el < 60
    assert out.count("refutation stands") == 2 and len(out.splitlines()) == 2
    assert_unchanged(before, tmp_path)


def _sim_claim():
    c, rel = next((c, r) for c in REG for r in c.relations.values() if r.limits is not None)
    return c.id, rel.name


@pytest.mark.parametrize(
    "change, why",
    [
        ({"seeds": ["-1"]}, "seeds[0]"),
        ({"seeds": ["1/2"]}, "seeds[0]"),
        ({"threshold": "0"}, "threshold"),
        ({"confidence": "2"}, "confidence"),
        ({"horizon": "1/2"}, "horizon"),
        ({"seeds": [["1"]]}, "seeds[0]"),
    ],
)
def test_simulation_inputs_outside_their_domain_are_refused_before_any_work(capsys, tmp_path, change, why):
    cid, rel = _sim_claim()
    w = {"schema": "ltf-witness/1", "claim": cid, "relation": rel, "test": ">0", "margin": "-1",
         "inputs": {"horizon": "200", "seeds": ["0", "1"], **change}}  # fmt: skip
    p = tmp_path / "sim.json"
    p.write_text(json.dumps(w))
    code, out, err, el = ltf_here(capsys, "replay", str(p))
    assert code == 2 and why in one_line(err) and not out and el < 10, err


def test_a_manifest_or_a_missing_file_is_an_error_never_a_silent_skip(capsys, tmp_path, witness):
    manifest = witness.parent / "manifest.json"
    for f, why in ((manifest, "manifest"), (tmp_path / "x-manifest.json", "No such file")):
        code, out, err, el = ltf_here(capsys, "replay", str(f))
        assert code == 2 and why in one_line(err) and not out and el < 10, err
    code, out, err, _ = ltf_here(capsys, "replay", str(witness), str(manifest))
    assert code == 2 and "refutation stands" in one_line(out) and "manifest" in one_line(err)


# ---- 5. bounded work ------------------------------------------------------------------------------------
@pytest.mark.parametrize(
    "args, why",
    [
        (["simulate", "example2", "--horizon", "100000000000"], "--horizon"),
        (["verify", "--jobs", "100000"], "--jobs"),
        (["replay", "--max-prec", "0", "x.json"], "--max-prec"),
        (["simulate", "example1", "--hold", "30000"], "--hold"),
    ],
)
def test_caps_are_enforced_before_any_work(capsys, tmp_path, args, why):
    before = snapshot(tmp_path)
    code, out, err, el = ltf_here(capsys, *args)
    assert code == 2 and why in one_line(err) and el < 5, err
    assert_unchanged(before, tmp_path)


def _children(pid: int) -> set[int]:
    out = set()
    for d in Path("/proc").iterdir():
        if d.name.isdigit():
            try:
                if int((d / "stat").read_text().rsplit(")", 1)[1].split()[1]) == pid:
                    out.add(int(d.name))
            except (OSError, IndexError, ValueError):
                continue
    return out


def test_sigterm_ends_a_run_with_many_workers_within_five_seconds(tmp_path):
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    cmd = [*LTF, "verify", "--chapter", "3", "--budget", "deep", "--jobs", "64", "--no-progress",
           "--out", "r.json", "--witness-dir", "w"]  # fmt: skip
    proc = subprocess.Popen(cmd, cwd=tmp_path, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            start_new_session=True)  # fmt: skip
    t0 = time.perf_counter()
    while len(_children(proc.pid)) < 2 and time.perf_counter() - t0 < 90:
        time.sleep(0.2)
    workers = _children(proc.pid)
    assert len(workers) >= 2, proc.communicate(timeout=5)
    assert len(workers) <= 1 + 64  # the pool's workers (and multiprocessing's helper, if any)
    time.sleep(1.0)
    proc.send_signal(signal.SIGTERM)
    t1 = time.perf_counter()
    _, err = proc.communicate(timeout=30)
    assert time.perf_counter() - t1 < 5.0 and proc.returncode == 143, err
    assert "interrupted" in one_line(err)
    deadline = time.perf_counter() + 5
    while time.perf_counter() < deadline:
        try:
            os.killpg(proc.pid, 0)
        except ProcessLookupError:
            break
        time.sleep(0.1)
    else:
        pytest.fail("a worker outlived the run")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["w"] and not list((tmp_path / "w").iterdir())


# ---- 7. smaller -----------------------------------------------------------------------------------------
@pytest.mark.parametrize(
    "args, why",
    [
        (["verify", "--claim", "ch3.efra.update-well-formed\n"], "--claim"),
        (["verify", "--seed", "\u0661"], "--seed"),
        (["simulate", "example1", "--horizon", "\u0661\u0660"], "--horizon"),
        (["verify", "--chapter", "\u0663"], "--chapter"),
        (["verify", "--scheduler", "tcp://127.0.0.1:9", "--jobs", "2"], "--jobs does not apply"),
        (["simulate", "ch8-example2", "--threshold", "0.1"], "--threshold does not apply"),
        (["simulate", "--list", "example1"], "--scenario does not apply"),
        (["reproduce", "--list", "--out", "x.png"], "--out does not apply"),
        (["reproduce", "3.3", "--no-verdicts", "--budget", "deep"], "--budget does not apply"),
        (["simulate", "example1", "--threshold", "0"], "--threshold"),
    ],
)
def test_bad_ids_non_ascii_digits_and_options_that_do_not_apply_are_refused(capsys, tmp_path, args, why):
    before = snapshot(tmp_path)
    code, out, err, el = ltf_here(capsys, *args)
    assert code == 2 and why in one_line(err) and el < 10, err
    assert_unchanged(before, tmp_path)


def test_a_witness_id_ending_in_a_newline_is_refused(capsys, witness, tmp_path):
    p = edited(witness, tmp_path, "nl.json", lambda raw: raw.update(claim=raw["claim"] + "\n"))
    code, out, err, el = ltf_here(capsys, "replay", str(p))
    assert code == 2 and "is not a claim id" in one_line(err) and el < 10

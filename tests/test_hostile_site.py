"""Hostile reports against ``ltf report --html`` and ``ltf reproduce --report`` (issue 23): the site
publishes only witness files of the witness folder, by name; a bad report is one line and nothing is
written; a FIFO never hangs; a symlinked ``--html`` is followed, never replaced; SIGTERM leaves no
hidden folder; the site's size and time are linear in the report's.  Every case asserts one line, the
exit status, a time bound and that nothing outside the output folder changed."""

from __future__ import annotations

import copy
import json
import os
import signal
import subprocess
import time
from pathlib import Path

import pytest

from tests.hostile_tools import LTF, ROOT, assert_unchanged, ltf_here, one_line, snapshot

FIXTURES = Path(__file__).parent / "fixtures"
REPORT = json.loads((FIXTURES / "report-ch3-quick.json").read_text())
WITNESSED = "ch3.coef.step-v"  # the fixture ships this claim's witness file in fixtures/witnesses


def _write(path: Path, doc) -> Path:
    path.write_text(json.dumps(doc) if not isinstance(doc, str) else doc)
    return path


def _site_files(site: Path) -> list[Path]:
    return [p for p in site.rglob("*") if p.is_file()]


# ---- 2. publish only what is ours ---------------------------------------------------------------------------
def test_a_report_naming_system_files_publishes_none_of_them(capsys, tmp_path):
    rep = copy.deepcopy(REPORT)
    c = next(c for c in rep["claims"] if c["id"] == WITNESSED)
    c["evidence"][0]["witness"] = "/etc/passwd"
    c["witness"]["file"] = "/proc/self/environ"
    rep["claims"][1]["evidence"][0]["witness"] = "../../../../etc/passwd"
    src = _write(tmp_path / "r.json", rep)
    (tmp_path / "witnesses").mkdir()
    before = snapshot(tmp_path, outputs=[tmp_path / "site"])
    code, out, err, el = ltf_here(capsys, "report", "--html", str(tmp_path / "site"), str(src), "--witness-dir",
                                  str(tmp_path / "witnesses"))  # fmt: skip
    assert code == 0 and "0 witness files copied" in one_line(out) and el < 120, err
    assert not (tmp_path / "site" / "witnesses").exists()
    secret = os.environ.get("PATH", "x") + "\n"
    for f in _site_files(tmp_path / "site"):
        text = f.read_text(errors="replace")
        assert "root:x:0:0" not in text and secret not in text, f
    assert_unchanged(before, tmp_path, outputs=[tmp_path / "site"])


def test_witnesses_come_from_the_witness_folder_by_name_and_only_of_their_claim(capsys, tmp_path):
    rep = copy.deepcopy(REPORT)
    c = next(c for c in rep["claims"] if c["id"] == WITNESSED)
    name = Path(c["witness"]["file"]).name
    c["witness"]["file"] = f"/somewhere/else/{name}"  # the report's folder is never opened
    wd = tmp_path / "wd"
    wd.mkdir()
    real = json.loads((FIXTURES / "witnesses" / name).read_text())
    (wd / name).write_text(json.dumps(real))
    other = next(x for x in rep["claims"] if x["witness"] and x["id"] != WITNESSED)
    forged = wd / Path(other["witness"]["file"]).name
    forged.write_text(json.dumps(real))  # a valid witness, but of another claim
    src = _write(tmp_path / "r.json", rep)
    code, out, err, _ = ltf_here(capsys, "report", "--html", str(tmp_path / "site"), str(src), "--witness-dir",
                                 str(wd))  # fmt: skip
    assert code == 0 and "1 witness files copied" in one_line(out), err
    assert sorted(p.name for p in (tmp_path / "site" / "witnesses").iterdir()) == [name]


# ---- 1. outputs: a symlinked --html, SIGTERM ----------------------------------------------------------------
def test_a_symlinked_html_is_followed_and_never_replaced(capsys, tmp_path):
    src = _write(tmp_path / "r.json", REPORT)
    real, link = tmp_path / "real", tmp_path / "link"
    assert ltf_here(capsys, "report", "--html", str(real), str(src))[0] == 0
    (real / "stale.html").write_text("from the previous site")
    link.symlink_to(real)
    code, out, err, el = ltf_here(capsys, "report", "--html", str(link), str(src))
    assert code == 0 and one_line(out) and el < 120, err
    assert link.is_symlink() and os.readlink(link) == str(real)
    assert (real / "index.html").is_file() and not (real / "stale.html").exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["link", "r.json", "real"]  # no .real.old-PID


def _big_report(n: int, path: Path, *, chapters: bool = False) -> Path:
    """``n`` claims, each using every earlier one and resting on them (ill-formed), or each in its own
    chapter: the shapes that made the site quadratic."""
    claims = []
    for i in range(n):
        earlier = [] if chapters else [f"ch3.t.c{j}" for j in range(i)]
        claims.append({
            "id": f"ch3.t.c{i}", "ref": {"chapter": 100 + i if chapters else 3, "section": "3.5",
                                         "label": f"Lemma {i}", "equations": ["(3.5)"]},
            "kind": "lemma", "form": "inequality", "statement": "the statement " * 8, "verdict": "ill-formed",
            "own_verdict": "ill-formed", "uses": earlier, "rests_on": earlier, "proof_gap": [], "evidence": [],
            "witness": None, "corrects": None,
        })  # fmt: skip
    return _write(path, {"schema": "ltf-report/1", "run": {"budget": "quick", "seed": 0, "started": "now"},
                         "claims": claims})  # fmt: skip


def test_sigterm_during_a_site_build_leaves_no_hidden_folder_and_the_old_site(tmp_path):
    src = _big_report(400, tmp_path / "r.json")
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    site = tmp_path / "site"
    subprocess.run([*LTF, "report", "--html", str(site), str(_write(tmp_path / "small.json", REPORT))], env=env,
                   check=True, capture_output=True)  # fmt: skip
    old = snapshot(site)
    proc = subprocess.Popen([*LTF, "report", "--html", str(site), str(src)], env=env, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)  # fmt: skip
    t0 = time.perf_counter()
    while not any(p.name.startswith(".site.") for p in tmp_path.iterdir()) and time.perf_counter() - t0 < 120:
        if proc.poll() is not None:
            pytest.fail(f"the build ended before it was interrupted: {proc.communicate()}")
        time.sleep(0.01)
    proc.send_signal(signal.SIGTERM)
    t1 = time.perf_counter()
    _, err = proc.communicate(timeout=30)
    assert proc.returncode == 143 and time.perf_counter() - t1 < 5 and "interrupted" in one_line(err), err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["r.json", "site", "small.json"]
    assert snapshot(site) == old


# ---- 4. batches finish; 5. bounded input ----------------------------------------------------------------------
def _bad(change) -> dict:
    rep = copy.deepcopy(REPORT)
    change(rep["claims"][2])
    return rep


def _deep(c):
    d: dict = {}
    for _ in range(200):
        d = {"x": d}
    c["evidence"][0]["details"] = d


BAD_REPORTS = {
    "no kind": (lambda c: c.pop("kind"), "kind"),
    "no statement": (lambda c: c.pop("statement"), "statement"),
    "section 3.\u00b2": (lambda c: c["ref"].update(section="3.\u00b2"), "ref.section"),
    "section of 5000 digits": (lambda c: c["ref"].update(section="3." + "9" * 5000), "ref.section"),
    "deep nesting": (_deep, "nested"),
    "evidence witness a list": (lambda c: c["evidence"][0].update(witness=["a", "b"]), "evidence[0].witness"),
    "chapter true": (lambda c: c["ref"].update(chapter=True), "ref.chapter"),
    "id ending in a newline": (lambda c: c.update(id=c["id"] + "\n"), ".id"),
    "uses a path": (lambda c: c.update(uses=["../../etc/passwd"]), "uses"),
}


@pytest.mark.parametrize("case", sorted(BAD_REPORTS))
def test_a_malformed_report_is_one_line_and_nothing_is_written(capsys, tmp_path, case):
    change, field = BAD_REPORTS[case]
    src = _write(tmp_path / "bad.json", _bad(change))
    before = snapshot(tmp_path)
    code, out, err, el = ltf_here(capsys, "report", "--html", str(tmp_path / "site"), str(src))
    line = one_line(err)
    assert code == 2 and str(src) in line and field in line and el < 30, err
    assert_unchanged(before, tmp_path)
    code, out, err, el = ltf_here(capsys, "reproduce", "3.3", "--report", str(src), "--out", str(tmp_path / "f.png"))
    assert code == 2 and field in one_line(err) and el < 30, err
    assert_unchanged(before, tmp_path)


def test_a_batch_of_reports_names_every_bad_one_and_writes_nothing(capsys, tmp_path):
    good = _write(tmp_path / "good.json", REPORT)
    bad1 = _write(tmp_path / "bad1.json", "{not json")
    bad2 = _write(tmp_path / "bad2.json", _bad(lambda c: c.pop("kind")))
    before = snapshot(tmp_path)
    code, out, err, el = ltf_here(capsys, "report", "--html", str(tmp_path / "s"), str(good), str(bad1), str(good),
                                  str(bad2))  # fmt: skip
    lines = err.strip().splitlines()
    assert code == 2 and len(lines) == 2 and "bad1.json" in lines[0] and "bad2.json" in lines[1] and el < 30
    assert_unchanged(before, tmp_path)


def test_options_of_a_run_do_not_apply_to_report_files(capsys, tmp_path):
    src = _write(tmp_path / "r.json", REPORT)
    before = snapshot(tmp_path)
    code, _, err, el = ltf_here(capsys, "report", "--html", str(tmp_path / "s"), str(src), "--budget", "deep")
    assert code == 2 and "--budget does not apply" in one_line(err) and el < 10
    assert_unchanged(before, tmp_path)


@pytest.mark.parametrize("where", ["report", "thesis"])
def test_a_fifo_as_report_or_thesis_is_refused_at_once(capsys, tmp_path, where):
    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    args = ["report", "--html", str(tmp_path / "s")]
    args += [str(fifo)] if where == "report" else [str(_write(tmp_path / "r.json", REPORT)), "--thesis", str(fifo)]
    before = snapshot(tmp_path)
    code, _, err, el = ltf_here(capsys, *args)
    assert code == 2 and "FIFO" in one_line(err) and el < 30, err
    assert_unchanged(before, tmp_path)


@pytest.mark.parametrize("shape", ["each uses all earlier", "each in its own chapter"])
def test_the_site_is_linear_in_the_report(capsys, tmp_path, shape):
    src = _big_report(150 if shape.startswith("each uses") else 300, tmp_path / "r.json",
                      chapters=shape.endswith("chapter"))  # fmt: skip
    code, out, err, el = ltf_here(capsys, "report", "--html", str(tmp_path / "s"), str(src))
    assert code == 0 and one_line(out) and el < 60, err
    size = sum(p.stat().st_size for p in _site_files(tmp_path / "s"))
    assert size < 40 * src.stat().st_size + 3_000_000, f"{size} bytes of site from {src.stat().st_size}"

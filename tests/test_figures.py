"""The thesis's figures: the registry, the claims measured on each (from the code), ``ltf reproduce``."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from theorems.app.cli import main as ltf
from theorems.app.figures import FIGURES, Figure, FigureError, claims_on, figure, register, scenario_runs
from theorems.app.site import thesis_path
from theorems.engine.claims import load_all

REPORT = Path(__file__).parent / "fixtures" / "report-ch3-quick.json"
REG = load_all()
PNG = b"\x89PNG\r\n\x1a\n"


def test_every_figure_of_the_issue_is_registered():
    assert set(FIGURES) == {"3.1", "3.2", "3.3", "3.4", "4.1", "4.2", "6.1", "7.2", "7.3", "7.4"} | {
        "8.ex2",
        "8.ex3",
        "8.ex4",
    }
    assert all(f.available for f in FIGURES.values())
    assert all(f.pending for f in FIGURES.values() if not f.available)
    assert figure("Figure 3.3") is figure("fig3.3") is FIGURES["3.3"]
    with pytest.raises(FigureError, match="known figures: 3.1"):
        figure("3.9")
    with pytest.raises(FigureError, match="twice"):
        register(FIGURES["3.1"])


@pytest.mark.skipif(not thesis_path().is_file(), reason="the thesis text is not at ../shared (set LTF_SHARED)")
def test_captions_are_as_printed():
    text = " ".join(thesis_path().read_text(encoding="utf-8").split())
    for f in FIGURES.values():
        caption = " ".join(f.caption.split())
        assert caption in text, f.name
        if f.name[0] != "8":
            assert f"Figure {f.name}: {caption}" in text, f.name


def test_variants_are_drawn_beside_a_printed_configuration_that_breaks_a_hypothesis():
    keys = {n: FIGURES[n].configurations(next(iter(FIGURES[n].scenarios))) for n in ("3.1", "3.2", "3.3", "3.4")}
    assert [k for k, _ in keys["3.1"]] == ["rls", "mrls-3.45"]  # (3.45) satisfies Theorem 3.1 with P_0 = 100 I
    assert [k for k, _ in keys["3.2"]] == ["rls", "mrls-3.46", "mrls-3.46@sigma0"]
    assert [k for k, _ in keys["3.3"]] == ["rls", "efra", "efra@nu", "mrls"]
    assert [k for k, _ in keys["3.4"]] == ["rls", "efra", "efra@nu", "mrls", "mrls@sigma0"]
    why = dict(keys["3.3"])["efra@nu"]
    assert "(3.8)" in why and "100" in why
    assert "(3.16)" in dict(keys["3.2"])["mrls-3.46@sigma0"]


def test_the_claims_measured_on_a_figure_come_from_the_code():
    on = {n: claims_on(FIGURES[n], REG) for n in FIGURES}
    assert set(on["3.3"]) == {c.id for c in REG if c.id.startswith("ch3.ex2.sim.")} | {"ch3.approx.examples-3-38"}
    assert set(on["3.4"]) == {c.id for c in REG if c.id.startswith("ch3.ex3.sim.")}
    assert "ch3.ex1.sim.similarity-3-45" in on["3.1"] and "ch3.ex1.sim.similarity-3-45" not in on["3.2"]
    assert "ch3.ex1.sim.difference-3-46-at-sigma0" in on["3.2"] and not any("3-46" in i for i in on["3.1"])

    def family(*ids):  # a claim with its labelled variants (ch4.example.vrf-4-28.criterion-5pc, ...)
        return {c.id for c in REG if any(c.id == i or c.id.startswith(i + ".") for i in ids) and not c.corrects}

    assert set(on["4.1"]) == family("ch4.example.vrf-4-28", "ch4.example.crf-noise-free")
    assert set(on["4.2"]) == family("ch4.example.vrf-4-29", "ch4.example.crf-noisy")
    # every claim whose checks run a scenario some figure draws is measured on one
    drawn = {s for f in FIGURES.values() for s in f.scenarios}
    runners = {c.id for c in REG if any(s in drawn for s, _ in scenario_runs(c))}
    assert runners == {i for n, ids in on.items() if FIGURES[n].scenarios for i in ids}
    # the chapter-8 examples (no figure printed) show every claim of their example
    assert set(on["8.ex4"]) == {c.id for c in REG if c.id.startswith("ch8.ex4.")}


def test_a_chapter_registers_its_figure_with_one_entry(tmp_path):
    """Figure 6.1 is one Figure: the scenario's printed configurations; its claims are found by themselves."""
    fig = Figure("6.1", 6, "6.6", FIGURES["6.1"].caption, {"sec6.6": ("crf", "vdf", "vrdf")})
    assert fig == FIGURES["6.1"]
    out = fig.build(tmp_path / "f.png", horizon=300)
    assert out.read_bytes().startswith(PNG)
    on = claims_on(fig, REG)
    assert on and set(on) == {c.id for c in REG if any(s == "sec6.6" for s, _ in scenario_runs(c))}
    assert all(i.startswith("ch6.example.") for i in on)


def test_reproduce_draws_figure_3_3_and_prints_its_claims_with_verdicts(tmp_path, capsys):
    out = tmp_path / "f.png"
    assert ltf(["reproduce", "3.3", "--out", str(out), "--horizon", "3000", "--report", str(REPORT)]) == 0
    assert out.read_bytes().startswith(PNG) and out.stat().st_size > 20_000
    text = capsys.readouterr().out
    assert "Figure 3.3 (section 3.9): Example 2: Sudden change of parameters." in text
    assert "labelled variant (not the thesis) efra@nu" in text and "(3.8)" in text
    saved = {c["id"]: c for c in json.loads(REPORT.read_text())["claims"]}
    listed = dict(line.split(None, 1) for line in text.split("claims measured on it")[1].splitlines()[1:] if line)
    assert list(listed) == claims_on(FIGURES["3.3"], REG)
    for cid, verdict in listed.items():  # as the saved report has them (labelled as ltf verify does)
        assert verdict.split()[0] == (saved[cid]["verdict"] if cid in saved else "not"), cid
        assert ("[variant]" in verdict) == bool(cid in saved and saved[cid]["variant"])


def test_reproduce_all_writes_every_available_figure(tmp_path, capsys):
    assert ltf(["reproduce", "--all", "--out", str(tmp_path), "--horizon", "250", "--no-verdicts"]) == 0
    written = sorted(p.name for p in tmp_path.glob("*.png"))
    assert written == sorted(f"figure-{n}.png" for n in FIGURES)


@pytest.mark.parametrize(
    "args, expect",
    [
        (["9.9"], "unknown figure '9.9'"),
        (["3.3", "--out", "f.txt"], "unsupported file type"),
        (["3.3", "--out", "no/such/dir/f.png"], "does not exist"),
        (["--all"], "--all needs --out DIR"),
        ([], "give one FIGURE or --all"),
        (["3.3", "--horizon", "0"], "--horizon"),
        (["3.3", "--report", "nope.json"], "No such file"),
    ],
)
def test_reproduce_bad_usage_gets_one_line_and_exit_2(args, expect, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert ltf(["reproduce", *args]) == 2
    err = capsys.readouterr().err.strip()
    assert expect in err and len(err.splitlines()) == 1
    assert not list(tmp_path.iterdir())

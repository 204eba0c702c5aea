"""Chapter 7's certified counterexamples: for every pair of the hierarchy the chapter separates,
n = 1 and n = 2, the generator writes a file that ``ltf excitation check`` accepts (exit 0); the
same file edited to claim more is rejected with exit 1, naming the entry; a malformed file gets
exit 2 and one line naming the file and the field."""

from __future__ import annotations

import copy
import json

import pytest

from oracles.excitation import check_document, generate, separable_pairs
from oracles.excitation.certificates import write_document
from oracles.excitation.definitions import LEVEL
from theorems.app.cli import main as ltf

PAIRS = [(n, a, b) for n in (1, 2) for a, b in separable_pairs(n)]


@pytest.fixture(scope="module")
def generated():
    cache = {}

    def get(n, a, b, seed=1):
        key = (n, a, b, seed)
        if key not in cache:
            cache[key] = generate([a], [b], n=n, seed=seed)
        return cache[key]

    return get


def roundtrip(doc):
    return json.loads(json.dumps(doc))


@pytest.mark.parametrize("n, has, lacks", PAIRS, ids=[f"n{n}-{a}-not-{b}" for n, a, b in PAIRS])
def test_every_separable_pair_is_generated_and_checked(generated, n, has, lacks):
    g = generated(n, has, lacks)
    doc = roundtrip(g.document)
    assert has in doc["has"] and lacks in doc["lacks"]
    rep = check_document(doc, "generated")
    assert rep.exit_code == 0, rep.text()
    # the file carries its consequence for RLS, checked too
    cons = doc["consequence"]
    assert cons["kind"] == ("GAS" if LEVEL[has] >= 4 else "not GAS")
    assert any(e.cls == "consequence" and e.ok for e in rep.entries)
    # (7.9)-(7.10) in exact/Arb agrees with the covariance-form reference RLS (7.7)-(7.8)
    assert cons["reference_rls_agrees"]
    if cons["kind"] == "not GAS":  # the error stays above the proved bound at every step computed
        assert cons["trajectory_above_bound"]
    else:  # lambda_min of the partial sums grows: the certificate's bound never exceeds the certified value
        rows = cons["lambda_min_growth"]["rows"]
        assert all(float(b) <= float(c) * (1 + 1e-9) for _, b, c in rows if c != "-")
        assert float(rows[-1][1]) > float(rows[0][1])


@pytest.mark.parametrize("n, has, lacks", PAIRS, ids=[f"n{n}-{a}-not-{b}" for n, a, b in PAIRS])
def test_claiming_more_is_rejected_naming_the_entry(generated, n, has, lacks):
    doc = roundtrip(generated(n, has, lacks).document)
    edited = copy.deepcopy(doc)
    edited["lacks"].remove(lacks)
    edited["has"].append(lacks)  # claim the class the sequence lacks
    rep = check_document(edited, "edited")
    assert rep.exit_code == 1
    bad = [e for e in rep.failures]
    assert [(e.side, e.cls) for e in bad] == [("has", lacks)]
    assert "refutation" in bad[0].reason


def test_the_cli_checks_generated_files_exit_0_1_2(tmp_path, capsys):
    out = tmp_path / "gpe2-not-wpe.json"
    assert (
        ltf(
            ["excitation", "generate", "--has", "GPE-2", "--lacks", "WPE", "--n", "2", "--seed", "3", "--out", str(out)]
        )
        == 0
    )
    assert ltf(["excitation", "check", str(out)]) == 0
    doc = json.loads(out.read_text())
    doc["has"].append("WPE")  # now listed in both has and lacks
    bad = write_document(tmp_path / "claims-more.json", doc)
    capsys.readouterr()
    assert ltf(["excitation", "check", str(bad)]) == 1
    assert "has   WPE    NOT established" in capsys.readouterr().out
    broken = tmp_path / "broken.json"
    broken.write_text('{"schema": "ltf-excitation/1", "sequence": {"type": "family", "n": 1, "terms": [')
    assert ltf(["excitation", "check", str(broken)]) == 2
    err = capsys.readouterr().err
    assert "broken.json" in err and "not valid JSON" in err and "Traceback" not in err


def test_the_generator_is_deterministic_and_seeded(generated):
    a = generate(["WPE"], ["PE"], n=2, seed=5)
    b = generate(["WPE"], ["PE"], n=2, seed=5)
    c = generate(["WPE"], ["PE"], n=2, seed=6)
    assert json.dumps(a.document) == json.dumps(b.document)
    assert json.dumps(a.document["sequence"]) != json.dumps(c.document["sequence"])


def test_parameters_reach_the_family_and_are_range_checked():
    g = generate(["GPE-2"], ["WPE"], n=1, seed=0, params={"decay": "2", "repeat": "2"})
    assert g.document["sequence"]["terms"][0] == {
        "kind": "smooth",
        "weight": "(k + 1)^-2",
        "repeat": 2,
        "pattern": {"vector": ["1"]},
    }  # the thesis's 1, 1, 1/4, 1/4, 1/9, ... (section 7.5)
    p = generate(["WPE"], ["PE"], params={"family": "pulses", "growth": "1", "decay": "0"})
    assert p.document["sequence"]["terms"][0]["at"] == "m*(m + 3)/2"  # 1, 0, 1, 0, 0, 1, ...
    from oracles.excitation import GenerationError

    with pytest.raises(GenerationError, match="1 < decay <= 2"):
        generate(["GPE-2"], ["WPE"], params={"decay": "3"})
    with pytest.raises(GenerationError, match="no sequence has WPE but lacks GPE-2"):
        generate(["WPE"], ["GPE-2"])
    with pytest.raises(GenerationError, match="defined for n = 1 only"):
        generate(["OP"], ["PE"], n=2)


def test_generation_errors_are_one_line_exit_2(tmp_path, capsys):
    rc = ltf(["excitation", "generate", "--has", "PE", "--lacks", "WPE", "--out", str(tmp_path / "x.json")])
    assert rc == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "PE => WPE" in err
    assert not (tmp_path / "x.json").exists()


def test_the_documented_example_runs():
    from pathlib import Path

    text = (Path(__file__).resolve().parents[1] / "docs" / "excitation.md").read_text()
    start = text.index("```python\nfrom oracles.excitation import generate")
    code = text[start + len("```python\n") : text.index("```", start + 10)]
    assert len([line for line in code.splitlines() if line.strip()]) <= 10
    exec(compile(code, "docs/excitation.md", "exec"), {"print": lambda *a, **k: None})


@pytest.mark.parametrize("n", [1, 2, 3])
@pytest.mark.parametrize("has, lacks", [([], ["GPE-1"]), (["PE"], [])], ids=["not-GPE-1", "PE"])
def test_the_ends_of_the_hierarchy_are_generated_too(n, has, lacks):
    g = generate(has, lacks, n=n, seed=7)
    assert check_document(roundtrip(g.document)).exit_code == 0
    assert g.document["consequence"]["kind"] == ("GAS" if has else "not GAS")


def test_decide_on_a_prefix_writes_verified_evidence(tmp_path, capsys):
    spec = tmp_path / "prefix.json"
    spec.write_text(json.dumps({"type": "prefix", "n": 2, "phi": [[[1, 0]], [[0, 1]], [[1, 1]], [[0, 0]]] * 8}))
    out = tmp_path / "evidence.json"
    assert ltf(["excitation", "decide", str(spec), "--out", str(out)]) == 0
    doc = json.loads(out.read_text())
    assert doc["has"] == [] and {r["class"] for r in doc["evidence"]} >= {"PE", "GPE-1", "WPE", "7.15"}
    capsys.readouterr()
    assert ltf(["excitation", "pairs", "--n", "2"]) == 0
    assert capsys.readouterr().out.count("--has") == 12

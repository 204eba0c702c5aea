"""Where the checks run does not change the report: in this process, in worker processes
(``jobs=2``) or on a Dask cluster (a ``LocalCluster`` here) -- the same verdicts, evidence and
witnesses, up to the timings."""

from __future__ import annotations

import json

import pytest

from theorems.engine import load_all, run_claims
from theorems.engine.report import to_json

REG = load_all()
#: claims of every chapter with evidence of every kind (proofs, fuzzing, given numbers, refutations
#: with witnesses, simulations) and fast enough for CI
SAMPLE = [
    c.id
    for c in REG
    if c.id
    in {
        "ch2.bayes.2-22",
        "ch2.rls.2-15",
        "ch3.mrls.proof.root-below-g",
        "ch3.mrls.proof.sqrt-chain",
        "ch3.ex1.sigma0-3-45",
        "ch3.ex1.params-3-46",
        "ch4.lemmas.lemma6",
        "ch4.crf.prop1",
    }
]


def comparable(rep, wd) -> list[dict]:
    doc = to_json(rep)
    text = json.dumps(doc["claims"]).replace(str(wd), "WD")
    claims = json.loads(text)
    for c in claims:
        c.pop("elapsed")
        for e in c["evidence"]:
            e.pop("elapsed")
    return claims


@pytest.fixture(scope="module")
def serial(tmp_path_factory):
    wd = tmp_path_factory.mktemp("serial")
    return comparable(run_claims(REG.select(ids=SAMPLE), budget="quick", witness_dir=wd), wd), wd


def _witness_files(wd):
    return {p.name: p.read_text() for p in wd.glob("*.json") if p.name != "manifest.json"}


def test_sample_covers_refutations_and_proofs(serial):
    verdicts = {c["verdict"] for c in serial[0]}
    assert {"refuted", "proved"} <= verdicts or {"refuted", "supported"} <= verdicts


def test_worker_processes_give_the_same_report(serial, tmp_path):
    rep = run_claims(REG.select(ids=SAMPLE), budget="quick", witness_dir=tmp_path, jobs=2)
    assert comparable(rep, tmp_path) == serial[0]
    assert _witness_files(tmp_path) == _witness_files(serial[1])


def test_a_dask_cluster_gives_the_same_report(serial, tmp_path):
    distributed = pytest.importorskip("distributed")
    with (
        distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster,
        distributed.Client(cluster) as client,
    ):
        rep = run_claims(REG.select(ids=SAMPLE), budget="quick", witness_dir=tmp_path, scheduler=client)
    assert comparable(rep, tmp_path) == serial[0]
    assert _witness_files(tmp_path) == _witness_files(serial[1])


def test_the_manifest_lists_the_runs_witnesses(serial):
    wd = serial[1]
    m = json.loads((wd / "manifest.json").read_text())
    assert m["schema"] == "ltf-witness-manifest/1" and m["run"]["budget"] == "quick"
    assert {w["file"] for w in m["witnesses"]} == set(_witness_files(wd))


def test_a_rerun_removes_the_stale_witnesses_of_its_claims(tmp_path):
    (cid,) = [c for c in SAMPLE if c == "ch2.bayes.2-22"]
    stale = tmp_path / f"{cid}.an-old-relation.json"
    stale.write_text(json.dumps({"claim": cid}))
    other = tmp_path / f"{cid}.corrected.something.json"  # another claim's file with the same prefix
    other.write_text(json.dumps({"claim": cid + ".corrected"}))
    run_claims(REG.select(ids=[cid], closure=False), budget="quick", witness_dir=tmp_path)
    assert not stale.exists() and other.exists()

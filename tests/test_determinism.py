"""Witnesses, manifests and reports depend on the seed and the claims only: byte-identical (timing fields
aside) whether the claims run in this process or in worker processes (``--jobs 1/2``), under another
hash seed (``PYTHONHASHSEED``), and whatever else ran in the process before them.

Chapter by chapter at the quick budget, on the claims that write witnesses (the findings of
``tests/golden/verdicts.json``; the seeded simulations are in the deep, whole-thesis version, with the
machine loaded by busy processes as well).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from tests.hostile_tools import ROOT
from theorems.engine import load_all, run_claims
from theorems.engine.report import to_json

REG = load_all()
GOLDEN = json.loads((Path(__file__).parent / "golden" / "verdicts.json").read_text())
CHAPTERS = sorted({c.ref.chapter for c in REG})
TIMING = ("elapsed", "started", "profile")


def witnessing(chapter: int | None, *, simulations: bool = False) -> list[str]:
    """The claims of ``chapter`` (every chapter: None) that write witnesses at the quick budget."""
    return [
        c.id
        for c in REG
        if (chapter is None or c.ref.chapter == chapter)
        and GOLDEN.get(c.id) in ("refuted", "ill-formed", "unjustified")
        and (simulations or c.form != "behaviour")
    ]


def _untimed(x):
    if isinstance(x, dict):
        return {k: _untimed(v) for k, v in x.items() if k not in TIMING}
    if isinstance(x, list):
        return [_untimed(v) for v in x]
    return x


def outputs(wd: Path, report: dict | None) -> tuple[dict[str, bytes], dict, dict[str, dict]]:
    """Witness files (bytes), the manifest and the report's claims by id, timing fields removed."""
    files = {p.name: p.read_bytes() for p in wd.glob("*.json") if p.name != "manifest.json"}
    manifest = _untimed(json.loads((wd / "manifest.json").read_text()))
    claims = {}
    if report is not None:
        text = json.dumps(report).replace(str(wd), "WD")
        claims = {c["id"]: _untimed(c) for c in json.loads(text)["claims"]}
    return files, manifest, claims


def run_here(ids: list[str], wd: Path, *, jobs: int, seed: int = 0) -> tuple[dict[str, bytes], dict, dict[str, dict]]:
    rep = run_claims(REG.select(ids=ids, closure=False), budget="quick", seed=seed, witness_dir=wd, jobs=jobs)
    return outputs(wd, to_json(rep))


_ELSEWHERE = """
import json, os, sys
from theorems.engine import load_all, run_claims
from theorems.engine.report import to_json
reg = load_all()
ids = json.loads(sys.argv[1])
claims = reg.select(ids=ids, closure=False) if ids else list(reg)
rep = run_claims(claims, budget="quick", seed=int(sys.argv[3]), witness_dir=os.path.abspath("w"), jobs=int(sys.argv[2]))
open("r.json", "w").write(json.dumps(to_json(rep)))
"""


def run_elsewhere(ids: list[str], cwd: Path, *, jobs: int, hash_seed: str, busy: int = 0, seed: int = 0):
    """The claims ``ids`` (every claim: empty) run in a fresh process with another hash seed (``busy``
    processes spinning beside it)."""
    env = {**os.environ, "PYTHONPATH": str(ROOT), "PYTHONHASHSEED": hash_seed}
    hogs = [subprocess.Popen([sys.executable, "-c", "while True: pass"]) for _ in range(busy)]
    try:
        r = subprocess.run([sys.executable, "-c", _ELSEWHERE, json.dumps(ids), str(jobs), str(seed)], cwd=cwd, env=env,
                           capture_output=True, text=True, timeout=3600)  # fmt: skip
    finally:
        for h in hogs:
            h.kill()
            h.wait()
    assert r.returncode == 0, r.stderr
    return outputs(cwd / "w", json.loads((cwd / "r.json").read_text()))


#: what a claim's own run decides (its headline verdict also depends on which of its uses ran beside it)
OWN = ("own_verdict", "evidence", "errors", "witness")


@pytest.fixture(scope="module")
def serial(tmp_path_factory) -> dict[int, tuple]:
    """Each chapter's witnessing claims alone, in this process, one after the other."""
    return {ch: run_here(witnessing(ch), tmp_path_factory.mktemp(f"serial{ch}"), jobs=1) for ch in CHAPTERS}


@pytest.fixture(scope="module")
def elsewhere(tmp_path_factory) -> tuple:
    """Every chapter's witnessing claims together, in a fresh process with hash seed 4242 and two workers."""
    return run_elsewhere(witnessing(None), tmp_path_factory.mktemp("elsewhere"), jobs=2, hash_seed="4242")


@pytest.mark.parametrize("chapter", CHAPTERS)
def test_a_chapters_witnesses_do_not_depend_on_jobs_hash_seed_or_what_ran_before(serial, elsewhere, chapter):
    files, manifest, claims = serial[chapter]
    assert files, f"chapter {chapter} writes witnesses at the quick budget"
    other_files, _, other_claims = elsewhere
    assert {k: other_files.get(k) for k in files} == files, "witness files differ"
    for cid, c in claims.items():
        assert {k: other_claims[cid].get(k) for k in OWN} == {k: c.get(k) for k in OWN}, cid
    assert manifest["witnesses"] == [e for e in elsewhere_manifest(elsewhere) if e["claim"] in claims]


def elsewhere_manifest(run: tuple) -> list[dict]:
    return run[1]["witnesses"]


def test_lemma_6_witnesses_of_seed_7_do_not_depend_on_cpu_load(tmp_path):
    """Issue 23 saw the Lemma 6 witnesses of ``--seed 7`` differ with and without CPU load: here in this
    process against a fresh one with two busy processes beside it, two workers and another hash seed."""
    ids = ["ch4.lemmas.lemma6", "ch4.lemmas.lemma6.corrected", "ch4.lemmas.lemma6-bounds"]
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    files, manifest, claims = run_here(ids, tmp_path / "a", jobs=1, seed=7)
    assert files
    loaded = run_elsewhere(ids, tmp_path / "b", jobs=2, hash_seed="77", busy=2, seed=7)
    assert loaded[0] == files and loaded[1] == manifest
    assert {k: {x: v.get(x) for x in OWN} for k, v in loaded[2].items()} == {
        k: {x: v.get(x) for x in OWN} for k, v in claims.items()
    }


@pytest.mark.deep
def test_the_whole_thesis_is_the_same_with_jobs_hash_seeds_and_cpu_load(tmp_path):
    """Every claim, simulations included: one worker and hash seed 0 against two workers, hash seed 987
    and two busy processes loading the machine."""
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    a = run_elsewhere([], tmp_path / "a", jobs=1, hash_seed="0")
    b = run_elsewhere([], tmp_path / "b", jobs=2, hash_seed="987", busy=2)
    assert a == b

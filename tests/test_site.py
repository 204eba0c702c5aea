"""The reviewer's site (``ltf report --html``), checked as files: no browser.

The site is built once from a saved report (``tests/fixtures/report-ch3-quick.json``: ``ltf verify
--chapter 3 --budget quick --format json``, with one of its witness files), not from a fresh run.
"""

from __future__ import annotations

import copy
import json
import os
import re
import xml.etree.ElementTree as ET
from html.parser import HTMLParser
from pathlib import Path
from urllib.parse import unquote, urlsplit

import pytest

from theorems.app.cli import main as ltf
from theorems.app.site import MARKER, ThesisText, build_site, load_report, thesis_path
from theorems.app.site.graph import NODE_H, NODE_W, chapter_graph
from theorems.engine.evidence import VERDICTS

FIXTURES = Path(__file__).parent / "fixtures"
REPORT = FIXTURES / "report-ch3-quick.json"
SVG = "{http://www.w3.org/2000/svg}"
HAS_THESIS = thesis_path().is_file()


class _Page(HTMLParser):
    """Links (href/src/action), ids and text of one HTML page."""

    def __init__(self) -> None:
        super().__init__(convert_charrefs=True)
        self.links: list[tuple[str, str, str]] = []
        self.ids: set[str] = set()
        self.text: list[str] = []

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        for k, v in attrs:
            if k == "id" and v:
                self.ids.add(v)
            if k in ("href", "src", "action", "xlink:href") and v is not None:
                self.links.append((tag, k, v))

    def handle_data(self, data: str) -> None:
        self.text.append(data)


def parse(path: Path) -> _Page:
    p = _Page()
    p.feed(path.read_text(encoding="utf-8"))
    return p


@pytest.fixture(scope="module")
def report() -> dict:
    return load_report(REPORT)


@pytest.fixture(scope="module")
def site(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("site") / "site"
    here = os.getcwd()
    os.chdir(FIXTURES)  # the report names its witnesses relative to where ltf verify ran
    try:
        assert ltf(["report", "--html", str(out), str(REPORT)]) == 0
    finally:
        os.chdir(here)
    return out


def html_files(site: Path) -> list[Path]:
    return sorted(site.rglob("*.html"))


# ---- every claim has a page; links resolve; nothing is fetched from outside ------------------------------
def test_every_claim_has_a_page(site, report):
    pages = {p.stem for p in (site / "claims").glob("*.html")}
    assert pages == {c["id"] for c in report["claims"]}
    for name in ("index.html", "search.html", "figures.html", "chapter-3.html", "graph-3.html"):
        assert (site / name).is_file()
    assert (site / MARKER).is_file()


def test_every_internal_link_resolves(site):
    bad = []
    ids = {p: parse(p).ids for p in html_files(site)}
    for page in [*html_files(site), *site.glob("graphs/*.svg")]:
        links = parse(page).links if page.suffix == ".html" else _svg_links(page)
        for _tag, attr, url in links:
            parts = urlsplit(url)
            if parts.scheme or parts.netloc:
                bad.append(f"{page.relative_to(site)}: external {attr}={url}")
                continue
            target = page if not parts.path else (page.parent / unquote(parts.path)).resolve()
            if not target.is_file():
                bad.append(f"{page.relative_to(site)}: {attr}={url} -> missing {target}")
                continue
            if parts.fragment and target.suffix == ".html" and parts.fragment not in ids[target]:
                bad.append(f"{page.relative_to(site)}: {attr}={url} -> no id {parts.fragment!r}")
    assert not bad, "\n".join(bad[:20])


def _svg_links(path: Path) -> list[tuple[str, str, str]]:
    root = ET.parse(path).getroot()
    return [("a", "href", a.get("href")) for a in root.iter(f"{SVG}a")]


def test_no_external_url_anywhere(site):
    """No page, style sheet, script or graph asks for anything outside the site's folder."""
    scheme = re.compile(r"""(?:src|href|action)\s*=\s*["']?\s*(?:[a-z][a-z0-9+.-]*:|//)""", re.I)
    for f in site.rglob("*"):
        if f.suffix not in (".html", ".css", ".js", ".svg"):
            continue
        text = f.read_text(encoding="utf-8")
        assert not scheme.search(text), f"{f}: {scheme.search(text).group(0)}"
        assert "url(" not in text.replace("url(#arrow-", ""), f"{f}: a CSS url()"
        assert "@import" not in text, f
        if f.suffix == ".js":
            for word in ("fetch(", "XMLHttpRequest", "http:", "https:", "import("):
                assert word not in text, f"{f}: {word}"


def test_witness_files_are_copied_with_their_replay_command(site, report):
    cid = "ch3.coef.step-v"
    page = (site / "claims" / f"{cid}.html").read_text(encoding="utf-8")
    w = next(c["witness"] for c in report["claims"] if c["id"] == cid)
    assert f"ltf replay {w['file']}" in page
    copy_ = site / "witnesses" / Path(w["file"]).name
    assert copy_.is_file() and json.loads(copy_.read_text())["claim"] == cid
    # a witness the fixture does not ship is named, with its command, and said to be missing
    other = next(c for c in report["claims"] if c["witness"] and c["id"] != cid)
    text = (site / "claims" / f"{other['id']}.html").read_text(encoding="utf-8")
    assert f"ltf replay {other['witness']['file']}" in text and "was not found when the site was built" in text


# ---- graphs -----------------------------------------------------------------------------------------------
def test_the_graph_is_valid_svg_with_every_claim_of_the_chapter(site, report):
    root = ET.parse(site / "graphs" / "chapter-3.svg").getroot()
    assert root.tag == f"{SVG}svg"
    drawn = {a.get("data-id") for a in root.iter(f"{SVG}a")}
    assert {c["id"] for c in report["claims"] if c["ref"]["chapter"] == 3} <= drawn
    edges = list(root.iter(f"{SVG}path"))
    uses = sum(len(c["uses"]) for c in report["claims"] if c["ref"]["chapter"] == 3)
    fixes = sum(1 for c in report["claims"] if c["ref"]["chapter"] == 3 and c["corrects"])
    assert sum(1 for e in edges if "edge" in (e.get("class") or "")) == uses + fixes
    # the page embeds the same graph inline, as parseable SVG
    html = (site / "graph-3.html").read_text(encoding="utf-8")
    inline = html[html.index("<svg") : html.index("</svg>") + len("</svg>")]
    assert ET.fromstring(inline).tag == f"{SVG}svg"


def test_node_colours_follow_the_blueprint_convention(report):
    """Border = own verdict, fill = headline verdict (a claim whose uses weaken it shows both)."""
    from theorems.app.site.graph import COLORS

    claims = {c["id"]: c for c in report["claims"]}
    g = chapter_graph(3, claims, href=lambda i: i)
    root = ET.fromstring(g.svg)
    two = [c for c in claims.values() if c["ref"]["chapter"] == 3 and c["verdict"] != c["own_verdict"]]
    assert two, "the fixture has claims whose headline differs from their own verdict"
    for c in two:
        node = next(a for a in root.iter(f"{SVG}a") if a.get("data-id") == c["id"])
        shape = next(x for x in node if x.tag in (f"{SVG}rect", f"{SVG}polygon"))
        assert shape.get("stroke") == COLORS[c["own_verdict"]][0]
        assert shape.get("fill") == COLORS[c["verdict"]][1]


def _synthetic(n: int) -> dict[str, dict]:
    """A chapter of ``n`` claims: layered proof steps, results resting on them, corrected forms."""
    import random

    rng = random.Random(7)
    out = {}
    for i in range(n):
        uses = sorted({f"ch9.t.c{j}" for j in rng.sample(range(i), min(i, rng.randint(0, 3)))}) if i else []
        v = VERDICTS[i % 6]
        out[f"ch9.t.c{i}"] = {
            "id": f"ch9.t.c{i}",
            "ref": {"chapter": 9, "section": "9.1", "label": f"Lemma {i}", "equations": []},
            "kind": ("theorem", "proof step", "example")[i % 3],
            "verdict": v,
            "own_verdict": v,
            "uses": uses,
            "corrects": f"ch9.t.c{i - 1}" if i % 17 == 0 and i else None,
            "variant": "",
            "proof_gap": [],
        }
    return out


def test_a_graph_of_150_claims_is_laid_out_without_overlaps():
    claims = _synthetic(150)
    g = chapter_graph(9, claims, href=lambda i: i)
    root = ET.fromstring(g.svg)
    assert len(g.nodes) == 150 and g.layout == "igraph Sugiyama"
    boxes = list(g.boxes.values())
    for i, (x, y) in enumerate(boxes):
        assert 0 <= x and x + NODE_W <= g.width and 0 <= y and y + NODE_H <= g.height
        for x2, y2 in boxes[i + 1 :]:
            assert abs(x - x2) >= NODE_W or abs(y - y2) >= NODE_H, "two nodes overlap"
    assert int(root.get("width")) == g.width and root.get("viewBox") == f"0 0 {g.width} {g.height}"


# ---- search, overview, claim pages ----------------------------------------------------------------------
def test_the_search_index_lists_every_claim(site, report):
    text = (site / "assets" / "search-index.js").read_text(encoding="utf-8")
    items = json.loads(text.removeprefix("window.LTF_INDEX = ").rstrip().removesuffix(";"))
    assert [x["id"] for x in items] == [c["id"] for c in report["claims"]]
    by = {x["id"]: x for x in items}
    c = next(c for c in report["claims"] if c["ref"]["equations"])
    assert by[c["id"]]["equations"] == " ".join(c["ref"]["equations"])
    assert all((site / x["url"]).is_file() for x in items)
    for x in items:  # the page without JavaScript lists them too
        assert x["verdict"] in VERDICTS
    static = parse(site / "search.html")
    assert {u for _, _, u in static.links if u.startswith("claims/")} == {x["url"] for x in items}


def test_the_overview_counts_the_report(site, report):
    html = (site / "index.html").read_text(encoding="utf-8")
    row = re.search(r"<tr><th>all</th>(.*?)</tr>", html).group(1)
    nums = [int(x) for x in re.findall(r'<td class="num">(\d+)</td>', row)]
    thesis = report["summary"]["verdicts"]
    assert nums[0] == sum(thesis.values())
    assert nums[1 : 1 + len(VERDICTS)] == [thesis[v] for v in VERDICTS]
    assert nums[1 + len(VERDICTS)] == sum(report["summary"]["findings"].values())
    assert nums[2 + len(VERDICTS)] == report["summary"]["proof_gaps"]


def test_the_chapter_page_puts_findings_first_then_unjustified_steps_and_proof_gaps(site, report):
    html = (site / "chapter-3.html").read_text(encoding="utf-8")
    marks = ["Findings: refuted or ill-formed", "Unjustified steps", "Proof gaps", "Labelled variants", "All claims"]
    at = [html.index(m) for m in marks]
    assert at == sorted(at)
    linked = set(re.findall(r'href="claims/([^"]+)\.html"', html[at[0] : at[1]]))
    expected = {c["id"] for c in report["claims"] if c["finding"] and c["verdict"] != "unjustified"}
    assert linked == expected and expected
    gaps = set(re.findall(r'href="claims/([^"]+)\.html"', html[at[2] : at[3]]))
    assert gaps == {c["id"] for c in report["claims"] if c["proof_gap"] and not c["variant"]}


def test_a_claim_page_shows_everything_a_reviewer_needs(site, report):
    claims = {c["id"]: c for c in report["claims"]}
    fixed = {o["corrects"]: i for i, o in claims.items() if o["corrects"]}
    cid = next(i for i, c in claims.items() if i in fixed and c["reading"] and c["hypotheses"] and c["witness"])
    c = claims[cid]
    page = parse(site / "claims" / f"{cid}.html")
    text = " ".join(" ".join(page.text).split())
    assert " ".join(c["statement"].split()) in text
    assert " ".join(c["reading"].split())[:80] in text
    for h in c["hypotheses"]:
        assert " ".join(h["text"].split()) in text
    for e in c["evidence"]:
        for t in e["trusts"]:
            assert " ".join(t.split()) in text
    links = {u for _, _, u in page.links}
    assert f"../claims/{fixed[cid]}.html" in links  # its corrected form, and back
    assert f"../claims/{cid}.html" in {u for _, _, u in parse(site / "claims" / f"{fixed[cid]}.html").links}
    assert f"ltf replay {c['witness']['file']}" in text
    assert f"../graph-3.html#n-{cid}" in links
    assert "Verdicts of the runs" in text
    on_figure = parse(site / "claims" / "ch3.ex2.sim.quick-convergence.html")
    assert "../figures.html#figure-3.3" in {u for _, _, u in on_figure.links}
    # uses and used by, both ways
    user = next(o for o in claims.values() if o["uses"])
    used = user["uses"][0]
    assert f"../claims/{used}.html" in {u for _, _, u in parse(site / "claims" / f"{user['id']}.html").links}
    if used in claims:
        assert f"../claims/{user['id']}.html" in {u for _, _, u in parse(site / "claims" / f"{used}.html").links}


def test_the_figures_page_links_each_figure_to_the_claims_measured_on_it(site):
    page = parse(site / "figures.html")
    assert {
        "figure-3.1",
        "figure-3.2",
        "figure-3.3",
        "figure-3.4",
        "figure-4.1",
        "figure-4.2",
        "figure-6.1",
    } <= page.ids
    html = (site / "figures.html").read_text(encoding="utf-8")
    part = html[html.index('id="figure-3.3"') : html.index('id="figure-3.4"')]
    assert "claims/ch3.ex2.sim.quick-convergence.html" in part and "efra@nu" in part
    assert "ltf reproduce 3.3" in part
    part = html[html.index('id="figure-7.2"') : html.index('id="figure-7.3"')]
    assert "ltf reproduce 7.2" in part and "ch7.gpe." in part
    part = html[html.index('id="figure-6.1"') : html.index('id="figure-7.2"')]
    assert "ch6.example.sim.crf-diverges" in part and "(not in this report)" in part  # a chapter-3 report


@pytest.mark.skipif(not HAS_THESIS, reason="the thesis text is not at ../shared (set LTF_SHARED)")
def test_claim_pages_show_the_thesis_passage_with_its_line_range(site, report):
    thesis = ThesisText.from_file(thesis_path())
    c = next(c for c in report["claims"] if "(3.15)" in c["ref"]["equations"] and c["ref"]["section"] == "3.5")
    html = (site / "claims" / f"{c['id']}.html").read_text(encoding="utf-8")
    line = thesis.equations["3.15"]
    assert f'<td class="ln">{line}</td>' in html
    assert re.search(r"Thesis text lines (\d+)-(\d+)", html)
    lo, hi = map(int, re.search(r"Thesis text lines (\d+)-(\d+)", html).groups())
    assert lo <= line <= hi
    located = sum("The passage was not located" not in p.read_text() for p in (site / "claims").glob("*.html"))
    assert located == len(report["claims"])


def test_without_the_thesis_text_every_page_says_so(tmp_path, report):
    out = tmp_path / "s"
    build_site([report], out, names=["r.json"], thesis=None, thesis_note="The thesis text was not found at X.")
    page = (out / "claims" / f"{report['claims'][0]['id']}.html").read_text(encoding="utf-8")
    assert "The thesis text was not found at X." in page


# ---- several reports, bad input, the target folder --------------------------------------------------------
def test_several_reports_show_the_verdict_of_each_budget_run(tmp_path, report):
    other = copy.deepcopy(report)
    other["run"]["budget"] = "standard"  # the same run relabelled: what the page shows of a second report
    cid = report["claims"][0]["id"]
    other["claims"] = [c for c in other["claims"] if c["id"] != report["claims"][1]["id"]]
    out = tmp_path / "s"
    build_site([report, other], out, names=["quick.json", "standard.json"], thesis=None)
    html = (out / "claims" / f"{cid}.html").read_text(encoding="utf-8")
    runs = html[html.index("Verdicts of the runs") :]
    assert "quick.json" in runs and "standard.json" in runs and "<td>standard</td>" in runs
    missing = (out / "claims" / f"{report['claims'][1]['id']}.html").read_text(encoding="utf-8")
    assert "not in this report" in missing[missing.index("Verdicts of the runs") :]
    assert (out / "reports" / "report-2.json").is_file()


@pytest.mark.parametrize(
    "content, expect",
    [
        ("{not json", "not valid JSON"),
        ('{"schema": "ltf-report/2"}', "schema"),
        ("[1, 2]", "a JSON object"),
        (None, "claims[0].id"),
        ("verdict", "verdict"),
    ],
)
def test_a_bad_report_gets_one_clear_line(tmp_path, capsys, report, content, expect):
    f = tmp_path / "bad.json"
    if content is None:
        bad = copy.deepcopy(report)
        bad["claims"][0]["id"] = "../../etc/passwd"  # ids become file names
        content = json.dumps(bad)
    elif content == "verdict":
        bad = copy.deepcopy(report)
        bad["claims"][3]["verdict"] = "true"
        content = json.dumps(bad)
    f.write_text(content)
    assert ltf(["report", "--html", str(tmp_path / "out"), str(f)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and str(f) in err and expect in err and "Traceback" not in err
    assert not (tmp_path / "out").exists()


def test_the_site_replaces_a_previous_site_but_never_a_users_folder(tmp_path, capsys, report):
    out = tmp_path / "site"
    build_site([report], out, thesis=None)
    (out / "stale.html").write_text("old")
    build_site([report], out, thesis=None)
    assert not (out / "stale.html").exists() and (out / "index.html").is_file()
    mine = tmp_path / "mine"
    mine.mkdir()
    (mine / "notes.txt").write_text("keep")
    assert ltf(["report", "--html", str(mine), str(REPORT)]) == 2
    assert "neither empty nor a site" in capsys.readouterr().err
    assert (mine / "notes.txt").read_text() == "keep" and not (mine / "index.html").exists()
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".")], "no temporary folder is left behind"


# ---- without a report; with the figures drawn ----------------------------------------------------------------
def test_without_a_report_ltf_verify_runs_first(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    cid = "ch3.efra.update-well-formed"
    assert ltf(["report", "--html", "s", "--claim", cid, "--budget", "quick"]) == 0
    data = json.loads((tmp_path / "s" / "reports" / "report-1.json").read_text())
    assert data["schema"] == "ltf-report/1" and data["run"]["budget"] == "quick"
    assert cid in {c["id"] for c in data["claims"]}
    page = (tmp_path / "s" / "claims" / f"{cid}.html").read_text(encoding="utf-8")
    assert "ill-formed" in page and "ltf verify --budget quick --claim " + cid in page
    w = next(c["witness"]["file"] for c in data["claims"] if c["id"] == cid)
    assert (tmp_path / w).is_file() and f"ltf replay {w}" in page  # the witness, written by the run, copied
    assert (tmp_path / "s" / "witnesses" / Path(w).name).is_file()
    assert "claim pages" in capsys.readouterr().out


def test_drawn_figures_are_embedded_in_the_figures_page(tmp_path, report):
    from theorems.app.cmd_report import figure_entries
    from theorems.engine.claims import load_all

    entries = figure_entries(load_all(), draw_into=tmp_path, horizon=200, only=["3.3", "7.4"])
    assert [e.name for e in entries if e.image] == ["3.3", "7.4"]
    build_site([report], tmp_path / "s", thesis=None, figures=entries)
    page = parse(tmp_path / "s" / "figures.html")
    assert [u for tag, _, u in page.links if tag == "img"] == ["figures/figure-3.3.png", "figures/figure-7.4.png"]
    assert (tmp_path / "s" / "figures" / "figure-3.3.png").read_bytes().startswith(b"\x89PNG")
    html = (tmp_path / "s" / "figures.html").read_text()
    assert "horizon shortened to 200 samples" in html and "ltf reproduce 3.1 --out figure-3.1.png" in html


def test_the_graph_does_not_depend_on_the_random_state(report):
    """igraph draws from Python's random module; the layout of a chapter must not (results depend on the
    report alone)."""
    import random

    claims = {c["id"]: c for c in report["claims"]}
    state = random.getstate()
    try:
        svgs = set()
        for seed in range(6):
            random.seed(seed)
            svgs.add(chapter_graph(3, claims, href=lambda i: i).svg)
    finally:
        random.setstate(state)
    assert len(svgs) == 1

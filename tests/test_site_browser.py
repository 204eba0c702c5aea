"""The reviewer's site in a real browser: headless Chromium from the system's packages.

Opens every page of the site built from the saved report (``tests/fixtures/report-ch3-quick.json``)
from ``file://`` and checks that it loads without console errors, exceptions or failed loads,
that it requests nothing outside the site's folder, that every link resolves, that the graph
renders (nodes drawn with a size) and that search and graph find work.  The browser is driven
through the Chrome DevTools Protocol over ``--remote-debugging-pipe`` (``tests/cdp.py``, standard
library only).  It skips, saying why, where no Chromium is installed (Debian: ``apt-get install
chromium``; ``$LTF_BROWSER`` names another binary).
"""

from __future__ import annotations

import os
from pathlib import Path
from urllib.parse import unquote, urlsplit

import pytest
from cdp import Browser, CDPError, find_browser

from theorems.app.site import build_site, load_report

BROWSER = find_browser()
pytestmark = pytest.mark.skipif(
    BROWSER is None,
    reason="no Chromium on this machine (apt-get install chromium, or set LTF_BROWSER): the site's browser test "
    "needs a browser from the system's packages, since a bundled-browser download cannot be fetched here",
)

FIXTURES = Path(__file__).parent / "fixtures"
REPORT = load_report(FIXTURES / "report-ch3-quick.json")
IDS = [c["id"] for c in REPORT["claims"]]


@pytest.fixture(scope="module")
def site(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("browser") / "site"
    here = os.getcwd()
    os.chdir(FIXTURES)
    try:
        build_site([REPORT], out, names=["report-ch3-quick.json"])
    finally:
        os.chdir(here)
    return out


@pytest.fixture(scope="module")
def browser():
    try:
        b = Browser(BROWSER, timeout=30)
    except (CDPError, OSError) as exc:  # pragma: no cover - a browser that cannot start here
        pytest.skip(f"{BROWSER} did not start headless: {exc}")
    yield b
    b.close()


def _open(b: Browser, url: str) -> tuple[list[str], list[str]]:
    mark = len(b.events)
    b.goto(url)
    b.eval("new Promise(r => setTimeout(r, 0))")  # let DOMContentLoaded handlers run
    return b.problems(mark), b.requests(mark)


def _local(url: str, root: Path) -> Path:
    parts = urlsplit(url)
    assert parts.scheme == "file", url
    p = Path(unquote(parts.path))
    assert root in p.parents or p == root, f"{url} leaves the site's folder"
    return p


def test_the_browser_reports_console_errors(browser, site):
    """The check below would see an error: a console.error and a missing file are reported."""
    mark = len(browser.events)
    browser.goto((site / "index.html").as_uri())
    browser.eval("console.error('probe')")
    browser.eval(
        "(() => { const s = document.createElement('img'); s.src = 'missing.png'; document.body.append(s); })()"
    )
    browser.eval("new Promise(r => setTimeout(r, 300))")
    found = browser.problems(mark)
    assert any("probe" in p for p in found) and any("missing.png" in p or "ERR_FILE" in p for p in found), found


def test_every_page_loads_offline_without_errors_and_its_links_resolve(browser, site):
    pages = sorted(site.rglob("*.html"))
    assert len(pages) > 90
    bad: list[str] = []
    for page in pages:
        problems, requests = _open(browser, page.as_uri())
        bad += [f"{page.name}: {p}" for p in problems]
        for url in requests:
            if not url.startswith("file://"):
                bad.append(f"{page.name}: requested {url}")
            else:
                _local(url, site)
        links = "Array.from(document.querySelectorAll('a[href]'))"  # HTML and SVG links alike
        for href in browser.eval(f"{links}.map(a => new URL(a.getAttribute('href'), document.baseURI).href)"):
            target = _local(href.split("#")[0].split("?")[0], site)
            if not target.is_file():
                bad.append(f"{page.name}: link {href} -> missing")
            frag = urlsplit(href).fragment
            if frag and target == page:
                if not browser.eval(f"document.getElementById({frag!r}) !== null"):
                    bad.append(f"{page.name}: link {href} -> no element {frag!r}")
    assert not bad, "\n".join(bad[:20])


def test_the_graph_renders_and_responds(browser, site):
    problems, _ = _open(browser, (site / "graph-3.html").as_uri())
    assert not problems
    size = browser.eval(
        "(() => { const s = document.querySelector('svg.graph'); const b = s.getBBox();"
        " const n = s.querySelectorAll('a.node'); const r = n[0].getBoundingClientRect();"
        " return [b.width, b.height, n.length, r.width, r.height,"
        " s.querySelectorAll('path.edge').length]; })()"
    )
    width, height, nodes, nw, nh, edges = size
    assert width > 1000 and height > 300 and nodes >= len(IDS) and nw > 100 and nh > 10 and edges > 50
    # zoom changes the drawn size; find highlights matching nodes
    browser.eval("document.getElementById('zoom-out').click()")
    assert browser.eval("document.querySelector('svg.graph').getBoundingClientRect().width") < width
    browser.eval(
        "(() => { const f = document.getElementById('graph-find'); f.value = 'ex2.sim';"
        " f.dispatchEvent(new Event('input')); })()"
    )
    hits = browser.eval("document.querySelectorAll('svg.graph a.node.hit').length")
    assert hits >= 5 and "found" in browser.eval("document.getElementById('graph-found').textContent")
    # a node links to its claim's page, and a claim's page to its node
    href = browser.eval("document.querySelector('svg.graph a.node').getAttribute('href')")
    assert (site / href).is_file()
    cid = "ch3.ex2.sim.quick-convergence"
    _open(browser, (site / "index.html").as_uri())
    problems, _ = _open(browser, (site / "graph-3.html").as_uri() + f"#n-{cid}")
    assert not problems
    assert browser.eval(f"document.getElementById('n-{cid}').classList.contains('hit')")


def test_search_filters_by_id_label_equation_and_verdict(browser, site):
    problems, _ = _open(browser, (site / "search.html").as_uri() + "?q=3.15")
    assert not problems
    rows = browser.eval("document.querySelectorAll('#search-results tr').length")
    assert 0 < rows < len(IDS)
    assert browser.eval("document.getElementById('search-count').textContent").endswith(f"of {len(IDS)} claims")
    set_query = (
        "(q, v) => { const b = document.getElementById('search-box'); b.value = q;"
        " document.getElementById('search-verdict').value = v;"
        " b.dispatchEvent(new Event('input')); return document.querySelectorAll('#search-results tr').length; }"
    )
    assert browser.eval(f"({set_query})('', '')") == len(IDS)
    refuted = browser.eval(f"({set_query})('', 'refuted')")
    assert refuted == sum(c["verdict"] == "refuted" for c in REPORT["claims"]) and refuted > 0
    assert browser.eval(f"({set_query})('ch3.ex2.sim.', '')") == sum(i.startswith("ch3.ex2.sim.") for i in IDS)
    assert browser.eval(f"({set_query})('Theorem 3.1 (MRLS)', 'finding')") > 0
    assert browser.eval(f"({set_query})('', 'variant')") == sum(bool(c["variant"]) for c in REPORT["claims"])

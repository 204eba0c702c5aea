"""The site's style sheet and script, written as local files (``assets/site.css``, ``assets/site.js``).

Plain CSS and plain JavaScript, no framework and no request: the script reads the search index
from ``assets/search-index.js`` (a ``<script>`` file, since browsers refuse ``fetch`` of a local
file), filters the search table, and gives the graph pages zoom, find and hover highlighting.
"""

from __future__ import annotations

from theorems.app.site.graph import COLORS

__all__ = ["css", "JS"]


def css() -> str:
    """The style sheet, with one class per verdict (``v-<verdict>``: fill colour, ``b-<verdict>``: border)."""
    rules = [_CSS]
    for v, (strong, light) in COLORS.items():
        rules.append(f".v-{v}{{background:{light};border-color:{strong};color:#1f2328}}")
        rules.append(f".b-{v}{{border-color:{strong}}}")
        rules.append(f"span.key.v-{v}{{background:{light};border:2px solid {strong}}}")
    return "\n".join(rules) + "\n"


_CSS = """
*{box-sizing:border-box}
body{font-family:-apple-system,"Segoe UI",Helvetica,Arial,sans-serif;margin:0;color:#1f2328;background:#fff;
line-height:1.45}
header{background:#24292f;color:#fff;padding:.5em 1.2em}
header a{color:#fff;margin-right:1.1em;text-decoration:none}
header a:hover{text-decoration:underline}
header .brand{font-weight:600;margin-right:1.6em}
main{padding:1em 1.4em;max-width:1400px}
main.wide{max-width:none}
footer{color:#57606a;font-size:.85em;padding:1em 1.4em;border-top:1px solid #d0d7de;margin-top:2em}
h1{font-size:1.5em;margin:.4em 0}
h1.mono{font-size:1.35em;word-break:break-all}
h2{font-size:1.2em;margin-top:1.6em;border-bottom:1px solid #d8dee4;padding-bottom:.2em}
h3{font-size:1.05em;margin-top:1.2em}
a{color:#0969da}
code,pre,.mono{font-family:ui-monospace,SFMono-Regular,Menlo,Consolas,monospace;font-size:.9em}
pre{background:#f6f8fa;padding:.6em .8em;overflow-x:auto;border-radius:6px;white-space:pre-wrap;word-break:break-word}
table{border-collapse:collapse;margin:.5em 0}
th,td{border:1px solid #d0d7de;padding:.25em .5em;text-align:left;vertical-align:top}
th{background:#f6f8fa}
td.num,th.num{text-align:right}
.badge{display:inline-block;border:2px solid #8c959f;border-radius:1em;padding:0 .55em;font-size:.85em;
white-space:nowrap}
.tag{display:inline-block;background:#eaeef2;border-radius:1em;padding:0 .5em;font-size:.8em;margin-left:.3em}
.tag.finding{background:#ffd0d0}
.tag.gap{background:#fff1c2}
.tag.variant{background:#ddf4ff}
.muted{color:#57606a}
.statement{border-left:4px solid #0969da;background:#f6f8fa;padding:.5em .8em;margin:.5em 0}
.excerpt{border:1px solid #d0d7de;border-radius:6px;margin:.5em 0}
.excerpt .why{background:#f6f8fa;padding:.2em .6em;font-size:.85em;color:#57606a;border-bottom:1px solid #d0d7de}
.excerpt table{margin:0;border:none;width:100%}
.excerpt td{border:none;padding:.05em .5em;font-family:ui-monospace,Menlo,Consolas,monospace;font-size:.82em;
white-space:pre-wrap;word-break:break-word}
.excerpt td.ln{color:#8c959f;text-align:right;width:4.5em;user-select:none}
.evidence{border:1px solid #d0d7de;border-radius:6px;padding:.5em .8em;margin:.6em 0}
.evidence .head{font-weight:600}
.evidence dl{margin:.3em 0}
dl.kv{display:grid;grid-template-columns:max-content 1fr;gap:.1em .8em}
dl.kv dt{color:#57606a}
dl.kv dd{margin:0;word-break:break-word}
ul.links{padding-left:1.2em}
.note{background:#fff8c5;border:1px solid #d4a72c;border-radius:6px;padding:.4em .7em}
.controls{margin:.5em 0;display:flex;gap:.5em;flex-wrap:wrap;align-items:center}
.controls input[type=search]{min-width:22em;padding:.25em .4em}
.graph-wrap{overflow:auto;border:1px solid #d0d7de;border-radius:6px;max-height:80vh;background:#fff}
svg.graph a:hover text{text-decoration:underline}
svg.graph .edge{opacity:.55}
svg.graph .edge.hot{opacity:1;stroke-width:2.4}
svg.graph .node.dim{opacity:.35}
svg.graph .node.hit>rect,svg.graph .node.hit>polygon{stroke:#fb8500;stroke-width:4}
.legend{display:flex;flex-wrap:wrap;gap:.4em 1.2em;font-size:.85em;margin:.5em 0}
.legend span.key{display:inline-block;width:1.6em;height:1em;vertical-align:middle;border-radius:3px;margin-right:.3em}
figure.repro img{max-width:100%;border:1px solid #d0d7de}
#search-results td:first-child{white-space:nowrap}
"""

JS = r"""
(function () {
  "use strict";
  function byId(id) { return document.getElementById(id); }

  // ---- search page ----------------------------------------------------------------------------
  function setupSearch() {
    var box = byId("search-box"), out = byId("search-results"), count = byId("search-count");
    if (!box || !out || !window.LTF_INDEX) { return; }
    var verdict = byId("search-verdict"), chapter = byId("search-chapter");
    var params = new URLSearchParams(window.location.search);
    if (params.get("q")) { box.value = params.get("q"); }
    if (params.get("verdict") && verdict) { verdict.value = params.get("verdict"); }
    if (params.get("chapter") && chapter) { chapter.value = params.get("chapter"); }
    function cell(tr, text, cls) {
      var td = document.createElement("td");
      if (cls) { td.className = cls; }
      td.textContent = text;
      tr.appendChild(td);
      return td;
    }
    function matches(c, terms, v, ch) {
      if (ch && String(c.chapter) !== ch) { return false; }
      if (v === "finding" && !c.finding) { return false; }
      if (v === "gap" && !c.gap) { return false; }
      if (v === "variant" && !c.variant) { return false; }
      if (v && ["finding", "gap", "variant"].indexOf(v) < 0 && c.verdict !== v) { return false; }
      var hay = (c.id + " " + c.label + " " + c.section + " " + c.equations + " " + c.kind + " " + c.verdict + " " +
        c.statement).toLowerCase();
      for (var i = 0; i < terms.length; i++) { if (hay.indexOf(terms[i]) < 0) { return false; } }
      return true;
    }
    function render() {
      var terms = box.value.toLowerCase().split(/\s+/).filter(function (t) { return t.length > 0; });
      var v = verdict ? verdict.value : "", ch = chapter ? chapter.value : "";
      while (out.firstChild) { out.removeChild(out.firstChild); }
      var n = 0;
      window.LTF_INDEX.forEach(function (c) {
        if (!matches(c, terms, v, ch)) { return; }
        n += 1;
        var tr = document.createElement("tr");
        var td = cell(tr, "");
        var a = document.createElement("a");
        a.href = c.url;
        a.textContent = c.id;
        td.appendChild(a);
        cell(tr, c.label + " (" + c.section + ")");
        cell(tr, c.equations);
        cell(tr, c.kind);
        var vt = cell(tr, "");
        var b = document.createElement("span");
        b.className = "badge v-" + c.verdict;
        b.textContent = c.verdict + (c.rests ? " (rests on " + c.rests + ")" :
          (c.own !== c.verdict ? " (own: " + c.own + ")" : ""));
        vt.appendChild(b);
        function tag(cls, text) {
          var t = document.createElement("span");
          t.className = "tag " + cls;
          t.textContent = text;
          vt.appendChild(t);
        }
        if (c.finding) { tag("finding", "finding"); }
        if (c.gap) { tag("gap", "proof gap"); }
        if (c.variant) { tag("variant", "labelled variant"); }
        out.appendChild(tr);
      });
      if (count) { count.textContent = n + " of " + window.LTF_INDEX.length + " claims"; }
    }
    box.addEventListener("input", render);
    if (verdict) { verdict.addEventListener("change", render); }
    if (chapter) { chapter.addEventListener("change", render); }
    render();
  }

  // ---- graph pages --------------------------------------------------------------------------
  function setupGraph() {
    var svg = document.querySelector("svg.graph");
    if (!svg) { return; }
    var w0 = parseFloat(svg.getAttribute("width")), h0 = parseFloat(svg.getAttribute("height")), scale = 1;
    function zoom(f) {
      scale = f === 0 ? 1 : Math.max(0.15, Math.min(4, scale * f));
      svg.setAttribute("width", String(w0 * scale));
      svg.setAttribute("height", String(h0 * scale));
    }
    var zin = byId("zoom-in"), zout = byId("zoom-out"), zfit = byId("zoom-reset");
    if (zin) { zin.addEventListener("click", function () { zoom(1.25); }); }
    if (zout) { zout.addEventListener("click", function () { zoom(0.8); }); }
    if (zfit) { zfit.addEventListener("click", function () { zoom(0); }); }
    var edges = Array.prototype.slice.call(svg.querySelectorAll("path.edge"));
    var nodes = Array.prototype.slice.call(svg.querySelectorAll("a.node"));
    nodes.forEach(function (n) {
      var id = n.getAttribute("data-id");
      n.addEventListener("mouseenter", function () {
        edges.forEach(function (e) {
          if (e.getAttribute("data-from") === id || e.getAttribute("data-to") === id) { e.classList.add("hot"); }
        });
      });
      n.addEventListener("mouseleave", function () { edges.forEach(function (e) { e.classList.remove("hot"); }); });
    });
    if (window.location.hash.length > 1) {  // graph-N.html#n-<id>: the claim a page links from
      var target = byId(decodeURIComponent(window.location.hash.slice(1)));
      if (target && target.classList) {
        target.classList.add("hit");
        if (target.scrollIntoView) { target.scrollIntoView({block: "center", inline: "center"}); }
      }
    }
    var find = byId("graph-find"), found = byId("graph-found");
    if (find) {
      find.addEventListener("input", function () {
        var q = find.value.toLowerCase().trim(), first = null, n = 0;
        nodes.forEach(function (node) {
          var hit = q.length > 0 && node.getAttribute("data-id").toLowerCase().indexOf(q) >= 0;
          node.classList.toggle("hit", hit);
          node.classList.toggle("dim", q.length > 0 && !hit);
          if (hit) { n += 1; if (!first) { first = node; } }
        });
        if (found) { found.textContent = q ? n + " found" : ""; }
        if (first && first.scrollIntoView) { first.scrollIntoView({block: "center", inline: "center"}); }
      });
    }
  }

  document.addEventListener("DOMContentLoaded", function () { setupSearch(); setupGraph(); });
})();
"""

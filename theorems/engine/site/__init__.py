"""The reviewer's site: a static, self-contained HTML view of ``ltf verify`` reports.

``ltf report --html DIR [REPORT.json ...]`` (:mod:`theorems.engine.cmd_report`) writes it: an
overview per chapter, a page per claim with the thesis passage it comes from, the dependency graph of
each chapter as SVG, the figures and a search page.  It works offline from the file system: every
style sheet, script and image is a local file, and no page makes a network request.

Modules: :mod:`~theorems.engine.site.model` (reading and checking reports, the claims' links),
:mod:`~theorems.engine.site.thesis` (locating a claim's passage in the thesis text),
:mod:`~theorems.engine.site.graph` (the dependency graph, laid out by igraph),
:mod:`~theorems.engine.site.pages` (the HTML), :mod:`~theorems.engine.site.assets` (CSS and
JavaScript) and :mod:`~theorems.engine.site.build` (writing the folder).
"""

from theorems.engine.site.build import MARKER, BuildResult, SiteError, build_site
from theorems.engine.site.model import ReportError, load_report
from theorems.engine.site.pages import FigureEntry
from theorems.engine.site.thesis import ThesisText, thesis_path

__all__ = [
    "build_site",
    "BuildResult",
    "SiteError",
    "MARKER",
    "ReportError",
    "load_report",
    "FigureEntry",
    "ThesisText",
    "thesis_path",
]

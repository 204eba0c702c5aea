"""The reviewer's site: a static, self-contained HTML view of ``ltf verify`` reports.

``ltf report --html DIR [REPORT.json ...]`` (:mod:`theorems.app.cmd_report`) writes it: an
overview per chapter, a page per claim with the thesis passage it comes from, the dependency graph of
each chapter as SVG, the figures and a search page.  It works offline from the file system: every
style sheet, script and image is a local file, and no page makes a network request.

Modules: :mod:`~theorems.app.site.model` (reading and checking reports, the claims' links),
:mod:`~theorems.app.site.thesis` (locating a claim's passage in the thesis text),
:mod:`~theorems.app.site.graph` (the dependency graph, laid out by igraph),
:mod:`~theorems.app.site.pages` (the HTML), :mod:`~theorems.app.site.assets` (CSS and
JavaScript) and :mod:`~theorems.app.site.build` (writing the folder).
"""

from theorems.app.site.build import MARKER, BuildResult, SiteError, build_site
from theorems.app.site.model import ReportError, load_report
from theorems.app.site.pages import FigureEntry
from theorems.app.site.thesis import ThesisText, thesis_path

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

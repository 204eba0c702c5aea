"""The claims of *Learning to Forget*, their checks, the verdict engine and its reports.

Start at :mod:`theorems.engine.claims` (declaring claims, the registry), :mod:`theorems.engine.evidence`
(evidence and the verdict rules), :mod:`theorems.engine.run` (running checks under a budget) and
:mod:`theorems.engine.sources` (helpers for writing checks).  The claims themselves live in
:mod:`theorems.thesis`, one module per thesis topic.
"""

__version__ = "0.1.0"

__all__ = ["__version__"]

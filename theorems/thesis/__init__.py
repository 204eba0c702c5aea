"""The thesis's claims, one folder per chapter and one module (or package) per topic.

Claim ``ch<N>.<topic>.<name>`` is declared in ``ch<N>/<topic>.py`` or in the package
``ch<N>/<topic>/`` (a test checks it).  :func:`theorems.engine.load_all` imports every module under
the chapter folders, so a new topic is one new module and no list to edit.  What the claim modules
share -- the evidence sources and check helpers, the exact data of the recursions, the chapters'
symbols and strategies -- is in :mod:`theorems.thesis.common`.
"""

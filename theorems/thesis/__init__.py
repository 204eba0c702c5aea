"""The thesis's claims, one module per topic (every module here is loaded by
:func:`theorems.engine.claims.load_all`; add a chapter by adding a module, no list to edit)."""

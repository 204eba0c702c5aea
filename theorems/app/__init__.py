"""The application: the ``ltf`` command line and its commands, the reviewer's site, the figures and
the scenario simulations.  It uses the verdict core (:mod:`theorems.engine`) and never the reverse.
"""

"""The linkages, one package each; :mod:`fourbar.registry` names them and loads one on first use.

A package's ``MODEL`` is its :class:`fourbar.model.LinkageModel`: what the rest of the
library asks of a linkage (docs/architecture.md: adding a linkage).
"""

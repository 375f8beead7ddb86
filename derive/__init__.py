"""Symbolic derivation of planar linkages' dynamics and generation of their kernels.

``python -m derive`` rebuilds the paper's Section 2 with SymPy (Kane's equations with
undetermined multipliers on the cut linkage) for every linkage of
:mod:`derive.linkages` and writes generated/ from the templates.
"""


class DeriveError(RuntimeError):
    """A derivation step met a linkage or produced a statement the kernels could not use."""

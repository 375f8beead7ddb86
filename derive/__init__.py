"""Symbolic derivation of the four-bar's dynamics and generation of its kernels.

``python -m derive`` rebuilds the paper's Section 2 with SymPy (Kane's equations with
undetermined multipliers on the cut linkage) and writes generated/ from the templates.
"""

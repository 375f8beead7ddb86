"""The exceptions and warnings every layer raises, in a module that imports nothing, so
that the command line can catch them without loading numpy or the kernels."""

from __future__ import annotations

__all__ = ["UsageError", "InputWarning", "InfeasibleDesign"]


class UsageError(ValueError):
    """Bad user input: the CLI prints the message on one line and exits non-zero."""


class InputWarning(UserWarning):
    """Input that is accepted but looks wrong (e.g. lengths in millimetres); the CLI
    prints it as one line ``fourbar: warning: ...`` on stderr."""


class InfeasibleDesign(ValueError):
    """A design that is not physical or cannot be assembled over the revolution."""

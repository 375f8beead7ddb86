"""Why a balancing problem cannot be solved: one exception per reason, each with a one-line message."""

__all__ = ["BalancingError", "UnassemblableLengths", "NoFeasibleMassDistribution", "SolverFailure"]


class BalancingError(ValueError):
    """The convex balancing problem cannot be solved; the message is one line for the user."""


class UnassemblableLengths(BalancingError):
    """The link lengths cannot be assembled over the whole revolution."""


class NoFeasibleMassDistribution(BalancingError):
    """No mass distribution inside the bounds meets the constraints."""


class SolverFailure(BalancingError):
    """The conic solver failed or ran out of time."""

"""Why a balancing problem cannot be solved: one exception per reason, each with a one-line message."""

__all__ = ["BalancingError", "UnassemblableLengths", "NoFeasibleMassDistribution", "SolverFailure", "EmptyRegion"]


class BalancingError(ValueError):
    """The convex balancing problem cannot be solved; the message is one line for the user."""


class UnassemblableLengths(BalancingError):
    """The link lengths cannot be assembled over the whole revolution."""


class NoFeasibleMassDistribution(BalancingError):
    """No mass distribution inside the bounds meets the constraints."""


class SolverFailure(BalancingError):
    """The conic solver failed or ran out of time."""


class EmptyRegion(SolverFailure):
    """A region with no counterweight in it: a box of the counterweights' branch and bound
    outside the mass cap or the reach (the solver's certificate of infeasibility)."""

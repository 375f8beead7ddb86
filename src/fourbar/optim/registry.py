"""The algorithms known by name to ``minimize``, ``fourbar optimize`` and ``fourbar study``.

>>> from fourbar.optim import ALGORITHMS
>>> sorted(ALGORITHMS)
['cs', 'fa', 'hcsfa', 'nsga2']
"""

from __future__ import annotations

from typing import Any

from .cuckoo import CuckooSearch
from .firefly import FireflyAlgorithm
from .hybrid import HybridCSFA
from .nsga2 import NSGA2
from .problem import Algorithm

__all__ = ["ALGORITHMS", "register", "get_algorithm", "label"]

#: Algorithm classes by registry name; ``ALGORITHMS[name](**params)`` builds one.
ALGORITHMS: dict[str, type[Algorithm]] = {}


def register(cls: type[Algorithm], name: str | None = None) -> type[Algorithm]:
    """Make an :class:`Algorithm` subclass known by ``name`` (default ``cls.name``).

    Usable as a class decorator. Returns ``cls``.
    """
    if not (isinstance(cls, type) and issubclass(cls, Algorithm)):
        raise TypeError("register() takes a subclass of fourbar.optim.Algorithm")
    key = cls.name if name is None else name
    if not (isinstance(key, str) and key and key.isidentifier() and key == key.lower()):
        raise ValueError(f"an algorithm's name must be a lower-case identifier, got {key!r}")
    ALGORITHMS[key] = cls
    return cls


for _cls in (FireflyAlgorithm, CuckooSearch, HybridCSFA, NSGA2):
    register(_cls)


def get_algorithm(algorithm: str | Algorithm, **params: Any) -> Algorithm:
    """Return an algorithm object from a registry name or pass an object through.

    Parameters
    ----------
    algorithm : str or Algorithm
        A name of :data:`ALGORITHMS` or an instance.
    **params
        Constructor parameters (only with a name).

    Returns
    -------
    Algorithm
    """
    if isinstance(algorithm, Algorithm):
        if params:
            raise TypeError("parameters can only be given with an algorithm name")
        return algorithm
    try:
        cls = ALGORITHMS[algorithm]
    except (KeyError, TypeError):
        raise ValueError(f"unknown algorithm {algorithm!r}; known: {', '.join(ALGORITHMS)}") from None
    return cls(**params)


def label(name: str) -> str:
    """Display name of a registered algorithm ("H-CS-FA" for "hcsfa"); the name itself if unknown."""
    cls = ALGORITHMS.get(name)
    return cls.label if cls is not None else name

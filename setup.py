"""Package discovery: every package under src/ (a new linkage's included) and the top-level
generated/ as fourbar.generated (pyproject.toml's [tool.setuptools.package-dir] maps it;
its `packages` key cannot find a package outside src/ by itself)."""

from setuptools import find_packages, setup

setup(packages=[*find_packages("src"), "fourbar.generated"])

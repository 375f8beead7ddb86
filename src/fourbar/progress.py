"""A progress bar on stderr (tqdm) for long work: generations of a run, runs of a study.

Silent when asked (``quiet``) or when stderr is not a terminal, so logs and pipes
stay clean.
"""

from __future__ import annotations

import sys

__all__ = ["ProgressBar"]


class ProgressBar:
    """tqdm bar of ``total`` steps (``None``: set later with :meth:`set_total`)."""

    def __init__(
        self, desc: str, unit: str, total: int | None = None, initial: int = 0, quiet: bool = False, leave: bool = True
    ):
        self.bar = None
        if not quiet and sys.stderr.isatty():
            from tqdm import tqdm

            self.bar = tqdm(total=total, initial=initial, desc=desc, unit=unit, leave=leave, dynamic_ncols=True)

    @property
    def total(self):
        return None if self.bar is None else self.bar.total

    def set_total(self, total: int) -> None:
        if self.bar is not None:
            self.bar.total = total
            self.bar.refresh()

    def update(self, steps: int = 1, text: str | None = None) -> None:
        if self.bar is not None:
            if steps:
                self.bar.update(steps)
            if text:
                self.bar.set_postfix_str(text, refresh=False)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()

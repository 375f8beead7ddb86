"""Which run a result is: the fields that identify it, and the policy for a folder that holds one.

A finished run with the same :data:`IDENTITY` values (and the same archive cap) need not
run again (:func:`existing_run`); a folder holding another run is refused unless forced.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

from .. import registry
from ..grid import G
from ..io import UsageError
from ..mechanism import Mechanism
from ..optim import label
from .cases import case_text
from .results import RunResult, load_result
from .run_files import RUN_FILES

__all__ = [
    "IDENTITY",
    "IDENTITY_DEFAULTS",
    "same_run",
    "existing_run",
    "linkage_field",
    "parts_field",
    "g_field",
    "bounds_box",
]

#: The fields of a result that say which run it is: a finished run with the same
#: values (and the same archive cap) need not run again.
IDENTITY = (
    "case",
    "objective_names",
    "algorithm",
    "balanced",
    "seed",
    "mechanism",
    "bounds",
    "bounds_box",
    "rpm",
    "min_transmission_angle",
    "termination",
    "original_design",
    "start_design",
    "linkage",
    "parts",
    "g",
    "norm",
)
#: Identity fields a result may lack, and what their absence means.
IDENTITY_DEFAULTS = {"balanced": False, "linkage": registry.DEFAULT, "parts": [], "g": G, "norm": "paper"}


def linkage_field(mech: Mechanism) -> dict:
    """``{"linkage": name}`` for a linkage other than the four-bar; empty for the four-bar
    (whose results and studies predate the field and read the same without it)."""
    return {} if mech.linkage == registry.DEFAULT else {"linkage": mech.linkage}


def parts_field(mech: Mechanism) -> dict:
    """``{"parts": [...]}`` for a mechanism with fixed parts (:mod:`fourbar.fixed_parts`);
    empty without (results without the field have none)."""
    return {"parts": [p.to_dict() for p in mech.parts]} if mech.parts else {}


def g_field(mech: Mechanism) -> dict:
    """``{"g": g}`` (m/s^2) for gravity other than 9.81; empty at 9.81 (results without the
    field ran at 9.81)."""
    return {"g": float(mech.g)} if mech.g != G else {}


def bounds_box(mech: Mechanism) -> dict:
    """The mechanism's bounds as {name: [low, high]}."""
    return {n: [float(lo), float(hi)] for n, (lo, hi) in zip(mech.model.design_variables, mech.bounds)}


def same_run(result: Mapping[str, Any], want: dict, archive_cap: int | None = None) -> bool:
    """Is ``result`` a finished run with the :data:`IDENTITY` fields of ``want``?

    ``want`` holds those fields (more are ignored); with ``archive_cap`` the
    result's archive must also have been kept with that cap.
    """
    if not isinstance(result, dict) or result.get("interrupted") or not ("archive" in result or "arrays" in result):
        return False
    if archive_cap is not None and (result.get("archive_info") or {}).get("cap") != archive_cap:
        return False
    return all(result.get(k, IDENTITY_DEFAULTS.get(k)) == want[k] for k in IDENTITY if k in want)


def existing_run(out, want: dict, archive_cap: int, force: bool = False) -> RunResult | None:
    """The overwrite policy of a run's folder ``out``; returns the finished result to reuse, or None.

    * no result.json there: None (run);
    * a finished run with the identity ``want`` (:func:`same_run`, same archive cap):
      that result (resume: nothing to run);
    * the same run, interrupted, or a result.json that cannot be read: None (run it
      again over it: nothing of value is lost);
    * another run: :class:`UsageError` naming it, unless ``force`` (then its files,
      :data:`RUN_FILES`, are removed and None is returned).
    """
    path = Path(out) / "result.json"
    if not path.is_file():
        return None
    try:
        old = load_result(path)
    except (OSError, ValueError, KeyError):
        return None
    if not isinstance(old, dict):
        return None
    if same_run(old, want, archive_cap):
        return old
    if old.get("interrupted") and same_run({**old, "interrupted": False}, want, archive_cap):
        return None
    if not force:
        raise UsageError(
            f"{out} holds another run ({case_text(old.get('case'), old.get('objective_names'))}, "
            f"{label(str(old.get('algorithm')))}, "
            f"seed {old.get('seed')}, {old.get('mechanism')} at {old.get('rpm')} rpm, bounds "
            f"{old.get('bounds')}, termination {old.get('termination')}); give another --out, "
            "or --force to replace it"
        )
    for name in RUN_FILES:
        (Path(out) / name).unlink(missing_ok=True)
    return None

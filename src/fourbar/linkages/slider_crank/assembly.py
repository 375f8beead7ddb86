"""Where the slider-crank is over a revolution, exactly: the kinematic facts a run reports
(the four-bar's are :func:`fourbar.linkages.fourbar.assembly.kinematic_facts`).

Closed forms of the geometry (L1, L2, e) alone, no time grid (docs/slider_crank.md):
the rod reaches the guide at every crank angle iff L2 > L1 + |e|; the dead centres
are where O1, A and B are collinear, B at sqrt((L2 +- L1)^2 - e^2) along the guide;
sin theta2 = (e - L1 sin theta1) / L2, largest in size at sin theta1 = -+1.
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["kinematic_facts", "facts_line"]


def kinematic_facts(x) -> dict:
    """The slider-crank's kinematics of design ``x`` (12,): a small dict (JSON-ready).

    Keys: ``reaches`` (bool: L2 > L1 + |e|); ``stroke_m`` (the slider's travel),
    ``slider_min_m``, ``slider_max_m`` (x_B at the retracted and extended dead
    centres); ``rod_angle_max_deg`` (max |theta2|); ``crank_at_extended_deg``,
    ``crank_at_retracted_deg`` (theta1 at the dead centres, in (-180, 180]); and
    ``time_ratio`` (the longer crank turn between the dead centres over the shorter;
    1 for e = 0). All but ``reaches`` are None when the rod cannot reach the guide.
    """
    L1, L2, e = (float(v) for v in np.asarray(x, dtype=np.float64)[:3])
    ok = bool(L1 > 0 and L2 > L1 + abs(e))
    facts = {
        "reaches": ok,
        **dict.fromkeys(
            (
                "stroke_m",
                "slider_min_m",
                "slider_max_m",
                "rod_angle_max_deg",
                "crank_at_extended_deg",
                "crank_at_retracted_deg",
                "time_ratio",
            )
        ),
    }
    if not ok:
        return facts
    far, near = math.sqrt((L2 + L1) ** 2 - e * e), math.sqrt((L2 - L1) ** 2 - e * e)
    extended = math.asin(e / (L2 + L1))  # crank along O1B
    retracted = math.asin(e / (L2 - L1)) + math.pi  # crank opposite O1B
    forward = retracted - extended  # ccw turn from extended to retracted
    facts.update(
        stroke_m=far - near,
        slider_min_m=near,
        slider_max_m=far,
        rod_angle_max_deg=math.degrees(math.asin((L1 + abs(e)) / L2)),
        crank_at_extended_deg=math.degrees(extended),
        crank_at_retracted_deg=math.degrees(math.atan2(math.sin(retracted), math.cos(retracted))),
        time_ratio=max(forward, 2 * math.pi - forward) / min(forward, 2 * math.pi - forward),
    )
    return facts


def facts_line(facts: dict) -> str:
    """:func:`kinematic_facts` in one line, for printed outputs."""
    if not facts["reaches"]:
        return "the rod cannot reach the guide at every crank angle"
    return (
        f"stroke {facts['stroke_m']:.6g} m (x_B {facts['slider_min_m']:.6g}..{facts['slider_max_m']:.6g} m), "
        f"rod angle within +-{facts['rod_angle_max_deg']:.2f} deg, time ratio {facts['time_ratio']:.3f}"
    )

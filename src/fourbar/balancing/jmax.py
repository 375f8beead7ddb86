"""The reverse-convex bound J <= J_max of the mass distribution (:mod:`fourbar.balancing.mass_distribution`).

The relaxation drops it; when its solution breaks it on some link, :func:`enforce_jmax`
returns the solution repaired (the excess inertia lowered) when that costs nothing, else
the better end of convex-concave iterations from two repaired starts (I lowered; the mass
centre moved outwards at fixed I). ``conic`` is the cached cone program
(:class:`fourbar.balancing.cone_program.Conic`: its ``box``, ``offsets``, ``turning``,
``release``, ``tangent`` and ``solve``); links that only translate have no J and are skipped.
"""

from __future__ import annotations

import math

#: Largest number of convex-concave iterations for the J_max constraint.
CCP_MAX_ITERATIONS = 30
_CCP_TOL = 1e-9
_J_TOL = 1e-9  # relative violation of J <= J_max accepted before the CCP starts


def _j_excess(phi, conic, p):
    """J_p - J_max,p of turning link p, kg m^2 (positive: the reverse-convex bound is violated)."""
    k = conic.offsets[p]
    m, u, v, inertia = phi[k : k + 4]
    return inertia - (u * u + v * v) / m - conic.box.J_hi[p]


def _lower_inertia(phi, conic, p):
    """Lower I_p until J_p = J_max,p, keeping m, d, alpha: a point that satisfies J_max."""
    k = conic.offsets[p]
    m, u, v = phi[k : k + 3]
    phi[k + 3] = conic.box.J_hi[p] + (u * u + v * v) / m


def _raise_distance(phi, conic, p):
    """Move C_p outwards (along alpha, or +x if d = 0) until J_p = J_max,p, keeping m and I.

    Reachable with d <= d_max because the relaxation keeps the cut I <= J_max + d_max^2 m.
    """
    k = conic.offsets[p]
    m, u, v, inertia = phi[k : k + 4]
    d = math.sqrt(max(inertia - conic.box.J_hi[p], 0.0) / m)
    angle = math.atan2(v, u) if u or v else 0.0
    phi[k + 1 : k + 3] = m * d * math.cos(angle), m * d * math.sin(angle)


def _violated(phi, conic):
    return {p for p in conic.turning if _j_excess(phi, conic, p) > _J_TOL * conic.box.J_hi[p]}


def _ccp(conic, phi, move, time_limit):
    """Convex-concave iterations from ``phi`` (J_max violated), repairing links with ``move``.

    Every iterate satisfies J <= J_max on the links linearised so far (the tangent plane
    lies below the convex (u^2 + v^2)/m); links that become violated are repaired by
    ``move`` and join. Returns (phi, value, duals, solves).
    """
    active, solves, previous = set(), 0, math.inf
    phi, value, duals = phi.copy(), math.inf, None
    while solves < CCP_MAX_ITERATIONS:
        new = _violated(phi, conic) - active
        if not new and previous - value < _CCP_TOL:
            break
        for p in new:
            move(phi, conic, p)
        active |= new
        previous = value if not new else math.inf
        for p in active:
            conic.tangent(p, phi)
        phi, value, duals = conic.solve(time_limit)
        solves += 1
    for p in _violated(phi, conic):  # stopped by the iteration limit: repair, stay feasible
        move(phi, conic, p)
    return phi, value, duals, solves


def enforce_jmax(conic, phi, value, duals, time_limit, score):
    """J <= J_max on every link, by convex-concave iterations from two repaired starts.

    ``score(phi)`` is the scalar objective (inf when a cap is broken). Returns (phi,
    value, duals, iterations): the relaxation's solution when it is feasible, or when
    lowering the excess inertia costs nothing (e.g. I1, which no reaction depends on
    at constant crank speed).
    """
    violated = _violated(phi, conic)
    if not violated:
        return phi, value, duals, 0
    repaired = phi.copy()
    for p in violated:
        _lower_inertia(repaired, conic, p)
    if score(repaired) <= value + _CCP_TOL:
        return repaired, value, duals, 0
    best, iterations = None, 0
    for move in (_lower_inertia, _raise_distance):
        conic.release()
        run = _ccp(conic, phi, move, time_limit)
        iterations += run[3]
        if best is None or run[1] < best[1]:
            best = run
    conic.release()
    return best[0], best[1], best[2], iterations

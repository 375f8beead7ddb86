"""The best pairs of discs on arms, certified: branch and bound over each link's disc mass
and arm length.

What a pair makes is not convex in its disc mass dm and arm length r (products of the
two, the discs' size, :mod:`.pair_region`). Over a box of (dm, r) per link the
relaxation of :class:`.pair_region.PairRegion` is a cone program whose optimum is a
lower bound for every pair in the box; fixing (dm, r) at the relaxation's solution (the
arm shortened if the disc would not fit) gives a program of exactly those pairs, whose
optimum is a design made of parts (an upper bound). Splitting the boxes closes the two:
the result is the best design found and the least lower bound of the boxes left, their
difference the certificate's gap.
"""

from __future__ import annotations

import dataclasses
import heapq
import time

import numpy as np

from ..errors import EmptyRegion, SolverFailure
from .parts import disc_arm_parts, pair_moments, parts_moments

#: Stop when the best design is within this of the least lower bound (normalised units:
#: 1e-4 is 0.01 percentage points).
GAP = 1e-4
#: Most boxes solved (each costs up to two cone programs); the gap left is reported.
MAX_BOXES = 1000
#: How much more an arm length's relative width counts than a disc mass's when choosing
#: what to split: the relaxation's error in the products dm r, dm r^2 shrinks with the
#: arm's interval whatever the mass's (only dm^2 / k needs the mass split), and on B1 (Case
#: 3, Case 3 weighted to M_sh alone, F_sh with M1) 10 closed the gap in the fewest boxes
#: of 0.33, 1, 3, 10 and 100.
ARM_SPLIT_WEIGHT = 10.0


@dataclasses.dataclass
class _Best:
    """The best design so far: its value, its box of one point, its parts' moments (12,)
    (and a counter-rotor's inertia: (13,))."""

    value: float = np.inf
    point: tuple | None = None
    dphi: np.ndarray | None = None


def best_pairs(prog, spec, time_limit: float, gap: float = GAP, max_boxes: int | None = None) -> dict:
    """Branch and bound on the cached pairs' program ``prog`` (its objectives set).

    Returns a dict: ``dphi`` (12,) (13,: and a counter-rotor's inertia), the added moments of the best design (its Chebyshev
    ties broken by the least sum, as the single program does); ``pairs``, its disc masses
    and arm lengths ((3,), (3,): kg, m); ``value``, its optimum (normalised objective);
    ``bound``, the least lower bound over every pair in the regions (<= value);
    ``boxes`` solved; ``seconds``; ``closed`` whether the gap reached ``gap``;
    ``failed_solves``: cone programs the solver could not finish (a failed relaxation
    keeps its parent's bound, a failed design program gives no design, so the
    certificate stays valid, only perhaps looser). A design's value is its parts' (discs
    and arms built from the program's solution, their moments exact), not the solver's.
    """
    t0 = time.perf_counter()
    max_boxes = MAX_BOXES if max_boxes is None else max_boxes
    region = prog.region
    failures = 0
    best = _Best()

    def made(point, refine=False):
        """(value, moments (12,)) of the parts the program of ``point`` (a box of one point)
        chooses: its discs and arms, their moments exact (the solver's own are only to its
        tolerance), the value the program's rows give them; None when it fails."""
        nonlocal failures
        prog.set_box(point)
        try:
            solution = prog.solve(time_limit, refine=refine)[0]
        except EmptyRegion:
            return None
        except SolverFailure:
            failures += 1
            return None
        dphi, parts = solution[:12].reshape(3, 4), np.zeros((3, 4))
        for q in spec.links:
            if dphi[q - 1, 0] > 0:
                parts[q - 1] = parts_moments(
                    disc_arm_parts(spec, q, point[0][q - 1], point[2][q - 1], dphi[q - 1, 1:3])
                )
        moments = np.concatenate([parts.ravel(), solution[12:]])  # and a counter-rotor's inertia, if any
        return prog.value_at(moments), moments

    def design(dm, r):
        """The pairs of masses ``dm`` and arms ``r`` (each fitted): kept when the best so far."""
        point = region.point(dm, r)
        found = made(point)
        if found is not None and found[0] < best.value:
            best.value, best.point, best.dphi = found[0], point, found[1]

    def outer(box, parent=-np.inf):
        """The box's lower bound (a failed solve keeps the parent's: the box is inside it),
        and (the link to split, the solution's disc masses and arm lengths (6,)) or None."""
        nonlocal failures
        prog.set_box(box)
        try:
            low = max(prog.solve(time_limit, refine=False)[1], parent)
        except EmptyRegion:  # proved empty: nothing in it to bound
            return np.inf, None
        except SolverFailure:
            failures += 1
            return parent, None
        dm, r = region.values()
        return low, (_worst_link(spec, (prog.S * prog.z.value)[:12].reshape(3, 4), dm, r), np.concatenate([dm, r]))

    design(np.zeros(3), np.zeros(3))  # no counterweight at all: the original, always a candidate
    root = region.root()
    top = np.maximum(np.concatenate([root[1], root[3]]), 1e-300)  # the widths that scale the split
    low, found = outer(root)
    if found is not None:
        design(found[1][:3], found[1][3:])
    heap = [(low, 0, root, found)]
    if best.point is None:
        raise SolverFailure("the conic solver (Clarabel) found no design of counterweight pairs")
    boxes, counter = 1, 1
    pruned = np.inf  # the least bound of a box set aside (within the gap of the best then)
    while heap:
        low, _, box, found = heap[0]
        link = None if found is None else found[0]
        if low >= best.value - gap or boxes >= max_boxes:
            break
        heapq.heappop(heap)
        m_lo, m_hi, r_lo, r_hi = box
        widths = np.concatenate([m_hi - m_lo, (r_hi - r_lo) * ARM_SPLIT_WEIGHT]) / top
        if link is not None:  # the link the relaxation misrepresents most: its wider variable
            only = np.zeros(6, bool)
            only[[link, link + 3]] = True
            widths = np.where(only, widths, 0.0)
        k = int(np.argmax(widths))
        lo, hi = (m_lo, m_hi) if k < 3 else (r_lo, r_hi)
        p = k % 3
        # split at the relaxation's solution (where it is wrong), kept off the ends
        mid = (
            0.5 * (lo[p] + hi[p])
            if found is None
            else float(np.clip(found[1][k], lo[p] + 0.2 * (hi[p] - lo[p]), hi[p] - 0.2 * (hi[p] - lo[p])))
        )
        for a, b in ((lo[p], mid), (mid, hi[p])):
            child = [v.copy() for v in box]
            child[0 if k < 3 else 2][p], child[1 if k < 3 else 3][p] = a, b
            child_low, child_found = outer(tuple(child), low)  # a child's bound is at least its parent's
            boxes += 1
            if child_low < best.value - gap and child_found is not None:
                design(child_found[1][:3], child_found[1][3:])  # a design from a box still open
            if child_low >= best.value - gap:
                pruned = min(pruned, child_low)
                continue
            heapq.heappush(heap, (child_low, counter, tuple(child), child_found))
            counter += 1
    bound = min([best.value, pruned] + [h[0] for h in heap])
    # the best design again, its Chebyshev ties broken by the least sum (kept if no worse)
    refined = made(best.point, refine=True)
    value, dphi = best.value, best.dphi
    if refined is not None and refined[0] <= value + 1e-9:
        value, dphi = refined
    return {
        "dphi": dphi,
        "pairs": (best.point[0], best.point[2]),
        "value": value,
        "bound": min(bound, value),
        "boxes": boxes,
        "seconds": time.perf_counter() - t0,
        "closed": value - bound <= gap,
        "failed_solves": failures,
    }


def _worst_link(spec, added, dm, r):
    """The link (0-based) whose relaxed moments ``added`` (3, 4) are farthest from what its
    pairs (``dm``, ``r``) make (the inertia, the first moment's excess and the discs'
    overhang past R_p, relative), or None when every link's is exact."""
    worst, link = 0.0, None
    for p in (q - 1 for q in spec.links):
        _, reach, _, inertia = pair_moments(spec, p, dm[p], r[p], (r[p], 0.0))  # reach: |U| with |c| = r
        scale_i = max(spec.max_mass[p] * spec.radius[p] ** 2, 1e-300)
        scale_u = max(spec.max_mass[p] * spec.radius[p], 1e-300)
        a = np.sqrt(max(dm[p], 0.0) / (2 * np.pi * spec.sigma))
        miss = (
            abs(added[p, 3] - inertia) / scale_i
            + max(np.hypot(*added[p, 1:3]) - reach, 0.0) / scale_u
            + max(r[p] + max(a, spec.arm_width[p] / 2) - spec.radius[p], 0.0) / spec.radius[p]  # the discs' fit
        )
        if miss > worst:
            worst, link = miss, p
    return link

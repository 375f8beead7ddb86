"""The best plate-disc pairs, certified: branch and bound over each link's pair mass.

What a pair of identical discs of total mass dm can make is not convex in dm (their
centres reach R_p - a(dm), and a grows with dm), so one cone program over it is either
an inner approximation (every point a pair, but not every pair a point: the optimum may
be missed) or a relaxation. Over a box of pair masses [lo_p, hi_p] both are cone programs
(:func:`.cone_program.pair_interval_bounds`): the inner one's optimum is a design made of
pairs (an upper bound on the best), the outer one's a lower bound for every pair in the
box. Splitting the boxes closes the two: the result is the best inner design found and
the least outer bound of the boxes left, their difference the certificate's gap.
"""

from __future__ import annotations

import heapq
import time

import numpy as np

from ..errors import SolverFailure

#: Stop when the best design is within this of the least lower bound (normalised units:
#: 1e-4 is 0.01 percentage points).
GAP = 1e-4
#: Most boxes solved (each costs two cone programs); the gap left is reported.
MAX_BOXES = 400


def best_pairs(prog, spec, time_limit: float, gap: float = GAP, max_boxes: int = MAX_BOXES) -> dict:
    """Branch and bound on the cached plate program ``prog`` (its objectives set).

    Returns a dict: ``dphi`` (12,), the added moments of the best inner design (its
    Chebyshev ties broken by the least sum, as the single program does); ``value``, its
    optimum (normalised objective); ``bound``, the least lower bound over every pair in
    the regions (<= value); ``boxes`` solved; ``seconds``; ``closed`` whether the gap
    reached ``gap``; ``failed_solves``: cone programs the solver could not finish (a
    failed relaxation keeps its parent's bound, a failed inner program gives no design,
    so the certificate stays valid, only perhaps looser).
    """
    t0 = time.perf_counter()
    caps = np.array([spec.plate_mass_cap(p) if p + 1 in spec.links else 0.0 for p in range(3)])

    failures = 0

    def outer(lo, hi, parent=-np.inf):
        """The box's lower bound; a solve that fails keeps the parent's (still valid: the box is inside it)."""
        nonlocal failures
        prog.set_interval(lo, hi, outer=True)
        try:
            return max(prog.solve(time_limit, refine=False)[1], parent)
        except SolverFailure:
            failures += 1
            return parent

    def inner(lo, hi):
        """The box's best pair design (inf when its solve fails: no design from it)."""
        nonlocal failures
        prog.set_interval(lo, hi, outer=False)
        try:
            return prog.solve(time_limit, refine=False)[1]
        except SolverFailure:
            failures += 1
            return np.inf

    root = (np.zeros(3), caps.copy())
    prog.set_interval(*root, outer=False)
    best_value, best_box = prog.solve(time_limit, refine=False)[1], root  # the root's must solve
    heap = [(outer(*root), 0, root)]
    boxes, counter = 1, 1
    pruned = np.inf  # the least bound of a box set aside (within the gap of the best then)
    while heap:
        low, _, (lo, hi) = heap[0]
        if low >= best_value - gap or boxes >= max_boxes:
            break
        heapq.heappop(heap)
        widths = np.where(caps > 0, (hi - lo) / np.where(caps > 0, caps, 1.0), 0.0)
        p = int(np.argmax(widths))
        mid = 0.5 * (lo[p] + hi[p])
        for a, b in ((lo[p], mid), (mid, hi[p])):
            clo, chi = lo.copy(), hi.copy()
            clo[p], chi[p] = a, b
            child_low = outer(clo, chi, low)  # a child's bound is at least its parent's
            boxes += 1
            if child_low >= best_value - gap:
                pruned = min(pruned, child_low)
                continue
            value = inner(clo, chi)
            if value < best_value:
                best_value, best_box = value, (clo, chi)
            heapq.heappush(heap, (child_low, counter, (clo, chi)))
            counter += 1
    bound = min([best_value, pruned] + [h[0] for h in heap])
    prog.set_interval(*best_box, outer=False)  # the best box again, its ties broken by the least sum
    try:
        dphi, value = prog.solve(time_limit, refine=True)
    except SolverFailure:  # the tie-break failed: the best design itself
        failures += 1
        dphi, value = prog.solve(time_limit, refine=False)
    return {
        "dphi": dphi,
        "value": value,
        "bound": min(bound, value),
        "boxes": boxes,
        "seconds": time.perf_counter() - t0,
        "closed": value - bound <= gap,
        "failed_solves": failures,
    }

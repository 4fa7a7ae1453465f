"""Referee for boundary accuracy: the true boundary of a disk assembly at a neighbour tolerance.

Definition (independent of both walks). A probe disk of diameter `tol` rolls around the assembly from
outside. Disk i is on the true boundary when the probe can touch it: some point of the circle of radius
r_i + tol/2 about its centre lies outside every other inflated circle (r_j + tol/2) and in the unbounded
free region. The probe passes between two disks exactly when their gap is at least `tol`, i.e. when
they are not neighbours in the walks' sense, so referee and walks answer the same question.

Computation (exact up to floating point): the outer boundary of the union of the inflated disks. For each
inflated circle the arcs not covered by another circle are found; the arcs join end to start (walking
counter-clockwise along each circle keeps the union on the left) into closed loops; loops of positive
signed area are outer boundaries, negative ones bound holes. As in BoundaryIdentifier, the assembly is
the largest group of disks connected by neighbour links (gap < tol); others are detached. The loop of
that group through the left-most point of its left-most disk (smallest x - r) is its boundary; the
disks met along it, in counter-clockwise order from that disk, are the referee's contour (a disk appears
again where the loop comes back along a dangling chain). Lengths in [m] (any consistent unit).
"""
import math

import numpy as np
from scipy.spatial import cKDTree

TWO_PI = 2 * math.pi


def _covered_interval(ci, Ri, cj, Rj):
    """Angular interval (a, b), a < b, of circle i inside circle j; 'all' or None."""
    d = math.hypot(cj[0] - ci[0], cj[1] - ci[1])
    if d >= Ri + Rj:
        return None
    if d + Ri <= Rj:
        return 'all'
    if d + Rj <= Ri or d == 0:
        return None
    c = (Ri * Ri + d * d - Rj * Rj) / (2 * Ri * d)
    half = math.acos(max(-1.0, min(1.0, c)))
    mid = math.atan2(cj[1] - ci[1], cj[0] - ci[0]) % TWO_PI
    return mid - half, mid + half


def exposed_arcs(x, y, R):
    """For each circle, its arcs not covered by any other circle, counter-clockwise: list of
    (i, start, end, before, after) with 0 <= start < end <= start + 2 pi; `before` is the circle whose
    coverage ends where the arc starts, `after` the one whose coverage begins where it ends (-1 for a
    fully exposed circle, given as (i, 0, 2 pi, -1, -1))."""
    n = len(x)
    pts = np.column_stack([x, y])
    nbr = [[] for _ in range(n)]
    for i, j in cKDTree(pts).query_pairs(2 * float(np.max(R))):
        nbr[i].append(j)
        nbr[j].append(i)
    arcs = []
    for i in range(n):
        ivs, full = [], False
        for j in nbr[i]:
            iv = _covered_interval(pts[i], R[i], pts[j], R[j])
            if iv == 'all':
                full = True
                break
            if iv is not None:
                a = iv[0] % TWO_PI
                b = a + (iv[1] - iv[0])
                if b > TWO_PI:  # split at angle 0; the pieces meet there and merge back below
                    ivs += [(a, TWO_PI, j, -2), (0.0, b - TWO_PI, -2, j)]
                else:
                    ivs.append((a, b, j, j))
        if full:
            continue
        if not ivs:
            arcs.append((i, 0.0, TWO_PI, -1, -1))
            continue
        ivs.sort()
        merged = [list(ivs[0])]
        for a, b, ja, jb in ivs[1:]:
            if a <= merged[-1][1]:
                if b > merged[-1][1]:
                    merged[-1][1], merged[-1][3] = b, jb
            else:
                merged.append([a, b, ja, jb])
        if len(merged) > 1 and merged[0][0] == 0.0 and merged[-1][1] == TWO_PI:  # join across angle 0
            first = merged.pop(0)
            merged[-1][1], merged[-1][3] = first[1] + TWO_PI, first[3]
            if merged[-1][1] - merged[-1][0] >= TWO_PI:
                continue
        if len(merged) == 1 and merged[0][1] - merged[0][0] >= TWO_PI:
            continue
        for k in range(len(merged)):
            a, b = merged[k][1], merged[(k + 1) % len(merged)][0]
            while b <= a:
                b += TWO_PI
            if b - a > 1e-12:
                a0 = a % TWO_PI
                arcs.append((i, a0, a0 + (b - a), merged[k][3], merged[(k + 1) % len(merged)][2]))
    return arcs


def loops(x, y, R):
    """Closed boundary loops of the union of circles: list of (signed area, [arc, ...]) with arcs as in
    exposed_arcs; the union lies on the left of every loop (outer loops: positive area)."""
    arcs = exposed_arcs(x, y, R)
    by_pair = {}
    for k, (i, a, b, before, after) in enumerate(arcs):
        by_pair.setdefault((i, before), []).append(k)
    pt = lambda i, a: (x[i] + R[i] * math.cos(a), y[i] + R[i] * math.sin(a))
    used = [False] * len(arcs)
    out = []
    for k0 in range(len(arcs)):
        if used[k0]:
            continue
        loop, k = [], k0
        while k is not None and not used[k]:
            used[k] = True
            loop.append(arcs[k])
            i, a, b, before, after = arcs[k]
            if after < 0:
                break  # an isolated circle
            # the boundary goes on along circle `after`, on its arc that starts where i's coverage ends
            cand = by_pair.get((after, i), [])
            if len(cand) > 1:
                ex, ey = pt(i, b)
                cand = sorted(cand, key=lambda c: (pt(arcs[c][0], arcs[c][1])[0] - ex) ** 2 + (pt(arcs[c][0], arcs[c][1])[1] - ey) ** 2)
            k = cand[0] if cand else None
        area = 0.0
        for i, a, b, _, _ in loop:
            area += 0.5 * (R[i] * (x[i] * (math.sin(b) - math.sin(a)) - y[i] * (math.cos(b) - math.cos(a)))
                           + R[i] * R[i] * (b - a))
        out.append((area, loop))
    return out


def true_boundary(x, y, r, tol):
    """Ids (indices) of the true boundary at neighbour tolerance `tol` >= 0, in counter-clockwise order
    starting from the left-most disk (smallest x - r). Raises ValueError on bad input."""
    x, y, r = (np.asarray(v, float) for v in (x, y, r))
    if not (len(x) == len(y) == len(r)) or len(x) == 0:
        raise ValueError('x, y, r must be non-empty and of equal length')
    if not (np.all(r > 0) and tol >= 0 and np.all(np.isfinite(np.concatenate([x, y, r])))):
        raise ValueError('radii must be > 0, the tolerance >= 0 and all values finite')
    group = largest_group(x, y, r, tol)
    sub = true_boundary_of_group(x[group], y[group], r[group], tol)
    return [int(group[k]) for k in sub]


def largest_group(x, y, r, tol):
    """Indices of the largest group connected by neighbour links (gap < tol), sorted; among equally large
    groups the one holding the left-most disk."""
    n = len(x)
    parent = list(range(n))

    def find(a):
        while parent[a] != a:
            parent[a] = parent[parent[a]]
            a = parent[a]
        return a
    tree = cKDTree(np.column_stack([x, y]))
    for i, j in tree.query_pairs(2 * float(np.max(r)) + tol):
        if math.hypot(x[i] - x[j], y[i] - y[j]) - r[i] - r[j] < tol:
            a, b = find(i), find(j)
            if a != b:
                parent[max(a, b)] = min(a, b)
    roots = [find(i) for i in range(n)]
    sizes = {}
    for q in roots:
        sizes[q] = sizes.get(q, 0) + 1
    big = max(sizes.values())
    # among equally large groups, the one holding the left-most disk (smallest x - r, then y, then index)
    start = min((i for i in range(n) if sizes[roots[i]] == big), key=lambda i: (x[i] - r[i], y[i], i))
    return np.array([i for i in range(n) if roots[i] == roots[start]])


def true_boundary_of_group(x, y, r, tol):
    """true_boundary for disks already known to form one connected group."""
    R = r + 0.5 * tol  # inflated circles overlap exactly when gap < tol (tangent ones leave the probe through)
    start = int(np.argmin(x - r))
    best = None
    for area, loop in loops(x, y, R):
        if area <= 0:
            continue
        for i, a, b, _, _ in loop:  # the loop that holds the left-most point of the start disk (angle pi)
            if i == start and (a <= math.pi <= b or a <= math.pi + TWO_PI <= b):
                best = loop
                break
        if best is not None:
            break
    if best is None:
        raise RuntimeError('referee: no outer loop through the left-most disk (degenerate input)')
    seq = [arc[0] for arc in best]
    # the start disk's arc through angle pi comes first
    k = next(k for k, (i, a, b, _, _) in enumerate(best) if i == start and (a <= math.pi <= b or a <= math.pi + TWO_PI <= b))
    seq = seq[k:] + seq[:k]
    dedup = [seq[0]] + [s for p, s in zip(seq, seq[1:]) if s != p]
    if len(dedup) > 1 and dedup[-1] == dedup[0]:
        dedup.pop()
    return dedup


def lcs_length(a, b):
    """Length of the longest common subsequence of two sequences."""
    if not a or not b:
        return 0
    prev = [0] * (len(b) + 1)
    for x in a:
        cur = [0]
        for j, y in enumerate(b):
            cur.append(prev[j] + 1 if x == y else max(prev[j + 1], cur[j]))
        prev = cur
    return prev[-1]


def score(found, truth):
    """Accuracy of a contour `found` (ids in order) against the referee's `truth`: dict with found
    (correct disks), missed, wrong (not on the true boundary), trueSize (distinct true disks) and order
    (longest common subsequence of the two sequences, both starting at the truth's first disk, over the
    length of the truth's sequence, which repeats a disk where the boundary comes back along a chain) [-]."""
    fs, ts = set(found), set(truth)
    rot = list(found)
    if truth and truth[0] in fs:
        k = rot.index(truth[0])
        rot = rot[k:] + rot[:k]
    order = lcs_length(rot, list(truth)) / len(truth) if truth else float('nan')
    return dict(found=len(fs & ts), missed=len(ts - fs), wrong=len(fs - ts), trueSize=len(ts), order=order)

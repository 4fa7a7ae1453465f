"""Packings for the shear box and the biaxial test: isotropic compaction in YADE's periodic cell, or a packing of
one's own read from CSV (checked, cut flat where its top or bottom is not, its holes reported); driven layers that
hold (no free disk can pass through one: layer_opening, hold_layer, pure numpy); and the run control the drivers
share (stopping the loop between steps).

Run under YADE (scripts/yade-ext). Units SI: lengths [m], stresses [Pa]. Stresses use a thickness t = the nominal
mean diameter (2 radius).
"""
import math
import os

import numpy as np
from yade import O, utils, pack
from yade.wrapper import (ForceResetter, InsertionSortCollider, Bo1_Sphere_Aabb, InteractionLoop,
                          Ig2_Sphere_Sphere_ScGeom, Ip2_FrictMat_FrictMat_FrictPhys,
                          Law2_ScGeom_FrictPhys_CundallStrack, NewtonIntegrator, FrictMat, PyRunner)

from dem import runners

FREE_DOFS = 'zXY'       # 2D: no z translation, no rotation about x or y


def stop_after_this_step():
    """From inside a step (a PyRunner): end the current O.run after this step is complete.

    O.pause() is not safe there: it only clears the loop's flag, so O.run(n, True) in the main thread
    returns while the simulation thread is still inside the step, and what the script does next (change
    O.engines, move bodies) races with the rest of the step. An O.engines assigned then is queued until
    the next step and O.engines still reads the old list; that is how a box once lost its boundary engine.
    O.stopAtIter ends the loop only after the whole step."""
    O.stopAtIter = O.iter + 1


def run_to_stop(steps):
    """O.run(steps, True) that returns only with the step complete (O.subStep == -1); RuntimeError if not."""
    O.run(steps, True)
    if O.subStep != -1:
        raise RuntimeError('the simulation loop stopped inside a step (O.subStep = %d); a PyRunner called O.pause()? '
                           'use shear_box.stop_after_this_step()' % O.subStep)


def compact_periodic(n=400, radius=1e-3, rel_fuzz=0.3, seed=1, young=1e8, friction=0.5,
                     compaction_friction=0.0, pressure=1e5, rate=0.5, verbose=True, density=2600.0):
    """Isotropic compaction of n disks in YADE's periodic cell to a mean in-plane pressure [Pa].

    radius [m] mean, radii uniform in radius*(1 +- rel_fuzz) (0 <= rel_fuzz < 1); young [Pa], density [kg/m3]
    of the disks' FrictMat (Poisson 0.3); rate: compaction strain rate relative to
    sqrt(pressure/density)/radius [-]. Friction is `compaction_friction` during compaction (denser packing)
    and `friction` afterwards. Stresses use the thickness t = 2*radius (the nominal mean diameter).
    Returns dict(ids, pressure, solidFraction, width, height, iters). O.periodic stays True.
    """
    for name, value in (('n', n), ('radius', radius), ('young', young), ('pressure', pressure), ('density', density)):
        if not (value > 0):
            raise ValueError('%s must be > 0, got %r' % (name, value))
    if not 0 <= rel_fuzz < 1:
        raise ValueError('rel_fuzz (polydispersity) must be in [0, 1), got %r' % rel_fuzz)
    O.reset()
    mat = O.materials.append(FrictMat(young=young, poisson=0.3, density=density,
                                      frictionAngle=math.atan(compaction_friction), label='grains'))
    area = n * math.pi * radius ** 2 * (1 + rel_fuzz ** 2 / 3) / 0.45  # loose: solid fraction about 0.45
    side = math.sqrt(area)
    sp = pack.SpherePack()
    sp.makeCloud((0, 0, 0), (side, side, 0), rMean=radius, rRelFuzz=rel_fuzz, num=n, periodic=True, seed=seed)
    O.periodic = True
    # the cell's z size must exceed every disk's bounding box (collider); stresses are rescaled from
    # YADE's volume (x-y area times z size) to the thickness t = 2*radius reported everywhere
    zsize = 10 * radius * (1 + rel_fuzz)
    thickness = 2 * radius
    O.cell.setBox(side, side, zsize)
    ids = []
    for c, r in sp:
        b = utils.sphere(c, r, material=mat)
        b.state.blockedDOFs = FREE_DOFS
        ids.append(O.bodies.append(b))
    O.engines = [
        ForceResetter(),
        InsertionSortCollider([Bo1_Sphere_Aabb()], allowBiggerThanPeriod=False),
        InteractionLoop([Ig2_Sphere_Sphere_ScGeom()], [Ip2_FrictMat_FrictMat_FrictPhys()],
                        [Law2_ScGeom_FrictPhys_CundallStrack()]),
        NewtonIntegrator(damping=0.4, gravity=(0, 0, 0), label='newton'),
    ]
    O.dt = 0.5 * utils.PWaveTimeStep()
    strain_rate = rate * math.sqrt(pressure / density) / radius * 1e-2

    def mean_pressure():
        s = utils.getStress()
        return -0.5 * (s[0, 0] + s[1, 1]) * zsize / thickness

    # The elastic strain at the target is only about pressure/young (1e-3 by default): compress in chunks
    # small against it, then servo the cell with a rate that cannot overshoot within one chunk. The
    # controller runs inside the engine loop (a PyRunner), which is much faster than many short O.run calls.
    chunk = 20
    fine_rate = 0.05 * (pressure / young) / (chunk * O.dt)
    ctl = dict(phase='compress', settled=0, checks=0, p=0.0)

    def control():
        p = ctl['p'] = mean_pressure()
        ctl['checks'] += 1
        if ctl['phase'] == 'compress':
            if p >= pressure:
                ctl['phase'], ctl['checks'] = 'servo', 0
            else:
                rate_now = strain_rate if p < 0.1 * pressure else min(strain_rate, 4 * fine_rate)
                O.cell.velGrad = utils.Matrix3(-rate_now, 0, 0, 0, -rate_now, 0, 0, 0, 0)
                if verbose and O.iter % 4000 < chunk:
                    print('compaction: %d steps, p = %.3g Pa (target %.3g)' % (O.iter, p, pressure), flush=True)
                return
        ctl['settled'] = ctl['settled'] + 1 if abs(p / pressure - 1) < 0.02 else 0
        if ctl['settled'] >= 10 and ctl['checks'] >= 50:  # settled: 10 checks in a row within 2 %
            ctl['phase'] = 'done'
            stop_after_this_step()
            return
        g = -fine_rate * max(-1.0, min(1.0, 1 - p / pressure))
        O.cell.velGrad = utils.Matrix3(g, 0, 0, 0, g, 0, 0, 0, 0)

    O.engines = O.engines + [PyRunner(command=runners.command(control), iterPeriod=chunk, initRun=True)]
    run_to_stop(400000)
    O.engines = O.engines[:-1]
    iters = O.iter
    if ctl['phase'] != 'done':
        raise RuntimeError('compaction did not settle at %g Pa in %d steps (p = %g, phase %s)'
                           % (pressure, iters, ctl['p'], ctl['phase']))
    O.cell.velGrad = utils.Matrix3.Zero
    for i in O.materials:
        i.frictionAngle = math.atan(friction)
    for it in O.interactions:
        it.phys.tangensOfFrictionAngle = friction
    w, h = O.cell.hSize[0, 0], O.cell.hSize[1, 1]
    solid = sum(math.pi * O.bodies[i].shape.radius ** 2 for i in ids) / (w * h)
    return dict(ids=ids, pressure=mean_pressure(), solidFraction=solid, width=w, height=h, iters=iters, thickness=thickness)


def read_packing(path, min_disks=50, tolerance_in_radii=0.3, layer_depth_in_radii=3.0, level=True, verbose=True):
    """A user's 2D packing from a CSV file with columns x, y, r [m] (more columns are ignored; a z column,
    if present, must be constant; lines starting with # are comments). Returns numpy arrays x, y, r.
    ValueError, naming the problem, for a missing file or column, fewer than min_disks disks, non-finite
    values, radii <= 0 or a 3D packing; then check_packing (with the box's neighbour tolerance and layer
    depth, in mean radii) refuses a packing the box cannot use. Rows in the messages are the file's line
    numbers (the header is row 1; without comment lines disk k is row k + 2).
    level: a top or bottom that is not flat (check_packing's ShapeError) is cut flat (flat_cut: the disks beyond
    the level where the driven layer spans the width are removed, and not returned), one line saying how many and
    where; False: refused instead. Then a large hole (largest_hole: a disk of the largest radius fits in it) is
    reported in one line. verbose: print those lines (each once per process)."""
    import csv
    try:
        with open(path, newline='') as f:
            kept = [(n, line) for n, line in enumerate(f, 1) if not line.lstrip().startswith('#') and line.strip()]
    except OSError as e:
        raise ValueError('packing %s: cannot be read (%s)' % (path, e.strerror))
    rows = list(csv.DictReader(line for _, line in kept))
    lines = np.array([n for n, _ in kept[1:]], dtype=int)  # the file's line number of each disk
    if not rows or not {'x', 'y', 'r'} <= set(rows[0]):
        raise ValueError('packing %s: needs the columns x, y, r (metres), got %s'
                         % (path, ', '.join(rows[0]) if rows else 'no rows'))
    try:
        cols = {k: np.array([float(row[k]) for row in rows]) for k in ('x', 'y', 'r') + (('z',) if 'z' in rows[0] else ())}
    except (TypeError, ValueError):
        raise ValueError('packing %s: a value of x, y, r or z is not a number' % path)
    if len(rows) < min_disks:
        raise ValueError('packing %s: %d disks, at least %d are needed for a box with driven layers and sides'
                         % (path, len(rows), min_disks))
    bad = ~np.isfinite(np.column_stack(list(cols.values()))).all(axis=1)
    if bad.any():
        raise ValueError('packing %s: row %d (and %d more) has a NaN or infinite value' % (path, lines[np.argmax(bad)], int(bad.sum()) - 1))
    if (cols['r'] <= 0).any():
        raise ValueError('packing %s: row %d has a radius <= 0' % (path, lines[np.argmax(cols['r'] <= 0)]))
    if 'z' in cols and np.ptp(cols['z']) > 0.5 * cols['r'].min():
        raise ValueError('packing %s: not 2D: z ranges over %g m, more than half the smallest radius' % (path, np.ptp(cols['z'])))
    x, y, r = cols['x'], cols['y'], cols['r']
    source = 'packing %s' % path
    while True:
        try:
            check_packing(x, y, r, tolerance_in_radii=tolerance_in_radii, layer_depth_in_radii=layer_depth_in_radii,
                          source=source, rows=lines)
            break
        except ShapeError as e:
            if not level:
                raise
            keep, where = flat_cut(x, y, r, e.side, layer_depth_in_radii * r.mean())
            if keep is None or keep.sum() < max(min_disks, 0.5 * len(rows)):
                raise ValueError('%s; cut flat where its layer spans the width, it would keep %s of its %d disks (at least '
                                 'half and %d are needed)' % (e, 'fewer than half' if keep is None else '%d' % keep.sum(),
                                                             len(rows), min_disks))
            gone = ~keep
            _say(verbose, '%s: its %s is not flat (its driven layer leaves a gap of %.1f mean radii at x = %.6g to %.6g m): '
                          'cut flat at y = %.6g m, where the layer spans the width: %d %s %s it removed (%s, from x = '
                          '%.6g to %.6g m), %d left; level=0 refuses instead'
                 % (source, e.side, e.gap / r.mean(), e.start, e.end, where, int(gone.sum()),
                    'disk' if gone.sum() == 1 else 'disks', 'above' if e.side == 'top' else 'below', _list_rows(lines[gone]), x[gone].min(), x[gone].max(), int(keep.sum())))
            x, y, r, lines = x[keep], y[keep], r[keep], lines[keep]
    hole = largest_hole(x, y, r, touching_period(x, y, r), y.min() + layer_depth_in_radii * r.mean(),
                        y.max() - layer_depth_in_radii * r.mean())
    if hole['count']:
        _say(verbose, '%s: a hole at x = %.6g m, y = %.6g m: a disk of %.3g m diameter (%.2f mean diameters) fits in it '
                      'touching none, more than the largest one (%s in all); the consolidation will close it, the '
                      'packing then denser there than elsewhere' % (source, hole['x'], hole['y'], hole['diameter'],
                                                                   hole['diameter'] / (2 * r.mean()),
                                                                   '1 such hole' if hole['count'] == 1 else '%d such holes' % hole['count']))
    return x, y, r


_said = set()


def _say(verbose, line):
    """Print `line` unless verbose is False or it was printed before in this process (the run script reads a packing
    twice: to check it before anything runs, and to load it)."""
    if verbose and line not in _said:
        _said.add(line)
        print(line, flush=True)


def flat_cut(x, y, r, side, depth):
    """The disks to keep so that the `side` ('top' or 'bottom') of the packing is flat: those whose centres lie at or
    below (top; above: bottom) the highest (lowest) level at which, once the others are removed, the driven layer
    (centres within `depth` [m] of the new top- or bottom-most one) spans the width: its material leaves no gap wider
    than LAYER_GAP_IN_RADII mean radii in the period (check_packing's shape check, _layer_gap). Returns (keep, the
    level's y [m]), or (None, nan) when no level within half the packing's disks does."""
    x, y, r = (np.asarray(a, dtype=float) for a in (x, y, r))
    h = y if side == 'top' else -y
    rmean, rmax = float(r.mean()), float(r.max())
    x0, period = float(x.min()), touching_period(x, y, r)
    order = np.argsort(-h, kind='stable')
    tried = None
    for k in order[:len(r) // 2]:
        level = h[k]
        if level == tried:
            continue
        tried = level
        near = (h <= level) & (h >= level - depth - 2 * rmax)  # the disks that can reach into the layer cut below level
        layer, gap, _, _ = _layer_gap(x[near], y[near], r[near], side, depth, rmean, x0, period)
        if gap <= LAYER_GAP_IN_RADII * rmean:
            return h <= level, float(level if side == 'top' else -level)
    return None, float('nan')


HOLE_GRID_IN_RADII = 0.4    # largest_hole's grid spacing, in mean radii


def largest_hole(x, y, r, period, lo, hi):
    """The largest empty circle among the disks (repeating with `period` along x) with its centre at a height in
    [lo, hi] [m], on a grid of HOLE_GRID_IN_RADII mean radii (a diameter up to 0.57 grid spacings short): dict(x, y,
    diameter [m], count: the separate places, at the grid's resolution, where a disk of the largest radius fits
    touching none)."""
    from scipy.spatial import cKDTree
    from scipy import ndimage
    x, y, r = (np.asarray(a, dtype=float) for a in (x, y, r))
    step, rmax = HOLE_GRID_IN_RADII * float(r.mean()), float(r.max())
    none = dict(x=float('nan'), y=float('nan'), diameter=0.0, count=0)
    if not hi > lo:
        return none
    x0 = float(x.min())
    gx, gy = np.arange(x0, x0 + period, step), np.arange(lo, hi + 0.5 * step, step)
    side = (x < x0 + 3 * rmax + 2 * step) | (x > x0 + period - 3 * rmax - 2 * step)  # images across the seam
    X = np.concatenate([x, x[side] - period, x[side] + period])
    R = np.concatenate([r, r[side], r[side]])
    tree = cKDTree(np.column_stack([X, np.concatenate([y, y[side], y[side]])]))
    clear = np.empty((len(gy), len(gx)))
    for row, yy in enumerate(gy):  # one grid row at a time: the memory stays small
        d, k = tree.query(np.column_stack([gx, np.full(len(gx), yy)]), k=min(8, len(X)))
        clear[row] = np.min(d - R[k], axis=1)
    best = np.unravel_index(int(np.argmax(clear)), clear.shape)
    count = int(ndimage.label(clear >= rmax, structure=np.ones((3, 3)))[1])
    return dict(x=float(gx[best[1]]), y=float(gy[best[0]]), diameter=max(0.0, 2 * float(clear[best])), count=count)


DUPLICATE_FRACTION = 0.01   # centres closer than this fraction of the smaller radius: one disk listed twice
OVERLAP_FRACTION = 0.10     # the largest overlap allowed, as a fraction of the smaller radius
LONE_FRACTION = 0.01        # lone disks (pieces of one) allowed, as a fraction of N
LAYER_GAP_IN_RADII = 2.0    # the widest gap in a driven layer's material, in mean radii (one mean diameter)
MEAN_RADIUS_RANGE = (1e-6, 0.1)  # [m]: outside it probably other units (warning); 1 mm disks given in mm have a mean of 1


def _list_rows(rows, first=5):
    """'rows 3, 7, 9' or 'rows 3, 7, 9, 10, 12 and 27 more' for an array of row numbers."""
    rows = [int(k) for k in rows]
    text = ', '.join('%d' % k for k in rows[:first])
    return ('row ' if len(rows) == 1 else 'rows ') + text + (' and %d more' % (len(rows) - first) if len(rows) > first else '')


def _list_pairs(rows_i, rows_j, first=5):
    text = ', '.join('%d and %d' % (int(a), int(b)) for a, b in zip(rows_i[:first], rows_j[:first]))
    return 'rows ' + text + (' and %d more pairs' % (len(rows_i) - first) if len(rows_i) > first else '')


def _largest_gap(lo, hi, x0, period):
    """The largest stretch of the period [x0, x0 + period) that the intervals [lo, hi] (repeating with the
    period) leave uncovered: (length, start, end) [m] (end may lie past x0 + period: a gap across the seam)."""
    if not len(lo):
        return float(period), float(x0), float(x0 + period)
    shift = np.floor((lo - x0) / period) * period
    lo, hi = lo - shift, hi - shift  # lo in [x0, x0 + period)
    over = hi > x0 + period          # the part past the period's end covers its start
    lo, hi = np.concatenate([lo, np.full(over.sum(), x0)]), np.concatenate([hi, hi[over] - period])
    order = np.argsort(lo)
    lo, hi = lo[order], hi[order]
    reach = np.maximum.accumulate(hi)  # covered up to, after each interval
    gaps = np.concatenate([lo[1:] - reach[:-1], [lo[0] + period - reach[-1]]])  # the last: across the seam
    starts, ends = np.concatenate([reach[:-1], reach[-1:]]), np.concatenate([lo[1:], lo[:1] + period])
    k = int(np.argmax(gaps))
    return max(0.0, float(gaps[k])), float(starts[k]), float(ends[k])


def check_packing(x, y, r, tolerance_in_radii=0.3, layer_depth_in_radii=3.0, source='packing', rows=None):
    """Refuses (ValueError) a 2D packing (centres x, y and radii r [m], numpy arrays) that the shear box
    cannot use, before anything runs; pure numpy and scipy, O(N log N). The message starts with `source`
    and names the cause and the rows (`rows`: each disk's row in the file, default k + 2: the header is
    row 1). Refused, in this order:
      - a disk listed twice: two centres closer than 1 % of the smaller radius;
      - overlaps larger than 10 % of the smaller radius (with a hint that the radii may be diameters when
        most neighbouring pairs overlap so, or the solid fraction exceeds 1);
      - more than one connected piece at the neighbour tolerance (neighbours: centre distance below
        r_i + r_j + tolerance_in_radii mean radii, as the box's identifier walks them): a second piece
        of 2 or more disks, or lone disks more than 1 % of N;
      - a shape the box cannot use (it needs a layer spanning its width, with a flat top and bottom): the
        top and the bottom driven layers (centres within layer_depth_in_radii mean radii of the packing's
        top-most and bottom-most centres, as shear_box.cut_layers cuts
        them from load_packing's cell) must each be filled across the packing's period (touching_period):
        the union of the layer disks' [x - r, x + r] and of the chords inside the layer of the disks that
        cross its inner edge, wrapped by the period, leaves no gap wider than one mean diameter. (The layer
        disks alone do not do: in 16 packings compacted in the periodic cell (200 and 400 disks, radii
        1 mm +- 30 %), cut flat, they leave gaps of up to 2.6 mean radii, pockets that free disks fill; the
        material leaves at most 0.67 mean radii there, and in studies/make_packings.py's gravity-settled
        packings up to 1.3 on their floor of disks and 1.65 at the bidisperse one's top, cut flat where
        disks of 1.4 mm were taken off; a round blob or a terrace half the width wide leaves 9 and 15.
        Gaps narrower than the smallest diameter, which no disk could pass, would refuse that last one.)
        This refusal is a ShapeError, which read_packing answers by cutting the packing flat;
      - a driven layer that would let a free disk through (hold_layer: a gap at least LAYER_HOLD_FRACTION of the
        smallest free disk's diameter on every chain of layer disks around the period) where the free disks next
        to it cannot close it by joining the layer (as shear_box.hold_layers has them join when it can); the
        message names the gap's rows and x and the layer depth that holds (holding_depth), if any.
    A mean radius outside 1 um - 0.1 m gives a UserWarning (the columns are in metres), not an error.
    Returns dict(period, solidFraction (over the bounding box), pieces (sizes, largest first), lone (rows), layers:
    per side, dict(opening [m] (hold_layer's, before any disk joins), limit [m], joined (the rows that would join)))."""
    import warnings
    from scipy.spatial import cKDTree
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components
    x, y, r = (np.asarray(a, dtype=float) for a in (x, y, r))
    n = len(r)
    rows = np.arange(n) + 2 if rows is None else np.asarray(rows)
    rmean, rmin, rmax = float(r.mean()), float(r.min()), float(r.max())
    if not MEAN_RADIUS_RANGE[0] <= rmean <= MEAN_RADIUS_RANGE[1]:
        warnings.warn('%s: the mean radius is %g m, outside %g m - %g m: the columns x, y, r are in metres '
                      '(millimetres or micrometres given as metres?)' % ((source, rmean) + MEAN_RADIUS_RANGE), UserWarning)
    tolerance = tolerance_in_radii * rmean
    pairs = cKDTree(np.column_stack([x, y])).query_pairs(2 * rmax + tolerance, output_type='ndarray')
    i, j = (pairs[:, 0], pairs[:, 1]) if len(pairs) else (np.zeros(0, int), np.zeros(0, int))
    order = np.lexsort((j, i))  # pairs in file order, for the messages
    i, j = i[order], j[order]
    d = np.hypot(x[i] - x[j], y[i] - y[j])
    rsmall = np.minimum(r[i], r[j])
    same = d < DUPLICATE_FRACTION * rsmall
    if same.any():
        raise ValueError('%s: disks listed twice or at one place (centres closer than %g %% of the smaller radius), %d %s: %s'
                         % (source, 100 * DUPLICATE_FRACTION, int(same.sum()), 'pair' if same.sum() == 1 else 'pairs',
                            _list_pairs(rows[i[same]], rows[j[same]])))
    overlap = (r[i] + r[j] - d) / rsmall
    big = overlap > OVERLAP_FRACTION
    neighbours = d < r[i] + r[j] + tolerance
    area = (np.ptp(x) + 2 * rmax) * (np.ptp(y) + 2 * rmax)
    solid = float(np.sum(np.pi * r ** 2) / area)
    if big.any():
        hint = ''
        if big.sum() > 0.5 * neighbours.sum() or solid > 1:
            hint = ('; are these diameters? the r column is the radius in metres (%d of %d neighbouring pairs overlap so, '
                    'solid fraction %.2f)' % (int(big.sum()), int(neighbours.sum()), solid))
        k = int(np.argmax(overlap))
        raise ValueError('%s: %d %s of disks overlap by more than %g %% of the smaller radius (the most, %.0f %%, rows '
                         '%d and %d): %s%s' % (source, int(big.sum()), 'pair' if big.sum() == 1 else 'pairs', 100 * OVERLAP_FRACTION,
                                               100 * overlap[k], rows[i[k]], rows[j[k]], _list_pairs(rows[i[big]], rows[j[big]]), hint))
    graph = coo_matrix((np.ones(int(neighbours.sum())), (i[neighbours], j[neighbours])), shape=(n, n))
    count, label = connected_components(graph, directed=False)
    sizes = np.bincount(label, minlength=count)
    by_size = np.argsort(-sizes, kind='stable')
    lone = np.flatnonzero(sizes[label] == 1)
    if count > 1 and (sizes[by_size[1]] >= 2 or len(lone) > LONE_FRACTION * n):
        pieces = [p for p in by_size[1:] if sizes[p] >= 2]
        parts = ['piece %d (%d disks): %s' % (k + 2, sizes[p], _list_rows(rows[label == p])) for k, p in enumerate(pieces[:3])]
        if len(pieces) > 3:
            parts.append('%d more pieces' % (len(pieces) - 3))
        if len(lone):
            parts.append('%d lone disks (at most %g %% of N allowed): %s' % (len(lone), 100 * LONE_FRACTION, _list_rows(rows[lone])))
        listed = ', '.join('%d' % s for s in sizes[by_size[:6]]) + (', ...' if count > 6 else '')
        raise ValueError('%s: not one connected piece: at the neighbour tolerance (gaps below %g mean radii) its %d disks '
                         'form %d pieces of %s disks; the box needs one; %s'
                         % (source, tolerance_in_radii, n, count, listed, '; '.join(parts)))
    period = touching_period(x, y, r)
    depth = layer_depth_in_radii * rmean
    x0 = float(x.min())
    layers = {}
    for name in ('top', 'bottom'):
        layer, gap, g0, g1 = _layer_gap(x, y, r, name, depth, rmean, x0, period)
        if not layer.any():
            raise ValueError('%s: the %s driven layer (centres within %g mean radii of the %s-most extent) holds no '
                             'disk: the layer depth is less than the largest radius (%g m)' % (source, name, layer_depth_in_radii, name, rmax))
        if gap > LAYER_GAP_IN_RADII * rmean:
            raise ShapeError(name, gap, g0, g1, '%s: a shape the box cannot use: it needs a layer spanning its width, with a flat top and bottom; '
                             'here the %s driven layer (%g mean radii deep from the %s-most extent: %d disks, %s) leaves a gap '
                             'of %.3g m (%.1f mean radii) at x = %.6g to %.6g m, where no disk reaches into it, in the '
                             "packing's period of %.6g m (gaps up to %g mean radii are allowed)"
                             % (source, name, layer_depth_in_radii, name, int(layer.sum()), _list_rows(rows[layer]),
                                gap, gap / rmean, g0, g1, period, LAYER_GAP_IN_RADII))
        layers[name] = layer
    # the layers hold: a passage that no free disk next to it closes is refused (shear_box.build closes the others)
    free = np.flatnonzero(~layers['top'] & ~layers['bottom'])
    held = {}
    for name in ('top', 'bottom'):
        h = hold_layer(x, y, r, np.flatnonzero(layers[name]), free, period, name)
        if not h['holds']:
            lo, hi = y.min() - EDGE * rmean, y.max() + EDGE * rmean
            deeper = holding_depth(x, y, r, period, name, depth, lo, hi)
            raise ValueError(leak_message(source, name, h, 'rows %d and %d' % tuple(rows[list(h['pair'])]) if h['pair'] else '',
                                          'the free disks next to it do not close it; ' + deeper_hint(deeper)))
        held[name] = dict(opening=h['opening0'], limit=h['limit'], joined=[int(rows[k]) for k in h['joined']])
        free = np.setdiff1d(free, h['joined'])
    return dict(period=period, solidFraction=solid, pieces=[int(s) for s in sizes[by_size]], lone=[int(k) for k in rows[lone]],
                layers=held)


class ShapeError(ValueError):
    """check_packing's refusal of a top or bottom that is not flat: `side` ('top' or 'bottom'), `gap` [m] the widest
    stretch of the period that the driven layer's material leaves open, from x = `start` to `end` [m] (read_packing
    cuts such a packing flat)."""

    def __init__(self, side, gap, start, end, message):
        ValueError.__init__(self, message)
        self.side, self.gap, self.start, self.end = side, gap, start, end


def _layer_gap(x, y, r, side, depth, rmean, x0, period):
    """The driven layer of `side` (centres within `depth` [m] of the top- or bottom-most one) as a mask, and the
    largest gap (length, start, end) [m] that its material leaves in the period: the layer disks' [x - r, x + r] and
    the chords inside the layer of the disks that cross its inner edge (_largest_gap)."""
    h = y if side == 'top' else -y  # height measured into the packing from this side: the top, or the bottom turned up
    cut = h.max() + EDGE * rmean - depth  # the driven layer: centres above the cut (shear_box.cut_layers)
    layer = h >= cut
    reach = h + r > cut
    half = np.sqrt(np.clip(r[reach] ** 2 - np.clip(cut - h[reach], 0, None) ** 2, 0, None))
    return (layer,) + _largest_gap(x[reach] - half, x[reach] + half, x0, period)


def touching_period(x, y, r):
    """The smallest horizontal period at which no disk overlaps an image (shifted by the period along
    x) of another [m]: the images of the packing's two sides just touch. Only disks within 4 largest
    diameters of the left and right extremes are compared."""
    dmax = 2 * r.max()
    left, right = x < x.min() + 4 * dmax, x > x.max() - 4 * dmax
    xa, ya, ra = x[left][:, None], y[left][:, None], r[left][:, None]
    xb, yb, rb = x[right][None, :], y[right][None, :], r[right][None, :]
    s2, dy2 = (ra + rb) ** 2, (yb - ya) ** 2
    level = dy2 < s2
    return float(np.max(np.where(level, xb - xa + np.sqrt(np.where(level, s2 - dy2, 0)), -np.inf)))


# ---- driven layers that hold: no free disk passes through one -------------------------------------------------------

LAYER_HOLD_FRACTION = 0.9   # a gap in a driven layer at least this fraction of the smallest free disk's diameter wide is
                            # a passage (to squeeze through one 10 % narrower, a disk needs a contact force about 14 times
                            # the mean one at 100 kPa with E = 1e8 Pa); the studies' compacted packings (N = 200 to
                            # 16000) leave at most 0.81 (N = 16000, seed 2), their packings of their own 0.19 and 1.24
                            # (bidisperse.csv's top: its small disks pass, one of its large ones closes it)
JOIN_FRACTION = 0.5         # hold_layer closes a layer with at most this many free disks per layer disk


def _layer_edges(x, y, r, period, cap):
    """The pairs of disks whose surfaces are less than `cap` [m] apart, the disks repeating with `period` along x:
    arrays a, b, s, gap: disk b shifted by s periods (-1, 0 or 1) is that near disk a, gap its surface distance [m]."""
    from scipy.spatial import cKDTree
    n = len(x)
    X, Y = np.concatenate([x, x - period, x + period]), np.tile(y, 3)
    pairs = cKDTree(np.column_stack([X, Y])).query_pairs(2 * float(r.max()) + cap, output_type='ndarray')
    if not len(pairs):
        return (np.zeros(0, int),) * 3 + (np.zeros(0),)
    a, b = pairs[:, 0], pairs[:, 1]
    keep = (a < n) | (b < n)  # a pair of two images is a pair of the originals too
    a, b = a[keep], b[keep]
    a, b = np.where(a >= n, b, a), np.where(a >= n, a, b)  # a an original
    s, b = np.array([0, -1, 1])[b // n], b % n
    gap = np.hypot(x[b] + s * period - x[a], y[b] - y[a]) - r[a] - r[b]
    near = gap < cap
    return a[near], b[near], s[near], gap[near]


def layer_opening(x, y, r, period, cap=None):
    """The widest disk that passes through a layer of disks (centres x, y, radii r [m], numpy arrays) repeating with
    `period` [m] along x, and where: (opening [m], (i, j)). A disk of diameter D is held when the disks whose surface
    gaps are below D form a chain that goes once around the period (its centre cannot get between two of them);
    `opening` is the smallest D for which such a chain exists, the widest gap along the best chain, between disks i
    and j (indices into x; j's image may be the neighbour). (inf, None) when the gaps below `cap` [m] (default two
    largest diameters) form no such chain. Kruskal's order with a union-find that keeps each disk's period offset."""
    x, y, r = (np.asarray(a, dtype=float) for a in (x, y, r))
    if not len(x):
        return float('inf'), None
    cap = 4 * float(r.max()) if cap is None else cap
    a, b, s, gap = _layer_edges(x, y, r, period, cap)
    parent, offset = np.arange(len(x)), np.zeros(len(x), dtype=int)  # offset: periods between a disk and its parent

    def find(i):
        path = []
        while parent[i] != i:
            path.append(i)
            i = parent[i]
        total = 0
        for p in reversed(path):  # compressed: each on the path points to the root, with its offset to it
            total += offset[p]
            offset[p], parent[p] = total, i
        return i
    for k in np.argsort(gap, kind='stable'):
        i, j, shift = int(a[k]), int(b[k]), int(s[k])
        ri, rj = find(i), find(j)
        oi, oj = (offset[i] if i != ri else 0), (offset[j] if j != rj else 0)
        if ri == rj:
            if oj != oi + shift:  # j reached once more, a period further: the chain goes around
                return max(0.0, float(gap[k])), (i, j)
        else:
            parent[rj], offset[rj] = ri, oi + shift - oj
    return float('inf'), None


def hold_layer(x, y, r, layer, free, period, side, fraction=LAYER_HOLD_FRACTION):
    """Makes the driven layer `layer` (indices into the disks x, y, r [m]) impermeable to the free disks `free`
    (indices): a passage is a gap at least `fraction` of the smallest free disk's diameter wide (layer_opening).
    When the layer has one, the fewest free disks next to it that close every passage join it (closing_disks), at
    most JOIN_FRACTION per layer disk. `side` 'top' or 'bottom': the layer's side of the packing. Pure numpy. Returns dict(holds, opening, pair, x (the widest remaining gap's middle [m]),
    opening0, pair0, x0 (before any joined), limit [m], joined (the indices that joined), layer (the layer's
    indices now))."""
    x, y, r = (np.asarray(a, dtype=float) for a in (x, y, r))
    layer, free = [int(i) for i in layer], [int(i) for i in free]
    dmax = 2 * float(r.max())
    limit = fraction * 2 * float(r[free].min()) if free else float('inf')

    def opening(ids):
        ids = np.asarray(ids)
        g, pair = layer_opening(x[ids], y[ids], r[ids], period, cap=max(2 * dmax, 2 * limit))
        return g, (None if pair is None else (int(ids[pair[0]]), int(ids[pair[1]])))

    def middle(pair):
        if pair is None:
            return float('nan')
        i, j = pair
        return float(x[i] + 0.5 * ((x[j] - x[i] + 0.5 * period) % period - 0.5 * period))
    g, pair = opening(layer)
    out = dict(opening0=g, pair0=pair, x0=middle(pair), limit=limit, joined=[])
    if g >= limit and free:
        joined = closing_disks(x, y, r, layer, free, period, side, limit)
        if joined and len(joined) <= JOIN_FRACTION * len(layer):
            layer = layer + joined
            g, pair = opening(layer)
            out['joined'] = joined
    out.update(holds=g < limit, opening=g, pair=pair, x=middle(pair), layer=layer)
    return out


def closing_disks(x, y, r, layer, free, period, side, limit):
    """The fewest free disks (indices, from `free`; those whose centres lie less than a largest diameter beyond the
    deepest centre of the `side` driven layer, indices `layer`) that, joining it, make a chain of disks with gaps
    below `limit` [m] going once around the period (layer_opening's chain), the disks nearest the layer's edge of
    equal chains; [] when the layer has such a chain already, None when none does. A cheapest-path search (Dijkstra) over the disks' period copies,
    a joined disk costing 1, a layer disk nothing, from one disk of each piece of the layer to its copy one period
    away."""
    import heapq
    x, y, r = (np.asarray(a, dtype=float) for a in (x, y, r))
    inward = y if side == 'top' else -y  # larger: nearer the layer's edge
    dmax = 2 * float(r.max())
    edge, deep = float(inward[layer].max()), float(inward[layer].min())
    nodes = list(layer) + [k for k in free if inward[k] > deep - dmax]
    nl = len(layer)
    cost = [0.0] * nl + [1.0 + 1e-3 * (edge - inward[k]) / dmax for k in nodes[nl:]]  # the nearer, the cheaper
    a, b, s, _ = _layer_edges(x[nodes], y[nodes], r[nodes], period, limit)
    adj = [[] for _ in nodes]
    for i, j, sh in zip(a.tolist(), b.tolist(), s.tolist()):
        adj[i].append((j, sh))
        adj[j].append((i, -sh))
    piece = list(range(nl))  # the layer's pieces (union-find over its own edges): one source each

    def root(i):
        while piece[i] != i:
            piece[i] = piece[piece[i]]
            i = piece[i]
        return i
    for i, j in zip(a.tolist(), b.tolist()):
        if i < nl and j < nl:
            piece[root(i)] = root(j)
    best, best_cost = None, float('inf')
    for src in sorted({root(i) for i in range(nl)}):
        dist, prev, heap = {(src, 0): 0.0}, {}, [(0.0, src, 0)]
        while heap:
            d, u, lift = heapq.heappop(heap)
            if d >= best_cost:
                break
            if d > dist[(u, lift)]:
                continue
            if u == src and lift:  # back at the source, a period away: a chain around
                best, best_cost = (src, prev, (u, lift)), d
                break
            for v, sh in adj[u]:
                state = (v, lift + sh)
                if abs(state[1]) > 2:
                    continue
                nd = d + cost[v]
                if nd < dist.get(state, float('inf')):
                    dist[state], prev[state] = nd, (u, lift)
                    heapq.heappush(heap, (nd, v, state[1]))
    if best is None:
        return None
    src, prev, state = best
    joined = []
    while state != (src, 0):
        if state[0] >= nl and nodes[state[0]] not in joined:
            joined.append(nodes[state[0]])
        state = prev[state]
    return sorted(joined)


def holding_depth(x, y, r, period, side, depth, lo, hi, step_in_radii=0.5):
    """The layer depth in mean radii, deeper than `depth` [m] by steps of `step_in_radii`, at which the `side`
    driven layer holds (hold_layer, free disks joining it included), the layers cut as shear_box.cut_layers cuts
    them from a cell spanning lo to hi [m] in y; None when none does before the two layers take half the height."""
    rmean = float(np.mean(r))
    for k in range(1, 1000):
        d = depth + k * step_in_radii * rmean
        if 4 * d > hi - lo:
            return None
        top, bottom = y >= hi - d, y < lo + d
        layer = top if side == 'top' else bottom
        if hold_layer(x, y, r, np.flatnonzero(layer), np.flatnonzero(~top & ~bottom), period, side)['holds']:
            return d / rmean
    return None


def leak_message(source, side, held, between, tail):
    """One line: the `side` driven layer lets free disks through (hold_layer's result `held`: its remaining opening;
    `between` names the gap's two disks, e.g. 'rows 12 and 40', or is ''), then `tail` (what was tried, how to go on)."""
    g, d = held['opening'], held['limit'] / LAYER_HOLD_FRACTION
    size = 'a gap of %.3g m, %.2f times' % (g, g / d) if np.isfinite(g) else 'a gap wider than two largest diameters, more than'
    return ('%s: the %s driven layer lets free disks through: %sat x = %.6g m it leaves %s the smallest free disk\'s '
            'diameter (%.3g m; gaps from %g of it are passages); %s'
            % (source, side, 'between %s ' % between if between else '', held['x'], size, d, LAYER_HOLD_FRACTION, tail))


def deeper_hint(deeper):
    """The end of a leak_message: the layer depth that holds (holding_depth's, mean radii, or None)."""
    return 'a deeper layer holds: layerDepthInRadii=%g' % deeper if deeper else 'no deeper layer holds either'


EDGE = 1e-3  # load_packing's cell edges lie this many mean radii beyond the extreme centres


def load_packing(path, young=1e8, friction=0.5, density=2600.0, tolerance_in_radii=0.3, layer_depth_in_radii=3.0,
                 level=True):
    """Starts the box from a user's packing (read_packing) instead of compact_periodic: the disks are put
    into a periodic cell whose width is the packing's own period (touching_period) and whose height spans
    the packing, so that build() cuts the driven layers and the sides from the packing itself; the
    weak-periodic and walls set-ups can then run on it (not periodicCell: the packing is not periodic in
    height). Materials as in compact_periodic. Returns the dict compact_periodic returns (pressure NaN:
    the packing's own stress is unknown, iters 0). tolerance_in_radii, layer_depth_in_radii: the box's, for
    read_packing's checks; level: read_packing's (cut a top or bottom flat, or refuse it)."""
    x, y, r = read_packing(path, tolerance_in_radii=tolerance_in_radii, layer_depth_in_radii=layer_depth_in_radii,
                           level=level)
    period = touching_period(x, y, r)
    # the cell's top and bottom edges just beyond the extreme centres: the driven layers are the centres within
    # the layer depth of the top-most and bottom-most ones (an edge a radius further out left layers one row thin)
    x0, y0 = x.min(), y.min() - EDGE * r.mean()
    if (x - x0).max() >= period:
        raise ValueError('packing %s: a disk lies more than one period (%g m) right of the left-most one; the packing '
                         'has no straight left and right sides' % (path, period))
    height = y.max() + EDGE * r.mean() - y0
    O.reset()
    mat = O.materials.append(FrictMat(young=young, poisson=0.3, density=density, frictionAngle=math.atan(friction), label='grains'))
    O.periodic = True
    O.cell.setBox(period, height, 10 * r.max())
    ids = []
    for xi, yi, ri in zip(x - x0, y - y0, r):
        b = utils.sphere((xi, yi, 0), ri, material=mat)
        b.state.blockedDOFs = FREE_DOFS
        ids.append(O.bodies.append(b))
    rmean = float(r.mean())
    solid = float(np.sum(np.pi * r ** 2) / (period * (y.max() - y.min() + 2 * rmean)))
    return dict(ids=ids, pressure=float('nan'), solidFraction=solid, width=period, height=height, iters=0,
                thickness=2 * rmean, packing=os.path.abspath(path))

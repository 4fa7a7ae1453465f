"""Packings for the shear box and the biaxial test: isotropic compaction in YADE's periodic cell, or a packing of
one's own read from CSV; and the run control the drivers share (stopping the loop between steps).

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

    import __main__
    __main__._shear_box_compaction = control
    O.engines = O.engines + [PyRunner(command='_shear_box_compaction()', iterPeriod=chunk, initRun=True)]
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


def read_packing(path, min_disks=50):
    """A user's 2D packing from a CSV file with columns x, y, r [m] (more columns are ignored; a z column,
    if present, must be constant). Returns numpy arrays x, y, r. ValueError, naming the problem, for a
    missing file or column, fewer than min_disks disks, non-finite values, radii <= 0 or a 3D packing."""
    import csv
    try:
        with open(path, newline='') as f:
            rows = list(csv.DictReader(line for line in f if not line.lstrip().startswith('#')))
    except OSError as e:
        raise ValueError('packing %s: cannot be read (%s)' % (path, e.strerror))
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
        raise ValueError('packing %s: row %d (and %d more) has a NaN or infinite value' % (path, int(np.argmax(bad)) + 2, int(bad.sum()) - 1))
    if (cols['r'] <= 0).any():
        raise ValueError('packing %s: row %d has a radius <= 0' % (path, int(np.argmax(cols['r'] <= 0)) + 2))
    if 'z' in cols and np.ptp(cols['z']) > 0.5 * cols['r'].min():
        raise ValueError('packing %s: not 2D: z ranges over %g m, more than half the smallest radius' % (path, np.ptp(cols['z'])))
    return cols['x'], cols['y'], cols['r']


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


def load_packing(path, young=1e8, friction=0.5, density=2600.0):
    """Starts the box from a user's packing (read_packing) instead of compact_periodic: the disks are put
    into a periodic cell whose width is the packing's own period (touching_period) and whose height spans
    the packing, so that build() cuts the driven layers and the sides from the packing itself; the
    weak-periodic and walls set-ups can then run on it (not periodicCell: the packing is not periodic in
    height). Materials as in compact_periodic. Returns the dict compact_periodic returns (pressure NaN:
    the packing's own stress is unknown, iters 0)."""
    x, y, r = read_packing(path)
    period = touching_period(x, y, r)
    x0, y0 = x.min(), y.min() - r.max()
    if (x - x0).max() >= period:
        raise ValueError('packing %s: a disk lies more than one period (%g m) right of the left-most one; the packing '
                         'has no straight left and right sides' % (path, period))
    height = y.max() + r.max() - y0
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

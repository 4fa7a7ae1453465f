"""Packings of the study's own making, poured under gravity into YADE's periodic cell (periodic in x) onto a rigid floor
and settled, the N lowest disks kept: studies/make_packings.py is the command line, whose --help says what it writes.
Runs in YADE (scripts/yade-ext), units SI."""
import math
import os
import time

import numpy as np
from yade import O, utils
from yade.wrapper import (ForceResetter, InsertionSortCollider, Bo1_Sphere_Aabb, InteractionLoop,
                          Ig2_Sphere_Sphere_ScGeom, Ip2_FrictMat_FrictMat_FrictPhys,
                          Law2_ScGeom_FrictPhys_CundallStrack, NewtonIntegrator, FrictMat, PyRunner)

from dem import measure, packing, runners

GRAVITY = 9.81         # [m/s2]
ENERGY_RATIO = 1e-6    # settled: kinetic energy below this fraction of the potential energy scale


def uniform_radii(n, rng, radius=1e-3, rel_fuzz=0.3):
    """n radii uniform in radius * (1 +- rel_fuzz) [m]."""
    return radius * (1 + rel_fuzz * (2 * rng.random(n) - 1))


def bidisperse_radii(n, rng, small=0.7e-3, large=1.4e-3):
    """n radii [m], half `small` and half `large` (n odd: one more small one), in random order."""
    r = np.where(np.arange(n) < (n + 1) // 2, small, large)
    return rng.permutation(r)


def periodic_cloud(r, width, y0, fraction, rng, tries=5000):
    """Centres x in [0, width), y >= y0 + r [m] for disks of radii r, none overlapping another, nor any image of
    another shifted by the width along x; random sequential placement, largest first, in a band of height
    sum(pi r^2) / (fraction * width) above y0. Returns (x, y, top of the band)."""
    height = np.sum(np.pi * r ** 2) / (fraction * width)
    x, y = np.empty(len(r)), np.empty(len(r))
    order = np.argsort(-r, kind='stable')
    for k, i in enumerate(order):
        placed = order[:k]
        for _ in range(tries):
            xi, yi = rng.random() * width, y0 + r[i] + rng.random() * (height - 2 * r[i])
            dx = (x[placed] - xi + 0.5 * width) % width - 0.5 * width
            if np.all(dx ** 2 + (y[placed] - yi) ** 2 >= (r[placed] + r[i]) ** 2):
                break
        else:
            raise RuntimeError('no room for disk %d of %d in the pouring band (solid fraction %g): lower it' % (k, len(r), fraction))
        x[i], y[i] = xi, yi
    return x, y, y0 + height


def settle(r, width_in_diameters=20.0, young=1e8, density=2600.0, friction=0.5, damping=0.3, seed=1,
           cloud_fraction=0.5, max_steps=2000000, verbose=True):
    """Pours the disks of radii r [m] into YADE's periodic cell of width width_in_diameters mean diameters
    (periodic in x; the cell's height far above the pile, so nothing touches through its top and bottom) onto a
    floor of fixed touching disks (radius about the smallest radius, spanning the width exactly) and settles
    them under gravity GRAVITY with NewtonIntegrator's damping, until the kinetic energy (translation and
    rotation, utils.kineticEnergy) is below ENERGY_RATIO of the potential energy scale, the disks' weight
    times their mean centre height above the floor's top (after the pour has started moving, three
    checks 200 steps apart in a row). Materials FrictMat (young [Pa], Poisson 0.3, density [kg/m3], friction
    coefficient). Returns dict(x, y, r (the poured disks, wrapped into the cell, y from the floor's top) [m],
    width [m], steps, dt, time [s], mass [kg], kinetic, potential [J], floorRadius [m], nFloor, cloudFraction)."""
    rng = np.random.default_rng(seed)
    r = np.asarray(r, dtype=float)
    rmean, rmin, rmax = r.mean(), r.min(), r.max()
    width = width_in_diameters * 2 * rmean
    n_floor = int(round(width / (2 * rmin)))
    rf = width / (2 * n_floor)
    floor_top = 2 * rf
    x, y, top = periodic_cloud(r, width, floor_top, cloud_fraction, rng)
    O.reset()
    mat = O.materials.append(FrictMat(young=young, poisson=0.3, density=density, frictionAngle=math.atan(friction), label='grains'))
    O.periodic = True
    O.cell.setBox(width, top + 6 * rmax, 10 * rmax)
    for k in range(n_floor):  # the floor: fixed, touching, spanning the period exactly
        O.bodies.append(utils.sphere((rf * (2 * k + 1), rf, 0), rf, material=mat, fixed=True))
    ids = []
    for xi, yi, ri in zip(x, y, r):
        b = utils.sphere((xi, yi, 0), ri, material=mat)
        b.state.blockedDOFs = packing.FREE_DOFS
        ids.append(O.bodies.append(b))
    mass = sum(O.bodies[i].state.mass for i in ids)
    ctl = dict(moving=False, calm=0, kinetic=0.0, potential=0.0)

    def check():
        ke = utils.kineticEnergy()
        pe = GRAVITY * sum(O.bodies[i].state.mass * (O.bodies[i].state.pos[1] - floor_top) for i in ids)
        ctl.update(kinetic=ke, potential=pe)
        ctl['moving'] = ctl['moving'] or ke > 1e-3 * pe
        ctl['calm'] = ctl['calm'] + 1 if ctl['moving'] and ke < ENERGY_RATIO * pe else 0
        if verbose and O.iter % 20000 < 200:
            print('settling: %d steps, t = %.3f s, kinetic/potential = %.2e' % (O.iter, O.time, ke / pe), flush=True)
        if ctl['calm'] >= 3:
            packing.stop_after_this_step()

    O.engines = [
        ForceResetter(),
        InsertionSortCollider([Bo1_Sphere_Aabb()]),
        InteractionLoop([Ig2_Sphere_Sphere_ScGeom()], [Ip2_FrictMat_FrictMat_FrictPhys()],
                        [Law2_ScGeom_FrictPhys_CundallStrack()]),
        NewtonIntegrator(damping=damping, gravity=(0, -GRAVITY, 0), label='newton'),
        PyRunner(command=runners.command(check), iterPeriod=200, label='settled'),
    ]
    O.dt = 0.5 * utils.PWaveTimeStep()
    packing.run_to_stop(max_steps)
    if ctl['calm'] < 3:
        raise RuntimeError('the disks did not settle in %d steps (kinetic/potential energy %.2e)'
                           % (max_steps, ctl['kinetic'] / ctl['potential']))
    pos = np.array([tuple(O.cell.wrap(O.bodies[i].state.pos)) for i in ids])
    return dict(x=pos[:, 0], y=pos[:, 1] - floor_top, r=r, width=width, steps=O.iter, time=O.time, mass=mass,
                kinetic=ctl['kinetic'], potential=ctl['potential'], floorRadius=rf, nFloor=n_floor, dt=O.dt,
                cloudFraction=cloud_fraction)


def write(path, x, y, r, comment):
    """Disks as CSV x, y, r [m] with '#' comment lines."""
    with open(path, 'w') as f:
        f.write(''.join('# %s\n' % line for line in comment))
        f.write('x,y,r\n')
        f.write(''.join('%.9g,%.9g,%.9g\n' % row for row in zip(x, y, r)))


PACKINGS = (  # name, radii, what they are
    ('gravity-settled', uniform_radii, 'radii uniform in 1 mm +- 30 %'),
    ('bidisperse', bidisperse_radii, 'a 50/50 mix (by number) of radii 0.7 mm and 1.4 mm'),
)
EXTRA = 0.25  # poured beyond N, as a fraction of N: the rough free surface is cut off, the N lowest disks are kept


def make(out_dir, quick=False, seed=1, verbose=True):
    """Writes both packings to out_dir: N (400; --quick 60) disks in a cell of 20 (8) mean diameters, cut from
    N * (1 + EXTRA) poured and settled ones: the N whose centres are lowest, so that the top is flat (a poured free
    surface is rough by about 6 mean radii, more than the box's driven layer is deep, and check_packing refuses it).
    Returns {name: dict(path, n, solidFraction, bulkSolidFraction, period, width, seconds, steps)}."""
    n, width_d = (60, 8.0) if quick else (400, 20.0)
    poured = int(round(n * (1 + EXTRA)))
    os.makedirs(out_dir, exist_ok=True)
    done = {}
    for name, radii, what in PACKINGS:
        t0 = time.process_time()
        s = settle(radii(poured, np.random.default_rng(seed)), width_in_diameters=width_d, seed=seed, verbose=verbose)
        seconds = time.process_time() - t0
        low = np.argsort(s['y'], kind='stable')
        keep = np.sort(low[:n])  # the n lowest, in the order they were poured
        x, y, r = s['x'][keep], s['y'][keep], s['r'][keep]
        cut = 0.5 * (s['y'][low[n - 1]] + s['y'][low[n]])
        sizes = ', '.join('%d of radius %.2g mm' % (c, 1e3 * v) for v, c in zip(*np.unique(r, return_counts=True))) \
            if len(np.unique(r)) <= 3 else 'radii %.3g to %.3g mm, mean %.4g mm' % (1e3 * r.min(), 1e3 * r.max(), 1e3 * r.mean())
        path = os.path.join(out_dir, name + '.csv')
        comment = ['%s: %d disks (%s), %s, settled under gravity in YADE\'s periodic cell (periodic in x, no side walls) '
                   'of width %.6g m (%g mean diameters) on a floor of %d fixed touching disks of radius %.4g m (not written; '
                   'y is measured from the top of the floor)' % (name, n, sizes, what, s['width'], width_d, s['nFloor'], s['floorRadius']),
                   'made by studies/make_packings.py (seed %d%s): %d disks poured, FrictMat young 1e8 Pa, Poisson 0.3, density '
                   '2600 kg/m3, friction 0.5, placed at random in a band at solid fraction %g above the floor, settled under '
                   'gravity %g m/s2 with NewtonIntegrator damping 0.3'
                   % (seed, ', --quick' if quick else '', poured, s['cloudFraction'], GRAVITY),
                   'settled after %d steps (dt %.3g s, %.3f s simulated): kinetic energy %.3g J < %g x the potential energy '
                   'scale %.3g J (weight times mean centre height above the floor)'
                   % (s['steps'], s['dt'], s['time'], s['kinetic'], ENERGY_RATIO, s['potential']),
                   'then the %d lowest disks kept, the %d whose centres lie above y = %.6g m removed (the rough free surface '
                   'cut off, a flat top for the box\'s driven layer)' % (n, poured - n, cut),
                   'columns: x, y [m] centres (wrapped into the cell), r [m] radius']
        write(path, x, y, r, comment)
        x, y, r = packing.read_packing(path)  # the box's refusals (check_packing)
        period = packing.touching_period(x, y, r)
        # as load_packing reports it: disk area over the period times the height of the centres plus a mean diameter
        solid = float(np.sum(np.pi * r ** 2) / (period * (y.max() - y.min() + 2 * r.mean())))
        h = y.max() - y.min()
        bulk = measure.band_solid_fraction(y, r, y.min() + 0.25 * h, y.max() - 0.25 * h, period)
        done[name] = dict(path=path, n=n, solidFraction=solid, bulkSolidFraction=bulk, period=period, width=s['width'],
                          seconds=seconds, steps=s['steps'])
        print('%s: %d disks, solid fraction %.3f (load_packing\'s: over the period x the centres\' height + a mean '
              'diameter; central half of the height %.3f), period %.6g m (cell width %.6g m), %d steps, %.0f s CPU -> %s'
              % (name, n, solid, bulk, period, s['width'], s['steps'], seconds, path), flush=True)
    return done

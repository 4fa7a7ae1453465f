"""Measurement (not a test): two packings of one's own, held out of every study, sheared in the weak box against
YADE's periodic cell: do the driven layers hold (no disk lost), and is the steady stress ratio the cell's?

Run:  scripts/yade-ext -n -x studies/benchmarks/held_out_packings.py [OUT] [--strain S] [--before DIR] [--jobs J]
      (OUT default /tmp/held-out-packings; strain default 10; jobs: runs at a time, default 2)
Makes into OUT/packings/:
  lattice.csv  a jittered lattice loose at its ends: 17 columns x 18 rows of a hexagonal lattice (pitch 2.05 mm),
               radii uniform in 1 mm +- 20 %, each disk of the two outermost rows at each end missing with
               probability 0.3, positions jittered by +- 0.1 pitch and then pushed apart until no two overlap by
               more than 0.2 % of the smaller radius (pure numpy, periodic in x with the lattice's width)
  rained.csv   600 disks (radii uniform in 1 mm +- 30 %) rained under gravity into a box with rigid walls (a floor
               and two sides, 20 mean diameters apart) from a band at solid fraction 0.35 whose top falls by 45 %
               of its mean height from the left wall to the right one, settled as studies/make_packings.py settles
               (damping 0.3, kinetic energy below 1e-6 of the potential energy scale): its top slopes across the
               width, by about 8 mean radii (the band's slope 0.15 left 2, 0.35 and 0.4 left 7, 0.5 left 12)
Then shears each with studies/run_shear_box.py (packing=FILE.csv, setup=weakPeriodic, coupling contact, I = 1e-2,
pressure 1e5 Pa) to strain S, and runs YADE's periodic cell (setup=periodicCell) at the same N (the disks the
weak run kept: the packing after read_packing cut it flat), seed 1, I and polydispersity; both again at I = 0.99e-2
and 1.01e-2 (SPREAD: the same physics, other trajectories), for the spread of one run's steady stress ratio. With --before DIR (a
copy of an older studies/ folder, e.g. `git archive COMMIT studies | tar -x -C DIR`), the weak runs are also made
with that code, for the rows 'before'. Also shears the committed studies/results/packings/bidisperse.csv (the
shear comparison's input) at this code, against the committed N = 400 cells of studies/results/shear-comparison,
beside that study's own run of it (the row 'committed').
Writes studies/benchmarks/held-out-packings-<YYYY-MM-DD>.txt: a header line (date, commit, machine), the lines the
runs printed about their packings and layers (levelling, holes, disks joining a layer), then a table (pandas reads
it with comment='#', sep=r'\\s+'), one row per run:
  packing, code (this, before or committed), setup, I (inertial number), N (disks in the run, layers included), joined (free disks that joined a
  driven layer), status (ok, degraded, failed, refused), strainReached, lost (free disks outside the layer at the end),
  maxLost (the most at any frame), tau/sigma (mean stress ratio over the second half of the strain reached),
  cell (the periodic cell's over the same window), vsCell [%]
Prints the table.
"""
import argparse
import glob
import json
import math
import os
import re
import subprocess
import sys
import time

import numpy as np
import pandas as pd
from scipy.spatial import cKDTree
from yade import O, utils
from yade.wrapper import (ForceResetter, InsertionSortCollider, Bo1_Sphere_Aabb, Bo1_Wall_Aabb, InteractionLoop,
                          Ig2_Sphere_Sphere_ScGeom, Ig2_Wall_Sphere_ScGeom, Ip2_FrictMat_FrictMat_FrictPhys,
                          Law2_ScGeom_FrictPhys_CundallStrack, NewtonIntegrator, FrictMat, PyRunner)

from dem import make_packings, packing, runners
from benchmarks import stamp

ROOT = stamp.ROOT
PREFIX = os.path.join(ROOT, 'build', 'prefix')
COMMITTED = os.path.join(ROOT, 'studies', 'results')
SPREAD = (0.0099, 0.0101)  # inertial numbers next to 1e-2: the same physics, other trajectories (one run's spread)


def jittered_lattice(columns=17, rows=18, pitch=2.05e-3, radius=1e-3, rel_fuzz=0.2, loose_rows=2, vacancy=0.3,
                     jitter=0.1, seed=1, iterations=5000):
    """x, y, r [m] of the lattice packing (module docstring) and its period [m]."""
    rng = np.random.default_rng(seed)
    j, i = np.mgrid[0:rows, 0:columns]
    x, y, jr = ((i + 0.5 * (j % 2)) * pitch).ravel(), (j * pitch * math.sqrt(3) / 2).ravel(), j.ravel()
    end = (jr < loose_rows) | (jr >= rows - loose_rows)
    keep = ~(end & (rng.random(x.size) < vacancy))
    x, y = x[keep], y[keep]
    n = x.size
    r = radius * (1 + rel_fuzz * (2 * rng.random(n) - 1))
    x = x + jitter * pitch * (2 * rng.random(n) - 1)
    y = y + jitter * pitch * (2 * rng.random(n) - 1)
    period = columns * pitch
    for _ in range(iterations):  # push overlapping pairs apart, each by half the overlap (Jacobi steps)
        X, Y = np.concatenate([x, x - period, x + period]), np.tile(y, 3)
        pairs = cKDTree(np.column_stack([X, Y])).query_pairs(2 * r.max(), output_type='ndarray')
        a, b = pairs[:, 0], pairs[:, 1]
        keep = (a < n) | (b < n)
        a, b = a[keep], b[keep]
        a, b = np.where(a >= n, b, a), np.where(a >= n, a, b)
        bb = b % n
        dx, dy = X[b] - x[a], Y[b] - y[a]
        d = np.hypot(dx, dy)
        over = r[a] + r[bb] - d
        m = over > 0.002 * np.minimum(r[a], r[bb])
        if not m.any():
            break
        a, bb, ux, uy, push = a[m], bb[m], dx[m] / d[m], dy[m] / d[m], 0.51 * over[m]
        mx, my = np.zeros(n), np.zeros(n)
        np.add.at(mx, a, -push * ux)
        np.add.at(my, a, -push * uy)
        np.add.at(mx, bb, push * ux)
        np.add.at(my, bb, push * uy)
        x, y = (x + mx) % period, y + my
    return x, y - y.min() + r.max(), r, period


def rain(n=600, width_in_diameters=20.0, radius=1e-3, rel_fuzz=0.3, slope=0.45, fraction=0.35, seed=1,
         max_steps=3000000):
    """x, y, r [m] of n disks rained under gravity into a box with a floor (y = 0) and two side walls
    width_in_diameters mean diameters apart from a band whose top falls by `slope` times its mean height from the left
    wall to the right one (module docstring), and the box's width [m]."""
    rng = np.random.default_rng(seed)
    r = make_packings.uniform_radii(n, rng, radius, rel_fuzz)
    width = width_in_diameters * 2 * radius
    height = np.sum(np.pi * r ** 2) / (fraction * width)  # the rain band's mean height
    x, y = np.full(n, np.nan), np.full(n, np.nan)
    for k in np.argsort(-r, kind='stable'):  # random sequential placement in the band, largest first
        placed = np.flatnonzero(~np.isnan(x))
        for _ in range(20000):
            xi = r[k] + rng.random() * (width - 2 * r[k])
            yi = r[k] + rng.random() * (height * (1 + slope * (0.5 - xi / width)) - 2 * r[k])
            if np.all((x[placed] - xi) ** 2 + (y[placed] - yi) ** 2 >= (r[placed] + r[k]) ** 2):
                break
        else:
            raise RuntimeError('no room for a disk in the rain band')
        x[k], y[k] = xi, yi
    O.reset()
    mat = O.materials.append(FrictMat(young=1e8, poisson=0.3, density=2600.0, frictionAngle=math.atan(0.5)))
    for pos, axis, sense in ((0.0, 1, 1), (0.0, 0, 1), (width, 0, -1)):
        O.bodies.append(utils.wall(pos, axis=axis, sense=sense, material=mat))
    ids = []
    for xi, yi, ri in zip(x, y, r):
        b = utils.sphere((xi, yi, 0), ri, material=mat)
        b.state.blockedDOFs = packing.FREE_DOFS
        ids.append(O.bodies.append(b))
    ctl = dict(moving=False, calm=0)

    def check():
        ke = utils.kineticEnergy()
        pe = make_packings.GRAVITY * sum(O.bodies[i].state.mass * O.bodies[i].state.pos[1] for i in ids)
        ctl['moving'] = ctl['moving'] or ke > 1e-3 * pe
        ctl['calm'] = ctl['calm'] + 1 if ctl['moving'] and ke < make_packings.ENERGY_RATIO * pe else 0
        if ctl['calm'] >= 3:
            packing.stop_after_this_step()
    O.engines = [ForceResetter(), InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Wall_Aabb()]),
                 InteractionLoop([Ig2_Sphere_Sphere_ScGeom(), Ig2_Wall_Sphere_ScGeom()], [Ip2_FrictMat_FrictMat_FrictPhys()],
                                 [Law2_ScGeom_FrictPhys_CundallStrack()]),
                 NewtonIntegrator(damping=0.3, gravity=(0, -make_packings.GRAVITY, 0)),
                 PyRunner(command=runners.command(check), iterPeriod=200)]
    O.dt = 0.5 * utils.PWaveTimeStep()
    packing.run_to_stop(max_steps)
    if ctl['calm'] < 3:
        raise RuntimeError('the rained disks did not settle in %d steps' % max_steps)
    pos = np.array([tuple(O.bodies[i].state.pos) for i in ids])
    return pos[:, 0], pos[:, 1], r, width


def top_slope(x, y, r, width, bins=5):
    """The rise of the packing's top from its right to its left fifth, in mean radii: the top-most centre per bin."""
    edges = np.linspace(x.min(), x.min() + width, bins + 1)
    tops = [y[(x >= a) & (x < b)].max() for a, b in zip(edges[:-1], edges[1:])]
    return (tops[0] - tops[-1]) / r.mean()


def shear_command(out, params, studies=None):
    """The command of one studies/run_shear_box.py run into `out`, with this code (studies None) or that of the
    studies/ folder `studies`, and the environment it needs."""
    studies = studies or os.path.join(ROOT, 'studies')
    env = dict(os.environ, YADE_PREFIX=PREFIX, PYTHONPATH=studies, OMP_NUM_THREADS='1')
    return [os.path.join(PREFIX, 'bin', 'yade-double'), '-n', '-x', os.path.join(studies, 'run_shear_box.py'), out] + \
        ['%s=%s' % kv for kv in params.items()], env


def run_all(jobs, todo):
    """Runs the (name, out, command, env) of `todo`, `jobs` at a time, each's output into out + '.log'."""
    running = []
    for name, out, cmd, env in todo:
        while len([p for p in running if p.poll() is None]) >= jobs:
            time.sleep(2)
        print('held-out: running', name, flush=True)
        running.append(subprocess.Popen(cmd, env=env, stdout=open(out + '.log', 'w'), stderr=subprocess.STDOUT,
                                        stdin=subprocess.DEVNULL))
    for p in running:
        p.wait()


def finished(out):
    """Whether the run into `out` has finished (its params.json written) or was refused (its log says so): an OUT
    used again runs only what is missing."""
    log = out + '.log'
    return os.path.exists(log) and (os.path.exists(os.path.join(out, 'params.json')) or 'shear-box: error' in open(log).read())


def result(out):
    """The row facts of one run folder: dict(N, status, strainReached, lost, maxLost, series)."""
    log = open(out + '.log').read() if os.path.exists(out + '.log') else ''
    if not os.path.exists(os.path.join(out, 'params.json')):
        return dict(N=np.nan, status='refused' if 'shear-box: error' in log else 'failed', strainReached=0.0, lost=np.nan,
                    maxLost=np.nan, series=None, joined=0)
    p = json.load(open(os.path.join(out, 'params.json')))
    s = pd.read_csv(os.path.join(out, 'series.csv'), comment='#')
    joined = sum(int(m) for m in re.findall(r'^shear box: .*: (\d+) free disks? next to the gap joined it', log, re.M))
    return dict(N=p['nParticles'], status=p.get('status', 'ok'), strainReached=float(s.strain.iloc[-1]),
                lost=int(s.nLost.iloc[-1]), maxLost=int(s.nLost.max()), series=s, joined=joined)


def window_mean(series, lo, hi):
    w = series[(series.strain >= lo) & (series.strain <= hi)]
    return float(w.stressRatio.mean()) if len(w) else float('nan')


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument('out', nargs='?', default='/tmp/held-out-packings')
    ap.add_argument('--strain', type=float, default=10.0)
    ap.add_argument('--before', default=None, help='an older studies/ folder: its weak runs too')
    ap.add_argument('--jobs', type=int, default=2)
    a = ap.parse_args(argv)
    folder = os.path.join(a.out, 'packings')
    os.makedirs(folder, exist_ok=True)
    notes = []
    lattice = os.path.join(folder, 'lattice.csv')
    if not os.path.exists(lattice):
        x, y, r, period = jittered_lattice()
        make_packings.write(lattice, x, y, r, ['jittered lattice, studies/benchmarks/held_out_packings.py', 'columns: x, y, r [m]'])
    rained = os.path.join(folder, 'rained.csv')
    if not os.path.exists(rained):
        x, y, r, width = rain()
        make_packings.write(rained, x, y, r, ['600 disks rained into a walled box of width %.6g m, '
                                              'studies/benchmarks/held_out_packings.py' % width, 'columns: x, y, r [m]'])
    for name, path in (('lattice', lattice), ('rained', rained)):
        x, y, r = np.loadtxt(path, delimiter=',', comments='#', skiprows=1 + sum(1 for l in open(path) if l.startswith('#')),
                             unpack=True)
        period = packing.touching_period(x, y, r)
        phi = np.sum(np.pi * r ** 2) / (period * (np.ptp(y) + 2 * r.mean()))
        notes.append('%s: %d disks, solid fraction %.3f (as load_packing computes it), period %.6g m, top rising by %.1f '
                     'mean radii from the right fifth to the left' % (name, len(r), phi, period, top_slope(x, y, r, period)))
        print(notes[-1], flush=True)
    common = dict(setup='weakPeriodic', inertial=0.01, strain=a.strain, records=int(20 * a.strain))
    weak = [('lattice', lattice, 0.2), ('rained', rained, 0.3),
            ('bidisperse', os.path.join(COMMITTED, 'packings', 'bidisperse.csv'), 0.3)]

    def folder_of(name, kind, inertial):
        return os.path.join(a.out, '%s-%s%s' % (name, kind, '' if inertial == 0.01 else '-I%g' % inertial))
    todo = []
    for name, path, _ in weak:
        for inertial in (0.01,) + (SPREAD if name != 'bidisperse' else ()):
            out = folder_of(name, 'weak', inertial)
            todo.append((out, out) + tuple(shear_command(out, dict(common, packing=path, inertial=inertial))))
        if a.before and name != 'bidisperse':
            out = folder_of(name, 'weak-before', 0.01)
            todo.append((out, out) + tuple(shear_command(out, dict(common, packing=path), os.path.join(a.before, 'studies'))))
    run_all(a.jobs, [t for t in todo if not finished(t[1])])
    cells = []
    for name, _, fuzz in weak[:2]:
        n = result(folder_of(name, 'weak', 0.01))['N']
        for inertial in (0.01,) + SPREAD:
            out = folder_of(name, 'cell', inertial)
            if np.isfinite(n):
                cells.append((out, out) + tuple(shear_command(out, dict(common, setup='periodicCell', nParticles=int(n), seed=1,
                                                                         polydispersity=fuzz, inertial=inertial))))
    run_all(a.jobs, [t for t in cells if not finished(t[1])])
    rows = []
    for name, _, _ in weak:
        for code, inertial in ([('this', 0.01)] + [('this', i) for i in SPREAD] + [('before', 0.01), ('committed', 0.01)]):
            out = folder_of(name, 'weak-before' if code == 'before' else 'weak', inertial)
            if code == 'committed':  # the shear comparison's own run of its bidisperse packing
                out = os.path.join(COMMITTED, 'shear-comparison', 'packings', 'bidisperse-weakContact')
                if name != 'bidisperse' or not os.path.exists(os.path.join(out, 'series.csv')):
                    continue
            elif not os.path.exists(out + '.log'):
                continue
            res = result(out)
            for line in (open(out + '.log') if os.path.exists(out + '.log') and inertial == 0.01 else []):
                if line.startswith(('packing ', 'shear box: ')) or 'shear-box: error' in line:
                    notes.append('%s (%s code): %s' % (name, code, line.strip().replace(a.out, 'OUT').replace(ROOT + '/', '')))
            lo, hi = 0.5 * res['strainReached'], res['strainReached']
            tau = window_mean(res['series'], lo, hi) if res['series'] is not None else float('nan')
            if res['series'] is None:  # refused or failed before its first frame: nothing to compare
                cell = float('nan')
            elif name == 'bidisperse':
                cell_runs = [pd.read_csv(f, comment='#') for f in
                             sorted(glob.glob(os.path.join(COMMITTED, 'shear-comparison', 'N400-I0.01', 'periodicCell-s*', 'series.csv')))]
                cell = float(np.mean([window_mean(c, lo, hi) for c in cell_runs])) if cell_runs else float('nan')
            else:
                c = result(folder_of(name, 'cell', inertial))
                cell = window_mean(c['series'], lo, hi) if c['series'] is not None else float('nan')
            rows.append(dict(packing=name, code=code, setup='weakPeriodic', I=inertial, N=res['N'], joined=res['joined'],
                             status=res['status'], strainReached=res['strainReached'], lost=res['lost'], maxLost=res['maxLost'],
                             tauOverSigma=tau, cell=cell, vsCell=100 * (tau / cell - 1)))
    for name, _, _ in weak[:2]:
        for inertial in (0.01,) + SPREAD:
            out = folder_of(name, 'cell', inertial)
            if os.path.exists(out + '.log'):
                res = result(out)
                lo, hi = 0.5 * res['strainReached'], res['strainReached']
                tau = window_mean(res['series'], lo, hi) if res['series'] is not None else float('nan')
                rows.append(dict(packing=name, code='this', setup='periodicCell', I=inertial, N=res['N'], joined=0,
                                 status=res['status'], strainReached=res['strainReached'], lost=res['lost'], maxLost=res['maxLost'],
                                 tauOverSigma=tau, cell=tau, vsCell=0.0))
    t = pd.DataFrame(rows)
    for name, _, _ in weak[:2]:  # one run's spread: the weak box against the cell at the three inertial numbers
        v = t[(t.packing == name) & (t.code == 'this') & (t.setup == 'weakPeriodic')].vsCell
        if len(v) > 1:
            notes.append('%s: the weak box against the cell at I = %s: %s %%, mean %.1f %%, standard deviation %.1f %%'
                         % (name, ', '.join('%g' % i for i in (0.01,) + SPREAD), ', '.join('%+.1f' % x for x in v), v.mean(), v.std()))
    ref = pd.read_csv(os.path.join(COMMITTED, 'shear-comparison', 'summary.csv'), comment='#')
    ref = ref[(ref.nParticles == 400) & (ref.inertial == 0.01) & (ref.quantity == 'stressRatio') & (ref.strainFrom == 2)
              & ref.packing.isna()]
    notes.append('reference, studies/results/shear-comparison/summary.csv, N = 400, I = 1e-2, strain 2-10: stress ratio %s'
                 % ', '.join('%s %.4f' % (s, m) for s, m in zip(ref.setup, ref['mean'])))
    head = ('# held-out packings in the weak box against the periodic cell, strain %g, I = 1e-2, 1e5 Pa; %s; commit %s; '
            'machine: %s%s\n' % (a.strain, time.strftime('%Y-%m-%d %H:%M'), stamp.commit(), stamp.machine(),
                                 '; before: the studies/ folder %s' % a.before if a.before else ''))
    table = t.to_string(index=False, float_format=lambda v: '%.4g' % v)
    text = head + ''.join('# %s\n' % n for n in notes) + table + '\n'
    path = os.path.join(ROOT, 'studies', 'benchmarks', 'held-out-packings-%s.txt' % time.strftime('%Y-%m-%d'))
    with open(path, 'w') as f:
        f.write(text)
    print(text + 'wrote ' + path, flush=True)


main(sys.argv[1:])

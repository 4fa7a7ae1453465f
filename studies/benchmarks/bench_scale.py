"""Benchmark (not a test): the engines' share of a shear-box step at large N, and the weak box against the cell.

Run:  scripts/yade-ext -j THREADS -n -x studies/benchmarks/bench_scale.py [--moved] [K ...]   (default K = 1 2 3 5)
One packing of 2000 disks is compacted in YADE's periodic cell (seed 1) and tiled K x K times in a cell K times
as wide and high: N = 2000 K^2 (2000, 8000, 18000 and 50000 disks), a periodic packing again (its structure
repeats, which does not matter for a cost). The weak box (contacts across the seam, identifier every 100 steps)
gets a BoundaryPressure with pressure 0 on its left and right segments, which costs what a real one costs and
changes nothing. It is sheared at I = 1e-2 for a warm-up, then timed with YADE's engine timing, giving each
engine's share of the step. The periodic cell on the same packing is timed the same way. Both run the same steps
per unit strain (same dt and shear rate), so CPU time per step compares cost per strain. Threads: YADE's -j
(OpenMP); the table says how many ran. --moved: the weak box is identified when its contour has deformed
(shear_box.MOVED: 10 % of the boundary disks moved against their contour neighbour, every 1000 steps at the longest) instead of
every 100 steps, and each pass is at least 3000 steps long, so that it spans several identifications.
Prints a table, asserts nothing.
"""
import math
import os
import sys
import time

from yade import O, utils
from yade.wrapper import BoundaryPressure
import yade.config

from dem import shear_box

from dem import packing

OURS = ('boundary', 'weak', 'pressure')


BASE = 2000


def tile(k):
    """The base packing (compacted once, kept with O.saveTmp) tiled k x k; returns compact_periodic's dict for it."""
    O.loadTmp('base')
    base = dict(BASE_COMP)
    w, h, zsize = O.cell.hSize[0, 0], O.cell.hSize[1, 1], O.cell.hSize[2, 2]
    if k > 1:
        disks = [(b.state.pos, b.shape.radius, b.material) for b in O.bodies]
        O.bodies.clear()
        O.interactions.clear()
        O.cell.setBox(k * w, k * h, zsize)
        for i in range(k):
            for j in range(k):
                for p, r, m in disks:
                    b = utils.sphere((p[0] + i * w, p[1] + j * h, p[2]), r, material=m)
                    b.state.blockedDOFs = shear_box.FREE_DOFS
                    O.bodies.append(b)
    base.update(ids=[b.id for b in O.bodies], width=k * w, height=k * h)
    return base


def build(k, setup):
    comp = tile(k)
    gd = 1e-2 / (2e-3 * math.sqrt(2600 / 1e5))
    O.dt = 0.5 * utils.PWaveTimeStep()
    shear_box.build(setup, comp['ids'], comp, gd, normal_stress=1e5, coupling='contact', **(shear_box.MOVED if MOVED else {}))
    if setup == 'weakPeriodic':
        bi = shear_box.engine('boundary')
        bp = BoundaryPressure(identifier=bi, pressure=0.0, thickness=comp['thickness'], segments=['left', 'right'],
                              label='pressure')
        k = [e.label for e in O.engines].index('weak')
        O.engines = O.engines[:k + 1] + [bp] + O.engines[k + 1:]


def timed(k, setup, steps):
    build(k, setup)
    O.run(max(500, steps // 5), True)  # warm-up: contacts across the seam formed, collider settled
    O.timingEnabled = True
    for e in O.engines:
        e.execTime, e.execCount = 0, 0
    bi = shear_box.engine('boundary') if setup == 'weakPeriodic' else None
    n0 = bi.nIdentify if bi else 0
    c0, t0 = time.process_time(), time.time()
    O.run(steps, True)
    cpu, wall = time.process_time() - c0, time.time() - t0
    O.timingEnabled = False
    total = sum(e.execTime for e in O.engines)
    shares = {e.label: 100.0 * e.execTime / total for e in O.engines if e.label in OURS}
    return dict(wall=wall / steps, cpu=cpu / steps, shares=shares, identified=(bi.nIdentify - n0) if bi else 0, steps=steps, ring=len(shear_box.engine('weak').leftLayer)
                if setup == 'weakPeriodic' else 0)


def main(ks):
    global BASE_COMP
    BASE_COMP = packing.compact_periodic(BASE, seed=1, verbose=False)
    O.saveTmp('base')
    threads = O.numThreads
    from dem import gitinfo  # studies/ is on the path under scripts/yade-ext
    commit = gitinfo.head(short=True)
    cpu = [l.split(':', 1)[1].strip() for l in open('/proc/cpuinfo') if l.startswith('model name')]
    print('# shear box at scale: engine shares of the step and the weak box against the periodic cell; commit %s; %s; '
          'YADE %s; %d thread(s) (YADE -j); machine %d cores, %s%s'
          % (commit, time.strftime('%Y-%m-%d %H:%M'), yade.config.version, threads, len(cpu), cpu[0] if cpu else '?',
             '; weak box identified when its contour has deformed (shear_box.MOVED)' if MOVED else ''))
    print('%7s %14s %14s %12s %12s %12s %12s %12s %16s' % ('N', 'weak us/step', 'cell us/step', 'weak/cell', 'identifier',
                                                          'weak engine', 'pressure', 'layer disks', 'identified/steps'))
    for k in ks:
        n = BASE * k * k
        steps = max(3000 if MOVED else 300, int(4e6 / n))
        w = timed(k, 'weakPeriodic', steps)
        c = timed(k, 'periodicCell', steps)
        s = w['shares']
        print('%7d %14.0f %14.0f %11.2fx %11.2f%% %11.2f%% %11.2f%% %12d %16s' % (
            n, 1e6 * w['wall'], 1e6 * c['wall'], w['wall'] / c['wall'], s.get('boundary', float('nan')),
            s.get('weak', float('nan')), s.get('pressure', float('nan')), w['ring'], '%d/%d' % (w['identified'], w['steps'])), flush=True)
    print('# shares: YADE engine timing (execTime) over the whole step; us/step: wall time per step in the timed pass')


MOVED = '--moved' in sys.argv[1:]
main([int(a) for a in sys.argv[1:] if a != '--moved'] or [1, 2, 3, 5])

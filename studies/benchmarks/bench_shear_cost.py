"""Benchmark (not a test): CPU cost per unit shear strain of each shear set-up, against YADE's periodic cell.

Run:  scripts/yade-ext [-jT] -n -x studies/benchmarks/bench_shear_cost.py [N ...]   (default N = 400 1600; T threads, default 1)
For each N: one compacted packing (seed 1); each set-up is built on it and sheared (I = 1e-2, normal
stress servo) for a warm-up, then timed over `steps` steps with no recording. All set-ups run the same
number of steps per unit strain (same dt and shear rate), so CPU per step is cost per strain. The set-ups
are timed in turn, twice, in one process; the table gives the mean of the two and the ratio to the cell,
and the share of the step that the engines of this project take (YADE's engine timing, a separate pass).
The weak box with contacts is timed twice: identified every 100 steps (shear_box's default) and identified when
its contour has deformed (shear_box.MOVED, 'contact moved'); the timed steps span several of its identifications.
Prints a table, asserts nothing.
"""
import math
import sys
import time

from yade import O, utils
import yade.config

from dem import shear_box

from dem import packing

# the weak box with contacts twice: identified every 100 steps (the default), and identified when its contour has
# deformed (shear_box.MOVED: 10 % of the boundary disks moved against their contour neighbour, every 1000 steps at the longest)
SETUPS = [('periodicCell', 'velocity'), ('weakPeriodic', 'contact'), ('weakPeriodic', 'contact moved'), ('weakPeriodic', 'velocity'),
          ('walls', 'velocity')]


def build(n, setup, coupling):
    comp = packing.compact_periodic(n, seed=1, verbose=False)
    gd = 1e-2 / (2e-3 * math.sqrt(2600 / 1e5))
    O.dt = 0.5 * utils.PWaveTimeStep()
    extra = shear_box.MOVED if coupling.endswith(' moved') else {}
    coupling = coupling.split()[0]
    shear_box.build(setup, comp['ids'], comp, gd, normal_stress=1e5, coupling=coupling, vertical=coupling == 'velocity', **extra)
    return gd


def timed(n, setup, coupling, steps):
    gd = build(n, setup, coupling)
    O.run(1000, True)
    t0 = time.process_time()
    O.run(steps, True)
    cpu = time.process_time() - t0
    return cpu / steps, cpu / steps / (gd * O.dt)


def shares(n, setup, coupling, steps):
    build(n, setup, coupling)
    O.run(1000, True)
    O.timingEnabled = True
    for e in O.engines:
        e.execTime = 0
    O.run(steps, True)
    O.timingEnabled = False
    total = sum(e.execTime for e in O.engines)
    ours = {e.label: 100.0 * e.execTime / total for e in O.engines if e.label in ('boundary', 'weak')}
    return ours


def main(ns):
    threads = O.numThreads
    print('# CPU cost per unit shear strain, shear box set-ups against the periodic cell; %s; YADE %s; %s'
          % (time.strftime('%Y-%m-%d %H:%M'), yade.config.version, 'one thread' if threads == 1 else
             '%d threads (CPU time summed over them)' % threads))
    print('%6s %-28s %14s %16s %10s %12s %12s' % ('N', 'set-up', 'us per step', 'CPU s per strain', 'vs cell', 'identifier', 'weak engine'))
    for n in ns:
        steps = max(6000, int(2e6 / n))  # several identifications of the moved variant (every 1000 steps at the longest)
        res = {}
        for rep in range(2):
            for setup, coupling in SETUPS:
                res.setdefault((setup, coupling), []).append(timed(n, setup, coupling, steps))
        cell = sum(r[1] for r in res[('periodicCell', 'velocity')]) / 2
        for setup, coupling in SETUPS:
            per_step = sum(r[0] for r in res[(setup, coupling)]) / 2
            per_strain = sum(r[1] for r in res[(setup, coupling)]) / 2
            sh = shares(n, setup, coupling, steps) if setup == 'weakPeriodic' else {}
            name = setup + (' (%s)' % coupling if setup == 'weakPeriodic' else '')
            print('%6d %-28s %14.1f %16.2f %9.2fx %11s %11s' % (
                n, name, 1e6 * per_step, per_strain, per_strain / cell,
                '%.2f%%' % sh['boundary'] if 'boundary' in sh else '-', '%.2f%%' % sh['weak'] if 'weak' in sh else '-'), flush=True)


main([int(a) for a in sys.argv[1:]] or [400, 1600])

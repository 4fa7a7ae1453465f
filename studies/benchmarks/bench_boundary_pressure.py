"""Benchmark (not a test): the share of a 2D DEM step taken by BoundaryPressure and BoundaryIdentifier.

Run:  scripts/yade-ext -n -x studies/benchmarks/bench_boundary_pressure.py [N] [ITER_PERIOD]   (default 3000 50)
A free packing of N disks (radii 0.8-1 mm, staggered rows just apart) is loaded by a pressure of 1e5 Pa on its
whole contour and run 3000 steps to settle; then YADE's engine timing over 5000 steps gives each engine's share
of the step (the identifier re-identifies every ITER_PERIOD steps). Target: BoundaryPressure under 5 % of a
plain step at ITER_PERIOD 50, N = 3000. Prints a table, asserts nothing.
"""
import math
import random
import sys
import time

from yade import O, utils
from yade.wrapper import (Bo1_Sphere_Aabb, BoundaryIdentifier, BoundaryPressure, ForceResetter, FrictMat,
                          Ig2_Sphere_Sphere_ScGeom, InsertionSortCollider, InteractionLoop,
                          Ip2_FrictMat_FrictMat_FrictPhys, Law2_ScGeom_FrictPhys_CundallStrack, NewtonIntegrator)
import yade.config


def main(n, period):
    rng = random.Random(1)
    mat = O.materials.append(FrictMat(young=1e8, poisson=0.3, density=2600, frictionAngle=0.3))
    side = int(math.ceil(math.sqrt(n)))
    for k in range(n):
        i, j = k % side, k // side
        b = utils.sphere((2e-3 * i + 1e-3 * (j % 2), 1.8e-3 * j, 0), 1e-3 * rng.uniform(0.8, 1.0), material=mat)
        b.state.blockedDOFs = 'zXY'
        O.bodies.append(b)
    bi = BoundaryIdentifier(relativeTolerance=0.5, iterPeriod=period, initRun=True)
    bp = BoundaryPressure(identifier=bi, pressure=1e5, thickness=2e-3)
    O.engines = [ForceResetter(), InsertionSortCollider([Bo1_Sphere_Aabb()]),
                 InteractionLoop([Ig2_Sphere_Sphere_ScGeom()], [Ip2_FrictMat_FrictMat_FrictPhys()],
                                 [Law2_ScGeom_FrictPhys_CundallStrack()]),
                 bi, bp, NewtonIntegrator(damping=0.5)]
    O.dt = 0.5 * utils.PWaveTimeStep()
    O.run(3000, True)
    O.timingEnabled = True
    for e in O.engines:
        e.execTime, e.execCount = 0, 0
    steps = 5000
    t0 = time.time()
    O.run(steps, True)
    wall = time.time() - t0
    O.timingEnabled = False
    total = sum(e.execTime for e in O.engines)
    plain = sum(e.execTime for e in O.engines if e not in (bi, bp))
    from dem import gitinfo  # studies/ is on the path under scripts/yade-ext
    commit = gitinfo.head(short=True)
    cpu = [l.split(':', 1)[1].strip() for l in open('/proc/cpuinfo') if l.startswith('model name')]
    print('# commit %s; machine: %d cores, %s' % (commit, len(cpu), cpu[0] if cpu else '?'))
    print('# engine share of a 2D DEM step with a pressure on the contour; %s; YADE %s; N = %d disks, %d steps, one thread'
          % (time.strftime('%Y-%m-%d %H:%M'), yade.config.version, n, steps))
    print('# wall time per step %.1f us; identifier every %d steps: %d identifications, status %s, contour %d entries'
          % (1e6 * wall / steps, period, bi.execCount, bi.status, len(bi.boundary)))
    print('%-30s %12s %10s %10s %14s' % ('engine', 'time [ms]', 'calls', 'share', 'vs plain step'))
    for e in O.engines:
        print('%-30s %12.2f %10d %9.2f%% %13.2f%%' % (e.__class__.__name__, 1e-6 * e.execTime, e.execCount,
                                                    100.0 * e.execTime / total, 100.0 * e.execTime / plain))
    share = 100.0 * bp.execTime / plain
    print('# target: BoundaryPressure under 5 %% of a plain step (the step without the two engines) at iterPeriod 50, '
          'N = 3000: %.2f %%, %s' % (share, 'met' if share < 5 else 'not met'))


args = [int(a) for a in sys.argv[1:]]
main(args[0] if args else 3000, args[1] if len(args) > 1 else 50)

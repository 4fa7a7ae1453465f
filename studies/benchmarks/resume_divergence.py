"""Measurement (not a test): how far a resumed granular run drifts from an uninterrupted one.

Run:  scripts/yade-ext -n -x studies/benchmarks/resume_divergence.py
A 900-disk free packing with random initial velocities, compressed on its contour by BoundaryPressure
(iterPeriod 50), is run 2000 steps and saved; the uninterrupted run goes on for STEPS more steps, the saved scene
is loaded and run the same steps, and the largest position difference is printed after each block. The same is
done for the same disks without this project's engines, falling onto a floor under gravity (plain YADE), which shows the divergence is
YADE's own: after O.load its collider starts afresh, contacts are created and forces summed in another order,
and a granular packing amplifies that round-off exponentially. Prints a table, asserts nothing.
"""
import math
import os
import random
import tempfile
import time

from yade import O, utils
from yade.wrapper import (Bo1_Sphere_Aabb, Bo1_Wall_Aabb, Ig2_Wall_Sphere_ScGeom, BoundaryIdentifier, BoundaryPressure, ForceResetter, FrictMat,
                          Ig2_Sphere_Sphere_ScGeom, InsertionSortCollider, InteractionLoop,
                          Ip2_FrictMat_FrictMat_FrictPhys, Law2_ScGeom_FrictPhys_CundallStrack, NewtonIntegrator)
import yade.config

BLOCKS = [10, 100, 500, 1000, 2000]


def scene(with_engines):
    O.reset()
    rng = random.Random(1)
    mat = O.materials.append(FrictMat(young=1e8, poisson=0.3, density=2600, frictionAngle=0.3))
    for k in range(900):
        i, j = k % 30, k // 30
        b = utils.sphere((2e-3 * i + 1e-3 * (j % 2), 1.8e-3 * j, 0), 1e-3 * rng.uniform(0.8, 1.0), material=mat)
        b.state.blockedDOFs = 'zXY'
        b.state.vel = (rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05), 0)
        O.bodies.append(b)
    middle, gravity = [], (0, 0, 0)
    if not with_engines:  # contacts changing in plain YADE too: the packing falls onto a floor
        O.bodies.append(utils.wall(-1.5e-3, axis=1, material=mat))
        gravity = (0, -500.0, 0)
    else:
        bi = BoundaryIdentifier(relativeTolerance=0.5, iterPeriod=50, initRun=True)
        middle = [bi, BoundaryPressure(identifier=bi, pressure=1e5, thickness=2e-3)]
    O.engines = [ForceResetter(), InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Wall_Aabb()]),
                 InteractionLoop([Ig2_Sphere_Sphere_ScGeom(), Ig2_Wall_Sphere_ScGeom()], [Ip2_FrictMat_FrictMat_FrictPhys()],
                                 [Law2_ScGeom_FrictPhys_CundallStrack()])] + middle + [NewtonIntegrator(damping=0.0, gravity=gravity)]
    O.dt = 0.5 * utils.PWaveTimeStep()


def positions():
    return [tuple(b.state.pos) for b in O.bodies]


def blocks():
    """Positions after each block of BLOCKS steps from now."""
    out, done = [], 0
    for n in BLOCKS:
        O.run(n - done, True)
        done = n
        out.append(positions())
    return out


def trajectory(with_engines, path):
    """Positions after each block of the uninterrupted run; the scene saved at step 2000 goes to `path`."""
    scene(with_engines)
    O.run(2000, True)
    O.save(path)
    return blocks()


def resumed(path):
    O.reset()
    O.load(path)
    return blocks()


def main():
    from dem import gitinfo  # studies/ is on the path under scripts/yade-ext
    commit = gitinfo.head(short=True)
    print('# resumed against uninterrupted run: largest position difference [m]; commit %s; %s; YADE %s; one thread'
          % (commit, time.strftime('%Y-%m-%d %H:%M'), yade.config.version))
    print('# 900 disks of 0.8-1 mm radius, saved at step 2000; mean radius 9e-4 m')
    print('%-40s %s' % ('scene', ' '.join('%10s' % ('+%d' % n) for n in BLOCKS)))
    for with_engines, name in ((True, 'BoundaryIdentifier + BoundaryPressure'), (False, 'plain YADE, packing falling on a floor')):
        path = os.path.join(tempfile.mkdtemp(), 'mid.yade')
        ref = trajectory(with_engines, path)
        got = resumed(path)
        diffs = [max(math.dist(a, b) for a, b in zip(r, g)) for r, g in zip(ref, got)]
        print('%-40s %s' % (name, ' '.join('%10.2e' % d for d in diffs)), flush=True)


main()

"""Benchmark (not a test): cost of WeakPeriodicEngine per step.

Run:  scripts/yade-ext -n -x studies/benchmarks/bench_weak_periodic.py
1. per-step cost against boundary size (contact-free columns, n disks per side);
2. ratio against the same forces computed in Python by a PyRunner (numpy, same rule, checked equal);
3. the engine's share of a step of the default shear box (studies/dem/shear_box.py: 400 disks, identifier at
   iterPeriod=100, driven layers, weak periodic sides with the position term on).
All measured in this one run with YADE's engine timing; prints a table, asserts nothing.
"""
import time

import numpy as np
from yade import O
from yade.wrapper import ForceResetter, NewtonIntegrator, PyRunner, WeakPeriodicEngine, BoundaryIdentifier
import yade.config
from dem import scenes


def python_forces(left, right, K):
    """The engine's rule in numpy: F = -dW/dv of eq. (7) with flat continuation at the ends."""
    def side(ids):
        return (np.array([O.bodies[i].state.pos[1] for i in ids]), np.array([O.bodies[i].state.vel[0] for i in ids]))
    (yl, vl), (yr, vr) = side(left), side(right)
    n = len(left)
    f = np.zeros(n + len(right))
    for own_y, own_v, own_off, oth_y, oth_off in ((yl, vl, 0, yr, n), (yr, vr, n, yl, 0)):
        order = np.argsort(oth_y, kind='stable')
        ys = oth_y[order]
        up = np.searchsorted(ys, own_y, side='right')
        inside = (up > 0) & (up < len(ys))
        lo = np.clip(up - 1, 0, len(ys) - 1)
        hi = np.where(inside, up, lo)
        hi = np.where(up == 0, 0, hi)
        lo = np.where(up == 0, 0, lo)
        wb = np.where(inside, (own_y - ys[lo]) / np.where(inside, ys[hi] - ys[lo], 1), 0.0)
        va = np.concatenate((vl, vr))
        a, b = oth_off + order[lo], oth_off + order[hi]
        r = (own_v - va[a]) - wb * (va[b] - va[a])
        f[own_off:own_off + len(own_y)] -= K * r
        np.add.at(f, a, K * r * (1 - wb))
        np.add.at(f, b, K * r * wb)
    return f


def timed_run(engines, steps):
    O.engines = engines
    O.run(50, True)
    O.timingEnabled = True
    for e in O.engines:
        e.execTime, e.execCount = 0, 0
    O.run(steps, True)
    O.timingEnabled = False
    return {e.label or e.__class__.__name__: e.execTime / 1e3 / max(1, e.execCount) for e in O.engines}  # us per call


print('# WeakPeriodicEngine benchmark; %s; YADE %s; one thread' % (time.strftime('%Y-%m-%d %H:%M'), yade.config.version))
print('# 1-2: contact-free columns, n disks per side; times per step in microseconds (YADE engine timing)')
print('%8s %12s %14s %10s %16s' % ('n/side', 'engine [us]', 'engine/n [ns]', 'PyRunner', 'PyRunner/engine'))
for n in (10, 30, 100, 300, 1000):
    O.reset()
    left, right = scenes.two_columns(n, seed=1)
    O.dt = 1e-4
    wp = WeakPeriodicEngine(leftIds=left, rightIds=right, stiffness=0.05, label='engine')
    t_engine = timed_run([ForceResetter(), wp, NewtonIntegrator(damping=0.0, gravity=(0, 0, 0))], 2000)['engine']
    # the same forces from Python; first check they agree with the engine's
    O.forces.reset()
    O.engines = [wp]
    O.step()
    f_engine = np.array([O.forces.f(i)[0] for i in left + right])
    f_python = python_forces(left, right, wp.K)
    assert np.allclose(f_engine, f_python, rtol=1e-12, atol=1e-12 * np.abs(f_engine).max()), 'Python forces differ'
    K = wp.K

    def apply():
        f = python_forces(left, right, K)
        for i, fi in zip(left + right, f):
            O.forces.addF(i, (fi, 0, 0))
    globals()['apply_python_forces'] = apply
    py = PyRunner(command='apply_python_forces()', iterPeriod=1, label='python')
    t_py = timed_run([ForceResetter(), py, NewtonIntegrator(damping=0.0, gravity=(0, 0, 0))], 300)['python']
    print('%8d %12.2f %14.1f %10.1f %15.0fx' % (n, t_engine, 1e3 * t_engine / (2 * n), t_py, t_py / t_engine))

print('# 3: share of a step of the default shear box (400 disks, identifier at iterPeriod=100, weak periodic every step, servo)')
from dem import shear_box  # noqa: E402
from dem import packing
O.reset()
comp = packing.compact_periodic(400, seed=1, verbose=False)
from yade import utils  # noqa: E402
O.dt = 0.5 * utils.PWaveTimeStep()
drive = shear_box.build('weakPeriodic', comp['ids'], comp, 31.0, normal_stress=1e5, vertical=True)  # I = 1e-2
wp = shear_box.engine('weak')
timed_run(O.engines, 3000)
per_step = {e.label or e.__class__.__name__: e.execTime for e in O.engines}
total = sum(per_step.values())
for name, t in per_step.items():
    print('%-30s %7.2f%%' % (name, 100.0 * t / total))
print('# left/right coupled: %d/%d disks; targets: engine >= 50x cheaper than the PyRunner, under 2 %% of the step'
      % (wp.nLeft, wp.nRight))

"""Largest stable WeakPeriodicEngine.stiffness with YADE's explicit integrator.

Run:  scripts/yade-ext -n -x studies/weak_periodic_stability.py [OUT_CSV]
For contact-free pairs of columns (n disks per side, radii uniform in r*(0.7..1), so masses differ by up
to 2.9x; heights jittered, the right column shifted by half a spacing), runs 1e5 steps at each stiffness
and calls a run unstable when the kinetic energy ever exceeds its initial value (the coupling only
dissipates, so any growth is the integrator's). Prints a table and writes tidy CSV (default
out/weak-periodic-stability/weak-periodic-stability.csv). Takes about a minute.
"""
import csv
import os
import sys
import time

from yade import O, utils
from yade.wrapper import ForceResetter, NewtonIntegrator, PyRunner, WeakPeriodicEngine
import yade.config

from dem.scenes import two_columns

STEPS = 100000
out = sys.argv[1] if len(sys.argv) > 1 else os.path.join('out', 'weak-periodic-stability', 'weak-periodic-stability.csv')
rows = []
t0 = time.time()
cases = [(n, seed) for n in (5, 20, 60) for seed in (1, 2)]
stiffnesses = [0.1, 0.2, 0.25, 0.3, 0.35, 0.4, 0.45, 0.5, 0.6]
for ci, (n, seed) in enumerate(cases):
    for s in stiffnesses:
        O.reset()
        left, right = two_columns(n, seed=seed)
        wp = WeakPeriodicEngine(leftIds=left, rightIds=right, maxStiffness=10.0, stiffness=s)
        state = {'kmax': 0.0}

        def watch():
            state['kmax'] = max(state['kmax'], utils.kineticEnergy())
        O.engines = [ForceResetter(), wp, NewtonIntegrator(damping=0.0, gravity=(0, 0, 0)),
                     PyRunner(command='watch()', iterPeriod=1000)]
        globals()['watch'] = watch
        O.dt = 1e-4
        ke0 = utils.kineticEnergy()
        O.step()
        bound = wp.lastStabilityBound
        try:
            O.run(STEPS - 1, True)
            ke = utils.kineticEnergy()
        except RuntimeError:  # velocities overflowed to inf: the engine refuses non-finite input
            ke = float('inf')
        stable = max(state['kmax'], ke) <= ke0 * (1 + 1e-9)
        rows.append(dict(nPerSide=n, seed=seed, stiffness=s, gershgorinBound=bound, ke0=ke0, keEnd=ke,
                         keMax=max(state['kmax'], ke), stable=int(stable)))
    done = ci + 1
    el = time.time() - t0
    print('stability: case %d/%d done, %.0f s elapsed, about %.0f s left' % (done, len(cases), el, el / done * (len(cases) - done)), flush=True)

os.makedirs(os.path.dirname(out), exist_ok=True)
with open(out, 'w', newline='') as f:
    f.write('# WeakPeriodicEngine stability, %d steps per run, dt=1e-4 s, YADE %s, %s\n' % (STEPS, yade.config.version, time.strftime('%Y-%m-%d')))
    w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
    w.writeheader()
    w.writerows(rows)
print('%8s %5s' % ('nPerSide', 'seed') + ''.join('%7.2f' % s for s in stiffnesses) + '   largest stable')
for n, seed in cases:
    r = [x for x in rows if x['nPerSide'] == n and x['seed'] == seed]
    largest = max([x['stiffness'] for x in r if x['stable']] or [0])
    print('%8d %5d' % (n, seed) + ''.join('%7s' % ('ok' if x['stable'] else 'GROW') for x in r) + '   %.2f' % largest)
print('Gershgorin bound at the largest stable stiffness: %s' % ', '.join(
    '%.2f' % max(x['gershgorinBound'] for x in rows if x['nPerSide'] == n and x['seed'] == seed and x['stable'])
    for n, seed in cases))
print('wrote', out)

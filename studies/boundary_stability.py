"""Stability of the shear box where the boundary methods fail: every method setting, driven to large strain.

Run:  python3.11 studies/boundary_stability.py [--quick] [--out DIR] [--jobs 2] [--backend local|dask]
A sweep (studies/dem/sweep.py, resumable) of studies/run_shear_box.py: the weak-periodic box (N = 400, inertial
number 1e-2, strain 1; quick: N = 200, strain 0.4), in two parts:
  settings   each method setting - mostRight and smallestDeviation alone and each as primary with the other as
             fallback - at neighbour tolerances 0.3, 1.0 and 1.5 mean radii, re-identifying every 100 steps.
             Every identification whose primary method fails is in the run's events.csv with what the
             simulation did about it (fallback, keptPrevious, keptSides). Settings that end on the same
             contours give the same run to the last bit: the column identicalTo names such runs, so that a
             table of equal rows is not read as robustness.
  staleness  what a failure costs: a failed identification keeps the previous boundary for one more period.
             mostRight at 0.3 r re-identifying every 100, 400, 1600 and 6400 steps (quick: 100 and 1600)
             shows how stale a boundary the box tolerates, with the contact coupling (the default) and with the
             paper's velocity coupling, whose forces act on the identified sides only.
Writes into DIR:
  stability.csv   one row per run: part, setting, tolerance, iterPeriod, outcome (completed, aborted at start and
                  why, or failed during the run and why), strain reached, identifications, primary failures per
                  kind, actions taken, re-cuts of the sides (events 'recut', not failures), disks lost (max), seam contacts lost (cumulative), kinetic energy (mean,
                  max) [J], weak-periodic mismatch / V (mean), stress ratio (mean over the second half), and
                  identicalTo: the first run whose mechanics (shear and normal stress, height, kinetic energy,
                  spins, seam force, disks lost, at every frame) are the same to the last digit, or empty
  stability.png   kinetic energy, mismatch / V and disks lost against strain, failures marked as ticks
                  (drawn by dem.plots.stability, also studies/fig_stability.py, from these CSV files)
Full size: about 5 min on 2 cores; quick: about 1 min.
"""
import hashlib
import os
import re
import sys

import pandas as pd

from dem import sweep
from dem.plots import stability as plots

SETTINGS = [('mostRight', 'none'), ('smallestDeviation', 'none'), ('mostRight', 'smallestDeviation'),
            ('smallestDeviation', 'mostRight')]
TOLERANCES = [0.3, 1.0, 1.5]
PERIODS = [100, 400, 1600, 6400]
QUICK_PERIODS = [100, 1600]


def label(method, fallback):
    return method + ('' if fallback == 'none' else '+' + fallback)


def write_table(path, n, strain, periods):
    with open(path, 'w') as f:
        f.write('description method fallback toleranceInRadii iterPeriod coupling nParticles strain inertial records\n')
        for m, fb in SETTINGS:
            for tol in TOLERANCES:
                f.write("%s-t%g '%s' '%s' %g 100 'contact' %d %g 1e-2 100\n" % (label(m, fb), tol, m, fb, tol, n, strain))
        for p in periods:
            if p != 100:  # mostRight-t0.3 above is the period-100 run
                f.write("mostRight-t0.3-p%d 'mostRight' 'none' 0.3 %d 'contact' %d %g 1e-2 100\n" % (p, p, n, strain))
            f.write("velocity-t0.3-p%d 'mostRight' 'none' 0.3 %d 'velocity' %d %g 1e-2 100\n" % (p, p, n, strain))
    return path


def collect(out, rows):
    recs = []
    for name, params in rows:
        folder = os.path.join(out, name)
        rec = dict(run=name, part='staleness' if '-p' in name else 'settings',
                   setting=label(params['method'], params['fallback']), method=params['method'],
                   fallback=params['fallback'], toleranceInRadii=params['toleranceInRadii'], iterPeriod=params['iterPeriod'],
                   coupling=params['coupling'])
        if not sweep.is_done(out, name, params):
            log = open(os.path.join(folder, 'log.txt'), errors='replace').read() if os.path.exists(os.path.join(folder, 'log.txt')) else ''
            start = re.findall(r'(the first boundary identification failed \([^)]*\))', log)
            if start:
                rec.update(outcome='aborted at start: ' + start[-1], strainReached=0.0)
            else:  # blew up, timed out, or anything else: the last progress line says how far it got
                reached = re.findall(r'strain ([0-9.]+) of', log)
                why = re.findall(r'RuntimeError: ([^\n]*)', log)
                rec.update(outcome='failed: ' + (why[-1][:120] if why else 'see %s/log.txt' % name),
                           strainReached=float(reached[-1]) if reached else 0.0)
            recs.append(rec)
            continue
        series = pd.read_csv(os.path.join(folder, 'series.csv'), comment='#')
        events = pd.read_csv(os.path.join(folder, 'events.csv'), comment='#')
        recuts = events[events.event == 'recut']  # a re-cut of the sides is not a failure of an identification
        events = events[events.event != 'recut']
        rec.update(outcome='completed', strainReached=float(series.strain.iloc[-1]), identifications=int(series.nIdentify.iloc[-1]),
                   primaryFailures=len(events), recuts=len(recuts), maxLost=int(series.nLost.max()), meanKineticEnergy=series.kineticEnergy.mean(),
                   maxKineticEnergy=series.kineticEnergy.max(), meanMismatchOverV=series.mismatchOverV.mean(),
                   lostSeamContacts=int(series.nLostContacts.max()),
                   meanStressRatio=series.stressRatio[series.strain >= 0.5 * series.strain.iloc[-1]].mean())
        # the recorded physics, without timings: equal to the last digit means the same run
        mechanics = ['shearStress', 'normalStress', 'height', 'kineticEnergy', 'meanSpin', 'rmsSpin', 'nLost',
                     'seamForceX', 'seamForceY']
        physics = series[[c for c in mechanics if c in series]]
        rec['_digest'] = hashlib.sha1(physics.to_csv(index=False).encode()).hexdigest()
        for kind, k in events.primaryStatus.value_counts().items():
            rec['fail_' + kind] = int(k)
        for act, k in events.action.value_counts().items():
            rec['action_' + act] = int(k)
        recs.append(rec)
    first = {}
    for rec in recs:
        d = rec.pop('_digest', None)
        rec['identicalTo'] = first.setdefault(d, rec['run']) if d else ''
        if rec['identicalTo'] == rec['run']:
            rec['identicalTo'] = ''
    table = pd.DataFrame(recs).fillna({c: 0 for c in [c for r in recs for c in r if c.startswith(('fail_', 'action_'))]})
    table.to_csv(os.path.join(out, 'stability.csv'), index=False)
    return table


def main(argv=None):
    a = sweep.study_arguments(__doc__, os.path.join('out', 'boundary-stability'), argv)
    n, strain = (200, 0.4) if a.quick else (400, 1.0)
    table_path = write_table(os.path.join(a.out, 'runs.table'), n, strain, QUICK_PERIODS if a.quick else PERIODS)
    sweep.sweep(table_path, os.path.join(sweep.ROOT, 'studies', 'run_shear_box.py'), a.out, jobs=a.jobs, backend=a.backend)
    table = collect(a.out, sweep.read_table(table_path))
    cols = [c for c in ['run', 'outcome', 'strainReached', 'identifications', 'primaryFailures', 'recuts', 'action_fallback',
                        'action_keptPrevious', 'action_keptSides', 'maxLost', 'lostSeamContacts', 'meanStressRatio',
                        'identicalTo'] if c in table]
    with pd.option_context('display.width', 220, 'display.max_colwidth', 90):
        print(table[cols].to_string(index=False, float_format=lambda v: '%.3g' % v))
    print('wrote', plots.figures(a.out)[0])
    print('wrote', os.path.join(a.out, 'stability.csv'))
    return 0


if __name__ == '__main__':
    sys.exit(main())

"""The stability of the shear box where the boundary methods fail (studies/boundary_stability.py is its command line,
whose --help says what it writes): the table of runs of studies/run_shear_box.py (every method setting and tolerance;
staler boundaries), and stability.csv collected from the runs' series, events and logs. No YADE: the runs are YADE
processes of the sweep runner."""
import hashlib
import os
import re

import pandas as pd

from dem import sweep
from dem.plots import stability as plots

SETTINGS = [('mostRight', 'none'), ('smallestDeviation', 'none'), ('mostRight', 'smallestDeviation'),
            ('smallestDeviation', 'mostRight')]
TOLERANCES = [0.3, 1.0, 1.5]
PERIODS = [100, 400, 1600, 6400]
QUICK_PERIODS = [100, 1600]


def label(method, fallback):
    """A method setting's name: the method, '+fallback' when it has one."""
    return method + ('' if fallback == 'none' else '+' + fallback)


def write_table(path, n, strain, periods):
    """The sweep table at `path`: every setting at every tolerance (re-identifying every 100 steps), and mostRight
    at 0.3 r at each period of `periods` with either coupling. Returns path."""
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
    """stability.csv from the runs `rows` ((name, params) of the table) under `out`: one row per run (the module
    doc of studies/boundary_stability.py says the columns), written and returned."""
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


def run(out, quick=False, jobs=2, backend='local'):
    """The study into the folder `out` (created): the runs (finished ones are not repeated), stability.csv and
    stability.png. Full size: N = 400, strain 1; quick: N = 200, strain 0.4, fewer staleness periods. Returns 0."""
    os.makedirs(out, exist_ok=True)
    n, strain = (200, 0.4) if quick else (400, 1.0)
    table_path = write_table(os.path.join(out, 'runs.table'), n, strain, QUICK_PERIODS if quick else PERIODS)
    sweep.sweep(table_path, os.path.join(sweep.ROOT, 'studies', 'run_shear_box.py'), out, jobs=jobs, backend=backend)
    table = collect(out, sweep.read_table(table_path))
    cols = [c for c in ['run', 'outcome', 'strainReached', 'identifications', 'primaryFailures', 'recuts', 'action_fallback',
                        'action_keptPrevious', 'action_keptSides', 'maxLost', 'lostSeamContacts', 'meanStressRatio',
                        'identicalTo'] if c in table]
    with pd.option_context('display.width', 220, 'display.max_colwidth', 90):
        print(table[cols].to_string(index=False, float_format=lambda v: '%.3g' % v))
    print('wrote', plots.figures(out)[0])
    print('wrote', os.path.join(out, 'stability.csv'))
    return 0

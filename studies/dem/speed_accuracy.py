"""Speed against accuracy of the shear set-ups (studies/speed_accuracy.py is its command line, whose --help says what
it writes): the settings, their table of runs of studies/run_shear_box.py, and the analysis: each setting's cost and
error against the reference, the Pareto front. No YADE: the runs are YADE processes of the sweep runner."""
import json
import os

import numpy as np
import pandas as pd

from dem import comparison, sweep
from dem.plots import speed_accuracy as plots
from dem.tables import speed_accuracy_table as markdown  # noqa: F401  (the table of docs/studies.md)

DEFAULT = dict(setup='weakPeriodic', coupling='contact', vertical=1, iterPeriod=100, moveTrigger=0, moveReference='absolute', moveFraction=0,
               stiffness=0.05, nParticles=400)


def settings(quick):
    """The settings [(name, knob, value, parameters that differ from DEFAULT)] of the full size or the quick one."""
    s = [('weak-default', 'default', 0, {})]
    for ip in ([10, 1000] if not quick else [1000]):
        s.append(('weak-iterPeriod%d' % ip, 'iterPeriod', ip, dict(iterPeriod=ip)))
    for mt in ([0.1, 0.3] if not quick else []):  # identify when the boundary has moved, the period 1000 the longest wait
        s.append(('weak-moveTrigger%g' % mt, 'moveTrigger', mt, dict(iterPeriod=1000, moveTrigger=mt)))
    for mt in ([0.3, 1.0] if not quick else []):  # the same, each disk's move taken against its contour neighbour's
        s.append(('weak-neighbourMove%g' % mt, 'neighbourMove', mt, dict(iterPeriod=1000, moveTrigger=mt, moveReference='neighbours')))
    for f in ([0.1] if not quick else []):  # the same at 0.3 radii, once that share of the contour has moved so far
        s.append(('weak-neighbourFraction%g' % f, 'neighbourFraction', f,
                  dict(iterPeriod=1000, moveTrigger=0.3, moveReference='neighbours', moveFraction=f)))
    for k in ([0.01, 0.05, 0.2] if not quick else [0.05]):
        s.append(('weakVelocity-stiffness%g' % k, 'stiffness', k, dict(coupling='velocity', stiffness=k)))
    ns = [200, 800] if not quick else [200]
    for n in ns:
        s.append(('weak-N%d' % n, 'N', n, dict(nParticles=n)))
    for n in [200, 400] + ([800] if not quick else []):
        s.append(('cell-N%d' % n, 'setup', n, dict(setup='periodicCell', nParticles=n)))
    s.append(('walls-N400', 'setup', 400, dict(setup='walls')))
    return s


def write_table(path, sets, seeds):
    """The sweep table at `path`: each setting of `sets` at each seed of `seeds`. Returns path."""
    cols = ['description', 'variant', 'setup', 'coupling', 'vertical', 'iterPeriod', 'moveTrigger', 'moveReference', 'moveFraction', 'stiffness', 'nParticles', 'seed', 'strain',
            'inertial', 'records']
    with open(path, 'w') as f:
        f.write(' '.join(cols) + '\n')
        for name, _, _, over in sets:
            p = dict(DEFAULT, **over)
            for seed in seeds:
                f.write("%s-s%d '%s' '%s' '%s' %d %d %g '%s' %g %g %d %d 0.6 1e-2 60\n" % (
                    name, seed, name, p['setup'], p['coupling'], p['vertical'], p['iterPeriod'], p['moveTrigger'], p['moveReference'], p['moveFraction'],
                    p['stiffness'], p['nParticles'], seed))
    return path


def pareto(cost, err):
    """True for the points no other point beats in both cost and error."""
    flags = []
    for c, e in zip(cost, err):
        flags.append(not any((c2 <= c and e2 <= e) and (c2 < c or e2 < e) for c2, e2 in zip(cost, err)))
    return flags


def identifications(folders):
    """Boundary identifications per unit shear strain (series.csv's nIdentify over the strain reached, re-cuts
    included), mean over the runs; NaN for set-ups without an identifier."""
    per = []
    for f in folders:
        s = pd.read_csv(os.path.join(f, 'series.csv'), comment='#')
        if 'nIdentify' in s and s.nIdentify.iloc[-1] > 0 and s.strain.iloc[-1] > s.strain.iloc[0]:
            per.append((s.nIdentify.iloc[-1] - s.nIdentify.iloc[0]) / (s.strain.iloc[-1] - s.strain.iloc[0]))
    return float(np.mean(per)) if per else float('nan')


def analyse(out, sets, rows):
    """speed-accuracy.csv from the runs `rows` ((name, params) of the table) under `out`: per setting of `sets` its
    cost, its error against the reference (the periodic cell at the largest N) and the Pareto flag; written and
    returned. A setting with a failed run is reported as unstable; the reference not finished is a SystemExit."""
    runs, failed = {}, set()
    for name, params in rows:
        if sweep.is_done(out, name, params):
            runs.setdefault(params['variant'], []).append(os.path.join(out, name))
        else:
            failed.add(params['variant'])
    for v in failed:  # a setting with a failed (blown-up) run is reported as unstable, not averaged
        runs.pop(v, None)
    ref_name = max((n for n, knob, v, o in sets if n.startswith('cell-')), key=lambda n: int(n.split('N')[1]))
    if ref_name not in runs:
        raise SystemExit('speed-accuracy: the reference %s did not finish; see its log.txt under %s' % (ref_name, out))
    table, _, _ = comparison.compare([r for v in runs.values() for r in v], 0.2, 0.6)
    table['setup'] = table.setup.astype(str)
    ref = table[table.setup == ref_name].set_index('quantity')
    recs = []
    for name, knob, value, _ in sets:
        if name in failed:
            recs.append(dict(setting=name, knob=knob, value=value, runs=0, cpuSecondsPerStrain=np.nan, cpuSpread=np.nan,
                             errorPercent=np.nan, outcome='unstable: a run blew up (see its log.txt)', reference=ref_name))
            continue
        t = table[table.setup == name].set_index('quantity')
        errs = {}
        for q in ('stressRatio', 'dilatancy'):
            m, m0 = t.loc[q, 'mean'], ref.loc[q, 'mean']
            errs[q] = 100 * abs(m - m0) / abs(m0)
            errs[q + 'Stderr'] = 100 * np.hypot(t.loc[q, 'stderr'] / abs(m0), ref.loc[q, 'stderr'] * abs(m) / m0 ** 2)
        costs = [json.load(open(os.path.join(r, 'params.json')))['cpuSecondsPerStrain'] for r in runs[name]]
        recs.append(dict(setting=name, knob=knob, value=value, runs=len(costs), cpuSecondsPerStrain=float(np.mean(costs)),
                         cpuSpread=float(np.std(costs)), identificationsPerStrain=identifications(runs[name]), errorPercent=float(np.sqrt(0.5 * (errs['stressRatio'] ** 2 + errs['dilatancy'] ** 2))),
                         stressRatioErrorPercent=errs['stressRatio'], stressRatioErrorStderr=errs['stressRatioStderr'],
                         dilatancyErrorPercent=errs['dilatancy'], dilatancyErrorStderr=errs['dilatancyStderr'],
                         outcome='completed', reference=ref_name))
    res = pd.DataFrame(recs)
    ok = res.outcome == 'completed'
    res['pareto'] = False
    res.loc[ok, 'pareto'] = pareto(res[ok].cpuSecondsPerStrain, res[ok].errorPercent)
    res.to_csv(os.path.join(out, 'speed-accuracy.csv'), index=False)
    return res


def run(out, quick=False, jobs=2, backend='local'):
    """The study into the folder `out` (created): the runs (finished ones are not repeated), speed-accuracy.csv and
    speed-accuracy.png. Seeds 1-4; quick: seeds 1-2 and fewer settings. Returns 0 (failed runs are reported as
    unstable)."""
    os.makedirs(out, exist_ok=True)
    sets = settings(quick)
    table_path = write_table(os.path.join(out, 'runs.table'), sets, [1, 2] if quick else [1, 2, 3, 4])
    res = sweep.sweep(table_path, os.path.join(sweep.ROOT, 'studies', 'run_shear_box.py'), out, jobs=jobs, backend=backend)
    if any(rc != 0 for rc, _ in res.values()):
        print('speed-accuracy: some runs failed (reported as unstable), see %s/runs.csv' % out)
    result = analyse(out, sets, sweep.read_table(table_path))
    print(result.drop(columns=['reference']).to_string(index=False, float_format=lambda v: '%.3g' % v))
    print('wrote', plots.figures(out)[0])
    print('wrote', os.path.join(out, 'speed-accuracy.csv'))
    return 0

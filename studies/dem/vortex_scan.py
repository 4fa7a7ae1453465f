"""The vortex size scan (studies/vortex_scan.py is its command line, whose --help says what it writes): its parts
(runs of studies/run_shear_box.py at growing box size, and at a smaller inertial number), each run's census and
correlation sizes (dem.vortex_runs), kept in the run's folder so that a scan committed without its large fields is
analysed again, and the runs' means over seeds. No YADE: the runs are YADE processes of the sweep runner."""
import json
import os
import time

import numpy as np
import pandas as pd

from dem import sweep
from dem import tables
from dem import vortex_runs

DGAMMA = tables.VORTEX_DGAMMA
SETUPS = {'weakContact': ("'weakPeriodic'", "'contact'"), 'periodicCell': ("'periodicCell'", "'velocity'")}
# part: [(variant, N, inertial, seeds)]
PARTS = {
    'size': [('weakContact', 1000, 1e-2, [1, 2]), ('weakContact', 4000, 1e-2, [1, 2]),
             ('weakContact', 16000, 1e-2, [1, 2]), ('periodicCell', 16000, 1e-2, [1])],
    'inertial': [('weakContact', 16000, 3e-3, [1, 2])],
}
QUICK = {'size': [('weakContact', 200, 1e-2, [1, 2]), ('weakContact', 400, 1e-2, [1, 2]),
                  ('periodicCell', 400, 1e-2, [1])]}


def run_name(variant, n, inertial, seed):
    """A run's name in the table: <variant>-N<N>-I<I>-s<seed>."""
    return '%s-N%d-I%g-s%d' % (variant, n, inertial, seed)


def write_table(path, runs, strain, field_from, records):
    """The sweep table of `runs` [(variant, N, inertial, seed)]."""
    with open(path, 'w') as f:
        f.write('description setup variant coupling nParticles strain inertial records fieldFrom seed\n')
        for variant, n, inertial, seed in runs:
            setup, coupling = SETUPS[variant]
            f.write("%s %s '%s' %s %d %g %g %d %g %d\n" % (run_name(variant, n, inertial, seed), setup, variant, coupling,
                                                          n, strain, inertial, records, field_from, seed))
    return path


def window_profile(folder, field_from):
    """The velocity profile (vx / V against y / H, the recorder's bins) averaged over the fields' strain window, from
    the run's profile.csv (then kept as scan-profile.csv) or from the kept scan-profile.csv."""
    kept = os.path.join(folder, 'scan-profile.csv')
    if not os.path.exists(os.path.join(folder, 'profile.csv')):
        if not os.path.exists(kept):
            raise SystemExit('vortex scan: %s has neither profile.csv nor scan-profile.csv' % folder)
        return _read(kept)
    p = pd.read_csv(os.path.join(folder, 'profile.csv'), comment='#')
    prof = p[p.strain >= field_from].groupby('yOverH', as_index=False).vxOverV.mean()
    prof.to_csv(kept, index=False)
    return _read(kept)


def middle_shear(profile):
    """The shear rate of the middle half of the box (0.25 <= y/H <= 0.75, least squares over the bins) over the mean
    shear rate 2V/H [-]: 1 in homogeneous simple shear, 0 where the middle moves as a block."""
    mid = profile[(profile.yOverH >= 0.25 - 1e-9) & (profile.yOverH <= 0.75 + 1e-9)]
    return np.polyfit(mid.yOverH, mid.vxOverV, 1)[0] / 2.0 if len(mid) >= 2 else np.nan


def run_state(folder):
    """(the run's status, 'ok' or 'degraded' with its reason; its mean normal stress over the recorded fields'
    strain window over the target pressure [-]; the middle half's shear over the mean, middle_shear) from its
    params.json, series.csv and velocity profile."""
    with open(os.path.join(folder, 'params.json')) as f:
        p = json.load(f)
    s = pd.read_csv(os.path.join(folder, 'series.csv'), comment='#')
    window = s[s.strain >= p['fieldFrom']]
    status = p.get('status', 'ok') + (': ' + p['statusReason'] if p.get('statusReason') else '')
    return status, window.normalStress.mean() / p['pressure'], middle_shear(window_profile(folder, p['fieldFrom']))


def per_run(census, corr, info):
    """scan-runs.csv's rows: the means over each run's increments of strain DGAMMA, and the run's state."""
    rows = []
    for name, (params, box, (status, sigma, middle)) in info.items():
        c = corr[(corr.run == name) & np.isclose(corr.dgamma, DGAMMA)]
        v = census[(census.run == name) & np.isclose(census.dgamma, DGAMMA)]
        sizes = v.diameterOverD.dropna()
        rows.append(dict(run=name, setup=params['variant'], nParticles=int(params['nParticles']),
                         inertial=params['inertial'], seed=int(params['seed']), boxOverD=box, increments=len(c),
                         vortices=len(sizes), censusDiameterOverD=sizes.mean() if len(sizes) else np.nan,
                         correlationSizeOverD=c.correlationSizeOverD.mean() if len(c) else np.nan,
                         normalStressOverTarget=sigma, middleShearOverMean=middle, status=status))
    return pd.DataFrame(rows)


CACHE = ('scan-census.csv', 'scan-correlation.csv', 'scan-field.csv', 'scan-vortices.csv')


def _read(path):
    """A kept CSV file as written (round-trip floats); an empty one as an empty frame."""
    try:
        return pd.read_csv(path, float_precision='round_trip')  # the same numbers as the analysis wrote
    except pd.errors.EmptyDataError:  # no vortex in the increment drawn
        return pd.DataFrame()


def analysed(folder, name, params, dmean, want):
    """One run's census and correlation rows and (`want`) its Fig. 6b increment: from its fields.csv when the folder
    has it (the result is then kept in the folder), else from the kept analysis."""
    census_csv, corr_csv, field_csv, vort_csv = (os.path.join(folder, f) for f in CACHE)
    if os.path.exists(os.path.join(folder, 'fields.csv')):
        r, c, _, extra = vortex_runs.analyse_run(folder, name, params, dmean, dgammas=[DGAMMA],
                                                 field_of=(DGAMMA, 0) if want else None)
        pd.DataFrame(r).to_csv(census_csv, index=False)
        pd.DataFrame(c).to_csv(corr_csv, index=False)
        if extra:
            extra['field'].to_csv(field_csv, index=False)
            extra['vortices'].to_csv(vort_csv, index=False)
        return r, c, extra
    need = [census_csv, corr_csv] + ([field_csv, vort_csv] if want else [])
    missing = [os.path.basename(f) for f in need if not os.path.exists(f)]
    if missing:
        raise SystemExit('vortex scan: %s has neither fields.csv nor its kept analysis (%s missing); rerun it by '
                         'removing its DONE' % (folder, ', '.join(missing)))
    extra = dict(field=_read(field_csv), vortices=_read(vort_csv)) if want else {}
    return _read(census_csv).to_dict('records'), _read(corr_csv).to_dict('records'), extra


def over_seeds(runs):
    """scan.csv: per set-up, N and I, the mean and the standard deviation over seeds of each run's mean sizes."""
    out = []
    for (setup, n, inertial), g in runs.groupby(['setup', 'nParticles', 'inertial']):
        row = dict(setup=setup, nParticles=n, inertial=inertial, seeds=len(g), boxOverD=g.boxOverD.mean(),
                   inertialScaleOverD=inertial ** -0.5, middleShearOverMean=g.middleShearOverMean.mean(),
                   degradedRuns=int(g.status.str.startswith('degraded').sum()))
        for col, sd in (('correlationSizeOverD', 'correlationSizeSd'), ('censusDiameterOverD', 'censusDiameterSd')):
            row[col] = g[col].mean()
            row[sd] = g[col].std(ddof=1) if len(g) > 1 else np.nan
        out.append(row)
    return pd.DataFrame(out)


def run(out, quick=False, jobs=2, backend='local', no_run=False, parts=None):
    """The scan into the folder `out` (created): the runs of `parts` (names of PARTS, or of QUICK when quick; default
    all; finished runs are not repeated; no_run: none run, the ones already done analysed), census.csv,
    correlation.csv, scan-runs.csv, scan.csv, the Fig. 6b files and the figures. Returns 0; an unknown part, a
    failed run or no run done is a SystemExit that says so."""
    os.makedirs(out, exist_ok=True)
    plan = QUICK if quick else PARTS
    parts = list(parts) if parts else list(plan)
    unknown = [p for p in parts if p not in plan]
    if unknown:
        raise SystemExit('vortex scan: unknown part(s) %s; the parts are %s' % (', '.join(unknown), ', '.join(plan)))
    strain, field_from, records = (0.5, 0.2, 50) if quick else (1.5, 1.0, 150)
    runs = [(v, n, i, s) for p in parts for v, n, i, seeds in plan[p] for s in seeds]
    # the longest runs first (the largest N, then the smaller I, then the cell), so that two or more jobs end together
    runs.sort(key=lambda r: (-r[1], r[2], r[0] != 'periodicCell'))
    t0 = time.time()
    table = write_table(os.path.join(out, 'runs.table'), runs, strain, field_from, records)
    _, failed = sweep.study_runs(table, out, jobs, backend, no_run, 'vortex scan')
    if no_run:  # runs.csv from the runs' markers: the table's runs not yet done are listed as pending
        sweep.write_index(out, sweep.read_table(table))
    largest = max((n for v, n, i, s in runs if v == 'weakContact' and i == max(r[2] for r in runs)), default=None)
    census, corr, info, fig = [], [], {}, {}
    for name, params in sweep.read_table(table):
        if name in failed:
            print('vortex scan: %s not run (left out of the analysis)' % name, flush=True)
            continue
        folder = os.path.join(out, name)
        dmean, box = vortex_runs.run_info(folder)
        want = (params['variant'] == 'weakContact' and params['nParticles'] == largest and params['seed'] == 1
                and params['inertial'] == max(r[2] for r in runs))
        r, c, extra = analysed(folder, name, params, dmean, want)
        census += r
        corr += c
        info[name] = (params, box, run_state(folder))
        if extra:
            fig = extra
        print('vortex scan: %s analysed (L/d = %.0f, %d rows)' % (name, box, len(r)), flush=True)
    if not info:
        raise SystemExit('vortex scan: no run done in %s' % out)
    census, corr = pd.DataFrame(census), pd.DataFrame(corr)
    census.to_csv(os.path.join(out, 'census.csv'), index=False)
    corr.to_csv(os.path.join(out, 'correlation.csv'), index=False)
    scan_runs = per_run(census, corr, info)
    scan_runs.to_csv(os.path.join(out, 'scan-runs.csv'), index=False)
    with open(os.path.join(out, 'scan.csv'), 'w') as f:
        f.write('# vortex size scan: parts %s, fields from strain %g to %g, increments of strain %g; standard deviations '
                'over seeds; the runs took %.0f s in all (one thread each)%s\n'
                % (','.join(parts), field_from, strain, DGAMMA, sweep.run_seconds(out, list(info)),
                   '; not run: ' + ', '.join(failed) if failed else ''))
        over_seeds(scan_runs).to_csv(f, index=False)
    from dem.plots import vortices as plots
    if fig:
        fig['field'].to_csv(os.path.join(out, 'fig6b-field.csv'), index=False)
        fig['vortices'].to_csv(os.path.join(out, 'fig6b-vortices.csv'), index=False)
        plots.fig6b(out, note='; N = %d' % largest)
    plots.scan_figure(out)
    print(pd.read_csv(os.path.join(out, 'scan.csv'), comment='#').to_string(index=False), flush=True)
    print('vortex scan: done in %.0f s; results in %s' % (time.time() - t0, out), flush=True)
    return 0

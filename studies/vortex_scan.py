"""Vortex size scan: does the vortex size follow d I^(-1/2), or the box, as the box grows?

Run:  python3.11 studies/vortex_scan.py [--quick] [--no-run] [--out DIR] [--jobs 2] [--backend local|dask]
      [--parts size,inertial]
Shear runs (studies/run_shear_box.py through studies/dem/sweep.py, resumable: a finished run is never rerun) to
shear strain 1.5, every disk's position recorded at each strain step 0.01 from strain 1 on, as in the vortex study
(studies/vortex_study.py), at growing box size:
  size       the weak-periodic box (contacts across the seam, re-cut) at N = 1000, 4000 and 16 000 disks,
             I = 1e-2, seeds 1 and 2; YADE's periodic cell at N = 16 000, seed 1
  inertial   the weak box at N = 16 000, I = 3e-3, seeds 1 and 2
Each run's increments of strain 0.05 go to the census and the correlation size (studies/dem/vortex_runs.py, as in
the vortex study). Writes into DIR:
  runs.table, runs.csv   the sweep's table and its per-run status and time (setup, nParticles, inertial, seed)
  census.csv, correlation.csv   per vortex and per increment, as in the vortex study (column run names the run)
  scan-runs.csv   one row per run: setup, nParticles, inertial, seed, boxOverD (box width over the mean diameter),
                  increments, vortices, censusDiameterOverD and correlationSizeOverD (means over the run's increments),
                  normalStressOverTarget (the mean normal stress over the fields' window over the target pressure),
                  middleShearOverMean (the shear rate of the box's middle half over the mean shear rate, from the
                  velocity profile averaged over the window: 1 in homogeneous shear, 0 for a block) and
                  status (ok, or degraded with the reason the run gave: a 0.2-strain stretch of normal stress more than
                  20 % off the target, for example, which the window's mean then shows held or not)
  scan.csv        one row per set-up, N and I: seeds, boxOverD, the mean over seeds of the two sizes and their
                  standard deviation over seeds (NaN with one seed), inertial^(-1/2), the mean middleShearOverMean
                  and the number of degraded runs
  fig6b-field.csv, fig6b-vortices.csv, fig6b-vortices.png   the first increment of the largest weak box at I = 1e-2,
                  seed 1 (the paper's Fig. 6b redrawn at that size)
  vortex-scan.png  the sizes against L/d per inertial number (dem.plots.vortices.scan_figure; reads scan.csv only)
The per-run fields.csv are large (N x 51 frames) and stay in DIR; what the figures read is the files above. Each run's
analysis is kept in its folder (scan-census.csv, scan-correlation.csv, scan-profile.csv, and for the Fig. 6b run
scan-field.csv and scan-vortices.csv), small enough to commit with DONE, params.json and series.csv: a folder without fields.csv is
analysed from those, so a scan committed part-done resumes in a fresh clone and reruns only what is missing.
Quick (CI): N = 200 and 400 at I = 1e-2, seeds 1 and 2, and the cell at 400; strain 0.5, fields from 0.2.
"""
import json
import os
import sys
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


def main(argv=None):
    argv = list(sys.argv[1:] if argv is None else argv)
    no_run = '--no-run' in argv
    if no_run:
        argv.remove('--no-run')
    parts = None
    if '--parts' in argv:
        k = argv.index('--parts')
        if k + 1 >= len(argv) or argv[k + 1].startswith('-'):
            raise SystemExit('vortex scan: --parts needs a comma-separated list of parts (size, inertial)')
        parts = argv[k + 1].split(',')
        del argv[k:k + 2]
    a = sweep.study_arguments(__doc__, os.path.join('out', 'vortex-scan'), argv)
    plan = QUICK if a.quick else PARTS
    parts = parts or list(plan)
    unknown = [p for p in parts if p not in plan]
    if unknown:
        raise SystemExit('vortex scan: unknown part(s) %s; the parts are %s' % (', '.join(unknown), ', '.join(plan)))
    strain, field_from, records = (0.5, 0.2, 50) if a.quick else (1.5, 1.0, 150)
    runs = [(v, n, i, s) for p in parts for v, n, i, seeds in plan[p] for s in seeds]
    # the longest runs first (the largest N, then the smaller I, then the cell), so that two or more jobs end together
    runs.sort(key=lambda r: (-r[1], r[2], r[0] != 'periodicCell'))
    t0 = time.time()
    table = write_table(os.path.join(a.out, 'runs.table'), runs, strain, field_from, records)
    _, failed = sweep.study_runs(table, a.out, a.jobs, a.backend, no_run, 'vortex scan')
    if no_run:  # runs.csv from the runs' markers: the table's runs not yet done are listed as pending
        sweep.write_index(a.out, sweep.read_table(table))
    largest = max((n for v, n, i, s in runs if v == 'weakContact' and i == max(r[2] for r in runs)), default=None)
    census, corr, info, fig = [], [], {}, {}
    for name, params in sweep.read_table(table):
        if name in failed:
            print('vortex scan: %s not run (left out of the analysis)' % name, flush=True)
            continue
        folder = os.path.join(a.out, name)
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
        raise SystemExit('vortex scan: no run done in %s' % a.out)
    census, corr = pd.DataFrame(census), pd.DataFrame(corr)
    census.to_csv(os.path.join(a.out, 'census.csv'), index=False)
    corr.to_csv(os.path.join(a.out, 'correlation.csv'), index=False)
    scan_runs = per_run(census, corr, info)
    scan_runs.to_csv(os.path.join(a.out, 'scan-runs.csv'), index=False)
    with open(os.path.join(a.out, 'scan.csv'), 'w') as f:
        f.write('# vortex size scan: parts %s, fields from strain %g to %g, increments of strain %g; standard deviations '
                'over seeds; the runs took %.0f s in all (one thread each)%s\n'
                % (','.join(parts), field_from, strain, DGAMMA, sweep.run_seconds(a.out, list(info)),
                   '; not run: ' + ', '.join(failed) if failed else ''))
        over_seeds(scan_runs).to_csv(f, index=False)
    from dem.plots import vortices as plots
    if fig:
        fig['field'].to_csv(os.path.join(a.out, 'fig6b-field.csv'), index=False)
        fig['vortices'].to_csv(os.path.join(a.out, 'fig6b-vortices.csv'), index=False)
        plots.fig6b(a.out, note='; N = %d' % largest)
    plots.scan_figure(a.out)
    print(pd.read_csv(os.path.join(a.out, 'scan.csv'), comment='#').to_string(index=False), flush=True)
    print('vortex scan: done in %.0f s; results in %s' % (time.time() - t0, a.out), flush=True)
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))

"""Compare shear runs of the three set-ups (weak-periodic box, periodic cell, walls) over a strain window.

Run:  python3.11 studies/compare_shear.py [--from 2] [--to 5] [--out DIR] RUN_DIR [RUN_DIR ...]
      RUN_DIR: output folders of studies/run_shear_box.py (the set-up is read from params.json). Several
      folders of one set-up (other seeds) are pooled.
Writes into DIR (default: the first RUN_DIR's parent):
  comparison.csv   tidy: quantity, setup, mean, stderr, runs, diffToCellPercent, diffStderrPercent,
                   strainFrom, strainTo
  sides.csv        per group and height bin (weak-periodic groups): the time-averaged left minus right mean
                   vx / V, mean and standard error across runs
  comparison.txt   the same as a printed table, with the window and N
  compare-series.png, compare-profile.png   stress ratio and dilatancy against strain; mean velocity profiles
                (drawn by studies/fig_compare_shear.py from the runs' CSV files)
Each run's value is its mean over the frames with strainFrom <= strain <= strainTo. A group's mean is the
mean of its runs' values and its standard error is taken across the runs (independent seeds):
std(run values)/sqrt(runs), NaN for a single run. (Block means within one run understate it, since the
stress ratio stays correlated over a few hundredths of strain and slow drifts of the packing do not average
out within one run.) Differences are relative to the periodic cell's mean; their error combines both
standard errors (the groups' runs are independent).
Quantities: stressRatio, normalStress [Pa], dilatancy (height/height0 - 1), solidFraction, shearRateRatio
(slope of the mean velocity profile over the central 60 % of the height, over the nominal 2V/H), and for the
weak-periodic box mismatchOverV (WeakPeriodicEngine.mismatch: RMS over the coupled disks of each frame,
fluctuations included), sideDifferenceOverV (mean vx of all left minus all right disks) and
sideMismatchOverV: the time-averaged left minus right velocity in each of 10 height bins (sides.csv),
RMS over the bins; its stderr is the RMS of the bins' standard errors (the noise floor);
nLost is the mean number of free disks outside the layer (0 unless the set-up breaks down), maxLost the
largest number at any frame of the whole run, cpuSecondsPerStrain the run's CPU time per unit strain,
degraded the fraction of runs whose status (params.json, dem.health) is not 'ok', failedIdentifications the
number of identifications of the whole run whose final status was not 'ok' (events.csv: the sides of the last
good one were kept), strainReached the strain each run of the group reached (runs that stopped before the
window's end included).
The reference group is the one named periodicCell (cell runs with an empty variant label).
"""
import argparse
import json
import os
import sys
import warnings

import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

ORDER = ['weakContact', 'weakContactNoRecut', 'weakVelocity', 'weakPeriodic', 'periodicCell', 'walls']
LABEL = {'weakPeriodic': 'weak periodic box', 'periodicCell': 'periodic cell', 'walls': 'rigid walls',
         'weakVelocity': 'weak box, velocity coupling (paper, vx)', 'weakContact': 'weak box, contact coupling',
         'weakContactNoRecut': 'weak box, contact coupling, never re-cut',
         'weakPeriodicVertical': 'weak box, velocity coupling (vx and vy)'}
SERIES_Q = ['stressRatio', 'normalStress', 'dilatancy', 'solidFraction', 'nLost', 'mismatchOverV', 'sideDifferenceOverV']


def group_of(params):
    """Runs are grouped by their `variant` label, or by their set-up when it is empty."""
    return params.get('variant') or params.get('setup', 'weakPeriodic')


def load(run):
    params = json.load(open(os.path.join(run, 'params.json')))
    series = pd.read_csv(os.path.join(run, 'series.csv'), comment='#')
    profile = pd.read_csv(os.path.join(run, 'profile.csv'), comment='#')
    events = os.path.join(run, 'events.csv')
    if os.path.exists(events):  # identifications that found no boundary (kept the last one) and re-cuts: the whole run's
        ev = pd.read_csv(events, comment='#')
        params['_failedIdentifications'] = int(((ev.get('event', 'identification') == 'identification') & (ev.status != 'ok')).sum())
    return params, series, profile


def in_window(strain, lo, hi):
    return (strain >= lo) & (strain <= hi)


def profile_slope(prof):
    """Slope of vx/V against y/H over the central 60 % of the height, divided by the nominal 2."""
    mean = prof.groupby('yOverH').vxOverV.mean()
    mid = mean[(mean.index > 0.2) & (mean.index < 0.8)].dropna()
    return np.polyfit(mid.index.values, mid.values, 1)[0] / 2 if len(mid) >= 2 else np.nan


def run_values(params, series, profile, lo, hi):
    """{quantity: value} of one run: window means, the whole run's largest loss and its CPU cost."""
    s = series[in_window(series.strain, lo, hi)]
    out = {q: (s[q].mean() if q in s and len(s) else np.nan) for q in SERIES_Q}
    out['shearRateRatio'] = profile_slope(profile[in_window(profile.strain, lo, hi)])
    out['maxLost'] = float(series.nLost.max())
    out['cpuSecondsPerStrain'] = float(params.get('cpuSecondsPerStrain', np.nan))
    out['degraded'] = float(params.get('status', 'ok') != 'ok')  # its mean: the fraction of runs not 'ok'
    out['failedIdentifications'] = float(params.get('_failedIdentifications', np.nan))
    return out


def side_difference(run, lo, hi):
    """Per height bin, the window's mean of (vx left - vx right) / V of a weak-periodic run (sides.csv), or None."""
    path = os.path.join(run, 'sides.csv')
    if not os.path.exists(path):
        return None
    s = pd.read_csv(path, comment='#')
    w = s[in_window(s.strain, lo, hi)]
    if not len(w):
        return None
    m = w.groupby('bin')[['vLeftOverV', 'vRightOverV']].mean()
    return (m.vLeftOverV - m.vRightOverV).reindex(range(10))


def mean_and_error(v):
    v = np.asarray(v, float)
    v = v[~np.isnan(v)]
    if not len(v):
        return np.nan, np.nan, 0
    return float(v.mean()), float(v.std(ddof=1) / np.sqrt(len(v))) if len(v) > 1 else np.nan, len(v)


def compare(runs, lo, hi, skip_short=False):
    """Table of the groups' means over [lo, hi]. A run that does not reach hi raises ValueError, or with
    skip_short (runs that broke down) is left out and listed in info['_short'] as (run, strain reached)."""
    values, info, sides = {}, {}, {}
    for run in runs:
        params, series, profile = load(run)
        setup = group_of(params)
        # how far every run of the group got, those that stopped before the window's end included
        values.setdefault(('strainReached', setup), []).append(float(series.strain.max()))
        if series.strain.max() < hi - 0.02 * (hi - lo):
            if skip_short:
                info.setdefault('_short', []).append((run, float(series.strain.max())))
                continue
            raise ValueError('%s reaches strain %.3g only, the window ends at %g' % (run, series.strain.max(), hi))
        for q, v in run_values(params, series, profile, lo, hi).items():
            values.setdefault((q, setup), []).append(v)
        info.setdefault(setup, []).append(params)
        sd = side_difference(run, lo, hi)
        if sd is not None:
            sides.setdefault(setup, []).append(sd.values)
    rows = []
    for (q, setup), v in values.items():
        mean, se, n = mean_and_error(v)
        if n:
            rows.append(dict(quantity=q, setup=setup, mean=mean, stderr=se, runs=n))
    side_rows = []
    for setup, arrays in sides.items():  # left/right difference of the mean flow: per bin, then RMS over the bins
        d = np.array(arrays)
        per_run_rms = np.sqrt(np.nanmean(d ** 2, axis=1))
        mean, se, n = mean_and_error(per_run_rms)
        rows.append(dict(quantity='sideMismatchOverV', setup=setup, mean=mean, stderr=se, runs=n))
        for b in range(d.shape[1]):
            m, e, k = mean_and_error(d[:, b])
            side_rows.append(dict(setup=setup, bin=b, yOverH=(b + 0.5) / d.shape[1], leftMinusRightOverV=m, stderr=e, runs=k))
    table = pd.DataFrame(rows)
    ref = table[table.setup == 'periodicCell'].set_index('quantity')
    diff, err = [], []
    for _, r in table.iterrows():
        if r.quantity in ref.index and r.setup != 'periodicCell' and ref.loc[r.quantity, 'mean'] != 0:
            m0, e0 = ref.loc[r.quantity, 'mean'], ref.loc[r.quantity, 'stderr']
            diff.append(100 * (r['mean'] - m0) / abs(m0))
            err.append(100 * np.hypot(r.stderr / abs(m0), e0 * abs(r['mean']) / m0 ** 2))
        else:
            diff.append(np.nan)
            err.append(np.nan)
    table['diffToCellPercent'], table['diffStderrPercent'] = diff, err
    table['strainFrom'], table['strainTo'] = lo, hi
    groups = sorted(set(table.setup), key=lambda g: (ORDER.index(g) if g in ORDER else len(ORDER), g))
    table['setup'] = pd.Categorical(table.setup, groups, ordered=True)
    return table.sort_values(['quantity', 'setup']).reset_index(drop=True), info, pd.DataFrame(side_rows)


def text_table(table, info, lo, hi):
    short = info.get('_short', [])
    info = {k: v for k, v in info.items() if k != '_short'}
    n = sorted({p['nParticles'] for ps in info.values() for p in ps})
    lines = ['Shear comparison over strain %g-%g, N = %s, runs per set-up: %s' % (
        lo, hi, ','.join(map(str, n)), ', '.join('%s %d' % (s, len(info[s])) for s in sorted(info)))]
    if short:
        lines.append('left out, broke down before strain %g: %s' % (hi, ', '.join('%s (at %.3g)' % (os.path.basename(r), g) for r, g in short)))
    lines += [
        '%-20s %-22s %12s %10s %14s' % ('quantity', 'setup', 'mean', 'stderr', 'vs cell [%]')]
    for _, r in table.iterrows():
        d = '' if np.isnan(r.diffToCellPercent) else '%+.1f +- %.1f' % (r.diffToCellPercent, r.diffStderrPercent)
        lines.append('%-20s %-22s %12.4g %10.2g %14s' % (r.quantity, r.setup, r['mean'], r.stderr, d))
    return '\n'.join(lines) + '\n'


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('runs', nargs='+')
    ap.add_argument('--from', dest='lo', type=float, default=2.0, help='window start (shear strain)')
    ap.add_argument('--to', dest='hi', type=float, default=5.0, help='window end (shear strain)')
    ap.add_argument('--out', default=None, help='output folder (default: parent of the first run)')
    ap.add_argument('--skip-short', action='store_true', help='leave out runs that do not reach --to (broke down), and list them')
    a = ap.parse_args(argv)
    if not a.hi > a.lo >= 0:
        raise SystemExit('need 0 <= --from < --to')
    out = a.out or os.path.dirname(os.path.abspath(a.runs[0]))
    os.makedirs(out, exist_ok=True)
    try:
        table, info, sides = compare(a.runs, a.lo, a.hi, skip_short=a.skip_short)
    except (ValueError, OSError) as e:  # a run too short for the window, or not a run folder
        raise SystemExit('compare_shear: %s' % e)
    table.to_csv(os.path.join(out, 'comparison.csv'), index=False)
    sides.to_csv(os.path.join(out, 'sides.csv'), index=False)
    text = text_table(table, info, a.lo, a.hi)
    open(os.path.join(out, 'comparison.txt'), 'w').write(text)
    sys.stdout.write(text)
    import fig_compare_shear  # here: it imports this module's readers
    for p in fig_compare_shear.figures(a.runs, out, a.lo, a.hi) + [os.path.join(out, 'comparison.csv'), os.path.join(out, 'comparison.txt')]:
        print('wrote', p)
    return table


if __name__ == '__main__':
    main()

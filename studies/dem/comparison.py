"""Shear runs compared over a strain window: the readers of a run folder and the table of the groups' means.

Used by dem.shear_comparison (whose write_comparison writes the table with its figures: studies/compare_shear.py,
studies/shear_comparison.py), dem.speed_accuracy, dem.localisation and the figures (dem.plots.compare_shear); it
imports none of them.
A run folder (studies/run_shear_box.py) holds params.json, series.csv, events.csv and, per frame, profile.csv
(mean vx per height bin) and sides.csv (weak box: the left and right sides' mean vx per height bin). The two
per-frame files are large (about 0.5 MB per run of 1000 frames); `keep_means` writes them averaged over strain
intervals of STEP (profile-means.csv, sides-means.csv: about 30 kB each), which is what a committed run folder
keeps. A window whose ends lie on that grid gives the same window means from either form (the frames are
assigned to the interval k with STEP k <= strain < STEP (k + 1); the full form also counts a frame at exactly
the window's end).
"""
import json
import os

import numpy as np
import pandas as pd

STEP = 0.1  # strain interval of the averaged profile and side files [-]

ORDER = ['weakContact', 'weakContactNoRecut', 'weakVelocity', 'weakPeriodic', 'periodicCell', 'walls']
LABEL = {'weakPeriodic': 'weak periodic box', 'periodicCell': 'periodic cell', 'walls': 'rigid walls',
         'weakVelocity': 'weak box, velocity coupling (paper, vx)', 'weakContact': 'weak box, contact coupling',
         'weakContactNoRecut': 'weak box, contact coupling, never re-cut',
         'weakPeriodicVertical': 'weak box, velocity coupling (vx and vy)'}
SERIES_Q = ['stressRatio', 'normalStress', 'dilatancy', 'solidFraction', 'nLost', 'mismatchOverV', 'sideDifferenceOverV']


def group_of(params):
    """Runs are grouped by their `variant` label, or by their set-up when it is empty."""
    return params.get('variant') or params.get('setup', 'weakPeriodic')


def strain_bins(strain):
    """Index k of the strain interval STEP k <= strain < STEP (k + 1) of each frame."""
    return np.floor(np.asarray(strain, float) / STEP + 1e-9).astype(int)


def means_over_intervals(frames, by, cols):
    """Per strain interval and `by` bin, the mean of each column over the frames that have a value, and
    their number (column <col>Records)."""
    g = frames.assign(strainBin=strain_bins(frames.strain)).groupby(['strainBin', by])
    out = g[cols].mean()
    for c in cols:
        out[c + 'Records'] = g[c].count()
    return out.reset_index()


# per-frame file -> (averaged file, height-bin column, value columns)
MEANS = {'profile.csv': ('profile-means.csv', 'yOverH', ['vxOverV']),
         'sides.csv': ('sides-means.csv', 'bin', ['vLeftOverV', 'vRightOverV'])}


def keep_means(run):
    """Write the averaged form of a run's per-frame files (MEANS) next to them, where it is missing or older;
    returns the paths written."""
    written = []
    for full, (means, by, cols) in MEANS.items():
        src, dst = os.path.join(run, full), os.path.join(run, means)
        if os.path.exists(src) and (not os.path.exists(dst) or os.path.getmtime(dst) < os.path.getmtime(src)):
            m = means_over_intervals(pd.read_csv(src, comment='#'), by, cols)
            with open(dst, 'w') as f:
                f.write('# %s averaged over strain intervals of %g (strainBin k: %g k <= strain < %g (k + 1)); '
                        '<column>Records: frames with a value\n' % (full, STEP, STEP, STEP))
                m.to_csv(f, index=False, float_format='%.7g')
            written.append(dst)
    return written


def read_frames(run, full):
    """A run's per-frame file, else its averaged form (MEANS), else None."""
    for name in (full, MEANS[full][0]):
        path = os.path.join(run, name)
        if os.path.exists(path):
            return pd.read_csv(path, comment='#')
    return None


def window_means(frames, lo, hi, by, cols):
    """Mean of each column per `by` bin over the window lo <= strain <= hi, from per-frame rows or from their
    averaged form (whose window must lie on the STEP grid: ValueError otherwise)."""
    if 'strainBin' not in frames:
        return frames[in_window(frames.strain, lo, hi)].groupby(by)[cols].mean()
    a, b = lo / STEP, hi / STEP
    if abs(a - round(a)) > 1e-6 or abs(b - round(b)) > 1e-6:
        raise ValueError('window %g-%g: this run keeps its profiles averaged over strain intervals of %g only; '
                         'choose window ends on that grid' % (lo, hi, STEP))
    w = frames[(frames.strainBin >= round(a)) & (frames.strainBin < round(b))]
    out = {}
    for c in cols:
        n = w[c + 'Records']
        out[c] = (w[c].fillna(0) * n).groupby(w[by]).sum() / n.groupby(w[by]).sum().replace(0, np.nan)
    return pd.DataFrame(out)


def load(run):
    """(params, series, profile) of a run folder; profile is per-frame, averaged (keep_means) or None."""
    params = json.load(open(os.path.join(run, 'params.json')))
    series = pd.read_csv(os.path.join(run, 'series.csv'), comment='#')
    profile = read_frames(run, 'profile.csv')
    events = os.path.join(run, 'events.csv')
    if os.path.exists(events):  # identifications that found no boundary (kept the last one) and re-cuts: the whole run's
        ev = pd.read_csv(events, comment='#')
        params['_failedIdentifications'] = int(((ev.get('event', 'identification') == 'identification') & (ev.status != 'ok')).sum())
    return params, series, profile


def in_window(strain, lo, hi):
    return (strain >= lo) & (strain <= hi)


def profile_slope(profile, lo, hi):
    """Slope of the window's mean vx/V against y/H over the central 60 % of the height, divided by the nominal 2
    (NaN without a profile)."""
    if profile is None:
        return np.nan
    mean = window_means(profile, lo, hi, 'yOverH', ['vxOverV']).vxOverV
    mid = mean[(mean.index > 0.2) & (mean.index < 0.8)].dropna()
    return np.polyfit(mid.index.values, mid.values, 1)[0] / 2 if len(mid) >= 2 else np.nan


def run_values(params, series, profile, lo, hi):
    """{quantity: value} of one run: window means, the whole run's largest loss and its CPU cost."""
    s = series[in_window(series.strain, lo, hi)]
    out = {q: (s[q].mean() if q in s and len(s) else np.nan) for q in SERIES_Q}
    out['shearRateRatio'] = profile_slope(profile, lo, hi)
    out['maxLost'] = float(series.nLost.max())
    out['cpuSecondsPerStrain'] = float(params.get('cpuSecondsPerStrain', np.nan))
    out['degraded'] = float(params.get('status', 'ok') != 'ok')  # its mean: the fraction of runs not 'ok'
    out['failedIdentifications'] = float(params.get('_failedIdentifications', np.nan))
    return out


def side_difference(run, lo, hi):
    """Per height bin, the window's mean of (vx left - vx right) / V of a weak-periodic run (sides.csv), or None."""
    s = read_frames(run, 'sides.csv')
    if s is None:
        return None
    m = window_means(s, lo, hi, 'bin', ['vLeftOverV', 'vRightOverV'])
    if not len(m):
        return None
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
        if profile is None:  # shearRateRatio is NaN for it
            info.setdefault('_noProfile', []).append(run)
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
    short, bare = info.get('_short', []), info.get('_noProfile', [])
    info = {k: v for k, v in info.items() if not k.startswith('_')}
    n = sorted({p['nParticles'] for ps in info.values() for p in ps})
    lines = ['Shear comparison over strain %g-%g, N = %s, runs per set-up: %s' % (
        lo, hi, ','.join(map(str, n)), ', '.join('%s %d' % (s, len(info[s])) for s in sorted(info)))]
    if short:
        lines.append('left out, broke down before strain %g: %s' % (hi, ', '.join('%s (at %.3g)' % (os.path.basename(r), g) for r, g in short)))
    if bare:
        lines.append('no velocity profile (profile.csv or profile-means.csv), shearRateRatio not counted: %s'
                     % ', '.join(os.path.basename(r) for r in bare))
    lines += [
        '%-20s %-22s %12s %10s %14s' % ('quantity', 'setup', 'mean', 'stderr', 'vs cell [%]')]
    for _, r in table.iterrows():
        d = '' if np.isnan(r.diffToCellPercent) else '%+.1f +- %.1f' % (r.diffToCellPercent, r.diffStderrPercent)
        lines.append('%-20s %-22s %12.4g %10.2g %14s' % (r.quantity, r.setup, r['mean'], r.stderr, d))
    return '\n'.join(lines) + '\n'


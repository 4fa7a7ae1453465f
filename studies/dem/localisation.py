"""The localisation of the shear (studies/localisation.py is its command line, whose --help says what it writes): per
run of the shear comparison and strain window, the centroid, width and peak of the shear rate across the layer's
height, from the run's mean velocity profile, and their means and spreads over seeds. Reads run folders only."""
import glob
import json
import os

import numpy as np
import pandas as pd

from dem import comparison

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), '..', '..'))  # the repository
COMPARISON = os.path.join(ROOT, 'studies', 'results', 'shear-comparison')  # the committed runs it reads by default
RESULTS = os.path.join(ROOT, 'studies', 'results', 'localisation')
WINDOWS = [(1.0, 1.5), (2.0, 10.0)]
UNIFORM_WIDTH = float(np.std(np.arange(0.1, 0.95, 0.1)))  # 9 bin gaps at y/H = 0.1 ... 0.9


def band(profile):
    """(centroid, width, peakOverMean) of the shear rate of a mean profile (a Series vx/V indexed by y/H)."""
    p = profile.dropna().sort_index()
    if len(p) < 3:
        return np.nan, np.nan, np.nan
    y, v = p.index.values.astype(float), p.values.astype(float)
    rate = np.abs(np.diff(v)) / np.diff(y)
    yc = 0.5 * (y[1:] + y[:-1])
    if not rate.sum() > 0:
        return np.nan, np.nan, np.nan
    c = float(np.sum(rate * yc) / rate.sum())
    return c, float(np.sqrt(np.sum(rate * (yc - c) ** 2) / rate.sum())), float(rate.max() / rate.mean())


def runs_of(folder):
    """(params, run folder) of every run under the comparison folder that keeps a velocity profile."""
    out = []
    for run in sorted(glob.glob(os.path.join(folder, 'N*-I*', '*'))):
        if os.path.isdir(run) and os.path.exists(os.path.join(run, 'params.json')) and comparison.read_frames(run, 'profile.csv') is not None:
            out.append((json.load(open(os.path.join(run, 'params.json'))), run))
    return out


def measure(folder, windows=WINDOWS):
    """localisation.csv's rows: per run under the comparison folder (runs_of) and window (lo, hi) that it reached,
    band()'s three values of the window's mean profile."""
    rows = []
    for params, run in runs_of(folder):
        profile = comparison.read_frames(run, 'profile.csv')
        reached = float(params.get('strainReached', params.get('strain', 0)))
        for lo, hi in windows:
            if reached < hi - 1e-6:
                continue  # a run stopped before the window's end (a set-up that broke down) has no value there
            c, w, peak = band(comparison.window_means(profile, lo, hi, 'yOverH', ['vxOverV']).vxOverV)
            rows.append(dict(nParticles=int(params['nParticles']), inertial=float(params['inertial']),
                             setup=comparison.group_of(params), seed=int(params['seed']), window='%g-%g' % (lo, hi),
                             centroid=c, width=w, peakOverMean=peak, run=os.path.relpath(run, folder)))
    return pd.DataFrame(rows)


def summarise(t):
    """localisation-summary.csv's rows: per N, I, set-up and window, the runs and each value's mean and standard
    deviation over them (NaN for one run)."""
    out = []
    for key, g in t.groupby(['nParticles', 'inertial', 'setup', 'window']):
        row = dict(zip(['nParticles', 'inertial', 'setup', 'window'], key), runs=len(g))
        for q in ('centroid', 'width', 'peakOverMean'):
            row[q] = g[q].mean()
            row[q + 'Sd'] = g[q].std(ddof=1) if len(g) > 1 else np.nan
        out.append(row)
    return pd.DataFrame(out)


def parse_windows(text):
    """[(lo, hi)] of strain windows written 'LO-HI,LO-HI' with 0 <= LO < HI; ValueError otherwise."""
    try:
        windows = [tuple(float(x) for x in w.split('-')) for w in text.split(',')]
    except ValueError:
        windows = None
    if not windows or not all(len(w) == 2 and 0 <= w[0] < w[1] for w in windows):
        raise ValueError('LO-HI pairs with 0 <= LO < HI, comma-separated, got %r' % text)
    return windows


def run(src=COMPARISON, out=RESULTS, windows=WINDOWS):
    """The localisation of the runs under the shear comparison folder `src`, written into `out` (created):
    localisation.csv, localisation-summary.csv and localisation.png. Returns 0; no run with a profile is a
    SystemExit that says so."""
    t = measure(src, windows)
    if not len(t):
        raise SystemExit('localisation: no run with a velocity profile under %s' % src)
    os.makedirs(out, exist_ok=True)
    t.to_csv(os.path.join(out, 'localisation.csv'), index=False, float_format='%.6g')
    s = summarise(t)
    with open(os.path.join(out, 'localisation-summary.csv'), 'w') as f:
        f.write('# shear localisation from %s: mean and standard deviation over seeds; a uniform shear has width %.3f '
                'and peakOverMean 1\n' % (os.path.relpath(src, ROOT) if src.startswith(ROOT) else src, UNIFORM_WIDTH))
        s.to_csv(f, index=False, float_format='%.6g')
    from dem.plots import localisation as plots
    path = plots.figure(out)
    print(s.to_string(index=False))
    print('localisation: %d runs; wrote %s' % (t.run.nunique(), path))
    return 0

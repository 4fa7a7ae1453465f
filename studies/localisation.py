"""Localisation of the shear: where in the layer's height the shear rate concentrates, per set-up.

Run:  python3.11 studies/localisation.py [--from DIR] [--out DIR] [--windows 1-1.5,2-10]
Reads the shear comparison's run folders (DIR/N*-I*/<run>/, default studies/results/shear-comparison: each run's
velocity profile, per frame or averaged over strain intervals of 0.1) and runs nothing. For each run that keeps a
profile and each strain window (1-1.5, where the vortex study records its fields, and the steady 2-10), the
window's mean profile vx/V against y/H (10 height bins between the driven layers) gives the shear rate between
adjacent bins, |d(vx/V)/d(y/H)|, and from it:
  centroid      the height of the rate's centroid, y/H (0.5: centred; above: towards the top driven layer)
  width         the rate's standard deviation in height, y/H (0.258 for a uniform rate over the 9 bin gaps;
                smaller: a band)
  peakOverMean  the largest rate over the mean rate (1 for a uniform shear)
Writes into --out (default studies/results/localisation):
  localisation.csv          one row per run and window (nParticles, inertial, setup, seed, window, the three values)
  localisation-summary.csv  per N, I, set-up and window: runs, and each value's mean and standard deviation over
                            the seeds (independent runs)
  localisation.png          width and centroid per set-up, N and I, one point per seed (dem.plots.localisation)
"""
import argparse
import glob
import json
import os
import sys

import numpy as np
import pandas as pd

from dem import comparison

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), '..'))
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
    out = []
    for key, g in t.groupby(['nParticles', 'inertial', 'setup', 'window']):
        row = dict(zip(['nParticles', 'inertial', 'setup', 'window'], key), runs=len(g))
        for q in ('centroid', 'width', 'peakOverMean'):
            row[q] = g[q].mean()
            row[q + 'Sd'] = g[q].std(ddof=1) if len(g) > 1 else np.nan
        out.append(row)
    return pd.DataFrame(out)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--from', dest='src', default=os.path.join(ROOT, 'studies', 'results', 'shear-comparison'),
                    help='the shear comparison folder to read (default %(default)s)')
    ap.add_argument('--out', default=os.path.join(ROOT, 'studies', 'results', 'localisation'))
    ap.add_argument('--windows', default=','.join('%g-%g' % w for w in WINDOWS),
                    help='strain windows LO-HI, comma-separated, ends on the 0.1 grid (default %(default)s)')
    a = ap.parse_args(argv)
    try:
        windows = [tuple(float(x) for x in w.split('-')) for w in a.windows.split(',')]
        assert all(len(w) == 2 and 0 <= w[0] < w[1] for w in windows)
    except (ValueError, AssertionError):
        ap.error('--windows: LO-HI pairs with 0 <= LO < HI, comma-separated, got %r' % a.windows)
    t = measure(a.src, windows)
    if not len(t):
        raise SystemExit('localisation: no run with a velocity profile under %s' % a.src)
    os.makedirs(a.out, exist_ok=True)
    t.to_csv(os.path.join(a.out, 'localisation.csv'), index=False, float_format='%.6g')
    s = summarise(t)
    with open(os.path.join(a.out, 'localisation-summary.csv'), 'w') as f:
        f.write('# shear localisation from %s: mean and standard deviation over seeds; a uniform shear has width %.3f '
                'and peakOverMean 1\n' % (os.path.relpath(a.src, ROOT) if a.src.startswith(ROOT) else a.src, UNIFORM_WIDTH))
        s.to_csv(f, index=False, float_format='%.6g')
    from dem.plots import localisation as plots
    path = plots.figure(a.out)
    print(s.to_string(index=False))
    print('localisation: %d runs; wrote %s' % (t.run.nunique(), path))
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))

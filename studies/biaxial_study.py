"""Biaxial study: a flexible membrane (BoundaryPressure on the identified sides) against rigid side walls.

Run:  python3.11 studies/biaxial_study.py [--quick] [--out DIR] [--jobs 2] [--backend local|dask]
Both set-ups on the same packings (studies/run_biaxial.py through studies/dem/sweep.py, resumable), then per run
the peak and residual strength, the volumetric strain and a localisation index, and their means over seeds
with standard errors across seeds (std of the run values / sqrt(seeds), the runs being independent):
  summary.csv   one row per set-up: nRuns, peakFriction (max of (s1-s3)/(s1+s3)), strainAtPeak, residualFriction
                (mean over the last quarter of the axial strain), finalVolumetricStrain (< 0: dilation),
                localisation (share of the summed local shear strain carried by the 20 % most strained disks over
                the last half of the test: 0.2 for a uniform field, more when it localises), sideStraightness (RMS
                deviation of the final contour's side disks from a straight line, in mean diameters), escapedDisks
                (disks whose nearest neighbour's centre is more than 2 mean diameters away at the end: they left the
                sample), each with <name>Err, the standard error across seeds
  runs-summary.csv   the same per run (runs.csv is the sweep's index of the runs); <setup>-s<seed>/ the runs' own
                outputs, plus local-strain.csv (x, y, r, localShearStrain per disk over the last half of the test)
Figures by dem.plots.biaxial (also studies/fig_biaxial.py; reads only these CSV files): biaxial-curves.png,
biaxial-localisation.png. `biaxial_study.py --table [SUMMARY_CSV]` prints the Markdown table of
docs/boundary-pressure.md (dem.tables.biaxial_table).
Full size: N = 2000 disks, seeds 1-3, axial strain 0.2 at inertial number 1e-3. Quick (CI): N = 300, seeds 1-2,
axial strain 0.06.
"""
import json
import os
import sys
import time

import numpy as np
import pandas as pd

from dem import sweep
from dem.tables import biaxial_table as markdown

SETUPS = ('membrane', 'walls')


def write_table(path, n, seeds, strain, snapshots):
    with open(path, 'w') as f:
        f.write('description setup seed nParticles strain snapshots\n')
        for setup in SETUPS:
            for seed in seeds:
                f.write("%s-s%d '%s' %d %d %g '%s'\n" % (setup, seed, setup, seed, n, strain, snapshots))
    return path


def local_shear_strain(x, y, ux, uy, radius):
    """Per disk: the largest shear strain of the displacement gradient fitted (least squares) to the disks whose
    centres lie within `radius` [m] of it: sqrt(((exx - eyy)/2)^2 + exy^2) [-]. NaN with fewer than 4 such disks."""
    from scipy.spatial import cKDTree
    pts = np.column_stack([x, y])
    tree = cKDTree(pts)
    out = np.full(len(x), np.nan)
    for k, nb in enumerate(tree.query_ball_point(pts, radius)):
        if len(nb) < 4:
            continue
        dx = pts[nb] - pts[k]
        du = np.column_stack([ux[nb] - ux[k], uy[nb] - uy[k]])
        grad, *_ = np.linalg.lstsq(dx, du, rcond=None)  # du = dx @ grad, grad[i, j] = d u_j / d x_i
        exx, eyy, exy = grad[0, 0], grad[1, 1], 0.5 * (grad[0, 1] + grad[1, 0])
        out[k] = np.hypot(0.5 * (exx - eyy), exy)
    return out


def localisation_index(strain, share=0.2):
    """Share of the summed local shear strain carried by the `share` most strained disks [-]."""
    s = np.sort(strain[np.isfinite(strain)])[::-1]
    if s.size == 0 or s.sum() <= 0:
        return float('nan')
    return float(s[:max(1, int(round(share * s.size)))].sum() / s.sum())


def escaped(x, y, d):
    """Disks whose nearest neighbour's centre lies more than 2 mean diameters `d` away: outside the sample."""
    from scipy.spatial import cKDTree
    dist, _ = cKDTree(np.column_stack([x, y])).query(np.column_stack([x, y]), k=2)
    return int(np.sum(dist[:, 1] > 2 * d))


def increment(folder, e0, e1):
    """Disks of particles-<e1>.csv with their displacement since particles-<e0>.csv."""
    a = pd.read_csv(os.path.join(folder, 'particles-%g.csv' % e0)).set_index('id')
    b = pd.read_csv(os.path.join(folder, 'particles-%g.csv' % e1)).set_index('id')
    b = b.join(a[['x', 'y']], rsuffix='0', how='inner')
    b['dux'], b['duy'] = b.x - b.x0, b.y - b.y0
    return b.reset_index()


def analyse_run(folder, strain, snaps):
    """One run's measures (see the module doc); also writes local-strain.csv (x, y, r, localShearStrain) there."""
    s = pd.read_csv(os.path.join(folder, 'series.csv'))
    k = int(s.mobilisedFriction.idxmax())
    tail = s[s.axialStrain >= 0.75 * s.axialStrain.max()]
    inc = increment(folder, snaps[len(snaps) // 2 - 1] if len(snaps) > 1 else 0, snaps[-1])
    d = 2 * inc.r.mean()
    inc['localShearStrain'] = local_shear_strain(inc.x.values, inc.y.values, inc.dux.values, inc.duy.values, 2.5 * d)
    inc[['id', 'x', 'y', 'r', 'localShearStrain']].to_csv(os.path.join(folder, 'local-strain.csv'), index=False)
    sides = pd.read_csv(os.path.join(folder, 'sides-final.csv'))
    rms = []
    for side in ('left', 'right'):
        g = sides[sides.side == side]
        if len(g) >= 3:
            fit = np.polyfit(g.y, g.x, 1)
            rms.append(np.sqrt(np.mean((g.x - np.polyval(fit, g.y)) ** 2)) / d)
    return dict(peakFriction=s.mobilisedFriction[k], strainAtPeak=s.axialStrain[k],
                residualFriction=tail.mobilisedFriction.mean(), finalVolumetricStrain=s.volumetricStrain.iloc[-1],
                localisation=localisation_index(inc.localShearStrain.values),
                escapedDisks=escaped(inc.x.values, inc.y.values, d),
                sideStraightness=float(np.mean(rms)) if rms else float('nan'))


def summarise(runs):
    rows = []
    for setup, g in runs.groupby('setup', sort=False):
        row = dict(setup=setup, nRuns=len(g))
        for c in ('peakFriction', 'strainAtPeak', 'residualFriction', 'finalVolumetricStrain', 'localisation',
                  'sideStraightness', 'escapedDisks'):
            if c not in g:
                continue
            v = g[c].dropna()
            row[c] = v.mean()
            row[c + 'Err'] = v.std(ddof=1) / np.sqrt(len(v)) if len(v) > 1 else float('nan')
        rows.append(row)
    return pd.DataFrame(rows)


def main(argv=None):
    argv = list(sys.argv[1:] if argv is None else argv)
    if sweep.table_option(argv, 'biaxial', markdown):  # the docs' table from a summary.csv
        return
    a = sweep.study_arguments(__doc__, os.path.join('out', 'biaxial'), argv)
    if a.quick:
        n, seeds, strain, snaps = 300, [1, 2], 0.06, [0.03, 0.06]
    else:
        n, seeds, strain, snaps = 2000, [1, 2, 3], 0.2, [0.05, 0.1, 0.15, 0.2]
    t0 = time.time()
    table = write_table(os.path.join(a.out, 'runs.table'), n, seeds, strain, ','.join('%g' % e for e in snaps))
    script = os.path.join(sweep.ROOT, 'studies', 'run_biaxial.py')
    res = sweep.sweep(table, script, a.out, jobs=a.jobs, backend=a.backend)
    failed = sorted(name for name, (rc, _) in res.items() if rc != 0)
    if failed:
        raise SystemExit('biaxial study: failed runs (see %s/runs.csv): %s' % (a.out, ', '.join(failed)))
    rows = []
    for name, params in sweep.read_table(table):
        folder = os.path.join(a.out, name)
        with open(os.path.join(folder, 'params.json')) as f:
            meta = json.load(f)
        rows.append(dict(name=name, setup=params['setup'], seed=params['seed'], nParticles=params['nParticles'],
                         cpuSeconds=meta['cpuSeconds'], **analyse_run(folder, strain, snaps)))
    runs = pd.DataFrame(rows)
    runs.to_csv(os.path.join(a.out, 'runs-summary.csv'), index=False)
    summary = summarise(runs)
    with open(os.path.join(a.out, 'summary.csv'), 'w') as f:
        run_seconds = sweep.run_seconds(a.out, [name for name, _ in sweep.read_table(table)])  # runs of earlier calls too
        f.write('# biaxial study: N = %d, seeds %s, axial strain %g; the runs took %.0f s in all (sum over runs, one '
                'thread each); this invocation %.0f s\n' % (n, ','.join(map(str, seeds)), strain, run_seconds, time.time() - t0))
        summary.to_csv(f, index=False)
    print(summary.to_string(index=False), flush=True)
    from dem.plots import biaxial as plots
    plots.figures(a.out)
    print('biaxial study: done in %.0f s; results in %s' % (time.time() - t0, a.out), flush=True)


if __name__ == '__main__':
    main(sys.argv[1:])

"""The biaxial study (studies/biaxial_study.py is its command line, whose --help says what it writes): the table of
runs (studies/run_biaxial.py, a membrane against rigid walls on the same packings), each run's measures, and their
means over seeds with standard errors across seeds. No YADE: the runs are YADE processes of the sweep runner."""
import json
import os
import time

import numpy as np
import pandas as pd

from dem import sweep
from dem.tables import biaxial_table as markdown  # noqa: F401  (the table of docs/boundary-pressure.md)

SETUPS = ('membrane', 'walls')
SUMMARY = os.path.join(sweep.ROOT, 'studies', 'results', 'biaxial', 'summary.csv')  # the committed one


def write_table(path, n, seeds, strain, snapshots):
    """The sweep table at `path`: one run per set-up (SETUPS) and seed, N disks to axial strain `strain`, with
    snapshots at the strains `snapshots` (comma-separated). Returns path."""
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
    """summary.csv's rows from the runs' measures `runs` (one row per run, column setup): per set-up the number of
    runs and each measure's mean over them, with <name>Err, its standard error across seeds (NaN for one run)."""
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


def run(out, quick=False, jobs=2, backend='local'):
    """The study into the folder `out` (created): the runs (finished ones are not repeated), runs-summary.csv,
    summary.csv and the figures. Full size: N = 2000 disks, seeds 1-3, axial strain 0.2; quick (CI): N = 300,
    seeds 1-2, axial strain 0.06. A failed run is a SystemExit that names it."""
    os.makedirs(out, exist_ok=True)
    if quick:
        n, seeds, strain, snaps = 300, [1, 2], 0.06, [0.03, 0.06]
    else:
        n, seeds, strain, snaps = 2000, [1, 2, 3], 0.2, [0.05, 0.1, 0.15, 0.2]
    t0 = time.time()
    table = write_table(os.path.join(out, 'runs.table'), n, seeds, strain, ','.join('%g' % e for e in snaps))
    script = os.path.join(sweep.ROOT, 'studies', 'run_biaxial.py')
    res = sweep.sweep(table, script, out, jobs=jobs, backend=backend)
    failed = sorted(name for name, (rc, _) in res.items() if rc != 0)
    if failed:
        raise SystemExit('biaxial study: failed runs (see %s/runs.csv): %s' % (out, ', '.join(failed)))
    rows = []
    for name, params in sweep.read_table(table):
        folder = os.path.join(out, name)
        with open(os.path.join(folder, 'params.json')) as f:
            meta = json.load(f)
        rows.append(dict(name=name, setup=params['setup'], seed=params['seed'], nParticles=params['nParticles'],
                         cpuSeconds=meta['cpuSeconds'], **analyse_run(folder, strain, snaps)))
    runs = pd.DataFrame(rows)
    runs.to_csv(os.path.join(out, 'runs-summary.csv'), index=False)
    summary = summarise(runs)
    with open(os.path.join(out, 'summary.csv'), 'w') as f:
        run_seconds = sweep.run_seconds(out, [name for name, _ in sweep.read_table(table)])  # runs of earlier calls too
        f.write('# biaxial study: N = %d, seeds %s, axial strain %g; the runs took %.0f s in all (sum over runs, one '
                'thread each); this invocation %.0f s\n' % (n, ','.join(map(str, seeds)), strain, run_seconds, time.time() - t0))
        summary.to_csv(f, index=False)
    print(summary.to_string(index=False), flush=True)
    from dem.plots import biaxial as plots
    plots.figures(out)
    print('biaxial study: done in %.0f s; results in %s' % (time.time() - t0, out), flush=True)
    return 0

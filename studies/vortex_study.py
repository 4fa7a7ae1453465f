"""Vortex study: the vortices of the non-affine displacement in a sheared layer, against the inertial number.

Run:  python3.11 studies/vortex_study.py [--quick] [--no-run] [--out DIR] [--jobs 2] [--backend local|dask]
(--no-run: analyse only the runs already done in DIR; the others are named in summary.csv's first line)
Shear runs (studies/run_shear_box.py through studies/dem/sweep.py, resumable) of the weak-periodic box (contacts
across the seam) and YADE's periodic cell, N = 4000 disks, inertial numbers 1e-3, 3e-3 and 1e-2, to shear strain
1.5, recording every disk's position at each strain step 0.01 from strain 1 on (past the peak). For each run and
strain increment dgamma (0.01, 0.02, 0.05, 0.1 and 0.2), the displacement of every disk over each
non-overlapping increment, less the mean displacement of its band of 2 mean diameters in height (the mean flow
profile, whatever its shape), goes to the census and to the correlation size (studies/dem/vortices.py, coarse-grained
at 2 mean diameters; positions in the material's frame). Writes into DIR:
  census.csv    one row per vortex: run, setup, inertial, dgamma, pair (the increment's index), x, y [m],
                diameterOverD, sign, circulation [m^2] (an increment without a vortex: one row with sign 0)
  correlation.csv   one row per increment: the threshold-free vortex size (studies/vortices.correlation_size:
                where the field's autocorrelation first turns back, over d) and the depth of that minimum
  summary.csv   one row per set-up, inertial number and dgamma: increments, vortices per increment, per unit
                area (times d^2), mean and median census diameter over d, the mean correlation size over d, with
                standard errors across increments (successive increments of one run: correlated, so these
                understate the uncertainty; one seed per setting)
  fig6b-field.csv, fig6b-vortices.csv   the field and vortices of one increment (weak box, smallest I,
                dgamma 0.05) for the redrawn Fig. 6b
`vortex_study.py --table [SUMMARY_CSV]` prints the Markdown table of docs/vortices.md (dem.tables.vortex_table).
Figures by dem.plots.vortices (also studies/fig_vortices.py; reads only these files): vortex-sizes.png (size
distributions per inertial number, both set-ups), vortex-scaling.png (mean size against I with the d I^(-1/2)
scaling and the count per area; and against dgamma), fig6b-vortices.png. Quick (CI): N = 400, inertial numbers
1e-2 and 3e-3, strain 0.5, fields from 0.2.
"""
import json
import os
import sys
import time

import numpy as np
import pandas as pd

from dem import sweep
from dem import vortex_runs
from dem import tables
from dem.tables import vortex_table as markdown

SETUPS = [('weakContact', "'weakPeriodic'", "'contact'"), ('periodicCell', "'periodicCell'", "'velocity'")]
DGAMMAS = vortex_runs.DGAMMAS
FIG_DGAMMA = tables.VORTEX_DGAMMA


def write_table(path, n, inertials, strain, field_from, records, seeds):
    with open(path, 'w') as f:
        f.write('description setup variant coupling nParticles strain inertial records fieldFrom seed\n')
        for name, setup, coupling in SETUPS:
            for i in inertials:
                for s in seeds:
                    f.write("%s-I%g-s%d %s '%s' %s %d %g %g %d %g %d\n"
                            % (name, i, s, setup, name, coupling, n, strain, i, records, field_from, s))
    return path


def summarise(census, corr, areas, dmean):
    out = []
    for (setup, inertial, dg), g in census.groupby(['setup', 'inertial', 'dgamma']):
        c = corr[(corr.setup == setup) & (corr.inertial == inertial) & (corr.dgamma == dg)].correlationSizeOverD.dropna()
        per_pair = g.groupby(['run', 'pair']).sign.apply(lambda s: int((s != 0).sum()))
        sizes = g.diameterOverD.dropna()
        area = np.mean([areas[r] for r in g.run.unique()])
        out.append(dict(setup=setup, inertial=inertial, dgamma=dg, increments=len(per_pair),
                        vorticesPerIncrement=per_pair.mean(),
                        vorticesPerIncrementErr=per_pair.std(ddof=1) / np.sqrt(len(per_pair)) if len(per_pair) > 1 else np.nan,
                        perAreaTimesD2=per_pair.mean() / area * dmean ** 2,
                        meanDiameterOverD=sizes.mean() if len(sizes) else np.nan,
                        meanDiameterErr=sizes.std(ddof=1) / np.sqrt(len(sizes)) if len(sizes) > 1 else np.nan,
                        medianDiameterOverD=sizes.median() if len(sizes) else np.nan, vortices=len(sizes),
                        correlationSizeOverD=c.mean() if len(c) else np.nan,
                        correlationSizeErr=c.std(ddof=1) / np.sqrt(len(c)) if len(c) > 1 else np.nan))
    return pd.DataFrame(out)


def main(argv=None):
    argv = list(sys.argv[1:] if argv is None else argv)
    if sweep.table_option(argv, 'vortex-study', markdown):  # the docs' table from a summary.csv
        return 0
    no_run = '--no-run' in argv  # analyse the runs already done (others are listed as not run)
    if no_run:
        argv.remove('--no-run')
    a = sweep.study_arguments(__doc__, os.path.join('out', 'vortex-study'), argv)
    if a.quick:
        n, inertials, strain, field_from, records, seeds = 400, [1e-2, 3e-3], 0.5, 0.2, 50, [1]
    else:
        n, inertials, strain, field_from, records, seeds = 4000, [1e-2, 3e-3, 1e-3], 1.5, 1.0, 150, [1]
    t0 = time.time()
    table = write_table(os.path.join(a.out, 'runs.table'), n, inertials, strain, field_from, records, seeds)
    _, failed = sweep.study_runs(table, a.out, a.jobs, a.backend, no_run, 'vortex study')
    missing = failed
    rows, corr_rows, areas, dmean = [], [], {}, None
    fig_extra = {}
    for name, params in sweep.read_table(table):
        if name in missing:
            print('vortex study: %s not run (left out of the analysis)' % name, flush=True)
            continue
        folder = os.path.join(a.out, name)
        with open(os.path.join(folder, 'params.json')) as f:
            dmean = json.load(f)['meanDiameter']
        r, c, areas[name], extra = vortex_runs.analyse_run(folder, name, params, dmean, field_of=(FIG_DGAMMA, 0))
        rows += r
        corr_rows += c
        if params['variant'] == 'weakContact' and params['inertial'] == min(inertials) and extra:
            fig_extra = extra
        print('vortex study: %s analysed (%d rows)' % (name, len(r)), flush=True)
    census = pd.DataFrame(rows)
    census.to_csv(os.path.join(a.out, 'census.csv'), index=False)
    corr = pd.DataFrame(corr_rows)
    corr.to_csv(os.path.join(a.out, 'correlation.csv'), index=False)
    summary = summarise(census, corr, areas, dmean)
    with open(os.path.join(a.out, 'summary.csv'), 'w') as f:
        run_seconds = sweep.run_seconds(a.out, [name for name, _ in sweep.read_table(table) if name not in missing])
        f.write('# vortex study: N = %d, inertial numbers %s, fields from strain %g to %g, mean diameter %.6g m; the runs '
                'took %.0f s in all (one thread each); this invocation %.0f s%s\n'
                % (n, ','.join('%g' % i for i in inertials), field_from, strain, dmean, run_seconds, time.time() - t0,
                   '; not run: ' + ', '.join(missing) if missing else ''))
        summary.to_csv(f, index=False)
    if fig_extra:
        fig_extra['field'].to_csv(os.path.join(a.out, 'fig6b-field.csv'), index=False)
        fig_extra['vortices'].to_csv(os.path.join(a.out, 'fig6b-vortices.csv'), index=False)
    print(summary.to_string(index=False), flush=True)
    from dem.plots import vortices as plots
    plots.figures(a.out)
    print('vortex study: done in %.0f s; results in %s' % (time.time() - t0, a.out), flush=True)
    return 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))

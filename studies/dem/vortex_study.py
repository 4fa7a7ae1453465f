"""The vortex study (studies/vortex_study.py is its command line, whose --help says what it writes): the table of
shear runs of studies/run_shear_box.py (the weak box and the periodic cell at several inertial numbers), each run's
census and correlation sizes over strain increments (dem.vortex_runs), and their summary per set-up, inertial number
and increment. No YADE: the runs are YADE processes of the sweep runner."""
import json
import os
import time

import numpy as np
import pandas as pd

from dem import sweep
from dem import vortex_runs
from dem import tables
from dem.tables import vortex_table as markdown  # noqa: F401  (the table of docs/vortices.md)

SETUPS = [('weakContact', "'weakPeriodic'", "'contact'"), ('periodicCell', "'periodicCell'", "'velocity'")]
DGAMMAS = vortex_runs.DGAMMAS
FIG_DGAMMA = tables.VORTEX_DGAMMA
SUMMARY = os.path.join(sweep.ROOT, 'studies', 'results', 'vortex-study', 'summary.csv')  # the committed one


def write_table(path, n, inertials, strain, field_from, records, seeds):
    """The sweep table at `path`: each set-up of SETUPS at each inertial number and seed, N disks to `strain`,
    positions recorded from strain `field_from` on (`records` frames over the run). Returns path."""
    with open(path, 'w') as f:
        f.write('description setup variant coupling nParticles strain inertial records fieldFrom seed\n')
        for name, setup, coupling in SETUPS:
            for i in inertials:
                for s in seeds:
                    f.write("%s-I%g-s%d %s '%s' %s %d %g %g %d %g %d\n"
                            % (name, i, s, setup, name, coupling, n, strain, i, records, field_from, s))
    return path


def summarise(census, corr, areas, dmean):
    """summary.csv's rows: per set-up, inertial number and strain increment, from the census `census`, the
    correlation sizes `corr`, the runs' field areas `areas` ({run: m^2}) and the mean diameter `dmean` [m]."""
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


def run(out, quick=False, jobs=2, backend='local', no_run=False):
    """The study into the folder `out` (created): the runs (finished ones are not repeated; no_run: none run, the
    ones already done analysed and the others named in summary.csv's first line), census.csv, correlation.csv,
    summary.csv, the Fig. 6b files and the figures. Full size: N = 4000, I = 1e-2, 3e-3, 1e-3, strain 1.5, fields
    from 1; quick (CI): N = 400, I = 1e-2 and 3e-3, strain 0.5, fields from 0.2. Returns 0; a failed run is a
    SystemExit that names it."""
    os.makedirs(out, exist_ok=True)
    if quick:
        n, inertials, strain, field_from, records, seeds = 400, [1e-2, 3e-3], 0.5, 0.2, 50, [1]
    else:
        n, inertials, strain, field_from, records, seeds = 4000, [1e-2, 3e-3, 1e-3], 1.5, 1.0, 150, [1]
    t0 = time.time()
    table = write_table(os.path.join(out, 'runs.table'), n, inertials, strain, field_from, records, seeds)
    _, failed = sweep.study_runs(table, out, jobs, backend, no_run, 'vortex study')
    missing = failed
    rows, corr_rows, areas, dmean = [], [], {}, None
    fig_extra = {}
    for name, params in sweep.read_table(table):
        if name in missing:
            print('vortex study: %s not run (left out of the analysis)' % name, flush=True)
            continue
        folder = os.path.join(out, name)
        with open(os.path.join(folder, 'params.json')) as f:
            dmean = json.load(f)['meanDiameter']
        r, c, areas[name], extra = vortex_runs.analyse_run(folder, name, params, dmean, field_of=(FIG_DGAMMA, 0))
        rows += r
        corr_rows += c
        if params['variant'] == 'weakContact' and params['inertial'] == min(inertials) and extra:
            fig_extra = extra
        print('vortex study: %s analysed (%d rows)' % (name, len(r)), flush=True)
    census = pd.DataFrame(rows)
    census.to_csv(os.path.join(out, 'census.csv'), index=False)
    corr = pd.DataFrame(corr_rows)
    corr.to_csv(os.path.join(out, 'correlation.csv'), index=False)
    summary = summarise(census, corr, areas, dmean)
    with open(os.path.join(out, 'summary.csv'), 'w') as f:
        run_seconds = sweep.run_seconds(out, [name for name, _ in sweep.read_table(table) if name not in missing])
        f.write('# vortex study: N = %d, inertial numbers %s, fields from strain %g to %g, mean diameter %.6g m; the runs '
                'took %.0f s in all (one thread each); this invocation %.0f s%s\n'
                % (n, ','.join('%g' % i for i in inertials), field_from, strain, dmean, run_seconds, time.time() - t0,
                   '; not run: ' + ', '.join(missing) if missing else ''))
        summary.to_csv(f, index=False)
    if fig_extra:
        fig_extra['field'].to_csv(os.path.join(out, 'fig6b-field.csv'), index=False)
        fig_extra['vortices'].to_csv(os.path.join(out, 'fig6b-vortices.csv'), index=False)
    print(summary.to_string(index=False), flush=True)
    from dem.plots import vortices as plots
    plots.figures(out)
    print('vortex study: done in %.0f s; results in %s' % (time.time() - t0, out), flush=True)
    return 0

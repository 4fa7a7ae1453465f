"""The shear comparison (studies/shear_comparison.py is its command line, whose --help says what it writes): the
weak-periodic box, with either coupling, against YADE's periodic cell and rigid walls, one table of runs of
studies/run_shear_box.py per (N, inertial number), and the packings of the study's own making; and write_comparison,
the comparison of any set of shear runs over a strain window written with its figures (also studies/compare_shear.py).
The table itself is dem.comparison's, the figures dem.plots.compare_shear's. No YADE: the runs are YADE processes of
the sweep runner."""
import os
import time

import pandas as pd

from dem import comparison, sweep
from dem.plots import compare_shear

# (group, setup, coupling, recutOverhang); weakContactNoRecut, the pure box whose seam tilts, only at N = 400
GROUPS = [('periodicCell', "'periodicCell'", "'velocity'", 0.25), ('walls', "'walls'", "'velocity'", 0.25),
          ('weakVelocity', "'weakPeriodic'", "'velocity'", 0.25), ('weakContact', "'weakPeriodic'", "'contact'", 0.25),
          ('weakContactNoRecut', "'weakPeriodic'", "'contact'", 0)]
NO_RECUT_AT = (400,)
# packings of the study's own making, not from the compaction (studies/make_packings.py): sheared from packing=
PACKINGS = os.path.join(sweep.ROOT, 'studies', 'results', 'packings')
PACKING_GROUPS = [('weakContact', "'weakPeriodic'", "'contact'"), ('walls', "'walls'", "'velocity'")]


def write_comparison(runs, lo, hi, out, skip_short=False, verbose=True):
    """dem.comparison.compare() over [lo, hi] written into `out`: comparison.csv, sides.csv, comparison.txt and the
    figures (dem.plots.compare_shear); each run folder also gets its averaged profiles (comparison.keep_means).
    Returns the table."""
    os.makedirs(out, exist_ok=True)
    for run in runs:
        comparison.keep_means(run)
    table, info, sides = comparison.compare(runs, lo, hi, skip_short=skip_short)
    table.to_csv(os.path.join(out, 'comparison.csv'), index=False)
    sides.to_csv(os.path.join(out, 'sides.csv'), index=False)
    text = comparison.text_table(table, info, lo, hi)
    open(os.path.join(out, 'comparison.txt'), 'w').write(text)
    paths = compare_shear.figures(runs, out, lo, hi)
    if verbose:
        print(text, end='')
        for p in paths + [os.path.join(out, 'comparison.csv'), os.path.join(out, 'comparison.txt')]:
            print('wrote', p)
    return table


def write_packing_table(path, packings, strain, inertial):
    """The sweep table at `path` of the packings `packings` ((name, CSV path)) sheared by each of
    PACKING_GROUPS to `strain` at inertial number `inertial`. Returns path."""
    with open(path, 'w') as f:
        f.write('description setup variant coupling vertical strain inertial records packing\n')
        for name, csv in packings:
            for group, setup, coupling in PACKING_GROUPS:
                f.write("%s-%s %s '%s' %s 0 %g %g %d '%s'\n" % (name, group, setup, group, coupling, strain, inertial,
                                                             int(100 * strain), csv))
    return path


def packing_part(out, jobs, backend, strain, windows, script, reference, no_run=False):
    """The packings' runs (weak box with contacts and walls, I = 1e-2) into out/packings/, each compared with the
    compacted N = 400 periodic cell's runs in `reference` (a folder of this study). Returns summary rows."""
    packings = sorted((f[:-4], os.path.join(PACKINGS, f)) for f in os.listdir(PACKINGS) if f.endswith('.csv'))
    folder = os.path.join(out, 'packings')
    os.makedirs(folder, exist_ok=True)
    table = write_packing_table(os.path.join(folder, 'runs.table'), packings, strain, 1e-2)
    print('shear-comparison: packings %s: %d runs into %s' % (', '.join(n for n, _ in packings), len(sweep.read_table(table)), folder), flush=True)
    if not no_run:
        sweep.sweep(table, script, folder, jobs=jobs, backend=backend)
    cells = [os.path.join(reference, d) for d in sorted(os.listdir(reference)) if d.startswith('periodicCell-s')
             and os.path.exists(os.path.join(reference, d, 'series.csv'))] if os.path.isdir(reference) else []
    rows = []
    for name, _ in packings:
        runs = [os.path.join(folder, r) for r, _ in sweep.read_table(table) if r.startswith(name + '-')
                and os.path.exists(os.path.join(folder, r, 'series.csv'))]
        for lo, hi in windows:
            t = write_comparison(runs + cells, lo, hi, os.path.join(folder, name, 'window-%g-%g' % (lo, hi)),
                                            skip_short=True)
            t.insert(0, 'packing', name)
            t.insert(0, 'inertial', 1e-2)
            t.insert(0, 'nParticles', 400)
            rows.append(t)
    return rows


def write_table(path, n, inertial, seeds, strain, groups=None):
    """The sweep table at `path` of one (N, inertial number): each group of GROUPS (only `groups`, when given;
    weakContactNoRecut only at NO_RECUT_AT) at each seed, to `strain`. Returns path."""
    with open(path, 'w') as f:
        f.write('description setup variant coupling vertical seed nParticles strain inertial records recutOverhang\n')
        for name, setup, coupling, overhang in GROUPS:
            if groups and name not in groups or (not overhang and n not in NO_RECUT_AT):
                continue
            for seed in seeds:
                f.write("%s-s%d %s '%s' %s 0 %d %d %g %g %d %g\n"
                        % (name, seed, setup, name, coupling, seed, n, strain, inertial, int(100 * strain), overhang))
    return path


def run(out, quick=False, jobs=2, backend='local', combos=None, groups=None, no_run=False):
    """The study into the folder `out` (created): per (N, inertial number) folder N<N>-I<I>/ its runs (finished ones
    are not repeated) and windows, the packings' part at full size, and summary.csv. combos: only these folders
    (names N<N>-I<I>, and 'packings'); groups: only these groups (GROUPS' names); no_run: compare the runs already in
    the folders (their runs.table), run nothing. Quick (CI): N = 200, I = 1e-2, seeds 1-2, strain 1.2. Returns 0."""
    os.makedirs(out, exist_ok=True)
    combos, groups = set(combos) if combos else None, set(groups) if groups else None
    script = os.path.join(sweep.ROOT, 'studies', 'run_shear_box.py')
    if quick:
        plan, strain, windows = [(200, 1e-2, [1, 2])], 1.2, [(0.2, 0.6), (0.6, 1.2)]
    else:  # the cheap combinations first, so that a partial run already holds complete comparisons
        plan = [(400, 1e-2, [1, 2, 3]), (1600, 1e-2, [1, 2, 3]), (400, 1e-3, [1, 2, 3]), (1600, 1e-3, [1, 2, 3])]
        strain, windows = 10.0, [(0.2, 0.6), (2.0, 10.0)]
    t0 = time.time()
    summary = []
    packings = not quick and (not combos or 'packings' in combos)
    if combos:
        plan = [(n, i, s) for n, i, s in plan if 'N%d-I%g' % (n, i) in combos]
    for n, inertial, seeds in plan:
        folder = os.path.join(out, 'N%d-I%g' % (n, inertial))
        os.makedirs(folder, exist_ok=True)
        table = os.path.join(folder, 'runs.table')
        if not (no_run and os.path.exists(table)):
            write_table(table, n, inertial, seeds, strain, groups)
        print('shear-comparison: N = %d, I = %g: %d runs into %s' % (n, inertial, len(sweep.read_table(table)), folder), flush=True)
        res = {} if no_run else sweep.sweep(table, script, folder, jobs=jobs, backend=backend)
        failed = sorted(name for name, (rc, _) in res.items() if rc != 0)
        if failed:  # a set-up that breaks down is a result too: its runs count in the windows they reached
            print('shear-comparison: failed runs (see %s/runs.csv): %s' % (folder, ', '.join(failed)), flush=True)
        runs = [os.path.join(folder, name) for name, _ in sweep.read_table(table)
                if os.path.exists(os.path.join(folder, name, 'series.csv'))]
        for lo, hi in windows:
            window = os.path.join(folder, 'window-%g-%g' % (lo, hi))
            t = write_comparison(runs, lo, hi, window, skip_short=True)
            t.insert(0, 'packing', '')
            t.insert(0, 'inertial', inertial)
            t.insert(0, 'nParticles', n)
            summary.append(t)
    if packings:
        summary += packing_part(out, jobs, backend, strain, windows, script, os.path.join(out, 'N400-I0.01'), no_run)
    table = pd.concat(summary, ignore_index=True)
    path = os.path.join(out, 'summary.csv')
    with open(path, 'w') as f:
        f.write('# shear comparison, seeds %s, strain %g; %s (the runs\' times are in each folder\'s runs.csv)\n'
                % ('; '.join('N%d-I%g: %s' % (n, i, ','.join(map(str, s))) for n, i, s in plan), strain,
                   'compared without running (--no-run)' if no_run else 'wall time %.0f s on %d jobs (this invocation; '
                   'finished runs are not rerun)' % (time.time() - t0, jobs)))
        table.to_csv(f, index=False)
    print('shear-comparison: done; %s' % path, flush=True)
    return 0

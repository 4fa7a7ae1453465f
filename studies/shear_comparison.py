"""Shear comparison study: the weak-periodic box, with either coupling, against YADE's periodic cell and
rigid walls.

Run:  python3.11 studies/shear_comparison.py [--quick] [--out DIR] [--jobs 2] [--backend local|dask]
One sweep per (N, inertial number) through studies/dem/sweep.py (resumable: a rerun skips finished runs),
then dem.comparison (studies/compare_shear.py's table) over two windows of the same runs, strain 0.2-0.6 (the transient) and
2-10 (the steady state: about 5 units of strain give a mean to a few per cent at N = 400).
Groups (the `variant` label of each run):
  periodicCell   YADE's periodic cell, the ground truth for periodicity
  walls          rigid side walls
  weakVelocity   the weak box with the paper's velocity coupling (eq. 7, vx only) and the mean-width spring
  weakContact    the weak box with contacts across the seam (WeakPeriodicEngine coupling='contact'), re-cut
  weakContactNoRecut   the same never re-cut (recutOverhang=0), at N = 400 only: the pure box's strain limit
Full size: N = 400 and 1600, inertial numbers 1e-2 and 1e-3, seeds 1-3, each
run to strain 10, folders N<N>-I<I>/ each with window-0.2-0.6/ and window-2-10/ (comparison.csv/.txt and figures), and
summary.csv over all folders and windows. The standard error of a mean is taken across the seeds
(independent runs): std(run means)/sqrt(seeds). A run that breaks down counts in the windows it reached
(the tables list it otherwise). --combos N400-I0.01,N1600-I0.001 runs only those folders, --groups
periodicCell,weakContact only those groups. Quick (CI): N = 200, I = 1e-2, seeds 1-2, strain 1.2,
windows 0.2-0.6 and 0.6-1.2. --no-run: compare the runs already in the folders (their runs.table), run nothing. `--combos packings` (part of the full size): the packings in
studies/results/packings/ (studies/make_packings.py: settled under gravity, not compacted),
sheared by the weak box with contacts and between walls at I = 1e-2 to the same strain, each compared with
the compacted N = 400 cell's runs (summary.csv rows with `packing` set).
Cost: a weak box of N = 400 at I = 1e-2 takes about 90 CPU s to strain 10, one of N = 1600 about four times
that; at I = 1e-3 ten times as many steps. The run times are in each folder's runs.csv, the invocation's wall
time in the first line of summary.csv.
"""
import os
import sys
import time

import pandas as pd

from dem import comparison, sweep

# (group, setup, coupling, recutOverhang); weakContactNoRecut, the pure box whose seam tilts, only at N = 400
GROUPS = [('periodicCell', "'periodicCell'", "'velocity'", 0.25), ('walls', "'walls'", "'velocity'", 0.25),
          ('weakVelocity', "'weakPeriodic'", "'velocity'", 0.25), ('weakContact', "'weakPeriodic'", "'contact'", 0.25),
          ('weakContactNoRecut', "'weakPeriodic'", "'contact'", 0)]
NO_RECUT_AT = (400,)
# packings of the study's own making, not from the compaction (studies/make_packings.py): sheared from packing=
PACKINGS = os.path.join(sweep.ROOT, 'studies', 'results', 'packings')
PACKING_GROUPS = [('weakContact', "'weakPeriodic'", "'contact'"), ('walls', "'walls'", "'velocity'")]


def write_packing_table(path, packings, strain, inertial):
    with open(path, 'w') as f:
        f.write('description setup variant coupling vertical strain inertial records packing\n')
        for name, csv in packings:
            for group, setup, coupling in PACKING_GROUPS:
                f.write("%s-%s %s '%s' %s 0 %g %g %d '%s'\n" % (name, group, setup, group, coupling, strain, inertial,
                                                             int(100 * strain), csv))
    return path


def packing_part(a, strain, windows, script, reference, no_run=False):
    """The packings' runs (weak box with contacts and walls, I = 1e-2), each compared with the compacted
    N = 400 periodic cell's runs in `reference` (a folder of this study). Returns summary rows."""
    packings = sorted((f[:-4], os.path.join(PACKINGS, f)) for f in os.listdir(PACKINGS) if f.endswith('.csv'))
    folder = os.path.join(a.out, 'packings')
    os.makedirs(folder, exist_ok=True)
    table = write_packing_table(os.path.join(folder, 'runs.table'), packings, strain, 1e-2)
    print('shear-comparison: packings %s: %d runs into %s' % (', '.join(n for n, _ in packings), len(sweep.read_table(table)), folder), flush=True)
    if not no_run:
        sweep.sweep(table, script, folder, jobs=a.jobs, backend=a.backend)
    cells = [os.path.join(reference, d) for d in sorted(os.listdir(reference)) if d.startswith('periodicCell-s')
             and os.path.exists(os.path.join(reference, d, 'series.csv'))] if os.path.isdir(reference) else []
    rows = []
    for name, _ in packings:
        runs = [os.path.join(folder, r) for r, _ in sweep.read_table(table) if r.startswith(name + '-')
                and os.path.exists(os.path.join(folder, r, 'series.csv'))]
        for lo, hi in windows:
            t = comparison.write_comparison(runs + cells, lo, hi, os.path.join(folder, name, 'window-%g-%g' % (lo, hi)),
                                            skip_short=True)
            t.insert(0, 'packing', name)
            t.insert(0, 'inertial', 1e-2)
            t.insert(0, 'nParticles', 400)
            rows.append(t)
    return rows


def write_table(path, n, inertial, seeds, strain, groups=None):
    with open(path, 'w') as f:
        f.write('description setup variant coupling vertical seed nParticles strain inertial records recutOverhang\n')
        for name, setup, coupling, overhang in GROUPS:
            if groups and name not in groups or (not overhang and n not in NO_RECUT_AT):
                continue
            for seed in seeds:
                f.write("%s-s%d %s '%s' %s 0 %d %d %g %g %d %g\n"
                        % (name, seed, setup, name, coupling, seed, n, strain, inertial, int(100 * strain), overhang))
    return path


def main(argv=None):
    argv = list(sys.argv[1:] if argv is None else argv)
    picks = {}  # --combos N400-I0.01,N1600-I0.01 / --groups periodicCell,weakContact: only these
    for opt in ('--combos', '--groups'):
        if opt in argv:
            k = argv.index(opt)
            picks[opt] = set(argv[k + 1].split(','))
            del argv[k:k + 2]
    combos, groups = picks.get('--combos'), picks.get('--groups')
    no_run = '--no-run' in argv  # compare the runs already there, run nothing
    if no_run:
        argv.remove('--no-run')
    a = sweep.study_arguments(__doc__, os.path.join('out', 'shear-comparison'), argv)
    script = os.path.join(sweep.ROOT, 'studies', 'run_shear_box.py')
    if a.quick:
        plan, strain, windows = [(200, 1e-2, [1, 2])], 1.2, [(0.2, 0.6), (0.6, 1.2)]
    else:  # the cheap combinations first, so that a partial run already holds complete comparisons
        plan = [(400, 1e-2, [1, 2, 3]), (1600, 1e-2, [1, 2, 3]), (400, 1e-3, [1, 2, 3]), (1600, 1e-3, [1, 2, 3])]
        strain, windows = 10.0, [(0.2, 0.6), (2.0, 10.0)]
    t0 = time.time()
    summary = []
    packings = not a.quick and (not combos or 'packings' in combos)
    if combos:
        plan = [(n, i, s) for n, i, s in plan if 'N%d-I%g' % (n, i) in combos]
    for n, inertial, seeds in plan:
        folder = os.path.join(a.out, 'N%d-I%g' % (n, inertial))
        os.makedirs(folder, exist_ok=True)
        table = os.path.join(folder, 'runs.table')
        if not (no_run and os.path.exists(table)):
            write_table(table, n, inertial, seeds, strain, groups)
        print('shear-comparison: N = %d, I = %g: %d runs into %s' % (n, inertial, len(sweep.read_table(table)), folder), flush=True)
        res = {} if no_run else sweep.sweep(table, script, folder, jobs=a.jobs, backend=a.backend)
        failed = sorted(name for name, (rc, _) in res.items() if rc != 0)
        if failed:  # a set-up that breaks down is a result too: its runs count in the windows they reached
            print('shear-comparison: failed runs (see %s/runs.csv): %s' % (folder, ', '.join(failed)), flush=True)
        runs = [os.path.join(folder, name) for name, _ in sweep.read_table(table)
                if os.path.exists(os.path.join(folder, name, 'series.csv'))]
        for lo, hi in windows:
            out = os.path.join(folder, 'window-%g-%g' % (lo, hi))
            t = comparison.write_comparison(runs, lo, hi, out, skip_short=True)
            t.insert(0, 'packing', '')
            t.insert(0, 'inertial', inertial)
            t.insert(0, 'nParticles', n)
            summary.append(t)
    if packings:
        summary += packing_part(a, strain, windows, script, os.path.join(a.out, 'N400-I0.01'), no_run)
    table = pd.concat(summary, ignore_index=True)
    path = os.path.join(a.out, 'summary.csv')
    with open(path, 'w') as f:
        f.write('# shear comparison, seeds %s, strain %g; %s (the runs\' times are in each folder\'s runs.csv)\n'
                % ('; '.join('N%d-I%g: %s' % (n, i, ','.join(map(str, s))) for n, i, s in plan), strain,
                   'compared without running (--no-run)' if no_run else 'wall time %.0f s on %d jobs (this invocation; '
                   'finished runs are not rerun)' % (time.time() - t0, a.jobs)))
        table.to_csv(f, index=False)
    print('shear-comparison: done; %s' % path, flush=True)
    return 0


if __name__ == '__main__':
    sys.exit(main())

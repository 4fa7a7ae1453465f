"""Shear comparison study: the weak-periodic box, with either coupling, against YADE's periodic cell and
rigid walls.

Run:  python3.11 studies/shear_comparison.py [--quick] [--out DIR] [--jobs 2] [--backend local|dask]
One sweep per (N, inertial number) through studies/dem/sweep.py (resumable: a rerun skips finished runs),
then studies/compare_shear.py over two windows of the same runs, strain 0.2-0.6 (the transient) and
2-5 (the steady state, which needs about 5 units of strain to know a mean to a few per cent at N = 400).
Groups (the `variant` label of each run):
  periodicCell   YADE's periodic cell, the ground truth for periodicity
  walls          rigid side walls
  weakVelocity   the weak box with the paper's velocity coupling (eq. 7, vx only) and the mean-width spring
  weakContact    the weak box with contacts across the seam (WeakPeriodicEngine coupling='contact')
Full size: N = 400 and 1600, inertial numbers 1e-2 and 1e-3, seeds 1-3, each run to strain 5: 48 runs,
folders N<N>-I<I>/ each with window-0.2-0.6/ and window-2-5/ (comparison.csv/.txt and figures), and
summary.csv over all folders and windows. The standard error of a mean is taken across the seeds
(independent runs): std(run means)/sqrt(seeds). A run that breaks down counts in the windows it reached
(the tables list it otherwise). --combos N400-I0.01,N1600-I0.001 runs only those folders, --groups
periodicCell,weakContact only those groups. Quick (CI): N = 200, I = 1e-2, seeds 1-2, strain 1.2,
windows 0.2-0.6 and 0.6-1.2.
Run time on 2 cores (2026-12-15): the folders N400-I0.01, N1600-I0.01 and N400-I0.001 took 1415 s together
(the first line of summary.csv); N1600-I0.001 takes about ten times as long as N1600-I0.01 (ten times the
steps), about 2 h, and is not in the committed results.
"""
import os
import sys
import time

import pandas as pd

import compare_shear
from dem import sweep

# (group, setup, coupling, recutOverhang); weakContactNoRecut, the pure box whose seam tilts, only at N = 400
GROUPS = [('periodicCell', "'periodicCell'", "'velocity'", 0.25), ('walls', "'walls'", "'velocity'", 0.25),
          ('weakVelocity', "'weakPeriodic'", "'velocity'", 0.25), ('weakContact', "'weakPeriodic'", "'contact'", 0.25),
          ('weakContactNoRecut', "'weakPeriodic'", "'contact'", 0)]
NO_RECUT_AT = (400,)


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
    a = sweep.study_arguments(__doc__, os.path.join('out', 'shear-comparison'), argv)
    script = os.path.join(sweep.ROOT, 'studies', 'run_shear_box.py')
    if a.quick:
        plan, strain, windows = [(200, 1e-2, [1, 2])], 1.2, [(0.2, 0.6), (0.6, 1.2)]
    else:  # the cheap combinations first, so that a partial run already holds complete comparisons
        plan = [(400, 1e-2, [1, 2, 3]), (1600, 1e-2, [1, 2, 3]), (400, 1e-3, [1, 2, 3]), (1600, 1e-3, [1, 2])]
        strain, windows = 10.0, [(0.2, 0.6), (2.0, 10.0)]
    t0 = time.time()
    summary = []
    if combos:
        plan = [(n, i, s) for n, i, s in plan if 'N%d-I%g' % (n, i) in combos]
    for n, inertial, seeds in plan:
        folder = os.path.join(a.out, 'N%d-I%g' % (n, inertial))
        os.makedirs(folder, exist_ok=True)
        table = write_table(os.path.join(folder, 'runs.table'), n, inertial, seeds, strain, groups)
        print('shear-comparison: N = %d, I = %g: %d runs into %s' % (n, inertial, len(sweep.read_table(table)), folder), flush=True)
        res = sweep.sweep(table, script, folder, jobs=a.jobs, backend=a.backend)
        failed = sorted(name for name, (rc, _) in res.items() if rc != 0)
        if failed:  # a set-up that breaks down is a result too: its runs count in the windows they reached
            print('shear-comparison: failed runs (see %s/runs.csv): %s' % (folder, ', '.join(failed)), flush=True)
        runs = [os.path.join(folder, name) for name, _ in sweep.read_table(table)
                if os.path.exists(os.path.join(folder, name, 'series.csv'))]
        for lo, hi in windows:
            out = os.path.join(folder, 'window-%g-%g' % (lo, hi))
            t = compare_shear.main(['--from', str(lo), '--to', str(hi), '--out', out, '--skip-short'] + runs)
            t.insert(0, 'inertial', inertial)
            t.insert(0, 'nParticles', n)
            summary.append(t)
    table = pd.concat(summary, ignore_index=True)
    path = os.path.join(a.out, 'summary.csv')
    with open(path, 'w') as f:
        f.write('# shear comparison, seeds %s, strain %g; wall time %.0f s on %d jobs (this invocation; finished runs are '
                'not rerun)\n' % ('; '.join('N%d-I%g: %s' % (n, i, ','.join(map(str, s))) for n, i, s in plan), strain,
                                  time.time() - t0, a.jobs))
        table.to_csv(f, index=False)
    print('shear-comparison: done; %s' % path, flush=True)
    return 0


if __name__ == '__main__':
    sys.exit(main())

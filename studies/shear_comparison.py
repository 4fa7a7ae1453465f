"""Shear comparison study: the weak-periodic box against YADE's periodic cell (a) and rigid walls (b).

Run:  python3.11 studies/shear_comparison.py [--quick] [--out DIR] [--jobs 2] [--backend local|dask]
Two sweeps through studies/sweep.py (resumable: a rerun skips finished runs), then studies/compare_shear.py:
  long/    one run per group to strain 5 (quick: 3), compared over strain 2-5 (quick: 1-3), the window the
           steady state needs (shared/notes/shear-measurement.md)
  short/   seeds 1-6 (quick: 1-3) of each group to strain 0.6, compared over strain 0.2-0.6 with the seeds
           pooled: the window in which the weak-periodic box is still a box (it tilts into a parallelogram
           and loses disks at larger strain, see README)
  short-I1e-2/  (full size only) the same at inertial number 1e-2: the velocity penalty's forces scale
           with V, so the coupling is weaker at the quasi-static end
Groups: periodicCell, walls, weakPeriodic (the paper's horizontal coupling) and weakPeriodicVertical (vy
coupled too). N = 400 disks; inertial number 1e-3 (quick: 1e-2) unless stated. Each folder gets comparison.csv/.txt and
the comparison figures; the main figures of one weak-periodic run are drawn by fig_shear_box.py.
Full size: about 10 min on 2 cores; quick: about 1.5 min.
"""
import os
import sys

import compare_shear
import sweep

GROUPS = [("'periodicCell'", "''", 0), ("'walls'", "''", 0), ("'weakPeriodic'", "''", 0),
          ("'weakPeriodic'", "'weakPeriodicVertical'", 1)]


def write_table(path, seeds, strain, inertial, records):
    with open(path, 'w') as f:
        f.write('description setup variant vertical seed nParticles strain inertial records\n')
        for setup, variant, vertical in GROUPS:
            for seed in seeds:
                name = '%s-s%d' % ((variant.strip("'") or setup.strip("'")), seed)
                f.write('%s %s %s %d %d 400 %g %g %d\n' % (name, setup, variant, vertical, seed, strain, inertial, records))
    return path


def main(argv=None):
    a = sweep.study_arguments(__doc__, os.path.join('out', 'shear-comparison'), argv)
    script = os.path.join(sweep.ROOT, 'studies', 'run_shear_box.py')
    if a.quick:  # (folder, seeds, strain, window, inertial number)
        plan = [('long', [1], 3.0, (1.0, 3.0), 1e-2), ('short', [1, 2, 3], 0.6, (0.2, 0.6), 1e-2)]
    else:
        six = [1, 2, 3, 4, 5, 6]
        plan = [('long', [1], 5.0, (2.0, 5.0), 1e-3), ('short', six, 0.6, (0.2, 0.6), 1e-3),
                ('short-I1e-2', six, 0.6, (0.2, 0.6), 1e-2)]
    tables = []
    for name, sds, strain, win, inertial in plan:
        out = os.path.join(a.out, name)
        os.makedirs(out, exist_ok=True)
        table = write_table(os.path.join(out, 'runs.table'), sds, strain, inertial, int(100 * strain))
        print('shear-comparison: %s sweep (%d runs) into %s' % (name, 4 * len(sds), out), flush=True)
        res = sweep.sweep(table, script, out, jobs=a.jobs, backend=a.backend)
        if any(rc != 0 for rc, _ in res.values()):
            print('shear-comparison: some runs failed, see %s/runs.csv' % out, flush=True)
            return 1
        runs = [os.path.join(out, n) for n, _ in sweep.read_table(table)]
        compare_shear.main(['--from', str(win[0]), '--to', str(win[1]), '--out', out] + runs)
        tables.append(os.path.join(out, 'comparison.txt'))
    print('shear-comparison: done; tables %s' % ', '.join(tables), flush=True)
    return 0


if __name__ == '__main__':
    sys.exit(main())

"""Shear comparison study: the weak-periodic box, with either coupling, against YADE's periodic cell and
rigid walls.

Run:  python3.11 studies/shear_comparison.py [--quick] [--out DIR] [--jobs 2] [--backend local|dask]
      [--combos N400-I0.01,...] [--groups periodicCell,...] [--no-run]
One sweep per (N, inertial number) through studies/dem/sweep.py (resumable: a rerun skips finished runs),
then dem.comparison (studies/compare_shear.py's table) over two windows of the same runs, strain 0.2-0.6 (the
transient) and 2-10 (the steady state: about 5 units of strain give a mean to a few per cent at N = 400).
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
windows 0.2-0.6 and 0.6-1.2. --no-run: compare the runs already in the folders (their runs.table), run nothing.
`--combos packings` (part of the full size): the packings in
studies/results/packings/ (studies/make_packings.py: settled under gravity, not compacted),
sheared by the weak box with contacts and between walls at I = 1e-2 to the same strain, each compared with
the compacted N = 400 cell's runs (summary.csv rows with `packing` set).
Cost: a weak box of N = 400 at I = 1e-2 takes about 90 CPU s to strain 10, one of N = 1600 about four times
that; at I = 1e-3 ten times as many steps. The run times are in each folder's runs.csv, the invocation's wall
time in the first line of summary.csv. The study is dem.shear_comparison; this is its command line.
"""
import os
import sys

from dem import cli, shear_comparison


def parser():
    ap = cli.study_parser(__doc__, os.path.join('out', 'shear-comparison'),
                          no_run='compare the runs already in the folders (their runs.table), run nothing')
    ap.add_argument('--combos', type=cli.names, default=None, metavar='NAME[,NAME]',
                    help='only these folders, comma-separated: N<N>-I<I> (e.g. N400-I0.01) and packings (default: all)')
    ap.add_argument('--groups', type=cli.names, default=None, metavar='GROUP[,GROUP]',
                    help='only these groups, comma-separated: periodicCell, walls, weakVelocity, weakContact, '
                    'weakContactNoRecut (default: all)')
    return ap


def main(argv=None):
    a = parser().parse_args(argv)
    return shear_comparison.run(a.out, quick=a.quick, jobs=a.jobs, backend=a.backend, combos=a.combos, groups=a.groups,
                                no_run=a.no_run)


if __name__ == '__main__':
    sys.exit(main())

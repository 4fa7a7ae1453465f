"""Compare shear runs of the three set-ups (weak-periodic box, periodic cell, walls) over a strain window.

Run:  python3.11 studies/compare_shear.py [--from 2] [--to 5] [--out DIR] [--skip-short] RUN_DIR [RUN_DIR ...]
      RUN_DIR: output folders of studies/run_shear_box.py (the set-up is read from params.json). Several
      folders of one set-up (other seeds) are pooled.
Writes into DIR (default: the first RUN_DIR's parent):
  comparison.csv   tidy: quantity, setup, mean, stderr, runs, diffToCellPercent, diffStderrPercent,
                   strainFrom, strainTo
  sides.csv        per group and height bin (weak-periodic groups): the time-averaged left minus right mean
                   vx / V, mean and standard error across runs
  comparison.txt   the same as a printed table, with the window and N
  compare-series.png, compare-profile.png   stress ratio and dilatancy against strain; mean velocity profiles
                (drawn by studies/fig_compare_shear.py from the runs' CSV files)
Each run's value is its mean over the frames with strainFrom <= strain <= strainTo. A group's mean is the
mean of its runs' values and its standard error is taken across the runs (independent seeds):
std(run values)/sqrt(runs), NaN for a single run. (Block means within one run understate it, since the
stress ratio stays correlated over a few hundredths of strain and slow drifts of the packing do not average
out within one run.) Differences are relative to the periodic cell's mean; their error combines both
standard errors (the groups' runs are independent).
Quantities: stressRatio, normalStress [Pa], dilatancy (height/height0 - 1), solidFraction, shearRateRatio
(slope of the mean velocity profile over the central 60 % of the height, over the nominal 2V/H), and for the
weak-periodic box mismatchOverV (WeakPeriodicEngine.mismatch: RMS over the coupled disks of each frame,
fluctuations included), sideDifferenceOverV (mean vx of all left minus all right disks) and
sideMismatchOverV: the time-averaged left minus right velocity in each of 10 height bins (sides.csv),
RMS over the bins; its stderr is the RMS of the bins' standard errors (the noise floor);
nLost is the mean number of free disks outside the layer (0 unless the set-up breaks down), maxLost the
largest number at any frame of the whole run, cpuSecondsPerStrain the run's CPU time per unit strain,
degraded the fraction of runs whose status (params.json, dem.health) is not 'ok', failedIdentifications the
number of identifications of the whole run whose final status was not 'ok' (events.csv: the sides of the last
good one were kept), strainReached the strain each run of the group reached (runs that stopped before the
window's end included).
The reference group is the one named periodicCell (cell runs with an empty variant label).
The readers and the table are in studies/dem/comparison.py, written with the figures by
dem.shear_comparison.write_comparison; a run folder that keeps only the averaged velocity
profiles (profile-means.csv, sides-means.csv, written here next to the per-frame files) takes windows whose ends
are multiples of dem.comparison.STEP.
"""
import os
import sys

from dem import cli, shear_comparison


def parser():
    ap = cli.parser(__doc__)
    ap.add_argument('runs', nargs='+', metavar='RUN_DIR', help='output folders of studies/run_shear_box.py to compare')
    ap.add_argument('--from', dest='lo', type=float, default=2.0, help='window start, shear strain (default %(default)s)')
    ap.add_argument('--to', dest='hi', type=float, default=5.0, help='window end, shear strain (default %(default)s)')
    ap.add_argument('--out', default=None, help='output folder (default: parent of the first run)')
    ap.add_argument('--skip-short', action='store_true', help='leave out runs that do not reach --to (broke down), and list them')
    return ap


def main(argv=None):
    """The comparison of the command line `argv` written (see the module doc); returns the table."""
    ap = parser()
    a = ap.parse_args(argv)
    if not a.hi > a.lo >= 0:
        ap.error('need 0 <= --from < --to')
    out = a.out or os.path.dirname(os.path.abspath(a.runs[0]))
    try:
        return shear_comparison.write_comparison(a.runs, a.lo, a.hi, out, skip_short=a.skip_short)
    except (ValueError, OSError) as e:  # a run too short for the window, or not a run folder
        raise SystemExit('compare_shear: %s' % e)


if __name__ == '__main__':
    main(sys.argv[1:])

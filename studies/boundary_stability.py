"""Stability of the shear box where the boundary methods fail: every method setting, driven to large strain.

Run:  python3.11 studies/boundary_stability.py [--quick] [--out DIR] [--jobs 2] [--backend local|dask]
A sweep (studies/dem/sweep.py, resumable) of studies/run_shear_box.py: the weak-periodic box (N = 400, inertial
number 1e-2, strain 1; quick: N = 200, strain 0.4), in two parts:
  settings   each method setting - mostRight and smallestDeviation alone and each as primary with the other as
             fallback - at neighbour tolerances 0.3, 1.0 and 1.5 mean radii, re-identifying every 100 steps.
             Every identification whose primary method fails is in the run's events.csv with what the
             simulation did about it (fallback, keptPrevious, keptSides). Settings that end on the same
             contours give the same run to the last bit: the column identicalTo names such runs, so that a
             table of equal rows is not read as robustness.
  staleness  what a failure costs: a failed identification keeps the previous boundary for one more period.
             mostRight at 0.3 r re-identifying every 100, 400, 1600 and 6400 steps (quick: 100 and 1600)
             shows how stale a boundary the box tolerates, with the contact coupling (the default) and with the
             paper's velocity coupling, whose forces act on the identified sides only.
Writes into DIR:
  stability.csv   one row per run: part, setting, tolerance, iterPeriod, outcome (completed, aborted at start and
                  why, or failed during the run and why), strain reached, identifications, primary failures per
                  kind, actions taken, re-cuts of the sides (events 'recut', not failures), disks lost (max), seam contacts lost (cumulative), kinetic energy (mean,
                  max) [J], weak-periodic mismatch / V (mean), stress ratio (mean over the second half), and
                  identicalTo: the first run whose mechanics (shear and normal stress, height, kinetic energy,
                  spins, seam force, disks lost, at every frame) are the same to the last digit, or empty
  stability.png   kinetic energy, mismatch / V and disks lost against strain, failures marked as ticks
                  (drawn by dem.plots.stability, also studies/fig_stability.py, from these CSV files)
The study is dem.boundary_stability; this is its command line. Full size: about 5 min on 2 cores; quick: about
1 min.
"""
import os
import sys

from dem import boundary_stability, cli


def parser():
    return cli.study_parser(__doc__, os.path.join('out', 'boundary-stability'))


def main(argv=None):
    a = parser().parse_args(argv)
    return boundary_stability.run(a.out, quick=a.quick, jobs=a.jobs, backend=a.backend)


if __name__ == '__main__':
    sys.exit(main())

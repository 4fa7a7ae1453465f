"""Speed against accuracy of the shear set-ups: cost (CPU seconds per unit shear strain) and error against
the best reference, for the knobs that trade one for the other, with the Pareto front.

Run:  python3.11 studies/speed_accuracy.py [--quick] [--out DIR] [--jobs 2] [--backend local|dask]
Settings (each a `variant` of studies/run_shear_box.py, seeds 1-4; quick: seeds 1-2, fewer settings):
  weak-periodic box with the contact coupling and iterPeriod 10 / 100 (default) / 1000 (how often the
  boundary and the seam layers are rebuilt), moveTrigger 0.1 / 0.3 radii with iterPeriod 1000 (identified when
  a boundary disk has moved that far, full size only), the same trigger at 0.3 / 1 radii measured against the
  next disk along the contour (moveReference neighbours: the driven layers' own translation triggers nothing,
  full size only), and at 0.3 radii for 10 % of the contour's disks (moveFraction 0.1), N 200 / 400 / 800; the weak box with the paper's velocity
  coupling (vx and vy, stiffness 0.01 / 0.05 / 0.2); periodic cell with N 200 / 400 / 800; rigid walls with N 400.
All at inertial number 1e-2, strain 0.6, compared over strain 0.2-0.6 (the weak box's valid window, see
docs/shear-box.md). Reference: the periodic cell at the largest N. Error of a setting: the RMS over stress ratio and
dilatancy of its relative error against the reference [%]; the standard errors of the means behind it
are taken across the seeds (independent runs). Cost: CPU seconds of the shear
phase per unit strain, measured in this one sweep on this machine (two runs at a time on 2 cores).
Writes DIR/speed-accuracy.csv (setting, knob, value, cost, its spread, identifications per unit strain, errors,
Pareto flag) and DIR/speed-accuracy.png (dem.plots.speed_accuracy). The study is dem.speed_accuracy; this is its
command line. Full size: about 3 min on 2 cores; quick: about 1 min.
"""
import os
import sys

from dem import cli, speed_accuracy


def parser():
    return cli.study_parser(__doc__, os.path.join('out', 'speed-accuracy'))


def main(argv=None):
    a = parser().parse_args(argv)
    return speed_accuracy.run(a.out, quick=a.quick, jobs=a.jobs, backend=a.backend)


if __name__ == '__main__':
    sys.exit(main())

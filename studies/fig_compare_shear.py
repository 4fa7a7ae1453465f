"""Figures of a shear comparison from the runs' CSV files only (series.csv, the velocity profile, params.json);
the drawing is dem.plots.compare_shear.figures.

Run:  python3.11 studies/fig_compare_shear.py [--from 2] [--to 5] --out DIR RUN_DIR [RUN_DIR ...]
  compare-series.png    stress ratio (5-frame running mean) and dilatancy against strain, one line per run,
                        coloured by set-up, the averaging window shaded
  compare-profile.png   mean velocity profile over the window, per run
"""
import os
import sys

from dem import cli
from dem.plots import compare_shear as plots


def parser():
    ap = cli.parser(__doc__)
    ap.add_argument('runs', nargs='+', metavar='RUN_DIR', help='output folders of studies/run_shear_box.py to draw')
    ap.add_argument('--from', dest='lo', type=float, default=2.0, help='window start, shear strain (default %(default)s)')
    ap.add_argument('--to', dest='hi', type=float, default=5.0, help='window end, shear strain (default %(default)s)')
    ap.add_argument('--out', required=True, help='folder the figures are written to (created)')
    return ap


def main(argv=None):
    """Draws the figures of the command line `argv`; returns their paths."""
    a = parser().parse_args(argv)
    os.makedirs(a.out, exist_ok=True)
    return plots.figures(a.runs, a.out, a.lo, a.hi)


if __name__ == '__main__':
    for p in main(sys.argv[1:]):
        print('wrote', p)

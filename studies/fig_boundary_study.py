"""Figures of the boundary study from its CSV files only; the drawing is dem.plots.boundary_study.

Run:  python3.11 studies/fig_boundary_study.py DIR      (DIR: the output of studies/boundary_study.py)
  failure-rate.png, accuracy.png   failure rate and exact boundaries against the tolerance, per scene kind and
                                   method setting (boundary-sweep.csv)
  fig3-large-tolerance.png, fig4-dangling.png   the paper's Fig. 3 and 4 reproduced from one run's particles.csv
                                   and contours.csv
"""
import sys

from dem import cli
from dem.plots import boundary_study as plots


def parser():
    ap = cli.parser(__doc__)
    ap.add_argument('dir', metavar='DIR', help="the boundary study's output folder (studies/boundary_study.py)")
    return ap


def main(argv):
    """Draws the figures of DIR (argv: [DIR]); returns their paths."""
    return plots.figures(parser().parse_args(argv).dir)


if __name__ == '__main__':
    for p in main(sys.argv[1:]):
        print('wrote', p)

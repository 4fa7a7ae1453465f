"""Figures of the boundary study from its CSV files only; the drawing is dem.plots.boundary_study.

Run:  python3.11 studies/fig_boundary_study.py DIR      (DIR: the output of studies/boundary_study.py)
  failure-rate.png, accuracy.png   failure rate and exact boundaries against the tolerance, per scene kind and
                                   method setting (boundary-sweep.csv)
  fig3-large-tolerance.png, fig4-dangling.png   the paper's Fig. 3 and 4 reproduced from one run's particles.csv
                                   and contours.csv
"""
import sys

from dem.plots import boundary_study as plots
from dem.plots.boundary_study import SETTING_ORDER  # noqa: F401  (the method settings drawn, one line each)


def main(argv):
    """Draws the figures of DIR (argv: [DIR]); returns their paths."""
    return plots.figures(argv[0])


if __name__ == '__main__':
    for p in main(sys.argv[1:]):
        print('wrote', p)

"""Figures of the vortex study from its CSV files only; the drawing is dem.plots.vortices.

Run:  python3.11 studies/fig_vortices.py DIR      (DIR: the output of studies/vortex_study.py)
  vortex-sizes.png     distribution of vortex diameters (over the mean diameter d) per inertial number, both
                       set-ups, at the study's reference strain increment
  vortex-scaling.png   vortex size (correlation size, and the census's mean diameter) against the inertial number
                       with the d I^(-1/2) scaling, the census count per area, and the size against the increment
  fig6b-vortices.png   the paper's Fig. 6b redrawn: non-affine displacement of one increment of the weak box at the
                       smallest inertial number, with the vortices found outlined
"""
import sys

from dem import cli
from dem.plots import vortices as plots


def parser():
    ap = cli.parser(__doc__)
    ap.add_argument('dir', metavar='DIR', help="the vortex study's output folder (studies/vortex_study.py)")
    return ap


def main(argv):
    """Draws the figures of DIR (argv: [DIR])."""
    plots.figures(parser().parse_args(argv).dir)


if __name__ == '__main__':
    main(sys.argv[1:])

"""Figures of the biaxial study from its CSV files only; the drawing is dem.plots.biaxial.

Run:  python3.11 studies/fig_biaxial.py DIR      (DIR: the study's output, see studies/biaxial_study.py)
  biaxial-curves.png        mobilised friction (s1-s3)/(s1+s3) and volumetric strain against axial strain,
                            every run, membrane and rigid walls
  biaxial-localisation.png  local shear strain over the last half of the test, seed 1 of each set-up
"""
import sys

from dem import cli
from dem.plots import biaxial as plots


def parser():
    ap = cli.parser(__doc__)
    ap.add_argument('dir', metavar='DIR', help="the biaxial study's output folder (studies/biaxial_study.py)")
    return ap


def main(argv):
    """Draws the figures of DIR (argv: [DIR])."""
    plots.figures(parser().parse_args(argv).dir)


if __name__ == '__main__':
    main(sys.argv[1:])

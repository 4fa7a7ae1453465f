"""Figures of the biaxial study from its CSV files only; the drawing is dem.plots.biaxial.

Run:  python3.11 studies/fig_biaxial.py DIR      (DIR: the study's output, see studies/biaxial_study.py)
  biaxial-curves.png        mobilised friction (s1-s3)/(s1+s3) and volumetric strain against axial strain,
                            every run, membrane and rigid walls
  biaxial-localisation.png  local shear strain over the last half of the test, seed 1 of each set-up
"""
import sys

from dem.plots import biaxial as plots


def main(argv):
    plots.figures(argv[0])


if __name__ == '__main__':
    main(sys.argv[1:])

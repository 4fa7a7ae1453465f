"""Figure of the stability study from its CSV files only; the drawing is dem.plots.stability.

Run:  python3.11 studies/fig_stability.py DIR      (DIR: the output of studies/boundary_stability.py)
  stability.png   kinetic energy, mismatch / V and disks lost against strain for every run that completed
                  (stability.csv and each run's series.csv), the primary failures of each run as ticks (events.csv)
"""
import sys

from dem import cli
from dem.plots import stability as plots


def parser():
    ap = cli.parser(__doc__)
    ap.add_argument('dir', metavar='DIR', help="the stability study's output folder (studies/boundary_stability.py)")
    return ap


def main(argv):
    """Draws DIR/stability.png (argv: [DIR]); returns its path."""
    return plots.figures(parser().parse_args(argv).dir)[0]


if __name__ == '__main__':
    print('wrote', main(sys.argv[1:]))

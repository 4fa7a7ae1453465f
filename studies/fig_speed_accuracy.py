"""Figure of the speed-accuracy study from its CSV file only; the drawing is dem.plots.speed_accuracy.

Run:  python3.11 studies/fig_speed_accuracy.py DIR      (DIR: the output of studies/speed_accuracy.py)
  speed-accuracy.png   error against the reference against CPU time per unit strain, one point per setting
                       (speed-accuracy.csv), the Pareto front drawn and its points filled
"""
import sys

from dem import cli
from dem.plots import speed_accuracy as plots


def parser():
    ap = cli.parser(__doc__)
    ap.add_argument('dir', metavar='DIR', help="the speed-accuracy study's output folder (studies/speed_accuracy.py)")
    return ap


def main(argv):
    """Draws DIR/speed-accuracy.png (argv: [DIR]); returns its path."""
    return plots.figures(parser().parse_args(argv).dir)[0]


if __name__ == '__main__':
    print('wrote', main(sys.argv[1:]))

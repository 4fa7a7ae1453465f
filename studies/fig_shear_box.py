"""Figure script for a shear-box run (reads only the CSV that run_shear_box.py wrote); the drawing is
dem.plots.shear_box.

Run:  python3.11 studies/fig_shear_box.py OUT_DIR
Writes into OUT_DIR fig6a.png, fig6b.png, vortices.png, series.png and profile.png (what each shows: the
docstring of dem.plots.shear_box).
"""
import os

from dem import cli
from dem.plots import shear_box as plots


def parser():
    ap = cli.parser(__doc__)
    ap.add_argument('out', nargs='?', default=os.path.join('out', 'shear-box'), metavar='OUT_DIR',
                    help="a run folder of run_shear_box.py (default %(default)s)")
    return ap


def main(out):
    """Draws the run folder's figures; returns their paths."""
    return plots.figures(out)


if __name__ == '__main__':
    for path in main(parser().parse_args().out):
        print('wrote', path)

"""Figure script: draws the boundary found by each method from the CSV that boundary_demo.py wrote; the drawing is
dem.plots.boundary.

Run (Debian's python3.11, which has matplotlib and pandas):  python3.11 studies/fig_boundary.py OUT_DIR
Writes OUT_DIR/boundary-<method>.png: disks in grey, the contour as a line in counter-clockwise order
(arrow at the start; a failed walk is drawn open), the four segments coloured, excluded disks marked with a red x.
"""
import os

from dem import cli
from dem.plots import boundary as plots


def parser():
    ap = cli.parser(__doc__)
    ap.add_argument('out', nargs='?', default=os.path.join('out', 'boundary-demo'), metavar='OUT_DIR',
                    help="boundary_demo.py's output folder (default %(default)s)")
    return ap


def main(out):
    """Draws OUT_DIR/boundary-<method>.png for each method; returns their paths."""
    return plots.figures(out)


if __name__ == '__main__':
    for path in main(parser().parse_args().out):
        print('wrote', path)

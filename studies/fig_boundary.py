"""Figure script: draws the boundary found by each method from the CSV that boundary_demo.py wrote; the drawing is
dem.plots.boundary.

Run (Debian's python3.11, which has matplotlib and pandas):  python3.11 studies/fig_boundary.py OUT_DIR
Writes OUT_DIR/boundary-<method>.png: disks in grey, the contour as a line in counter-clockwise order
(arrow at the start; a failed walk is drawn open), the four segments coloured, excluded disks marked with a red x.
"""
import os
import sys

from dem.plots import boundary as plots


def main(out):
    """Draws OUT_DIR/boundary-<method>.png for each method; returns their paths."""
    return plots.figures(out)


if __name__ == '__main__':
    for path in main(sys.argv[1] if len(sys.argv) > 1 else os.path.join('out', 'boundary-demo')):
        print('wrote', path)

"""Figure script for a shear-box run (reads only the CSV that run_shear_box.py wrote); the drawing is
dem.plots.shear_box.

Run:  python3.11 studies/fig_shear_box.py OUT_DIR
Writes into OUT_DIR fig6a.png, fig6b.png, vortices.png, series.png and profile.png (what each shows: the
docstring of dem.plots.shear_box).
"""
import os
import sys

from dem.plots import shear_box as plots


def main(out):
    """Draws the run folder's figures; returns their paths."""
    return plots.figures(out)


if __name__ == '__main__':
    for path in main(sys.argv[1] if len(sys.argv) > 1 else os.path.join('out', 'shear-box')):
        print('wrote', path)

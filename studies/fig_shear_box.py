"""Figure script for a shear-box run (reads only the CSV that run_shear_box.py wrote); the drawing is
dem.plots.shear_box.

Run:  python3.11 studies/fig_shear_box.py OUT_DIR
Writes into OUT_DIR:
  fig6a.png   the model with its boundary layer: driven top (+V) and bottom (-V) layers and the weakly
              periodic left and right sides coloured (paper Fig. 6a)
  fig6b.png   fluctuating velocity of the final snapshot's free disks (velocity minus the mean of its height band,
              vortices.remove_profile) as arrows over its coarse-grained vorticity, the vortices of the census
              (vortices.frame_census, the one of the run's vortices.csv) outlined (paper Fig. 6b)
  vortices.png number and mean size of the vortices per frame (series.csv's nVortices, vortexDiameter)
  series.png  stress ratio, normal stress, width and left/right mismatch against shear strain
  profile.png horizontal velocity profile averaged over the second half of the run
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

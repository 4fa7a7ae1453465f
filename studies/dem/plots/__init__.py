"""The studies' figures, drawn from their CSV files only (no YADE): one module per figure script, studies/fig_<name>.py
being the command line over dem.plots.<name>. Each module's figures() reads a study's output, writes its PNG files
and returns their paths.

  biaxial          biaxial-curves.png, biaxial-localisation.png of the biaxial study (studies/biaxial_study.py)
  boundary         a contour and its segments drawn over the disks (draw); boundary-<method>.png of
                   studies/boundary_demo.py's output
  boundary_study   failure-rate.png, accuracy.png, fig3-large-tolerance.png, fig4-dangling.png of the robustness study
  compare_shear    compare-series.png, compare-profile.png of shear-run folders over a strain window
  localisation     localisation.png of the localisation analysis (studies/localisation.py)
  shear_box        fig6a.png, fig6b.png, series.png, vortices.png, profile.png of one shear-box run
  speed_accuracy   speed-accuracy.png of the speed-accuracy study
  stability        stability.png of the boundary-stability study
  vortices         vortex-sizes.png, vortex-scaling.png, fig6b-vortices.png of the vortex study; vortex-scan.png of
                   the vortex size scan (studies/vortex_scan.py)
Each module selects matplotlib's Agg backend (files only, no display) before it imports pyplot.
"""
import os


def save(fig, out, name, dpi=120):
    """Lay `fig` out, write it as out/name and close it; the file's path."""
    fig.tight_layout()
    path = os.path.join(out, name)
    fig.savefig(path, dpi=dpi)
    import matplotlib.pyplot as plt
    plt.close(fig)
    return path

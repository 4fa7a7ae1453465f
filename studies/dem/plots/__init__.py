"""The studies' figures, drawn from their CSV files only (no YADE): one module per figure script, studies/fig_<name>.py
being the command line over dem.plots.<name>. Each module's figures() reads a study's output, writes its PNG files
and returns their paths.

  biaxial          biaxial-curves.png, biaxial-localisation.png of the biaxial study (studies/biaxial_study.py)
  boundary         a contour and its segments drawn over the disks (draw); boundary-<method>.png of
                   studies/boundary_demo.py's output
  boundary_study   failure-rate.png, accuracy.png, fig3-large-tolerance.png, fig4-dangling.png of the robustness study
  compare_shear    compare-series.png, compare-profile.png of shear-run folders over a strain window
  shear_box        fig6a.png, fig6b.png, series.png, vortices.png, profile.png of one shear-box run
  speed_accuracy   speed-accuracy.png of the speed-accuracy study
  stability        stability.png of the boundary-stability study
  vortices         vortex-sizes.png, vortex-scaling.png, fig6b-vortices.png of the vortex study
Each module selects matplotlib's Agg backend (files only, no display) before it imports pyplot.
"""

"""The studies' reusable library, importable with studies/ on the path (scripts/yade-ext and the tests put it there).

By concern:
  scenes, boundary_scenes   small scenes for the engines and the boundary studies (packings, lattices, chains)
  packing                   packings: isotropic compaction in YADE's periodic cell, a packing of one's own from CSV,
                            and the run control the drivers share
  shear_box                 the shear box: driven layers, the three set-ups, the drive and its normal-stress servo,
                            and the disks' state in the layer's frame
  recut, health             the weak box's re-cut; a shear run's health (lost disks, sides, normal stress)
  measure                   measurements without YADE: the material's frame, a band's solid fraction
  biaxial                   the 2D biaxial test with a membrane (BoundaryPressure) or rigid walls
  referee, vortices         analysis without YADE: the true boundary of a disk set; the vortex census
  comparison                shear runs compared over a strain window: run-folder readers, the groups' table, written
                            with its figures (plots.compare_shear)
  tables                    the docs' generated Markdown tables, each from a study's CSV file
  docnumbers                every number the docs quote, as marked spans filled from the result files (one module
                            per page)
  catalogue, fingerprint    the studies scripts/reproduce rebuilds; the behavioural fingerprints of their quick runs
  plots                     the figures, from CSV files only: one module per figure script (plots.<name> behind
                            studies/fig_<name>.py): biaxial, boundary, boundary_study, compare_shear, shear_box,
                            speed_accuracy, stability, vortices
  sweep, cli, snapshots     running tables of runs (resumable), command-line overrides, snapshot files
  runners                   PyRunner commands that import the callable they run (nothing written into __main__)
The scripts beside this package (studies/*.py) are thin: one-run YADE scripts (run_*.py, boundary_*.py),
study drivers (*_study.py, shear_comparison.py, ...), tables (comparison_table.py, compare_shear.py) and figure
scripts (fig_*.py, which read only CSV). No script imports another, and this package imports no script: what two
scripts share is here (tests/yade/test_layering.py checks it).
"""

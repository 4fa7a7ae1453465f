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
  comparison                shear runs compared over a strain window: run-folder readers, the groups' table (analysis
                            only: the figures import it, never the reverse)
  tables                    the docs' generated Markdown tables, each from a study's CSV file
  docnumbers                every number the docs quote, as marked spans filled from the result files (one module
                            per page)
  catalogue, fingerprint,   the studies scripts/reproduce rebuilds; the behavioural fingerprints of their quick runs;
  reproduction              scripts/reproduce's rebuild, --verify and --status (studies/reproduce.py is its command line)
  recorder, checkpoint,     a shear run's frames, its checkpoint files, and its control (prepare or resume, shear,
  shear_run                 write), which studies/run_shear_box.py composes
  interrupt, steady, units  Ctrl-C and SIGTERM during a run (a checkpoint, then the signal's exit); a run's steady-state
                            means with their standard errors; the shear run's unit checks
  plots                     the figures, from CSV files only: one module per figure script (plots.<name> behind
                            studies/fig_<name>.py): biaxial, boundary, boundary_study, compare_shear, shear_box,
                            speed_accuracy, stability, vortices
  biaxial_study, boundary_study, boundary_stability, shear_comparison, speed_accuracy, vortex_study, vortex_scan,
  localisation, make_packings
                            one module per study driver (dem.<name> behind studies/<name>.py): its table of runs, the
                            runs' analysis and aggregation, and run(), the whole study; shear_comparison also writes a
                            comparison with its figures (write_comparison, behind studies/compare_shear.py);
                            make_packings runs in YADE
  sweep, snapshots          running tables of runs (resumable), snapshot files
  cli, gitinfo              the scripts' one option parser (parser, study_parser) and KEY=VALUE overrides; the
                            repository's git facts (head commit, dirty tree, a file at a commit, changed files)
  runners                   PyRunner commands that import the callable they run (nothing written into __main__)
The scripts beside this package (studies/*.py) are thin: one-run YADE scripts (run_*.py, boundary_*.py),
study drivers (*_study.py, shear_comparison.py, ...), tables (comparison_table.py, compare_shear.py) and figure
scripts (fig_*.py, which read only CSV). A script with options builds its parser with cli.parser and exposes it as
parser(); its main() maps the options onto a call of this package. No script imports another, and this package
imports no script: what two scripts share is here (tests/yade/test_layering.py checks it); the package has no import
cycle (tests/yade/test_import_cycles.py).
"""

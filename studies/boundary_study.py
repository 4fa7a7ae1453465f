"""Method-robustness study: tolerance x disorder x method sweep of the boundary walks, scored by the referee.

Run:  python3.11 studies/boundary_study.py [--quick] [--out DIR] [--jobs 2] [--backend local|dask]
1. sheared states: studies/run_shear_box.py boxes (N = 400, inertial number 1e-2) stopped at strains
   0.2, 0.5 and 1.0 (quick: 0.5), one per seed;
2. the sweep table DIR/runs.table (a yade-batch table; studies/dem/sweep.py runs it, resumable) of
   studies/boundary_sweep.py: scene kinds dense (polydispersity 0, 0.15, 0.3, 0.5), loose (solid fraction
   0.3, 0.4, 0.5), eroded (0.1, 0.3, 0.5), dangling (2, 5, 10 chains), sheared (the states above), seeds 1-5
   (quick: N = 150, seeds 1-2, fewer levels), each scored at 8 tolerances for 4 method settings;
3. aggregation into DIR/boundary-sweep.csv (one row per scene, tolerance and setting) and
   DIR/boundary-summary.csv (per setting and tolerance: runs, failure rate, exact rate, mean missed and
   wrong disks per run, mean order score, failure kinds), printed;
4. figures: failure-rate.png and accuracy.png against tolerance (one line per setting, one panel per scene
   kind), fig3-large-tolerance.png and fig4-dangling.png (the paper's Fig. 3 and 4, drawn from real runs), by
   dem.plots.boundary_study (studies/fig_boundary_study.py).
The study is dem.boundary_study; this is its command line.
Full size: about 3.5 min on 2 cores; quick: about 40 s.
"""
import os
import sys

from dem import boundary_study, cli


def parser():
    return cli.study_parser(__doc__, os.path.join('out', 'boundary-study'))


def main(argv=None):
    a = parser().parse_args(argv)
    return boundary_study.run(a.out, quick=a.quick, jobs=a.jobs, backend=a.backend)


if __name__ == '__main__':
    sys.exit(main())

"""Vortex size scan: does the vortex size follow d I^(-1/2), or the box, as the box grows?

Run:  python3.11 studies/vortex_scan.py [--quick] [--no-run] [--out DIR] [--jobs 2] [--backend local|dask]
      [--parts size,inertial]
Shear runs (studies/run_shear_box.py through studies/dem/sweep.py, resumable: a finished run is never rerun) to
shear strain 1.5, every disk's position recorded at each strain step 0.01 from strain 1 on, as in the vortex study
(studies/vortex_study.py), at growing box size:
  size       the weak-periodic box (contacts across the seam, re-cut) at N = 1000, 4000 and 16 000 disks,
             I = 1e-2, seeds 1 and 2; YADE's periodic cell at N = 16 000, seed 1
  inertial   the weak box at N = 16 000, I = 3e-3, seeds 1 and 2
Each run's increments of strain 0.05 go to the census and the correlation size (studies/dem/vortex_runs.py, as in
the vortex study). Writes into DIR:
  runs.table, runs.csv   the sweep's table and its per-run status and time (setup, nParticles, inertial, seed)
  census.csv, correlation.csv   per vortex and per increment, as in the vortex study (column run names the run)
  scan-runs.csv   one row per run: setup, nParticles, inertial, seed, boxOverD (box width over the mean diameter),
                  increments, vortices, censusDiameterOverD and correlationSizeOverD (means over the run's increments),
                  normalStressOverTarget (the mean normal stress over the fields' window over the target pressure),
                  middleShearOverMean (the shear rate of the box's middle half over the mean shear rate, from the
                  velocity profile averaged over the window: 1 in homogeneous shear, 0 for a block) and
                  status (ok, or degraded with the reason the run gave: a 0.2-strain stretch of normal stress more than
                  20 % off the target, for example, which the window's mean then shows held or not)
  scan.csv        one row per set-up, N and I: seeds, boxOverD, the mean over seeds of the two sizes and their
                  standard deviation over seeds (NaN with one seed), inertial^(-1/2), the mean middleShearOverMean
                  and the number of degraded runs
  fig6b-field.csv, fig6b-vortices.csv, fig6b-vortices.png   the first increment of the largest weak box at I = 1e-2,
                  seed 1 (the paper's Fig. 6b redrawn at that size)
  vortex-scan.png  the sizes against L/d per inertial number (dem.plots.vortices.scan_figure; reads scan.csv only)
The per-run fields.csv are large (N x 51 frames) and stay in DIR; what the figures read is the files above. Each run's
analysis is kept in its folder (scan-census.csv, scan-correlation.csv, scan-profile.csv, and for the Fig. 6b run
scan-field.csv and scan-vortices.csv), small enough to commit with DONE, params.json and series.csv: a folder without fields.csv is
analysed from those, so a scan committed part-done resumes in a fresh clone and reruns only what is missing.
Quick (CI): N = 200 and 400 at I = 1e-2, seeds 1 and 2, and the cell at 400; strain 0.5, fields from 0.2.
The scan is dem.vortex_scan; this is its command line.
"""
import os
import sys

from dem import cli, vortex_scan


def parser():
    ap = cli.study_parser(__doc__, os.path.join('out', 'vortex-scan'),
                          no_run='analyse only the runs already done in --out (their folders or kept analysis), run nothing')
    ap.add_argument('--parts', type=cli.names, default=None, metavar='PART[,PART]',
                    help='run and analyse only these parts, comma-separated: size, inertial (--quick: size) (default: all)')
    return ap


def main(argv=None):
    a = parser().parse_args(argv)
    return vortex_scan.run(a.out, quick=a.quick, jobs=a.jobs, backend=a.backend, no_run=a.no_run, parts=a.parts)


if __name__ == '__main__':
    sys.exit(main())

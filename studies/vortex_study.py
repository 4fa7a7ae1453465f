"""Vortex study: the vortices of the non-affine displacement in a sheared layer, against the inertial number.

Run:  python3.11 studies/vortex_study.py [--quick] [--no-run] [--out DIR] [--jobs 2] [--backend local|dask]
      [--table [CSV]]
(--no-run: analyse only the runs already done in DIR; the others are named in summary.csv's first line)
Shear runs (studies/run_shear_box.py through studies/dem/sweep.py, resumable) of the weak-periodic box (contacts
across the seam) and YADE's periodic cell, N = 4000 disks, inertial numbers 1e-3, 3e-3 and 1e-2, to shear strain
1.5, recording every disk's position at each strain step 0.01 from strain 1 on (past the peak). For each run and
strain increment dgamma (0.01, 0.02, 0.05, 0.1 and 0.2), the displacement of every disk over each
non-overlapping increment, less the mean displacement of its band of 2 mean diameters in height (the mean flow
profile, whatever its shape), goes to the census and to the correlation size (studies/dem/vortices.py, coarse-grained
at 2 mean diameters; positions in the material's frame). Writes into DIR:
  census.csv    one row per vortex: run, setup, inertial, dgamma, pair (the increment's index), x, y [m],
                diameterOverD, sign, circulation [m^2] (an increment without a vortex: one row with sign 0)
  correlation.csv   one row per increment: the threshold-free vortex size (studies/vortices.correlation_size:
                where the field's autocorrelation first turns back, over d) and the depth of that minimum
  summary.csv   one row per set-up, inertial number and dgamma: increments, vortices per increment, per unit
                area (times d^2), mean and median census diameter over d, the mean correlation size over d, with
                standard errors across increments (successive increments of one run: correlated, so these
                understate the uncertainty; one seed per setting)
  fig6b-field.csv, fig6b-vortices.csv   the field and vortices of one increment (weak box, smallest I,
                dgamma 0.05) for the redrawn Fig. 6b
`vortex_study.py --table [SUMMARY_CSV]` prints the Markdown table of docs/vortices.md (dem.tables.vortex_table).
Figures by dem.plots.vortices (also studies/fig_vortices.py; reads only these files): vortex-sizes.png (size
distributions per inertial number, both set-ups), vortex-scaling.png (mean size against I with the d I^(-1/2)
scaling and the count per area; and against dgamma), fig6b-vortices.png. Quick (CI): N = 400, inertial numbers
1e-2 and 3e-3, strain 0.5, fields from 0.2. The study is dem.vortex_study; this is its command line.
"""
import os
import sys

from dem import cli, vortex_study


def parser():
    return cli.study_parser(__doc__, os.path.join('out', 'vortex-study'), table=vortex_study.SUMMARY,
                            no_run='analyse only the runs already done in --out; the others are named in summary.csv')


def main(argv=None):
    a = parser().parse_args(argv)
    if a.table:
        print(vortex_study.markdown(a.table), end='')
        return 0
    return vortex_study.run(a.out, quick=a.quick, jobs=a.jobs, backend=a.backend, no_run=a.no_run)


if __name__ == '__main__':
    sys.exit(main())

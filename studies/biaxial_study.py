"""Biaxial study: a flexible membrane (BoundaryPressure on the identified sides) against rigid side walls.

Run:  python3.11 studies/biaxial_study.py [--quick] [--out DIR] [--jobs 2] [--backend local|dask] [--table [CSV]]
Both set-ups on the same packings (studies/run_biaxial.py through studies/dem/sweep.py, resumable), then per run
the peak and residual strength, the volumetric strain and a localisation index, and their means over seeds
with standard errors across seeds (std of the run values / sqrt(seeds), the runs being independent):
  summary.csv   one row per set-up: nRuns, peakFriction (max of (s1-s3)/(s1+s3)), strainAtPeak, residualFriction
                (mean over the last quarter of the axial strain), finalVolumetricStrain (< 0: dilation),
                localisation (share of the summed local shear strain carried by the 20 % most strained disks over
                the last half of the test: 0.2 for a uniform field, more when it localises), sideStraightness (RMS
                deviation of the final contour's side disks from a straight line, in mean diameters), escapedDisks
                (disks whose nearest neighbour's centre is more than 2 mean diameters away at the end: they left the
                sample), each with <name>Err, the standard error across seeds
  runs-summary.csv   the same per run (runs.csv is the sweep's index of the runs); <setup>-s<seed>/ the runs' own
                outputs, plus local-strain.csv (x, y, r, localShearStrain per disk over the last half of the test)
Figures by dem.plots.biaxial (also studies/fig_biaxial.py; reads only these CSV files): biaxial-curves.png,
biaxial-localisation.png. `biaxial_study.py --table [SUMMARY_CSV]` prints the Markdown table of
docs/boundary-pressure.md (dem.tables.biaxial_table). The study is dem.biaxial_study; this is its command line.
Full size: N = 2000 disks, seeds 1-3, axial strain 0.2 at inertial number 1e-3. Quick (CI): N = 300, seeds 1-2,
axial strain 0.06.
"""
import os
import sys

from dem import biaxial_study, cli


def parser():
    return cli.study_parser(__doc__, os.path.join('out', 'biaxial'), table=biaxial_study.SUMMARY)


def main(argv=None):
    a = parser().parse_args(argv)
    if a.table:
        print(biaxial_study.markdown(a.table), end='')
        return 0
    return biaxial_study.run(a.out, quick=a.quick, jobs=a.jobs, backend=a.backend)


if __name__ == '__main__':
    sys.exit(main())

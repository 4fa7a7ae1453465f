"""Localisation of the shear: where in the layer's height the shear rate concentrates, per set-up.

Run:  python3.11 studies/localisation.py [--from DIR] [--out DIR] [--windows 1-1.5,2-10]
Reads the shear comparison's run folders (DIR/N*-I*/<run>/, default studies/results/shear-comparison: each run's
velocity profile, per frame or averaged over strain intervals of 0.1) and runs nothing. For each run that keeps a
profile and each strain window (1-1.5, where the vortex study records its fields, and the steady 2-10), the
window's mean profile vx/V against y/H (10 height bins between the driven layers) gives the shear rate between
adjacent bins, |d(vx/V)/d(y/H)|, and from it:
  centroid      the height of the rate's centroid, y/H (0.5: centred; above: towards the top driven layer)
  width         the rate's standard deviation in height, y/H (0.258 for a uniform rate over the 9 bin gaps;
                smaller: a band)
  peakOverMean  the largest rate over the mean rate (1 for a uniform shear)
Writes into --out (default studies/results/localisation):
  localisation.csv          one row per run and window (nParticles, inertial, setup, seed, window, the three values)
  localisation-summary.csv  per N, I, set-up and window: runs, and each value's mean and standard deviation over
                            the seeds (independent runs)
  localisation.png          width and centroid per set-up, N and I, one point per seed (dem.plots.localisation)
The analysis is dem.localisation; this is its command line.
"""
import sys

from dem import cli, localisation


def parser():
    ap = cli.parser(__doc__)
    ap.add_argument('--from', dest='src', default=localisation.COMPARISON,
                    help='the shear comparison folder to read (default %(default)s)')
    ap.add_argument('--out', default=localisation.RESULTS, help='output folder (default %(default)s)')
    ap.add_argument('--windows', default=','.join('%g-%g' % w for w in localisation.WINDOWS),
                    help='strain windows LO-HI, comma-separated, ends on the 0.1 grid (default %(default)s)')
    return ap


def main(argv=None):
    ap = parser()
    a = ap.parse_args(argv)
    try:
        windows = localisation.parse_windows(a.windows)
    except ValueError as e:
        ap.error('--windows: %s' % e)
    return localisation.run(a.src, a.out, windows)


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))

"""Main job (until the shear box exists): settle a default 2D packing in YADE, identify its boundary
with both methods, write tidy CSV for the figure script (studies/fig_boundary.py).

Run:  scripts/yade-ext -n -x studies/boundary_demo.py [OUT_DIR]      (default OUT_DIR: out/boundary-demo;
      --help runs without YADE)
Parameters (readParamsFromTable: under yade-batch from the table): nParticles (400), seed (1), polydispersity (0.2),
toleranceInRadii (0.1: the neighbour tolerance in mean radii).
Files: particles.csv, boundary.csv, summary.csv (see studies/dem/snapshots.py), params.json (parameters,
YADE version, git commit).
"""
import json
import os
import time

from dem import cli


def parser():
    ap = cli.parser(__doc__)
    ap.add_argument('out', nargs='?', default=os.path.join('out', 'boundary-demo'), metavar='OUT_DIR',
                    help='output folder (created; default %(default)s)')
    return ap


def main(argv=None):
    """The demo into OUT_DIR of `argv` (without the script's name; default sys.argv[1:])."""
    out = parser().parse_args(argv).out
    # YADE after the command line, so that --help runs without it
    from yade import O
    from yade.utils import readParamsFromTable
    from yade.wrapper import BoundaryIdentifier
    import yade.config
    from dem import gitinfo, scenes, snapshots

    readParamsFromTable(nParticles=400, seed=1, polydispersity=0.2, toleranceInRadii=0.1, noTableOk=True)
    from yade.params.table import nParticles, seed, polydispersity, toleranceInRadii

    os.makedirs(out, exist_ok=True)
    t0 = time.time()
    print("boundary-demo: settling %d disks (seed %d) ..." % (nParticles, seed), flush=True)
    ids, walls = scenes.settled_packing(nParticles, polydispersity=polydispersity, seed=seed)
    tol = toleranceInRadii * scenes.mean_radius(ids)
    print("boundary-demo: settled in %.1f s (%d steps); neighbourTolerance = %.3g m" % (time.time() - t0, O.iter, tol),
          flush=True)

    identifiers, seconds = {}, {}
    for method in ('mostRight', 'smallestDeviation'):
        bi = BoundaryIdentifier(method=method, neighbourTolerance=tol, label='boundary_' + method)
        t = time.time()
        bi.identify()
        seconds[method] = time.time() - t
        identifiers[method] = bi
        print("boundary-demo: %-17s status %-16s contour %4d, excluded %3d (%.2f ms)"
              % (method, bi.status, len(bi.boundary if bi.status == 'ok' else bi.failedContour), len(bi.excluded),
                 1e3 * seconds[method]), flush=True)
    snapshots.write(out, ids, identifiers, seconds)

    with open(os.path.join(out, 'params.json'), 'w') as f:
        json.dump(dict(nParticles=nParticles, seed=seed, polydispersity=polydispersity,
                       toleranceInRadii=toleranceInRadii, neighbourTolerance_m=tol,
                       yadeVersion=yade.config.version, commit=gitinfo.head()), f, indent=1)


if __name__ == '__main__':
    main()

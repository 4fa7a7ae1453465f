"""One scene of the boundary-method sweep: every tolerance x every method setting, scored by the referee.

Run alone:       scripts/yade-ext -n -x studies/boundary_sweep.py OUT_DIR [KEY=VALUE ...]
In a sweep:      python3.11 studies/dem/sweep.py TABLE studies/boundary_sweep.py --out DIR, or
                 scripts/yade-ext-batch TABLE studies/boundary_sweep.py (outputs in out/boundary-sweep/<description>)
Parameters (readParamsFromTable defaults below): scene (dense, loose, eroded, dangling, sheared; see
studies/dem/boundary_scenes.py), disorder (the scene's disorder: polydispersity, solid fraction, erosion
fraction, number of chains; ignored for sheared), source (sheared: a run_shear_box.py output folder),
nParticles, seed, tolerances (neighbourTolerance / mean radius, comma-separated).
Method settings: mostRight and smallestDeviation alone, and each as primary with the other as fallback.

Writes into OUT_DIR:
  results.csv    one row per tolerance and setting: status (ok or the failure kind), primaryStatus, usedMethod,
                 contour/excluded/detached sizes, accuracy against studies/dem/referee.py (found, missed, wrong,
                 trueSize, order = longest common subsequence / true size, exact = ok with no disk missed or
                 wrong), identify() time [s] and the referee's time [s]
  particles.csv  id, x, y, r [m];  contours.csv: tolerance, setting, role (contour, failedContour, referee), position, id
"""
import os
import sys
import time

import numpy as np
from yade import O, utils
from yade.utils import readParamsFromTable
from yade.wrapper import BoundaryIdentifier

from dem import boundary_scenes
from dem import cli
from dem import referee

readParamsFromTable(scene='dense', disorder=0.3, source='', nParticles=400, seed=1,
                    tolerances='0.05,0.1,0.2,0.3,0.5,0.75,1.0,1.5', noTableOk=True)
import yade.params.table as P  # noqa: E402
cli.apply_overrides(P, sys.argv[2:])
SETTINGS = [('mostRight', ''), ('smallestDeviation', ''), ('mostRight', 'smallestDeviation'), ('smallestDeviation', 'mostRight')]
try:
    tolerances = [float(t) for t in str(P.tolerances).split(',') if t.strip()]
except ValueError:
    raise ValueError('tolerances must be comma-separated numbers, got %r' % P.tolerances)
if not tolerances or min(tolerances) < 0:
    raise ValueError('tolerances must be >= 0 and not empty, got %r' % P.tolerances)
out = cli.output_folder(sys.argv, 'boundary-sweep', O.tags)

t0 = time.time()
if P.scene == 'sheared':
    if not P.source:
        raise ValueError('scene=sheared needs source=<a run_shear_box.py output folder>')
    x, y, r = boundary_scenes.sheared(P.source)
elif P.scene in boundary_scenes.BUILDERS:
    kind = boundary_scenes.BUILDERS[P.scene]
    arg = int(P.disorder) if P.scene == 'dangling' else P.disorder
    x, y, r = kind(P.nParticles, arg, P.seed)
else:
    raise ValueError('scene must be one of %s or sheared, got %r' % (', '.join(boundary_scenes.BUILDERS), P.scene))
O.reset()
ids = [O.bodies.append(utils.sphere((float(a), float(b), 0), float(c))) for a, b, c in zip(x, y, r)]
rmean = float(np.mean(r))
print('boundary-sweep: %s (disorder %g, seed %d): %d disks built in %.1f s'
      % (P.scene, P.disorder, P.seed, len(ids), time.time() - t0, ), flush=True)

rows, contours = [], []
for tol_r in tolerances:
    tol = tol_r * rmean
    t = time.perf_counter()
    truth_idx = referee.true_boundary(x, y, r, tol)
    ref_seconds = time.perf_counter() - t
    truth = [ids[k] for k in truth_idx]
    contours += [(tol_r, 'referee', 'referee', k, i) for k, i in enumerate(truth)]
    for method, fallback in SETTINGS:
        setting = method + ('+' + fallback if fallback else '')
        bi = BoundaryIdentifier(method=method, fallback=fallback, neighbourTolerance=tol, keepOnFailure=False)
        t = time.perf_counter()
        bi.identify()
        seconds = time.perf_counter() - t
        ok = bi.status == 'ok'
        found = list(bi.boundary) if ok else []
        s = referee.score(found, truth)
        rows.append(dict(scene=P.scene, disorder=P.disorder, seed=P.seed, nDisks=len(ids), tolInRadii=tol_r,
                         setting=setting, method=method, fallback=fallback or 'none', status=bi.status,
                         primaryStatus=bi.primaryStatus, usedMethod=bi.usedMethod, ok=int(ok), contour=len(found),
                         excluded=len(bi.excluded), detached=len(bi.detached), exact=int(ok and s['missed'] == 0 and s['wrong'] == 0),
                         seconds=seconds, refereeSeconds=ref_seconds, **s))
        role = 'contour' if ok else 'failedContour'
        contours += [(tol_r, setting, role, k, i) for k, i in enumerate(found if ok else bi.failedContour)]
    print('boundary-sweep: tolerance %.3g r: %s' % (tol_r, ', '.join('%s %s' % (rw['setting'], rw['status'])
                                                                  for rw in rows[-len(SETTINGS):])), flush=True)

keys = list(rows[0].keys())
with open(os.path.join(out, 'results.csv'), 'w') as f:
    f.write(','.join(keys) + '\n')
    for rw in rows:
        f.write(','.join(('%.6g' % rw[k]) if isinstance(rw[k], float) else str(rw[k]) for k in keys) + '\n')
with open(os.path.join(out, 'particles.csv'), 'w') as f:
    f.write('id,x,y,r\n')
    f.writelines('%d,%.9g,%.9g,%.9g\n' % (i, a, b, c) for i, a, b, c in zip(ids, x, y, r))
with open(os.path.join(out, 'contours.csv'), 'w') as f:
    f.write('tolInRadii,setting,role,position,id\n')
    f.writelines('%g,%s,%s,%d,%d\n' % c for c in contours)
print('boundary-sweep: done in %.1f s; results in %s' % (time.time() - t0, out), flush=True)

"""One 2D biaxial test (studies/dem/biaxial.py): membrane or rigid side walls.

Run:  scripts/yade-ext -n -x studies/run_biaxial.py [OUT_DIR [KEY=VALUE ...]]     (default OUT_DIR out/biaxial)
Parameters (KEY=VALUE, defaults in DEFAULTS):
  setup           membrane (BoundaryPressure on the identified sides) or walls (rigid pistons)
  nParticles, seed, polydispersity   the packing (radii uniform in 1 mm * (1 +- polydispersity)), compacted
                  isotropically in YADE's periodic cell at `pressure` with friction 0 (dense); same seed, same packing
  pressure        sigma3 [Pa]: compaction pressure and the lateral stress of the test
  strain          final axial strain [-]; inertial: inertial number of the axial compression [-]
  friction        disks' friction coefficient during the test [-]; damping: NewtonIntegrator's local damping [-]
  iterPeriod      steps between identifications [-]; toleranceInRadii: the identifier's relativeTolerance [-]
  records         rows of series.csv; snapshots: axial strains at which particles-<strain>.csv is written
Writes (tidy CSV, pandas reads them):
  series.csv      per record: axialStrain, volumetricStrain (-(A - A0)/A0 of the contour polygon), sigma1, sigma3
                  [Pa] (principal values of loveWeberXX, YY, XY, the contacts' average over the contour area times t),
                  mobilisedFriction ((s1-s3)/(s1+s3)), stressRatio, platenStress, lateralStress [Pa] (the
                  boundaries' own), width [m] (the centre polygon's area over its height), height [m] (platen gap),
                  area [m^2],
                  boundaryStatus, nBoundary, nDetached (disks outside the walked group: escaped), unbalancedForce, iter
  particles-<e>.csv   per disk at axial strain e: id, x, y, r [m], rotation [rad], ux, uy [m] (since strain 0)
  sides-final.csv per disk of the final contour's left and right segments: side, id, x, y [m]
  params.json     parameters, compaction result, run time, YADE version, git commit
"""
import json
import os
import sys
import time
import types

import pandas as pd
from yade import O
import yade.config

from dem import biaxial
from dem import cli, gitinfo
from dem import shear_box
from dem import packing

DEFAULTS = dict(setup='membrane', nParticles=1000, seed=1, polydispersity=0.3, pressure=1e5, young=1e8, density=2600.0,
                strain=0.2, inertial=1e-3, friction=0.5, damping=0.2, iterPeriod=20, toleranceInRadii=0.3,
                records=100, snapshots='0.05,0.1,0.2')



def main(argv):
    P = types.SimpleNamespace(**DEFAULTS)
    cli.apply_overrides(P, argv[2:])
    out = cli.output_folder(argv, 'biaxial', {})
    snaps = sorted(float(s) for s in str(P.snapshots).split(',') if s.strip())
    if P.setup not in biaxial.SETUPS:
        raise ValueError('setup must be one of %s, got %r' % (', '.join(biaxial.SETUPS), P.setup))
    if not 0 < P.strain < 0.5:
        raise ValueError('strain must be in (0, 0.5), got %r' % P.strain)
    t0, c0 = time.time(), time.process_time()
    comp = packing.compact_periodic(n=P.nParticles, seed=P.seed, rel_fuzz=P.polydispersity, young=P.young,
                                      density=P.density, friction=P.friction, pressure=P.pressure)
    test = biaxial.build(P.setup, comp, inertial=P.inertial, friction=P.friction, damping=P.damping,
                         iter_period=P.iterPeriod, tolerance_in_radii=P.toleranceInRadii)
    test.consolidate()
    test.set_platens(test.rate)
    test.set_reference()
    rows = [test.record()]
    strain_per_step = test.rate * O.dt
    steps = int(round(P.strain / strain_per_step))
    chunk = max(1, steps // P.records)
    pending = list(snaps)
    print('biaxial [%s]: %d disks, %d steps to axial strain %g' % (P.setup, len(test.ids), steps, P.strain), flush=True)
    while O.iter - rows[0]['iter'] < steps:
        shear_box.run_to_stop(chunk)
        rows.append(test.record())
        e = rows[-1]['axialStrain']
        while pending and e >= pending[0] - 0.5 * chunk * strain_per_step:
            pd.DataFrame(test.snapshot()).to_csv(os.path.join(out, 'particles-%g.csv' % pending.pop(0)), index=False)
        if len(rows) % 10 == 0:
            r = rows[-1]
            print('biaxial [%s]: axial strain %.3f, sin(phi) %.3f, volumetric strain %.4f, %.0f s'
                  % (P.setup, e, r['mobilisedFriction'], r['volumetricStrain'], time.time() - t0), flush=True)
    pd.DataFrame(rows).to_csv(os.path.join(out, 'series.csv'), index=False)
    test.bi.identify()
    pd.DataFrame([dict(side=name, id=i, x=O.bodies[i].state.pos[0], y=O.bodies[i].state.pos[1])
                  for name in ('left', 'right') for i in getattr(test.bi, name)]).to_csv(
        os.path.join(out, 'sides-final.csv'), index=False)
    for e in pending:  # snapshots beyond the strain reached: the final state
        pd.DataFrame(test.snapshot()).to_csv(os.path.join(out, 'particles-%g.csv' % e), index=False)
    with open(os.path.join(out, 'params.json'), 'w') as f:
        json.dump(dict(vars(P), dt=O.dt, steps=steps, strainRate=test.rate, thickness=test.t,
                       compaction={k: v for k, v in comp.items() if k != 'ids'},
                       wallSeconds=time.time() - t0, cpuSeconds=time.process_time() - c0,
                       membraneEntries=test.membrane.nLoaded if test.membrane else 0,
                       yadeVersion=yade.config.version, commit=gitinfo.head()), f, indent=1)
    print('biaxial [%s]: done in %.0f s; results in %s' % (P.setup, time.time() - t0, out), flush=True)


main(sys.argv)

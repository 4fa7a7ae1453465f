"""Measurement (not a test): three ways to put the membrane and the platens of the biaxial test together.

Run:  scripts/yade-ext -n -x studies/benchmarks/bench_biaxial_platens.py [N [SEEDS [STRAIN]]]   (default 400 3 0.06)
Writes studies/benchmarks/biaxial-platens-<YYYY-MM-DD>.txt (a header line, then a table pandas reads with
comment='#', sep=r'\\s+') and prints it.

Each seed's packing (studies/dem/packing.compact_periodic: polydispersity 0.3, sigma3 = 1e5 Pa, friction 0.5, the
biaxial study's defaults) is tested three times, with the membrane (BoundaryPressure at sigma3 on the left and
right segments) in each:
  corners        the study's design (dem.biaxial.build('membrane')): flat frictionless platens, the contour split
                 by its corners, so each end surface is a platen's segment whether or not its disks touch it
  drivenLayers   the same platens, the contour split by contact with them (segmentMode 'drivenLayers'): only the
                 end disks touching a platen are the platen's; the rest of each end is left or right, and loaded
  gluedDisks     the flat platens removed and the sample's end disks (its top and bottom segments, split by
                 corners) made the platens: fixed, frictionless, moved like the flat platens; split by corners
Each is consolidated by dem.biaxial.Test.consolidate (the platens servoed to sigma3) and then compressed to axial
strain STRAIN at the study's inertial number 1e-3. Columns, one row per design and seed:
  endTouching      share of the end disks (the contour's top and bottom segments split by corners) in contact with
                   a platen at the end of the consolidation [-]
  axialLW, lateralLW   the Love-Weber axial (yy) and lateral (xx) stress of the disk-disk contacts over sigma3 at the
                   end of the consolidation [-]; the platens then carry sigma3
  lateralLWLoaded  the Love-Weber lateral stress over sigma3, mean over axial strain STRAIN/3 to STRAIN [-]
  peakFriction     the largest (s1 - s3)/(s1 + s3) up to STRAIN [-]
  cpuSeconds       of the design's build, consolidation and compression (not the packing's compaction)
"""
import math
import os
import sys
import time

import numpy as np
import pandas as pd
from yade import O, utils
from yade.wrapper import FrictMat

from dem import biaxial
from dem import packing
from benchmarks import stamp

DESIGNS = ('corners', 'drivenLayers', 'gluedDisks')
SIGMA3, FRICTION, INERTIAL = 1e5, 0.5, 1e-3
SAMPLE_BIT = 8  # groupMask bit of the sample's disks: the identifier considers those only (not a glued platen)


class GluedPlatens(biaxial.Test):
    """A Test whose platens are rows of fixed (glued) disks instead of walls; a platen's surface is taken at its
    disks' mean height less (top) or plus (bottom) their mean radius."""

    def __init__(self, test, rows, r):
        super().__init__(test.setup, test.ids, test.t, test.sigma3, test.rate, {}, test.bi, test.membrane)
        self.rows, self.r = rows, r

    def _y(self, name):
        return float(np.mean([O.bodies[i].state.pos[1] for i in self.rows[name]]))

    def platen_gap(self):
        return (self._y('top') - self.r) - (self._y('bottom') + self.r)

    def wall_force(self, name):
        """Axial (y) contact force on platen `name` [N], magnitude: the sum of its disks' forces of the last step, in
        which the contacts between two of its disks cancel; a sideways resultant is left out, as a flat
        frictionless platen carries none."""
        return abs(sum(O.forces.f(b)[1] for b in self.rows[name]))

    def set_platens(self, rate):
        h = self.platen_gap()
        for name, v in (('top', -0.5 * rate * h), ('bottom', 0.5 * rate * h)):
            for i in self.rows[name]:
                O.bodies[i].state.vel = (0, v, 0)


def glue(test):
    """Make the end disks of `test` (its contour's top and bottom segments, split by corners) the platens: fixed,
    frictionless, moved like the flat platens they replace, which are removed. Returns the Test of the rest."""
    smooth = [m for m in O.materials if m.label == 'smooth'][0]
    test.bi.identify()
    rows = {name: list(getattr(test.bi, name)) for name in ('top', 'bottom')}
    for name in ('top', 'bottom'):
        O.bodies.erase(test.walls[name])
        for i in rows[name]:
            b = O.bodies[i]
            b.dynamic = False
            b.state.vel = b.state.angVel = (0, 0, 0)
            b.material = smooth
            b.groupMask = 1  # not SAMPLE_BIT: the identifier walks the rest
            for it in list(b.intrs()):  # contacts re-made with the smooth material's friction
                O.interactions.erase(it.id1, it.id2)
    glued = set(rows['top'] + rows['bottom'])
    test.ids = [i for i in test.ids if i not in glued]
    r = float(np.mean([O.bodies[i].shape.radius for i in glued]))
    return GluedPlatens(test, rows, r)


def platen_bodies(test, design, name):
    return set(test.rows[name]) if design == 'gluedDisks' else {test.walls[name]}


def end_touching(test, design):
    """Share of the corners-split end disks touching a platen."""
    mode = test.bi.segmentMode
    test.bi.segmentMode = 'corners'
    test.bi.identify()
    touching = total = 0
    for name in ('top', 'bottom'):
        platen = platen_bodies(test, design, name)
        for i in getattr(test.bi, name):
            total += 1
            touching += any(it.isReal and (it.id1 in platen or it.id2 in platen) for it in O.bodies[i].intrs())
    test.bi.segmentMode = mode
    test.bi.identify()
    return touching / max(total, 1)


def run(design, comp, strain):
    c0 = time.process_time()
    test = biaxial.build('membrane', comp, inertial=INERTIAL, friction=FRICTION)
    for i in test.ids:
        O.bodies[i].groupMask = 1 | SAMPLE_BIT
    test.bi.mask = SAMPLE_BIT
    if design == 'drivenLayers':
        for name, bit in (('bottom', 2), ('top', 4)):
            O.bodies[test.walls[name]].groupMask = 1 | bit
        test.bi.bottomMask, test.bi.topMask = 2, 4
        test.bi.segmentMode = 'drivenLayers'
    elif design == 'gluedDisks':
        test = glue(test)
    test.bi.identify()
    test.consolidate()
    s = test.stress()
    row = dict(design=design, endTouching=end_touching(test, design), axialLW=s[1, 1] / SIGMA3,
               lateralLW=s[0, 0] / SIGMA3)
    test.set_platens(test.rate)
    rows = [test.record()]
    steps = int(round(strain / (test.rate * O.dt)))
    while O.iter - rows[0]['iter'] < steps:
        packing.run_to_stop(max(1, steps // 60))
        rows.append(test.record())
    df = pd.DataFrame(rows)
    loaded = df[df.axialStrain >= strain / 3]
    row.update(lateralLWLoaded=loaded.loveWeberXX.mean() / SIGMA3, peakFriction=df.mobilisedFriction.max(),
               cpuSeconds=time.process_time() - c0)
    print('platens [%s]: %s' % (design, ', '.join('%s %.4g' % (k, v) for k, v in row.items() if k != 'design')),
          flush=True)
    return row


def main(argv):
    n = int(argv[1]) if len(argv) > 1 else 400
    seeds = int(argv[2]) if len(argv) > 2 else 3
    strain = float(argv[3]) if len(argv) > 3 else 0.06
    if n < 150:  # at N = 100 the contour of seed 1 loses its area during the consolidation (ZeroDivisionError)
        raise ValueError('N must be at least 150, got %d' % n)
    rows = []
    for seed in range(1, seeds + 1):
        for design in DESIGNS:
            comp = packing.compact_periodic(n=n, seed=seed, rel_fuzz=0.3, friction=FRICTION, pressure=SIGMA3)
            rows.append(dict(seed=seed, **run(design, comp, strain)))
    head = ('# biaxial test, three platen designs with the membrane; %s; commit %s; machine: %s; N = %d, '
            'seeds 1-%d, axial strain %g, inertial number %g, sigma3 %g Pa\n'
            % (time.strftime('%Y-%m-%d %H:%M'), stamp.commit(('yade_ext', 'studies')), stamp.machine(), n, seeds,
               strain, INERTIAL, SIGMA3))
    table = pd.DataFrame(rows).to_string(index=False, float_format=lambda v: '%.4g' % v)
    path = os.path.join(stamp.ROOT, 'studies', 'benchmarks', 'biaxial-platens-%s.txt' % time.strftime('%Y-%m-%d'))
    with open(path, 'w') as f:
        f.write(head + table + '\n')
    print(head + table)
    print('wrote', path)


main(sys.argv)

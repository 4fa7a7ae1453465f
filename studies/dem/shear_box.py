"""Shear box of the paper's section 4 (Fig. 6) and its two references, on the same packing.

Set-ups (the `setup` argument of `build`):
  weakPeriodic  the paper's box: the driven top and bottom boundary layers impose the shear, the left and
                right sides of the contour that BoundaryIdentifier re-identifies every iterPeriod steps
                (segmentMode 'drivenLayers') are coupled by WeakPeriodicEngine, by the paper's velocity
                penalty (coupling 'velocity') or by contacts with the opposite layer's images ('contact');
  periodicCell  reference (a): YADE's periodic cell sheared through O.cell.velGrad (flipFlippable on), the
                ground truth for periodicity;
  walls         reference (b): the same box with plain rigid side walls (the naive alternative).

Driven layers. After compaction in the periodic cell, the disks whose centres lie within `layerDepth`
of the cell's top (bottom) edge form the top (bottom) boundary layer. They move rigidly: top at +V,
bottom at -V. Each layer is an x-periodic chain (it was cut from a periodic packing), so it is extended
by its own image to twice the box width (half a width of overhang on each side). In the weak-periodic
box the free material is a parallelogram whose top and bottom rows move with the layers, so the
layers' overhang stays where the material is at any strain; between rigid walls the material stays
put, and the layers are re-wrapped modulo 2 x width far outside the box instead. Only these kinematic
disks are ever re-wrapped; no free disk crosses from one side to the other. The top layer's vertical
motion is fixed or servo-controlled to a constant normal stress.

Library (run under YADE: scripts/yade-ext). The study driver is studies/run_shear_box.py.
Units SI: lengths [m], stresses [Pa], velocities [m/s], times [s]. Masses are YADE's (spheres, not
disks). Stresses are per unit area of the x-y plane divided by a thickness t = nominal mean diameter;
ratios and solid fractions do not depend on t.
"""
import math
import os
import sys

import numpy as np
from yade import O, utils, pack
from yade.wrapper import (ForceResetter, InsertionSortCollider, Bo1_Sphere_Aabb, Bo1_Wall_Aabb, InteractionLoop,
                          Ig2_Sphere_Sphere_ScGeom, Ig2_Wall_Sphere_ScGeom, Ip2_FrictMat_FrictMat_FrictPhys,
                          Law2_ScGeom_FrictPhys_CundallStrack, NewtonIntegrator, FrictMat, PyRunner,
                          TranslationEngine, BoundaryIdentifier, WeakPeriodicEngine)

FREE_DOFS = 'zXY'       # 2D: no z translation, no rotation about x or y
DRIVEN_DOFS = 'xyzXYZ'  # driven disks: velocity imposed, no rotation (a rough, rigid boundary layer)
SETUPS = ('weakPeriodic', 'periodicCell', 'walls')
COUPLINGS = ('velocity', 'contact', 'contact+velocity')
# groupMask bits: 1 free-driven, 4 free-wall and identified, 8 the top layer, 16 the bottom layer
# (BoundaryIdentifier tells the two driven layers apart by them)
FREE_MASK, WALL_MASK, IDENTIFY_MASK, TOP_BIT, BOTTOM_BIT = 5, 4, 4, 8, 16
TOP_MASK, BOTTOM_MASK = 1 | TOP_BIT, 1 | BOTTOM_BIT


def stop_after_this_step():
    """From inside a step (a PyRunner): end the current O.run after this step is complete.

    O.pause() is not safe there: it only clears the loop's flag, so O.run(n, True) in the main thread
    returns while the simulation thread is still inside the step, and what the script does next (change
    O.engines, move bodies) races with the rest of the step. An O.engines assigned then is queued until
    the next step and O.engines still reads the old list; that is how a box once lost its boundary engine.
    O.stopAtIter ends the loop only after the whole step."""
    O.stopAtIter = O.iter + 1


def run_to_stop(steps):
    """O.run(steps, True) that returns only with the step complete (O.subStep == -1); RuntimeError if not."""
    O.run(steps, True)
    if O.subStep != -1:
        raise RuntimeError('the simulation loop stopped inside a step (O.subStep = %d); a PyRunner called O.pause()? '
                           'use shear_box.stop_after_this_step()' % O.subStep)


def compact_periodic(n=400, radius=1e-3, rel_fuzz=0.3, seed=1, young=1e8, friction=0.5,
                     compaction_friction=0.0, pressure=1e5, rate=0.5, verbose=True, density=2600.0):
    """Isotropic compaction of n disks in YADE's periodic cell to a mean in-plane pressure [Pa].

    radius [m] mean, radii uniform in radius*(1 +- rel_fuzz) (0 <= rel_fuzz < 1); young [Pa], density [kg/m3]
    of the disks' FrictMat (Poisson 0.3); rate: compaction strain rate relative to
    sqrt(pressure/density)/radius [-]. Friction is `compaction_friction` during compaction (denser packing)
    and `friction` afterwards. Stresses use the thickness t = 2*radius (the nominal mean diameter).
    Returns dict(ids, pressure, solidFraction, width, height, iters). O.periodic stays True.
    """
    for name, value in (('n', n), ('radius', radius), ('young', young), ('pressure', pressure), ('density', density)):
        if not (value > 0):
            raise ValueError('%s must be > 0, got %r' % (name, value))
    if not 0 <= rel_fuzz < 1:
        raise ValueError('rel_fuzz (polydispersity) must be in [0, 1), got %r' % rel_fuzz)
    O.reset()
    mat = O.materials.append(FrictMat(young=young, poisson=0.3, density=density,
                                      frictionAngle=math.atan(compaction_friction), label='grains'))
    area = n * math.pi * radius ** 2 * (1 + rel_fuzz ** 2 / 3) / 0.45  # loose: solid fraction about 0.45
    side = math.sqrt(area)
    sp = pack.SpherePack()
    sp.makeCloud((0, 0, 0), (side, side, 0), rMean=radius, rRelFuzz=rel_fuzz, num=n, periodic=True, seed=seed)
    O.periodic = True
    # the cell's z size must exceed every disk's bounding box (collider); stresses are rescaled from
    # YADE's volume (x-y area times z size) to the thickness t = 2*radius reported everywhere
    zsize = 10 * radius * (1 + rel_fuzz)
    thickness = 2 * radius
    O.cell.setBox(side, side, zsize)
    ids = []
    for c, r in sp:
        b = utils.sphere(c, r, material=mat)
        b.state.blockedDOFs = FREE_DOFS
        ids.append(O.bodies.append(b))
    O.engines = [
        ForceResetter(),
        InsertionSortCollider([Bo1_Sphere_Aabb()], allowBiggerThanPeriod=False),
        InteractionLoop([Ig2_Sphere_Sphere_ScGeom()], [Ip2_FrictMat_FrictMat_FrictPhys()],
                        [Law2_ScGeom_FrictPhys_CundallStrack()]),
        NewtonIntegrator(damping=0.4, gravity=(0, 0, 0), label='newton'),
    ]
    O.dt = 0.5 * utils.PWaveTimeStep()
    strain_rate = rate * math.sqrt(pressure / density) / radius * 1e-2

    def mean_pressure():
        s = utils.getStress()
        return -0.5 * (s[0, 0] + s[1, 1]) * zsize / thickness

    # The elastic strain at the target is only about pressure/young (1e-3 by default): compress in chunks
    # small against it, then servo the cell with a rate that cannot overshoot within one chunk. The
    # controller runs inside the engine loop (a PyRunner), which is much faster than many short O.run calls.
    chunk = 20
    fine_rate = 0.05 * (pressure / young) / (chunk * O.dt)
    ctl = dict(phase='compress', settled=0, checks=0, p=0.0)

    def control():
        p = ctl['p'] = mean_pressure()
        ctl['checks'] += 1
        if ctl['phase'] == 'compress':
            if p >= pressure:
                ctl['phase'], ctl['checks'] = 'servo', 0
            else:
                rate_now = strain_rate if p < 0.1 * pressure else min(strain_rate, 4 * fine_rate)
                O.cell.velGrad = utils.Matrix3(-rate_now, 0, 0, 0, -rate_now, 0, 0, 0, 0)
                if verbose and O.iter % 4000 < chunk:
                    print('compaction: %d steps, p = %.3g Pa (target %.3g)' % (O.iter, p, pressure), flush=True)
                return
        ctl['settled'] = ctl['settled'] + 1 if abs(p / pressure - 1) < 0.02 else 0
        if ctl['settled'] >= 10 and ctl['checks'] >= 50:  # settled: 10 checks in a row within 2 %
            ctl['phase'] = 'done'
            stop_after_this_step()
            return
        g = -fine_rate * max(-1.0, min(1.0, 1 - p / pressure))
        O.cell.velGrad = utils.Matrix3(g, 0, 0, 0, g, 0, 0, 0, 0)

    import __main__
    __main__._shear_box_compaction = control
    O.engines = O.engines + [PyRunner(command='_shear_box_compaction()', iterPeriod=chunk, initRun=True)]
    run_to_stop(400000)
    O.engines = O.engines[:-1]
    iters = O.iter
    if ctl['phase'] != 'done':
        raise RuntimeError('compaction did not settle at %g Pa in %d steps (p = %g, phase %s)'
                           % (pressure, iters, ctl['p'], ctl['phase']))
    O.cell.velGrad = utils.Matrix3.Zero
    for i in O.materials:
        i.frictionAngle = math.atan(friction)
    for it in O.interactions:
        it.phys.tangensOfFrictionAngle = friction
    w, h = O.cell.hSize[0, 0], O.cell.hSize[1, 1]
    solid = sum(math.pi * O.bodies[i].shape.radius ** 2 for i in ids) / (w * h)
    return dict(ids=ids, pressure=mean_pressure(), solidFraction=solid, width=w, height=h, iters=iters, thickness=thickness)


def read_packing(path, min_disks=50):
    """A user's 2D packing from a CSV file with columns x, y, r [m] (more columns are ignored; a z column,
    if present, must be constant). Returns numpy arrays x, y, r. ValueError, naming the problem, for a
    missing file or column, fewer than min_disks disks, non-finite values, radii <= 0 or a 3D packing."""
    import csv
    try:
        with open(path, newline='') as f:
            rows = list(csv.DictReader(line for line in f if not line.lstrip().startswith('#')))
    except OSError as e:
        raise ValueError('packing %s: cannot be read (%s)' % (path, e.strerror))
    if not rows or not {'x', 'y', 'r'} <= set(rows[0]):
        raise ValueError('packing %s: needs the columns x, y, r (metres), got %s'
                         % (path, ', '.join(rows[0]) if rows else 'no rows'))
    try:
        cols = {k: np.array([float(row[k]) for row in rows]) for k in ('x', 'y', 'r') + (('z',) if 'z' in rows[0] else ())}
    except (TypeError, ValueError):
        raise ValueError('packing %s: a value of x, y, r or z is not a number' % path)
    if len(rows) < min_disks:
        raise ValueError('packing %s: %d disks, at least %d are needed for a box with driven layers and sides'
                         % (path, len(rows), min_disks))
    bad = ~np.isfinite(np.column_stack(list(cols.values()))).all(axis=1)
    if bad.any():
        raise ValueError('packing %s: row %d (and %d more) has a NaN or infinite value' % (path, int(np.argmax(bad)) + 2, int(bad.sum()) - 1))
    if (cols['r'] <= 0).any():
        raise ValueError('packing %s: row %d has a radius <= 0' % (path, int(np.argmax(cols['r'] <= 0)) + 2))
    if 'z' in cols and np.ptp(cols['z']) > 0.5 * cols['r'].min():
        raise ValueError('packing %s: not 2D: z ranges over %g m, more than half the smallest radius' % (path, np.ptp(cols['z'])))
    return cols['x'], cols['y'], cols['r']


def touching_period(x, y, r):
    """The smallest horizontal period at which no disk overlaps an image (shifted by the period along
    x) of another [m]: the images of the packing's two sides just touch. Only disks within 4 largest
    diameters of the left and right extremes are compared."""
    dmax = 2 * r.max()
    left, right = x < x.min() + 4 * dmax, x > x.max() - 4 * dmax
    xa, ya, ra = x[left][:, None], y[left][:, None], r[left][:, None]
    xb, yb, rb = x[right][None, :], y[right][None, :], r[right][None, :]
    s2, dy2 = (ra + rb) ** 2, (yb - ya) ** 2
    level = dy2 < s2
    return float(np.max(np.where(level, xb - xa + np.sqrt(np.where(level, s2 - dy2, 0)), -np.inf)))


def load_packing(path, young=1e8, friction=0.5, density=2600.0):
    """Starts the box from a user's packing (read_packing) instead of compact_periodic: the disks are put
    into a periodic cell whose width is the packing's own period (touching_period) and whose height spans
    the packing, so that build() cuts the driven layers and the sides from the packing itself; the
    weak-periodic and walls set-ups can then run on it (not periodicCell: the packing is not periodic in
    height). Materials as in compact_periodic. Returns the dict compact_periodic returns (pressure NaN:
    the packing's own stress is unknown, iters 0)."""
    x, y, r = read_packing(path)
    period = touching_period(x, y, r)
    x0, y0 = x.min(), y.min() - r.max()
    if (x - x0).max() >= period:
        raise ValueError('packing %s: a disk lies more than one period (%g m) right of the left-most one; the packing '
                         'has no straight left and right sides' % (path, period))
    height = y.max() + r.max() - y0
    O.reset()
    mat = O.materials.append(FrictMat(young=young, poisson=0.3, density=density, frictionAngle=math.atan(friction), label='grains'))
    O.periodic = True
    O.cell.setBox(period, height, 10 * r.max())
    ids = []
    for xi, yi, ri in zip(x - x0, y - y0, r):
        b = utils.sphere((xi, yi, 0), ri, material=mat)
        b.state.blockedDOFs = FREE_DOFS
        ids.append(O.bodies.append(b))
    rmean = float(r.mean())
    solid = float(np.sum(np.pi * r ** 2) / (period * (y.max() - y.min() + 2 * rmean)))
    return dict(ids=ids, pressure=float('nan'), solidFraction=solid, width=period, height=height, iters=0,
                thickness=2 * rmean, packing=os.path.abspath(path))


def cut_layers(ids, depth):
    """In the periodic cell, before to_box: split `ids` into the top layer (centre within `depth` [m] of
    the cell's top edge), the bottom layer (within `depth` of the bottom edge) and the free disks."""
    if not depth > 0:
        raise ValueError('layer depth must be > 0, got %r' % depth)
    h = O.cell.hSize[1, 1]
    if 2 * depth > 0.5 * h:
        raise ValueError('layer depth %g m leaves less than half of the cell height %g m free' % (depth, h))
    top, bottom, free = [], [], []
    for i in ids:
        y = O.cell.wrap(O.bodies[i].state.pos)[1]
        (top if y >= h - depth else bottom if y < depth else free).append(i)
    return top, bottom, free


def to_box(ids):
    """Leave the periodic cell: wrap every disk into the cell and make the scene aperiodic."""
    for i in ids:
        b = O.bodies[i]
        b.state.pos = O.cell.wrap(b.state.pos)
    O.interactions.clear()
    O.periodic = False


class Drive:
    """State shared by the PyRunners of a set-up (one per scene, module global `drive`).

    setup: one of SETUPS; shearRate [1/s]; velocity V [m/s] (top +V, bottom -V; periodic cell: the
    equivalent V = shearRate * height0 / 2); width [m] (box: the periodic width the layers repeat with);
    thickness t [m]; normalStress [Pa] (servo target, None: vertical motion fixed); servoGain [-]: fraction
    of the servo's stability bound (see gain); servoPeriod [steps];
    free, top, bottom: disk ids (top/bottom: the driven layers including their images; empty in the cell);
    walls: ids of the side walls; height0 [m]: initial distance between the driven layers' mean lines
    (cell: initial cell height); xc [m]: x of the box's centre (layers re-wrap within xc +- width);
    time0 [s]: O.time when the shear started."""

    def __init__(self, **kw):
        self.__dict__.update(kw)
        self.wraps = 0
        self.vy = 0.0

    def strain(self):
        return self.shearRate * (O.time - self.time0)

    def events(self):
        """Every identification whose primary method failed, from BoundaryIdentifier.failureLog, with the
        strain and the action taken: fallback (the secondary method succeeded), keptPrevious (the identifier
        kept its last boundary) or keptSides (WeakPeriodicEngine kept its last sides)."""
        if self.setup != 'weakPeriodic':
            return []
        out = []
        for e in engine('boundary').failureLog:
            action = 'fallback' if e['status'] == 'ok' else 'keptPrevious' if e['keptPrevious'] else 'keptSides'
            out.append(dict(iter=e['iter'], strain=self.shearRate * O.dt * (e['iter'] - self.iter0),
                            primaryStatus=e['primaryStatus'], status=e['status'], usedMethod=e['usedMethod'],
                            action=action, keptPrevious=e['keptPrevious']))
        return out

    def layer_lines(self):
        """Mean y of the top and bottom driven layers [m] (cell: 0 and the cell height)."""
        if self.setup == 'periodicCell':
            return 0.0, O.cell.hSize[1, 1]
        if not hasattr(self, '_lineOffsets'):  # the layers are rigid: one disk each tells where they are
            self._lineOffsets = [sum(O.bodies[i].state.pos[1] for i in ids) / len(ids) - O.bodies[ids[0]].state.pos[1]
                                 for ids in (self.bottom, self.top)]
        return (O.bodies[self.bottom[0]].state.pos[1] + self._lineOffsets[0],
                O.bodies[self.top[0]].state.pos[1] + self._lineOffsets[1])

    def stresses(self):
        """(shear stress, normal stress) [Pa], compression positive, on the driven layers (box: forces of
        the grains on the layers over width*t; cell: YADE's Love-Weber stress over the cell)."""
        if self.setup == 'periodicCell':
            s = utils.getStress() * (O.cell.hSize[2, 2] / self.thickness)
            return s[0, 1], -s[1, 1]
        ex = utils.Vector3(1, 0, 0)
        area = self.current_width() * self.thickness
        tau = 0.5 * (-utils.sumForces(self.top, ex) + utils.sumForces(self.bottom, ex)) / area
        return tau, self.normal_stress()

    def gain(self):
        """Servo gain g of dh/dt = g * shearRate * h * (sigma/normalStress - 1) [-]: servoGain times the
        stability bound of a proportional servo updated every servoPeriod steps, taking the packing's
        modulus at its upper bound, the disks' Young's modulus: g * shearRate * servoPeriod * dt * young /
        normalStress <= 1 (at most 10: beyond, the lag is already below 1 % of the dilatancy rate)."""
        young = O.bodies[self.free[0]].material.young
        bound = self.normalStress / (self.shearRate * self.servoPeriod * O.dt * young)
        return min(10.0, self.servoGain * bound)

    def normal_stress(self):
        """The normal stress alone [Pa], compression positive (the servo's measurement, kept cheap)."""
        if self.setup == 'periodicCell':
            return self.stresses()[1]
        ey = utils.Vector3(0, 1, 0)
        return 0.5 * (utils.sumForces(self.top, ey) - utils.sumForces(self.bottom, ey)) / (self.current_width() * self.thickness)

    def current_width(self):
        """Width of the layer [m]: weakPeriodic with contacts, the period of the images; with the velocity
        coupling, the packing's period times the relative change of WeakPeriodicEngine.width (held by its
        position term); walls, the wall gap; cell, the cell width."""
        if self.setup == 'weakPeriodic' and self.weakEngine.coupling != 'velocity':
            return self.weakEngine.period
        if self.setup == 'weakPeriodic':  # the packing's period, scaled by the drift of the side lines' distance
            w = self.weakEngine.width
            if w > 0 and not getattr(self, 'lineWidth0', 0):
                self.lineWidth0 = w
            return self.width * (w / self.lineWidth0 if w > 0 else 1.0)
        if self.setup == 'walls':
            return O.bodies[self.walls[1]].state.pos[0] - O.bodies[self.walls[0]].state.pos[0]
        return O.cell.hSize[0, 0]

    def step(self):
        """Every servoPeriod steps: servo of the top layer (or of the cell height). The layers' velocities
        are imposed every step by two TranslationEngines (labels topLayer, bottomLayer); the servo only
        turns the top one's direction."""
        if self.normalStress is not None:
            sigma = self.normal_stress()
            yb, yt = self.layer_lines()
            h = yt - yb
            rate = self.gain() * self.shearRate * (sigma / self.normalStress - 1)
            rate = max(-0.5 * self.shearRate, min(0.5 * self.shearRate, rate))  # |dh/dt| <= shearRate * h / 2
            self.vy = rate * h
        if self.setup == 'periodicCell':
            O.cell.velGrad = utils.Matrix3(0, self.shearRate, 0, 0, self.vy / O.cell.hSize[1, 1], 0, 0, 0, 0)
            return
        top = self.topEngine
        top.translationAxis = utils.Vector3(self.velocity, self.vy, 0)  # normalised by the engine
        top.velocity = math.hypot(self.velocity, self.vy)

    def wrap(self):
        """Every 50 steps: re-wrap the layers' disks that left [xc - width, xc + width) by 2 * width. The
        bound is half a width outside the box, far more than the layers move in 50 steps."""
        lo, hi = self.xc - self.width, self.xc + self.width
        for i in self.top + self.bottom:
            s = O.bodies[i].state
            x = s.pos[0]
            if x >= hi or x < lo:
                s.pos = (x - 2 * self.width if x >= hi else x + 2 * self.width, s.pos[1], s.pos[2])
                self.wraps += 1


drive = None


def engine(label):
    """The engine of O.engines with this label."""
    for e in O.engines:
        if e.label == label:
            return e
    raise KeyError(label)


def _make_layer(ids, width, vx, mask):
    """Driven layer from the disks `ids` (x in [0, width)) plus an image of each, shifted by +-width so
    that the layer covers [-width/2, 3 width/2), all with groupMask `mask`. Returns all ids."""
    out = []
    for i in ids:
        b = O.bodies[i]
        x, y, z = b.state.pos
        image = utils.sphere((x + width if x < 0.5 * width else x - width, y, z), b.shape.radius, material=b.material)
        for body in (b, image):
            body.state.blockedDOFs = DRIVEN_DOFS
            body.groupMask = mask
            body.state.vel = (vx, 0, 0)
            body.state.angVel = (0, 0, 0)
        out += [i, O.bodies.append(image)]
    return out


def build(setup, ids, comp, shear_rate, layer_depth=None, normal_stress=None, servo_gain=0.5, servo_period=0,
          tolerance=None, iter_period=100, method='mostRight', fallback='smallestDeviation', stiffness=0.05,
          position_stiffness=0.001, damping=0.0, vertical=False, coupling='velocity'):
    """Engines and driven layers of one set-up on the compacted packing `ids` (compact_periodic's result
    `comp`; the scene must still be periodic). shear_rate [1/s] > 0; layer_depth [m] (default 1.5 mean
    diameters) of the driven layers (boxes only); normal_stress [Pa] or None (vertical motion fixed);
    servo_gain [-]: fraction of the servo's stability bound (Drive.gain); the top moves at
    dh/dt = gain * shear_rate * h * (sigma/normal_stress - 1), capped at shear_rate * h / 2; servo_period
    [steps] between servo updates, 0: the longest (at most 20) that still allows a gain of about 2 (O.dt must
    be set); tolerance [m]: BoundaryIdentifier.neighbourTolerance (weakPeriodic);
    stiffness, position_stiffness, vertical, coupling: WeakPeriodicEngine's (with coupling 'contact' the period
    is the cell width and the position term is off); damping: NewtonIntegrator's. Returns the Drive."""
    global drive
    if setup not in SETUPS:
        raise ValueError('setup must be one of %s, got %r' % (', '.join(SETUPS), setup))
    if not shear_rate > 0:
        raise ValueError('shear_rate must be > 0, got %r' % shear_rate)
    if coupling not in COUPLINGS:
        raise ValueError('coupling must be one of %s, got %r' % (', '.join(COUPLINGS), coupling))
    if normal_stress is not None and not normal_stress > 0:
        raise ValueError('normal_stress must be > 0 or None, got %r' % normal_stress)
    if not O.periodic:
        raise ValueError('build() needs the periodic scene that compact_periodic left')
    rmean = sum(O.bodies[i].shape.radius for i in ids) / len(ids)
    width, thickness = comp['width'], comp['thickness']
    if not 0 < servo_gain <= 1:
        raise ValueError('servo_gain is a fraction of the stability bound: 0 < servo_gain <= 1, got %r' % servo_gain)
    if servo_period == 0 and normal_stress is not None:  # auto: the period that allows a gain of about 2
        young = O.bodies[ids[0]].material.young
        servo_period = max(1, min(20, int(normal_stress / (4 * shear_rate * O.dt * young))))
    elif servo_period == 0:
        servo_period = 20
    if not (isinstance(servo_period, int) and servo_period >= 1):
        raise ValueError('servo_period must be an integer >= 1, or 0 for automatic, got %r' % servo_period)
    common = dict(setup=setup, shearRate=shear_rate, width=width, thickness=thickness, normalStress=normal_stress,
                  servoGain=servo_gain, servoPeriod=servo_period, xc=0.5 * width, walls=[])
    import __main__  # PyRunner commands run in __main__'s namespace (yade's script or pytest)
    __main__.shear_box = sys.modules[__name__]
    newton = NewtonIntegrator(damping=damping, gravity=(0, 0, 0), label='newton')
    loop = InteractionLoop([Ig2_Sphere_Sphere_ScGeom(), Ig2_Wall_Sphere_ScGeom()], [Ip2_FrictMat_FrictMat_FrictPhys()],
                           [Law2_ScGeom_FrictPhys_CundallStrack()])
    runner = PyRunner(command='shear_box.drive.step()', iterPeriod=servo_period, initRun=True, label='servo')
    if setup == 'periodicCell':
        O.cell.trsf = utils.Matrix3.Identity
        O.cell.flipFlippable = True
        h0 = O.cell.hSize[1, 1]
        drive = Drive(free=list(ids), top=[], bottom=[], velocity=0.5 * shear_rate * h0, height0=h0, **common)
        O.cell.velGrad = utils.Matrix3(0, shear_rate, 0, 0, 0, 0, 0, 0, 0)
        O.engines = [ForceResetter(), InsertionSortCollider([Bo1_Sphere_Aabb()], allowBiggerThanPeriod=False),
                     loop, runner, newton]
        drive.time0 = O.time
        return drive
    depth = layer_depth if layer_depth is not None else 3 * rmean
    top, bottom, free = cut_layers(ids, depth)
    if not top or not bottom:
        raise ValueError('layer depth %g m leaves the top or the bottom driven layer empty' % depth)
    to_box(ids)
    for i in free:
        O.bodies[i].groupMask = FREE_MASK
    yt = sum(O.bodies[i].state.pos[1] for i in top) / len(top)
    yb = sum(O.bodies[i].state.pos[1] for i in bottom) / len(bottom)
    velocity = 0.5 * shear_rate * (yt - yb)
    top, bottom = _make_layer(top, width, velocity, TOP_MASK), _make_layer(bottom, width, -velocity, BOTTOM_MASK)
    drive = Drive(free=free, top=top, bottom=bottom, velocity=velocity, height0=yt - yb, **common)
    engines = [ForceResetter(), InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Wall_Aabb()]), loop]
    if setup == 'walls':
        xl = min(O.bodies[i].state.pos[0] - O.bodies[i].shape.radius for i in free)
        xr = max(O.bodies[i].state.pos[0] + O.bodies[i].shape.radius for i in free)
        mat = O.bodies[free[0]].material
        drive.walls = [O.bodies.append(utils.wall(x, axis=0, sense=s, material=mat, mask=WALL_MASK)) for x, s in ((xl, 1), (xr, -1))]
    else:
        if tolerance is None:
            tolerance = 0.3 * rmean
        bi = BoundaryIdentifier(method=method, fallback=fallback, neighbourTolerance=tolerance, mask=IDENTIFY_MASK,
                                iterPeriod=iter_period, initRun=True, segmentMode='drivenLayers', topMask=TOP_BIT,
                                bottomMask=BOTTOM_BIT, label='boundary')
        contact = coupling != 'velocity'
        # vertical belongs to the velocity penalty: without one (coupling 'contact') the engine refuses it
        wp = WeakPeriodicEngine(identifier=bi, coupling=coupling, stiffness=stiffness,
                                vertical=bool(vertical) and coupling != 'contact',
                                positionStiffness=0.0 if contact else position_stiffness,
                                period=width if contact else float('nan'), label='weak')
        engines += [bi, wp]
    layers = [TranslationEngine(ids=top, velocity=velocity, translationAxis=(1, 0, 0), label='topLayer'),
              TranslationEngine(ids=bottom, velocity=velocity, translationAxis=(-1, 0, 0), label='bottomLayer')]
    if setup == 'walls':
        layers.append(PyRunner(command='shear_box.drive.wrap()', iterPeriod=50, label='wrap'))
    O.engines = engines + [runner] + layers + [newton]
    drive.topEngine = layers[0]
    drive.weakEngine = wp if setup == 'weakPeriodic' else None
    drive.time0, drive.iter0 = O.time, O.iter
    return drive


def free_state():
    """Free disks as numpy arrays in the layer's frame: x (periodic cell: sheared back by the cell's skew;
    weak-periodic box: in the material's frame, see material_frame),
    y from the bottom layer's line, radius, vx relative to the mean field's centre (box: absolute, since
    the layers move at +-V; cell: minus shearRate*height/2) and vy, mass. Lengths [m], velocities [m/s]."""
    d = drive
    n = len(d.free)
    x, y, r, vx, vy, m = (np.empty(n) for _ in range(6))
    yb, yt = d.layer_lines()
    cell = d.setup == 'periodicCell'
    if cell:
        hs = O.cell.hSize
        h, grad = hs[1, 1], O.cell.velGrad

    for k, i in enumerate(d.free):
        b = O.bodies[i]
        p, v = b.state.pos, b.state.vel
        if cell:
            w = O.cell.wrap(p)
            v = v + grad * (w - p)  # the image in the cell moves with the mean field at its own position
            x[k] = w[0] - hs[0, 1] * w[1] / h
            y[k] = w[1]
            vx[k] = v[0] - 0.5 * d.shearRate * h
        else:
            x[k], y[k], vx[k] = p[0], p[1] - yb, v[0]
        vy[k], r[k], m[k] = v[1], b.shape.radius, b.state.mass
    if d.setup == 'weakPeriodic':
        x = material_frame(x, y, 2 * r.mean(), d.xc)
    return x, y, r, vx, vy, m


def material_frame(x, y, dmean, xc):
    """x shifted at each height so that the material's centre line lies at xc [m]. The weak-periodic box's
    material is no parallelogram once a shear band forms: each height has moved by its own integrated
    displacement, and only this frame maps it back onto a rectangle of the period's width. The centre
    line runs, piecewise linear in height, through the median x of each band one mean diameter high with
    at least 3 disks (and flat beyond the first and last such band)."""
    bands = np.floor(y / dmean).astype(int)
    yc, xm = [], []
    for k in np.unique(bands):
        sel = bands == k
        if sel.sum() >= 3:
            yc.append(np.median(y[sel]))
            xm.append(np.median(x[sel]))
    if not yc:
        return x - (np.median(x) - xc)
    order = np.argsort(yc)
    return x - (np.interp(y, np.array(yc)[order], np.array(xm)[order]) - xc)

def band_solid_fraction(y, r, y0, y1, width, samples=200):
    """Solid fraction of the height band [y0, y1] of a layer of horizontal width `width` [m] (the period,
    the cell width or the wall gap): the covered length of each of `samples` horizontal lines, the sum
    of the chords of the disks (heights y, radii r) it crosses, over the width, averaged over the lines
    [-]. Exact for any shape the material takes within its width (a sheared cell, a shear band)."""
    lines = np.linspace(y0, y1, samples)[:, None]
    h2 = r[None, :] ** 2 - (lines - y[None, :]) ** 2
    return float(np.mean(np.sum(2 * np.sqrt(np.clip(h2, 0, None)), axis=1)) / width)

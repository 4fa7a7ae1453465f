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
put, and the layers are re-wrapped modulo 2 x width far outside the box instead. A layer with a gap that
the smallest free disk could pass is closed first: the free disks next to the gap join it (hold_layers). Only these kinematic
disks are ever re-wrapped; no free disk crosses from one side to the other. The top layer's vertical
motion is fixed or servo-controlled to a constant normal stress.

Library (run under YADE: scripts/yade-ext). The study driver is studies/run_shear_box.py. The packings come from
dem.packing (compaction in the periodic cell, a packing of one's own), the pure measurements from dem.measure.
Units SI: lengths [m], stresses [Pa], velocities [m/s], times [s]. Masses are YADE's (spheres, not
disks). Stresses are per unit area of the x-y plane divided by a thickness t = nominal mean diameter;
ratios and solid fractions do not depend on t.
"""
import math
import os
import time

import numpy as np
from yade import O, utils
from yade.wrapper import (ForceResetter, InsertionSortCollider, Bo1_Sphere_Aabb, Bo1_Wall_Aabb, InteractionLoop,
                          Ig2_Sphere_Sphere_ScGeom, Ig2_Wall_Sphere_ScGeom, Ip2_FrictMat_FrictMat_FrictPhys,
                          Law2_ScGeom_FrictPhys_CundallStrack, NewtonIntegrator, FrictMat, PyRunner,
                          TranslationEngine, BoundaryIdentifier, WeakPeriodicEngine)

from dem.measure import band_solid_fraction, material_frame  # noqa: F401  (the box's measurements)
from dem.packing import FREE_DOFS, run_to_stop, stop_after_this_step  # noqa: F401  (run control)
from dem import packing, recut, runners

DRIVEN_DOFS = 'xyzXYZ'  # driven disks: velocity imposed, no rotation (a rough, rigid boundary layer)
SETUPS = ('weakPeriodic', 'periodicCell', 'walls')
COUPLINGS = ('velocity', 'contact', 'contact+velocity')
# build()'s identification when the contour has deformed: 10 % of the boundary disks moved 0.3 radii against the
# next one along the contour (the driven layers' own translation does not count), every 1000 steps at the longest
MOVED = dict(iter_period=1000, move_trigger=0.3, move_reference='neighbours', move_fraction=0.1)
# groupMask bits: 1 free-driven, 4 free-wall and identified, 8 the top layer, 16 the bottom layer
# (BoundaryIdentifier tells the two driven layers apart by them)
FREE_MASK, WALL_MASK, IDENTIFY_MASK, TOP_BIT, BOTTOM_BIT = 5, 4, 4, 8, 16
TOP_MASK, BOTTOM_MASK = 1 | TOP_BIT, 1 | BOTTOM_BIT


class NotSettled(RuntimeError):
    """consolidate() could not bring the set-up to rest at its normal stress: it blew up, did not settle in its
    steps, or its weak-periodic coupling could not start (the first boundary identification failed, leaving no
    sides: WeakPeriodicEngine's refusal). A result of the set-up's parameters, not an accident (one-line message)."""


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


def hold_layers(top, bottom, free, period, depth, close=True, verbose=True):
    """In the periodic cell, after cut_layers (layer depth `depth` [m]): makes the top and the bottom driven layers
    impermeable to the free disks (dem.packing.hold_layer, the disks repeating with `period` [m] along x): where a gap in a layer lets the
    smallest free disk through, the free disks next to it join the layer, one line saying so (verbose). ValueError
    (one line, where and the layer depth that holds) when they cannot close it, or when close is False and a layer
    leaks. Returns (top, bottom, free) ids: the lists given, in their order, when both layers hold already."""
    ids = list(top) + list(bottom) + list(free)
    pos = np.array([tuple(O.cell.wrap(O.bodies[i].state.pos))[:2] for i in ids])
    x, y = pos[:, 0], pos[:, 1]
    r = np.array([O.bodies[i].shape.radius for i in ids])
    nt, nb = len(top), len(bottom)
    layers = {'top': list(range(nt)), 'bottom': list(range(nt, nt + nb))}
    rest = list(range(nt + nb, len(ids)))
    for side in ('top', 'bottom'):
        h = packing.hold_layer(x, y, r, layers[side], rest, period, side)
        between = 'disks %d and %d' % (ids[h['pair'][0]], ids[h['pair'][1]]) if h['pair'] else ''
        if not h['holds']:
            deeper = packing.holding_depth(x, y, r, period, side, depth, 0.0, O.cell.hSize[1, 1])
            raise ValueError(packing.leak_message('shear box', side, h, between, 'the free disks next to it do not close '
                                                  'it; ' + packing.deeper_hint(deeper)))
        if h['joined'] and not close:
            held = dict(h, opening=h['opening0'], x=h['x0'])
            pair = 'disks %d and %d' % (ids[h['pair0'][0]], ids[h['pair0'][1]]) if h['pair0'] else ''
            raise ValueError(packing.leak_message('shear box', side, held, pair,
                                                  'close_layers is off (free disks next to the gap would join the layer)'))
        if h['joined'] and verbose:
            print('shear box: the %s driven layer let free disks of up to %.3g m through at x = %.6g m (the smallest free '
                  'disk: %.3g m): %d free %s next to the gap joined it (%s %s), the widest now %.3g m'
                  % (side, h['opening0'], h['x0'], h['limit'] / packing.LAYER_HOLD_FRACTION, len(h['joined']),
                     'disk' if len(h['joined']) == 1 else 'disks', 'id' if len(h['joined']) == 1 else 'ids',
                     ', '.join('%d' % ids[k] for k in h['joined']), h['opening']), flush=True)
        layers[side] = h['layer']
        gone = set(h['joined'])
        rest = [k for k in rest if k not in gone]
    return [ids[k] for k in layers['top']], [ids[k] for k in layers['bottom']], [ids[k] for k in rest]


def to_box(ids):
    """Leave the periodic cell: wrap every disk into the cell and make the scene aperiodic."""
    for i in ids:
        b = O.bodies[i]
        b.state.pos = O.cell.wrap(b.state.pos)
    O.interactions.clear()
    O.periodic = False


class Drive:
    """State shared by the PyRunners of a set-up (one per scene, returned by build()).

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
        self.shearing = True  # False while consolidating: the layers move only vertically
        self.shifted = {}     # free disk id -> its total re-cut displacement along x [m]
        self.recuts = []      # one dict per re-cut (iter, strain, the disks moved)
        self.partner = {}     # driven-layer disk id -> the layer disk one period away

    ENGINES = {'topEngine': 'topLayer', 'weakEngine': 'weak'}  # the scene's engines it holds, by label

    def __getstate__(self):  # pickled with a checkpoint (dem.shear_run): the engines are the loaded scene's, see attach()
        return {k: v for k, v in self.__dict__.items() if k not in self.ENGINES}

    def attach(self):
        """After unpickling, with the saved scene loaded: the engines it drives, found by their labels."""
        labels = [e.label for e in O.engines]
        for attr, label in self.ENGINES.items():
            setattr(self, attr, engine(label) if label in labels else None)

    def recut(self):
        """A PyRunner's command, before ForceResetter (label 'recut'): when the left or right side has a disk
        more than recutOverhang [m] beyond the vertical lines xc +- period/2, re-cut the box (dem.recut)."""
        bi, wp = engine('boundary'), self.weakEngine
        P = wp.period
        if not P > 0 or not len(bi.left) or not len(bi.right):
            return
        lo = min(O.bodies[i].state.pos[0] for i in bi.left)
        hi = max(O.bodies[i].state.pos[0] for i in bi.right)
        if hi - self.xc <= 0.5 * P + self.recutOverhang and self.xc - lo <= 0.5 * P + self.recutOverhang:
            return
        x = np.array([O.bodies[i].state.pos[0] for i in self.free])
        s = recut.shifts(x, self.xc, P, self.recutOverhang)
        if not s.any():  # the side lines overhang, no disk does (cannot happen: sides are free disks)
            return
        done = recut.apply(self, wp, bi, s, collider=engine('collider'))
        done.update(iter=O.iter, strain=self.strain())
        self.recuts.append(done)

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
            out.append(dict(iter=e['iter'], strain=self.shearRate * O.dt * (e['iter'] - self.iter0), event='identification',
                            primaryStatus=e['primaryStatus'], status=e['status'], usedMethod=e['usedMethod'],
                            action=action, keptPrevious=e['keptPrevious'], nMoved=0, movedIds=''))
        for r in self.recuts:
            out.append(dict(iter=r['iter'], strain=r['strain'], event='recut', primaryStatus='', status='ok', usedMethod='',
                            action='recut: %d to the left; %d to the right; %d seam pairs to direct contacts; %d direct contacts to seam pairs'
                                   % (r['toLeft'], r['toRight'], r['seamToDirect'], r['directToSeam']),
                            keptPrevious=0, nMoved=len(r['moved']), movedIds=' '.join(map(str, r['moved']))))
        return sorted(out, key=lambda e: e['iter'])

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
            gain_rate = self.gain() * self.shearRate if self.shearing else self.consolidationRate
            rate = gain_rate * (sigma / self.normalStress - 1)
            rate = max(-0.5 * self.shearRate, min(0.5 * self.shearRate, rate))  # |dh/dt| <= shearRate * h / 2
            self.vy = rate * h
        vx = self.velocity if self.shearing else 0.0
        if self.setup == 'periodicCell':
            O.cell.velGrad = utils.Matrix3(0, self.shearRate if self.shearing else 0, 0, 0, self.vy / O.cell.hSize[1, 1], 0, 0, 0, 0)
            return
        top = self.topEngine
        top.translationAxis = utils.Vector3(vx, self.vy, 0) if vx or self.vy else utils.Vector3(1, 0, 0)  # normalised by the engine
        top.velocity = math.hypot(vx, self.vy)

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


def engine(label):
    """The engine of O.engines with this label."""
    for e in O.engines:
        if e.label == label:
            return e
    raise KeyError(label)


def _make_layer(ids, width, vx, mask, partner):
    """Driven layer from the disks `ids` (x in [0, width)) plus an image of each, shifted by +-width so
    that the layer covers [-width/2, 3 width/2), all with groupMask `mask`. Returns all ids; `partner`
    (a dict) gets each disk's image and each image's disk."""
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
        partner[i], partner[out[-1]] = out[-1], i
    return out


def build(setup, ids, comp, shear_rate, layer_depth=None, normal_stress=None, servo_gain=0.5, servo_period=0,
          tolerance=None, iter_period=100, method='mostRight', fallback='smallestDeviation', stiffness=0.05,
          position_stiffness=0.001, damping=0.0, vertical=False, coupling='velocity', recut_overhang=0.25, move_trigger=0.0,
          move_reference='absolute', move_fraction=0.0, close_layers=True):
    """Engines and driven layers of one set-up on the compacted packing `ids` (compact_periodic's result
    `comp`; the scene must still be periodic). shear_rate [1/s] > 0; layer_depth [m] (default 1.5 mean
    diameters) of the driven layers (boxes only); normal_stress [Pa] or None (vertical motion fixed);
    servo_gain [-]: fraction of the servo's stability bound (Drive.gain); the top moves at
    dh/dt = gain * shear_rate * h * (sigma/normal_stress - 1), capped at shear_rate * h / 2; servo_period
    [steps] between servo updates, 0: the longest (at most 20) that still allows a gain of about 2 (O.dt must
    be set); tolerance [m]: BoundaryIdentifier.neighbourTolerance (weakPeriodic);
    stiffness, position_stiffness, vertical, coupling: WeakPeriodicEngine's (with coupling 'contact' the period
    is the cell width and the position term is off); damping: NewtonIntegrator's;
    recut_overhang [periods] (weakPeriodic with contacts): the box is re-cut (dem.recut) when a side overhangs
    the vertical lines xc +- period/2 by more than this fraction of the period (checked every 1 % of shear
    strain), and its driven layers are re-wrapped around xc like the walls' box; None: never re-cut (the
    pure box, whose seam tilts with the layer); move_trigger [radii] (weakPeriodic): BoundaryIdentifier.moveTrigger,
    0: off; move_reference: BoundaryIdentifier.moveReference ('absolute' or 'neighbours'); move_fraction [-]:
    BoundaryIdentifier.moveFraction, the share of the contour's entries past move_trigger that triggers (0: any one);
    close_layers (boxes): where a gap in a driven layer would let the smallest free disk through, the free disks next
    to it join the layer (hold_layers, one line); False: ValueError instead. Returns the Drive (the scene's PyRunners
    call its methods through dem.runners)."""
    if setup not in SETUPS:
        raise ValueError('setup must be one of %s, got %r' % (', '.join(SETUPS), setup))
    if not shear_rate > 0:
        raise ValueError('shear_rate must be > 0, got %r' % shear_rate)
    if coupling not in COUPLINGS:
        raise ValueError('coupling must be one of %s, got %r' % (', '.join(COUPLINGS), coupling))
    if recut_overhang is not None and not (0 < recut_overhang <= 0.4):
        raise ValueError('recut_overhang is a fraction of the period in (0, 0.4] (the driven layers reach half a period '
                         'beyond the seam) or None, got %r' % recut_overhang)
    if recut_overhang is not None and (setup != 'weakPeriodic' or coupling == 'velocity'):
        recut_overhang = None  # only the contact coupling's box is one period of a periodic material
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
    newton = NewtonIntegrator(damping=damping, gravity=(0, 0, 0), label='newton')
    loop = InteractionLoop([Ig2_Sphere_Sphere_ScGeom(), Ig2_Wall_Sphere_ScGeom()], [Ip2_FrictMat_FrictMat_FrictPhys()],
                           [Law2_ScGeom_FrictPhys_CundallStrack()])

    def servo(drive):
        return PyRunner(command=runners.command(drive.step), iterPeriod=servo_period, initRun=True, label='servo')
    if setup == 'periodicCell':
        O.cell.trsf = utils.Matrix3.Identity
        O.cell.flipFlippable = True
        h0 = O.cell.hSize[1, 1]
        drive = Drive(free=list(ids), top=[], bottom=[], velocity=0.5 * shear_rate * h0, height0=h0, **common)
        O.cell.velGrad = utils.Matrix3(0, shear_rate, 0, 0, 0, 0, 0, 0, 0)
        O.engines = [ForceResetter(), InsertionSortCollider([Bo1_Sphere_Aabb()], allowBiggerThanPeriod=False),
                     loop, servo(drive), newton]
        drive.time0 = O.time
        return drive
    depth = layer_depth if layer_depth is not None else 3 * rmean
    top, bottom, free = cut_layers(ids, depth)
    if not top or not bottom:
        raise ValueError('layer depth %g m leaves the top or the bottom driven layer empty' % depth)
    top, bottom, free = hold_layers(top, bottom, free, width, depth, close=close_layers)
    to_box(ids)
    for i in free:
        O.bodies[i].groupMask = FREE_MASK
    yt = sum(O.bodies[i].state.pos[1] for i in top) / len(top)
    yb = sum(O.bodies[i].state.pos[1] for i in bottom) / len(bottom)
    velocity = 0.5 * shear_rate * (yt - yb)
    partner = {}
    top, bottom = _make_layer(top, width, velocity, TOP_MASK, partner), _make_layer(bottom, width, -velocity, BOTTOM_MASK, partner)
    drive = Drive(free=free, top=top, bottom=bottom, velocity=velocity, height0=yt - yb,
                  recutOverhang=None if recut_overhang is None else recut_overhang * width, **common)
    drive.partner = partner
    engines = [ForceResetter(), InsertionSortCollider([Bo1_Sphere_Aabb(), Bo1_Wall_Aabb()], label='collider'), loop]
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
                                bottomMask=BOTTOM_BIT, moveTrigger=move_trigger, moveReference=move_reference,
                                moveFraction=move_fraction,
                                label='boundary')
        contact = coupling != 'velocity'
        # vertical belongs to the velocity penalty: without one (coupling 'contact') the engine refuses it
        wp = WeakPeriodicEngine(identifier=bi, coupling=coupling, stiffness=stiffness,
                                vertical=bool(vertical) and coupling != 'contact',
                                positionStiffness=0.0 if contact else position_stiffness,
                                period=width if contact else float('nan'), label='weak')
        engines += [bi, wp]
    layers = [TranslationEngine(ids=top, velocity=velocity, translationAxis=(1, 0, 0), label='topLayer'),
              TranslationEngine(ids=bottom, velocity=velocity, translationAxis=(-1, 0, 0), label='bottomLayer')]
    if setup == 'walls' or drive.recutOverhang is not None:
        layers.append(PyRunner(command=runners.command(drive.wrap), iterPeriod=50, label='wrap'))
    first = []
    if drive.recutOverhang is not None:  # between steps: moved disks and handed-over contacts enter the next step whole
        first = [PyRunner(command=runners.command(drive.recut), iterPeriod=max(1, int(0.01 / (shear_rate * O.dt))), label='recut')]
    O.engines = first + engines + [servo(drive)] + layers + [newton]
    drive.topEngine = layers[0]
    drive.weakEngine = wp if setup == 'weakPeriodic' else None
    drive.time0, drive.iter0 = O.time, O.iter
    return drive


def free_state(d):
    """Free disks of the set-up `d` (build()'s Drive) as numpy arrays in the layer's frame: x (periodic cell: sheared back by the cell's skew;
    weak-periodic box: in the material's frame, see material_frame),
    y from the bottom layer's line, radius, vx relative to the mean field's centre (box: absolute, since
    the layers move at +-V; cell: minus shearRate*height/2) and vy, mass. Lengths [m], velocities [m/s]."""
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


def free_kinetic_energy(d):
    """Kinetic energy of the free disks of `d` [J] (translation, box frame; in the cell, of the velocity YADE holds)."""
    return sum(0.5 * O.bodies[i].state.mass * O.bodies[i].state.vel.squaredNorm() for i in d.free)


def solid_fraction(d):
    """Solid fraction of the central half of the height of `d`, over the layer's current width [-] (as series.csv)."""
    x, y, r, vx, vy, m = free_state(d)
    yb, yt = d.layer_lines()
    h = yt - yb
    return band_solid_fraction(y, r, h / 4, 3 * h / 4, d.current_width())


PHI_JAMMED = 0.84      # [-] the solid fraction at which a loose packing of disks jams (2D random close packing)
OUTLOOK_AFTER = 0.25   # consolidate stops early (its outlook beyond its step budget) only past this share of the budget
OUTLOOK_LINES = 3      # ... and at this many progress lines in a row
OUTLOOK_BACK = 3       # consolidation_outlook's progress: from the point this many progress lines back


def consolidation_outlook(history, tolerance, settle_steps=0):
    """The steps a consolidation still needs to reach its target, estimated from its progress (pure): `history` is
    its progress points [(steps, normal stress / target, ln height, solid fraction)], the last one now; the
    progress is taken from the previous point and from the one OUTLOOK_BACK back (or the first), the estimate the
    smaller of the two (the stress rises faster as the packing closes up). While the stress comes closer to the target
    (and is at least 5 % of it), its error's decrease extrapolated linearly down to `tolerance` [-]; otherwise
    (below the target: the packing still closing up) the height's decrease per step extrapolated to the strain left
    to PHI_JAMMED, ln(PHI_JAMMED / solid fraction). Plus `settle_steps` (the checks in a row still needed). 0 within
    tolerance (then settle_steps), inf without progress (the error growing or the height not decreasing above the
    target, or the packing at PHI_JAMMED with its stress short of it), nan with fewer than two points."""
    if len(history) < 2:
        return float('nan')
    n1, q1, l1, f1 = history[-1]
    e1 = abs(1 - q1)
    if e1 < tolerance:
        return float(settle_steps)
    need = float('inf')
    for back in sorted({1, min(OUTLOOK_BACK, len(history) - 1)}):  # the more hopeful of the two
        n0, q0, l0, _ = history[-1 - back]
        e0, dn = abs(1 - q0), n1 - n0
        if e1 < e0 and q1 >= 0.05:
            need = min(need, (e1 - tolerance) * dn / (e0 - e1))
        elif q1 < 1 and l1 < l0 and f1 < PHI_JAMMED:
            need = min(need, math.log(PHI_JAMMED / f1) * dn / (l0 - l1))
    return need + settle_steps


def duration(seconds):
    """'45 s', '12 min', '3.4 h' [s]."""
    return '%.0f s' % seconds if seconds < 120 else '%.0f min' % (seconds / 60) if seconds < 7200 else '%.1f h' % (seconds / 3600)


def consolidate(d, pressure, rate, tolerance=0.02, energy_ratio=1e-6, damping=0.3, max_strain=2.0, checks=5, chunk=200,
                verbose=True):
    """Brings the built set-up `d` (build()'s Drive) to the normal stress `pressure` [Pa] with no shear: the
    layers move only vertically, the top servoed (Drive.step) with the rate scale `rate` [1/s] (the servo's
    speed is capped at rate * height / 2; its gain is slow against the packing's elastic waves, see below),
    NewtonIntegrator's damping set to `damping` meanwhile. Settled when,
    at `checks` checks in a row `chunk` steps apart, the normal stress is within `tolerance` of `pressure` and
    the free disks' kinetic energy is below `energy_ratio` * pressure * area * thickness (area: width x height).
    Then the shear starts from here: Drive.time0, iter0 and height0 are reset. NotSettled (a RuntimeError), saying so, if the
    kinetic energy stays above pressure * area * thickness for `checks` checks in a row (the set-up is blowing
    up), or if settling is not reached within max_strain / (r * dt) steps, r the smaller of `rate` and the servo's rate constant
    (the servo could change the height by about max_strain / 2), or earlier, past OUTLOOK_AFTER of those steps, when
    at OUTLOOK_LINES progress lines in a row its progress says it will not get there within them
    (consolidation_outlook: the steps it still needs, at least the steps left, or no progress); NotSettled too when the
    weak box's first identification fails and leaves no sides, so that WeakPeriodicEngine refuses to start (its
    message). A progress line every 50 chunks (verbose) gives the normal stress and the time left, estimated from the
    progress (consolidation_outlook) and the wall time per step so far.
    Returns dict(steps, normalStress, kineticEnergyRatio, solidFraction, height)."""
    if not (pressure > 0 and rate > 0 and 0 < tolerance < 1 and energy_ratio > 0):
        raise ValueError('consolidate: pressure, rate, energy_ratio > 0 and 0 < tolerance < 1 needed')
    newton = engine('newton')
    saved = dict(normalStress=d.normalStress, shearRate=d.shearRate, damping=newton.damping)
    bottom = None if d.setup == 'periodicCell' else engine('bottomLayer')
    if bottom is not None:
        saved['bottomVelocity'] = bottom.velocity
        bottom.velocity = 0.0
    # The servo's response must be slow against the time an elastic wave takes through the packing (measured:
    # the shear's servo, g = 2.25 at I = 1e-2, N = 400, bangs between its caps with a period of about 1000
    # steps in a packing at rest). Its rate constant g' (E/p) is kept at a quarter of 1/tau, tau = 2 h/c the
    # round trip at the disks' bar wave speed c = sqrt(E/rho) (the packing's waves are slower still).
    young, dens = O.bodies[d.free[0]].material.young, O.bodies[d.free[0]].material.density
    yb, yt = d.layer_lines()
    d.consolidationRate = 0.25 * pressure * math.sqrt(young / dens) / (2 * young * (yt - yb))
    d.normalStress, d.shearRate, d.shearing, newton.damping = pressure, rate, False, damping
    max_steps = int(math.ceil(max_strain / (min(rate, d.consolidationRate) * O.dt)))
    start, ok, sigma, ratio = O.iter, 0, float('nan'), float('nan')
    wp = getattr(d, 'weakEngine', None)

    def sides_found():
        bi = engine('boundary')
        bi.identify()
        bi.iterLast = O.iter  # its period restarts here: the coupling's first step sees these sides
        return len(bi.left) >= 2 and len(bi.right) >= 2
    try:
        d.step()
        placeholder = False
        if wp is not None:
            # the sides are the contour's runs between its contacts with the two driven layers: one step first,
            # so that the collider has made those contacts. A packing at rest that touches no driven layer has no
            # sides yet: until it has, the disks within two largest diameters of its left-most and right-most
            # centres are coupled instead (without lateral coupling it spreads under the layers while compressed)
            wp.dead = True
            run_to_stop(1)
            wp.dead = False
            # (an identification that failed is not that case: the coupling then refuses to start, naming it)
            if not sides_found() and engine('boundary').status == 'ok':
                x = np.array([O.bodies[i].state.pos[0] for i in d.free])
                dmax = 2 * max(O.bodies[i].shape.radius for i in d.free)
                wp.identifier, wp.layerMask, placeholder = None, IDENTIFY_MASK, True
                wp.leftIds = [i for i, xi in zip(d.free, x) if xi < x.min() + 2 * dmax]
                wp.rightIds = [i for i, xi in zip(d.free, x) if xi > x.max() - 2 * dmax]
        chunks, hot, late, history, t0 = 0, 0, 0, [], time.time()
        while O.iter - start < max_steps:
            try:
                run_to_stop(chunk)
            except RuntimeError as e:
                if wp is not None and not placeholder and chunks == 0 and engine('boundary').status != 'ok':
                    # the coupling refused to start: the first identification failed and left no sides (its message)
                    raise NotSettled(str(e).strip().splitlines()[-1]) from None
                raise
            chunks += 1
            if placeholder and sides_found():
                wp.identifier, wp.layerMask, placeholder = engine('boundary'), 0, False
            yb, yt = d.layer_lines()
            sigma = d.normal_stress()
            ratio = free_kinetic_energy(d) / (pressure * d.current_width() * (yt - yb) * d.thickness)
            ok = ok + 1 if abs(sigma / pressure - 1) < tolerance and ratio < energy_ratio else 0
            hot = hot + 1 if ratio > 1 else 0
            if hot >= checks:  # a packing at rest never holds more kinetic energy than that elastic scale
                raise NotSettled('consolidation is unstable: after %d steps the free disks\' kinetic energy has stayed above '
                                 'p x area x thickness for %d steps (%.2g of it); the set-up is blowing up (a coupling '
                                 'stiffness past its stability bound?)' % (O.iter - start, checks * chunk, ratio))
            if chunks == 1 or chunks % 50 == 0:  # the outlook's points: its first, and one per progress line
                history.append((O.iter - start, sigma / pressure, math.log(yt - yb), solid_fraction(d)))
            if chunks % 50 == 0:  # a progress line (the steps counted from `start` include the first one above)
                done = O.iter - start
                need = consolidation_outlook(history, tolerance, (checks - ok) * chunk)
                left = max_steps - done
                late = late + 1 if done >= OUTLOOK_AFTER * max_steps and need >= left else 0
                if verbose:
                    per_step = (time.time() - t0) / done
                    eta = ('time left unknown (at most %s: its step budget)' % duration(left * per_step) if not need < left
                           else 'about %s left' % duration(need * per_step))
                    print('consolidation: %d steps, normal stress %.4g Pa (target %.4g), kinetic/elastic scale %.2g, %s'
                          % (done, sigma, pressure, ratio, eta), flush=True)
                if late >= OUTLOOK_LINES:
                    raise NotSettled('consolidation cannot reach %.4g Pa within its step budget: after %d of its %d steps the '
                                     'normal stress is %.4g Pa, and at its progress over the last %d steps it %s; the '
                                     'servo\'s rate scales with pressure / young (%.2g here)'
                                     % (pressure, done, max_steps, sigma, done - history[max(0, len(history) - 1 - OUTLOOK_BACK)][0],
                                        'gets no closer' if need == float('inf') else 'needs about %.3g more steps' % need,
                                        pressure / young))
            if ok >= checks:
                break
    finally:
        d.normalStress, d.shearRate, d.shearing, newton.damping = saved['normalStress'], saved['shearRate'], True, saved['damping']
        if placeholder:
            wp.identifier, wp.layerMask = engine('boundary'), 0
            ok = 0  # the sides were never found: not consolidated
        if bottom is not None:
            bottom.velocity = saved['bottomVelocity']
        d.vy = 0.0
        d.step()
    if ok < checks:
        raise NotSettled('consolidation did not settle at %.4g Pa within %d steps: normal stress %.4g Pa, kinetic energy %.2g '
                         'of p x area x thickness (needed: within %g %% and below %g); the packing may be too loose or '
                         'in pieces' % (pressure, max_steps, sigma, ratio, 100 * tolerance, energy_ratio))
    yb, yt = d.layer_lines()
    d.height0 = yt - yb
    d.time0, d.iter0 = O.time, O.iter
    return dict(steps=O.iter - start, normalStress=sigma, kineticEnergyRatio=ratio, solidFraction=solid_fraction(d), height=yt - yb)

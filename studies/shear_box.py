"""Shear box of the paper's section 4 (Fig. 6): a dense 2D layer whose boundary layer is found by
BoundaryIdentifier; the top segment is driven at +V, the bottom at -V (horizontal velocity imposed,
vertical position fixed), and the left and right segments are coupled by WeakPeriodicEngine.

Library (run under YADE: scripts/yade-ext). The study driver is studies/run_shear_box.py.
Units SI: lengths [m], stresses [Pa], velocities [m/s]. Masses are YADE's (spheres, not disks).
Stresses are per unit area of the x-y plane divided by a thickness t = mean diameter (stated in the
CSV header); ratios and solid fractions do not depend on t.
"""
import math
import sys

from yade import O, utils, pack
from yade.wrapper import (ForceResetter, InsertionSortCollider, Bo1_Sphere_Aabb, InteractionLoop,
                          Ig2_Sphere_Sphere_ScGeom, Ip2_FrictMat_FrictMat_FrictPhys,
                          Law2_ScGeom_FrictPhys_CundallStrack, NewtonIntegrator, FrictMat, PyRunner,
                          BoundaryIdentifier, WeakPeriodicEngine)

FREE_DOFS = 'zXY'     # 2D: no z translation, no rotation about x or y
DRIVEN_DOFS = 'xyzXYZ'  # driven disks: velocity imposed, no rotation (a rough, rigid boundary layer)


def compact_periodic(n=400, radius=1e-3, rel_fuzz=0.3, seed=1, young=1e8, friction=0.5,
                     compaction_friction=0.0, pressure=1e5, rate=0.5, verbose=True):
    """Isotropic compaction of n disks in YADE's periodic cell to a mean in-plane pressure [Pa].

    radius [m] mean, radii uniform in radius*(1 +- rel_fuzz); rate: compaction strain rate relative to
    sqrt(pressure/density)/radius [-]. Friction is `compaction_friction` during compaction (denser packing)
    and `friction` afterwards. Stresses use the thickness t = 2*radius (the nominal mean diameter).
    Returns dict(ids, pressure, solidFraction, width, height, iters). O.periodic stays True.
    """
    for name, value in (('n', n), ('radius', radius), ('young', young), ('pressure', pressure)):
        if not (value > 0):
            raise ValueError('%s must be > 0, got %r' % (name, value))
    O.reset()
    mat = O.materials.append(FrictMat(young=young, poisson=0.3, density=2600.0,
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
    strain_rate = rate * math.sqrt(pressure / 2600.0) / radius * 1e-2

    def mean_pressure():
        s = utils.getStress()
        return -0.5 * (s[0, 0] + s[1, 1]) * zsize / thickness

    iters = 0
    while True:  # compress until the target, then hold the cell and let it settle
        p = mean_pressure()
        if p >= pressure:
            break
        O.cell.velGrad = utils.Matrix3(-strain_rate, 0, 0, 0, -strain_rate, 0, 0, 0, 0)
        O.run(200, True)
        iters += 200
        if verbose and iters % 4000 == 0:
            print('compaction: %d steps, p = %.3g Pa (target %.3g)' % (iters, p, pressure), flush=True)
        if iters > 400000:
            raise RuntimeError('compaction did not reach %g Pa in 400000 steps (p = %g)' % (pressure, p))
    # servo the cell to the target pressure while it relaxes (proportional control of the strain rate)
    for k in range(200):
        p = mean_pressure()
        if k >= 10 and abs(p / pressure - 1) < 0.02:
            break
        g = -strain_rate * (1 - p / pressure)
        O.cell.velGrad = utils.Matrix3(g, 0, 0, 0, g, 0, 0, 0, 0)
        O.run(200, True)
        iters += 200
    O.cell.velGrad = utils.Matrix3.Zero
    for i in O.materials:
        i.frictionAngle = math.atan(friction)
    for it in O.interactions:
        it.phys.tangensOfFrictionAngle = friction
    w, h = O.cell.hSize[0, 0], O.cell.hSize[1, 1]
    solid = sum(math.pi * O.bodies[i].shape.radius ** 2 for i in ids) / (w * h)
    return dict(ids=ids, pressure=mean_pressure(), solidFraction=solid, width=w, height=h, iters=iters, thickness=thickness)


def to_box(ids):
    """Leave the periodic cell: wrap every disk into the cell and make the scene aperiodic."""
    for i in ids:
        b = O.bodies[i]
        b.state.pos = O.cell.wrap(b.state.pos)
    O.interactions.clear()
    O.periodic = False


def build_weak_periodic_box(ids, velocity, tolerance, iter_period=100, method='mostRight',
                            fallback='smallestDeviation', stiffness=0.05, position_stiffness=0.0, damping=0.0):
    """Engines of the weak-periodic shear box on the disks `ids` (already placed, O.periodic False).

    velocity [m/s]: the top segment moves at +velocity, the bottom at -velocity (x); their y is fixed.
    tolerance [m]: BoundaryIdentifier.neighbourTolerance. The driven set follows re-identification
    every iter_period steps (see drive_segments). position_stiffness: WeakPeriodicEngine.positionStiffness (0: the paper's
    velocity-only coupling). Returns (identifier, weak_periodic_engine, driver) engines (labelled
    'boundary', 'weak', 'driver')."""
    if not velocity > 0:
        raise ValueError('velocity must be > 0, got %r' % velocity)
    bi = BoundaryIdentifier(method=method, fallback=fallback, neighbourTolerance=tolerance,
                            iterPeriod=iter_period, initRun=True, label='boundary')
    wp = WeakPeriodicEngine(stiffness=stiffness, positionStiffness=position_stiffness, label='weak')
    driver = PyRunner(command='shear_box.drive_segments()', iterPeriod=iter_period, initRun=True, label='driver')
    global _drive_state
    _drive_state = dict(velocity=velocity, driven=set(), top=set(), bottom=set(), lastIdentify=-1)
    import __main__  # PyRunner commands run in __main__'s namespace (yade's script or pytest)
    __main__.shear_box = sys.modules[__name__]
    O.engines = [
        ForceResetter(),
        InsertionSortCollider([Bo1_Sphere_Aabb()]),
        InteractionLoop([Ig2_Sphere_Sphere_ScGeom()], [Ip2_FrictMat_FrictMat_FrictPhys()],
                        [Law2_ScGeom_FrictPhys_CundallStrack()]),
        bi, driver, wp,
        NewtonIntegrator(damping=damping, gravity=(0, 0, 0), label='newton'),
    ]
    return bi, wp, driver


_drive_state = None


def side_runs(contour, top, bottom):
    """Split a counter-clockwise contour by the driven sets: the disks met going from a top-driven run to
    a bottom-driven run are the left side, from bottom to top the right side (unique ids, contour order).
    Runs between two top (or two bottom) runs, such as a bump on the top surface, belong to neither.
    Works for the parallelogram a simple-shear box becomes, where corner-based segments do not."""
    marks = ['T' if i in top else 'B' if i in bottom else '.' for i in contour]
    n = len(contour)
    if 'T' not in marks or 'B' not in marks:
        return [], []
    first = next(k for k in range(n) if marks[k] != '.')
    left, right, run, prev = [], [], [], marks[first]
    for step in range(1, n + 1):
        k = (first + step) % n
        if marks[k] == '.':
            run.append(contour[k])
            continue
        if prev == 'T' and marks[k] == 'B':
            left += run
        elif prev == 'B' and marks[k] == 'T':
            right += run
        run, prev = [], marks[k]
    unique = lambda ids: list(dict.fromkeys(ids))
    return unique(left), unique(right)


def drive_segments():
    """Called by the 'driver' PyRunner after each identification. At the first identification the top and
    bottom segments become the driven layers (velocity imposed, +V and -V); they move rigidly and stay the
    driven set. The weakly periodic left and right sides follow every re-identification: the contour runs
    between the driven layers (side_runs), given to the WeakPeriodicEngine as leftIds and rightIds."""
    labels = [e.label for e in O.engines]
    bi, wp = O.engines[labels.index('boundary')], O.engines[labels.index('weak')]
    st = _drive_state
    if bi.nIdentify == st['lastIdentify']:
        return
    st['lastIdentify'] = bi.nIdentify
    if not st['driven']:
        v = st['velocity']
        st['top'], st['bottom'] = set(bi.top), set(bi.bottom)
        for ids, vx in ((bi.top, v), (bi.bottom, -v)):
            for i in ids:
                b = O.bodies[i]
                b.state.blockedDOFs = DRIVEN_DOFS
                b.state.vel = (vx, 0, 0)
                b.state.angVel = (0, 0, 0)
        st['driven'] = st['top'] | st['bottom']
    if bi.status != 'ok' and not bi.keptPrevious:
        return  # keep the sides of the last good identification
    left, right = side_runs(list(bi.boundary), st['top'], st['bottom'])
    if len(left) >= 2 and len(right) >= 2:
        wp.identifier = None
        wp.leftIds, wp.rightIds = left, right

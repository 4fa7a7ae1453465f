"""WeakPeriodicEngine with coupling='contact': pairs across the seam against YADE's own contacts."""
import math
import numpy as np

import pytest
from yade import O, utils

from dem import packing, shear_box
from dem.scenes import seam_columns
from yade.wrapper import (ForceResetter, InsertionSortCollider, Bo1_Sphere_Aabb, InteractionLoop, Ig2_Sphere_Sphere_ScGeom,
                          Ip2_FrictMat_FrictMat_FrictPhys, Law2_ScGeom_FrictPhys_CundallStrack, NewtonIntegrator,
                          FrictMat, WeakPeriodicEngine)

PERIOD = 0.05  # [m]


def _loop(extra=()):
    O.engines = [ForceResetter(), InsertionSortCollider([Bo1_Sphere_Aabb()]),
                 InteractionLoop([Ig2_Sphere_Sphere_ScGeom()], [Ip2_FrictMat_FrictMat_FrictPhys()],
                                 [Law2_ScGeom_FrictPhys_CundallStrack()])] + list(extra) + \
                [NewtonIntegrator(damping=0.0, gravity=(0, 0, 0))]


def _pair(shift, mats):
    """Two disks on a colliding course (sliding and spinning): the second is placed `shift` [m] to the
    right of where it touches the first directly."""
    a = utils.sphere((0.0, 0.0, 0), 1e-3, material=mats[0])
    b = utils.sphere((1.9e-3 + shift, 4e-4, 0), 1.3e-3, material=mats[1])
    for body, v, w in ((a, (0.2, 0.05, 0), 30.0), (b, (-0.15, -0.1, 0), -50.0)):
        body.state.blockedDOFs = 'zXY'
        body.state.vel = v
        body.state.angVel = (0, 0, w)
    return O.bodies.append(a), O.bodies.append(b)


def _materials():
    return [O.materials.append(FrictMat(young=1e8, poisson=0.3, density=2600, frictionAngle=math.atan(0.5))),
            O.materials.append(FrictMat(young=3e8, poisson=0.2, density=2600, frictionAngle=math.atan(0.3)))]


def _trajectory(steps, across):
    O.reset()
    mats = _materials()
    ia, ib = _pair(PERIOD if across else 0.0, mats)
    # a side needs two disks (the mismatch is measured by height): one more far away on each
    fa, fb = (O.bodies.append(utils.sphere((x, 0.1, 0), 1e-3, material=mats[0], fixed=True)) for x in (0.0, PERIOD + 0.01))
    wp = WeakPeriodicEngine(coupling='contact', leftIds=[ia, fa], rightIds=[ib, fb], period=PERIOD, layerDepth=0)
    _loop([wp] if across else [])
    O.dt = 2e-7
    out = []
    for _ in range(steps):
        O.step()
        out.append([O.bodies[i].state.pos[k] - (PERIOD if across and i == ib and k == 0 else 0) for i in (ia, ib) for k in (0, 1)]
                   + [O.bodies[i].state.vel[k] for i in (ia, ib) for k in (0, 1)] + [O.bodies[i].state.angVel[2] for i in (ia, ib)])
    return out, wp


def test_a_pair_across_the_seam_moves_exactly_as_the_same_pair_in_direct_contact():
    # approach, load, slide at the Coulomb limit, unload, part: YADE's own contact against the seam contact
    direct, _ = _trajectory(1500, across=False)
    seam, wp = _trajectory(1500, across=True)
    assert wp.nLostContacts == 0
    touched = False
    for k, (d, s) in enumerate(zip(direct, seam)):
        for a, b in zip(d, s):
            assert b == pytest.approx(a, rel=1e-9, abs=1e-12), 'step %d' % k
        touched = touched or abs(d[4] - 0.2) > 1e-3
    assert touched  # the pair did collide
    assert len(O.interactions) == 0 or all(not i.isReal for i in O.interactions)  # no YADE contact across


def test_seam_forces_sum_to_zero_and_leave_the_layers_momentum_unchanged():
    left, right = seam_columns(8, PERIOD, _materials())  # each column overlaps the other's images across the seam
    ids = left + right
    wp = WeakPeriodicEngine(coupling='contact', leftIds=left, rightIds=right, period=PERIOD, layerDepth=0)
    O.engines = [ForceResetter(), wp, NewtonIntegrator(damping=0.0, gravity=(0, 0, 0))]
    O.dt = 1e-7
    O.step()
    assert wp.nSeamContacts >= 8
    f = [O.forces.f(i) for i in ids]
    scale = sum(v.norm() for v in f)
    assert scale > 0
    assert sum(v[0] for v in f) == pytest.approx(0, abs=1e-12 * scale)
    assert sum(v[1] for v in f) == pytest.approx(0, abs=1e-12 * scale)
    assert wp.seamForce[0] == pytest.approx(sum(O.forces.f(i)[0] for i in left), rel=1e-12)
    assert wp.seamForce[0] < 0  # the left column is pushed away from the right column's images
    assert len(wp.seamContacts()) == wp.nSeamContacts
    assert wp.work == 0 and wp.K == 0  # no velocity penalty with 'contact' alone


def test_contact_coupling_options_are_checked():
    with pytest.raises(ValueError, match='coupling'):
        WeakPeriodicEngine(coupling='springs')
    with pytest.raises(ValueError, match='period'):
        WeakPeriodicEngine(coupling='contact', period=-1.0)
    with pytest.raises(ValueError, match='layerDepth'):
        WeakPeriodicEngine(coupling='contact', layerDepth=-1.0)


def test_period_is_computed_so_that_the_images_just_touch():
    mats = _materials()
    left = [O.bodies.append(utils.sphere((0, 2e-3 * k, 0), 1e-3, material=mats[0])) for k in range(5)]
    right = [O.bodies.append(utils.sphere((0.03, 2e-3 * k + 1e-3, 0), 1e-3, material=mats[0])) for k in range(5)]
    wp = WeakPeriodicEngine(coupling='contact', leftIds=left, rightIds=right, layerDepth=0)
    O.engines = [ForceResetter(), wp, NewtonIntegrator(damping=0.0, gravity=(0, 0, 0))]
    O.dt = 1e-7
    O.step()
    # neighbours 1 mm apart in height with radii 1 mm: the images touch at dx = sqrt(2^2 - 1) mm
    assert wp.period == pytest.approx(0.03 + math.sqrt(3) * 1e-3, rel=1e-12)
    assert wp.seamEnergy < 1e-18


@pytest.mark.parametrize('overhang', [None, 0.25])
def test_the_layers_are_deep_enough_that_no_disk_slips_through(overhang):
    """In a sheared box with the contact coupling, every free disk that overlaps an image of another
    (shifted by the period) is in a seam contact: no pair across the seam is missed, in the pure box whose
    corners turn acute and in the re-cut one."""
    import numpy as np
    from dem import shear_box
    from dem import packing
    comp = packing.compact_periodic(150, seed=4, verbose=False)
    O.dt = 0.5 * utils.PWaveTimeStep()
    d = shear_box.build('weakPeriodic', comp['ids'], comp, 200.0, normal_stress=1e5, coupling='contact', recut_overhang=overhang)
    wp = shear_box.engine('weak')
    free = list(d.free)
    checked = 0
    for _ in range(12):
        O.run(250, True)  # strain 0.05 each, past re-identifications
        pos = np.array([[O.bodies[i].state.pos[0], O.bodies[i].state.pos[1]] for i in free])
        r = np.array([O.bodies[i].shape.radius for i in free])
        dx = pos[:, None, 0] - (pos[None, :, 0] - wp.period)
        dy = pos[:, None, 1] - pos[None, :, 1]
        # positions are read after NewtonIntegrator moved them: a pair that began to overlap in this last
        # move gets its contact at the next step, so only overlaps deeper than one step's approach count
        speed = np.array([O.bodies[i].state.vel.norm() for i in free])
        overlap = np.hypot(dx, dy) < r[:, None] + r[None, :] - (speed[:, None] + speed[None, :]) * O.dt
        pairs = {(free[a], free[b]) for a, b in zip(*np.nonzero(overlap))}
        coupled = {(c[0], c[1]) for c in wp.seamContacts()}
        assert pairs <= coupled, sorted(pairs - coupled)
        checked += len(pairs)
    assert wp.nLostContacts == 0 and checked > 30
    assert overhang is None or d.recuts  # the re-cut box was re-cut on the way
    assert d.strain() > 0.5


def _box_run(skin, layer_depth, strain=0.8, diagnostic_period=None):
    comp = packing.compact_periodic(150, seed=6, verbose=False)
    O.dt = 0.5 * utils.PWaveTimeStep()
    rate = 1e-2 / (2e-3 * math.sqrt(2600 / 1e5))
    d = shear_box.build('weakPeriodic', comp['ids'], comp, rate, normal_stress=1e5, coupling='contact')
    wp = shear_box.engine('weak')
    if skin is not None:
        wp.skin = skin
    if layer_depth is not None:
        wp.layerDepth = layer_depth
    if diagnostic_period is not None:
        wp.diagnosticPeriod = diagnostic_period
    steps = int(strain / (rate * O.dt))
    packing.run_to_stop(steps)
    pos = np.array([tuple(O.bodies[i].state.pos) + tuple(O.bodies[i].state.vel) for i in d.free])
    return pos, wp.nSeamSearches, steps, len(wp.leftLayer) + len(wp.rightLayer), len(d.recuts)


def test_the_seam_neighbour_list_and_the_seam_layers_change_nothing():
    """The default seam search (layers along the seam only, candidate list with a skin) gives bit for bit
    the run of a search every step over layers that hold every free disk, through re-identifications and a re-cut."""
    ref, searches_ref, steps, disks_ref, _ = _box_run(0.0, 1.0)
    got, searches, _, disks, recuts = _box_run(None, None)
    assert searches_ref >= steps  # the reference searched every step
    assert searches < 0.2 * steps  # the list was reused for most steps
    assert disks < 0.6 * disks_ref  # the default layers are a band along the seam
    assert recuts >= 1
    assert np.array_equal(ref, got)


def test_measuring_the_mismatch_every_few_steps_changes_nothing_but_when_it_is_measured():
    """With contacts only, the velocity mismatch and the width are measured every diagnosticPeriod steps:
    the run is bit for bit the one that measures every step, and a measurement at a given step gives the same value."""
    ref, *_ = _box_run(None, None, strain=0.3, diagnostic_period=1)
    wp = shear_box.engine('weak')
    assert wp.diagnosticIter == O.iter - 1
    O.step()
    measured_every_step = (wp.mismatch, wp.width, wp.nLeft, wp.nRight)
    got, *_ = _box_run(None, None, strain=0.3)
    wp = shear_box.engine('weak')
    assert wp.diagnosticPeriod == 10 and 0 <= O.iter - 1 - wp.diagnosticIter < 10
    assert np.array_equal(ref, got)
    wp.diagnosticPeriod = 1
    O.step()
    assert wp.diagnosticIter == O.iter - 1
    assert (wp.mismatch, wp.width, wp.nLeft, wp.nRight) == measured_every_step
    assert wp.mismatch > 0
    with pytest.raises(ValueError, match='diagnosticPeriod'):
        wp.diagnosticPeriod = 0
    assert wp.diagnosticPeriod == 1


def test_measure_gives_the_mismatch_of_the_current_state_between_the_measured_steps():
    """WeakPeriodicEngine.measure() between the steps that measure: the value the engine itself gives when it
    measures the same state (velocities changed by hand, no step in between); no force or other state changes."""
    _box_run(None, None, strain=0.1)
    wp = shear_box.engine('weak')
    sides = list(wp.identifier.left) + list(wp.identifier.right)
    for i in sides:
        O.bodies[i].state.vel = O.bodies[i].state.vel + utils.Vector3(0.3 * (1 if i in wp.identifier.right else -1), 0, 0)
    before = [tuple(O.bodies[i].state.vel) for i in sides]
    wp.measure()
    assert wp.diagnosticIter == O.iter and wp.mismatch > 0.25
    assert [tuple(O.bodies[i].state.vel) for i in sides] == before
    measured = (wp.mismatch, wp.width, wp.work)
    wp.diagnosticPeriod = 1  # the engine's own measurement at the next step sees the same velocities
    from yade.wrapper import NewtonIntegrator as N
    newton = [e for e in O.engines if isinstance(e, N)][0]
    newton.dead = True  # freeze the state: the engine measures what measure() saw
    O.step()
    newton.dead = False
    assert wp.mismatch == pytest.approx(measured[0], rel=1e-12) and wp.width == pytest.approx(measured[1], rel=1e-12)


def test_a_layer_disk_whose_state_is_replaced_is_followed_and_a_deleted_one_is_refused():
    """The seam reads the layer disks' states through pointers cached when the layers are built: a state
    replaced by an equal one mid-run gives the same trajectory bit for bit, and a deleted disk is an error."""
    from yade.wrapper import State
    ref, _ = _trajectory(1500, across=True)
    O.reset()
    mats = _materials()
    ia, ib = _pair(PERIOD, mats)
    fa, fb = (O.bodies.append(utils.sphere((x, 0.1, 0), 1e-3, material=mats[0], fixed=True)) for x in (0.0, PERIOD + 0.01))
    wp = WeakPeriodicEngine(coupling='contact', leftIds=[ia, fa], rightIds=[ib, fb], period=PERIOD, layerDepth=0)
    _loop([wp])
    O.dt = 2e-7
    got, touching, swapped = [], 0, None
    for k in range(1500):
        if swapped is None and wp.nSeamContacts == 1:  # in contact: a new State object with the same values
            old = O.bodies[ib].state
            new = State()
            for name in ('pos', 'ori', 'vel', 'angVel', 'angMom', 'mass', 'inertia', 'refPos', 'refOri', 'blockedDOFs', 'isDamped'):
                setattr(new, name, getattr(old, name))
            O.bodies[ib].state = new
            swapped = k
        O.step()
        touching += wp.nSeamContacts if swapped is not None else 0
        got.append([O.bodies[i].state.pos[k2] - (PERIOD if i == ib and k2 == 0 else 0) for i in (ia, ib) for k2 in (0, 1)]
                   + [O.bodies[i].state.vel[k2] for i in (ia, ib) for k2 in (0, 1)] + [O.bodies[i].state.angVel[2] for i in (ia, ib)])
    assert swapped is not None and touching > 10  # the pair touched across the seam for a while after the swap
    assert got == ref
    O.bodies.erase(ib)
    with pytest.raises(Exception, match='deleted|not a body'):
        O.step()

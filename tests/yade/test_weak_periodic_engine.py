import math

import pytest
from yade import O, utils
from yade.wrapper import (BoundaryIdentifier, ForceResetter, NewtonIntegrator, WeakPeriodicEngine)

from helpers import lattice
from dem.scenes import two_columns


def contact_free_loop(engine):
    O.engines = [ForceResetter(), engine, NewtonIntegrator(damping=0.0, gravity=(0, 0, 0))]
    O.dt = 1e-4


def test_two_columns_converge_and_W_never_increases():
    left, right = two_columns(12, seed=4)
    wp = WeakPeriodicEngine(leftIds=left, rightIds=right, stiffness=0.05, label='weak')
    contact_free_loop(wp)
    p0 = sum(O.bodies[i].state.mass * O.bodies[i].state.vel[0] for i in left + right)
    O.step()
    w_prev, mismatch0 = wp.work, wp.mismatch
    assert w_prev > 0 and mismatch0 > 1.0
    for _ in range(1500):
        O.step()
        assert wp.work <= w_prev * (1 + 1e-12)
        w_prev = wp.work
    assert wp.mismatch < 1e-2 * mismatch0
    assert wp.nLeft == 12 and wp.nRight == 12 and wp.nUnstableSteps == 0
    # internal forces only: total horizontal momentum is conserved, and no vertical force
    p = sum(O.bodies[i].state.mass * O.bodies[i].state.vel[0] for i in left + right)
    assert p == pytest.approx(p0, abs=1e-12 * sum(O.bodies[i].state.mass for i in left + right))
    assert all(O.bodies[i].state.vel[1] == 0 for i in left + right)


def test_forces_sum_to_zero_and_match_K():
    left, right = two_columns(6)
    wp = WeakPeriodicEngine(leftIds=left, rightIds=right, stiffness=0.1)
    contact_free_loop(wp)
    O.step()
    fx = [O.forces.f(i)[0] for i in left + right]
    assert abs(sum(fx)) < 1e-12 * sum(abs(f) for f in fx)
    m = O.bodies[left[0]].state.mass
    assert wp.K == pytest.approx(0.1 * m / O.dt, rel=1e-14)
    # mirror columns at equal heights: each left disk sees v~ = -1 and is seen by one right disk:
    # F_left = -K (1 - (-1)) - K (1 - (-1)) = -4 K
    assert fx[0] == pytest.approx(-4 * wp.K, rel=1e-12)
    assert wp.mismatch == pytest.approx(2.0, rel=1e-12)
    assert 0 < wp.dissipatedPower < 2 * wp.work


def test_vertical_option_couples_the_vertical_component():
    left, right = two_columns(5, left_vel=0.0, right_vel=0.0)
    for i in left:
        O.bodies[i].state.vel = (0, 1.0, 0)
    wp = WeakPeriodicEngine(leftIds=left, rightIds=right, stiffness=0.05, vertical=False)
    contact_free_loop(wp)
    O.step()
    assert wp.work == 0 and all(O.forces.f(i).norm() == 0 for i in left + right)
    wp.vertical = True
    O.step()
    assert wp.work > 0 and O.forces.f(left[0])[1] < 0 < O.forces.f(right[0])[1]


def test_energy_is_tracked():
    left, right = two_columns(8, seed=2)
    wp = WeakPeriodicEngine(leftIds=left, rightIds=right, stiffness=0.05)
    contact_free_loop(wp)
    O.trackEnergy = True
    ke0 = utils.kineticEnergy()
    O.run(400, True)
    assert 'weakPeriodic' in O.energy.keys()
    dissipated = O.energy['weakPeriodic']
    assert dissipated == pytest.approx(wp.dissipatedEnergy, rel=1e-12)
    # no other force: the kinetic energy lost is exactly what the coupling dissipated
    assert dissipated == pytest.approx(ke0 - utils.kineticEnergy(), rel=1e-9)


def test_forces_follow_reidentification():
    ids = lattice(4, 4)
    bi = BoundaryIdentifier(neighbourTolerance=0.1, iterPeriod=5, initRun=True, label='boundary')
    wp = WeakPeriodicEngine(identifier=bi, stiffness=0.05, label='weak')
    O.engines = [ForceResetter(), bi, wp, NewtonIntegrator(damping=0.0, gravity=(0, 0, 0))]
    O.dt = 1e-4
    for i in ids[:: 4]:
        O.bodies[i].state.vel = (0.1, 0, 0)  # left column moves, right column does not: mismatch
    O.step()
    assert wp.nLeft == len(bi.left) == 2 and wp.nRight == len(bi.right) == 2
    assert O.forces.f(bi.left[0])[0] < 0
    # a disk attached to the right side joins the right segment at the next identification
    extra = O.bodies.append(utils.sphere((8.0, 2.0, 0), 1.0))
    O.bodies[extra].state.blockedDOFs = 'zXY'
    O.run(6, True)
    assert extra in bi.right and wp.nRight == len(bi.right) == 3
    assert O.forces.f(extra)[0] != 0


def test_save_load_round_trip_keeps_the_identifier_link(tmp_path):
    lattice(4, 4)
    bi = BoundaryIdentifier(neighbourTolerance=0.1, iterPeriod=5, initRun=True, label='boundary')
    wp = WeakPeriodicEngine(identifier=bi, stiffness=0.07, vertical=True, label='weak')
    O.engines = [ForceResetter(), bi, wp, NewtonIntegrator(damping=0.0)]
    O.dt = 1e-4
    O.run(3, True)
    path = str(tmp_path / 'wp.yade')
    O.save(path)
    O.reset()
    O.load(path)
    engines = [e for e in O.engines if isinstance(e, (BoundaryIdentifier, WeakPeriodicEngine))]
    bi2, wp2 = engines
    assert wp2.identifier is not None and wp2.stiffness == 0.07 and wp2.vertical
    # the link points at the identifier in O.engines, not a copy
    bi2.neighbourTolerance = 0.123
    assert wp2.identifier.neighbourTolerance == 0.123
    O.step()
    assert wp2.nLeft == len(bi2.left)


@pytest.mark.parametrize('attr,value', [('stiffness', -0.1), ('stiffness', float('inf')), ('stiffness', 0.3),
                                        ('maxStiffness', 0.0)])
def test_bad_attribute_values_raise_and_the_previous_value_stays(attr, value):
    wp = WeakPeriodicEngine()
    before = getattr(wp, attr)
    with pytest.raises(ValueError, match=attr):
        setattr(wp, attr, value)
    assert getattr(wp, attr) == before


def test_messages_print_small_numbers_as_they_are():
    wp = WeakPeriodicEngine()
    with pytest.raises(ValueError, match=r'got -1e-07$'):
        wp.period = -1e-7


def test_attributes_given_together_are_checked_together():
    # stiffness 0.3 alone exceeds maxStiffness 0.25; with maxStiffness 0.5 it is fine, in either order
    assert WeakPeriodicEngine(stiffness=0.3, maxStiffness=0.5).stiffness == 0.3
    assert WeakPeriodicEngine(maxStiffness=0.5, stiffness=0.3).stiffness == 0.3
    with pytest.raises(ValueError, match='exceeds maxStiffness'):
        WeakPeriodicEngine(stiffness=0.3)
    wp = WeakPeriodicEngine(coupling='contact')
    with pytest.raises(ValueError, match='vertical'):
        wp.vertical = True
    assert not wp.vertical


def test_bad_sides_raise_and_scene_stays_usable():
    left, right = two_columns(3)
    wall = O.bodies.append(utils.wall(-10, axis=1))
    cases = [
        (dict(leftIds=left[:1], rightIds=right), 'left side has 1 particle'),
        (dict(leftIds=left, rightIds=[]), 'right side has 0 particle'),
        (dict(leftIds=left, rightIds=right + [9999]), 'id 9999 is not a body'),
        (dict(leftIds=left + [wall], rightIds=right), 'is not a sphere'),
    ]
    for kw, message in cases:
        wp = WeakPeriodicEngine(stiffness=0.05, **kw)
        contact_free_loop(wp)
        with pytest.raises(Exception, match=message):
            O.step()
    O.bodies.erase(right[0])
    wp = WeakPeriodicEngine(leftIds=left, rightIds=right, stiffness=0.05)
    contact_free_loop(wp)
    with pytest.raises(Exception, match='deleted'):
        O.step()
    wp.rightIds = right[1:]
    O.step()  # usable again
    assert wp.nRight == 2


def test_identifier_without_segments_is_a_clear_error():
    lattice(3, 3)
    bi = BoundaryIdentifier(neighbourTolerance=0.1)
    wp = WeakPeriodicEngine(identifier=bi)
    contact_free_loop(wp)
    with pytest.raises(Exception, match="status 'notRun'"):
        O.step()

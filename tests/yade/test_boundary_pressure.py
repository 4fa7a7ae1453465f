"""BoundaryPressure and the contour geometry of BoundaryIdentifier; the guards against silent mistakes."""
import os
import random
import re
import subprocess

import numpy as np
import pytest
from yade import O, utils
from yade.wrapper import (BoundaryIdentifier, BoundaryPressure, FrictMat, ForceResetter, InsertionSortCollider,
                          Bo1_Sphere_Aabb, InteractionLoop, Ig2_Sphere_Sphere_ScGeom, Ip2_FrictMat_FrictMat_FrictPhys,
                          Law2_ScGeom_FrictPhys_CundallStrack, Material, NewtonIntegrator, WeakPeriodicEngine)

from conftest import ROOT
from dem.docnumbers import boundary_pressure as bp_numbers
from helpers import lattice

P, T = 1e5, 2e-3  # pressure [Pa], thickness [m]


def loose_packing(n=12, seed=1):
    """n*n disks of radius 0.8-1 mm on a staggered lattice, barely apart: a free packing to compress."""
    rng = random.Random(seed)
    mat = O.materials.append(FrictMat(young=1e8, poisson=0.3, density=2600, frictionAngle=0.3))
    ids = []
    for j in range(n):
        for i in range(n):
            b = utils.sphere((2e-3 * i + 1e-3 * (j % 2), 1.8e-3 * j, 0), 1e-3 * rng.uniform(0.8, 1.0), material=mat)
            b.state.blockedDOFs = 'zXY'
            ids.append(O.bodies.append(b))
    return ids


def engines(*middle, damping=0.5):
    return [ForceResetter(), InsertionSortCollider([Bo1_Sphere_Aabb()]),
            InteractionLoop([Ig2_Sphere_Sphere_ScGeom()], [Ip2_FrictMat_FrictMat_FrictPhys()],
                            [Law2_ScGeom_FrictPhys_CundallStrack()])] + list(middle) + [NewtonIntegrator(damping=damping)]


def love_weber(area, thickness):
    """In-plane Love-Weber stress of the contacts over area*thickness [Pa], compression positive."""
    s = np.zeros((2, 2))
    for i in O.interactions:
        if not i.isReal:
            continue
        f = i.phys.normalForce + i.phys.shearForce
        branch = O.bodies[i.id2].state.pos - O.bodies[i.id1].state.pos
        s += np.outer([f[0], f[1]], [branch[0], branch[1]])
    return s / (area * thickness)


# ---------------------------------------------------------------- the engine
def test_pressure_on_the_whole_contour_gives_an_isotropic_internal_stress_equal_to_p():
    loose_packing()
    bi = BoundaryIdentifier(relativeTolerance=0.5, iterPeriod=50, initRun=True)
    bp = BoundaryPressure(identifier=bi, pressure=P, thickness=T)
    O.engines = engines(bi, bp)
    O.dt = 0.5 * utils.PWaveTimeStep()
    O.run(6000, True)
    bi.identify()
    assert bi.status == 'ok'
    s = love_weber(bi.area, T)
    # static equilibrium: sum of contact f (x) l equals sum of x (x) F on the contour = p t area I
    assert s[0, 0] == pytest.approx(P, rel=0.01) and s[1, 1] == pytest.approx(P, rel=0.01)
    assert abs(s[0, 1]) < 0.01 * P and abs(s[1, 0]) < 0.01 * P
    # a closed contour: the loads have no resultant, to rounding
    assert bp.totalForce.norm() < 1e-12 * P * T * bi.perimeter
    assert bp.nLoaded == len(bi.boundary)
    assert bp.loadedLength == pytest.approx(sum(bi.weights), rel=1e-3)


def test_loads_equal_p_t_weight_normal_at_an_identification():
    ids = lattice(6, 5)
    bi = BoundaryIdentifier(neighbourTolerance=0.1)
    bi.identify()
    bp = BoundaryPressure(identifier=bi, pressure=3.0, thickness=0.5, unitsChecked=False)  # toy numbers
    O.engines = [ForceResetter(), bp]
    O.dt = 1e-3
    O.step()
    want = {}
    for k, i in enumerate(bi.boundary):
        want[i] = want.get(i, np.zeros(2)) - 3.0 * 0.5 * bi.weights[k] * np.array([bi.normals[k][0], bi.normals[k][1]])
    for i in ids:
        f = O.forces.f(i)
        assert np.allclose([f[0], f[1]], want.get(i, np.zeros(2)), atol=1e-14)


def test_only_the_chosen_segments_are_loaded():
    ids = lattice(6, 5)
    bi = BoundaryIdentifier(neighbourTolerance=0.1)
    bi.identify()
    bp = BoundaryPressure(identifier=bi, pressure=1.0, thickness=1.0, segments=['left', 'right'], unitsChecked=False)
    O.engines = [ForceResetter(), bp]
    O.dt = 1e-3
    O.step()
    sides = set(bi.left) | set(bi.right)
    for i in ids:
        loaded = O.forces.f(i).norm() > 0
        assert loaded == (i in sides), i
    # left and right of a rectangle: loads point inwards, along x
    assert all(O.forces.f(i)[0] > 0 for i in bi.left) and all(O.forces.f(i)[0] < 0 for i in bi.right)
    assert bp.nLoaded == len(bi.left) + len(bi.right)


def test_loads_with_a_resultant_are_counted_and_warned_once():
    lattice(6, 5)  # centres span 10 x 8 m: left + right and top + bottom cancel by symmetry, the top alone does not
    bi = BoundaryIdentifier(neighbourTolerance=0.1, iterPeriod=10, initRun=True)
    toy = dict(identifier=bi, pressure=3.0, thickness=0.5, unitsChecked=False)  # toy numbers on YADE's default material
    whole = BoundaryPressure(**toy)
    sides = BoundaryPressure(segments=['left', 'right'], **toy)
    top = BoundaryPressure(segments=['top'], **toy)
    O.engines = [ForceResetter(), bi, whole, sides, top]
    O.dt = 1e-3
    O.run(35, True)
    assert bi.nIdentify == 4
    assert whole.nUnbalancedIdentifications == sides.nUnbalancedIdentifications == 0
    assert whole.lastWarning == sides.lastWarning == ''
    # the top row carries 10 m of contour (corners included, their x loads cancel): p t 10 m downwards
    assert tuple(top.totalForce) == pytest.approx((0, -15.0, 0), abs=1e-12)
    assert top.nUnbalancedIdentifications == 4  # every identification counted
    w = top.lastWarning
    assert "segments ['top']" in w and '-15) N' in w and '|F| = 15 N' in w and "segments=['all']" in w and 'driven or fixed' in w
    assert 'at iteration 0,' in w  # written (and logged) once: at the first identification, not the last
    # a change of segments is checked at the next step, without waiting for an identification
    top.segments = ['all']
    O.step()
    assert top.nUnbalancedIdentifications == 4
    top.segments = ['bottom']
    O.step()
    assert top.nUnbalancedIdentifications == 5 and 'at iteration 0,' in top.lastWarning


def test_nothing_loaded_for_a_whole_identifier_period_is_counted():
    bi = BoundaryIdentifier(neighbourTolerance=0.1, iterPeriod=50)
    bi.identify()  # on an empty scene: status 'ok', no boundary
    assert bi.status == 'ok' and bi.boundary == []
    lattice(4, 4)  # the bodies come after the identification
    bp = BoundaryPressure(identifier=bi, pressure=1.0, thickness=1.0, unitsChecked=False)
    O.engines = [ForceResetter(), bi, bp]
    O.dt = 1e-3
    O.run(20, True)
    late = BoundaryPressure(identifier=bi, pressure=1.0, thickness=1.0, unitsChecked=False)  # sees only the last 30 steps of the period
    O.engines = O.engines + [late]
    O.run(29, True)
    assert bp.nEmptyPeriods == 0 and bp.nUnloadedSteps == 49 and bp.lastWarning == ''
    O.step()  # the 50th step with nothing loaded: a whole period
    assert bp.nEmptyPeriods == 1
    w = bp.lastWarning
    assert 'nothing was loaded for 50 steps' in w and 'iterPeriod 50' in w and 'identify again' in w
    O.run(100, True)  # the identifier ran at iteration 50 and found the bodies
    assert bi.nIdentify == 3 and bp.nLoaded == len(bi.boundary) > 0
    assert bp.nEmptyPeriods == 1 and bp.lastWarning == w
    assert late.nUnloadedSteps == 30 and late.nEmptyPeriods == 0 and late.nLoaded > 0


def test_nothing_loaded_between_two_identifications_is_counted():
    # an identifier called by hand, without a period: the time between two identifications is the period
    bi = BoundaryIdentifier(neighbourTolerance=0.1)
    bi.identify()
    lattice(4, 4)
    bp = BoundaryPressure(identifier=bi, pressure=1.0, thickness=1.0, unitsChecked=False)
    O.engines = [ForceResetter(), bp]
    O.dt = 1e-3
    O.run(20, True)
    assert bp.nEmptyPeriods == 0 and bp.nUnloadedSteps == 20
    bi.identify()
    O.step()
    assert bp.nEmptyPeriods == 1 and bp.nLoaded > 0
    assert 'nothing was loaded for 20 steps (since the previous identification)' in bp.lastWarning
    # a contour whose bodies are all gone loads nothing either, though the identifier holds a boundary
    bi.iterPeriod = 5  # taken as the period, even with the identifier outside O.engines
    for i in set(bi.boundary):
        O.bodies.erase(i)
    O.run(5, True)
    assert bp.nLoaded == 0 and bp.nEmptyPeriods == 2 and bp.nUnloadedSteps == 20
    assert 'since the previous identification' in bp.lastWarning  # the warning is the first one, logged once


@pytest.mark.parametrize('attr,value,message', [
    ('thickness', 0.0, 'thickness'), ('pressure', float('nan'), 'pressure'),
    ('segments', ['side'], "unknown segment 'side'"), ('segments', ['all', 'left'], 'cannot be combined'),
    ('segments', [], 'empty')])
def test_bad_settings_are_refused_by_name(attr, value, message):
    bp = BoundaryPressure(pressure=1.0, thickness=1.0)
    with pytest.raises(ValueError, match=message):
        setattr(bp, attr, value)


def test_missing_or_unrun_identifier_and_wrong_engine_order_raise():
    lattice(4, 4)
    bp = BoundaryPressure(pressure=1.0, thickness=1.0, unitsChecked=False)
    O.engines = [ForceResetter(), bp]
    O.dt = 1e-3
    with pytest.raises(Exception, match='identifier: not set'):
        O.step()
    bp.identifier = BoundaryIdentifier(neighbourTolerance=0.1)
    with pytest.raises(Exception, match="status 'notRun'"):
        O.step()
    bp.identifier.identify()
    O.engines = [ForceResetter(), NewtonIntegrator(), bp]
    with pytest.raises(Exception, match='after NewtonIntegrator'):
        O.step()


# ---------------------------------------------------------------- contour geometry of the identifier
def resultant(bi):
    """|sum of weight * normal| over the contour [m]."""
    return float(np.linalg.norm(sum(w * np.array([v[0], v[1]]) for w, v in zip(bi.weights, bi.normals))))


def test_geometry_of_a_rectangular_lattice():
    lattice(5, 4)  # centres span 8 x 6 m
    bi = BoundaryIdentifier(neighbourTolerance=0.1)
    bi.identify()
    n = len(bi.boundary)
    assert len(bi.normals) == len(bi.weights) == len(bi.segmentOf) == n
    assert bi.area == pytest.approx(48.0) and bi.perimeter == pytest.approx(28.0)
    assert all(abs(v.norm() - 1) < 1e-12 for v in bi.normals)
    assert resultant(bi) < 1e-12
    # an entry in the middle of the bottom row carries one spacing and points down
    k = bi.boundary.index(2)
    assert bi.weights[k] == pytest.approx(2.0) and tuple(bi.normals[k]) == pytest.approx((0, -1, 0))
    # per-entry segments agree with the id lists, and the ranges hold them
    names = ['left', 'bottom', 'right', 'top']
    for k, code in enumerate(bi.segmentOf):
        assert bi.boundary[k] in getattr(bi, names[code])
    for s in range(4):
        a, b = bi.segmentStart[s], bi.segmentEnd[s]
        span = [(a + j) % n for j in range((b - a) % n + 1)]
        assert {bi.boundary[k] for k in span if bi.segmentOf[k] == s} == set(getattr(bi, names[s]))


def test_geometry_of_a_dangling_chain():
    ids = lattice(3, 3)
    tip = O.bodies.append(utils.sphere((8.0, 4.0, 0), 1.0))   # a chain of two disks off the right column
    mid = O.bodies.append(utils.sphere((6.0, 4.0, 0), 1.0))
    bi = BoundaryIdentifier(neighbourTolerance=0.1)
    bi.identify()
    assert bi.status == 'ok' and bi.boundary.count(mid) == 2 and bi.boundary.count(tip) == 1
    k = bi.boundary.index(tip)
    assert bi.weights[k] == 0 and tuple(bi.normals[k]) == pytest.approx((1, 0, 0))
    assert bi.area == pytest.approx(16.0)  # the chain encloses nothing
    assert bi.perimeter == pytest.approx(16.0 + 2 * 4.0)
    assert resultant(bi) < 1e-12
    del ids


# ---------------------------------------------------------------- pitfalls a user meets: each refused or named
def mm_disks(n=400, young=1e8):
    """n disks of radius 0.9-1 mm [m] on a square lattice, of a material of `young` [Pa]."""
    rng = random.Random(3)
    mat = O.materials.append(FrictMat(young=young, poisson=0.3, density=2600, frictionAngle=0.3))
    for k in range(n):
        O.bodies.append(utils.sphere((2.1e-3 * (k % 20), 2.1e-3 * (k // 20), 0), 1e-3 * rng.uniform(0.9, 1.0),
                                     material=mat))


def test_tolerance_in_radii_given_as_metres_is_refused():
    mm_disks()
    bi = BoundaryIdentifier(neighbourTolerance=0.3)  # meant: 0.3 radii
    with pytest.raises(ValueError, match='relativeTolerance'):
        bi.identify()
    bi.neighbourTolerance = 0
    bi.relativeTolerance = 0.3
    bi.identify()
    mean_r = np.mean([b.shape.radius for b in O.bodies])
    assert bi.status == 'ok' and bi.tolerance == pytest.approx(0.3 * mean_r, rel=1e-12)
    same = BoundaryIdentifier(neighbourTolerance=bi.tolerance)
    same.identify()
    assert same.boundary == bi.boundary
    with pytest.raises(ValueError, match='not both'):
        bi.neighbourTolerance = 1e-4


def test_thickness_in_millimetres_is_refused():
    mm_disks()
    mean_r = np.mean([b.shape.radius for b in O.bodies])
    bi = BoundaryIdentifier(relativeTolerance=0.5, iterPeriod=100, initRun=True)
    # before the identifier has run the mean radius is unknown: the engine refuses at its first step
    bp = BoundaryPressure(identifier=bi, pressure=P, thickness=2)  # meant: 2 mm
    O.engines = engines(bi, bp)
    O.dt = 1e-7
    with pytest.raises(ValueError, match=r"thickness: 2 m is 2\d{3}(\.\d+)? mean radii .*mean radius %s m.*"
                                         r"thickness is in metres; the mean diameter is a common choice" % ('%g' % mean_r)):
        O.step()
    assert bi.meanRadius == pytest.approx(mean_r, rel=1e-12)
    assert max(b.state.vel.norm() for b in O.bodies) == 0  # refused before any load reached the integrator
    # once the identifier has run, the constructor and the setter refuse it too
    with pytest.raises(ValueError, match='thickness is in metres'):
        BoundaryPressure(identifier=bi, pressure=P, thickness=2)
    bp.thickness = 9.9 * mean_r  # just under the bound: accepted
    with pytest.raises(ValueError, match='mean radii'):
        bp.thickness = 10.1 * mean_r
    assert bp.thickness == 9.9 * mean_r  # the refused value was put back
    bp.thickness = 2 * mean_r
    O.step()
    assert bp.nLoaded == len(bi.boundary) > 0


def test_pressure_in_kilopascals_given_as_pascals_is_refused_with_its_override():
    mm_disks(young=1e8)  # 100 kPa is 1e-3 of young: pressure=100 (kPa meant) is 1e-6
    bi = BoundaryIdentifier(relativeTolerance=0.5, iterPeriod=100, initRun=True)
    thickness = 2 * float(np.mean([b.shape.radius for b in O.bodies]))  # the mean diameter
    # before the identifier has run the contour is unknown: the engine refuses at its first step, before any load
    bp = BoundaryPressure(identifier=bi, pressure=100, thickness=thickness)
    O.engines = engines(bi, bp)
    O.dt = 1e-7
    with pytest.raises(ValueError, match=r'pressure.*unitsChecked=False'):
        O.step()
    assert max(b.state.vel.norm() for b in O.bodies) == 0
    # once the identifier has run, the constructor refuses it too
    with pytest.raises(ValueError, match=r'pressure.*unitsChecked=False'):
        BoundaryPressure(identifier=bi, pressure=100, thickness=thickness)
    # the override takes it as given, and the engine loads it
    meant = BoundaryPressure(identifier=bi, pressure=100, thickness=thickness, unitsChecked=False)
    assert meant.pressure == 100 and not meant.unitsChecked
    O.engines = engines(bi, meant)
    O.step()
    assert meant.nLoaded == len(bi.boundary) > 0
    # 100 kPa, and 0 (no load), are taken
    assert BoundaryPressure(identifier=bi, pressure=1e5, thickness=thickness).pressure == 1e5
    assert BoundaryPressure(identifier=bi, pressure=0, thickness=thickness).pressure == 0
    bp.pressure = 1e5
    O.engines = engines(bi, bp)
    O.step()
    assert bp.nLoaded == len(bi.boundary)


def test_a_refused_pressure_or_override_keeps_the_old_value():
    mm_disks(young=1e8)
    bi = BoundaryIdentifier(relativeTolerance=0.5)
    bi.identify()
    bp = BoundaryPressure(identifier=bi, pressure=1e5, thickness=2 * bi.meanRadius)
    for bad in (100.0, -100.0, 1e7):  # kPa as Pa, its tension, and MPa as Pa (ratio 1e-1)
        with pytest.raises(ValueError, match='pressure'):
            bp.pressure = bad
        assert bp.pressure == 1e5
    with pytest.raises(ValueError, match='pressure'):
        bp.thickness = 1e-3 * bi.meanRadius  # the ratio holds the thickness too: put back with it
    assert bp.thickness == 2 * bi.meanRadius
    bp.unitsChecked = False
    bp.pressure = 100.0
    with pytest.raises(ValueError, match='unitsChecked'):
        bp.unitsChecked = True  # turning the check on checks the pressure held
    assert bp.unitsChecked is False and bp.pressure == 100.0


def test_the_pressure_is_checked_against_the_loaded_spheres_smallest_and_largest_young():
    mm_disks(young=1e8)
    bi = BoundaryIdentifier(relativeTolerance=0.5)
    bi.identify()
    soft = O.materials.append(FrictMat(young=1e6, poisson=0.3, density=2600, frictionAngle=0.3))
    for i in bi.top:
        O.bodies[i].material = O.materials[soft]  # 1e5 Pa is 0.1 of young there
    t = 2 * bi.meanRadius
    sides = BoundaryPressure(identifier=bi, pressure=1e5, thickness=t, segments=['left', 'right'])  # not on the top
    with pytest.raises(ValueError, match='pressure'):
        sides.segments = ['all']
    assert list(sides.segments) == ['left', 'right']
    with pytest.raises(ValueError, match='pressure'):
        BoundaryPressure(identifier=bi, pressure=1e5, thickness=t)
    # a material without young is not checked: the loaded disks left with one decide
    for i in bi.top:
        O.bodies[i].material = Material(density=2600)
    assert BoundaryPressure(identifier=bi, pressure=1e5, thickness=t).pressure == 1e5


def test_a_saved_scene_keeps_the_override_and_loads_with_the_check_on():
    mm_disks(young=1e8)
    bi = BoundaryIdentifier(relativeTolerance=0.5, iterPeriod=100, initRun=True)
    O.engines = engines(bi, BoundaryPressure(identifier=bi, pressure=100, thickness=2e-3, unitsChecked=False, label='bp'),
                        BoundaryPressure(identifier=bi, pressure=1e5, thickness=2e-3, label='checked'))
    O.dt = 1e-7
    O.step()
    O.saveTmp('units')
    O.loadTmp('units')
    bp, checked = O.engines[4], O.engines[5]
    assert (bp.pressure, bp.unitsChecked) == (100, False) and (checked.pressure, checked.unitsChecked) == (1e5, True)
    O.step()
    assert bp.nLoaded == checked.nLoaded > 0


def test_pair_cap_stops_a_huge_graph():
    mm_disks()
    bi = BoundaryIdentifier(neighbourTolerance=5e-3, maxPairsPerSphere=2)  # 5 radii: allowed, but many pairs
    with pytest.raises(ValueError, match='maxPairsPerSphere'):
        bi.identify()


@pytest.mark.parametrize('settings,message', [
    (dict(), 'no period'), (dict(iterPeriod=-5), 'must be >= 0'), (dict(virtPeriod=-1.0), 'must be >= 0')])
def test_identifier_without_a_usable_period_raises(settings, message):
    lattice(3, 3)
    O.engines = [ForceResetter(), BoundaryIdentifier(neighbourTolerance=0.1, **settings)]
    O.dt = 1e-3
    with pytest.raises(Exception, match=message):
        O.step()


def test_identifier_with_init_run_only_runs_once():
    lattice(3, 3)
    bi = BoundaryIdentifier(neighbourTolerance=0.1, initRun=True)
    O.engines = [ForceResetter(), bi]
    O.dt = 1e-3
    O.run(3, True)
    assert bi.nIdentify == 1 and bi.status == 'ok'


def test_bad_particle_is_named_by_body_id():
    O.bodies.append(utils.wall(0, axis=1))  # id 0 is not a sphere: index and id differ
    ids = lattice(3, 3)
    O.bodies[ids[4]].state.pos = (float('nan'), 0, 0)
    with pytest.raises(ValueError, match='body %d has a non-finite' % ids[4]):
        BoundaryIdentifier(neighbourTolerance=0.1).identify()


def wp_columns():
    left = [O.bodies.append(utils.sphere((0, 2.0 * j, 0), 1.0)) for j in range(4)]
    right = [O.bodies.append(utils.sphere((10, 2.0 * j, 0), 1.0)) for j in range(4)]
    for i in left + right:
        O.bodies[i].state.blockedDOFs = 'zXY'
    return left, right


def test_weak_periodic_after_newton_or_with_one_body_on_both_sides_raises():
    left, right = wp_columns()
    O.dt = 1e-4
    O.engines = [ForceResetter(), NewtonIntegrator(), WeakPeriodicEngine(leftIds=left, rightIds=right)]
    with pytest.raises(Exception, match='after NewtonIntegrator'):
        O.step()
    O.engines = [ForceResetter(), WeakPeriodicEngine(leftIds=left, rightIds=right + [left[1]]), NewtonIntegrator()]
    with pytest.raises(Exception, match='body %d is in both' % left[1]):
        O.step()


def test_vertical_mismatch_counts_the_vertical_velocity():
    left, right = wp_columns()
    for i in left:
        O.bodies[i].state.vel = (0, 0.3, 0)
    wp = WeakPeriodicEngine(leftIds=left, rightIds=right, vertical=True)
    O.dt = 1e-4
    O.engines = [ForceResetter(), wp, NewtonIntegrator(damping=0)]
    O.step()
    assert wp.mismatch == pytest.approx(0.3, rel=1e-3)  # all of it in v_y
    assert wp.work > 0
    with pytest.raises(ValueError, match='vertical'):
        WeakPeriodicEngine(coupling='contact', vertical=True)


# ---------------------------------------------------------------- the docs' example
DOC = os.path.join(ROOT, 'docs', 'boundary-pressure.md')


def _block(text, marker):
    return text.split('<!-- %s -->' % marker)[1].split('<!-- /%s -->' % marker)[0]


def test_docs_example_runs_as_printed(tmp_path):
    code = open(DOC).read().split('<!-- example-pressure -->\n```python\n')[1].split('```')[0]
    script = tmp_path / 'example.py'
    script.write_text(code)
    r = subprocess.run([os.path.join(ROOT, 'scripts', 'yade-ext'), '-n', '-x', str(script)], capture_output=True,
                       text=True, timeout=300, cwd=str(tmp_path), stdin=subprocess.DEVNULL)
    assert r.returncode == 0 and 'Traceback' not in r.stdout + r.stderr, r.stdout + r.stderr
    line = [l for l in r.stdout.splitlines() if l.startswith('contour ')][0]
    assert 'stress xx 1e+05 Pa, yy 1e+05 Pa' in line, line



# ---------------------------------------------------------------- what the page's measurements show (the numbers
# themselves are spans of docs/boundary-pressure.md, written by dem.docnumbers.boundary_pressure)
def test_claim_pressure_engine_is_under_its_5pc_target_of_a_plain_step():
    rows = bp_numbers.cost()
    assert set(rows) == {'ForceResetter', 'InsertionSortCollider', 'InteractionLoop', 'BoundaryIdentifier',
                         'BoundaryPressure', 'NewtonIntegrator'}
    steps = rows['BoundaryPressure'][1]
    assert rows['NewtonIntegrator'][1] == steps and rows['BoundaryIdentifier'][1] == steps // int(bp_numbers.cost_header('iterPeriod'))
    share = float(rows['BoundaryPressure'][3])
    target = bp_numbers.cost_header('target')
    assert target == 5 and share < target
    # the benchmark's own verdict line says the same
    verdict = re.search(r'N = (\d+): ([\d.]+) %, (\w+)', open(os.path.join(ROOT, bp_numbers.COST)).read())
    assert verdict.groups() == (bp_numbers.cost_header('N'), rows['BoundaryPressure'][3], 'met')


def test_claim_a_resumed_run_matches_for_its_first_steps_then_diverges_as_plain_yade_does():
    steps, rows = bp_numbers.resume()
    assert steps == sorted(steps) and set(rows) == {bp_numbers.PRESSURE_SCENE, bp_numbers.PLAIN_SCENE}
    for scene, d in rows.items():
        assert d[0] == 0, scene  # bit for bit at first
        assert d[-1] > 0 and all(a <= b for a, b in zip(d, d[1:])), scene  # then the round-off grows


def _shear_cost_rows(name):
    """{(N, set-up): (vs cell, identifier, weak engine, us per step)} of a bench_shear_cost.py table."""
    rows = {}
    for line in open(os.path.join(ROOT, 'studies', 'benchmarks', name)):
        m = re.match(r'\s*(\d+) (\S+(?: \([a-z ]+\))?)\s+([\d.]+)\s+[\d.]+\s+([\d.]+)x\s+(\S+)\s+(\S+)', line)
        if m:
            rows[(int(m.group(1)), m.group(2))] = m.group(4, 5, 6) + (m.group(3),)
    return rows


def test_claim_crowding_slowed_the_cell_at_400_least_and_the_velocity_coupling_at_2000_most():
    """shear-cost-fraction (crowded) against shear-cost (alone): the per-step slow-down of each set-up."""
    rows = _shear_cost_rows('shear-cost-fraction-2026-12-20.txt')
    alone = _shear_cost_rows('shear-cost-2026-12-20.txt')
    assert len(rows) == 10 and len(alone) == 8
    slower = {key: float(rows[key][3]) / float(alone[key][3]) for key in alone}
    box, vel = 'weakPeriodic (contact)', 'weakPeriodic (velocity)'
    low = sorted(key for key in slower if '%.1f' % slower[key] == '%.1f' % min(slower.values()))
    assert low == [(400, 'periodicCell'), (2000, box)] and max(slower, key=slower.get) == (2000, vel)


def test_claim_the_contact_coupling_on_two_threads_is_over_a_5pc_budget():
    name = 'shear-cost-threads-2026-12-20.txt'
    rows = _shear_cost_rows(name)
    assert len(rows) == 5 and '2 threads' in open(os.path.join(ROOT, 'studies', 'benchmarks', name)).readline()
    for setup in ('weakPeriodic (contact)', 'weakPeriodic (contact moved)'):
        assert float(rows[(400, setup)][2][:-1]) > 5, setup


def test_a_refused_value_is_put_back_and_a_partial_constructor_fails_at_the_first_step():
    bp = BoundaryPressure(pressure=1e5)  # the thickness is missing: not refused until the engine runs
    with pytest.raises(ValueError, match='thickness'):
        bp.thickness = -1.0
    assert bp.thickness == 0
    with pytest.raises(ValueError, match='segments'):
        bp.segments = ['all', 'left']
    assert list(bp.segments) == ['all']
    assert BoundaryPressure(thickness=1e-3, pressure=1e5).pressure == 1e5
    O.bodies.append([utils.sphere((x, y, 0), 1.0) for x, y in ((0, 0), (2, 0), (1, 1.7))])
    bi = BoundaryIdentifier(neighbourTolerance=0.1, initRun=True, iterPeriod=10)
    bp.identifier = bi
    O.engines = [ForceResetter(), bi, bp, NewtonIntegrator()]
    with pytest.raises(ValueError, match='thickness: must be > 0'):
        O.step()


def test_a_load_before_the_resetter_or_the_contact_loop_is_refused():
    O.bodies.append([utils.sphere((x, y, 0), 1.0) for x, y in ((0, 0), (2, 0), (1, 1.7))])
    bi = BoundaryIdentifier(neighbourTolerance=0.1, initRun=True, iterPeriod=10)
    for order, name in (('pressure first', 'ForceResetter'), ('before loop', 'InteractionLoop')):
        bp = BoundaryPressure(identifier=bi, pressure=1.0, thickness=1.0, unitsChecked=False)
        loop = InteractionLoop([Ig2_Sphere_Sphere_ScGeom()], [Ip2_FrictMat_FrictMat_FrictPhys()], [Law2_ScGeom_FrictPhys_CundallStrack()])
        O.engines = ([bi, bp, ForceResetter(), loop, NewtonIntegrator()] if name == 'ForceResetter'
                     else [ForceResetter(), bi, bp, loop, NewtonIntegrator()])
        with pytest.raises(RuntimeError, match='before ' + name):
            O.step()




def test_claim_identifying_on_deformation_calls_the_identifier_8_times_less_often_and_cuts_its_share():
    import pandas as pd
    counts = pd.read_csv(os.path.join(ROOT, 'studies', 'results', 'speed-accuracy', 'speed-accuracy.csv')).set_index('setting')
    moved, fixed = (counts.loc[s, 'identificationsPerStrain'] for s in ('weak-neighbourFraction0.1', 'weak-default'))
    assert round(fixed / moved) == 8
    share = _shear_cost_rows('shear-cost-fraction-2026-12-20.txt')
    fixed, moved = (float(share[(400, s)][1][:-1]) for s in ('weakPeriodic (contact)', 'weakPeriodic (contact moved)'))
    assert moved < fixed


def _scale_rows(name):
    """The tables of a bench_scale.py file, each a list of split rows."""
    tables = open(os.path.join(ROOT, 'studies', 'benchmarks', name)).read().split('\n\n')
    return [[l.split() for l in t.splitlines() if l.strip() and not l.startswith('#') and not l.strip().startswith('N ')]
            for t in tables]


def test_claim_threaded_layers_from_256_disks_bring_the_weak_engine_under_1pc_at_18000():
    for name in ('scale-moved-2026-12-20.txt', 'scale-fraction-2026-12-20.txt'):
        one, two = _scale_rows(name)
        assert [r[0] for r in one] == [r[0] for r in two] == ['2000', '8000', '18000'], name
    one, two = _scale_rows('scale-fraction-2026-12-20.txt')
    assert float(two[2][5][:-1]) > 1.0  # layers read on one thread: the 1 % goal missed at 18 000 with two threads
    rows, = _scale_rows('scale-fraction-threads-2026-12-20.txt')
    assert [r[0] for r in rows] == ['2000', '8000', '18000', '50000']
    assert float(rows[2][5][:-1]) <= 1.0 and int(rows[0][7]) < 256 <= int(rows[2][7])


def test_weak_periodic_cost_benchmark_has_its_five_sizes():
    rows = [line.split() for line in open(os.path.join(ROOT, 'studies', 'benchmarks', 'weak-periodic-2026-12-12.txt'))
            if re.match(r'\s+\d+\s+[\d.]+\s+[\d.]+\s+[\d.]+\s+\d+x$', line)]
    assert [int(r[0]) for r in rows] == [10, 30, 100, 300, 1000]
    moved = _shear_cost_rows('shear-cost-moved-2026-12-20.txt')
    assert {(400, 'weakPeriodic (contact)'), (400, 'weakPeriodic (velocity)')} <= set(moved)


def _weight_share(ids):
    bi = BoundaryIdentifier(relativeTolerance=0.5, initRun=True)
    O.engines = [bi]
    bi.identify()
    assert bi.status == 'ok' and set(bi.boundary) <= set(ids)
    return sum(bi.weights) / bi.perimeter


def test_claim_a_zig_zag_contour_carries_less_than_a_straight_one():
    """The weights of a staggered lattice of 20 x 20 disks carry a smaller share of its perimeter than those of a
    square lattice, straight but for its corners (instant; the settled packing's, about 15 s, is the next test, in
    the study tier)."""
    staggered = _weight_share(loose_packing(20))
    O.reset()
    straight = _weight_share(lattice(20, 20))
    assert staggered < straight < 1


def test_the_docs_weight_share_of_a_settled_packing():
    """The claim of docs/boundary-pressure.md: 400 disks settled under gravity, whose surface is rougher, carry a
    smaller share of their perimeter than the lattice (the name is kept: conftest.STUDY_TESTS lists it)."""
    from dem import scenes
    share = _weight_share(scenes.settled_packing(400, seed=1)[0])
    O.reset()
    assert share < _weight_share(loose_packing(20)) < 1

"""Bad scenes and attributes, save and resume, threads (reliability of both engines)."""
import json
import os
import subprocess

import pytest
from yade import O, utils
from yade.wrapper import (BoundaryIdentifier, WeakPeriodicEngine, ExtAbiProbe, ForceResetter, NewtonIntegrator,
                          InsertionSortCollider, Bo1_Sphere_Aabb, InteractionLoop, Ig2_Sphere_Sphere_ScGeom,
                          Ip2_FrictMat_FrictMat_FrictPhys, Law2_ScGeom_FrictPhys_CundallStrack)

from conftest import ROOT
from helpers import lattice


def test_one_particle_and_only_walls():
    i = O.bodies.append(utils.sphere((1, 2, 0), 0.5))
    bi = BoundaryIdentifier(neighbourTolerance=0.1)
    bi.identify()
    assert bi.status == 'ok' and bi.boundary == [i]
    O.reset()
    O.bodies.append(utils.wall(0, axis=1))
    O.bodies.append(utils.box((0, 0, 0), (1, 1, 1)))
    bi = BoundaryIdentifier(neighbourTolerance=0.1)
    bi.identify()
    assert bi.status == 'ok' and bi.boundary == [] and bi.left == []


def test_non_sphere_shapes_mixed_in_are_ignored():
    ids = lattice(4, 3)
    O.bodies.append(utils.facet(((0, 0, 0), (10, 0, 0), (0, 10, 0))))
    O.bodies.append(utils.box((3, 1, 0), (0.2, 0.2, 0.2)))
    bi = BoundaryIdentifier(neighbourTolerance=0.1)
    bi.identify()
    assert bi.status == 'ok' and set(bi.boundary) == set(ids) - {ids[5], ids[6]}


def test_clump_members_count_as_spheres_and_the_clump_body_is_ignored():
    ids = lattice(4, 3)
    clump_id, members = O.bodies.appendClumped([utils.sphere((8, 0, 0), 1.0), utils.sphere((8, 2, 0), 1.0)])
    bi = BoundaryIdentifier(neighbourTolerance=0.1)
    bi.identify()
    assert bi.status == 'ok'
    assert set(members) <= set(bi.boundary) and clump_id not in bi.boundary


def test_scene_not_in_one_plane_raises():
    ids = lattice(3, 3)
    O.bodies[ids[4]].state.pos = (2, 2, 0.8)  # half the radius is 0.5
    bi = BoundaryIdentifier(neighbourTolerance=0.1)
    with pytest.raises(ValueError, match='not in one x-y plane'):
        bi.identify()
    O.bodies[ids[4]].state.pos = (2, 2, 0.3)  # within tolerance: accepted
    bi.identify()
    assert bi.status == 'ok'


def test_bodies_deleted_between_steps_follow_through_the_identifier():
    ids = lattice(5, 5)
    bi = BoundaryIdentifier(neighbourTolerance=0.1, iterPeriod=1, initRun=True)
    wp = WeakPeriodicEngine(identifier=bi, stiffness=0.05)
    O.engines = [ForceResetter(), bi, wp, NewtonIntegrator(damping=0.0, gravity=(0, 0, 0))]
    O.dt = 1e-4
    O.step()
    victim = bi.left[0]
    O.bodies.erase(victim)
    O.step()  # the identifier runs first and no longer lists it
    assert victim not in bi.boundary and victim not in bi.left and wp.nLeft == len(bi.left)


def test_probe_and_engines_with_ids_that_do_not_exist():
    O.engines = [ForceResetter(), ExtAbiProbe(id=12345)]
    with pytest.raises(Exception, match='no body 12345'):
        O.step()
    O.reset()
    O.bodies.append(utils.sphere((0, 0, 0), 1))
    O.engines = [ForceResetter(), WeakPeriodicEngine(leftIds=[0, -3], rightIds=[7, 8])]
    O.dt = 1e-4
    with pytest.raises(Exception, match='id -3 is not a body'):
        O.step()


@pytest.mark.parametrize('kw,word', [
    (dict(positionStiffness=-1), 'positionStiffness'), (dict(positionStiffness=0.5), 'positionStiffness'),
    (dict(stiffness=float('nan')), 'stiffness'), (dict(maxStiffness=-1), 'maxStiffness'),
])
def test_nonsense_weak_periodic_values(kw, word):
    with pytest.raises(ValueError, match=word):
        WeakPeriodicEngine(**kw)


def _contact_scene():
    ids = lattice(8, 10, spacing=1.98)  # slight overlaps: contacts from the start
    for k, i in enumerate(ids):
        O.bodies[i].state.vel = (0.01 * ((k * 7) % 5 - 2), 0.01 * ((k * 3) % 7 - 3), 0)
    bi = BoundaryIdentifier(neighbourTolerance=0.2, iterPeriod=10, initRun=True, label='boundary')
    wp = WeakPeriodicEngine(identifier=bi, stiffness=0.05, positionStiffness=0.01, label='weak')
    O.engines = [ForceResetter(), InsertionSortCollider([Bo1_Sphere_Aabb()]),
                 InteractionLoop([Ig2_Sphere_Sphere_ScGeom()], [Ip2_FrictMat_FrictMat_FrictPhys()],
                                 [Law2_ScGeom_FrictPhys_CundallStrack()]),
                 bi, wp, NewtonIntegrator(damping=0.0, gravity=(0, 0, 0))]
    O.dt = 0.5 * utils.PWaveTimeStep()
    return ids


def _state(ids):
    return [(tuple(O.bodies[i].state.pos), tuple(O.bodies[i].state.vel)) for i in ids]


def test_save_and_resume_equals_an_uninterrupted_run(tmp_path):
    ids = _contact_scene()
    O.run(200, True)
    reference = _state(ids)
    ref_width, ref_target = O.engines[4].width, O.engines[4].targetWidth
    O.reset()
    ids = _contact_scene()
    O.run(100, True)   # the identifier runs at step 100 as well: resuming right at a re-identification
    path = str(tmp_path / 'mid.yade')
    O.save(path)
    O.reset()
    O.load(path)
    O.run(100, True)
    assert O.iter == 200
    # Not bit for bit here: after O.load YADE's collider starts afresh, so contacts that appear later are
    # created in another order and forces are summed in another order (YADE alone behaves the same way
    # once contacts change). Bound: 1e-12 relative.
    got = _state(ids)
    scale = max(max(abs(c) for c in v) for _, v in reference)
    for (p, v), (p0, v0) in zip(got, reference):
        assert all(abs(a - b) <= 1e-12 * max(1.0, abs(b)) for a, b in zip(p, p0))
        assert all(abs(a - b) <= 1e-12 * scale for a, b in zip(v, v0))
    wp = O.engines[4]
    assert wp.targetWidth == ref_target and wp.width == pytest.approx(ref_width, rel=1e-12)


def _contact_free_scene():
    from dem.scenes import two_columns
    left, right = two_columns(12, seed=9)
    ids = left + right + lattice(5, 4)
    bi = BoundaryIdentifier(neighbourTolerance=0.1, iterPeriod=10, initRun=True)
    wp = WeakPeriodicEngine(leftIds=left, rightIds=right, stiffness=0.05, positionStiffness=0.01, vertical=True)
    O.engines = [ForceResetter(), bi, wp, NewtonIntegrator(damping=0.0, gravity=(0, 0, 0))]
    O.dt = 1e-4
    return ids


def test_save_and_resume_is_bit_for_bit_where_yade_is_deterministic(tmp_path):
    ids = _contact_free_scene()
    O.run(300, True)
    reference = _state(ids)
    O.reset()
    ids = _contact_free_scene()
    O.run(150, True)
    path = str(tmp_path / 'mid.yade.gz')
    O.save(path)
    O.reset()
    O.load(path)
    O.run(150, True)
    assert _state(ids) == reference


def _thread_run(threads, tmp_path, job='thread_job.py'):
    r = subprocess.run([os.path.join(ROOT, 'scripts', 'yade-ext'), '-j', str(threads), '-n', '-x',
                        os.path.join(ROOT, 'tests', 'yade', job)],
                       capture_output=True, text=True, timeout=300, cwd=str(tmp_path), stdin=subprocess.DEVNULL,
                       env=dict(os.environ, OMP_NUM_THREADS=str(threads)))
    line = [l for l in r.stdout.splitlines() if l.startswith('RESULT ')]
    assert r.returncode == 0 and line, r.stdout + r.stderr
    return json.loads(line[0][len('RESULT '):])


def test_two_threads_give_the_same_results_as_one(tmp_path):
    one, two = _thread_run(1, tmp_path), _thread_run(2, tmp_path)
    one.pop('threads'), two.pop('threads')
    assert one['status'] == 'ok' and one['boundary']
    assert one == two


def test_the_contact_coupling_reads_a_long_layer_on_two_threads_with_the_serial_result(tmp_path):
    one, two = _thread_run(1, tmp_path, 'seam_thread_job.py'), _thread_run(2, tmp_path, 'seam_thread_job.py')
    assert one['layer'] == 300 and one['contacts'] > 0  # long enough for the threads, and coupled
    assert one == two

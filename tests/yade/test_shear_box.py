"""The shear box study on a small, short run (a few hundred disks, a few thousand steps)."""
import csv
import json
import os
import subprocess

import pytest
from yade import O
from yade.wrapper import WeakPeriodicEngine, ForceResetter, NewtonIntegrator

from conftest import ROOT
from scenes import two_columns
import shear_box


def read_csv(path):
    with open(path) as f:
        return list(csv.DictReader(line for line in f if not line.startswith('#')))


@pytest.fixture(scope='module')
def small_run(tmp_path_factory):
    out = str(tmp_path_factory.mktemp('shear-box'))
    r = subprocess.run([os.path.join(ROOT, 'scripts', 'yade-ext'), '-n', '-x', os.path.join(ROOT, 'studies', 'run_shear_box.py'),
                        out, 'nParticles=200', 'strain=0.1', 'records=20', 'positionStiffness=0.001'],
                       capture_output=True, text=True, timeout=600, stdin=subprocess.DEVNULL)
    assert r.returncode == 0 and 'Traceback' not in r.stdout + r.stderr, r.stdout + r.stderr
    return out


def test_recorded_columns_and_no_particle_lost(small_run):
    series = read_csv(os.path.join(small_run, 'series.csv'))
    assert len(series) >= 20  # records=20, plus the frame at the start
    for col in ('strain', 'shearStress', 'normalStress', 'stressRatio', 'height', 'width', 'solidFraction', 'work',
                'mismatch', 'mismatchOverV', 'kineticEnergy', 'nDisks', 'boundaryStatus', 'usedMethod', 'primaryFailures'):
        assert col in series[0], col
    assert all(int(r['nDisks']) == 200 for r in series)
    assert float(series[-1]['strain']) == pytest.approx(0.1, abs=0.01)
    profile = read_csv(os.path.join(small_run, 'profile.csv'))
    assert len(profile) == 10 * len(series) and {'yOverH', 'vxOverV'} <= set(profile[0])
    params = json.load(open(os.path.join(small_run, 'params.json')))
    assert params['yadeVersion'] and params['nParticles'] == 200


def test_driven_layers_move_at_plus_minus_V(small_run):
    params = json.load(open(os.path.join(small_run, 'params.json')))
    v = params['velocity']
    parts = {int(r['id']): r for r in read_csv(os.path.join(small_run, 'particles.csv'))}
    roles = read_csv(os.path.join(small_run, 'boundary.csv'))
    top = [int(r['id']) for r in roles if r['role'] == 'drivenTop']
    bottom = [int(r['id']) for r in roles if r['role'] == 'drivenBottom']
    assert len(top) >= 5 and len(bottom) >= 5
    assert all(float(parts[i]['vx']) == pytest.approx(v, rel=1e-8) and float(parts[i]['vy']) == 0 for i in top)
    assert all(float(parts[i]['vx']) == pytest.approx(-v, rel=1e-8) for i in bottom)
    # the weakly periodic sides are disjoint from the driven layers
    sides = {int(r['id']) for r in roles if r['role'] in ('weakLeft', 'weakRight')}
    assert sides and not sides & (set(top) | set(bottom))


def test_weak_periodic_mismatch_decays_and_width_is_held(small_run):
    series = read_csv(os.path.join(small_run, 'series.csv'))
    m = [float(r['mismatchOverV']) for r in series]
    assert m[0] > 1 and max(m[len(m) // 2:]) < 0.2 * m[0]
    w = [float(r['width']) for r in series]
    assert max(abs(x / w[0] - 1) for x in w) < 0.01  # positionStiffness on: width within 1 %


def test_side_runs_split_a_contour_by_the_driven_layers():
    contour = [1, 2, 3, 10, 11, 12, 4, 5, 20, 21, 22, 6, 7]
    left, right = shear_box.side_runs(contour, top={20, 21, 22, 99}, bottom={10, 11, 12})
    assert left == [6, 7, 1, 2, 3] and right == [4, 5]
    assert shear_box.side_runs([1, 2, 3], top={1}, bottom=set()) == ([], [])


def _columns(position_stiffness):
    left, right = two_columns(8, width=3.0, left_vel=-5.0, right_vel=5.0, seed=3)  # sides moving apart
    wp = WeakPeriodicEngine(leftIds=left, rightIds=right, stiffness=0.05, positionStiffness=position_stiffness)
    O.engines = [ForceResetter(), wp, NewtonIntegrator(damping=0.0, gravity=(0, 0, 0))]
    O.dt = 1e-4
    return left, right, wp


def test_position_term_holds_the_width_and_velocity_term_alone_drifts():
    _, _, wp = _columns(0.0)
    O.step()
    w0 = wp.width
    O.run(3000, True)
    drift_without = wp.width / w0 - 1
    O.reset()
    _, _, wp = _columns(0.01)
    O.step()
    assert wp.targetWidth == pytest.approx(w0, rel=1e-12)
    O.run(3000, True)
    assert drift_without > 1e-3                  # the velocity penalty holds the width only in rate
    assert abs(wp.width / w0 - 1) < 0.2 * drift_without


def test_changing_sides_does_not_kick_the_spring():
    left, right, wp = _columns(0.01)
    O.run(2000, True)
    before = wp.springEnergy
    target = wp.targetWidth
    wp.rightIds = right[1:]  # a re-identification that drops a disk
    O.step()
    assert wp.targetWidth != target              # re-based by the jump of the measured width
    assert wp.springEnergy < 10 * before + 1e-12

"""A run that is no longer the experiment asked for says so (dem.health), and the shear command's exit codes."""
import pytest

from conftest import run_shear_box_scripts
from dem import health


def _rows(strains, sigma=1e5, lost=0):
    return [dict(strain=g, normalStress=sigma, nLost=lost) for g in strains]


def test_a_clean_run_stays_ok():
    said = []
    h = health.RunHealth(400, pressure=1e5, warn=said.append)
    for r in _rows([0.01 * k for k in range(100)], sigma=1.1e5):  # 10 % off: within the 20 % band
        h.check(r)
    assert h.summary() == dict(status='ok', statusReason='') and not said


def test_a_lost_disk_degrades_once_and_too_many_stop_the_run():
    said = []
    h = health.RunHealth(400, warn=said.append)
    h.check(dict(strain=1.0, normalStress=1e5, nLost=1))
    h.check(dict(strain=1.1, normalStress=1e5, nLost=2))
    assert h.status == 'degraded' and len(said) == 1 and 'strain 1' in said[0] and '1 of 400 disks lost' in said[0]
    h.check(dict(strain=1.2, normalStress=1e5, nLost=4))  # 1 % of 400: still running
    with pytest.raises(health.RunStopped, match='5 of 400 disks lost by strain 1.3'):
        h.check(dict(strain=1.3, normalStress=1e5, nLost=5))
    assert h.summary()['status'] == 'failed' and 'lost at strain 1' in h.summary()['statusReason']


def test_normal_stress_off_target_over_a_window_degrades():
    said = []
    h = health.RunHealth(400, pressure=1e5, warn=said.append)
    for r in _rows([0.01 * k for k in range(10)], sigma=0.5e5):  # 0.09 of strain: shorter than the window
        h.check(r)
    assert h.status == 'ok'
    for r in _rows([0.1 + 0.01 * k for k in range(20)], sigma=0.5e5):
        h.check(r)
    assert h.status == 'degraded' and 'normal stress' in said[0] and '20 %' in said[0]
    # without a servo (fixed height) the stress is not a target
    h2 = health.RunHealth(400, pressure=None, warn=said.append)
    for r in _rows([0.01 * k for k in range(50)], sigma=1.0):
        h2.check(r)
    assert h2.status == 'ok'


def test_sides_lost_for_identifications_in_a_row():
    h = health.RunHealth(400, warn=lambda s: None)
    for it in (100, 200):
        h.identification(it, 'danglingGroup', 100)
    h.identification(300, 'ok', 100)
    h.check(dict(strain=0.1, normalStress=1e5, nLost=0))
    assert h.status == 'ok'  # two in a row, then found again
    for it in (400, 500, 600):
        assert h.identification(it, 'wrongNeighbour', 100) == it // 100 - 3
    h.check(dict(strain=0.2, normalStress=1e5, nLost=0))
    assert h.status == 'degraded' and 'sides' in h.summary()['statusReason']
    assert health.RunHealth(1).identification(5, 'x', 100) == 1
    with pytest.raises(ValueError):
        health.RunHealth(0)


def test_a_mistake_is_one_line_and_exit_code_2(tmp_path):
    cases = (('setup=nope', 'setup must be one of'), ('colour=red', 'unknown parameter'),
             ('recutOverhang=0.9', 'recutOverhang must be'))
    runs = run_shear_box_scripts([tmp_path / str(k), arg] for k, (arg, _) in enumerate(cases))
    for (arg, message), r in zip(cases, runs):
        assert r.returncode == 2, (arg, r.returncode, r.stdout[-800:], r.stderr[-800:])
        assert 'Traceback' not in r.stdout + r.stderr
        errors = [line for line in r.stderr.splitlines() if line.startswith('shear-box: error:')]
        assert len(errors) == 1 and message in errors[0], r.stderr[-800:]

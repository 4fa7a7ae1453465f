import os
import re
import subprocess
import tempfile

import pytest
from yade import O, utils
from yade.wrapper import BoundaryIdentifier, ForceResetter, NewtonIntegrator, PyRunner

from conftest import ROOT
from helpers import lattice, overlapping_pairs
from dem import scenes


# ---------------------------------------------------------------- results on known scenes
def test_square_lattice_boundary_in_counter_clockwise_order():
    ids = lattice(5, 4)
    bi = BoundaryIdentifier(neighbourTolerance=0.1)
    bi.identify()
    assert bi.status == 'ok' and bi.usedMethod == 'mostRight'
    ring = [0, 1, 2, 3, 4, 9, 14, 19, 18, 17, 16, 15, 10, 5]
    # start: the left-most disk (ties by smaller y) is the bottom-left one, then down/right = CCW
    assert bi.boundary == [ids[k] for k in ring]
    assert bi.bottom == [ids[k] for k in (0, 1, 2, 3, 4)]
    assert bi.right == [ids[k] for k in (9, 14)]
    assert bi.top == [ids[k] for k in (19, 18, 17, 16, 15)]
    assert bi.left == [ids[k] for k in (10, 5)]
    assert bi.excluded == [] and bi.detached == []


def test_walls_and_other_shapes_are_ignored():
    ids = lattice(3, 3)
    O.bodies.append(utils.wall(-5, axis=1))
    O.bodies.append(utils.box((2, 2, 0), (10, 0.1, 1)))
    bi = BoundaryIdentifier(neighbourTolerance=0.1)
    bi.identify()
    assert bi.status == 'ok' and set(bi.boundary) == set(ids) - {ids[4]}


@pytest.fixture(scope='module')
def settled():
    """A packing settled in YADE, saved once and reloaded for each test (settling takes seconds)."""
    path = os.path.join(tempfile.mkdtemp(), 'settled.yade.gz')
    ids, walls = scenes.settled_packing(300, seed=3)
    O.save(path)
    return path, ids


def test_both_methods_and_fallback_on_settled_packing(settled):
    path, ids = settled
    O.load(path)
    tol = 0.3 * scenes.mean_radius(ids)
    mr = BoundaryIdentifier(method='mostRight', neighbourTolerance=tol)
    mr.identify()
    assert mr.status == 'ok', mr.status
    assert mr.excluded == [] and mr.detached == []
    # every disk on the contour is in exactly one segment; the segments cover the contour
    segs = mr.left + mr.bottom + mr.right + mr.top
    assert sorted(segs) == sorted(set(mr.boundary))
    # settled in a box with a free top: the bottom row is the bottom segment, the top is highest on average
    y = lambda seg: sum(O.bodies[i].state.pos[1] for i in seg) / len(seg)
    assert y(mr.top) > y(mr.left) > y(mr.bottom) and y(mr.top) > y(mr.right) > y(mr.bottom)

    sd = BoundaryIdentifier(method='smallestDeviation', neighbourTolerance=tol)
    sd.identify()
    # the pure smallestDeviation walk leaves the outer layer into the bulk of a dense packing: it closes a loop that
    # misses the start or leaves disks outside (which of the two depends on the packing's last digits)
    assert sd.status in ('cycleMissesStart', 'particlesOutside'), sd.status
    pair = BoundaryIdentifier(method='smallestDeviation', fallback='mostRight', neighbourTolerance=tol)
    pair.identify()
    assert pair.primaryStatus == sd.status and pair.status == 'ok' and pair.usedMethod == 'mostRight'
    assert pair.boundary == mr.boundary and pair.nFallback == 1 and pair.failureCounts[sd.status] == 1
    if sd.status != 'ok':
        assert pair.status == 'ok' and pair.usedMethod == 'mostRight' and pair.nFallback == 1
        assert pair.boundary == mr.boundary
        assert pair.failureCounts[sd.status] == 1 and pair.failureCounts['ok'] == 0
    else:
        assert pair.usedMethod == 'smallestDeviation' and pair.nFallback == 0


def test_reidentification_under_iterPeriod_follows_the_assembly():
    ids = lattice(4, 4)
    bi = BoundaryIdentifier(neighbourTolerance=0.1, iterPeriod=10, label='boundary')
    O.engines = [ForceResetter(), bi, NewtonIntegrator(damping=0.0, gravity=(0, 0, 0))]
    O.dt = 1e-3
    O.run(25, True)
    assert bi.nIdentify == 2
    assert ids[5] not in bi.boundary
    # pull an interior disk out of the assembly, attached to the right side: it must join the contour
    O.bodies[ids[5]].state.pos = (8.0, 2.0, 0.0)
    O.run(10, True)
    assert bi.nIdentify == 3
    assert ids[5] in bi.boundary and ids[5] in bi.right
    # the former hole makes its neighbours... still interior disks except the right column
    assert bi.status == 'ok'


def test_keep_previous_boundary_on_failure():
    ids = lattice(4, 3)
    bi = BoundaryIdentifier(neighbourTolerance=0.1)
    bi.identify()
    good = list(bi.boundary)
    bi.neighbourTolerance = 0.0  # gap exactly 0 is not below 0: nobody is a neighbour
    bi.identify()
    assert bi.status == 'deadEnd' and bi.keptPrevious and bi.boundary == good
    bi.keepOnFailure = False
    bi.identify()
    assert bi.boundary == [] and bi.left == [] and not bi.keptPrevious


def test_save_load_round_trip(tmp_path):
    lattice(5, 3)
    bi = BoundaryIdentifier(method='smallestDeviation', fallback='mostRight', neighbourTolerance=0.25,
                            iterPeriod=7, moveExcluded=True, label='boundary')
    O.engines = [bi]
    bi.identify()
    before = {k: getattr(bi, k) for k in ('method', 'fallback', 'neighbourTolerance', 'iterPeriod', 'moveExcluded',
                                          'boundary', 'left', 'bottom', 'right', 'top', 'status', 'usedMethod',
                                          'failureCount', 'nIdentify')}
    path = str(tmp_path / 'scene.yade')
    O.save(path)
    O.reset()
    O.load(path)
    loaded = [e for e in O.engines if isinstance(e, BoundaryIdentifier)][0]
    assert {k: getattr(loaded, k) for k in before} == before
    loaded.identify()
    assert loaded.boundary == before['boundary'] and loaded.nIdentify == before['nIdentify'] + 1


# ---------------------------------------------------------------- bad input
@pytest.mark.parametrize('attr,value,word', [
    ('method', 'leftMost', 'method'),
    ('fallback', 'nonsense', 'fallback'),
    ('fallback', 'mostRight', 'fallback'),       # same as the method
    ('neighbourTolerance', -1e-3, 'neighbourTolerance'),
    ('neighbourTolerance', float('nan'), 'neighbourTolerance'),
])
def test_bad_values_raise_naming_the_attribute(attr, value, word):
    bi = BoundaryIdentifier()
    with pytest.raises(ValueError, match=word):
        setattr(bi, attr, value)
    with pytest.raises(ValueError, match=word):
        BoundaryIdentifier(**{attr: value})


def test_empty_scene_and_non_finite_position():
    bi = BoundaryIdentifier(neighbourTolerance=0.1)
    bi.identify()
    assert bi.status == 'ok' and bi.boundary == []
    i = O.bodies.append(utils.sphere((0, 0, 0), 1.0))
    O.bodies.append(utils.sphere((2, 0, 0), 1.0))
    O.bodies[i].state.pos = (float('nan'), 0, 0)
    with pytest.raises(ValueError, match='non-finite'):
        bi.identify()
    O.bodies[i].state.pos = (0, 0, 0)  # the scene stays usable
    bi.identify()
    assert bi.status == 'ok'


# ---------------------------------------------------------------- moving excluded disks
def test_move_excluded_never_creates_overlap():
    # a flat top row with a disk sitting in a notch above it: the straight walk passes under it
    ids = lattice(8, 3, spacing=2.0)
    bump = O.bodies.append(utils.sphere((7.0, 4.0 + 3 ** 0.5 + 0.05, 0), 1.0))
    ids.append(bump)
    bi = BoundaryIdentifier(method='smallestDeviation', neighbourTolerance=0.2, moveExcluded=True)
    before = O.bodies[bump].state.pos[1]
    bi.identify()
    assert bi.status == 'ok' and bump in bi.excluded
    assert bi.nMoved == 1 and O.bodies[bump].state.pos[1] < before
    assert overlapping_pairs(ids) == []


# ---------------------------------------------------------------- the command-line tools
def _readme_example(marker):
    """The example marked <!-- marker --> in README.md or a page of docs/."""
    import glob
    for path in [os.path.join(ROOT, 'README.md')] + sorted(glob.glob(os.path.join(ROOT, 'docs', '*.md'))):
        m = re.search(r'<!-- %s -->\s*```python\n(.*?)```' % marker, open(path).read(), re.S)
        if m:
            return m.group(1)
    raise AssertionError('no example block marked <!-- %s --> in README.md or docs/' % marker)


def _run_readme_example(marker, tmp_path):
    script = tmp_path / (marker + '.py')
    script.write_text(_readme_example(marker))
    r = subprocess.run([os.path.join(ROOT, 'scripts', 'yade-ext'), '-n', '-x', str(script)],
                       capture_output=True, text=True, timeout=300, cwd=str(tmp_path), stdin=subprocess.DEVNULL)
    assert r.returncode == 0 and 'Traceback' not in r.stdout + r.stderr, r.stdout + r.stderr
    return r.stdout


def test_readme_example_runs_as_printed(tmp_path):
    assert 'status ok' in _run_readme_example('example', tmp_path)


def test_readme_two_column_example_converges(tmp_path):
    out = _run_readme_example('example-weak', tmp_path)
    mismatch = [float(x) for x in re.findall(r'mismatch (\S+) m/s', out)]
    assert len(mismatch) == 5, out
    assert mismatch == sorted(mismatch, reverse=True) and mismatch[0] == 2.0 and mismatch[-1] < 1e-3, mismatch


def test_yade_batch_loads_the_plugin(tmp_path):
    table = tmp_path / 'methods.table'
    table.write_text("method\n'mostRight'\n'smallestDeviation'\n")
    job = os.path.join(ROOT, 'tests', 'yade', 'batch_job.py')
    r = subprocess.run([os.path.join(ROOT, 'scripts', 'yade-ext-batch'), '-j', '2', '--log', '@.log', str(table), job],
                       capture_output=True, text=True, timeout=120, cwd=str(tmp_path), stdin=subprocess.DEVNULL)
    assert r.returncode == 0, r.stdout + r.stderr
    results = sorted(p.read_text().split() for p in tmp_path.glob('result-*.txt'))
    assert results == [['mostRight', 'ok', '14'], ['smallestDeviation', 'ok', '14']]


def test_a_refused_setting_is_put_back():
    bi = BoundaryIdentifier()
    with pytest.raises(ValueError, match='unknown method'):
        bi.method = 'foo'
    assert bi.method == 'mostRight'
    with pytest.raises(ValueError, match='neighbourTolerance'):
        bi.neighbourTolerance = -1e-7
    assert bi.neighbourTolerance == 0


def test_a_negative_radius_is_named_as_such():
    O.bodies.append([utils.sphere((x, 0, 0), 1.0) for x in (0, 2, 4)])
    O.bodies[1].shape.radius = -1.0
    bi = BoundaryIdentifier(neighbourTolerance=0.1)
    with pytest.raises(ValueError, match='sphere 1 has radius -1 m'):
        bi.identify()


def test_the_move_trigger_identifies_when_the_boundary_has_moved_and_only_then():
    ids = lattice(5, 5)
    bi = BoundaryIdentifier(neighbourTolerance=1.2, iterPeriod=10000, initRun=True, moveTrigger=0.1)
    O.engines = [ForceResetter(), bi, NewtonIntegrator(damping=0.0, gravity=(0, 0, 0))]
    O.dt = 1e-3
    O.timingEnabled = True
    O.run(200, True)
    O.timingEnabled = False
    assert bi.nIdentify == 1 and bi.nMoveTriggered == 0  # at rest: no identification beyond the first
    assert bi.execCount == 200  # the check runs in the engine's action, so YADE's timing charges it to this engine
    corner = ids[0]  # a boundary disk drifts outwards at 1 m/s: 0.1 of its radius in 100 steps
    assert corner in bi.boundary
    O.bodies[corner].state.vel = (-1.0, 0, 0)
    O.run(1000, True)
    assert 9 <= bi.nMoveTriggered <= 11  # once per 0.1 m of its drift
    assert bi.nIdentify == 1 + bi.nMoveTriggered
    with pytest.raises(ValueError, match='moveTrigger'):
        bi.moveTrigger = -1
    assert bi.moveTrigger == 0.1


def test_the_neighbour_move_trigger_ignores_a_translation_and_sees_a_deformation():
    """moveReference 'neighbours': the whole lattice translating at 1 m/s moves every boundary disk by 0.1 radius
    per 100 steps, which the absolute trigger counts and this one does not; one disk drifting out does trigger."""
    ids = lattice(5, 5)
    bi = BoundaryIdentifier(neighbourTolerance=1.2, iterPeriod=10000, initRun=True, moveTrigger=0.1, moveReference='neighbours')
    O.engines = [ForceResetter(), bi, NewtonIntegrator(damping=0.0, gravity=(0, 0, 0))]
    O.dt = 1e-3
    O.run(10, True)
    for i in ids:
        O.bodies[i].state.vel = (1.0, 0.5, 0)
    O.run(1000, True)
    assert bi.nIdentify == 1 and bi.nMoveTriggered == 0
    corner = ids[0]
    assert corner in bi.boundary
    O.bodies[corner].state.vel = (0.0, 0.5, 0)  # 1 m/s against its neighbours, which go on translating
    O.run(1000, True)
    assert 9 <= bi.nMoveTriggered <= 11
    with pytest.raises(ValueError, match="moveReference: must be 'absolute' or 'neighbours'"):
        bi.moveReference = 'relative'
    assert bi.moveReference == 'neighbours'


def test_the_move_fraction_waits_for_that_share_of_the_boundary():
    """moveFraction 0.1 of the 16 entries of a 5 x 5 lattice's contour: one drifting disk is 1 entry, not more than
    1.6, and triggers nothing; a second one drifting as well does; a value outside [0, 1) is refused and the old kept."""
    ids = lattice(5, 5)
    bi = BoundaryIdentifier(neighbourTolerance=1.2, iterPeriod=10000, initRun=True, moveTrigger=0.1, moveFraction=0.1)
    O.engines = [ForceResetter(), bi, NewtonIntegrator(damping=0.0, gravity=(0, 0, 0))]
    O.dt = 1e-3
    O.run(10, True)
    assert len(bi.boundary) == 16
    first, second = ids[0], ids[4]  # two corners
    assert first in bi.boundary and second in bi.boundary
    O.bodies[first].state.vel = (-1.0, 0, 0)
    O.run(1000, True)
    assert bi.nMoveTriggered == 0
    O.bodies[second].state.vel = (1.0, 0, 0)
    O.run(1000, True)
    assert 9 <= bi.nMoveTriggered <= 11  # both have moved 0.1 radius once per 100 steps
    for bad in (1.0, -0.1, float('nan')):
        with pytest.raises(ValueError, match=r'moveFraction: must be in \[0, 1\)'):
            bi.moveFraction = bad
        assert bi.moveFraction == 0.1


def test_the_move_trigger_resumes_from_a_saved_scene():
    """The trigger's reference positions are saved with the scene: a loaded scene at rest identifies no more."""
    lattice(5, 5)
    O.engines = [ForceResetter(), BoundaryIdentifier(neighbourTolerance=1.2, iterPeriod=10000, initRun=True, moveTrigger=0.1),
                 NewtonIntegrator(damping=0.0, gravity=(0, 0, 0))]
    O.dt = 1e-3
    O.run(50, True)
    assert O.engines[1].nIdentify == 1
    O.saveTmp('trigger')
    O.loadTmp('trigger')
    bi = O.engines[1]
    O.run(200, True)
    assert bi.nIdentify == 1 and bi.nMoveTriggered == 0

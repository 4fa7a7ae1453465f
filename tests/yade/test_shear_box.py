"""The shear box study on a small, short run (a few hundred disks, a few thousand steps)."""
import csv
import json
import os
import subprocess

import pytest
from yade import O, utils
from yade.wrapper import WeakPeriodicEngine, ForceResetter, NewtonIntegrator, PyRunner

from conftest import ROOT, assert_saved_as_drawn, run_shear_box_scripts
from dem.scenes import two_columns
from dem import shear_box
from dem import packing


def read_csv(path):
    with open(path) as f:
        return list(csv.DictReader(line for line in f if not line.startswith('#')))


def run_box(out, *args):
    r = subprocess.run([os.path.join(ROOT, 'scripts', 'yade-ext'), '-n', '-x', os.path.join(ROOT, 'studies', 'run_shear_box.py'),
                        out, 'nParticles=200', 'records=20'] + list(args),
                       capture_output=True, text=True, timeout=600, stdin=subprocess.DEVNULL)
    assert r.returncode == 0 and 'Traceback' not in r.stdout + r.stderr, r.stdout + r.stderr
    return out


@pytest.fixture(scope='module')
def small_runs(tmp_path_factory):
    """A 200-disk weak-periodic box (strain 0.1, about 2800 steps) and the two references on the same packing."""
    base = tmp_path_factory.mktemp('shear')
    setups = ('weakPeriodic', 'periodicCell', 'walls')
    runs = run_shear_box_scripts([[base / setup, 'nParticles=200', 'records=20', 'setup=%s' % setup, 'strain=0.1']
                                  for setup in setups], timeout=600)  # the three at once
    for r in runs:
        assert r.returncode == 0 and 'Traceback' not in r.stdout + r.stderr, r.stdout + r.stderr
    return {setup: str(base / setup) for setup in setups}


@pytest.fixture(scope='module')
def small_run(small_runs):
    return small_runs['weakPeriodic']


def test_recorded_columns_and_no_particle_lost(small_runs):
    for setup, out in small_runs.items():
        series = read_csv(os.path.join(out, 'series.csv'))
        assert len(series) >= 20, setup
        for col in ('strain', 'shearStress', 'normalStress', 'stressRatio', 'height', 'dilatancy', 'width', 'solidFraction',
                    'meanSpin', 'rmsSpin', 'work', 'mismatch', 'mismatchOverV', 'kineticEnergy', 'nDisks', 'nLost',
                    'boundaryStatus', 'usedMethod', 'primaryFailures', 'nVortices', 'vortexDiameter'):
            assert col in series[0], (setup, col)
        assert all(int(r['nLost']) == 0 for r in series), setup
        assert len({r['nDisks'] for r in series}) == 1, setup
        assert float(series[-1]['strain']) == pytest.approx(0.1, abs=0.005), setup
        assert 0.7 < float(series[-1]['solidFraction']) < 0.9, setup
        profile = read_csv(os.path.join(out, 'profile.csv'))
        assert len(profile) == 10 * len(series) and {'yOverH', 'vxOverV'} <= set(profile[0])
        params = json.load(open(os.path.join(out, 'params.json')))
        assert params['yadeVersion'] and params['nParticles'] == 200 and params['setup'] == setup
        assert abs(params['compaction']['pressure'] / 1e5 - 1) < 0.02  # compaction reached its target
        assert os.path.exists(os.path.join(out, 'vortices.csv'))
        assert os.path.exists(os.path.join(out, 'sides.csv')) == (setup == 'weakPeriodic')


def test_servo_holds_the_normal_stress(small_runs):
    for setup, out in small_runs.items():
        series = read_csv(os.path.join(out, 'series.csv'))[5:]
        mean = sum(float(r['normalStress']) for r in series) / len(series)
        assert abs(mean / 1e5 - 1) < 0.15, (setup, mean)
        assert max(abs(float(r['dilatancy'])) for r in series) > 1e-3  # the top (or the cell) moved


def test_driven_layers_move_at_plus_minus_V_with_the_material(small_run):
    params = json.load(open(os.path.join(small_run, 'params.json')))
    v = params['velocity']
    parts = {int(r['id']): r for r in read_csv(os.path.join(small_run, 'particles.csv'))}
    roles = read_csv(os.path.join(small_run, 'boundary.csv'))
    top = [int(r['id']) for r in roles if r['role'] == 'drivenTop']
    bottom = [int(r['id']) for r in roles if r['role'] == 'drivenBottom']
    assert len(top) >= 10 and len(bottom) >= 10
    assert all(float(parts[i]['vx']) == pytest.approx(v, rel=1e-8) for i in top)
    assert all(float(parts[i]['vx']) == pytest.approx(-v, rel=1e-8) and float(parts[i]['vy']) == 0 for i in bottom)
    assert len({float(parts[i]['vy']) for i in top}) == 1  # the top moves rigidly (servo)
    # the layers span twice the box width (their images) and moved with the material, never re-wrapped
    w = params['width0']
    xs = [float(parts[i]['x']) for i in top]
    shift = v * params['steps'] * params['dt']
    assert max(xs) - min(xs) > 1.8 * w
    assert min(xs) == pytest.approx(-0.5 * w + shift, abs=0.1 * w) and max(xs) == pytest.approx(1.5 * w + shift, abs=0.1 * w)
    # the weakly periodic sides are disjoint from the driven layers
    sides = {int(r['id']) for r in roles if r['role'] in ('weakLeft', 'weakRight')}
    assert sides and not sides & (set(top) | set(bottom))


def test_layers_rewrap_modulo_twice_the_width_and_only_they_do():
    comp = packing.compact_periodic(100, seed=2, verbose=False)
    d = shear_box.build('walls', comp['ids'], comp, 10.0, normal_stress=None)
    w, xc = d.width, d.xc
    top, bottom = d.top[0], d.bottom[0]
    O.bodies[top].state.pos = (xc + w + 1e-7, O.bodies[top].state.pos[1], 0)
    O.bodies[bottom].state.pos = (xc - w - 1e-7, O.bodies[bottom].state.pos[1], 0)
    free_before = [tuple(O.bodies[i].state.pos) for i in d.free]
    d.wrap()
    assert O.bodies[top].state.pos[0] == pytest.approx(xc - w + 1e-7, abs=1e-12)
    assert O.bodies[bottom].state.pos[0] == pytest.approx(xc + w - 1e-7, abs=1e-12)
    assert d.wraps == 2 and [tuple(O.bodies[i].state.pos) for i in d.free] == free_before
    O.step()
    assert O.bodies[top].state.vel[0] == pytest.approx(d.velocity) and O.bodies[bottom].state.vel[0] == pytest.approx(-d.velocity)
    assert len(d.walls) == 2 and not set(d.walls) & set(d.free)
    O.run(200, True)  # the re-wrapped disks enter no free disk's space: no large overlap appears
    free = set(d.free)
    worst = max((i.geom.penetrationDepth for i in O.interactions if i.isReal and {i.id1, i.id2} & free), default=0)
    assert worst < 0.05 * 2e-3


def test_weak_periodic_mismatch_decays_and_width_is_held(tmp_path):
    out = run_box(str(tmp_path), 'strain=0.02', 'sideKick=2.0')  # right side kicked by 2 V after identification
    series = read_csv(os.path.join(out, 'series.csv'))
    m = [float(r['mismatchOverV']) for r in series]
    assert m[0] > 1 and max(m[len(m) // 2:]) < 0.5 * m[0]
    w = [float(r['width']) for r in series]
    assert max(abs(x / w[0] - 1) for x in w) < 0.01  # positionStiffness on: width within 1 %


def test_comparison_script_on_the_small_runs(small_runs, tmp_path, drawn):
    from dem import comparison, shear_comparison  # what studies/compare_shear.py calls
    table = shear_comparison.write_comparison(list(small_runs.values()), 0.05, 0.1, str(tmp_path))
    got = set(zip(table.quantity, table.setup.astype(str)))
    for q in ('stressRatio', 'dilatancy', 'solidFraction', 'shearRateRatio'):
        for s in ('weakPeriodic', 'periodicCell', 'walls'):
            assert (q, s) in got, (q, s)
    assert ('sideMismatchOverV', 'weakPeriodic') in got and ('sideMismatchOverV', 'walls') not in got
    ref = table[table.setup.astype(str) == 'periodicCell']
    assert ref.diffToCellPercent.isna().all()
    weak = table[(table.setup.astype(str) == 'weakPeriodic') & (table.quantity == 'stressRatio')].iloc[0]
    cell = ref[ref.quantity == 'stressRatio'].iloc[0]
    assert weak.diffToCellPercent == pytest.approx(100 * (weak['mean'] - cell['mean']) / abs(cell['mean']))
    assert (table.runs == 1).all() and table.stderr.isna().all()  # one run per group: no error across seeds
    text = open(os.path.join(str(tmp_path), 'comparison.txt')).read()
    assert 'N = 200' in text and 'strain 0.05-0.1' in text
    for f in ('compare-series.png', 'compare-profile.png'):
        assert_saved_as_drawn(os.path.join(str(tmp_path), f), drawn[f])
    import numpy as np
    import pandas as pd
    ratio, dilatancy = drawn['compare-series.png'].axes[:2]
    assert len(dilatancy.get_lines()) == len(small_runs)
    for out, line in zip(small_runs.values(), dilatancy.get_lines()):  # one curve per run, its recorded dilatancy
        series = pd.read_csv(os.path.join(out, 'series.csv'), comment='#')
        assert np.array_equal(line.get_xdata(), series.strain) and np.array_equal(line.get_ydata(), series.dilatancy), out
    written = pd.read_csv(os.path.join(str(tmp_path), 'comparison.csv'))
    assert list(written.columns) == list(table.columns) and len(written) == len(table)
    with pytest.raises(ValueError, match='reaches strain'):
        comparison.compare(list(small_runs.values()), 0.05, 1.0)
    # the script says so in one line, no traceback
    r = subprocess.run(['/usr/bin/python3.11', os.path.join(ROOT, 'studies', 'compare_shear.py'), '--from', '0.05', '--to',
                        '1.0', '--out', str(tmp_path)] + list(small_runs.values()), capture_output=True, text=True,
                       timeout=120, stdin=subprocess.DEVNULL, env=dict(os.environ, PYTHONPATH=os.path.join(ROOT, 'studies')))
    assert r.returncode == 1 and 'reaches strain' in r.stderr and 'Traceback' not in r.stderr, r.stderr


def _fake_run(folder, setup, level, noise, rng, n=400):
    """A run folder whose series has the window mean `level` plus a run-to-run offset of known spread."""
    import numpy as np
    os.makedirs(folder)
    strain = np.linspace(0, 1, 101)
    offset = noise * rng.standard_normal()
    with open(os.path.join(folder, 'series.csv'), 'w') as f:
        f.write('# fake\nstrain,stressRatio,normalStress,dilatancy,solidFraction,nLost,mismatchOverV,sideDifferenceOverV\n')
        for g in strain:
            f.write('%g,%.12g,1e5,0.01,0.8,0,0,0\n' % (g, level + offset + 0.01 * np.sin(40 * g)))
    with open(os.path.join(folder, 'profile.csv'), 'w') as f:
        f.write('strain,yOverH,vxOverV\n' + ''.join('%g,%g,%g\n' % (g, y, 2 * y - 1) for g in strain[::10] for y in (0.3, 0.5, 0.7)))
    json.dump(dict(setup=setup, variant=setup, nParticles=n, cpuSecondsPerStrain=1.0), open(os.path.join(folder, 'params.json'), 'w'))
    return level + offset + float(np.mean(0.01 * np.sin(40 * strain[(strain >= 0.2) & (strain <= 1.0)])))


def test_comparison_statistics_on_runs_of_known_spread(tmp_path):
    """The mean and standard error of a group are taken across its runs (seeds)."""
    import numpy as np
    from dem import comparison
    rng = np.random.default_rng(5)
    truth = {}
    for setup, level in (('periodicCell', 0.30), ('weakContact', 0.33)):
        truth[setup] = [_fake_run(str(tmp_path / ('%s-%d' % (setup, k))), setup, level, 0.02, rng) for k in range(6)]
    runs = [str(tmp_path / name) for name in sorted(os.listdir(str(tmp_path)))]
    table, _, _ = comparison.compare(runs, 0.2, 1.0)
    for setup, v in truth.items():
        row = table[(table.quantity == 'stressRatio') & (table.setup.astype(str) == setup)].iloc[0]
        assert row['mean'] == pytest.approx(np.mean(v), rel=1e-9)
        assert row.stderr == pytest.approx(np.std(v, ddof=1) / np.sqrt(6), rel=1e-6)
        assert row.runs == 6
    weak = table[(table.quantity == 'stressRatio') & (table.setup.astype(str) == 'weakContact')].iloc[0]
    m0, m1 = np.mean(truth['periodicCell']), np.mean(truth['weakContact'])
    assert weak.diffToCellPercent == pytest.approx(100 * (m1 - m0) / m0, rel=1e-9)


def test_figures_from_recorded_data(small_run, drawn):
    import numpy as np
    import pandas as pd
    from dem.plots import shear_box as shear_box_figures  # what studies/fig_shear_box.py draws
    written = shear_box_figures.figures(small_run)
    assert {os.path.basename(p) for p in written} >= {'fig6a.png', 'fig6b.png', 'series.png', 'vortices.png', 'profile.png'}
    for p in written:
        assert_saved_as_drawn(p, drawn[p])
    # what the figures show is what the run recorded: series.csv against strain, the late velocity profile
    series = pd.read_csv(os.path.join(small_run, 'series.csv'), comment='#')
    ratio, normal, dilatancy, mismatch = drawn['series.png'].axes
    for ax, col in ((ratio, 'stressRatio'), (normal, 'normalStress'), (dilatancy, 'dilatancy'), (mismatch, 'mismatchOverV')):
        (line,) = ax.get_lines()
        assert np.array_equal(line.get_xdata(), series.strain) and np.array_equal(line.get_ydata(), series[col]), col
    assert mismatch.get_yscale() == 'log'
    count = drawn['vortices.png'].axes[0].get_lines()[0]
    assert np.array_equal(count.get_ydata(), series.nVortices)
    profile = pd.read_csv(os.path.join(small_run, 'profile.csv'), comment='#')
    late = profile[profile.strain >= 0.5 * profile.strain.max()].groupby('yOverH').vxOverV.mean()
    measured = drawn['profile.png'].axes[0].get_lines()[0]
    x, y = (np.asarray(v, float) for v in measured.get_data())  # errorbar keeps its data as objects
    assert np.allclose(x, late.values) and np.allclose(y, late.index)
    assert late.iloc[0] < 0 < late.iloc[-1]  # the bottom layer moves at -V, the top one at +V


def test_bad_parameters_raise_clear_errors(tmp_path):
    cases = (('setup=cell', 'setup must be one of'), ('strain=0', 'strain must be > 0'),
             ('nParticles=1.5', 'an integer is expected'), ('foo=1', 'unknown parameter'),
             ('servoGain=2', 'servoGain must be in'), ('fallback=mostRight', 'fallback none or the other'),
             ('layerDepthInRadii=0', 'layerDepthInRadii must be > 0'))
    runs = run_shear_box_scripts([tmp_path / str(k), 'nParticles=50', arg] for k, (arg, _) in enumerate(cases))
    for (arg, message), r in zip(cases, runs):
        assert message in r.stdout + r.stderr, (arg, r.stdout[-2000:] + r.stderr[-2000:])
        assert 'compacting' not in r.stdout, arg  # rejected before anything runs


def test_identifier_splits_the_box_contour_by_the_driven_layers():
    """segmentMode='drivenLayers': the sides are the contour runs between the contacts with the two layers."""
    comp = packing.compact_periodic(100, seed=2, verbose=False)
    d = shear_box.build('weakPeriodic', comp['ids'], comp, 10.0, normal_stress=None)
    O.step()
    bi, wp = shear_box.engine('boundary'), shear_box.engine('weak')
    assert bi.status == 'ok' and len(bi.left) >= 3 and len(bi.right) >= 3
    touching = lambda i, layer: any(set((it.id1, it.id2)) & layer for it in O.interactions.withBody(i) if it.isReal)
    top, bottom = set(d.top), set(d.bottom)
    assert bi.top and all(touching(i, top) for i in bi.top) and all(touching(i, bottom) for i in bi.bottom)
    assert not (set(bi.left) | set(bi.right)) & (set(bi.top) | set(bi.bottom))
    xs = lambda ids: sum(O.bodies[i].state.pos[0] for i in ids) / len(ids)
    assert xs(bi.left) < 0.3 * d.width and xs(bi.right) > 0.7 * d.width
    assert wp.identifier is bi and wp.nLeft == len(bi.left) and wp.nRight == len(bi.right)
    assert not any(e.label in ('driver', 'wrap') for e in O.engines)  # no Python per identification
    with pytest.raises(ValueError, match='disjoint'):
        bi.bottomMask = bi.topMask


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


def test_a_run_stopped_from_inside_a_step_returns_only_after_the_step():
    """compact_periodic ends its run from a PyRunner. O.pause() there lets O.run(n, True) return while the
    step's later engines still run (CI once lost the box's engines that way); stop_after_this_step does not."""
    import time
    import __main__
    O.reset()
    O.bodies.append(utils.sphere((0, 0, 0), 1e-3))
    O.dt = 1e-6

    def stop_at(k, how):
        if O.iter == k:
            how()
    __main__._stop_at, __main__._time = stop_at, time
    for how, label in ((shear_box.stop_after_this_step, 'shear_box.stop_after_this_step'), (O.pause, 'O.pause')):
        __main__._how = how
        O.engines = [ForceResetter(), PyRunner(command='_stop_at(%d, _how)' % (O.iter + 5), iterPeriod=1),
                     PyRunner(command='_time.sleep(0.5 if O.iter == %d else 0)' % (O.iter + 5), iterPeriod=1),
                     NewtonIntegrator()]  # the step that stops sleeps 0.5 s: the race holds on a loaded machine too
        start = O.iter
        if label == 'O.pause':  # the race, made certain by the sleeping engine after the stop
            with pytest.raises(RuntimeError, match='inside a step'):
                shear_box.run_to_stop(100)
            deadline = time.time() + 5
            while O.subStep != -1 and time.time() < deadline:
                time.sleep(0.01)  # let the abandoned step finish before the next test
        else:
            shear_box.run_to_stop(100)
            assert O.iter == start + 6 and O.subStep == -1, label


def _write_packing(path, rows, header='x,y,r'):
    with open(path, 'w') as f:
        f.write(header + '\n' + ''.join(','.join('%r' % v for v in row) + '\n' for row in rows))
    return str(path)


def test_a_box_runs_from_a_packing_of_ones_own(tmp_path):
    """packing=FILE.csv: the box starts from the file's disks; the period is the one at which its sides' images touch."""
    import numpy as np
    comp = packing.compact_periodic(150, seed=6, verbose=False)
    rows = [(O.cell.wrap(O.bodies[i].state.pos)[0] + 0.3, O.cell.wrap(O.bodies[i].state.pos)[1] - 0.2, O.bodies[i].shape.radius)
            for i in comp['ids']]
    pack = _write_packing(tmp_path / 'pack.csv', rows)
    x, y, r = (np.array(c) for c in zip(*rows))
    period = packing.touching_period(x, y, r)
    assert comp['width'] * 0.98 < period < comp['width'] * 1.05  # close to the cell it was cut from
    out = run_box(str(tmp_path / 'run'), 'packing=%s' % pack, 'strain=0.1', 'nParticles=400')
    params = json.load(open(os.path.join(out, 'params.json')))
    assert params['nParticles'] == 150 and params['width0'] == pytest.approx(period, rel=1e-9)
    series = read_csv(os.path.join(out, 'series.csv'))
    assert all(int(r['nLost']) == 0 for r in series) and int(series[-1]['nSeamContacts']) > 0
    assert float(series[-1]['width']) == pytest.approx(period, rel=1e-8)  # written with 9 digits


def test_a_packing_that_cannot_be_used_fails_before_anything_runs(tmp_path):
    good = [(0.002 * (k % 10), 0.002 * (k // 10), 0.001) for k in range(60)]
    cases = [('few.csv', good[:20], 'x,y,r', '20 disks, at least 50'),
             ('nan.csv', good[:59] + [(float('nan'), 0.0, 0.001)], 'x,y,r', 'NaN or infinite'),
             ('cols.csv', good, 'x,y,radius', 'needs the columns x, y, r'),
             ('3d.csv', [row + (0.001 * k,) for k, row in enumerate(good)], 'x,y,r,z', 'not 2D'),
             ('neg.csv', good[:59] + [(0.5, 0.5, -0.001)], 'x,y,r', 'radius <= 0')]
    paths = [_write_packing(tmp_path / name, rows, header) for name, rows, header, _ in cases]
    runs = run_shear_box_scripts([tmp_path / ('out-' + name), 'packing=%s' % path] for (name, *_), path in zip(cases, paths))
    for (name, _, _, message), r in zip(cases, runs):
        assert r.returncode != 0 and message in r.stdout + r.stderr, (name, r.stdout[-1500:] + r.stderr[-1500:])
        assert 'compacting' not in r.stdout and 'disks from' not in r.stdout, name
    with pytest.raises(ValueError, match='cannot be read'):
        packing.read_packing(str(tmp_path / 'missing.csv'))


def test_the_run_script_imports_without_running_and_checks_its_parameters(tmp_path):
    import run_shear_box  # importing runs nothing
    assert callable(run_shear_box.main) and len(O.bodies) == 0
    with pytest.raises(ValueError, match='setup must be one of'):
        run_shear_box.main(['run_shear_box.py', str(tmp_path), 'setup=nope'])
    with pytest.raises(ValueError, match='unknown parameter'):
        run_shear_box.main(['run_shear_box.py', str(tmp_path), 'colour=red'])
    assert len(O.bodies) == 0  # refused before anything was built


def _checkpoint_stages(out):
    """{step: stage} of the complete checkpoints in `out` ('compacted' or 'shear'; one being replaced is left out)."""
    import pickle
    stages = {}
    for f in os.listdir(out) if os.path.isdir(out) else []:
        if f.startswith('checkpoint-') and f.endswith('.pickle'):
            try:
                with open(os.path.join(out, f), 'rb') as fh:
                    stages[int(f[len('checkpoint-'):-len('.pickle')])] = pickle.load(fh)['stage']
            except (OSError, EOFError, pickle.UnpicklingError):
                pass
    return stages


@pytest.mark.parametrize('killed_in, args', [
    ('shear', ['setup=weakPeriodic', 'strain=0.4']), ('shear', ['setup=periodicCell', 'strain=2']),  # shears of 1 to 8 s
    ('consolidation', ['setup=weakPeriodic', "coupling='velocity'", 'strain=0.05'])])  # 31 401 steps of consolidation
def test_a_killed_run_resumes_from_its_checkpoint(tmp_path, killed_in, args):
    """SHEAR_BOX_CHECKPOINT_SECONDS=0.2: the run saves a checkpoint once compacted, when its shear starts and every
    0.2 s after; killed mid-shear (after a checkpoint later than the shear's start) or while consolidating (after
    the compaction's) and started again with the same parameters, it resumes from the latest one (no compaction
    again), ends at its strain with its frames in order, says where it resumed, and leaves no checkpoint behind."""
    import signal
    import time
    out = str(tmp_path / 'run')
    args = [os.path.join(ROOT, 'scripts', 'yade-ext'), '-n', '-x', os.path.join(ROOT, 'studies', 'run_shear_box.py'), out,
            'nParticles=200', 'records=20'] + args
    strain = float([a for a in args if a.startswith('strain=')][0].split('=')[1])
    env = dict(os.environ, SHEAR_BOX_CHECKPOINT_SECONDS='0.2')  # a shear here takes 1 s on a fast machine
    first = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=env,
                             stdin=subprocess.DEVNULL, start_new_session=True)

    deadline, shears = time.time() + 300, set()  # the steps of the shear's checkpoints seen so far
    while time.time() < deadline and first.poll() is None:
        stages = _checkpoint_stages(out)
        shears |= {k for k, v in stages.items() if v == 'shear'}
        # shear: a checkpoint later than the one at the shear's start; consolidation: the compaction's
        if len(shears) >= 2 if killed_in == 'shear' else 'compacted' in stages.values():
            break
        time.sleep(0.02)
    assert first.poll() is None, first.communicate()[0][-3000:]
    os.killpg(first.pid, signal.SIGKILL)
    log1 = first.communicate()[0]
    assert 'checkpoint at step' in log1 and 'done in' not in log1, log1[-3000:]
    assert not os.path.exists(os.path.join(out, 'params.json'))
    stages = _checkpoint_stages(out)
    kept = max(stages)  # the latest, which the run resumes from
    assert stages[kept] == ('compacted' if killed_in == 'consolidation' else 'shear'), log1[-3000:]
    r = subprocess.run(args, capture_output=True, text=True, env=env, timeout=600, stdin=subprocess.DEVNULL)
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    assert 'resumed from the checkpoint at step %d' % kept in r.stdout and 'compacting' not in r.stdout, r.stdout[-3000:]
    params = json.load(open(os.path.join(out, 'params.json')))
    assert params['resumedAt'] == [kept] and kept > 0
    if killed_in == 'consolidation':  # resumed at the compaction's end
        assert kept == params['compaction']['iters'] and params['consolidation']['steps'] > 0
    series = read_csv(os.path.join(out, 'series.csv'))
    iters = [int(s['iter']) for s in series]
    assert iters == sorted(set(iters)) and len(series) >= 20  # in order, none twice
    assert float(series[-1]['strain']) == pytest.approx(strain, abs=0.01)
    assert not [f for f in os.listdir(out) if f.startswith('checkpoint-')]

"""The studies: the referee, the sweep runner (resume, Dask, SLURM) and each study at its quick size."""
import fnmatch
import math
import os
import re
import signal
import subprocess
import time

import numpy as np
import pandas as pd
import pytest

from conftest import ROOT, assert_saved_as_drawn
from dem import referee
from dem import sweep

JOB = os.path.join(ROOT, 'tests', 'yade', 'sweep_job.py')


def hexagon(rings=3, radius=0.99):
    pts = [(2 * (i + 0.5 * j), math.sqrt(3) * j) for i in range(-rings, rings + 1) for j in range(-rings, rings + 1)
           if abs(i + j) <= rings]
    x, y = np.array(pts).T
    return x, y, np.full(len(x), radius)


def test_referee_finds_the_outer_ring_of_a_hexagonal_patch_counter_clockwise():
    x, y, r = hexagon()
    b = referee.true_boundary(x, y, r, 0.1)
    ring = {k for k in range(len(x)) if math.hypot(x[k], y[k]) > 4.5}
    assert set(b) == ring and len(b) == len(ring) == 18
    assert b[0] == int(np.argmin(x - r))
    assert 0.5 * np.sum(x[b] * np.roll(y[b], -1) - np.roll(x[b], -1) * y[b]) > 0  # counter-clockwise


def test_referee_tolerance_decides_whether_the_probe_passes_a_gap():
    # gap between neighbours 0.02; a probe of diameter 0.01 enters every gap: each disk is alone, and the
    # largest "group" is the left-most disk; with 0.03 the patch is one group again
    x, y, r = hexagon()
    assert referee.true_boundary(x, y, r, 0.01) == [int(np.argmin(x - r))]
    assert len(referee.true_boundary(x, y, r, 0.03)) == 18
    # remove the ring disk at (6, 0): a notch 2.02 wide opens onto the inner disk at (4, 0); a probe of
    # diameter 0.1 reaches that disk, one of diameter 2.5 cannot enter the notch
    keep = ~(np.isclose(x, 6) & np.isclose(y, 0))
    xs, ys, rs = x[keep], y[keep], r[keep]
    inner = int(np.nonzero(np.isclose(xs, 4) & np.isclose(ys, 0))[0][0])
    assert inner in referee.true_boundary(xs, ys, rs, 0.1)
    assert inner not in referee.true_boundary(xs, ys, rs, 2.5)


def test_referee_goes_out_and_back_along_a_dangling_chain():
    x, y, r = hexagon()
    k = int(np.argmin(x))
    xs = np.concatenate([x, x[k] - 2 * np.arange(1, 4)])
    ys = np.concatenate([y, np.full(3, y[k])])
    b = referee.true_boundary(xs, ys, np.full(len(xs), 0.99), 0.1)
    n = len(x)
    assert b[0] == n + 2 and b[:3] == [n + 2, n + 1, n] and b[-2:] == [n, n + 1]  # tip first, back at the end
    assert len(b) == 18 + 3 + 2 + 1  # ring, chain out, chain back, the base disk met twice


def test_referee_score_and_bad_input():
    truth = [1, 2, 3, 4, 5]
    assert referee.score([3, 4, 5, 1, 2], truth) == dict(found=5, missed=0, wrong=0, trueSize=5, order=1.0)
    s = referee.score([1, 2, 9, 4, 5], truth)
    assert (s['missed'], s['wrong'], s['order']) == (1, 1, 0.8)
    with pytest.raises(ValueError):
        referee.true_boundary([0, 1], [0], [1, 1], 0.1)
    with pytest.raises(ValueError):
        referee.true_boundary([0], [0], [-1], 0.1)
    with pytest.raises(ValueError):
        referee.true_boundary([0], [0], [1], -0.1)


def write_table(path, rows):
    with open(path, 'w') as f:
        f.write('description value sleep fail\n')
        for name, value, sleep, fail in rows:
            f.write('%s %g %g %d\n' % (name, value, sleep, fail))
    return path


def test_sweep_reads_yade_batch_tables_and_rejects_bad_ones(tmp_path):
    t = tmp_path / 't.table'
    t.write_text("# a comment\nvalue  setup   description\n1  'walls'  first\n2.5 'cell' second  # trailing\n")
    assert sweep.read_table(str(t)) == [('first', {'value': 1, 'setup': 'walls'}), ('second', {'value': 2.5, 'setup': 'cell'})]
    t.write_text("value tolerances label\n1 '0.1,0.5' 'a#b'  # a comment\n")
    assert sweep.read_table(str(t)) == [("value=1_tolerances=0.1_0.5_label=a_b", {'value': 1, 'tolerances': '0.1,0.5', 'label': 'a#b'})]
    t.write_text("value setup\n1 walls\n")
    with pytest.raises(ValueError, match='quote strings'):
        sweep.read_table(str(t))
    t.write_text("value\n1\n1\n")
    with pytest.raises(ValueError, match='two runs are named'):
        sweep.read_table(str(t))


def test_a_run_done_with_other_parameters_is_run_again(tmp_path):
    out = str(tmp_path / 'out')
    sweep.sweep(write_table(str(tmp_path / 'a.table'), [('x', 1, 0, 0)]), JOB, out, jobs=1, verbose=False)
    assert open(os.path.join(out, 'x', 'result.txt')).read().strip() == '2'
    res = sweep.sweep(write_table(str(tmp_path / 'b.table'), [('x', 5, 0, 0)]), JOB, out, jobs=1, verbose=False)
    assert list(res) == ['x'] and open(os.path.join(out, 'x', 'result.txt')).read().strip() == '10'
    assert sweep.sweep(str(tmp_path / 'b.table'), JOB, out, jobs=1, verbose=False) == {}  # now it is done


def test_killed_sweep_resumes_without_repeats_or_lost_rows(tmp_path):
    table = write_table(str(tmp_path / 'jobs.table'), [('a', 1, 0, 0), ('b', 2, 4, 0), ('c', 3, 0, 0), ('d', 4, 0, 1)])
    out = str(tmp_path / 'out')
    cmd = ['/usr/bin/python3.11', os.path.join(ROOT, 'studies', 'dem', 'sweep.py'), table, JOB, '--out', out, '--jobs', '1']
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, start_new_session=True)
    deadline = time.time() + 120
    while not os.path.exists(os.path.join(out, 'a', 'DONE')) and time.time() < deadline:
        time.sleep(0.2)
    starts = os.path.join(out, 'starts.log')
    while 'b' not in (open(starts).read().split() if os.path.exists(starts) else []) and time.time() < deadline:
        time.sleep(0.1)  # wait until b has started (it then sleeps 4 s)
    os.killpg(p.pid, signal.SIGKILL)
    p.wait()
    assert os.path.exists(os.path.join(out, 'a', 'DONE')) and not os.path.exists(os.path.join(out, 'b', 'DONE'))
    stamp = os.path.getmtime(os.path.join(out, 'a', 'DONE'))
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    assert r.returncode == 1 and '1 already done' in r.stdout  # d fails on purpose
    assert os.path.getmtime(os.path.join(out, 'a', 'DONE')) == stamp
    starts = open(os.path.join(out, 'starts.log')).read().split()
    assert starts.count('a') == 1 and starts.count('c') == 1 and starts.count('b') == 2  # b was killed once
    runs = pd.read_csv(os.path.join(out, 'runs.csv'))
    assert sorted(runs.name) == ['a', 'b', 'c', 'd'] and os.path.exists(os.path.join(out, 'd', 'FAILED'))
    assert dict(zip(runs.name, runs.status)) == {'a': 'done', 'b': 'done', 'c': 'done', 'd': 'failed'}
    assert open(os.path.join(out, 'c', 'result.txt')).read().strip() == '6'
    assert 'about' in r.stdout and 'left' in r.stdout  # progress with the time left
    assert '| RuntimeError: failing on request' in r.stdout  # a failed run's reason is printed, not only its path


def test_sweep_on_a_local_dask_cluster(tmp_path):
    table = write_table(str(tmp_path / 'jobs.table'), [('x%d' % k, k, 0, 0) for k in range(4)])
    out = str(tmp_path / 'out')
    res = sweep.sweep(table, JOB, out, jobs=2, backend='dask', verbose=False)
    assert sorted(res) == ['x0', 'x1', 'x2', 'x3'] and all(rc == 0 for rc, _ in res.values())
    assert [open(os.path.join(out, 'x%d' % k, 'result.txt')).read().strip() for k in range(4)] == ['0', '2', '4', '6']
    assert (pd.read_csv(os.path.join(out, 'runs.csv')).status == 'done').all()


def test_sweep_writes_a_slurm_array_whose_tasks_run_one_line(tmp_path):
    table = write_table(str(tmp_path / 'jobs.table'), [('p', 1, 0, 0), ('q', 2, 0, 0), ('s', 3, 0, 0)])
    out = str(tmp_path / 'out')
    sweep.sweep(table, JOB, out, backend='slurm', verbose=False)
    script = open(os.path.join(out, 'slurm-array.sh')).read()
    assert '#SBATCH --array=0-2' in script and '--only "${SLURM_ARRAY_TASK_ID' in script
    r = subprocess.run(['bash', os.path.join(out, 'slurm-array.sh')], env=dict(os.environ, SLURM_ARRAY_TASK_ID='1'),
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stdout + r.stderr
    assert os.path.exists(os.path.join(out, 'q', 'DONE')) and not os.path.exists(os.path.join(out, 'p'))
    r = subprocess.run(['bash', os.path.join(out, 'slurm-array.sh')], env={k: v for k, v in os.environ.items() if k != 'SLURM_ARRAY_TASK_ID'},
                       capture_output=True, text=True, timeout=60)
    assert r.returncode != 0 and 'not in a SLURM array' in r.stderr


def test_boundary_sweep_script_agrees_with_the_referee_on_a_dense_packing(tmp_path):
    r = subprocess.run([os.path.join(ROOT, 'scripts', 'yade-ext'), '-n', '-x', os.path.join(ROOT, 'studies', 'boundary_sweep.py'),
                        str(tmp_path), 'scene=dense', 'nParticles=120', "tolerances='0.1,0.3'"],
                       capture_output=True, text=True, timeout=300, stdin=subprocess.DEVNULL)
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    res = pd.read_csv(os.path.join(str(tmp_path), 'results.csv'))
    assert len(res) == 2 * 4 and set(res.setting) == {'mostRight', 'smallestDeviation', 'mostRight+smallestDeviation',
                                                        'smallestDeviation+mostRight'}
    mr = res[res.setting == 'mostRight']
    assert (mr.status == 'ok').all() and (mr.exact == 1).all() and (mr.order == 1).all()  # engine and referee agree
    c = pd.read_csv(os.path.join(str(tmp_path), 'contours.csv'))
    assert {'referee', 'mostRight'} <= set(c.setting)


def test_boundary_study_quick(tmp_path, drawn):
    from dem import boundary_study
    from dem.plots.boundary_study import SETTING_ORDER
    assert boundary_study.run(str(tmp_path), quick=True) == 0
    summary = pd.read_csv(os.path.join(str(tmp_path), 'boundary-summary.csv'))
    assert {'setting', 'tolInRadii', 'failureRate', 'exactRate', 'missedPerRun', 'wrongPerRun', 'order'} <= set(summary)
    rate = summary.groupby('setting').failureRate.mean()
    assert rate['smallestDeviation'] > rate['mostRight']  # what the sweep found; a pair is never worse than its primary
    assert rate['mostRight+smallestDeviation'] <= rate['mostRight'] and rate['smallestDeviation+mostRight'] <= rate['smallestDeviation']
    table = pd.read_csv(os.path.join(str(tmp_path), 'boundary-sweep.csv'))
    assert set(table.scene) == {'dense', 'loose', 'eroded', 'dangling', 'sheared'}
    for f in ('failure-rate.png', 'accuracy.png', 'fig3-large-tolerance.png', 'fig4-dangling.png'):
        assert_saved_as_drawn(os.path.join(str(tmp_path), f), drawn[f])
    # the charts: one panel per scene, one line per setting, drawn from boundary-sweep.csv
    for f, col in (('failure-rate.png', 'ok'), ('accuracy.png', 'exact')):
        panels = [ax for ax in drawn[f].axes if ax.get_title()]
        assert [ax.get_title() for ax in panels] == sorted(table.scene.unique()), f
        for ax in panels:
            lines = {l.get_label(): l for l in ax.get_lines()}
            assert set(lines) == set(SETTING_ORDER), (f, ax.get_title())
            for setting, line in lines.items():
                want = table[(table.scene == ax.get_title()) & (table.setting == setting)].groupby('tolInRadii')[col].mean()
                assert np.allclose(line.get_xdata(), want.index), (f, setting)
                assert np.allclose(line.get_ydata(), 1 - want.values if col == 'ok' else want.values), (f, setting)
    # Fig. 4: the failed walk on a dangling scene beside the pair that recovers, each over the referee's contour
    left, right = [ax for ax in drawn['fig4-dangling.png'].axes if ax.get_title()]
    assert left.get_title().startswith('Fig. 4 reproduced: dangling-') and right.get_title().startswith('same scene, ')
    assert 'mostRight+smallestDeviation' in right.get_title() or 'smallestDeviation+mostRight' in right.get_title()
    for ax in (left, right, drawn['fig3-large-tolerance.png'].axes[0]):
        referee = [l for l in ax.get_lines() if l.get_label().startswith('referee (')]
        assert len(referee) == 1, ax.get_title()
        x, y = referee[0].get_xdata(), referee[0].get_ydata()
        n = int(referee[0].get_label().split('(')[1].split()[0])
        assert n >= 3 and len(x) >= n + 1 and (x[0], y[0]) == (x[-1], y[-1]), ax.get_title()  # closed, through every disk


REPRODUCE = os.path.join(ROOT, 'scripts', 'reproduce')


@pytest.fixture(scope='module')
def stability_quick(tmp_path_factory):
    """The boundary-stability study at its quick size, rebuilt once by scripts/reproduce into an empty folder:
    (the finished process, the study's folder). Its own test and reproduce's test read the same run."""
    out = tmp_path_factory.mktemp('reproduce') / 'results'
    r = subprocess.run([REPRODUCE, '--quick', '--out', str(out), 'boundary-stability'], capture_output=True,
                       text=True, timeout=900, stdin=subprocess.DEVNULL)
    return r, out / 'boundary-stability'


def test_stability_study_quick(stability_quick, drawn):
    from dem.plots import stability
    r, folder = stability_quick
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    t = pd.read_csv(str(folder / 'stability.csv')).fillna({'identicalTo': ''}).set_index('run')
    assert len(t) == 15
    done = t[t.outcome == 'completed']
    assert len(done) >= 4 and (done.maxLost == 0).all()
    sd = t[t.setting == 'smallestDeviation']  # pure smallestDeviation cannot start a box (what the study found)
    assert len(sd) == 3 and sd.outcome.str.startswith('aborted at start: the first boundary identification failed').all()
    # every primary failure of smallestDeviation+mostRight is rescued by the fallback, whose contours are
    # mostRight's: the run is the mostRight run to the last digit, and the table says so
    pair = t.loc['smallestDeviation+mostRight-t0.3']
    assert pair.primaryFailures == pair.identifications > 0 and pair.action_fallback == pair.primaryFailures
    assert pair.identicalTo == 'mostRight-t0.3' and t.loc['mostRight+smallestDeviation-t0.3'].identicalTo == 'mostRight-t0.3'
    assert t.loc['mostRight-t0.3'].identicalTo == ''
    # with contacts the mechanics do not depend on the contour: a boundary 16 times staler gives the same run
    # to the last digit (the layers hold every touching pair either way) ...
    stale = t.loc['mostRight-t0.3-p1600']
    assert stale.outcome == 'completed' and stale.identicalTo == 'mostRight-t0.3'
    assert stale.identifications < t.loc['mostRight-t0.3'].identifications / 8
    # ... while the paper's velocity coupling acts on the identified sides, so a stale boundary changes the run
    assert t.loc['velocity-t0.3-p100'].outcome == 'completed'
    assert t.loc['velocity-t0.3-p1600'].identicalTo == ''
    assert t.loc['velocity-t0.3-p100'].identicalTo == ''
    # the figure, drawn again from the CSV files: every completed run's series, in the table's order
    stability.figures(str(folder))
    fig = drawn['stability.png']
    assert_saved_as_drawn(str(folder / 'stability.png'), fig)
    energy, mismatch, lost, failures = fig.axes
    assert [l.get_label() for l in energy.get_lines()] == list(done.index)
    for run, e, m, n in zip(done.index, energy.get_lines(), mismatch.get_lines(), lost.get_lines()):
        series = pd.read_csv(str(folder / run / 'series.csv'), comment='#')
        assert np.array_equal(e.get_xdata(), series.strain) and np.array_equal(e.get_ydata(), series.kineticEnergy), run
        assert np.array_equal(m.get_ydata(), series.mismatchOverV, equal_nan=True), run
        assert np.array_equal(n.get_ydata(), series.nLost) and max(n.get_ydata()) == 0, run
    assert [tick.get_text() for tick in failures.get_yticklabels()] == list(done.index)
    fallbacks = sum(len(l.get_xdata()) for l in failures.get_lines() if l.get_marker() == '|')
    assert fallbacks == sum((pd.read_csv(str(folder / run / 'events.csv'), comment='#').action == 'fallback').sum()
                            for run in done.index)
    assert any('aborted at start: ' in text.get_text() for text in fig.texts)  # the title names the runs that never started


def test_speed_accuracy_quick(tmp_path, drawn):
    from dem import speed_accuracy
    assert speed_accuracy.run(str(tmp_path), quick=True) == 0
    t = pd.read_csv(os.path.join(str(tmp_path), 'speed-accuracy.csv'))
    done = t[t.outcome == 'completed']
    ref = done[done.setting == done.reference.iloc[0]].iloc[0]
    assert ref.errorPercent == 0 and ref.pareto  # the reference is exact by definition, and on the front
    assert (done.cpuSecondsPerStrain > 0).all() and done.pareto.any()
    s = done.set_index('setting')  # the cell at N = 400 beats the default box on both axes (what the study found)
    assert s.loc['cell-N400', 'errorPercent'] < s.loc['weak-default', 'errorPercent']
    fig = drawn['speed-accuracy.png']
    assert_saved_as_drawn(os.path.join(str(tmp_path), 'speed-accuracy.png'), fig)
    ax = fig.axes[0]
    # one point per completed setting, where the CSV puts it: labelled beside it, except the weak box's
    # identification settings (the same trajectories), which share one legend entry per knob; and the Pareto
    # front through its points
    from dem.plots import speed_accuracy as plots
    grouped = set(done[done.knob.isin(list(plots.IDENTIFICATION)) & done.setting.str.startswith('weak-')].setting)
    assert 'weak-default' in grouped
    points = {a.get_text(): a.xy for a in ax.texts}
    assert set(points) == set(done.setting) - grouped
    for setting, (x, y) in points.items():
        assert (x, y) == pytest.approx((s.loc[setting, 'cpuSecondsPerStrain'], s.loc[setting, 'errorPercent'])), setting
    drawn_xy = [(c.lines[0].get_xdata()[0], c.lines[0].get_ydata()[0]) for c in ax.containers]
    assert len(drawn_xy) == len(done)
    for setting in grouped:
        want_xy = (s.loc[setting, 'cpuSecondsPerStrain'], s.loc[setting, 'errorPercent'])
        assert any(xy == pytest.approx(want_xy) for xy in drawn_xy), setting
    legend = [t.get_text() for t in ax.get_legend().get_texts()]
    assert any(t.startswith('weak box N = 400, identified: iterPeriod 100') for t in legend)
    front = next(l for l in ax.get_lines() if l.get_label().startswith('Pareto front'))
    want = t[t.pareto].sort_values('cpuSecondsPerStrain')
    assert np.allclose(front.get_xdata(), want.cpuSecondsPerStrain) and np.allclose(front.get_ydata(), want.errorPercent)
    assert ax.get_xscale() == 'log'


def test_shear_comparison_quick(tmp_path, drawn):
    from dem import shear_comparison
    assert shear_comparison.run(str(tmp_path), quick=True) == 0
    folder = os.path.join(str(tmp_path), 'N200-I0.01')
    runs = [name for name, _ in sweep.read_table(os.path.join(folder, 'runs.table'))]
    assert len(runs) >= 8 and all(os.path.exists(os.path.join(folder, r, 'series.csv')) for r in runs)
    for window in ('window-0.2-0.6', 'window-0.6-1.2'):
        t = pd.read_csv(os.path.join(folder, window, 'comparison.csv'))
        assert {'weakContact', 'weakVelocity', 'periodicCell', 'walls'} <= set(t.setup)
        # two seeds each, errors across them (the velocity coupling's box may be stopped by its losses first)
        assert (t[t.setup != 'weakVelocity'].runs == 2).all()
        assert open(os.path.join(folder, window, 'comparison.txt')).read().startswith('Shear comparison over strain')
        # the science at this size (measured: contact -4 and -2 %, velocity -52 and -55 %, walls +73 and +58 %)
        q = t[t.quantity == 'stressRatio'].set_index('setup').diffToCellPercent
        assert abs(q['weakContact']) < 15, q          # contacts carry the stresses
        assert q['weakVelocity'] < -30, q             # the paper's velocity penalty cannot
        assert q['walls'] > 25, q                     # rigid walls over-constrain the layer
        lost = t[t.quantity == 'maxLost'].set_index('setup')['mean']
        assert lost['weakContact'] == 0, lost
        # the figure: every run's stress ratio (5-frame running mean) and dilatancy, the window shaded
        path = os.path.join(folder, window, 'compare-series.png')
        fig = drawn[path]
        assert_saved_as_drawn(path, fig)
        ratio, dilatancy = fig.axes[:2]
        assert len(ratio.get_lines()) == len(dilatancy.get_lines()) == len(runs)
        for run, r, d in zip(runs, ratio.get_lines(), dilatancy.get_lines()):
            s = pd.read_csv(os.path.join(folder, run, 'series.csv'), comment='#')
            assert np.allclose(d.get_xdata(), s.strain) and np.allclose(d.get_ydata(), s.dilatancy), run
            assert np.allclose(r.get_ydata(), s.stressRatio.rolling(5, min_periods=1, center=True).mean()), run
        lo, hi = (float(v) for v in window.split('-')[1:])
        shade = ratio.patches[0]
        extent = shade.get_path().get_extents(shade.get_patch_transform())
        assert (extent.x0, extent.x1) == pytest.approx((lo, hi))
    summary = pd.read_csv(os.path.join(str(tmp_path), 'summary.csv'), comment='#')
    assert set(summary.strainFrom) == {0.2, 0.6} and set(summary.nParticles) == {200}


def test_a_sweep_table_also_runs_under_yade_batch(tmp_path):
    (tmp_path / 't.table').write_text("description scene nParticles tolerances\nd80 'dense' 80 '0.1,0.5'\nl80 'loose' 80 '0.1'\n")
    r = subprocess.run([os.path.join(ROOT, 'scripts', 'yade-ext-batch'), '--job-threads=1', '--log', '@.log', 't.table',
                        os.path.join(ROOT, 'studies', 'boundary_sweep.py')], cwd=str(tmp_path), capture_output=True,
                       text=True, timeout=600, stdin=subprocess.DEVNULL)
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    for name, rows in (('d80', 8), ('l80', 4)):
        res = pd.read_csv(str(tmp_path / 'out' / 'boundary-sweep' / name / 'results.csv'))
        assert len(res) == rows and (res.nDisks <= 80).all()


def _block(path, marker):
    text = open(os.path.join(ROOT, path)).read()
    return text.split('<!-- %s -->\n' % marker)[1].split('<!-- /%s -->' % marker)[0]


def test_the_stability_table_counts_a_recut_apart_from_the_failures(tmp_path):
    import json
    import shutil
    from dem import boundary_stability
    res = os.path.join(ROOT, 'studies', 'results', 'boundary-stability')
    rows = dict(sweep.read_table(os.path.join(res, 'runs.table')))
    name = 'mostRight-t0.3'
    os.makedirs(str(tmp_path / name))
    for f in ('series.csv', 'events.csv'):
        shutil.copy(os.path.join(res, name, f), str(tmp_path / name / f))
    with open(str(tmp_path / name / 'DONE'), 'w') as f:
        json.dump(dict(seconds=1.0, params=rows[name], returncode=0), f)
    events = pd.read_csv(os.path.join(res, name, 'events.csv'), comment='#')
    assert list(events.event) == ['recut']  # the committed run re-cut once and never failed
    table = boundary_stability.collect(str(tmp_path), [(name, rows[name])])
    assert table.primaryFailures.iloc[0] == 0 and table.recuts.iloc[0] == 1
    assert not [c for c in table if c.startswith('action_recut')]


def test_the_comparison_tables_are_generated_from_the_committed_results():
    from dem import tables
    summary = tables.COMPARISON_SUMMARY
    block = _block(os.path.join('docs', 'shear-box.md'), 'comparison-table')
    assert block == tables.comparison_table(summary), 'regenerate with: python3.11 studies/comparison_table.py'
    assert block.count('\n') >= 6  # header, separator and at least two folders of two windows
    brief = _block('README.md', 'brief-comparison')
    assert brief == tables.brief_comparison(summary), 'regenerate with: python3.11 studies/comparison_table.py --brief'
    assert brief.count('\n') >= 4
    own = _block(os.path.join('docs', 'shear-box.md'), 'packing-table')
    assert own == tables.packing_table(summary), 'regenerate with: python3.11 studies/comparison_table.py --packings'
    assert own.count('\n') >= 4  # header, separator, two packings in the steady window


def test_the_main_job_measurement_was_taken_as_the_readme_says():
    """The measurement behind README.md's main-job time (dem.docnumbers.readme) comes from a clean tree on 2 cores with
    two other runs beside it (load average above 1.5)."""
    import re
    from dem.docnumbers import readme
    head = open(os.path.join(ROOT, readme.MAIN_JOB)).readline()
    load = float(re.search(r'load average before the run ([\d.]+)', head).group(1))
    assert 'work tree modified' not in head and '2 cores' in head and load > 1.5


def test_the_docs_speed_accuracy_table_is_generated_from_the_committed_results():
    from dem import speed_accuracy
    block = _block(os.path.join('docs', 'studies.md'), 'speed-accuracy-table')
    csv = os.path.join(ROOT, 'studies', 'results', 'speed-accuracy', 'speed-accuracy.csv')
    assert block == speed_accuracy.markdown(csv)


# ---------------------------------------------------------------- scripts/reproduce


def _committed(*paths):
    r = subprocess.run(['git', 'ls-files', '-z', '--'] + list(paths), cwd=ROOT, capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    return [p for p in r.stdout.split('\0') if p]


def _matches(rel, pattern):
    """A rule's output pattern (reproduce.STUDIES, relative to the study's folder) matches a path: * stays within
    one folder level."""
    a, b = rel.split('/'), pattern.split('/')
    return len(a) == len(b) and all(fnmatch.fnmatchcase(x, y) for x, y in zip(a, b))


# What the rules cover: every figure (.png) under studies/results/, and every table (.csv, .txt) at the top of a
# study's folder, except these, which are not results of a study:
NOT_RESULTS = {
    '*/runs.csv': "the sweep runner's record of a study's runs (studies/dem/sweep.py)",
    'packings/*': 'the packings the shear comparison starts from (studies/make_packings.py)',
}
# committed results that no rule lists: each needs a rule (an output of reproduce.STUDIES) or a reason above
WITHOUT_RULE = {}
# outputs a rule lists that are not committed
NOT_COMMITTED = {}
# marked blocks of README.md and docs/ that are not tables made from studies/results/
OTHER_BLOCKS = {'example*': 'code that tests run as printed'}


def test_reproduce_list_names_a_rule_for_every_committed_result_and_each_rules_outputs_are_committed():
    from dem import reproduction as reproduce
    r = subprocess.run([REPRODUCE, '--list'], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    lines = {l.split()[0]: l for l in r.stdout.splitlines() if l.strip()}
    assert list(lines) == list(reproduce.STUDIES)
    results = 'studies/results/'
    files = [f[len(results):] for f in _committed(results)]
    studies = {f.split('/')[0] for f in files}
    for name, (_, _, _, outputs) in reproduce.STUDIES.items():
        assert all(o in lines[name].split() for o in outputs), lines[name]
        for o in outputs:  # every output of a rule is a committed file
            found = any(f.startswith(name + '/') and _matches(f[len(name) + 1:], o) for f in files)
            assert found != (name + '/' + o in NOT_COMMITTED), '%s: %s%s' % (name, o, ' is committed: drop it from NOT_COMMITTED'
                                                                            if found else ' is not committed')
    assert studies - set(reproduce.STUDIES) == {'packings'}  # every other folder of results is a study's
    # every committed figure and top-level table has a rule
    covered = [f for f in files if f.endswith('.png') or (f.count('/') == 1 and f.endswith(('.csv', '.txt')))]
    assert len(covered) > 40
    unruled = [f for f in covered if not any(_matches(f, p) for p in NOT_RESULTS)
               and not any(_matches(f, f.split('/')[0] + '/' + o) for o in reproduce.STUDIES.get(f.split('/')[0], (0, 0, 0, []))[3])]
    assert {p for p in WITHOUT_RULE if any(_matches(f, p) for f in unruled)} == set(WITHOUT_RULE), 'rules now cover some of WITHOUT_RULE'
    assert [f for f in unruled if not any(_matches(f, p) for p in WITHOUT_RULE)] == [], 'committed results without a rule'
    # the docs: each marked table has a rule (reproduce.docs_tables) and each rule's block is there
    rules = {(os.path.normpath(f), marker) for f, marker, _ in reproduce.docs_tables()}
    blocks = set()
    for doc in ['README.md'] + _committed('docs/*.md'):
        text = open(os.path.join(ROOT, doc)).read()
        for marker in re.findall(r'<!-- ([\w-]+) -->\n.*?<!-- /\1 -->', text, re.S):
            if not any(fnmatch.fnmatchcase(marker, p) for p in OTHER_BLOCKS):
                blocks.add((os.path.normpath(doc), marker))
        # every committed result a doc shows is a file of the repository
        for link in re.findall(r'\]\(\.\./(studies/results/[^)]+)\)', text):
            assert link in _committed(link), (doc, link)
    assert blocks == rules and len(rules) >= 6
    bad = subprocess.run([REPRODUCE, 'no-such-study'], capture_output=True, text=True, timeout=60)
    assert bad.returncode != 0 and 'unknown study' in bad.stderr


def test_reproduce_quick_rebuilds_a_study_from_an_empty_folder(stability_quick):
    import json
    r, folder = stability_quick
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    assert sorted(p.name for p in folder.parent.iterdir()) == ['boundary-stability']  # only the study asked for
    for f in ('stability.csv', 'stability.png', 'provenance.json'):
        assert (folder / f).exists(), f
    prov = json.loads((folder / 'provenance.json').read_text())
    assert prov['returncode'] == 0 and prov['quick'] and len(prov['commit']) == 40 and prov['wallSeconds'] > 0
    assert 'boundary_stability.py' in prov['command'] and 'cores' in prov['machine']


def test_reproduce_rewrites_only_the_marked_block(tmp_path):
    from dem import reproduction as reproduce
    p = tmp_path / 'doc.md'
    p.write_text('before\n<!-- t -->\nold\n<!-- /t -->\nafter\n')
    reproduce.rewrite_block(str(p), 't', 'new\nlines\n')
    assert p.read_text() == 'before\n<!-- t -->\nnew\nlines\n<!-- /t -->\nafter\n'
    with pytest.raises(ValueError, match='no block'):
        reproduce.rewrite_block(str(p), 'absent', 'x')


def test_the_study_tier_names_tests_that_exist():
    """conftest.STUDY_TESTS marks tests by name: a renamed test would fall into the fast tier unnoticed."""
    from conftest import STUDY_TESTS
    assert sum(len(names or []) for names in STUDY_TESTS.values()) >= 8
    for file, names in STUDY_TESTS.items():
        text = open(os.path.join(ROOT, 'tests', 'yade', file)).read()
        for name in names or []:
            assert re.search(r'^def %s\(' % name, text, re.M), (file, name)


FAKE_SHEAR = r'''#!/bin/bash
# a stand-in for YADE running run_shear_box.py: $4 is the run's folder, $5 positionStiffness=...
case "$5" in
  positionStiffness=0.0) echo "RuntimeError: consolidation did not settle at 1e+05 Pa within 1300000 steps: normal stress 2.5e+04 Pa, kinetic energy 2e-06 of p x area x thickness"; exit 1 ;;
  positionStiffness=0.001) mkdir -p "$4"; printf '# header\nstrain,width,normalStress,stressRatio,mismatchOverV\n0,1.0,1e5,0.3,0.1\n0.15,1.001,9e4,0.3,0.1\n0.3,1.02,8e4,0.3,0.1\n0.45,1.03,7e4,0.3,0.1\n0.6,0.9,1e3,0.1,0.2\n' > "$4/series.csv"; exit 0 ;;
  positionStiffness=0.01) mkdir -p "$4"; printf 'strain,width,normalStress,stressRatio,mismatchOverV\n0,1.0,1e5,0.3,0.1\n0.15,1.05,9e4,0.3,0.1\n0.3,1.1,8e4,0.3,0.1\n0.55,1.3,1e3,0.1,0.2\n' > "$4/series.csv"
    echo "shear-box [weakPeriodic]: FAILED at strain 0.55: dem.health.RunStopped: 6 of 338 disks lost by strain 0.55 (more than 1 %): the box no longer holds its material; what was recorded is in $4"; exit 1 ;;
esac
echo "ImportError: $FAIL"; exit ${FAIL:+1}
'''


@pytest.mark.parametrize('fail', ['', 'something else'])
def test_width_drift_records_each_outcome_and_fails_on_an_unexplained_one(tmp_path, fail):
    fake = tmp_path / 'fake-yade'
    fake.write_text(FAKE_SHEAR if not fail else FAKE_SHEAR.replace('positionStiffness=0.01)', 'positionStiffness=never)'))
    fake.chmod(0o755)
    env = dict(os.environ, YADE_EXT_LAUNCHER=str(fake), PYTHONPATH=os.path.join(ROOT, 'studies'), FAIL=fail)
    out = tmp_path / 'wd'
    r = subprocess.run(['/usr/bin/python3.11', os.path.join(ROOT, 'studies', 'width_drift.py'), str(out), '0.6'], env=env,
                       capture_output=True, text=True, timeout=120, stdin=subprocess.DEVNULL)
    t = pd.read_csv(str(out / 'width-drift.csv'), comment='#')
    by = dict(zip(t.positionStiffness, t.outcome))
    assert by[0.0] == 'not consolidated' and t[t.positionStiffness == 0.0].normalStress.iloc[0] == 2.5e4
    assert (t[t.positionStiffness == 0.001].outcome == 'completed').sum() == 4
    assert (out / 'ps0' / 'log.txt').read_text().startswith('RuntimeError: consolidation did not settle')
    if not fail:
        assert r.returncode == 0, r.stdout + r.stderr
        stopped = t[t.positionStiffness == 0.01]
        assert list(stopped.strain) == [0.15, 0.3, 0.55] and list(stopped.widthChangePercent.round(6)) == [5.0, 10.0, 30.0]
        assert (stopped.outcome == 'stopped at strain 0.55: 6 of 338 disks lost by strain 0.55 (more than 1 %): the box no '
                'longer holds its material').all()
    else:  # a run that failed for another reason is no result: the study says so and exits 1
        assert r.returncode == 1 and by[0.01] == 'failed (rc 1)' and '1 setting(s) failed' in r.stdout
        assert (t.positionStiffness == 0.01).sum() == 1

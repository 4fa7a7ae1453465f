"""The studies: the referee, the sweep runner (resume, Dask, SLURM) and each study at its quick size."""
import math
import os
import signal
import subprocess
import time

import numpy as np
import pandas as pd
import pytest

from conftest import ROOT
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


def test_boundary_study_quick(tmp_path):
    import boundary_study
    assert boundary_study.main(['--quick', '--out', str(tmp_path)]) == 0
    summary = pd.read_csv(os.path.join(str(tmp_path), 'boundary-summary.csv'))
    assert {'setting', 'tolInRadii', 'failureRate', 'exactRate', 'missedPerRun', 'wrongPerRun', 'order'} <= set(summary)
    rate = summary.groupby('setting').failureRate.mean()
    assert rate['smallestDeviation'] > rate['mostRight']  # what the sweep found; a pair is never worse than its primary
    assert rate['mostRight+smallestDeviation'] <= rate['mostRight'] and rate['smallestDeviation+mostRight'] <= rate['smallestDeviation']
    table = pd.read_csv(os.path.join(str(tmp_path), 'boundary-sweep.csv'))
    assert set(table.scene) == {'dense', 'loose', 'eroded', 'dangling', 'sheared'}
    for f in ('failure-rate.png', 'accuracy.png', 'fig3-large-tolerance.png', 'fig4-dangling.png'):
        assert os.path.getsize(os.path.join(str(tmp_path), f)) > 20000, f


def test_stability_study_quick(tmp_path):
    import boundary_stability
    assert boundary_stability.main(['--quick', '--out', str(tmp_path)]) == 0
    t = pd.read_csv(os.path.join(str(tmp_path), 'stability.csv')).fillna({'identicalTo': ''}).set_index('run')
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
    assert os.path.getsize(os.path.join(str(tmp_path), 'stability.png')) > 20000


def test_speed_accuracy_quick(tmp_path):
    import speed_accuracy
    assert speed_accuracy.main(['--quick', '--out', str(tmp_path)]) == 0
    t = pd.read_csv(os.path.join(str(tmp_path), 'speed-accuracy.csv'))
    done = t[t.outcome == 'completed']
    ref = done[done.setting == done.reference.iloc[0]].iloc[0]
    assert ref.errorPercent == 0 and ref.pareto  # the reference is exact by definition, and on the front
    assert (done.cpuSecondsPerStrain > 0).all() and done.pareto.any()
    s = done.set_index('setting')  # the cell at N = 400 beats the default box on both axes (what the study found)
    assert s.loc['cell-N400', 'errorPercent'] < s.loc['weak-default', 'errorPercent']
    assert os.path.getsize(os.path.join(str(tmp_path), 'speed-accuracy.png')) > 20000


def test_shear_comparison_quick(tmp_path):
    import shear_comparison
    assert shear_comparison.main(['--quick', '--out', str(tmp_path)]) == 0
    folder = os.path.join(str(tmp_path), 'N200-I0.01')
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


def test_the_comparison_tables_are_generated_from_the_committed_results():
    import comparison_table
    block = _block(os.path.join('docs', 'shear-box.md'), 'comparison-table')
    assert block == comparison_table.main([]), 'regenerate with: python3.11 studies/comparison_table.py'
    assert block.count('\n') >= 6  # header, separator and at least two folders of two windows
    brief = _block('README.md', 'brief-comparison')
    assert brief == comparison_table.main(['--brief']), 'regenerate with: python3.11 studies/comparison_table.py --brief'
    assert brief.count('\n') >= 4
    own = _block(os.path.join('docs', 'shear-box.md'), 'packing-table')
    assert own == comparison_table.main(['--packings']), 'regenerate with: python3.11 studies/comparison_table.py --packings'
    assert own.count('\n') >= 4  # header, separator, two packings in the steady window


def test_the_docs_speed_accuracy_table_is_generated_from_the_committed_results():
    import speed_accuracy
    block = _block(os.path.join('docs', 'studies.md'), 'speed-accuracy-table')
    csv = os.path.join(ROOT, 'studies', 'results', 'speed-accuracy', 'speed-accuracy.csv')
    assert block == speed_accuracy.markdown(csv)


# ---------------------------------------------------------------- scripts/reproduce
REPRODUCE = os.path.join(ROOT, 'scripts', 'reproduce')


def test_reproduce_lists_every_study_with_its_outputs():
    import reproduce
    r = subprocess.run([REPRODUCE, '--list'], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    listed = [l.split()[0] for l in r.stdout.splitlines() if l.strip()]
    assert listed == list(reproduce.STUDIES)
    assert 'biaxial-localisation.png' in r.stdout and 'stability.png' in r.stdout
    bad = subprocess.run([REPRODUCE, 'no-such-study'], capture_output=True, text=True, timeout=60)
    assert bad.returncode != 0 and 'unknown study' in bad.stderr


def test_reproduce_quick_rebuilds_a_study_from_an_empty_folder(tmp_path):
    import json
    out = tmp_path / 'results'
    r = subprocess.run([REPRODUCE, '--quick', '--out', str(out), 'boundary-stability'], capture_output=True,
                       text=True, timeout=900, stdin=subprocess.DEVNULL)
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    folder = out / 'boundary-stability'
    for f in ('stability.csv', 'stability.png', 'provenance.json'):
        assert (folder / f).exists(), f
    prov = json.loads((folder / 'provenance.json').read_text())
    assert prov['returncode'] == 0 and prov['quick'] and len(prov['commit']) == 40 and prov['wallSeconds'] > 0
    assert 'boundary_stability.py' in prov['command'] and 'cores' in prov['machine']


def test_reproduce_rewrites_only_the_marked_block(tmp_path):
    import reproduce
    p = tmp_path / 'doc.md'
    p.write_text('before\n<!-- t -->\nold\n<!-- /t -->\nafter\n')
    reproduce.rewrite_block(str(p), 't', 'new\nlines\n')
    assert p.read_text() == 'before\n<!-- t -->\nnew\nlines\n<!-- /t -->\nafter\n'
    with pytest.raises(ValueError, match='no block'):
        reproduce.rewrite_block(str(p), 'absent', 'x')

"""The shear run's control (dem.shear_run, dem.checkpoint, dem.interrupt): the failures that are a run's result leave
the STOPPED marker a sweep keeps, other failures none; a checkpoint that cannot be used is one line naming it, exit
code 2; a finished run is kept unless overwrite=1; a run's summary holds its steady state; SIGINT and SIGTERM save
the shear (or say what a rerun redoes), and the same command again resumes from the signal's checkpoint."""
import csv
import json
import os
import pickle
import re
import signal
import subprocess
import time

import pytest
from yade import O

from conftest import ROOT, run_shear_box_scripts
from dem import checkpoint, packing, shear_run, steady, sweep


def _checkpoints(folder):
    return [f for f in os.listdir(folder) if f.startswith('checkpoint-')]


def test_a_failure_that_is_the_result_leaves_the_stopped_marker_and_others_none(tmp_path):
    """A shear stopped by the health check (a side kicked out of a 100-disk box, disks lost at strain 0.06), a
    consolidation that cannot settle in its steps, and a weak box whose first identification fails with no fallback
    (the coupling refuses to start: 200 disks, mostRight at 1.5 radii, as in the boundary-stability study) end with
    exit code 1 and the marker; a mistake in the parameters (exit code 2) and a run that completes leave none."""
    cases = {'lost': ["coupling='velocity'", 'sideKick=200', 'strain=0.3', 'inertial=0.1'],
             'unsettled': ['consolidationStrain=0.001'],
             'refused': ['nParticles=200', "method='mostRight'", "fallback='none'", 'toleranceInRadii=1.5'],
             'mistake': ['setup=nope'],
             'completed': ['strain=0.02']}
    runs = run_shear_box_scripts([[tmp_path / name, 'nParticles=100', 'records=10'] + args for name, args in cases.items()])
    rc = {name: r.returncode for name, r in zip(cases, runs)}
    assert rc == {'lost': 1, 'unsettled': 1, 'refused': 1, 'mistake': 2, 'completed': 0}, [r.stderr[-1500:] for r in runs]
    for name in ('lost', 'unsettled', 'refused'):
        assert sweep.stop_reason(str(tmp_path / name)), name
        assert not _checkpoints(str(tmp_path / name)), name
    params = json.load(open(str(tmp_path / 'lost' / 'params.json')))
    assert params['status'] == 'failed' and params['failure'] and params['strainReached'] < 0.3
    assert os.path.exists(str(tmp_path / 'lost' / 'series.csv'))  # what was recorded is written
    assert not os.path.exists(str(tmp_path / 'unsettled' / 'params.json'))
    assert not os.path.exists(str(tmp_path / 'refused' / 'params.json'))
    assert sweep.stop_reason(str(tmp_path / 'mistake')) is None and sweep.stop_reason(str(tmp_path / 'completed')) is None
    for name, r in zip(cases, runs):  # (the stopped shear's PyRunner error is YADE's own print)
        assert name == 'lost' or 'Traceback' not in r.stdout + r.stderr, (name, r.stderr[-1500:])


def _parameters(out, args):
    """(P, compared_params(P)): the run script's parameters for `args`, as the script reads them and as its
    checkpoints record them (O.tags cleared first: YADE keeps the variables of earlier readParamsFromTable calls
    there)."""
    import warnings
    import run_shear_box
    O.reset()
    with warnings.catch_warnings():  # YADE's 'Overwriting yade.params.table' of a second read in one process
        warnings.simplefilter('ignore', UserWarning)
        P = run_shear_box.read_parameters(['run_shear_box.py', out] + args)
    return P, shear_run.compared_params(P)


def _compacted_checkpoint(out, given):
    """A real checkpoint of stage 'compacted' (60 disks) in `out`; returns (step, scene file, state file)."""
    os.makedirs(out, exist_ok=True)
    comp = packing.compact_periodic(60, seed=2, verbose=False)
    it = checkpoint.save(out, dict(params=given, stage='compacted', comp=comp))
    (found,) = checkpoint.checkpoints(out)
    assert found[0] == it == O.iter
    return found


def _truncate(path):
    data = open(path, 'rb').read()
    with open(path, 'wb') as f:
        f.write(data[:len(data) // 2])


def test_a_truncated_checkpoint_raises_one_line_naming_its_file(tmp_path):
    out = str(tmp_path / 'run')
    P, given = _parameters(out, ['nParticles=60'])
    it, scene, state = _compacted_checkpoint(out, given)
    assert shear_run.resume(out, P, given)['stage'] == 'compacted' and O.iter == it  # intact: it loads
    _truncate(scene)
    with pytest.raises(checkpoint.CheckpointError) as e:
        shear_run.resume(out, P, given)
    assert scene in str(e.value) and '\n' not in str(e.value) and isinstance(e.value, ValueError)
    checkpoint.remove_checkpoints(out)
    it, scene, state = _compacted_checkpoint(out, given)
    _truncate(state)
    with pytest.raises(checkpoint.CheckpointError) as e:
        checkpoint.latest(out)
    assert state in str(e.value) and '\n' not in str(e.value)
    with open(state, 'wb') as f:  # a state of another step than its name says
        pickle.dump(dict(params=given, stage='compacted', iter=it + 1), f)
    with pytest.raises(checkpoint.CheckpointError, match='checkpoint-%d.pickle' % it):
        checkpoint.latest(out)


def test_an_unusable_checkpoint_stops_the_run_script_with_one_line_and_exit_code_2(tmp_path):
    """Truncated checkpoints in the run's folder: its state file, or the scene of a state of these parameters."""
    args = ['nParticles=60', 'records=10', 'strain=0.02']
    folders = {kind: str(tmp_path / kind) for kind in ('state', 'scene')}
    for kind, out in folders.items():
        _, given = _parameters(out, args)
        _truncate(_compacted_checkpoint(out, given)[2 if kind == 'state' else 1])
    runs = run_shear_box_scripts([[out] + args for out in folders.values()])
    for (kind, out), r in zip(folders.items(), runs):
        assert r.returncode == 2, (kind, r.stdout[-1500:], r.stderr[-1500:])
        assert 'Traceback' not in r.stdout + r.stderr and 'compacting' not in r.stdout, kind
        errors = [line for line in r.stderr.splitlines() if line.startswith('shear-box: error:')]
        (name,) = [f for f in _checkpoints(out) if f.endswith('.pickle' if kind == 'state' else '.yade.gz')]
        assert len(errors) == 1 and os.path.join(out, name) in errors[0], (kind, r.stderr[-1500:])


def _summary(folder):
    with open(os.path.join(folder, 'summary.csv')) as f:
        return list(csv.DictReader(f))


def _outputs(folder):
    """{file: modification time} of what a run wrote into `folder`."""
    return {f: os.path.getmtime(os.path.join(folder, f)) for f in os.listdir(folder)}


def test_a_finished_run_is_kept_its_summary_holds_the_steady_state_and_overwrite_starts_over(tmp_path):
    """Two short runs (the weak box, and rigid walls, which have no identifier): each summary.csv is one row with the
    final boundary's columns and the steady state's (means over the second half of the strain, standard errors,
    autocorrelation times). The same command again says the run is done (exit 0) and rewrites nothing; other
    parameters are a mistake (exit 2, one line); overwrite=1 removes the old outputs (a stale figure too) first."""
    args = ['nParticles=100', 'records=10', 'strain=0.02']
    folders = {setup: str(tmp_path / setup) for setup in ('weakPeriodic', 'walls')}
    runs = run_shear_box_scripts([[out, 'setup=%s' % setup] + args for setup, out in folders.items()])
    assert [r.returncode for r in runs] == [0, 0], [r.stderr[-1500:] for r in runs]
    for setup, out in folders.items():
        (row,) = _summary(out)
        assert row['method'] == 'final' and (row['status'] == 'ok') == (setup == 'weakPeriodic'), (setup, row)
        for q in steady.QUANTITIES:
            assert float(row[q + 'Mean']) == float(row[q + 'Mean']) and float(row[q + 'Stderr']) >= 0, (setup, q, row)
            assert float(row[q + 'Tau']) >= 1, (setup, q, row)
        assert int(row['steadyFrames']) >= 5 and float(row['steadyStrainTo']) == pytest.approx(0.02, abs=1e-3)
        series = [r for r in csv.DictReader(line for line in open(os.path.join(out, 'series.csv')) if not line.startswith('#'))]
        half = [float(r['stressRatio']) for r in series if float(r['strain']) >= float(row['steadyStrainFrom'])]
        assert float(row['stressRatioMean']) == pytest.approx(sum(half) / len(half), rel=1e-6)
    out = folders['weakPeriodic']
    before = _outputs(out)
    open(os.path.join(out, 'fig6a.png'), 'w').write('a stale figure')
    again, other, bad = run_shear_box_scripts([[out] + args, [out] + args[:2] + ['strain=0.03'], [out] + args + ['overwrite=2']])
    assert again.returncode == 0 and 'compacting' not in again.stdout and 'Traceback' not in again.stdout + again.stderr
    assert len([line for line in again.stdout.splitlines() if line.startswith('shear-box')]) == 1, again.stdout[-1500:]
    assert {f: t for f, t in _outputs(out).items() if f != 'fig6a.png'} == before  # nothing rewritten
    for r in (other, bad):
        assert r.returncode == 2 and 'compacting' not in r.stdout and 'Traceback' not in r.stdout + r.stderr, r.stderr
        assert len([line for line in r.stderr.splitlines() if line.startswith('shear-box: error:')]) == 1, r.stderr
    assert 'strain' in other.stderr and 'overwrite' in bad.stderr
    (r,) = run_shear_box_scripts([[out] + args[:2] + ['strain=0.03', 'overwrite=1']])
    assert r.returncode == 0, r.stderr[-1500:]
    assert not os.path.exists(os.path.join(out, 'fig6a.png'))
    assert json.load(open(os.path.join(out, 'params.json')))['strain'] == 0.03


class _Counting(shear_run.Checkpointer):
    """A Checkpointer whose saves are counted, not written."""

    def __call__(self, say=True):
        self.saves = getattr(self, 'saves', 0) + 1
        self.saved_at = time.time()


def test_checkpoints_by_strain_come_every_share_unless_saving_would_cost_more_than_one_percent(monkeypatch):
    P = type('P', (), dict(checkpointShare=0.05))()
    assert shear_run.checkpoint_every(P, 20000) == 1000 and shear_run.checkpoint_every(P, 10) == 1
    P.checkpointShare = 0
    assert shear_run.checkpoint_every(P, 20000) == 0  # only the timed ones
    ck = _Counting('out', P, {}, {}, None, dict(wallSeconds=0.0, cpuSeconds=0.0))
    ck.cost = 0.5  # the last save took 0.5 s: one by strain waits 50 s since the last
    ck.scheduled()
    assert getattr(ck, 'saves', 0) == 0
    ck.saved_at -= 51
    ck.scheduled()
    assert ck.saves == 1
    monkeypatch.setattr(shear_run, 'CHECKPOINT_SECONDS', 0.0)  # a timed one always saves
    ck.scheduled()
    assert ck.saves == 2


def _start(args, env=None):
    """The run script started with SIGINT at its default action (as from a terminal; a shell's background job
    would ignore it), its output read line by line."""
    cmd = [os.path.join(ROOT, 'scripts', 'yade-ext'), '-n', '-x', os.path.join(ROOT, 'studies', 'run_shear_box.py')]
    return subprocess.Popen(cmd + [str(a) for a in args], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                            stdin=subprocess.DEVNULL, env=env, preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))


def _sheared(text, strain=0.2):
    """True when the run's output `text` has a progress line ('strain S of ...') with S >= `strain`."""
    return any(float(m) >= strain for m in re.findall(r'strain ([0-9.]+) of', text))


def _signal_when(p, text, signum, timeout=300):
    """Sends `signum` to the process `p` once a line of its output holds `text` (a string, or a predicate of the
    line); returns its whole output."""
    lines, deadline = [], time.time() + timeout
    for line in p.stdout:
        lines.append(line)
        if (text(line) if callable(text) else text in line):
            p.send_signal(signum)
            break
        assert time.time() < deadline, ''.join(lines[-30:])
    lines.append(p.stdout.read())
    p.wait(timeout=120)
    return ''.join(lines)


def _checkpoint_steps(out):
    return sorted({int(f.split('-')[1].split('.')[0]) for f in _checkpoints(out)})


@pytest.mark.study
@pytest.mark.parametrize('signum, setup', [(signal.SIGINT, 'weakPeriodic'), (signal.SIGTERM, 'periodicCell')])
def test_a_signal_in_the_shear_saves_it_and_the_same_command_resumes_from_there(tmp_path, signum, setup):
    """300 disks sheared to strain 1 (a few seconds), the signal sent once it has passed strain 0.2: the process ends
    by that signal (a shell's 130 or 143) with one line and no traceback, leaving one checkpoint (at the step the
    line names, past strain 0.2) and the frames so far, and no params.json. The same command again resumes from that
    checkpoint (not from the shear's start) and ends at strain 1 with its frames in order, none twice."""
    out = str(tmp_path / 'run')
    args = [out, 'nParticles=300', 'records=20', 'strain=1', 'setup=%s' % setup]
    p = _start(args)
    log = _signal_when(p, _sheared, signum)
    assert p.returncode == -signum and 'Traceback' not in log and 'done in' not in log, log[-3000:]
    said = [line for line in log.splitlines() if 'interrupted (%s)' % signal.Signals(signum).name in line]
    assert len(said) == 1, log[-3000:]
    (kept,) = _checkpoint_steps(out)
    assert 'step %d' % kept in said[0]
    assert len(_checkpoints(out)) == 2 and not os.path.exists(os.path.join(out, 'params.json'))
    frames = list(csv.DictReader(line for line in open(os.path.join(out, 'series.csv')) if not line.startswith('#')))
    assert float(frames[-1]['strain']) >= 0.2 and int(frames[-1]['iter']) <= kept
    p = _start(args)
    log2 = p.communicate(timeout=600)[0]
    assert p.returncode == 0 and 'Traceback' not in log2, log2[-3000:]
    assert 'resumed from the checkpoint at step %d' % kept in log2 and 'compacting' not in log2, log2[-3000:]
    params = json.load(open(os.path.join(out, 'params.json')))
    assert params['resumedAt'] == [kept] and params['strainReached'] == pytest.approx(1, abs=0.01)
    iters = [int(r['iter']) for r in csv.DictReader(line for line in open(os.path.join(out, 'series.csv')) if not line.startswith('#'))]
    assert iters == sorted(set(iters)) and len(iters) >= 20 and iters[:len(frames)] == [int(f['iter']) for f in frames]
    assert not _checkpoints(out)


@pytest.mark.study
def test_a_signal_while_consolidating_keeps_the_compaction_and_says_so(tmp_path):
    """SIGINT after the compaction's checkpoint, while the box consolidates (31 401 steps of a velocity-coupled
    box): the process ends at once by the signal with one line (the compaction kept), no traceback, and the same
    command again consolidates from the compaction, never compacting again."""
    out = str(tmp_path / 'run')
    args = [out, 'nParticles=200', 'records=20', 'strain=0.05', "coupling='velocity'"]
    p = _start(args)
    log = _signal_when(p, '(compacted)', signal.SIGINT)
    assert p.returncode == -signal.SIGINT and 'Traceback' not in log, log[-3000:]
    assert len([line for line in log.splitlines() if 'interrupted (SIGINT)' in line]) == 1, log[-3000:]
    (kept,) = _checkpoint_steps(out)
    assert not os.path.exists(os.path.join(out, 'series.csv'))
    p = _start(args)
    log2 = p.communicate(timeout=600)[0]
    assert p.returncode == 0 and 'resumed from the checkpoint at step %d (compacted' % kept in log2, log2[-3000:]
    assert 'compacting' not in log2 and json.load(open(os.path.join(out, 'params.json')))['resumedAt'] == [kept]


@pytest.mark.study
def test_a_sweep_stopped_by_ctrl_c_resumes_its_runs_from_their_signal_checkpoints(tmp_path):
    """Ctrl-C to a sweep of two shear runs (SIGINT to its process group, once both have sheared past strain 0.2):
    each run saves its checkpoint and ends by the signal, which the sweep takes for a killed run (returncode -2 in
    its FAILED marker); the sweep started again resumes both from those checkpoints, and both are done."""
    table = str(tmp_path / 'runs.table')
    with open(table, 'w') as f:
        f.write('description setup nParticles records strain\n')
        f.write("weak 'weakPeriodic' 300 20 1.0\ncell 'periodicCell' 300 20 1.0\n")
    out = str(tmp_path / 'sweep')
    cmd = ['/usr/bin/python3.11', os.path.join(ROOT, 'studies', 'dem', 'sweep.py'), table,
           os.path.join(ROOT, 'studies', 'run_shear_box.py'), '--out', out, '--jobs', '2']
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, stdin=subprocess.DEVNULL,
                         start_new_session=True, preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    logs = [os.path.join(out, name, 'log.txt') for name in ('weak', 'cell')]
    deadline = time.time() + 300
    while not all(os.path.exists(g) and _sheared(open(g).read()) for g in logs):
        assert time.time() < deadline and p.poll() is None, p.communicate()[0][-3000:]
        time.sleep(0.05)
    os.killpg(p.pid, signal.SIGINT)
    p.communicate(timeout=120)
    kept = {}
    for name in ('weak', 'cell'):
        folder = os.path.join(out, name)
        failed = json.load(open(os.path.join(folder, 'FAILED')))
        assert failed['returncode'] == -signal.SIGINT, (name, open(os.path.join(folder, 'log.txt')).read()[-3000:])
        (kept[name],) = _checkpoint_steps(folder)
        assert 'Traceback' not in open(os.path.join(folder, 'log.txt')).read()
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=600, stdin=subprocess.DEVNULL)
    assert r.returncode == 0, r.stdout[-3000:]
    for name in ('weak', 'cell'):
        log = open(os.path.join(out, name, 'log.txt')).read()
        assert 'resumed from the checkpoint at step %d' % kept[name] in log, log[-3000:]
        assert json.load(open(os.path.join(out, name, 'params.json')))['resumedAt'] == [kept[name]]
    with open(os.path.join(out, 'runs.csv')) as f:
        assert {row['name']: row['status'] for row in csv.DictReader(f)} == {'weak': 'done', 'cell': 'done'}

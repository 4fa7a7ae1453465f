"""The shear run's control (dem.shear_run, dem.checkpoint): the failures that are a run's result leave the STOPPED
marker a sweep keeps, other failures none; a checkpoint that cannot be used is one line naming it, exit code 2."""
import json
import os
import pickle

import pytest
from yade import O

from conftest import run_shear_box_scripts
from dem import checkpoint, packing, shear_run, sweep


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
    """(P, simple_params(P)): the run script's parameters for `args`, as the script reads them (O.tags cleared first:
    YADE keeps the variables of earlier readParamsFromTable calls there)."""
    import warnings
    import run_shear_box
    O.reset()
    with warnings.catch_warnings():  # YADE's 'Overwriting yade.params.table' of a second read in one process
        warnings.simplefilter('ignore', UserWarning)
        P = run_shear_box.read_parameters(['run_shear_box.py', out] + args)
    return P, shear_run.simple_params(P)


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

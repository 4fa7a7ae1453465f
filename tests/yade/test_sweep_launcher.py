"""The sweep finds the YADE launcher through configuration: an argument, YADE_EXT_LAUNCHER, then the repository's."""
import json
import os
import stat

import pytest

from dem import sweep


def _fake_launcher(path, mark):
    """An executable that stands in for YADE: writes its arguments to `mark` inside the run folder and exits 0."""
    path.write_text('#!/bin/sh\n# args: -n -x SCRIPT FOLDER KEY=VALUE...\necho "$@" > "$4/%s"\n' % mark)
    path.chmod(path.stat().st_mode | stat.S_IEXEC)
    return str(path)


def test_the_sweep_starts_each_run_with_the_configured_launcher(tmp_path, monkeypatch):
    table = tmp_path / 'runs.table'
    table.write_text("description a\none 1\ntwo 2\n")
    env_launcher = _fake_launcher(tmp_path / 'from-env', 'env.txt')
    monkeypatch.setenv('YADE_EXT_LAUNCHER', env_launcher)
    assert sweep.launcher() == env_launcher
    res = sweep.sweep(str(table), 'script.py', str(tmp_path / 'out'), jobs=1, verbose=False)
    assert res == {'one': (0, pytest.approx(res['one'][1])), 'two': (0, pytest.approx(res['two'][1]))}
    assert open(tmp_path / 'out' / 'two' / 'env.txt').read().split()[-1] == 'a=2'
    arg_launcher = _fake_launcher(tmp_path / 'from-arg', 'arg.txt')  # the argument wins over the environment
    sweep.sweep(str(table), 'script.py', str(tmp_path / 'out2'), jobs=1, verbose=False, yade=arg_launcher)
    assert os.path.exists(tmp_path / 'out2' / 'one' / 'arg.txt') and not os.path.exists(tmp_path / 'out2' / 'one' / 'env.txt')
    monkeypatch.delenv('YADE_EXT_LAUNCHER')
    assert sweep.launcher() == os.path.join(sweep.ROOT, 'scripts', 'yade-ext')


def test_a_missing_launcher_stops_the_sweep_before_any_run(tmp_path, monkeypatch):
    table = tmp_path / 'runs.table'
    table.write_text("description a\none 1\n")
    monkeypatch.setenv('YADE_EXT_LAUNCHER', str(tmp_path / 'nowhere'))
    with pytest.raises(FileNotFoundError, match='YADE_EXT_LAUNCHER'):
        sweep.sweep(str(table), 'script.py', str(tmp_path / 'out'), jobs=1, verbose=False)
    assert not os.path.exists(tmp_path / 'out' / 'one')


def _checkpointing_launcher(path):
    """Stands in for YADE and a script that checkpoints: the first start writes checkpoint-1 in the run folder after
    a second and waits to be killed; a start that finds it writes resumed.txt and exits 0."""
    path.write_text('#!/bin/sh\nif [ -e "$4/checkpoint-1" ]; then echo resumed > "$4/resumed.txt"; exit 0; fi\n'
                    'echo first; sleep 1; touch "$4/checkpoint-1"; exec sleep 60\n')
    path.chmod(path.stat().st_mode | stat.S_IEXEC)
    return str(path)


def test_a_run_killed_after_its_checkpoint_resumes_in_its_folder(tmp_path):
    launcher = _checkpointing_launcher(tmp_path / 'yade')
    out = str(tmp_path / 'out')
    os.makedirs(out)
    name, rc, _ = sweep.run_one('script.py', out, 'r', {'a': 1}, timeout=3, yade=launcher)
    assert rc == -9 and os.path.exists(os.path.join(out, 'r', 'checkpoint-1'))  # killed by the timeout
    # the killed attempt's work is counted up to its checkpoint, not its wait after it: date the checkpoint 7 s after
    # the attempt's start (a time set here, not measured)
    started = json.load(open(os.path.join(out, 'r', 'STARTED')))['started']
    os.utime(os.path.join(out, 'r', 'checkpoint-1'), (started + 7.0, started + 7.0))
    assert sweep._resumable(os.path.join(out, 'r'), {'a': 1}) == pytest.approx(7.0)
    name, rc, seconds = sweep.run_one('script.py', out, 'r', {'a': 1}, yade=launcher)
    assert rc == 0 and os.path.exists(os.path.join(out, 'r', 'resumed.txt'))
    assert 'first' in open(os.path.join(out, 'r', 'log.txt')).read()  # the log goes on
    done = json.load(open(os.path.join(out, 'r', 'DONE')))
    assert seconds == done['seconds'] and seconds >= 7.0  # the kept 7 s plus this attempt's own
    assert sweep.is_done(out, 'r', {'a': 1})
    # other parameters: the folder is wiped and the run starts over
    name, rc, _ = sweep.run_one('script.py', out, 'r', {'a': 2}, timeout=2, yade=launcher)
    assert rc == -9 and not os.path.exists(os.path.join(out, 'r', 'resumed.txt'))


def test_a_run_that_failed_by_itself_is_not_resumed(tmp_path):
    path = tmp_path / 'yade'
    path.write_text('#!/bin/sh\nif [ -e "$4/checkpoint-1" ]; then echo resumed > "$4/resumed.txt"; exit 0; fi\n'
                    'touch "$4/checkpoint-1"; exit 1\n')
    path.chmod(path.stat().st_mode | stat.S_IEXEC)
    out = str(tmp_path / 'out')
    os.makedirs(out)
    assert sweep.run_one('script.py', out, 'r', {'a': 1}, yade=str(path))[1] == 1
    assert sweep.run_one('script.py', out, 'r', {'a': 1}, yade=str(path))[1] == 1  # started over, failed again
    assert not os.path.exists(os.path.join(out, 'r', 'resumed.txt'))


def _outcome_launcher(path):
    """Stands in for YADE and a run script: appends the run's name to starts.log beside the runs; `a=1` writes the
    marker STOPPED (its failure is its result) and exits 1, `a=2` exits 1 without it (a crash), `a=3` writes it and
    exits 0 (done: the marker does not count), any other value exits 0."""
    path.write_text('#!/bin/sh\n# args: -n -x SCRIPT FOLDER a=VALUE\necho "$(basename "$4")" >> "$4/../starts.log"\n'
                    'case "$5" in\n'
                    '  a=1) printf \'{"reason": "disks lost"}\' > "$4/STOPPED"; exit 1 ;;\n'
                    '  a=2) echo crashed; exit 1 ;;\n'
                    '  a=3) printf \'{"reason": "left over"}\' > "$4/STOPPED"; exit 0 ;;\n'
                    'esac\nexit 0\n')
    path.chmod(path.stat().st_mode | stat.S_IEXEC)
    return str(path)


def test_a_run_whose_failure_is_its_result_is_kept_and_one_that_crashed_is_run_again(tmp_path):
    import pandas as pd
    table = tmp_path / 'runs.table'
    table.write_text("description a\nstopped 1\ncrashed 2\ndone 0\nmarked 3\n")
    launcher = _outcome_launcher(tmp_path / 'yade')
    out = str(tmp_path / 'out')
    first = sweep.sweep(str(table), 'script.py', out, jobs=1, verbose=False, yade=launcher)
    assert {n: rc for n, (rc, _) in first.items()} == {'stopped': 1, 'crashed': 1, 'done': 0, 'marked': 0}
    runs = pd.read_csv(os.path.join(out, 'runs.csv'), keep_default_na=False).set_index('name')
    assert dict(runs.status) == {'stopped': 'failed', 'crashed': 'failed', 'done': 'done', 'marked': 'done'}
    assert runs.reason['stopped'] == 'disks lost' and runs.reason[['crashed', 'done', 'marked']].tolist() == ['', '', '']
    assert sweep.final_failure(out, 'stopped', {'a': 1}) and not sweep.final_failure(out, 'crashed', {'a': 2})
    again = sweep.sweep(str(table), 'script.py', out, jobs=1, verbose=False, yade=launcher)
    # the kept failure is reported again with its return code and seconds, as the first sweep did; the crash ran again
    assert sorted(again) == ['crashed', 'stopped'] and again['stopped'] == first['stopped'] and again['crashed'][0] == 1
    starts = open(os.path.join(out, 'starts.log')).read().split()
    assert {n: starts.count(n) for n in ('stopped', 'crashed', 'done', 'marked')} == {'stopped': 1, 'crashed': 2, 'done': 1, 'marked': 1}
    assert pd.read_csv(os.path.join(out, 'runs.csv'), keep_default_na=False).set_index('name').reason['stopped'] == 'disks lost'
    assert sweep.run_one('script.py', out, 'stopped', {'a': 1}, yade=launcher)[1] == 1  # --only (SLURM tasks) keeps it too
    assert open(os.path.join(out, 'starts.log')).read().split().count('stopped') == 1
    # other parameters: the folder is wiped and the run starts over
    assert sweep.run_one('script.py', out, 'stopped', {'a': 0}, yade=launcher)[1] == 0
    assert not os.path.exists(os.path.join(out, 'stopped', 'STOPPED'))


def test_the_stopped_marker_is_one_json_line_read_back(tmp_path):
    folder = str(tmp_path)
    assert sweep.stop_reason(folder) is None
    sweep.mark_stopped(folder, 'consolidation did not settle\nat 1e5 Pa')
    assert sweep.stop_reason(folder) == 'consolidation did not settle at 1e5 Pa'
    assert json.load(open(os.path.join(folder, sweep.STOPPED))) == {'reason': 'consolidation did not settle at 1e5 Pa'}

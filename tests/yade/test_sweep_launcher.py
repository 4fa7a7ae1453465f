"""The sweep finds the YADE launcher through configuration: an argument, YADE_EXT_LAUNCHER, then the repository's."""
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

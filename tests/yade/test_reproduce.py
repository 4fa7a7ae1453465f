"""scripts/reproduce's options and its --status table (no study is run here)."""
import json
import os
import subprocess

import pytest

import reproduce


def _head():
    return subprocess.run(['git', 'rev-parse', 'HEAD'], capture_output=True, text=True, cwd=reproduce.ROOT).stdout.strip()


def _provenance(folder, **kw):
    os.makedirs(folder)
    json.dump(kw, open(os.path.join(folder, 'provenance.json'), 'w'))


def test_status_tells_a_result_at_this_commit_from_stale_ones(tmp_path):
    head = _head()
    _provenance(str(tmp_path / 'shear-box'), commit=head, invocation='scripts/reproduce shear-box', uncommittedChanges=False)
    _provenance(str(tmp_path / 'biaxial'), commit=head, invocation='scripts/reproduce biaxial', uncommittedChanges=True)
    _provenance(str(tmp_path / 'width-drift'), commit=head, uncommittedChanges=False)  # written by hand: no invocation
    _provenance(str(tmp_path / 'vortex-study'), commit=['0' * 40, head], invocation='x', uncommittedChanges=False)
    rows = {r['study']: r for r in reproduce.status_rows(str(tmp_path))}
    assert set(rows) == set(reproduce.STUDIES)
    assert rows['shear-box']['state'] == 'current' and rows['shear-box']['changed'] == []
    assert rows['biaxial']['state'] == 'stale'  # run from a tree with uncommitted changes
    assert rows['width-drift']['state'] == 'stale' and not rows['width-drift']['byReproduce']
    assert rows['vortex-study']['state'] == 'stale' and any('unknown here' in c for c in rows['vortex-study']['changed'])
    assert rows['boundary-study']['state'] == 'no result'
    os.makedirs(str(tmp_path / 'boundary-study'))
    open(str(tmp_path / 'boundary-study' / '.gitignore'), 'w').write('*/fields.csv\n')
    assert {r['study']: r for r in reproduce.status_rows(str(tmp_path))}['boundary-study']['state'] == 'no result'
    open(str(tmp_path / 'boundary-study' / 'runs.csv'), 'w').write('run,status\n')  # committed part-done
    assert {r['study']: r for r in reproduce.status_rows(str(tmp_path))}['boundary-study']['state'] == 'no provenance'


def test_jobs_reaches_the_studies_that_run_tables_and_only_those():
    cmd = reproduce.command('speed-accuracy', '/tmp/x', False, jobs=3)
    assert cmd[cmd.index('--jobs') + 1] == '3'
    assert '--jobs' not in reproduce.command('shear-box', '/tmp/x', False, jobs=3)
    assert set(reproduce.TAKES_JOBS) <= set(reproduce.STUDIES) and set(reproduce.DEPENDS) == set(reproduce.STUDIES)
    with pytest.raises(SystemExit) as e:
        reproduce.main(['--jobs', '0'])
    assert e.value.code == 2


def test_help_describes_every_option(capsys):
    with pytest.raises(SystemExit):
        reproduce.main(['--help'])
    text = capsys.readouterr().out
    for opt in ('--quick', '--out ROOT', '--jobs N', '--list', '--status', '--docs-only'):
        line = next(l for l in text.splitlines() if l.strip().startswith(opt))
        assert len(line.strip()) > len(opt) + 10, line  # a description follows the option

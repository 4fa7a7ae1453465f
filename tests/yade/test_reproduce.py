"""scripts/reproduce's options and its --status table (no study is run here)."""
import glob
import json
import os
import re
import subprocess

import pandas as pd
import pytest

from dem import reproduction as reproduce


def _head():
    return subprocess.run(['git', 'rev-parse', 'HEAD'], capture_output=True, text=True, cwd=reproduce.ROOT).stdout.strip()


def _provenance(folder, **kw):
    os.makedirs(folder)
    json.dump(kw, open(os.path.join(folder, 'provenance.json'), 'w'))


def test_status_takes_each_results_state_from_its_fingerprint(tmp_path):
    head = _head()
    _provenance(str(tmp_path / 'shear-box'), commit=head, invocation='scripts/reproduce shear-box', uncommittedChanges=False)
    _provenance(str(tmp_path / 'biaxial'), commit=head, invocation='scripts/reproduce biaxial', uncommittedChanges=True)
    _provenance(str(tmp_path / 'width-drift'), commit=head, uncommittedChanges=False)  # written by hand: no invocation
    _provenance(str(tmp_path / 'vortex-study'), commit=['0' * 40, head], invocation='x', uncommittedChanges=False)
    verified = {'shear-box': ('current', []), 'biaxial': ('changed', ['series.csv: column x: mean 2.0, committed 1.0']),
                'width-drift': ('no fingerprint', ['none'])}
    rows = {r['study']: r for r in reproduce.status_rows(str(tmp_path), verified)}
    assert set(rows) == set(reproduce.STUDIES)
    assert rows['shear-box']['state'] == 'current' and rows['shear-box']['changed'] == []
    assert rows['biaxial']['state'] == 'changed' and rows['biaxial']['lines'][0].startswith('series.csv')
    assert rows['width-drift']['state'] == 'no fingerprint' and not rows['width-drift']['byReproduce']
    assert rows['vortex-study']['state'] == 'not verified'  # a result that no quick run was compared with
    assert any('unknown here' in c for c in rows['vortex-study']['changed'])  # the code's history, for information
    assert rows['boundary-study']['state'] == 'no result'
    os.makedirs(str(tmp_path / 'boundary-study'))
    open(str(tmp_path / 'boundary-study' / '.gitignore'), 'w').write('*/fields.csv\n')
    assert {r['study']: r for r in reproduce.status_rows(str(tmp_path))}['boundary-study']['state'] == 'no result'
    open(str(tmp_path / 'boundary-study' / 'runs.csv'), 'w').write('run,status\n')  # committed part-done
    assert {r['study']: r for r in reproduce.status_rows(str(tmp_path))}['boundary-study']['state'] == 'no provenance'


def test_every_committed_result_has_a_fingerprint_of_its_outputs():
    from dem import fingerprint
    for name, (_, _, _, outputs) in reproduce.STUDIES.items():
        fp = fingerprint.load(os.path.join(reproduce.RESULTS, name, fingerprint.FILE))
        csvs = [o for o in outputs if o.endswith('.csv')]
        assert fp['tables'] and fp['rtol'] <= 1e-6 and len(fp['commit']) == 40, name
        assert all(any(fingerprint.fnmatch.fnmatchcase(t, o) for o in csvs) for t in fp['tables']), name
        for t in fp['tables'].values():
            assert (t['columns'] or not t['rows']) and not any(fingerprint.MACHINE_COLUMNS.search(c) for c in t['columns']), name


def test_code_id_moves_with_code_and_not_with_results_or_docs(tmp_path, monkeypatch):
    repo = str(tmp_path)
    run = lambda *a: subprocess.run(['git'] + list(a), cwd=repo, check=True, capture_output=True)
    run('init', '-q')
    for rel in ('studies/dem/x.py', 'studies/results/s/a.csv', 'docs/a.md', 'scripts/t'):
        os.makedirs(os.path.dirname(os.path.join(repo, rel)), exist_ok=True)
        open(os.path.join(repo, rel), 'w').write('1\n')
    monkeypatch.setattr(reproduce, 'ROOT', repo)
    monkeypatch.setattr(reproduce, 'PLUGIN', os.path.join(repo, 'no-plugin.so'))
    first = reproduce.code_id()
    open(os.path.join(repo, 'studies/results/s/a.csv'), 'w').write('2\n')
    open(os.path.join(repo, 'docs/a.md'), 'w').write('2\n')
    assert reproduce.code_id() == first
    open(os.path.join(repo, 'studies/dem/x.py'), 'w').write('2\n')  # untracked files count as well
    assert reproduce.code_id() != first
    open(os.path.join(repo, 'no-plugin.so'), 'w').write('built')
    second = reproduce.code_id()
    open(os.path.join(repo, 'no-plugin.so'), 'w').write('built again')
    assert reproduce.code_id() != second
    assert reproduce.with_needs(['localisation']) == ['shear-comparison', 'localisation']


def test_a_change_of_docstrings_or_comments_only_leaves_a_result_current(tmp_path, monkeypatch):
    repo = str(tmp_path)
    run = lambda *a: subprocess.run(['git', '-c', 'user.name=t', '-c', 'user.email=t@t'] + list(a), cwd=repo,
                                    check=True, capture_output=True)
    def commit(files):
        for name, text in files.items():
            open(os.path.join(repo, name), 'w').write(text)
        run('add', '-A')
        run('commit', '-q', '-m', 'x')
        return subprocess.run(['git', 'rev-parse', 'HEAD'], cwd=repo, capture_output=True, text=True).stdout.strip()
    run('init', '-q')
    monkeypatch.setattr(reproduce, 'ROOT', repo)
    first = commit({'a.py': '"""Module."""\ndef f(x):\n    """Twice x [m]."""\n    return 2 * x  # doubled\n',
                    'b.cpp': 'int f() { return 1; }\n', 'c.py': 'y = 1\n'})
    commit({'a.py': '"""The module, reworded."""\ndef f(x):\n    """2 x [m]."""\n    return 2 * x\n', 'b.cpp': '// a comment\nint f() { return 1; }\n'})
    assert reproduce.changed_code(first, ['.']) == ['b.cpp']  # C++ is compared as text
    commit({'a.py': 'def f(x):\n    """Twice x."""\n    return x + x\n'})
    os.remove(os.path.join(repo, 'c.py'))
    run('commit', '-qam', 'x')
    assert reproduce.changed_code(first, ['.']) == ['a.py', 'b.cpp', 'c.py']  # code changed; a file removed
    third = subprocess.run(['git', 'rev-parse', 'HEAD'], cwd=repo, capture_output=True, text=True).stdout.strip()
    commit({'a.py': 'def f(x):\n    return x + x\n'})  # a function's docstring removed
    assert reproduce.changed_code(third, ['.']) == ['a.py']
    open(os.path.join(repo, 'a.py'), 'w').write('def f(x):\n    """Twice x."""\n    return x + x\n')
    assert reproduce.changed_code(third, ['.']) == ['a.py']  # HEAD is compared, not the work tree
    assert reproduce.code_of('x = "a"\n') != reproduce.code_of('x = "b"\n')  # a string that is not a docstring
    assert reproduce.code_of('def f(:\n') is None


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
    for opt in ('--quick', '--out ROOT', '--jobs N', '--list', '--status', '--verify', '--record-fingerprints',
                '--docs-only'):
        lines = text.splitlines()
        at = next(k for k, l in enumerate(lines) if l.startswith('  ' + opt))
        described = (lines[at].strip()[len(opt):] + ' ' + lines[at + 1].strip()).strip()
        assert len(described) > 10, lines[at]  # a description follows the option (or wraps to the next line)


def test_every_committed_result_was_built_by_the_tool_from_a_clean_tree():
    """The provenance behind docs/reproduce.md's table of builds (generated: test_docs_numbers)."""
    for name in reproduce.STUDIES:
        prov = json.load(open(os.path.join(reproduce.RESULTS, name, 'provenance.json')))
        assert 'invocation' in prov and not prov['uncommittedChanges'] and prov['returncode'] == 0, name
        assert len(prov['commit']) == 40 and prov['wallSeconds'] > 0, name
    rows = reproduce.rebuilt_table().splitlines()[2:]
    assert [r.split('|')[1].strip() for r in rows] == list(reproduce.STUDIES)


def test_each_listed_time_is_that_of_the_committed_build():
    """A study's `--list` time is the longer of its provenance's wall time and half its runs' summed time (two
    runs at a time), within 25 %: the committed build is the measurement it quotes."""
    unit = {'s': 1, 'min': 60, 'h': 3600}
    for name, (_, _, listed, _) in reproduce.STUDIES.items():
        folder = os.path.join(reproduce.ROOT, 'studies', 'results', name)
        wall = json.load(open(os.path.join(folder, 'provenance.json')))['wallSeconds']
        runs = sum(pd.read_csv(f).seconds.sum() for f in glob.glob(os.path.join(folder, '**', 'runs.csv'), recursive=True))
        measured = max(wall, runs / 2)
        seconds = float(listed.split()[0]) * unit[listed.split()[1]]
        assert measured / 1.25 <= seconds <= measured * 1.25, (name, listed, wall, runs)


def test_verify_passes_at_head(tmp_path):
    """scripts/reproduce --verify: every study's quick run at this code gives its committed fingerprint."""
    r = subprocess.run([os.path.join(reproduce.ROOT, 'scripts', 'reproduce'), '--verify', '--out', str(tmp_path)],
                       capture_output=True, text=True, timeout=1800, stdin=subprocess.DEVNULL)
    lines = [l for l in r.stdout.splitlines() if l.startswith('verify: ')]
    assert r.returncode == 0, '\n'.join(lines) + r.stdout[-3000:] + r.stderr[-3000:]
    assert [l.split()[1] for l in lines] == list(reproduce.STUDIES) and all(l.split()[2] == 'current' for l in lines)

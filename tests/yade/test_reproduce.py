"""scripts/reproduce's options and its --status table (no study is run here)."""
import glob
import json
import os
import re
import subprocess

import pandas as pd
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
    for opt in ('--quick', '--out ROOT', '--jobs N', '--list', '--status', '--docs-only'):
        line = next(l for l in text.splitlines() if l.strip().startswith(opt))
        assert len(line.strip()) > len(opt) + 10, line  # a description follows the option


def test_the_docs_list_of_rebuilt_results_matches_their_provenance():
    doc = open(os.path.join(reproduce.ROOT, 'docs', 'reproduce.md')).read()
    block = doc.split('<!-- rebuilt -->\n')[1].split('<!-- /rebuilt -->')[0]
    rows = [l.strip('|').split('|') for l in block.splitlines()[2:]]
    listed = {}
    for study, commit, seconds, runs in ([c.strip() for c in r] for r in rows):
        prov = json.load(open(os.path.join(reproduce.RESULTS, study, 'provenance.json')))
        assert 'invocation' in prov and not prov['uncommittedChanges'] and prov['returncode'] == 0, study
        assert prov['commit'].startswith(commit) and '%.0f' % prov['wallSeconds'] == seconds, study
        indexes = glob.glob(os.path.join(reproduce.RESULTS, study, '**', 'runs.csv'), recursive=True)
        done = [t[t.status == 'done'].seconds.sum() for t in map(pd.read_csv, indexes)]
        assert runs == ('%.0f' % sum(done) if indexes else '-'), study
        listed[study] = commit
    after = ' '.join(doc.split('<!-- /rebuilt -->')[1].split())
    if set(listed) == set(reproduce.STUDIES):  # every committed result current: the docs say so, and name none else
        assert after.startswith('Every committed result is in the table, rebuilt by the tool: `--status` lists each '
                                'as `current`.')
    else:  # the docs name the others, in a parenthesis, and say what --status calls them
        others = after.split('`--status` lists them as')[0]
        named = {s for s in reproduce.STUDIES if s in others.split('(')[1].split(')')[0].replace(',', ' ').split()}
        assert len(listed) >= 7 and not set(listed) & named and set(listed) | named == set(reproduce.STUDIES)
    known = all(subprocess.run(['git', 'cat-file', '-t', c], capture_output=True, cwd=reproduce.ROOT).returncode == 0
                for c in listed.values())
    if known:  # with the history at hand (not in a shallow clone): the table is what --status says is current
        assert block == reproduce.rebuilt_table()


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

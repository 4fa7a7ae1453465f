"""dem.gitinfo on a small repository of its own, and outside any checkout."""
import subprocess

from dem import gitinfo


def make_repo(path):
    def git(*args):
        subprocess.run(['git', '-c', 'user.name=t', '-c', 'user.email=t@t'] + list(args), cwd=str(path), check=True,
                       capture_output=True)
    git('init', '-q')
    (path / 'a.txt').write_text('one\n')
    (path / 'sub').mkdir()
    (path / 'sub' / 'b.txt').write_text('two\n')
    git('add', '.')
    git('commit', '-q', '-m', 'first')
    first = gitinfo.head(cwd=str(path))
    (path / 'a.txt').write_text('one more\n')
    git('commit', '-q', '-am', 'second')
    return first


def test_gitinfo_reads_a_repository(tmp_path):
    first = make_repo(tmp_path)
    cwd = str(tmp_path)
    head = gitinfo.head(cwd=cwd)
    assert len(head) == 40 and head != first and head.startswith(gitinfo.head(short=True, cwd=cwd))
    assert not gitinfo.dirty(cwd=cwd)
    (tmp_path / 'new.txt').write_text('untracked\n')  # untracked files do not count
    assert not gitinfo.dirty(cwd=cwd)
    (tmp_path / 'sub' / 'b.txt').write_text('changed\n')
    assert gitinfo.dirty(cwd=cwd) and gitinfo.dirty(['sub'], cwd=cwd) and not gitinfo.dirty(['a.txt'], cwd=cwd)
    assert gitinfo.show(first, 'a.txt', cwd=cwd) == 'one\n' and gitinfo.show('HEAD', 'a.txt', cwd=cwd) == 'one more\n'
    assert gitinfo.show('HEAD', 'missing.txt', cwd=cwd) is None and gitinfo.show('0' * 40, 'a.txt', cwd=cwd) is None
    assert gitinfo.changed(first, cwd=cwd) == ['a.txt'] and gitinfo.changed(first, paths=['sub'], cwd=cwd) == []
    assert gitinfo.tracked(cwd=cwd) == ['a.txt', 'sub/b.txt'] and gitinfo.tracked(['sub'], cwd=cwd) == ['sub/b.txt']


def test_gitinfo_outside_a_checkout_answers_as_for_nothing(tmp_path):
    cwd = str(tmp_path)
    assert gitinfo.head(cwd=cwd) == '' and gitinfo.head(short=True, cwd=cwd) == ''
    assert gitinfo.dirty(cwd=cwd) is False and gitinfo.show('HEAD', 'a.txt', cwd=cwd) is None
    assert gitinfo.changed('HEAD', cwd=cwd) == [] and gitinfo.tracked(cwd=cwd) == []


def test_gitinfo_locates_this_repository():
    assert len(gitinfo.head()) == 40
    assert 'studies/dem/gitinfo.py' in gitinfo.tracked(['studies/dem'])

"""The repository's git facts, for what records where a result or a measurement came from: the commit, whether the
work tree differs from it, a file as a commit holds it, the files changed between commits, the tracked files.

Every function runs `git` in `cwd` (default ROOT, this repository, located from this file: under YADE a
script's __file__ names YADE's launcher, not the script); `paths` are git pathspecs, relative to `cwd`: from
ROOT, every path given and returned is relative to the repository's top. Outside a git checkout, or without
git, each answers as for nothing: '' for a commit, False for dirty, None for a file, an empty list for a
listing. No function raises for git's absence; none changes the repository.
"""
import os
import subprocess

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), '..', '..'))


def _git(args, cwd):
    """`git ARGS` run in `cwd` (default ROOT): its standard output, or None when git fails or is missing."""
    try:
        r = subprocess.run(['git'] + [str(a) for a in args], capture_output=True, text=True, cwd=cwd or ROOT)
    except OSError:
        return None
    return r.stdout if r.returncode == 0 else None


def run(*args, cwd=None):
    """The stripped standard output of `git ARGS` run in `cwd` (default ROOT); '' when git fails or is missing."""
    return (_git(args, cwd) or '').strip()


def head(short=False, cwd=None):
    """HEAD's commit hash (40 hex digits; short: git's abbreviated form), '' outside a checkout."""
    return run('rev-parse', *(['--short'] if short else []), 'HEAD', cwd=cwd)


def dirty(paths=(), cwd=None):
    """True when a tracked file (under `paths`; default: anywhere) differs from HEAD, staged
    or not. Untracked files do not count."""
    return bool(run('status', '--porcelain', '--untracked-files=no', *(['--'] + list(paths) if paths else []), cwd=cwd))


def show(commit, path, cwd=None):
    """The content of `path` (relative to the top of the checkout) as `commit` holds it, unstripped; None when git has no such
    file there (or no such commit)."""
    return _git(['show', '%s:%s' % (commit, path)], cwd)


def changed(commit, other='HEAD', paths=(), cwd=None):
    """The paths of the files (under `paths`; default: anywhere) that differ between `commit` and
    `other`, in git's order."""
    return run('diff', '--name-only', commit, other, *(['--'] + list(paths) if paths else []), cwd=cwd).splitlines()


def tracked(paths=(), cwd=None):
    """The paths of the files git tracks under `paths` (default: all), in git's order."""
    out = _git(['ls-files', '-z'] + (['--'] + list(paths) if paths else []), cwd) or ''
    return [p for p in out.split('\0') if p]

"""Rebuild every committed result, check that each still is what the code computes, and write the docs' numbers.

The library behind scripts/reproduce (studies/reproduce.py is its command line; `--help` lists the options):
  run_study       one study at full size or at its quick size into a folder, with its provenance.json (the commit,
                  whether the tree had uncommitted changes, the invocation, the commands, date, machine, wall time)
  verify          each study's quick run at this code against its committed fingerprint (dem.fingerprint); a quick
                  run is reused while code_id (the code and the built plugin) is unchanged
  status_rows     per committed result: the commit it was built at, its fingerprint's state, the files changed since
  regenerated     every page of the docs with its generated tables and number spans (dem.docnumbers) filled in
The studies are dem.catalogue's. Each study runs its tables of runs through dem.sweep, which skips runs already done
with the same parameters, so a rebuild that was interrupted repeats only what had not finished.
"""
import argparse
import json
import os
import platform
import subprocess
import sys
import time

from .catalogue import COMMON, DEPENDS, FIGURES, NEEDS, PY, RESULTS, ROOT, STUDIES, TAKES_JOBS, YADE  # noqa: F401
from . import fingerprint, gitinfo

VERIFY_ROOT = os.path.join(ROOT, 'out', 'verify')
PLUGIN = os.path.join(os.environ.get('YADE_EXT_BUILD') or os.path.join(ROOT, 'build'), 'prefix', 'lib', 'x86_64-linux-gnu',
                      'yade-double', 'libyade_ext.so')
# what a quick run's behaviour can depend on: the code under these (results, timing tables and docs are not code)
CODE_PATHS = ['yade_ext', 'studies', 'scripts']
NOT_CODE = ('studies/results/', 'studies/benchmarks/')


def docs_tables():
    """(file, marker, function returning the block) for every generated table in README.md and docs/ (dem.tables)."""
    from . import docnumbers as numbers, tables
    return [
        ('README.md', 'brief-comparison', lambda: tables.brief_comparison(tables.COMPARISON_SUMMARY)),
        (os.path.join('docs', 'shear-box.md'), 'comparison-table', lambda: tables.comparison_table(tables.COMPARISON_SUMMARY)),
        (os.path.join('docs', 'shear-box.md'), 'packing-table', lambda: tables.packing_table(tables.COMPARISON_SUMMARY)),
        (os.path.join('docs', 'studies.md'), 'speed-accuracy-table',
         lambda: tables.speed_accuracy_table(os.path.join(RESULTS, 'speed-accuracy', 'speed-accuracy.csv'))),
        (os.path.join('docs', 'boundary-pressure.md'), 'biaxial-table',
         lambda: tables.biaxial_table(os.path.join(RESULTS, 'biaxial', 'summary.csv'))),
        (os.path.join('docs', 'vortices.md'), 'vortex-table',
         lambda: tables.vortex_table(os.path.join(RESULTS, 'vortex-study', 'summary.csv'))),
        (os.path.join('docs', 'vortices.md'), 'vortex-scan-table',
         lambda: tables.scan_table(os.path.join(RESULTS, 'vortex-scan', 'scan.csv'))),
        (os.path.join('docs', 'reproduce.md'), 'rebuilt', rebuilt_table),
    ] + [(os.path.normpath(page), marker, fn) for page, marker, fn in numbers.tables()]


def runs_seconds(folder):
    """The summed `seconds` of the finished runs in every sweep index (runs.csv) under `folder`: each run's own
    time on one thread, a resumed run's killed attempt included up to its checkpoint; None without an index."""
    import csv
    total, found = 0.0, False
    for d, _, files in os.walk(folder):
        if 'runs.csv' in files:
            with open(os.path.join(d, 'runs.csv')) as f:
                for row in csv.DictReader(f):
                    found = True
                    total += float(row['seconds']) if row.get('status') == 'done' else 0.0
    return total if found else None


def rebuilt_table(results=RESULTS):
    """Markdown table of the committed results that this tool built: study, the commit it was built at, the wall
    time of the invocation that finished it [s], and its runs' summed time [s] (runs_seconds; '-' for a study
    without a sweep)."""
    lines = ['| study | built at | wall time [s] | runs\' time [s] |', '|---|---|---|---|']
    for name in STUDIES:
        path = os.path.join(results, name, 'provenance.json')
        if not os.path.exists(path):
            continue
        prov = json.load(open(path))
        if 'invocation' not in prov:
            continue
        runs = runs_seconds(os.path.join(results, name))
        lines.append('| %s | %s | %.0f | %s |' % (name, prov['commit'][:7], prov['wallSeconds'],
                                                   '-' if runs is None else '%.0f' % runs))
    return '\n'.join(lines) + '\n'


def replace_block(text, marker, block, where='text'):
    """`text` with the lines between <!-- marker --> and <!-- /marker --> replaced by `block`."""
    start, end = '<!-- %s -->\n' % marker, '<!-- /%s -->' % marker
    if start not in text or end not in text:
        raise ValueError('%s has no block <!-- %s --> ... <!-- /%s -->' % (where, marker, marker))
    head, rest = text.split(start, 1)
    return head + start + block + end + rest.split(end, 1)[1]


def rewrite_block(path, marker, block):
    text = open(path).read()
    with open(path, 'w') as f:
        f.write(replace_block(text, marker, block, path))


def regenerated():
    """{page: (its text now, its text regenerated)} for README.md and docs/*.md: every generated table
    (docs_tables) and every number span (dem.docnumbers) computed from the committed results, nothing written."""
    import io
    import contextlib
    from . import docnumbers as numbers
    registry = numbers.registry()
    out = {}
    for rel in numbers.docs():
        text = open(os.path.join(ROOT, rel)).read()
        new = text
        for page, marker, make in docs_tables():
            if os.path.normpath(page) == rel:
                with contextlib.redirect_stdout(io.StringIO()):
                    new = replace_block(new, marker, make(), rel)
        out[rel] = (text, numbers.fill(new, registry, rel))
    return out


def update_docs():
    for rel, (text, new) in regenerated().items():
        if new != text:
            with open(os.path.join(ROOT, rel), 'w') as f:
                f.write(new)
        print('reproduce: %s %s' % (rel, 'rewritten' if new != text else 'unchanged'), flush=True)


def machine():
    cpu = ''
    try:
        cpu = next(l.split(':', 1)[1].strip() for l in open('/proc/cpuinfo') if l.startswith('model name'))
    except (OSError, StopIteration):
        pass
    return '%s, %d cores, %s' % (platform.platform(), os.cpu_count() or 0, cpu)


def git(*args):
    """`git ARGS` in ROOT (dem.gitinfo.run): its stripped output, '' when git fails."""
    return gitinfo.run(*args, cwd=ROOT)


def command(name, out, quick, jobs=2):
    full, quick_args, _, _ = STUDIES[name]
    cmd = [c.replace('OUT', out) for c in full]
    if name in TAKES_JOBS:
        cmd += ['--jobs', str(jobs)]
    return cmd + quick_args if quick and quick_args else cmd  # later KEY=VALUE overrides win


def _rel(cmd):
    return ' '.join(cmd).replace(ROOT + os.sep, '')


def run_study(name, out, quick, jobs=2, invocation=''):
    os.makedirs(out, exist_ok=True)
    cmd = command(name, out, quick, jobs)
    commands = [cmd] + ([[c.replace('OUT', out) for c in FIGURES[name]]] if name in FIGURES else [])
    # the tree before the study runs (a rebuild in place rewrites committed files); the commit likewise
    commit, dirty = gitinfo.head(cwd=ROOT), gitinfo.dirty(cwd=ROOT)
    t0 = time.time()
    print('reproduce: %s: %s' % (name, ' '.join(cmd)), flush=True)
    rc = subprocess.run(cmd, cwd=ROOT, stdin=subprocess.DEVNULL).returncode
    if rc == 0 and name in FIGURES:
        rc = subprocess.run(commands[1], cwd=os.path.join(ROOT, 'studies'), stdin=subprocess.DEVNULL).returncode
    seconds = time.time() - t0
    with open(os.path.join(out, 'provenance.json'), 'w') as f:
        json.dump(dict(study=name, invocation=invocation, command=_rel(cmd), commands=[_rel(c) for c in commands], quick=quick,
                       jobs=jobs if name in TAKES_JOBS else 1, returncode=rc, commit=commit, uncommittedChanges=dirty,
                       date=time.strftime('%Y-%m-%d %H:%M:%S %Z'), machine=machine(), wallSeconds=round(seconds, 1)),
                  f, indent=1)
    print('reproduce: %s %s in %.0f s -> %s' % (name, 'done' if rc == 0 else 'FAILED (rc %d)' % rc, seconds, out), flush=True)
    return rc


def code_of(source):
    """The code of a Python source, without its docstrings' text and its comments: ast.dump of its syntax tree with
    every docstring (a string statement first in a module, class or function) emptied, so that adding or removing
    one still counts (drivers pass __doc__ to argparse). None if it does not parse."""
    import ast
    try:
        tree = ast.parse(source)
    except SyntaxError:
        return None
    for node in ast.walk(tree):
        if isinstance(node, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef)) and node.body \
                and isinstance(node.body[0], ast.Expr) and isinstance(node.body[0].value, ast.Constant) \
                and isinstance(node.body[0].value.value, str):
            node.body[0].value.value = ''  # kept, emptied: a module that loses its docstring has changed (__doc__)
    return ast.dump(tree)


def changed_code(commit, paths):
    """The files under `paths` whose code differs between `commit` and HEAD. A Python file that differs in its
    docstrings and comments only (code_of equal) is not a change: what a study computes cannot depend on them."""
    out = []
    for f in gitinfo.changed(commit, 'HEAD', paths, cwd=ROOT):
        before = gitinfo.show(commit, f, cwd=ROOT) if f.endswith('.py') else None
        after = gitinfo.show('HEAD', f, cwd=ROOT) if before is not None else None
        if after is not None:
            old = code_of(before)
            if old is not None and old == code_of(after):
                continue
        out.append(f)
    return out


def status_rows(results=RESULTS, verified=None):
    """Per study: the commits its provenance.json names, whether this tool wrote it (it holds `invocation`), the
    files of its code (COMMON + DEPENDS) changed since (changed_code; for information), and its state: the
    fingerprint's ('current', 'changed', 'no fingerprint', 'failed': `verified`, {study: (state, lines)} from
    verify) for a result with a provenance, else 'no provenance' (results committed part-done) or 'no result'.
    Without `verified`, a study with a result is 'not verified'."""
    rows = []
    for name in STUDIES:
        path = os.path.join(results, name, 'provenance.json')
        if not os.path.exists(path):
            # results committed part-done (a study run in parts) have no provenance until rebuilt here
            held = os.path.isdir(os.path.join(results, name)) and any(
                f != '.gitignore' for f in os.listdir(os.path.join(results, name)))
            rows.append(dict(study=name, commits='', byReproduce=False, changed=None, lines=[],
                             state='no provenance' if held else 'no result'))
            continue
        prov = json.load(open(path))
        commits = prov.get('commit') or []
        commits = [commits] if isinstance(commits, str) else list(commits)
        changed = set()
        for c in commits:
            if not git('cat-file', '-t', c):  # a commit this clone does not have
                changed.add('(commit %s unknown here)' % c[:7])
                continue
            changed.update(changed_code(c, COMMON + DEPENDS[name]))
        state, lines = (verified or {}).get(name, ('not verified', []))
        rows.append(dict(study=name, commits=','.join(c[:7] for c in commits), byReproduce='invocation' in prov,
                         changed=sorted(changed), state=state, lines=lines))
    return rows


def print_status(rows):
    print('%-24s %-15s %-10s %-12s %s' % ('study', 'fingerprint', 'built at', 'by reproduce', 'code changed since (files)'))
    for r in rows:
        ch = r['changed']
        print('%-24s %-15s %-10s %-12s %s' % (r['study'], r['state'], r['commits'] or '-', 'yes' if r['byReproduce'] else 'no',
                                            '-' if ch is None else ('none' if not ch else '%d: %s' % (
                                                len(ch), ', '.join(ch[:3]) + (', ...' if len(ch) > 3 else '')))))
        for line in r['lines'][:3] if r['state'] != 'current' else []:
            print('    ' + line)


# --- behavioural fingerprints (dem.fingerprint): --verify, --record-fingerprints, --status

def code_id():
    """A hash of what a quick run's behaviour can depend on: the content of every file under CODE_PATHS that git
    tracks or would track (results and timing tables left out), and the built plugin. Equal ids: a quick run done
    under one is valid under the other."""
    import hashlib
    h = hashlib.sha1()
    files = git('ls-files', '-co', '--exclude-standard', '--', *CODE_PATHS).splitlines()
    for rel in sorted(f for f in files if not f.startswith(NOT_CODE)):
        path = os.path.join(ROOT, rel)
        if os.path.isfile(path):
            h.update(rel.encode() + b'\0')
            with open(path, 'rb') as f:
                h.update(f.read())
    if os.path.exists(PLUGIN):
        with open(PLUGIN, 'rb') as f:
            h.update(f.read())
    return h.hexdigest()


def with_needs(names):
    """`names` with the studies their quick runs read (NEEDS) before them, each once, in the order of STUDIES."""
    want = set(names)
    for n in names:
        want.update(NEEDS.get(n, []))
    return [n for n in STUDIES if n in want]


def quick_print(name, root, jobs=2, cid=None):
    """The fingerprint of `name`'s quick run at this code, and its folder: the run in ROOT/<name>/ is reused when its
    verified.json holds this code's id (code_id), else it is run again from an empty folder. None if the quick run
    failed (the folder keeps its log)."""
    import shutil
    folder = os.path.join(root, name)
    stamp = os.path.join(folder, 'verified.json')
    cid = cid or code_id()
    if os.path.exists(stamp):
        try:
            kept = json.load(open(stamp))
        except ValueError:
            kept = {}
        if kept.get('code') == cid and kept.get('returncode') == 0:
            return fingerprint.load(os.path.join(folder, fingerprint.FILE)), folder
    if os.path.isdir(folder):
        shutil.rmtree(folder)
    rc = run_study(name, folder, True, jobs, 'scripts/reproduce --verify %s' % name)
    fp = None
    if rc == 0:
        fp = fingerprint.study_print(folder, STUDIES[name][3])
        fingerprint.save(os.path.join(folder, fingerprint.FILE), fp, study=name, commit=gitinfo.head(cwd=ROOT),
                         machine=machine(), command=_rel(command(name, folder, True, jobs)))
    with open(stamp, 'w') as f:
        json.dump(dict(code=cid, returncode=rc), f)
    return fp, folder


def verify(names, root=VERIFY_ROOT, jobs=2, record=False):
    """Each study's quick run at this code against its committed fingerprint. Returns {study: (state, lines)},
    state 'current' (match), 'changed' (lines: what differs, first first), 'no fingerprint' (none committed), or
    'failed' (the quick run failed). With record, the quick runs' fingerprints are written as the committed ones."""
    import shutil
    cid = code_id()
    out = {}
    for name in with_needs(names):
        fp, folder = quick_print(name, root, jobs, cid)
        committed = os.path.join(RESULTS, name, fingerprint.FILE)
        if fp is None:
            out[name] = ('failed', ['the quick run failed: see %s' % folder])
        elif record:
            shutil.copyfile(os.path.join(folder, fingerprint.FILE), committed)
            out[name] = ('current', ['recorded in %s' % os.path.relpath(committed, ROOT)])
        elif not os.path.exists(committed):
            out[name] = ('no fingerprint', ['no %s committed' % os.path.relpath(committed, ROOT)])
        else:
            diff = fingerprint.differences(fingerprint.load(committed), fp)
            out[name] = ('changed', diff) if diff else ('current', [])
    return {n: out[n] for n in out if n in names}


def main(argv=None):
    ap = argparse.ArgumentParser(prog='scripts/reproduce', description=__doc__.split('\n')[0], formatter_class=argparse.RawDescriptionHelpFormatter,
                                 epilog='Studies: %s.' % ', '.join(STUDIES))
    ap.add_argument('studies', nargs='*', metavar='STUDY', help='only these studies (default: all, in the order of --list)')
    ap.add_argument('--quick', action='store_true', help='the small sizes CI runs, into out/reproduce-quick/<study>/')
    ap.add_argument('--out', metavar='ROOT', help='results into ROOT/<study>/ (default: studies/results, or '
                    'out/reproduce-quick with --quick)')
    ap.add_argument('--jobs', type=int, default=2, metavar='N', help='YADE runs at a time in the studies that run '
                    'tables of runs (default 2, one thread each)')
    ap.add_argument('--list', action='store_true', help='name each study with its run time at full size and its outputs')
    ap.add_argument('--status', action='store_true', help='for each committed result: the commit it was built at and '
                    'whether its fingerprint matches a quick run at this code (runs --verify where needed)')
    ap.add_argument('--verify', action='store_true', help="rerun each study's quick run (reused while the code is "
                    "unchanged) and compare it with its committed fingerprint; exit 1 naming what differs")
    ap.add_argument('--record-fingerprints', action='store_true', help="write each study's quick-run fingerprint as "
                    'its committed one (after a rebuild, or a change measured to be noise)')
    ap.add_argument('--docs-only', action='store_true', help="only rewrite the docs' generated tables and numbers from "
                    'the committed results')
    a = ap.parse_args(argv)
    if a.jobs < 1:
        ap.error('--jobs must be >= 1, got %d' % a.jobs)
    unknown = [s for s in a.studies if s not in STUDIES]
    if unknown:
        ap.error('unknown study %s (known: %s)' % (', '.join(unknown), ', '.join(STUDIES)))
    if a.list:
        for name, (_, quick, minutes, outputs) in STUDIES.items():
            print('%-24s %-8s %s%s' % (name, minutes, ' '.join(outputs), '' if quick else '  (no quick size: full size)'))
        return 0
    names = a.studies or list(STUDIES)
    if a.status or a.verify or a.record_fingerprints:
        root = os.path.abspath(a.out or VERIFY_ROOT)
        checked = verify(names, root, a.jobs, record=a.record_fingerprints)
        if a.status:
            print_status([r for r in status_rows(verified=checked) if r['study'] in names])
        else:
            for name, (state, lines) in checked.items():
                print('verify: %-24s %s%s' % (name, state, ': ' + lines[0] if lines and state != 'current' else ''))
                for line in lines[1:5] if state != 'current' else []:
                    print('        %-24s %s' % ('', line))
        bad = [n for n, (state, _) in checked.items() if state != 'current']
        if bad:
            print('reproduce: %s: %s' % ('not current' if a.status else 'behaviour changed or not verified', ', '.join(bad)),
                  flush=True)
        return 1 if bad else 0
    if a.docs_only:
        update_docs()
        return 0
    root = a.out or (os.path.join(ROOT, 'out', 'reproduce-quick') if a.quick else RESULTS)
    invocation = 'scripts/reproduce ' + ' '.join(sys.argv[1:] if argv is None else argv)
    failed = [n for n in names if run_study(n, os.path.join(os.path.abspath(root), n), a.quick, a.jobs, invocation.strip())]
    if not a.quick and not failed:  # the fingerprint of the code that built these results, beside them
        import shutil
        cid = code_id()
        for n in with_needs(names):
            fp, folder = quick_print(n, VERIFY_ROOT, a.jobs, cid)
            if fp is None:
                failed.append(n)
            elif n in names:
                shutil.copyfile(os.path.join(folder, fingerprint.FILE), os.path.join(os.path.abspath(root), n, fingerprint.FILE))
    if not a.quick and os.path.abspath(root) == RESULTS and not failed:
        update_docs()
    if failed:
        print('reproduce: failed: %s' % ', '.join(failed), flush=True)
    return 1 if failed else 0


"""Rebuild every committed result: each study's runs, aggregation and figures, then the docs' generated tables.

Run:  scripts/reproduce [--quick] [--out ROOT] [--jobs N] [--list] [--status] [--docs-only] [STUDY ...]
  STUDY ...     only these (default: all, in the order of --list)
  --quick       the small sizes CI runs, into out/reproduce-quick/<study>/ (never over the committed results)
  --out ROOT    results into ROOT/<study>/ (default: studies/results, or out/reproduce-quick with --quick)
  --jobs N      YADE runs at a time in the studies that run tables of runs (default 2; one thread each)
  --list        name each study with its run time at full size, its outputs, and exit
  --status      for each committed result: the commit its provenance.json names, and whether the code it
                depends on (the engines, the library, the run scripts, its driver: DEPENDS) changed since
                (a Python file changed in its docstrings or comments only has not)
                ('no provenance': results committed part-done, not yet rebuilt by this tool)
  --docs-only   only rewrite the docs' generated tables from the committed results
Each study runs its table through studies/dem/sweep.py, which skips runs already done with the same parameters: a
rerun after an interruption repeats only what had not finished. Each study folder gets provenance.json, written
here: the commit and whether the tree had uncommitted changes when the study started, the `scripts/reproduce ...` invocation, the
commands it ran, date, machine and wall time. At full size, with the committed results' folder as ROOT, the
tables between <!-- name --> markers in README.md and docs/*.md are rewritten from the new results (tests check
that they match).
"""
import argparse
import json
import os
import platform
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from dem.catalogue import COMMON, DEPENDS, FIGURES, PY, RESULTS, ROOT, STUDIES, TAKES_JOBS, YADE  # noqa: E402,F401


def docs_tables():
    """(file, marker, function returning the block) for every generated table in README.md and docs/ (dem.tables)."""
    sys.path.insert(0, os.path.join(ROOT, 'studies'))
    from dem import numbers, tables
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
    """Markdown table of the committed results that --status lists as current: study, commit, the wall time of the
    invocation that finished it [s], and its runs' summed time [s] (runs_seconds; '-' for a study without a sweep)."""
    lines = ['| study | commit | wall time [s] | runs\' time [s] |', '|---|---|---|---|']
    for r in status_rows(results):
        if r['state'] == 'current':
            prov = json.load(open(os.path.join(results, r['study'], 'provenance.json')))
            runs = runs_seconds(os.path.join(results, r['study']))
            lines.append('| %s | %s | %.0f | %s |' % (r['study'], r['commits'], prov['wallSeconds'],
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
    (docs_tables) and every number span (dem.numbers) computed from the committed results, nothing written."""
    import io
    import contextlib
    from dem import numbers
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
    try:
        return subprocess.run(['git'] + list(args), capture_output=True, text=True, cwd=ROOT).stdout.strip()
    except OSError:
        return ''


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
    commit, dirty = git('rev-parse', 'HEAD'), bool(git('status', '--porcelain', '--untracked-files=no'))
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
    for f in git('diff', '--name-only', commit, 'HEAD', '--', *paths).splitlines():
        before = git_show('%s:%s' % (commit, f)) if f.endswith('.py') else None
        after = git_show('HEAD:%s' % f) if before is not None else None
        if after is not None:
            old = code_of(before)
            if old is not None and old == code_of(after):
                continue
        out.append(f)
    return out


def git_show(spec):
    """The content of `spec` (commit:path) as git stores it, unstripped; None if git has no such file."""
    r = subprocess.run(['git', 'show', spec], capture_output=True, text=True, cwd=ROOT)
    return r.stdout if r.returncode == 0 else None


def status_rows(results=RESULTS):
    """Per study: the commits its provenance.json names, whether that file was written by this tool (it holds
    `invocation`), and the files of its code (COMMON + DEPENDS) that changed between each commit and HEAD
    (changed_code: a Python file changed in its docstrings or comments only is not)."""
    rows = []
    for name in STUDIES:
        path = os.path.join(results, name, 'provenance.json')
        if not os.path.exists(path):
            # results committed part-done (a study run in parts) have no provenance until rebuilt here
            held = os.path.isdir(os.path.join(results, name)) and any(
                f != '.gitignore' for f in os.listdir(os.path.join(results, name)))
            rows.append(dict(study=name, commits='', byReproduce=False, changed=None,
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
        written = 'invocation' in prov
        state = 'current' if commits and not changed and written and not prov.get('uncommittedChanges') else 'stale'
        rows.append(dict(study=name, commits=','.join(c[:7] for c in commits), byReproduce=written, changed=sorted(changed),
                         state=state))
    return rows


def print_status(rows):
    print('%-24s %-13s %-26s %-12s %s' % ('study', 'state', 'commit(s)', 'by reproduce', 'code changed since'))
    for r in rows:
        ch = r['changed']
        print('%-24s %-13s %-26s %-12s %s' % (r['study'], r['state'], r['commits'] or '-', 'yes' if r['byReproduce'] else 'no',
                                            '-' if ch is None else ('none' if not ch else '%d files: %s' % (
                                                len(ch), ', '.join(ch[:4]) + (', ...' if len(ch) > 4 else '')))))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0], formatter_class=argparse.RawDescriptionHelpFormatter,
                                 epilog='Studies: %s.' % ', '.join(STUDIES))
    ap.add_argument('studies', nargs='*', metavar='STUDY', help='only these studies (default: all, in the order of --list)')
    ap.add_argument('--quick', action='store_true', help='the small sizes CI runs, into out/reproduce-quick/<study>/')
    ap.add_argument('--out', metavar='ROOT', help='results into ROOT/<study>/ (default: studies/results, or '
                    'out/reproduce-quick with --quick)')
    ap.add_argument('--jobs', type=int, default=2, metavar='N', help='YADE runs at a time in the studies that run '
                    'tables of runs (default 2, one thread each)')
    ap.add_argument('--list', action='store_true', help='name each study with its run time at full size and its outputs')
    ap.add_argument('--status', action='store_true', help='for each committed result: its commit and whether the code '
                    'it depends on changed since')
    ap.add_argument('--docs-only', action='store_true', help="only rewrite the docs' generated tables from the committed results")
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
    if a.status:
        print_status([r for r in status_rows() if not a.studies or r['study'] in a.studies])
        return 0
    if a.docs_only:
        update_docs()
        return 0
    root = a.out or (os.path.join(ROOT, 'out', 'reproduce-quick') if a.quick else RESULTS)
    invocation = 'scripts/reproduce ' + ' '.join(sys.argv[1:] if argv is None else argv)
    failed = [n for n in (a.studies or list(STUDIES))
              if run_study(n, os.path.join(os.path.abspath(root), n), a.quick, a.jobs, invocation.strip())]
    if not a.quick and os.path.abspath(root) == RESULTS and not failed:
        update_docs()
    if failed:
        print('reproduce: failed: %s' % ', '.join(failed), flush=True)
    return 1 if failed else 0


if __name__ == '__main__':
    sys.exit(main())

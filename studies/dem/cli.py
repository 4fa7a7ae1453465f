"""The study scripts' command lines: the one option parser every argparse-based script of studies/ builds (parser,
study_parser), and, for the YADE scripts that take `script.py OUT_DIR KEY=VALUE ...` after readParamsFromTable, the
overrides and the output folder.

parser(doc) gives the whole docstring of the script as its --help description (kept as written, not cut to its
first line); every argument added to it has a one-line description, so that a script's --help lists every option
it takes. study_parser adds the options every study driver shares. Each such script exposes its parser as a
function `parser()` (tests/yade/test_cli.py checks each one's --help against it).
"""
import argparse
import ast
import os

from dem import gitinfo


def parser(doc, prog=None):
    """A script's parser: `doc` (its __doc__) whole as the --help description, kept as written. Give every
    argument added to it a one-line description (help=...), with its unit and default where it has them."""
    return argparse.ArgumentParser(prog=prog, description=(doc or '').strip(),
                                   formatter_class=argparse.RawDescriptionHelpFormatter)


def positive_int(text):
    """argparse type: an integer >= 1."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError('an integer is expected, got %r' % text)
    if value < 1:
        raise argparse.ArgumentTypeError('must be >= 1, got %d' % value)
    return value


def names(text):
    """argparse type: a comma-separated list of names, as a list (empty items dropped)."""
    items = [t for t in text.split(',') if t]
    if not items:
        raise argparse.ArgumentTypeError('a comma-separated list is expected, got %r' % text)
    return items


def study_parser(doc, default_out, no_run=None, table=None):
    """parser(doc) with the options every study driver shares: --quick, --out (default `default_out`), --jobs,
    --backend. no_run: the description of --no-run (run nothing, analyse what is there), when the study takes it.
    table: the default SUMMARY_CSV of `--table [SUMMARY_CSV]` (print the docs' Markdown table of a summary, run
    nothing), when the study has one."""
    ap = parser(doc)
    ap.add_argument('--quick', action='store_true', help='the small size that CI runs')
    ap.add_argument('--out', default=default_out, help='output folder (default %(default)s)')
    ap.add_argument('--jobs', type=positive_int, default=2, help='YADE runs at a time, one thread each (default %(default)s)')
    ap.add_argument('--backend', default='local', choices=['local', 'dask'],
                    help='local: a process pool; dask: a local Dask cluster of --jobs workers (default %(default)s)')
    if no_run:
        ap.add_argument('--no-run', action='store_true', help=no_run)
    if table:
        ap.add_argument('--table', nargs='?', const=table, default=None, metavar='SUMMARY_CSV',
                        help="print the docs' Markdown table of SUMMARY_CSV (default: the committed %s) and run nothing"
                        % os.path.relpath(table, gitinfo.ROOT))
    return ap


def apply_overrides(table, args):
    """Set table.KEY from each 'KEY=VALUE' in args. VALUE is a Python literal ('walls' or walls for a
    string parameter); the type of the default is kept. Unknown keys and bad values raise ValueError; a known key
    with no value ('KEY', or 'KEY=' for a parameter that is not a string: an empty string is a string's value) says
    that it needs one."""
    known = sorted(k for k in vars(table) if not k.startswith('_'))
    for arg in args:
        key, sep, text = arg.partition('=')
        if key in known and (not sep or not text.strip() and not isinstance(getattr(table, key), str)):
            raise ValueError('%s needs a value: %s=VALUE' % (key, key))
        if not sep or key not in known:
            raise ValueError('unknown parameter %r (known: %s)' % (arg if not sep else key, ', '.join(known)))
        old = getattr(table, key)
        try:
            value = ast.literal_eval(text)
        except (ValueError, SyntaxError):
            if not isinstance(old, str):
                raise ValueError('%s=%s: not a number' % (key, text))
            value = text
        if isinstance(old, str):
            value = str(value)
        elif isinstance(old, bool) or isinstance(old, int) and not isinstance(value, int):
            if not isinstance(value, (int, float)) or (not isinstance(old, bool) and value != int(value)):
                raise ValueError('%s=%s: an integer is expected' % (key, text))
            value = type(old)(value)
        elif isinstance(old, float):
            if not isinstance(value, (int, float)):
                raise ValueError('%s=%s: a number is expected' % (key, text))
            value = float(value)
        setattr(table, key, value)


def output_folder(argv, default, tags):
    """The run's output folder, created: argv[1] when given; under yade-batch (YADE_BATCH set)
    out/<default>/<the table line's description>; else out/<default>. tags: O.tags."""
    import os
    if len(argv) > 1:
        out = argv[1]
    elif os.environ.get('YADE_BATCH'):  # one folder per table line, named by its description
        out = os.path.join('out', default, tags['description'])
    else:
        out = os.path.join('out', default)
    os.makedirs(out, exist_ok=True)
    return out


def git_commit():
    """The repository's HEAD commit ('' outside a git checkout): dem.gitinfo.head()."""
    return gitinfo.head()

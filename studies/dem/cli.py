"""Command-line overrides for the study scripts: `script.py OUT_DIR KEY=VALUE ...` after readParamsFromTable."""
import ast
import os
import subprocess


def apply_overrides(table, args):
    """Set table.KEY from each 'KEY=VALUE' in args. VALUE is a Python literal ('walls' or walls for a
    string parameter); the type of the default is kept. Unknown keys and bad values raise ValueError."""
    known = sorted(k for k in vars(table) if not k.startswith('_'))
    for arg in args:
        key, sep, text = arg.partition('=')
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
    """The repository's HEAD commit ('' outside a git checkout). Located from this file: under YADE a script's
    __file__ names YADE's launcher, not the script."""
    try:
        return subprocess.run(['git', 'rev-parse', 'HEAD'], capture_output=True, text=True,
                              cwd=os.path.dirname(os.path.abspath(__file__))).stdout.strip()
    except OSError:
        return ''

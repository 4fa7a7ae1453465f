"""The scripts' command lines: every argparse-based script of studies/ builds its parser with dem.cli.parser and
exposes it as `parser()`; its --help runs under Debian's python3.11 without YADE, exits 0 and lists every argument
the parser defines, each with a one-line description, under the script's whole docstring.

The parsers are read in a separate python3.11 (without YADE on its path), which loads each script without running
it (runpy, under a name other than __main__); this process imports no script."""
import ast
import concurrent.futures as cf
import json
import os
import subprocess

import pytest

from conftest import ROOT

STUDIES = os.path.join(ROOT, 'studies')
PY = '/usr/bin/python3.11'
# the scripts without such a parser, and why
OTHERS = {
    'boundary_sweep': 'a YADE script of the sweep runner: OUT_DIR KEY=VALUE ...',
    'run_biaxial': 'a YADE script of the sweep runner: OUT_DIR KEY=VALUE ...',
    'run_shear_box': 'a YADE script of the sweep runner: OUT_DIR KEY=VALUE ...',
    'weak_periodic_stability': 'a YADE script: OUT_CSV KEY=VALUE ...',
    'width_drift': 'a YADE script: OUT_DIR [STRAIN [CONSOLIDATION_STRAIN]]',
    'reproduce': "scripts/reproduce: the command line of dem.reproduction",
}
# prints, for each script path given, what its parser() defines (JSON); YADE is not importable there
INTROSPECT = r'''
import argparse, importlib.util, json, runpy, sys
assert importlib.util.find_spec('yade') is None, 'YADE is importable: the check would not show that --help needs none'
out = {}
for path in sys.argv[1:]:
    ns = runpy.run_path(path, run_name='cli_check')
    ap = ns['parser']()
    out[path] = dict(doc=ns['__doc__'], description=ap.description, formatter=ap.formatter_class.__name__,
                     actions=[dict(options=a.option_strings, dest=a.dest, metavar=a.metavar, help=a.help)
                              for a in ap._actions if not isinstance(a, argparse._HelpAction)])
print(json.dumps(out))
'''


def env():
    """The environment of a plain python3.11: without the tests' PYTHONPATH (which holds YADE's modules)."""
    return {k: v for k, v in os.environ.items() if k not in ('PYTHONPATH', 'YADE_PREFIX')}


def scripts():
    """{module name: path} of studies/*.py."""
    return {f[:-3]: os.path.join(STUDIES, f) for f in sorted(os.listdir(STUDIES)) if f.endswith('.py')}


def tree(path):
    with open(path) as f:
        return ast.parse(f.read())


def defines_parser(path):
    return any(isinstance(n, ast.FunctionDef) and n.name == 'parser' for n in tree(path).body)


def drivers():
    """{name: path} of the scripts that expose parser()."""
    return {name: path for name, path in scripts().items() if defines_parser(path)}


def test_every_script_with_options_exposes_a_parser_built_by_dem_cli():
    found = drivers()
    assert {'biaxial_study', 'boundary_stability', 'boundary_study', 'shear_comparison', 'speed_accuracy', 'vortex_scan',
            'vortex_study', 'compare_shear', 'comparison_table', 'localisation', 'make_packings', 'boundary_demo',
            'fig_shear_box', 'fig_compare_shear'} <= set(found)
    assert set(scripts()) - set(found) <= set(OTHERS), 'scripts with neither parser() nor a reason in OTHERS'
    for name, path in found.items():  # one shared parser: no script builds its own
        for node in ast.walk(tree(path)):
            if isinstance(node, (ast.Import, ast.ImportFrom)):
                mods = [a.name for a in node.names] if isinstance(node, ast.Import) else [node.module]
                assert 'argparse' not in mods, '%s imports argparse: build the parser with dem.cli.parser' % name


@pytest.fixture(scope='module')
def parsers():
    """{name: what the parser of each driver defines}, read by a python3.11 without YADE."""
    paths = drivers()
    r = subprocess.run([PY, '-c', INTROSPECT] + list(paths.values()), capture_output=True, text=True, timeout=300,
                       env=dict(env(), PYTHONPATH=STUDIES), stdin=subprocess.DEVNULL)
    assert r.returncode == 0, r.stderr[-3000:]
    by_path = json.loads(r.stdout)
    return {name: by_path[path] for name, path in paths.items()}


@pytest.fixture(scope='module')
def helps():
    """{name: the finished `python3.11 studies/<name>.py --help`}, without YADE on the path."""
    def run(path):
        return subprocess.run([PY, path, '--help'], capture_output=True, text=True, timeout=300, env=env(),
                              stdin=subprocess.DEVNULL)
    paths = drivers()
    with cf.ThreadPoolExecutor(4) as pool:
        return dict(zip(paths, pool.map(run, paths.values())))


def test_each_parser_describes_every_argument_in_one_line_under_the_whole_docstring(parsers):
    for name, p in parsers.items():
        assert p['description'] == p['doc'].strip(), name  # the whole docstring, not its first line
        assert p['formatter'] == 'RawDescriptionHelpFormatter', name  # printed as written
        assert p['actions'], name
        for a in p['actions']:
            assert a['help'] and a['help'] != '==SUPPRESS==' and '\n' not in a['help'], (name, a)


def test_each_help_exits_0_and_lists_every_argument_of_its_parser(parsers, helps):
    for name, p in parsers.items():
        r = helps[name]
        assert r.returncode == 0 and 'Traceback' not in r.stderr, (name, r.stderr[-2000:])
        assert p['description'] in r.stdout, name
        for a in p['actions']:
            shown = a['options'] or [a['metavar'] or a['dest']]
            assert all(s in r.stdout for s in shown), (name, shown)

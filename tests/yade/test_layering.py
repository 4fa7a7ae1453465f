"""The studies' layering: studies/*.py are scripts over the library studies/dem/; no script imports another script,
and the library imports no script (a script's code that another needs belongs in the library).

Read with `ast` only, without importing anything: an import at the top of a file, inside a function or behind a
condition counts alike, as does importlib.import_module('name') or __import__('name') with a literal name."""
import ast
import os

from conftest import ROOT

STUDIES = os.path.join(ROOT, 'studies')
LIBRARY = os.path.join(STUDIES, 'dem')


def scripts():
    """The module names of studies/*.py."""
    return sorted(f[:-3] for f in os.listdir(STUDIES) if f.endswith('.py'))


def library_files():
    """Every .py file under studies/dem/, subpackages included."""
    return sorted(os.path.join(d, f) for d, _, files in os.walk(LIBRARY) for f in files if f.endswith('.py'))


def imports(source):
    """(line, absolute module name) of every import in `source`, wherever it stands. Relative imports
    (`from . import x`) stay inside their package and are left out."""
    found = []
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Import):
            found += [(node.lineno, alias.name) for alias in node.names]
        elif isinstance(node, ast.ImportFrom) and node.level == 0:
            found.append((node.lineno, node.module))
        elif isinstance(node, ast.Call) and node.args and isinstance(node.args[0], ast.Constant) \
                and isinstance(node.args[0].value, str):
            f = node.func
            name = f.attr if isinstance(f, ast.Attribute) else f.id if isinstance(f, ast.Name) else None
            if name in ('import_module', '__import__'):
                found.append((node.lineno, node.args[0].value))
    return found


def script_imports(path, names):
    """'file:line imports module' for each import in the file at `path` of a module whose top-level name is in `names`."""
    with open(path) as f:
        source = f.read()
    rel = os.path.relpath(path, ROOT)
    return ['%s:%d imports %s' % (rel, line, module) for line, module in imports(source)
            if module.split('.')[0] in names]


def test_the_checker_finds_imports_wherever_they_stand():
    source = ('import os, fig_a\nfrom fig_b import draw\nfrom dem.plots import fig_c\nfrom . import fig_d\n'
              'def main():\n    if True:\n        import fig_e.sub\n    return importlib.import_module("fig_f")\n'
              'x = __import__("fig_g")\n')
    assert sorted(imports(source)) == [(1, 'fig_a'), (1, 'os'), (2, 'fig_b'), (3, 'dem.plots'), (7, 'fig_e.sub'),
                                       (8, 'fig_f'), (9, 'fig_g')]


def test_no_script_imports_another_script():
    names = set(scripts())
    assert {'reproduce', 'run_shear_box', 'fig_shear_box', 'biaxial_study'} <= names  # the listing found the scripts
    bad = [hit for name in sorted(names) for hit in script_imports(os.path.join(STUDIES, name + '.py'), names)]
    assert not bad, 'scripts importing scripts (move what they share into studies/dem/):\n' + '\n'.join(bad)


def test_the_library_imports_no_script():
    names = set(scripts())
    files = library_files()
    assert os.path.join(LIBRARY, '__init__.py') in files and len(files) > 10
    bad = [hit for path in files for hit in script_imports(path, names)]
    assert not bad, 'the library importing scripts:\n' + '\n'.join(bad)


def test_only_dem_gitinfo_runs_git():
    """One git helper: no other Python file of studies/ or scripts/ starts git itself (a subprocess call whose
    command list begins with 'git')."""
    callers = []
    for d in (STUDIES, os.path.join(ROOT, 'scripts')):
        for top, _, files in os.walk(d):
            if os.sep + 'results' in top:
                continue
            for f in files:
                path = os.path.join(top, f)
                if not f.endswith('.py') or path == os.path.join(LIBRARY, 'gitinfo.py'):
                    continue
                for node in ast.walk(ast.parse(open(path).read())):
                    if isinstance(node, ast.List) and node.elts and isinstance(node.elts[0], ast.Constant) \
                            and node.elts[0].value == 'git':
                        callers.append('%s:%d' % (os.path.relpath(path, ROOT), node.lineno))
    assert callers == []

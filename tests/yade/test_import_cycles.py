"""The library studies/dem/ has no import cycle: its modules form layers (the figures import the analysis, never the
reverse; a study's module imports both). Read with `ast` only, nothing imported: an import inside a function counts
as one at the top, since it ties the two modules together just the same."""
import ast
import os

from conftest import ROOT

STUDIES = os.path.join(ROOT, 'studies')


def modules(root=os.path.join(STUDIES, 'dem')):
    """{dotted name: path} of every module of the package at `root`, subpackages included (a package is named by its
    __init__.py)."""
    found = {}
    top = os.path.dirname(root)
    for folder, _, files in os.walk(root):
        for f in files:
            if f.endswith('.py'):
                name = os.path.relpath(os.path.join(folder, f), top)[:-3].replace(os.sep, '.')
                found[name[:-len('.__init__')] if name.endswith('.__init__') else name] = os.path.join(folder, f)
    return found


def imported(name, path, known):
    """The modules among `known` that the module `name` (file `path`) imports, wherever the import stands: `from P
    import x` is the module P.x when that is a module, else P; relative imports are resolved against the package."""
    package = name if path.endswith('__init__.py') else name.rpartition('.')[0]
    out = set()
    with open(path) as f:
        source = f.read()
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Import):
            out.update(a.name for a in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ''
            if node.level:
                parent = package
                for _ in range(node.level - 1):
                    parent = parent.rpartition('.')[0]
                base = parent + ('.' + node.module if node.module else '')
            for a in node.names:
                out.add(base + '.' + a.name if base + '.' + a.name in known else base)
    return {m for m in out if m in known and m != name}


def cycles(graph):
    """The import cycles of {module: set of modules it imports}: each strongly connected set of more than one module
    (Tarjan's algorithm), as a sorted list; a module that imports itself is one too."""
    index, low, stack, on_stack, found = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1 or v in graph[v]:
                found.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return sorted(found)


def test_the_cycle_finder_finds_cycles_and_resolves_imports(tmp_path):
    assert cycles({'a': {'b'}, 'b': {'c'}, 'c': {'a'}, 'd': {'a'}, 'e': {'e'}}) == [['a', 'b', 'c'], ['e']]
    assert cycles({'a': {'b'}, 'b': set()}) == []
    pkg = tmp_path / 'p'
    (pkg / 'sub').mkdir(parents=True)
    for f in ('__init__.py', 'a.py', 'sub/__init__.py', 'sub/b.py'):
        (pkg / f).write_text('')
    (pkg / 'a.py').write_text('def f():\n    from p.sub import b\n')
    (pkg / 'sub' / 'b.py').write_text('from .. import a\nfrom . import x\nimport os\n')
    known = modules(str(pkg))
    assert set(known) == {'p', 'p.a', 'p.sub', 'p.sub.b'}
    graph = {m: imported(m, path, known) for m, path in known.items()}
    assert graph['p.a'] == {'p.sub.b'} and graph['p.sub.b'] == {'p.a', 'p.sub'}
    assert cycles(graph) == [['p.a', 'p.sub.b']]


def test_the_library_has_no_import_cycle():
    known = modules()
    assert {'dem', 'dem.comparison', 'dem.plots', 'dem.plots.compare_shear'} <= set(known)
    graph = {m: imported(m, path, known) for m, path in known.items()}
    assert 'dem.comparison' in graph['dem.plots.compare_shear']  # the finder sees the library's imports
    assert cycles(graph) == [], 'import cycles in studies/dem (a figure imports the analysis, never the reverse)'
